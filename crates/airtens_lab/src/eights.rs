//! Figure-eights on the wind window (lab command `track --figure-eight`):
//! the kite flies until `JOIN_AT`, then a [`FigureEightPilot`] flies it
//! along the path for the rest of the run, in steady wind and in gusts,
//! with both of the core's followers: by course (a PD on the course toward
//! a look-ahead point, the guidance law) and, for comparison, by azimuth
//! (an angle hold on a target paced round the path).
//!
//! Measured by the kite's own telemetry, not by the guidance, with the
//! core's [`airtens_physics::control::eight_score`]: loops completed, the
//! error against the path's point at the kite's phase and against the
//! nearest point, the share of the path's height covered on each side, the
//! turns at the ends, the crosswind speed ratio in the middle, and crashes.

use crate::experiments::{Lab, WindCase, failure};
use crate::plot::{Panel, Series, line_charts};
use crate::track::Tuning;
use airtens_physics::control::eight_score::{END_REACHED, EightScore, TrackPoint, score};
use airtens_physics::control::pid::AngleHold;
use bevy::prelude::*;
use bevy_airtens::prelude::*;
use std::fmt::Write as _;

/// When the pilot takes over, s (the kite has climbed and settled).
pub const JOIN_AT: f64 = 20.0;

/// What to fly: the path and how the azimuth follower paces it.
#[derive(Clone, Debug, PartialEq)]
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
    /// The winds to fly in.
    pub winds: Vec<WindCase>,
    /// Wind seeds from the lab's on, in every wind but the steady one.
    pub seeds: u64,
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
/// target elevation, input, airspeed)` once the pilot has taken over.
#[derive(Clone, Debug)]
pub struct EightRun {
    /// The wind.
    pub wind: WindCase,
    /// The follower.
    pub follower: FollowerKind,
    /// The wind's seed.
    pub seed: u64,
    /// The samples.
    pub samples: Vec<[f64; 7]>,
    /// When it crashed, if it did.
    pub crashed_at: Option<f64>,
    /// Why it failed (froze or went non-finite), if it did.
    pub failure: Option<String>,
}

impl EightRun {
    /// The track's measures on `path` in a mean wind of `wind_speed`, from
    /// `from` seconds on.
    pub fn score(&self, path: &FigureEight, wind_speed: f64, from: f64) -> EightScore {
        let track: Vec<TrackPoint> = self
            .samples
            .iter()
            .map(|s| TrackPoint {
                time: s[0],
                at: WindowPoint {
                    azimuth: s[1],
                    elevation: s[2],
                },
                airspeed: s[6],
                wind_speed,
            })
            .collect();
        score(&track, path, from)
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

fn fly(lab: &Lab, wind: WindCase, seed: u64, follower: FollowerKind, plan: &EightPlan) -> EightRun {
    let mut flight = lab.flight(lab.design.size, wind, plan.duration);
    flight.seed = seed;
    if let Some(t) = &mut flight.turbulence {
        t.seed = seed;
    }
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
                    s.airspeed(),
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
        seed,
        samples,
        crashed_at: record.crashed_at,
        failure: failure(
            &format!(
                "the {} follower in {} (seed {seed})",
                follower.name(),
                wind.name()
            ),
            &record,
        ),
    }
}

/// Flies both followers in each of the plan's winds (each seed of every
/// wind but the steady one) on both cores, writes `eights.csv`, `eights.md`
/// and `eights.png` (the first seed's tracks), and returns the markdown. An
/// error if the course follower (the guidance law) crashed or completed no
/// loop in any run (the azimuth follower's results are reported whatever
/// they are).
pub fn eights_study(lab: &Lab, plan: &EightPlan) -> Result<String, String> {
    plan.path.check()?;
    if plan.winds.is_empty() || plan.seeds == 0 {
        return Err("figure-eights need at least one wind and one seed".into());
    }
    let mut cases: Vec<(WindCase, u64, FollowerKind)> = Vec::new();
    for &w in &plan.winds {
        let seeds = if w == WindCase::Steady { 1 } else { plan.seeds };
        for k in 0..seeds {
            for f in [FollowerKind::Azimuth, FollowerKind::Course] {
                cases.push((w, lab.seed.wrapping_add(k), f));
            }
        }
    }
    let runs = crate::parallel::map(lab.threads, &cases, "figure-eight", |&(w, seed, f)| {
        fly(lab, w, seed, f, plan)
    });
    let mut csv = String::from(
        "wind,seed,follower,time_s,azimuth_deg,elevation_deg,target_azimuth_deg,target_elevation_deg,input,airspeed_m_s\n",
    );
    for r in &runs {
        for s in &r.samples {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{}",
                r.wind.column(),
                r.seed,
                r.follower.column(),
                s[0],
                s[1],
                s[2],
                s[3],
                s[4],
                s[5],
                s[6]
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
         one side, then the other and back. From {:.0} s on (after the first loop's period): \
         the phase error is the RMS distance to the path's point at the kite's phase (its \
         azimuth and the way it is going), the nearest-point error the RMS distance to the \
         nearest point of the path; the cover is the median share of the path's height \
         ({:.1} to {:.1} deg) the kite's elevations span on each visit to a side; the end \
         turns count the turns made climbing (the path's way) and diving at each end; the \
         speed ratio is the median airspeed over the {:.1} m/s mean wind in the middle half \
         of the width.\n\n",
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
        JOIN_AT + plan.period,
        p.centre.elevation - p.height / 2.0,
        p.centre.elevation + p.height / 2.0,
        lab.wind_speed,
    );
    let _ = writeln!(
        md,
        "| wind | seed | follower | loops | phase error (deg) | nearest-point error (deg) | cover left | cover right | end turns left (up/down) | end turns right (up/down) | speed ratio | azimuths (deg) | elevations (deg) | crashed |"
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let mut failures = Vec::new();
    for r in &runs {
        let m = r.score(&p, lab.wind_speed, JOIN_AT + plan.period);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {}/{} | {}/{} | {:.2} | {:.1} to {:.1} | {:.1} to {:.1} | {} |",
            r.wind.name(),
            r.seed,
            r.follower.name(),
            m.loops,
            m.phase_error,
            m.nearest_error,
            m.lobe_cover.0,
            m.lobe_cover.1,
            m.end_turns.0.up,
            m.end_turns.0.down,
            m.end_turns.1.up,
            m.end_turns.1.down,
            m.speed_ratio,
            m.azimuths.0,
            m.azimuths.1,
            m.elevations.0,
            m.elevations.1,
            r.crashed_at.map_or("no".into(), |t| format!("at {t:.1} s")),
        );
        failures.extend(r.failure.clone());
        if r.follower == FollowerKind::Course {
            if let Some(t) = r.crashed_at {
                failures.push(format!(
                    "{} (seed {}) by course crashed at {t:.1} s",
                    r.wind.name(),
                    r.seed
                ));
            } else if m.loops == 0 {
                failures.push(format!(
                    "{} (seed {}) by course completed no loop",
                    r.wind.name(),
                    r.seed
                ));
            }
        }
    }
    std::fs::write(lab.out.join("eights.md"), &md).map_err(|e| e.to_string())?;
    plot(lab, plan, &runs)?;
    if failures.is_empty() {
        Ok(md)
    } else {
        Err(format!("{md}\n{}", failures.join("; ")))
    }
}

/// `eights.png`: the path and the first seed's tracks on the window, a
/// panel per wind.
fn plot(lab: &Lab, plan: &EightPlan, runs: &[EightRun]) -> Result<(), String> {
    let p = plan.path;
    let outline: Vec<(f64, f64)> = (0..=360)
        .map(|i| {
            let q = p.point(std::f64::consts::TAU * f64::from(i) / 360.0);
            (q.azimuth, q.elevation)
        })
        .collect();
    let panels: Vec<Panel> = plan
        .winds
        .iter()
        .map(|&w| {
            let mut series = vec![Series {
                name: "path".into(),
                points: outline.clone(),
                marks: vec![],
            }];
            for r in runs.iter().filter(|r| r.wind == w && r.seed == lab.seed) {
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
    line_charts(&lab.out.join("eights.png"), &panels)
}
