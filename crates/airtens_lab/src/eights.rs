//! Figure-eights on the wind window (lab command `track --figure-eight`):
//! the kite flies until `JOIN_AT`, then a [`FigureEightPilot`] flies it
//! along the path for the rest of the run, in steady wind and in gusts,
//! with both of the core's followers: by course (a PD on the course toward
//! a look-ahead point, the guidance law) and, for comparison, by azimuth
//! (an angle hold on a target paced round the path).
//!
//! Measured by the kite's own telemetry, not by the guidance: loops
//! completed (one loop is reaching beyond three quarters of the way to one
//! end, then to the other and back: two changes of side), the path error
//! (the RMS distance on the window from the kite to the nearest point of
//! the path, after the first loop's period), and crashes.

use crate::experiments::{Lab, WindCase, failure};
use crate::plot::{Panel, Series, line_charts};
use crate::track::Tuning;
use airtens_physics::control::pid::AngleHold;
use bevy::prelude::*;
use bevy_airtens::prelude::*;
use std::fmt::Write as _;

/// When the pilot takes over, s (the kite has climbed and settled).
pub const JOIN_AT: f64 = 20.0;
/// How far out an end counts as reached, as a share of the half width.
pub const END_REACHED: f64 = 0.75;

/// What to fly: the path and how the azimuth follower paces it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EightPlan {
    /// The path.
    pub path: FigureEight,
    /// Seconds per loop of the azimuth follower's target.
    pub period: f64,
    /// How far ahead the azimuth follower aims, in loops.
    pub look_ahead: f64,
    /// The azimuth follower's hold tuning.
    pub tuning: Tuning,
    /// Seconds flown in all.
    pub duration: f64,
}

/// How a run steered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FollowerKind {
    /// An angle hold on a paced target's azimuth.
    Azimuth,
    /// A PD on the course.
    Course,
}

impl FollowerKind {
    fn name(self) -> &'static str {
        match self {
            FollowerKind::Azimuth => "by azimuth",
            FollowerKind::Course => "by course",
        }
    }
    fn column(self) -> &'static str {
        match self {
            FollowerKind::Azimuth => "azimuth",
            FollowerKind::Course => "course",
        }
    }
}

/// One flight: every tick's `(t, azimuth, elevation, target azimuth,
/// target elevation, input)` once the pilot has taken over.
#[derive(Clone, Debug)]
pub struct EightRun {
    /// The wind.
    pub wind: WindCase,
    /// The follower.
    pub follower: FollowerKind,
    /// The samples.
    pub samples: Vec<[f64; 6]>,
    /// When it crashed, if it did.
    pub crashed_at: Option<f64>,
    /// Why it failed (froze or went non-finite), if it did.
    pub failure: Option<String>,
}

/// A run's measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EightMeasures {
    /// Loops the kite completed.
    pub loops: u32,
    /// RMS distance from the path, degrees.
    pub path_error: f64,
    /// Largest azimuth reached each way, degrees.
    pub reach: (f64, f64),
    /// Lowest and highest elevation once on the path (from the time the
    /// path error is taken), degrees: the path spans the centre's
    /// elevation plus and minus half its height.
    pub elevations: (f64, f64),
}

/// Loops completed by a kite whose azimuths are `azimuths`: each time it
/// reaches an end past `END_REACHED` of the half width after having
/// reached the other, half a loop.
pub fn loops_completed(azimuths: impl IntoIterator<Item = f64>, path: &FigureEight) -> u32 {
    let half = END_REACHED * path.width / 2.0;
    let mut last_end: Option<bool> = None;
    let mut halves = 0;
    for a in azimuths {
        let end = if a < path.centre.azimuth - half {
            Some(false)
        } else if a > path.centre.azimuth + half {
            Some(true)
        } else {
            None
        };
        if let Some(end) = end {
            if last_end.is_some_and(|l| l != end) {
                halves += 1;
            }
            last_end = Some(end);
        }
    }
    halves / 2
}

/// The measures of `samples` on `path`, the path error taken from `from`
/// seconds on.
pub fn measure(samples: &[[f64; 6]], path: &FigureEight, from: f64) -> EightMeasures {
    let loops = loops_completed(samples.iter().map(|s| s[1]), path);
    let late: Vec<&[f64; 6]> = samples.iter().filter(|s| s[0] >= from).collect();
    // No samples (a crash before `from`) measure as NaN, not as zero.
    let path_error = if late.is_empty() {
        f64::NAN
    } else {
        let squares = late.iter().map(|s| {
            let d = path.distance(&WindowPoint {
                azimuth: s[1],
                elevation: s[2],
            });
            d * d
        });
        (squares.sum::<f64>() / late.len() as f64).sqrt()
    };
    EightMeasures {
        loops,
        path_error,
        reach: range(samples.iter().map(|s| s[1])),
        elevations: range(late.iter().map(|s| s[2])),
    }
}

/// The smallest and largest of `values`, NaN for none.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |r, v| {
        (r.0.min(v), r.1.max(v))
    });
    if lo > hi {
        (f64::NAN, f64::NAN)
    } else {
        (lo, hi)
    }
}

fn pilot(plan: &EightPlan, follower: FollowerKind) -> FigureEightPilot {
    match follower {
        FollowerKind::Azimuth => FigureEightPilot::banking(
            plan.path,
            AngleHold::tuned(
                0.0,
                plan.tuning.authority,
                plan.tuning.delay,
                plan.tuning.lag,
            ),
            plan.period,
            plan.look_ahead,
        ),
        FollowerKind::Course => FigureEightPilot::turning(plan.path),
    }
}

fn fly(lab: &Lab, wind: WindCase, follower: FollowerKind, plan: &EightPlan) -> EightRun {
    let flight = lab.flight(lab.design.size, wind, plan.duration);
    // About ten samples a second.
    let every = ((0.1 / flight.tick).round() as usize).max(1);
    let mut samples = Vec::new();
    let mut joined = false;
    let record = flight.run_piloted(
        |world, kite, t| {
            if !joined && t >= JOIN_AT {
                world.entity_mut(kite).insert(pilot(plan, follower));
                joined = true;
            }
        },
        |world, kite, i, s| {
            let target = world.get::<FigureEightPilot>(kite).map(|p| p.0.target());
            if let (Some(target), 0) = (target, i % every) {
                samples.push([
                    s.time,
                    s.steering_angle,
                    s.elevation,
                    target.azimuth,
                    target.elevation,
                    s.steering_input,
                ]);
            }
            // A crashed kite flies no more eights.
            !matches!(s.state, FlightState::Crashed { .. })
        },
        |_| {},
    );
    EightRun {
        wind,
        follower,
        samples,
        crashed_at: record.crashed_at,
        failure: failure(
            &format!("the {} follower in {}", follower.name(), wind.name()),
            &record,
        ),
    }
}

/// Flies both followers in steady wind and gusts on both cores, writes
/// `eights.csv`, `eights.md` and `eights.png`, and returns the markdown.
/// An error if the course follower (the guidance law) crashed or completed
/// no loop in either wind (the azimuth follower's results are reported
/// whatever they are).
pub fn eights_study(lab: &Lab, plan: &EightPlan) -> Result<String, String> {
    plan.path.check()?;
    let cases: Vec<(WindCase, FollowerKind)> = [WindCase::Steady, WindCase::Gusts]
        .into_iter()
        .flat_map(|w| [(w, FollowerKind::Azimuth), (w, FollowerKind::Course)])
        .collect();
    let runs = crate::parallel::map(lab.threads, &cases, "figure-eight", |&(w, f)| {
        fly(lab, w, f, plan)
    });
    let mut csv = String::from(
        "wind,follower,time_s,azimuth_deg,elevation_deg,target_azimuth_deg,target_elevation_deg,input\n",
    );
    for r in &runs {
        for s in &r.samples {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{}",
                r.wind.column(),
                r.follower.column(),
                s[0],
                s[1],
                s[2],
                s[3],
                s[4],
                s[5]
            );
        }
    }
    std::fs::write(lab.out.join("eights.csv"), csv).map_err(|e| e.to_string())?;
    let p = plan.path;
    let minutes = (plan.duration - JOIN_AT) / 60.0;
    let mut md = format!(
        "Figure-eight centred at {:.1} deg azimuth, {:.1} deg elevation, {:.1} deg wide and \
         {:.1} deg high, flown for {minutes:.1} min from {JOIN_AT} s. By azimuth: a target \
         round the path every {:.1} s, aimed {:.2} loops ahead, held by a PI tuned for \
         {:.1} deg at full input, {:.1} s delay, {:.1} s lag. By course: a PD on the course \
         error (full input at 40 deg). A loop: reaching past {:.0} % of the half width on \
         one side, then the other and back. Path error: RMS distance to the path after the first \
         {:.0} s, when the kite's elevations are taken too (the path spans {:.1} to {:.1}).\n\n",
        p.centre.azimuth,
        p.centre.elevation,
        p.width,
        p.height,
        plan.period,
        plan.look_ahead,
        plan.tuning.authority,
        plan.tuning.delay,
        plan.tuning.lag,
        100.0 * END_REACHED,
        plan.period,
        p.centre.elevation - p.height / 2.0,
        p.centre.elevation + p.height / 2.0,
    );
    let _ = writeln!(
        md,
        "| wind | follower | loops | path error (deg) | azimuth reached (deg) | elevations (deg) | crashed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    let mut failures = Vec::new();
    for r in &runs {
        let m = measure(&r.samples, &p, JOIN_AT + plan.period);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {:.1} to {:.1} | {:.1} to {:.1} | {} |",
            r.wind.name(),
            r.follower.name(),
            m.loops,
            m.path_error,
            m.reach.0,
            m.reach.1,
            m.elevations.0,
            m.elevations.1,
            r.crashed_at.map_or("no".into(), |t| format!("at {t:.1} s")),
        );
        failures.extend(r.failure.clone());
        if r.follower == FollowerKind::Course {
            if let Some(t) = r.crashed_at {
                failures.push(format!("{} by course crashed at {t:.1} s", r.wind.name()));
            } else if m.loops == 0 {
                failures.push(format!("{} by course completed no loop", r.wind.name()));
            }
        }
    }
    std::fs::write(lab.out.join("eights.md"), &md).map_err(|e| e.to_string())?;
    let outline: Vec<(f64, f64)> = (0..=360)
        .map(|i| {
            let q = p.point(std::f64::consts::TAU * f64::from(i) / 360.0);
            (q.azimuth, q.elevation)
        })
        .collect();
    let panels: Vec<Panel> = [WindCase::Steady, WindCase::Gusts]
        .iter()
        .map(|&w| {
            let mut series = vec![Series {
                name: "path".into(),
                points: outline.clone(),
                marks: vec![],
            }];
            for r in runs.iter().filter(|r| r.wind == w) {
                series.push(Series {
                    name: format!("kite, {}", r.follower.name()),
                    points: r.samples.iter().map(|s| (s[1], s[2])).collect(),
                    marks: r
                        .crashed_at
                        .and(r.samples.last())
                        .map(|s| vec![(s[1], s[2])])
                        .unwrap_or_default(),
                });
            }
            Panel {
                title: format!("figure-eight on the wind window, {}", w.name()),
                x_label: "azimuth (deg)".into(),
                y_label: "elevation (deg)".into(),
                series,
            }
        })
        .collect();
    line_charts(&lab.out.join("eights.png"), &panels)?;
    if failures.is_empty() {
        Ok(md)
    } else {
        Err(format!("{md}\n{}", failures.join("; ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path() -> FigureEight {
        FigureEight {
            centre: WindowPoint {
                azimuth: 0.0,
                elevation: 60.0,
            },
            width: 40.0,
            height: 10.0,
        }
    }

    #[test]
    fn loops_count_when_both_ends_are_reached_in_turn() {
        // A sweep of +-20 deg with a 10 s period, 55 s long: the kite
        // passes an end every 5 s, 11 ends, so 10 changes of side and 5 loops.
        let sweep = |amplitude: f64| {
            (0..5500).map(move |i| amplitude * (std::f64::consts::TAU * i as f64 / 1000.0).sin())
        };
        assert_eq!(loops_completed(sweep(20.0), &path()), 5);
        // Short of three quarters of the half width (15 deg) is no loop.
        assert_eq!(loops_completed(sweep(14.0), &path()), 0);
        // A kite on the path has no path error; one 5 deg above its top
        // (at the crossing, 5 deg above the centre, nearer the path's
        // other points) is less than 5 deg off.
        let p = path();
        let on: Vec<[f64; 6]> = (0..100)
            .map(|i| {
                let q = p.point(0.0628 * f64::from(i));
                [f64::from(i), q.azimuth, q.elevation, 0.0, 0.0, 0.0]
            })
            .collect();
        let m = measure(&on, &p, 0.0);
        assert!(m.path_error < 0.05, "{m:?}");
        let above = [[0.0, 0.0, 65.0, 0.0, 0.0, 0.0]];
        let m = measure(&above, &p, 0.0);
        assert!(m.path_error > 2.0 && m.path_error <= 5.0, "{m:?}");
        // Nothing after `from` is no measure, not a perfect one.
        let m = measure(&above, &p, 10.0);
        assert!(m.path_error.is_nan() && m.elevations.0.is_nan(), "{m:?}");
        assert_eq!(m.reach, (0.0, 0.0));
    }
}
