//! What a pumping cycle costs a step (`bench --pumping`): the lab's design
//! flown through the plugin at its chosen step on one core, plain (no
//! controller, no winch), under the figure-eight pilot, and under the
//! pumping pilot on a winch, the three taking turns run by run over whole
//! cycles; each run's pumping cost against the plain run it was timed
//! beside, medians kept.

use crate::experiments::{Lab, WindCase};
use crate::power::{MACHINE, plan_at};
use crate::world::{TickCost, time_ticks};
use airtens_harness::healthy;
use bevy::prelude::*;
use bevy_airtens::prelude::*;

/// The flights the table times.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PumpingCase {
    /// Neutral steering on a fixed line.
    Plain,
    /// The figure-eight pilot on a fixed line.
    FigureEights,
    /// The pumping pilot on a winch.
    Pumping,
}

impl PumpingCase {
    /// Its name in the table.
    pub fn name(self) -> &'static str {
        match self {
            PumpingCase::Plain => "plain flight",
            PumpingCase::FigureEights => "figure-eight pilot",
            PumpingCase::Pumping => "pumping pilot and winch",
        }
    }
}

/// One row: the medians per tick and against the plain flight.
#[derive(Clone, Debug)]
pub struct PumpingCostRow {
    /// The flight.
    pub case: PumpingCase,
    /// Median costs per engine step, s.
    pub cost: TickCost,
    /// Median over the runs of the plugin's time against the plain run
    /// timed beside it.
    pub ratio: f64,
    /// The same for the whole frame.
    pub frame_ratio: f64,
    /// Whether it stayed healthy and flying.
    pub healthy: bool,
}

/// The three flights of [`PumpingCase`] in steady wind at the lab's wind
/// speed, each warmed up for `warm` s (the pilots join 5 s after the
/// launch), then `repeats` runs of `run` s each, taking turns. Also the
/// plugin's chosen step, in words, and the cycles the pumping flight
/// finished.
pub fn pumping_cost(
    lab: &Lab,
    warm: f64,
    run: f64,
    repeats: usize,
) -> (Vec<PumpingCostRow>, String, usize) {
    let cases = [
        PumpingCase::Plain,
        PumpingCase::FigureEights,
        PumpingCase::Pumping,
    ];
    let tick = airtens_harness::DEFAULT_TICK;
    let mut apps: Vec<(App, Entity)> = cases
        .iter()
        .map(|&case| {
            let f = lab.flight(lab.design.size, WindCase::Steady, 0.0);
            let (mut app, kite) = f.app();
            app.world_mut().resource_mut::<PhysicsSettings>().islands = false;
            for _ in 0..(5.0 / tick).round() as usize {
                app.update();
            }
            match case {
                PumpingCase::Plain => {}
                PumpingCase::FigureEights => {
                    let path = plan_at(lab.wind_speed).eight;
                    app.world_mut()
                        .entity_mut(kite)
                        .insert(FigureEightPilot::turning(path));
                }
                PumpingCase::Pumping => {
                    let pilot = PumpingPilot::new(plan_at(lab.wind_speed), MACHINE)
                        .expect("the lab's plan is checked");
                    app.world_mut().entity_mut(kite).insert(pilot);
                }
            }
            for _ in 0..((warm - 5.0).max(0.0) / tick).round() as usize {
                app.update();
            }
            (app, kite)
        })
        .collect();
    let ticks = ((run / tick).round() as usize).max(1);
    // Each run's costs per engine step (a tick may take more than one).
    let mut runs: Vec<Vec<TickCost>> = vec![Vec::new(); cases.len()];
    for _ in 0..repeats.max(1) {
        for (k, (app, _)) in apps.iter_mut().enumerate() {
            let before = app.world().resource::<SimulationClock>().steps;
            let c = time_ticks(app, ticks);
            let steps = app.world().resource::<SimulationClock>().steps - before;
            let per = ticks as f64 / steps.max(1) as f64;
            runs[k].push(TickCost {
                plugin: c.plugin * per,
                engine: c.engine * per,
                frame: c.frame * per,
                obstacle_contacts: c.obstacle_contacts,
            });
        }
    }
    let median = |v: Vec<f64>| crate::bench::median(v);
    // The median over runs of `part`, and of its ratio to the plain run's.
    let of = |k: usize, part: fn(&TickCost) -> f64| median(runs[k].iter().map(part).collect());
    let against_plain = |k: usize, part: fn(&TickCost) -> f64| {
        median(
            runs[k]
                .iter()
                .zip(&runs[0])
                .map(|(c, p)| part(c) / part(p))
                .collect(),
        )
    };
    let rows = apps
        .iter_mut()
        .zip(cases)
        .enumerate()
        .map(|(k, ((app, kite), case))| {
            let flying = app
                .world()
                .get::<KiteSample>(*kite)
                .is_some_and(|s| s.state == FlightState::Flying);
            PumpingCostRow {
                case,
                cost: TickCost {
                    plugin: of(k, |c| c.plugin),
                    engine: of(k, |c| c.engine),
                    frame: of(k, |c| c.frame),
                    obstacle_contacts: 0,
                },
                ratio: against_plain(k, |c| c.plugin),
                frame_ratio: against_plain(k, |c| c.frame),
                healthy: flying && healthy(app),
            }
        })
        .collect();
    let step = apps[0].0.world().resource::<SimulationClock>().step_words();
    let (app, kite) = &apps[2];
    let cycles = app
        .world()
        .get::<PumpingPilot>(*kite)
        .map_or(0, |p| p.cycle.cycles().len());
    (rows, step, cycles)
}

/// The table as markdown, and its last line: `pumping: <ratio> of a plain
/// flight's cost per step`.
pub fn pumping_cost_markdown(rows: &[PumpingCostRow]) -> String {
    let mut md = String::from(
        "| flight | plugin (us/step) | engine (us/step) | whole frame (us/step) | plugin vs plain | frame vs plain |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        md += &format!(
            "| {}{} | {:.2} | {:.2} | {:.2} | {:.3} | {:.3} |\n",
            r.case.name(),
            if r.healthy { "" } else { " (FAILED)" },
            r.cost.plugin * 1e6,
            r.cost.engine * 1e6,
            r.cost.frame * 1e6,
            r.ratio,
            r.frame_ratio,
        );
    }
    if let Some(p) = rows.iter().find(|r| r.case == PumpingCase::Pumping) {
        md += &format!(
            "\npumping: {:.3} of a plain flight's cost per step\n",
            p.ratio
        );
    }
    md
}
