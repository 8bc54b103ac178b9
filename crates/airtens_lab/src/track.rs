//! The steering-angle hold's step response (lab command `track`): the kite
//! flies until `STEP_AT`, is asked for `target` degrees until `BACK_AT`, then
//! for 0 again until `END`. Closed loop: [`SteeringAngleHold`] (a PI from
//! the core's `AngleHold::tuned`). Open loop, for comparison: full input
//! toward the target for the same interval. In steady wind and in gusts.
//! For each step: the rise time (10% to 90% of the step), the overshoot
//! (beyond the new target, as a share of the step) and the steady error
//! (the mean distance from the target over the step's last 10 s).

use crate::experiments::{Lab, WindCase, failure};
use crate::plot::{Panel, Series, line_charts};
use bevy::prelude::*;
use bevy_airtens::prelude::*;
use std::fmt::Write as _;

/// When the target steps from 0, s (the kite has climbed and settled).
pub const STEP_AT: f64 = 20.0;
/// When it steps back to 0, s.
pub const BACK_AT: f64 = 60.0;
/// The end of the flight, s.
pub const END: f64 = 100.0;
/// The last seconds of each step over which the steady error is taken.
pub const STEADY_SECONDS: f64 = 10.0;

/// The hold's tuning: what an open-loop step of the kite shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tuning {
    /// Steady angle at full input, degrees.
    pub authority: f64,
    /// Dead time, s.
    pub delay: f64,
    /// Time constant after it, s.
    pub lag: f64,
}

/// One flight: its wind, whether the hold steered, and every tick's
/// (time, target, angle, input).
#[derive(Clone, Debug)]
pub struct TrackRun {
    /// The wind.
    pub wind: WindCase,
    /// Closed loop (the hold) or open loop (full input).
    pub closed: bool,
    /// `(t, target, angle, input)` every tick.
    pub samples: Vec<[f64; 4]>,
    /// When it crashed, if it did.
    pub crashed_at: Option<f64>,
    /// Why it failed (froze or went non-finite), if it did.
    pub failure: Option<String>,
}

/// A step's measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepMeasures {
    /// From 10% to 90% of the step, s (`None` if it never got there).
    pub rise_time: Option<f64>,
    /// Beyond the new target, as a share of the step.
    pub overshoot: f64,
    /// Mean |angle - target| over the step's last `STEADY_SECONDS`, degrees.
    pub steady_error: f64,
}

/// The target at `t` for a step of `target` degrees.
pub fn target_at(t: f64, target: f64) -> f64 {
    if (STEP_AT..BACK_AT).contains(&t) {
        target
    } else {
        0.0
    }
}

fn fly(lab: &Lab, wind: WindCase, closed: bool, target: f64, tuning: Tuning) -> TrackRun {
    let flight = lab.flight(lab.design.size, wind, END);
    // The target of the tick flown now (set before it, read after it).
    let goal = std::cell::Cell::new(0.0);
    let mut samples = Vec::new();
    let mut started = false;
    let record = flight.run_piloted(
        |world, kite, t| {
            if closed && !started {
                world.entity_mut(kite).insert(SteeringAngleHold::tuned(
                    0.0,
                    tuning.authority,
                    tuning.delay,
                    tuning.lag,
                ));
                started = true;
            }
            goal.set(target_at(t, target));
            if closed {
                if let Some(mut hold) = world.get_mut::<SteeringAngleHold>(kite) {
                    hold.0.target = goal.get();
                }
            } else if let Some(mut steering) = world.get_mut::<KiteSteering>(kite) {
                steering.input = goal.get().signum() * f64::from(u8::from(goal.get() != 0.0));
            }
        },
        |_, _, _, s| {
            samples.push([s.time, goal.get(), s.steering_angle, s.steering_input]);
            true
        },
        |_| {},
    );
    TrackRun {
        wind,
        closed,
        samples,
        crashed_at: record.crashed_at,
        failure: failure(
            &format!(
                "the {} flight in {}",
                if closed {
                    "angle hold's"
                } else {
                    "open loop's"
                },
                wind.name()
            ),
            &record,
        ),
    }
}

/// The measures of the step from `from` to `to` degrees between `start`
/// and `end` seconds.
pub fn measure(samples: &[[f64; 4]], start: f64, end: f64, from: f64, to: f64) -> StepMeasures {
    let during: Vec<&[f64; 4]> = samples
        .iter()
        .filter(|s| s[0] >= start && s[0] < end)
        .collect();
    let step = to - from;
    let share = |a: f64| (a - from) / step;
    let first = |level: f64| during.iter().find(|s| share(s[2]) >= level).map(|s| s[0]);
    let rise_time = match (first(0.1), first(0.9)) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let overshoot = during.iter().map(|s| share(s[2]) - 1.0).fold(0.0, f64::max);
    let late: Vec<f64> = during
        .iter()
        .filter(|s| s[0] >= end - STEADY_SECONDS)
        .map(|s| (s[2] - to).abs())
        .collect();
    let steady_error = late.iter().sum::<f64>() / late.len().max(1) as f64;
    StepMeasures {
        rise_time,
        overshoot,
        steady_error,
    }
}

/// Flies the four cases (steady and gusts, closed and open loop) on both
/// cores, writes `track.csv`, `track.md` and `track.png`, and returns the
/// markdown. An error if a flight crashed.
pub fn track_study(lab: &Lab, target: f64, tuning: Tuning) -> Result<String, String> {
    let cases: Vec<(WindCase, bool)> = [WindCase::Steady, WindCase::Gusts]
        .into_iter()
        .flat_map(|w| [(w, true), (w, false)])
        .collect();
    let runs = crate::parallel::map(lab.threads, &cases, "track", |&(w, closed)| {
        fly(lab, w, closed, target, tuning)
    });
    let mode = |closed: bool| {
        if closed {
            "angle hold"
        } else {
            "open loop, full input"
        }
    };
    let mut csv = String::from("wind,mode,time_s,target_deg,angle_deg,input\n");
    for r in &runs {
        for s in &r.samples {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{}",
                r.wind.column(),
                if r.closed { "hold" } else { "open" },
                s[0],
                s[1],
                s[2],
                s[3]
            );
        }
    }
    std::fs::write(lab.out.join("track.csv"), csv).map_err(|e| e.to_string())?;
    let mut md = format!(
        "Steering-angle hold: {target} degrees from {STEP_AT} s to {BACK_AT} s, then 0 until \
         {END} s; tuned for {:.1} degrees at full input, {:.1} s delay, {:.1} s lag \
         (kp {:.4} per degree, integral time {:.2} s). Open loop: full input over the same \
         interval. Steady error over each step's last {STEADY_SECONDS} s.\n\n",
        tuning.authority,
        tuning.delay,
        tuning.lag,
        airtens_physics::control::pid::AngleHold::tuned(
            0.0,
            tuning.authority,
            tuning.delay,
            tuning.lag
        )
        .pid
        .kp,
        tuning.lag.min(8.0 * tuning.delay),
    );
    let _ = writeln!(
        md,
        "| wind | steering | step | rise time (s) | overshoot | steady error (deg) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let mut crashed = Vec::new();
    for r in &runs {
        crashed.extend(r.failure.clone());
        if let Some(at) = r.crashed_at {
            crashed.push(format!(
                "{} {} crashed at {at:.1} s",
                r.wind.name(),
                mode(r.closed)
            ));
        }
        for (name, start, end, from, to) in [
            (format!("0 to {target}"), STEP_AT, BACK_AT, 0.0, target),
            (format!("{target} to 0"), BACK_AT, END, target, 0.0),
        ] {
            let m = measure(&r.samples, start, end, from, to);
            let _ = writeln!(
                md,
                "| {} | {} | {name} | {} | {:.0} % | {:.2} |",
                r.wind.name(),
                mode(r.closed),
                m.rise_time.map_or("never".into(), |t| format!("{t:.1}")),
                100.0 * m.overshoot,
                m.steady_error
            );
        }
    }
    std::fs::write(lab.out.join("track.md"), &md).map_err(|e| e.to_string())?;
    let panels: Vec<Panel> = [WindCase::Steady, WindCase::Gusts]
        .iter()
        .map(|&w| {
            let mut series = vec![Series {
                name: "target".into(),
                points: (0..=(END as usize))
                    .map(|t| (t as f64, target_at(t as f64, target)))
                    .collect(),
                marks: vec![],
            }];
            for r in runs.iter().filter(|r| r.wind == w) {
                series.push(Series {
                    name: mode(r.closed).into(),
                    points: r.samples.iter().step_by(5).map(|s| (s[0], s[2])).collect(),
                    marks: vec![],
                });
            }
            Panel {
                title: format!("steering angle step, {}", w.name()),
                x_label: "time (s)".into(),
                y_label: "steering angle (deg)".into(),
                series,
            }
        })
        .collect();
    line_charts(&lab.out.join("track.png"), &panels)?;
    if crashed.is_empty() {
        Ok(md)
    } else {
        Err(format!("{md}\n{}", crashed.join("; ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_order_step_measured_by_hand() {
        // y = 10 (1 - exp(-(t - 20) / 2)) from 20 s: 10% at 2 ln(10/9),
        // 90% at 2 ln 10, so a rise time of 2 ln 9 = 4.39 s; no overshoot;
        // at 50-60 s it is within 1e-5 of 10.
        let samples: Vec<[f64; 4]> = (0..6000)
            .map(|i| {
                let t = i as f64 * 0.01;
                let y = if t < 20.0 {
                    0.0
                } else {
                    10.0 * (1.0 - (-(t - 20.0) / 2.0).exp())
                };
                [t, 0.0, y, 0.0]
            })
            .collect();
        let m = measure(&samples, 20.0, 60.0, 0.0, 10.0);
        assert!(
            (m.rise_time.unwrap() - 2.0 * 9f64.ln()).abs() < 0.02,
            "{m:?}"
        );
        assert_eq!(m.overshoot, 0.0);
        assert!(m.steady_error < 1e-5);
        // Downward steps measure the same way.
        let down: Vec<[f64; 4]> = samples
            .iter()
            .map(|s| [s[0], 0.0, 10.0 - s[2], 0.0])
            .collect();
        let d = measure(&down, 20.0, 60.0, 10.0, 0.0);
        assert!((d.rise_time.unwrap() - m.rise_time.unwrap()).abs() < 1e-9);
    }
}
