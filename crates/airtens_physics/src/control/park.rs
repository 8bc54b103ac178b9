//! Steering a kite up the wind window to a park and letting it hang there,
//! without Bevy: the pumping cycle's law while the kite is depowered (it
//! climbs from the end of its reel-out to the park, high in the window, and
//! is reeled in there).
//!
//! The kite is steered by course with the same PD law on the course error
//! as the figure-eight's course follower ([`super::guidance`]), for a
//! course that climbs and leans toward the park's azimuth: `-lean` degrees
//! of course per degree of azimuth off it, at most `max_lean` either side
//! of straight up. The course error is not wrapped, so a kite heading down
//! is always turned back up through the side it is on, never on round
//! through a dive. Its elevation is left to the kite: a depowered kite
//! whose trim is stable there climbs to the edge of the window and hangs.

use super::guidance::{WindowPoint, course, wrap_degrees};
use super::pid::Pid;
use crate::Vector3;

/// Steers up the window toward an azimuth (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParkSteering {
    /// The park's azimuth, degrees.
    pub azimuth: f64,
    /// Degrees of course toward the park per degree of azimuth off it.
    pub lean: f64,
    /// The most the wanted course leans from straight up, degrees.
    pub max_lean: f64,
    /// The course controller: error in degrees, output the input.
    pub pid: Pid,
    /// Added upward to the kite's velocity before taking its course, m/s
    /// ([`course`]).
    pub rest_speed: f64,
    course: Option<(f64, f64)>,
}

impl ParkSteering {
    /// Steers up toward `azimuth`, leaning 2 degrees of course per degree
    /// off it up to 60, with the figure-eight follower's gains (full input
    /// for 40 degrees of course error, damped by the course's rate).
    pub fn new(azimuth: f64) -> Self {
        let mut pid = Pid::new(1.0 / 40.0, 0.0, 0.1 / 40.0);
        pid.integral_limit = 0.0;
        ParkSteering {
            azimuth,
            lean: 2.0,
            max_lean: 60.0,
            pid,
            rest_speed: 1.0,
            course: None,
        }
    }

    /// The course it steers for at `here`, degrees clockwise from up.
    pub fn wanted_course(&self, here: &WindowPoint) -> f64 {
        (-self.lean * (here.azimuth - self.azimuth)).clamp(-self.max_lean, self.max_lean)
    }

    /// The steering input in `[-1, 1]` for a kite at `tether` (anchor to
    /// kite) moving at `velocity` in a mean wind along `wind`, `dt` s after
    /// the last call; 0 for measures that are not finite or a `dt` that is
    /// not positive and finite (the state stays as it was).
    pub fn input(&mut self, tether: &Vector3, velocity: &Vector3, wind: &Vector3, dt: f64) -> f64 {
        let here = WindowPoint::of_tether(tether, wind);
        let chi = course(tether, velocity, wind, self.rest_speed);
        if !(here.azimuth.is_finite()
            && here.elevation.is_finite()
            && chi.is_finite()
            && dt.is_finite()
            && dt > 0.0)
        {
            return 0.0;
        }
        // The course is unwrapped for its rate across +-180; the error is
        // taken on the course in (-180, 180], so it turns through up.
        let unwrapped = match self.course {
            Some((last, unwrapped)) => unwrapped + wrap_degrees(chi - last),
            None => chi,
        };
        self.course = Some((chi, unwrapped));
        let error = self.wanted_course(&here) - chi;
        let u = self.pid.update(unwrapped + error, unwrapped, dt);
        if u.is_finite() {
            u.clamp(-1.0, 1.0)
        } else {
            0.0
        }
    }

    /// Forgets the course and the controller's state.
    pub fn reset(&mut self) {
        self.course = None;
        self.pid.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A kite at `elevation`, `azimuth` on a 100 m line in wind along +X,
    /// moving on the window at 5 m/s along `course_deg` degrees.
    fn kite(azimuth: f64, elevation: f64, course_deg: f64) -> (Vector3, Vector3) {
        let wind = Vector3::x();
        let at = WindowPoint { azimuth, elevation };
        let (a, e) = (azimuth.to_radians(), elevation.to_radians());
        let right = wind.cross(&Vector3::y());
        let horizontal = wind * a.cos() + right * a.sin();
        let tether = (horizontal * e.cos() + Vector3::y() * e.sin()) * 100.0;
        let (toward_azimuth, toward_elevation) = at.axes(&wind);
        let c = course_deg.to_radians();
        let velocity = (toward_azimuth * c.sin() + toward_elevation * c.cos()) * 5.0;
        (tether, velocity)
    }

    /// The wanted course leans toward the park's azimuth, 2 degrees per
    /// degree, at most 60.
    #[test]
    fn the_wanted_course_climbs_and_leans_toward_the_park() {
        let s = ParkSteering::new(0.0);
        let at = |azimuth| WindowPoint {
            azimuth,
            elevation: 40.0,
        };
        assert_eq!(s.wanted_course(&at(0.0)), 0.0);
        assert_eq!(s.wanted_course(&at(10.0)), -20.0);
        assert_eq!(s.wanted_course(&at(-10.0)), 20.0);
        assert_eq!(s.wanted_course(&at(45.0)), -60.0);
        assert_eq!(s.wanted_course(&at(-45.0)), 60.0);
    }

    /// On the park's azimuth heading straight up it asks for nothing;
    /// heading 30 degrees right it asks for left by the controller's gain
    /// (the first call has no course rate: the proportional term alone).
    #[test]
    fn steers_the_course_onto_the_wanted_one() {
        let wind = Vector3::x();
        let mut s = ParkSteering::new(0.0);
        let (t, v) = kite(0.0, 30.0, 0.0);
        assert!(s.input(&t, &v, &wind, 0.1).abs() < 1e-9);
        let mut s = ParkSteering::new(0.0);
        let (t, v) = kite(0.0, 30.0, 30.0);
        let u = s.input(&t, &v, &wind, 0.1);
        let chi = course(&t, &v, &wind, 1.0);
        assert!((u - (-chi / 40.0)).abs() < 1e-9, "{u} {chi}");
        assert!(u < -0.6 && u > -0.75, "{u}");
    }

    /// A kite diving on the right of the park (course 170) is turned back
    /// up counter-clockwise, through the right, not on through the dive;
    /// one diving on the left (-170) clockwise.
    #[test]
    fn a_diving_kite_is_turned_up_through_its_own_side() {
        let wind = Vector3::x();
        let mut s = ParkSteering::new(0.0);
        let (t, v) = kite(20.0, 30.0, 170.0);
        assert_eq!(s.input(&t, &v, &wind, 0.1), -1.0);
        let mut s = ParkSteering::new(0.0);
        let (t, v) = kite(-20.0, 30.0, -170.0);
        assert_eq!(s.input(&t, &v, &wind, 0.1), 1.0);
    }

    #[test]
    fn bad_measures_give_neutral() {
        let wind = Vector3::x();
        let mut s = ParkSteering::new(0.0);
        let (t, v) = kite(0.0, 30.0, 30.0);
        assert_eq!(s.input(&t, &v, &wind, f64::NAN), 0.0);
        assert_eq!(s.input(&(t * f64::NAN), &v, &wind, 0.1), 0.0);
    }
}
