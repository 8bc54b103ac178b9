//! Flight-path guidance on the wind window, without Bevy: where a kite is
//! on the window, which way it is going, a figure-eight path, and the
//! guidance law that follows it (a course controller in the manner of
//! Fechner's thesis and KiteControllers.jl). The plugin runs it as the
//! `FigureEightPilot` component.
//!
//! The wind window is the sphere the tether sweeps, seen from the anchor
//! looking downwind: azimuth is the telemetry's steering angle (positive to
//! the right), elevation the tether's angle above the ground. A kite's
//! course is the direction of its velocity on that sphere, in degrees
//! clockwise from straight up: 0 climbing, 90 going right, 180 diving, -90
//! going left.
//!
//! The guidance law: find the point of the path nearest the kite (searching
//! forward from the last one, so the kite keeps its way round), aim at the
//! point a fixed share of a loop ahead of it, and steer for that point:
//! [`Follower::Course`] turns the course onto the bearing of that point
//! with a PD controller on the course error (a positive input must turn
//! the course clockwise, as it does on the shipped kites);
//! [`Follower::Azimuth`] instead holds the azimuth of a target paced round
//! the path, for a kite whose input only sets where it hangs. The report's
//! kite is in between: its input banks it, and a held bank takes it to a
//! new azimuth where it hangs, but while it moves its course answers the
//! input, so high in the window the course follower flies it round (the
//! lab's `track --figure-eight` compares both).

use crate::Vector3;
use crate::control::pid::{AngleHold, Pid};
use crate::telemetry::{elevation, steering_angle};
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

/// Points per loop of the grid the nearest-point search looks at: the
/// path's parameter at whole multiples of 2 pi / 400 (0.9 degrees of it).
pub const GRID_POINTS: usize = 400;

/// A point of the wind window, degrees.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WindowPoint {
    /// Azimuth: the steering angle, positive to the right of the wind.
    pub azimuth: f64,
    /// Elevation above the ground.
    pub elevation: f64,
}

impl WindowPoint {
    /// Where `tether` (anchor to kite) points on the window of `wind`.
    pub fn of_tether(tether: &Vector3, wind: &Vector3) -> Self {
        WindowPoint {
            azimuth: steering_angle(tether, wind),
            elevation: elevation(tether),
        }
    }

    /// The angle between two points of the window (the great circle),
    /// degrees.
    pub fn distance(&self, other: &WindowPoint) -> f64 {
        let (a1, e1) = (self.azimuth.to_radians(), self.elevation.to_radians());
        let (a2, e2) = (other.azimuth.to_radians(), other.elevation.to_radians());
        // The haversine form, exact for small angles too.
        let h =
            ((e2 - e1) / 2.0).sin().powi(2) + e1.cos() * e2.cos() * ((a2 - a1) / 2.0).sin().powi(2);
        (2.0 * h.clamp(0.0, 1.0).sqrt().asin()).to_degrees()
    }

    /// The unit vector toward this point in the window's own frame (x
    /// straight downwind, y up, z to the right): the dot product of two
    /// points' vectors is the cosine of their distance.
    pub fn unit(&self) -> Vector3 {
        let (a, e) = (self.azimuth.to_radians(), self.elevation.to_radians());
        Vector3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin())
    }

    /// The direction from here to `other`, as a course (degrees clockwise
    /// from up), on the window flattened around here.
    pub fn bearing_to(&self, other: &WindowPoint) -> f64 {
        let across = (other.azimuth - self.azimuth) * self.elevation.to_radians().cos();
        let up = other.elevation - self.elevation;
        across.atan2(up).to_degrees()
    }

    /// The unit vectors at this point toward higher azimuth (right) and
    /// higher elevation (up), for a horizontal `wind`.
    pub fn axes(&self, wind: &Vector3) -> (Vector3, Vector3) {
        let downwind = Vector3::new(wind.x, 0.0, wind.z)
            .try_normalize(1e-12)
            .unwrap_or(Vector3::x());
        let right = downwind.cross(&Vector3::y());
        let (a, e) = (self.azimuth.to_radians(), self.elevation.to_radians());
        let horizontal = downwind * a.cos() + right * a.sin();
        let toward_azimuth = -downwind * a.sin() + right * a.cos();
        let toward_elevation = -horizontal * e.sin() + Vector3::y() * e.cos();
        (toward_azimuth, toward_elevation)
    }
}

/// The kite's course on the window, degrees clockwise from up, from the
/// tether and the kite's velocity. An upward speed of `rest_speed^2 /
/// (rest_speed + v)` (m/s, `v` the kite's speed on the window) is added
/// before taking the angle: a kite hanging still in the sky has the course
/// of a kite at rest, nose up (0); at 5 m/s with a rest speed of 1 m/s the
/// added speed is 0.17 m/s, so a fast kite has nearly its velocity's.
pub fn course(tether: &Vector3, velocity: &Vector3, wind: &Vector3, rest_speed: f64) -> f64 {
    let (right, up) = WindowPoint::of_tether(tether, wind).axes(wind);
    course_along(&right, &up, velocity, rest_speed)
}

/// [`course`] from the window's axes at the kite.
fn course_along(right: &Vector3, up: &Vector3, velocity: &Vector3, rest_speed: f64) -> f64 {
    let (across, along) = (velocity.dot(right), velocity.dot(up));
    let speed = (across * across + along * along).sqrt();
    let lift = if rest_speed > 0.0 {
        rest_speed * rest_speed / (rest_speed + speed)
    } else {
        0.0
    };
    across.atan2(along + lift).to_degrees()
}

/// Where a tether points on the window, worked out once a tick from its
/// direction without trigonometry: what the guidance needs of it.
struct OnWindow {
    /// Its point (azimuth and elevation).
    point: WindowPoint,
    /// Its unit vector in the window's frame (see [`WindowPoint::unit`]).
    unit: Vector3,
    /// The unit vector toward higher azimuth, in the world.
    right: Vector3,
    /// The unit vector toward higher elevation, in the world.
    up: Vector3,
}

impl OnWindow {
    fn of_tether(tether: &Vector3, wind: &Vector3) -> Self {
        let point = WindowPoint::of_tether(tether, wind);
        let downwind = Vector3::new(wind.x, 0.0, wind.z)
            .try_normalize(1e-12)
            .unwrap_or(Vector3::x());
        let across = downwind.cross(&Vector3::y());
        let t = tether / tether.norm();
        let (out, side) = (t.dot(&downwind), t.dot(&across));
        let level = (out * out + side * side).sqrt();
        if level.is_nan() || level <= 1e-9 {
            // Straight overhead (or no tether): the angles' axes.
            let (right, up) = point.axes(wind);
            return OnWindow {
                point,
                unit: point.unit(),
                right,
                up,
            };
        }
        let horizontal = (downwind * out + across * side) / level;
        OnWindow {
            point,
            unit: Vector3::new(out, t.y, side),
            right: horizontal.cross(&Vector3::y()),
            up: Vector3::y() * level - horizontal * t.y,
        }
    }
}

/// The speed of a kite at `tether` moving at `velocity` across the window
/// (its motion along the tether left out), degrees per second.
pub fn angular_speed(tether: &Vector3, velocity: &Vector3) -> f64 {
    let length = tether.norm();
    if length < 1e-9 {
        return 0.0;
    }
    let radial = tether / length;
    let across = velocity - radial * velocity.dot(&radial);
    (across.norm() / length).to_degrees()
}

/// The slowest the course follower's nearest point may move on along the
/// path, degrees per second: a kite hanging still short of an end is led on
/// at this pace rather than held there.
pub const CREEP: f64 = 2.0;

/// `angle` wrapped into (-180, 180] degrees.
pub fn wrap_degrees(angle: f64) -> f64 {
    let a = (angle + 180.0).rem_euclid(360.0) - 180.0;
    if a == -180.0 { 180.0 } else { a }
}

/// A figure-eight on the wind window (a lemniscate of Gerono): `width`
/// degrees of azimuth and `height` of elevation about `centre`. Flown the
/// way [`FigureEight::point`] goes: down through the centre and up round
/// each side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureEight {
    /// The crossing point.
    pub centre: WindowPoint,
    /// From the left end to the right end, degrees of azimuth.
    pub width: f64,
    /// From the bottom to the top, degrees of elevation.
    pub height: f64,
}

impl Default for FigureEight {
    /// 40 degrees wide and 6 high, centred straight downwind at 64 degrees:
    /// an eight the all-round kite flies in 6 m/s.
    fn default() -> Self {
        FigureEight {
            centre: WindowPoint {
                azimuth: 0.0,
                elevation: 64.0,
            },
            width: 40.0,
            height: 6.0,
        }
    }
}

impl FigureEight {
    /// Checks the path: finite numbers, positive width and height, and the
    /// whole path above the ground and below the zenith. The error names
    /// the field.
    pub fn check(&self) -> Result<(), String> {
        for (name, v) in [
            ("centre azimuth", self.centre.azimuth),
            ("centre elevation", self.centre.elevation),
            ("width", self.width),
            ("height", self.height),
        ] {
            if !v.is_finite() {
                return Err(format!("figure-eight {name} must be finite, got {v}"));
            }
        }
        if self.width <= 0.0 || self.height <= 0.0 {
            return Err(format!(
                "figure-eight width and height must be positive, got {} and {}",
                self.width, self.height
            ));
        }
        let (low, high) = (
            self.centre.elevation - self.height / 2.0,
            self.centre.elevation + self.height / 2.0,
        );
        if low <= 0.0 || high >= 90.0 {
            return Err(format!(
                "figure-eight must stay between the ground and the zenith: its elevation runs \
                 from {low} to {high} degrees"
            ));
        }
        if self.centre.azimuth.abs() + self.width / 2.0 >= 90.0 {
            return Err(format!(
                "figure-eight must stay downwind of the anchor: it reaches {} degrees of azimuth",
                self.centre.azimuth.abs() + self.width / 2.0
            ));
        }
        Ok(())
    }

    /// The point at parameter `s` (radians; one loop is 2 pi). At 0 the
    /// path crosses the centre going down and left, at pi/2 it is at the
    /// left end going up, at pi it crosses going down and right.
    pub fn point(&self, s: f64) -> WindowPoint {
        WindowPoint {
            azimuth: self.centre.azimuth - self.width / 2.0 * s.sin(),
            elevation: self.centre.elevation - self.height / 2.0 * (2.0 * s).sin(),
        }
    }

    /// The parameter of the path's grid point ([`GRID_POINTS`] a loop)
    /// nearest `p`, among those from `from - 0.1 pi` to `from + 0.4 pi`:
    /// near the crossing this keeps to the branch the search started on.
    /// (The guidance keeps its progress from going back, and from going on
    /// faster than the kite moves.) It works the grid out for this one
    /// search; the guidance keeps a [`PathGrid`] and searches that.
    pub fn nearest(&self, p: &WindowPoint, from: f64) -> f64 {
        PathGrid::new(*self).nearest(p, from)
    }

    /// The unit vector of grid point `j` (of [`GRID_POINTS`]).
    fn grid_unit(&self, j: usize) -> Vector3 {
        self.point(TAU * j as f64 / GRID_POINTS as f64).unit()
    }

    /// How fast the path's point moves with its parameter at `s`, degrees
    /// per radian.
    pub fn rate(&self, s: f64) -> f64 {
        // On the sphere a step moves sqrt(de^2 + (cos e da)^2).
        let elevation = self.centre.elevation - self.height / 2.0 * (2.0 * s).sin();
        let azimuth_rate = -self.width / 2.0 * s.cos();
        let elevation_rate = -self.height * (2.0 * s).cos();
        let across = azimuth_rate * elevation.to_radians().cos();
        (across * across + elevation_rate * elevation_rate).sqrt()
    }

    /// The parameter in `[0, 2 pi)` of the nearest point of the whole path
    /// (a dense search, to join the path or to measure).
    pub fn nearest_anywhere(&self, p: &WindowPoint) -> f64 {
        self.nearest_of(p, (0..720).map(|i| TAU * i as f64 / 720.0), 0.0)
    }

    /// The first of `candidates` whose point is nearest `p` (`fallback` if
    /// there are none or no distance is a number).
    fn nearest_of(
        &self,
        p: &WindowPoint,
        candidates: impl Iterator<Item = f64>,
        fallback: f64,
    ) -> f64 {
        candidates
            .map(|s| (s, self.point(s).distance(p)))
            .fold((fallback, f64::INFINITY), |best, c| {
                if c.1 < best.1 { c } else { best }
            })
            .0
    }

    /// The distance from `p` to the nearest point of the whole path,
    /// degrees.
    pub fn distance(&self, p: &WindowPoint) -> f64 {
        self.point(self.nearest_anywhere(p)).distance(p)
    }
}

/// The search window's grid indices from `from`: the first (a whole
/// number of spacings, perhaps negative or past a loop) and how many.
fn grid_window(from: f64) -> (i64, usize) {
    let spacing = TAU / GRID_POINTS as f64;
    let first = ((from - 0.1 * PI) / spacing).ceil() as i64;
    let last = ((from + 0.4 * PI) / spacing).floor() as i64;
    (first, (last - first + 1).max(0) as usize)
}

/// The cosine of the angle between unit vectors `p` and `u`.
fn cosine(p: &Vector3, u: &Vector3) -> f64 {
    p.x * u.x + p.y * u.y + p.z * u.z
}

/// A figure-eight with its grid points' unit vectors worked out once, so
/// that the nearest-point search the guidance makes every tick is a few
/// hundred multiplications and no trigonometry.
#[derive(Clone, Debug, PartialEq)]
pub struct PathGrid {
    path: FigureEight,
    /// The points' x components, then their y, then their z (so that a
    /// run of points is three runs of numbers, for the vector unit).
    columns: Arc<[f64]>,
}

impl PathGrid {
    /// The grid of `path`.
    pub fn new(path: FigureEight) -> Self {
        let units: Vec<Vector3> = (0..GRID_POINTS).map(|j| path.grid_unit(j)).collect();
        let columns = (0..3)
            .flat_map(|axis| units.iter().map(move |u| u[axis]))
            .collect();
        PathGrid { path, columns }
    }

    /// The path the grid was made for.
    pub fn path(&self) -> &FigureEight {
        &self.path
    }

    /// [`FigureEight::nearest`] of the grid's path.
    pub fn nearest(&self, p: &WindowPoint, from: f64) -> f64 {
        self.nearest_unit(&p.unit(), from)
    }

    /// [`Self::nearest`] to the point of unit vector `unit` (see
    /// [`WindowPoint::unit`]): the first largest of the window's cosines,
    /// in one or two runs of the columns (it may wrap past the loop's end).
    fn nearest_unit(&self, unit: &Vector3, from: f64) -> f64 {
        const MOST: usize = 128;
        if !from.is_finite() {
            return from;
        }
        let (first, count) = grid_window(from);
        let count = count.min(MOST);
        let n = GRID_POINTS;
        let (x, rest) = self.columns.split_at(n);
        let (y, z) = rest.split_at(n);
        let start = first.rem_euclid(n as i64) as usize;
        let head = count.min(n - start);
        let (mut largest, mut at) = (f64::NEG_INFINITY, None);
        for (runs, (from_index, length)) in [(0, (start, head)), (head, (0, count - head))] {
            let range = from_index..from_index + length;
            let points = x[range.clone()]
                .iter()
                .zip(&y[range.clone()])
                .zip(&z[range]);
            for (k, ((x, y), z)) in points.enumerate() {
                let c = cosine(unit, &Vector3::new(*x, *y, *z));
                // (A NaN is never larger: the first largest number wins.)
                if c > largest {
                    (largest, at) = (c, Some(runs + k));
                }
            }
        }
        match at {
            Some(k) => (first + k as i64) as f64 * TAU / GRID_POINTS as f64,
            None => from,
        }
    }
}

/// How the guidance turns its target into a steering input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Follower {
    /// Steers the course onto the target's bearing: a PD controller on the
    /// course error, error in degrees, output the input. `rest_speed` is added upward to the
    /// kite's velocity before taking its course (see [`course`]).
    Course {
        /// The controller.
        pid: Pid,
        /// m/s.
        rest_speed: f64,
    },
    /// For a kite whose input only sets where on the window it hangs: an
    /// angle hold on the azimuth of a target that goes round the path once
    /// every `period` seconds. The elevation follows the window's edge; it
    /// is not steered. (The nearest point
    /// cannot lead such a kite: one whose elevation is off the path stalls
    /// where the target's azimuth meets its own.)
    Azimuth {
        /// The hold (its target is overwritten each call).
        hold: AngleHold,
        /// Seconds per loop.
        period: f64,
    },
}

/// Flies a kite along a [`FigureEight`]: nearest point, a look-ahead
/// target, and a [`Follower`] that steers for it (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct FigureEightGuidance {
    /// The path (a new one may be set between calls).
    pub path: FigureEight,
    /// How far ahead of the nearest point the kite aims, in loops.
    pub look_ahead: f64,
    /// What steers for the target.
    pub follower: Follower,
    progress: f64,
    joined: f64,
    course: Option<(f64, f64)>,
    target: WindowPoint,
    grid: PathGrid,
}

impl FigureEightGuidance {
    /// Follows `path` by course: full input for a course error of 40
    /// degrees, damped by the course's rate, aiming 0.08 of a loop ahead.
    pub fn turning(path: FigureEight) -> Self {
        let mut pid = Pid::new(1.0 / 40.0, 0.0, 0.1 / 40.0);
        pid.integral_limit = 0.0;
        Self::with_follower(
            path,
            0.08,
            Follower::Course {
                pid,
                rest_speed: 1.0,
            },
        )
    }

    /// Follows `path` by azimuth with `hold`, for a kite that banks to an
    /// azimuth: the path's point goes round once every `period` seconds and
    /// the hold aims `look_ahead` loops ahead of it (to cover its lag).
    ///
    /// # Panics
    /// If `period` is not positive and finite.
    pub fn banking(path: FigureEight, hold: AngleHold, period: f64, look_ahead: f64) -> Self {
        assert!(
            period.is_finite() && period > 0.0,
            "a figure-eight's period must be positive and finite, got {period}"
        );
        Self::with_follower(path, look_ahead, Follower::Azimuth { hold, period })
    }

    fn with_follower(path: FigureEight, look_ahead: f64, follower: Follower) -> Self {
        FigureEightGuidance {
            path,
            look_ahead,
            follower,
            progress: 0.0,
            joined: 0.0,
            course: None,
            target: path.point(0.0),
            grid: PathGrid::new(path),
        }
    }

    /// Loops the guidance has gone round the path (its parameter over 2
    /// pi) since the kite joined it: the nearest point's for a course
    /// follower, the paced target's for an azimuth follower (whether the
    /// kite kept up is for its telemetry to say).
    pub fn loops(&self) -> f64 {
        (self.progress - self.joined) / TAU
    }

    /// The point the kite is steering for now.
    pub fn target(&self) -> WindowPoint {
        self.target
    }

    /// The steering input for a kite at `tether` (anchor to kite) moving at
    /// `velocity` in a mean wind along `wind`, `dt` seconds after the last
    /// call. Non-finite measurements, or a `dt` that is not positive and
    /// finite, leave the state as it was.
    pub fn input(&mut self, tether: &Vector3, velocity: &Vector3, wind: &Vector3, dt: f64) -> f64 {
        let on = OnWindow::of_tether(tether, wind);
        let here = on.point;
        let rest_speed = match self.follower {
            Follower::Course { rest_speed, .. } => rest_speed,
            Follower::Azimuth { .. } => 0.0,
        };
        let chi = course_along(&on.right, &on.up, velocity, rest_speed);
        let good_dt = dt.is_finite() && dt > 0.0;
        if !(here.azimuth.is_finite() && here.elevation.is_finite() && chi.is_finite() && good_dt) {
            return match &mut self.follower {
                Follower::Course { pid, .. } => pid.update(f64::NAN, f64::NAN, dt),
                Follower::Azimuth { hold, .. } => hold.pid.update(f64::NAN, f64::NAN, dt),
            };
        }
        // The first call joins the path at its point nearest the kite.
        if self.course.is_none() {
            self.joined = self.path.nearest_anywhere(&here);
            self.progress = self.joined;
        }
        self.progress = match self.follower {
            Follower::Course { .. } => {
                // Forward only, and no faster than three times the kite's
                // own speed along the path (or CREEP, so a kite that stalls
                // short of an end is led on): a kite thrown off the path
                // does not skip its way round.
                let speed = (3.0 * angular_speed(tether, velocity)).max(CREEP);
                let rate = self.path.rate(self.progress).max(1e-6);
                let most = self.progress + speed * dt / rate;
                if self.grid.path() != &self.path {
                    self.grid = PathGrid::new(self.path);
                }
                let nearest = self.grid.nearest_unit(&on.unit, self.progress);
                nearest.min(most).max(self.progress)
            }
            Follower::Azimuth { period, .. } => self.progress + TAU * dt / period,
        };
        self.target = self.path.point(self.progress + self.look_ahead * TAU);
        // The course is unwrapped, so its rate is right across +-180.
        let unwrapped = match self.course {
            Some((last, unwrapped)) => unwrapped + wrap_degrees(chi - last),
            None => chi,
        };
        self.course = Some((chi, unwrapped));
        match &mut self.follower {
            Follower::Course { pid, .. } => {
                let wanted = here.bearing_to(&self.target);
                pid.update(unwrapped + wrap_degrees(wanted - chi), unwrapped, dt)
            }
            Follower::Azimuth { hold, .. } => {
                hold.target = self.target.azimuth;
                hold.input(here.azimuth, dt)
            }
        }
    }

    /// Starts again: forgets the progress, the course and the controller's
    /// state (the path and gains stay).
    pub fn reset(&mut self) {
        self.progress = 0.0;
        self.joined = 0.0;
        self.course = None;
        match &mut self.follower {
            Follower::Course { pid, .. } => pid.reset(),
            Follower::Azimuth { hold, .. } => hold.pid.reset(),
        }
        self.target = self.path.point(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eight() -> FigureEight {
        FigureEight {
            centre: WindowPoint {
                azimuth: 0.0,
                elevation: 40.0,
            },
            width: 60.0,
            height: 20.0,
        }
    }

    #[test]
    fn the_path_crosses_its_centre_down_and_turns_up_at_its_ends() {
        let p = eight();
        assert!(p.point(0.0).distance(&p.centre) < 1e-9);
        assert!(p.point(PI).distance(&p.centre) < 1e-9);
        let left = p.point(PI / 2.0);
        assert!((left.azimuth + 30.0).abs() < 1e-9 && (left.elevation - 40.0).abs() < 1e-9);
        // Just after 0 it goes down and left; just after pi/2, up.
        let a = p.point(1e-3);
        assert!(a.azimuth < 0.0 && a.elevation < 40.0);
        assert!(p.point(PI / 2.0 + 1e-3).elevation > 40.0);
        // Bearings on the window: down-left from the centre.
        let b = p.centre.bearing_to(&a);
        assert!(b < -90.0 && b > -180.0, "{b}");
    }

    #[test]
    fn window_points_and_distances_match_hand_values() {
        let wind = Vector3::x();
        // 30 m at 45 deg elevation, 30 deg to the right (toward wind x Y = z).
        let (a, e) = (30f64.to_radians(), 45f64.to_radians());
        let tether = 30.0 * Vector3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin());
        let p = WindowPoint::of_tether(&tether, &wind);
        assert!((p.azimuth - 30.0).abs() < 1e-9 && (p.elevation - 45.0).abs() < 1e-9);
        // Along the ground (elevation 0) azimuths differ by their angle; up
        // a meridian, elevations by theirs; the zenith is 90 from the ground.
        let g = |az: f64, el: f64| WindowPoint {
            azimuth: az,
            elevation: el,
        };
        assert!((g(-10.0, 0.0).distance(&g(25.0, 0.0)) - 35.0).abs() < 1e-9);
        assert!((g(12.0, 20.0).distance(&g(12.0, 65.0)) - 45.0).abs() < 1e-9);
        assert!((g(0.0, 90.0).distance(&g(70.0, 0.0)) - 90.0).abs() < 1e-9);
        // The axes are unit, perpendicular to the tether and to each other;
        // a small step along them moves the point as they say.
        let (right, up) = p.axes(&wind);
        let t = tether.normalize();
        for v in [right, up] {
            assert!((v.norm() - 1.0).abs() < 1e-12 && v.dot(&t).abs() < 1e-12);
        }
        assert!(right.dot(&up).abs() < 1e-12);
        let moved = WindowPoint::of_tether(&(tether + 0.01 * right), &wind);
        assert!(moved.azimuth > p.azimuth && (moved.elevation - p.elevation).abs() < 1e-5);
        let moved = WindowPoint::of_tether(&(tether + 0.01 * up), &wind);
        assert!(moved.elevation > p.elevation && (moved.azimuth - p.azimuth).abs() < 1e-5);
    }

    #[test]
    fn the_course_is_the_velocity_on_the_window_and_up_at_rest() {
        let wind = Vector3::x();
        let tether = Vector3::new(20.0, 20.0, 0.0);
        let (right, up) = WindowPoint::of_tether(&tether, &wind).axes(&wind);
        assert_eq!(course(&tether, &Vector3::zeros(), &wind, 1.0), 0.0);
        assert!((course(&tether, &(5.0 * right), &wind, 0.0) - 90.0).abs() < 1e-9);
        assert!((course(&tether, &(-5.0 * up), &wind, 0.0).abs() - 180.0).abs() < 1e-9);
        assert!((course(&tether, &(-3.0 * right + 3.0 * up), &wind, 0.0) + 45.0).abs() < 1e-9);
        // Moving along the tether (reeling) is no course at all.
        assert_eq!(course(&tether, &tether, &wind, 1.0), 0.0);
        assert_eq!(wrap_degrees(190.0), -170.0);
        assert_eq!(wrap_degrees(-180.0), 180.0);
        assert_eq!(wrap_degrees(-540.0), 180.0);
    }

    #[test]
    fn the_nearest_point_moves_forward_and_a_bad_path_is_named() {
        let p = eight();
        // Points on the path are found at their parameter, from just behind.
        for s in [0.3, 1.2, 2.9, 4.4, 6.0] {
            let found = p.nearest(&p.point(s), s - 0.2);
            assert!((found - s).abs() < 0.02, "{s}: {found}");
        }
        // At the crossing the search keeps to the branch it is on.
        let found = p.nearest(&p.centre, PI - 0.1);
        assert!((found - PI).abs() < 0.02, "{found}");
        assert!(p.distance(&p.point(2.0)) < 0.5);
        // Beyond the left end, the end is the nearest point.
        let (end, out) = (
            WindowPoint {
                azimuth: -30.0,
                elevation: 40.0,
            },
            WindowPoint {
                azimuth: -40.0,
                elevation: 40.0,
            },
        );
        assert!((p.distance(&out) - end.distance(&out)).abs() < 0.05);
        let bad = |f: fn(&mut FigureEight)| {
            let mut e = eight();
            f(&mut e);
            e.check().expect_err("must be refused")
        };
        assert!(eight().check().is_ok());
        assert!(bad(|e| e.width = 0.0).contains("width"));
        assert!(bad(|e| e.height = f64::NAN).contains("height"));
        assert!(bad(|e| e.centre.elevation = 8.0).contains("ground"));
        assert!(bad(|e| e.width = 200.0).contains("azimuth"));
    }

    #[test]
    fn the_grids_nearest_point_is_the_windows_nearest_to_its_spacing() {
        // Against a dense search of the same window by the haversine
        // distance: the grid's point is never farther away than the
        // distance one grid spacing moves along the path at the path's
        // fastest (a grid point lies within a spacing of the dense one,
        // inside the window), and the grid worked out once answers as the
        // path does, bit for bit.
        let p = eight();
        let grid = PathGrid::new(p);
        let spacing = TAU / GRID_POINTS as f64;
        let mut checked = 0;
        for i in 0..200 {
            let from = -3.0 + 0.173 * i as f64;
            let q = WindowPoint {
                azimuth: -35.0 + (i * 37 % 70) as f64,
                elevation: 28.0 + (i * 13 % 25) as f64,
            };
            let found = grid.nearest(&q, from);
            assert_eq!(found.to_bits(), p.nearest(&q, from).to_bits());
            assert!(found >= from - 0.1 * PI - 1e-12 && found <= from + 0.4 * PI + 1e-12);
            let dense = (0..=5000)
                .map(|k| from - 0.1 * PI + 0.5 * PI * k as f64 / 5000.0)
                .map(|s| p.point(s).distance(&q))
                .fold(f64::INFINITY, f64::min);
            let fastest = (p.width / 2.0).hypot(p.height);
            let slack = fastest * spacing + 1e-9;
            let d = p.point(found).distance(&q);
            assert!(d <= dense + slack, "{i}: {d} against {dense}");
            checked += 1;
        }
        assert_eq!(checked, 200);
        // A point that is not a number leaves the search where it started.
        let nan = WindowPoint {
            azimuth: f64::NAN,
            elevation: 40.0,
        };
        assert_eq!(grid.nearest(&nan, 1.5), 1.5);
    }

    #[test]
    fn the_paths_rate_is_its_points_distance_per_radian() {
        // Against a central difference of the haversine distance.
        let p = eight();
        for s in [0.0, 0.4, PI / 2.0, 2.2, PI, 4.0, 5.5] {
            let h = 1e-5;
            let numeric = p.point(s - h).distance(&p.point(s + h)) / (2.0 * h);
            assert!((p.rate(s) - numeric).abs() < 1e-6 * numeric, "{s}");
        }
        // At the left end it moves up at the height's pace only.
        assert!((p.rate(PI / 2.0) - 20.0).abs() < 1e-9);
    }

    /// A kite on the window that flies at `speed` degrees per second along
    /// its course and turns at `rate` degrees per second per unit input.
    fn fly_point_kite(guidance: &mut FigureEightGuidance, seconds: f64) -> (f64, f64) {
        let wind = Vector3::x();
        let (speed, rate, dt) = (15.0f64, 120.0, 0.01);
        let (mut p, mut chi) = (
            WindowPoint {
                azimuth: 5.0,
                elevation: 55.0,
            },
            0.0f64,
        );
        let mut worst_late: f64 = 0.0;
        let steps = (seconds / dt) as usize;
        for i in 0..steps {
            let (a, e) = (p.azimuth.to_radians(), p.elevation.to_radians());
            let tether = 30.0 * Vector3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin());
            let (right, up) = p.axes(&wind);
            let v = (speed.to_radians() * 30.0)
                * (right * chi.to_radians().sin() + up * chi.to_radians().cos());
            let u = guidance.input(&tether, &v, &wind, dt);
            assert!((-1.0..=1.0).contains(&u));
            chi += rate * u * dt;
            p.azimuth += speed * chi.to_radians().sin() * dt / e.cos();
            p.elevation += speed * chi.to_radians().cos() * dt;
            if i > steps / 2 {
                worst_late = worst_late.max(guidance.path.distance(&p));
            }
        }
        (guidance.loops(), worst_late)
    }

    #[test]
    fn a_point_kite_that_turns_as_it_is_told_flies_the_eight() {
        // At 15 deg/s, a kite on the path makes a loop in the path's length
        // over 15 s: in 60 s nearly as many loops as that gives (less the
        // joining), and the second half stays near the path.
        let path = eight();
        let length: f64 = (0..1000)
            .map(|i| {
                let s = TAU * i as f64 / 1000.0;
                path.point(s).distance(&path.point(s + TAU / 1000.0))
            })
            .sum();
        let on_path = 60.0 * 15.0 / length;
        let mut g = FigureEightGuidance::turning(path);
        let (loops, worst) = fly_point_kite(&mut g, 60.0);
        assert!(
            loops > 0.85 * on_path && loops < 1.05 * on_path,
            "{loops} loops of {on_path}"
        );
        assert!(worst < 4.0, "{worst} degrees off the path");
        // Reset forgets the progress.
        g.reset();
        assert_eq!(g.loops(), 0.0);
        // Bad numbers change nothing.
        let before = g.clone();
        let _ = g.input(
            &Vector3::new(f64::NAN, 1.0, 0.0),
            &Vector3::zeros(),
            &Vector3::x(),
            0.01,
        );
        assert_eq!(g, before);
        // A kite hanging still off the path moves the progress on only at
        // CREEP, however near a later point of the path is: 1 s moves it 2
        // degrees along the path, not the 30 to that point.
        let mut still = FigureEightGuidance::turning(eight());
        let p = eight().point(0.3);
        let (a, e) = (p.azimuth.to_radians(), p.elevation.to_radians());
        let on = 30.0 * Vector3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin());
        let _ = still.input(&on, &Vector3::zeros(), &Vector3::x(), 0.01);
        let joined = still.loops();
        let q = eight().point(1.0);
        let (a, e) = (q.azimuth.to_radians(), q.elevation.to_radians());
        let later = 30.0 * Vector3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin());
        for _ in 0..100 {
            let _ = still.input(&later, &Vector3::zeros(), &Vector3::x(), 0.01);
        }
        let moved = (still.loops() - joined) * TAU * eight().rate(0.3);
        assert!(moved > 1.5 && moved < 2.5, "{moved} degrees");
        assert!(
            (angular_speed(&on, &(on.cross(&Vector3::y()).normalize() * 3.0)) - 5.73).abs() < 0.01
        );
        // And so do steps that are not positive and finite.
        let tether = Vector3::new(10.0, 20.0, 1.0);
        for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
            let _ = g.input(&tether, &Vector3::x(), &Vector3::x(), dt);
            assert_eq!(g, before, "dt {dt}");
        }
    }

    #[test]
    fn a_kite_that_banks_to_an_azimuth_sweeps_the_eights_width() {
        // Full input hangs it at 40 degrees after a 2 s lag; its elevation
        // falls toward the window's sides. Following by azimuth a target
        // that goes round in 20 s, it reaches both ends of a 40-degree eight
        // and does not overshoot them far.
        let path = FigureEight {
            centre: WindowPoint {
                azimuth: 0.0,
                elevation: 60.0,
            },
            width: 40.0,
            height: 10.0,
        };
        let hold = AngleHold::tuned(0.0, 40.0, 0.2, 2.0);
        let mut g = FigureEightGuidance::banking(path, hold, 20.0, 0.05);
        let (wind, dt) = (Vector3::x(), 0.01);
        let (mut az, mut last_az, mut reach) = (0.0f64, 0.0f64, (0.0f64, 0.0f64));
        for i in 0..20_000 {
            let el = (65.0 - 0.01 * az * az).to_radians();
            let a = az.to_radians();
            let tether = 30.0 * Vector3::new(el.cos() * a.cos(), el.sin(), el.cos() * a.sin());
            let velocity = tether.cross(&Vector3::y()) * ((az - last_az) / dt).to_radians();
            let u = g.input(&tether, &velocity, &wind, dt);
            assert!((-1.0..=1.0).contains(&u));
            last_az = az;
            az += (40.0 * u - az) / 2.0 * dt;
            if i > 5000 {
                reach = (reach.0.min(az), reach.1.max(az));
            }
        }
        assert!((g.loops() - 10.0).abs() < 0.01, "{} loops", g.loops());
        assert!(reach.0 < -16.0 && reach.1 > 16.0, "{reach:?}");
        assert!(reach.0 > -30.0 && reach.1 < 30.0, "{reach:?}");
    }
}
