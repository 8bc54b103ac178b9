//! The game's world benchmark (`airtens_lab bench --world`): the reference
//! kite through the plugin at its default settings on one core, alone and
//! then with what a game adds around it (a 30-segment line, IEC turbulence
//! with shear, 100 static obstacles), timed as the plugin's systems cost a
//! tick; each world's steady turn against a 1 ms run of the same world.

use crate::experiments::{Lab, WindCase};
use airtens_harness::{DEFAULT_TICK, Steady, healthy};
use airtens_physics::wind::{Intensity, Shear, TurbulenceSpec};
use bevy::prelude::*;
use bevy_airtens::prelude::*;
use bevy_airtens::{Obstacle, ObstacleContact, ObstacleShape, PhysicsTimings};
use std::time::Instant;

/// Nodes per rod of the world's kite.
pub const WORLD_NODES: usize = 20;
/// Segments of the world's line.
pub const WORLD_SEGMENTS: usize = 30;
/// Static obstacles in the world.
pub const WORLD_OBSTACLES: usize = 100;
/// Turbulence intensity of the world's wind (the wind table's: mild enough
/// that the kite flies the whole turn; a lookup costs the same at any).
pub const WORLD_TURBULENCE_INTENSITY: f64 = crate::bench::BENCH_TURBULENCE_INTENSITY;
/// The step of the reference run each world is compared with, s.
pub const REFERENCE_STEP: f64 = 1e-3;

/// What one row of the world table puts around the kite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldCase {
    /// The row's name.
    pub name: &'static str,
    /// A [`WORLD_SEGMENTS`]-segment line that sags and drags (else the
    /// one-segment massless tether).
    pub line: bool,
    /// IEC turbulence at [`WORLD_TURBULENCE_INTENSITY`] with power-law shear
    /// (else steady, uniform wind).
    pub turbulence: bool,
    /// Static obstacles on the ground around the kite, none in its way.
    pub obstacles: usize,
}

/// The table's rows, each adding one thing to the one before: the plain
/// kite, its line, the wind, the obstacles (the last is the whole world).
pub fn world_cases() -> [WorldCase; 4] {
    let plain = WorldCase {
        name: "plain kite",
        line: false,
        turbulence: false,
        obstacles: 0,
    };
    let line = WorldCase {
        name: "+ 30-segment line",
        line: true,
        ..plain
    };
    let wind = WorldCase {
        name: "+ IEC turbulence and shear",
        turbulence: true,
        ..line
    };
    let world = WorldCase {
        name: "+ 100 static obstacles",
        obstacles: WORLD_OBSTACLES,
        ..wind
    };
    [plain, line, wind, world]
}

/// Where the `k`-th obstacle stands: a grid 6 m apart around the anchor,
/// leaving clear the strip the line and the kite fly over (downwind, +x,
/// within 5 m of the wind's axis).
fn obstacle_placement(k: usize) -> Transform {
    let cells = (-6..6).flat_map(|i| (-6..6).map(move |j| (i, j)));
    let clear = cells
        .map(|(i, j)| (6.0 * i as f32 + 3.0, 6.0 * j as f32 + 3.0))
        .filter(|&(x, z)| !(z.abs() < 5.0 && x > -3.0));
    let (x, z) = clear.cycle().nth(k).expect("the grid is not empty");
    Transform::from_xyz(x, 2.0, z)
}

/// The world of `case` with full right input from launch, in steps of
/// `step` at Bevy's default 64 Hz tick, on one core (single-threaded
/// schedules, no islands): the app and the kite.
pub fn world_app(lab: &Lab, case: WorldCase, step: StepMode) -> (App, Entity) {
    let mut lab = Lab {
        nodes: WORLD_NODES,
        dt: None,
        integrator: airtens_physics::sim::Integrator::ImplicitRods,
        ..lab.clone()
    };
    if case.line {
        lab.design = crate::bench::line_design(&lab, WORLD_SEGMENTS);
    }
    let wind = if case.turbulence {
        lab.shear = Shear::PowerLaw {
            exponent: 0.2,
            reference_height: 25.0,
        };
        lab.turbulence = TurbulenceSpec {
            intensity: Intensity::Given(WORLD_TURBULENCE_INTENSITY),
            ..lab.turbulence
        };
        WindCase::Turbulence
    } else {
        lab.shear = Shear::Uniform;
        WindCase::Steady
    };
    let mut f = lab.flight(lab.design.size, wind, 0.0);
    f.tick = DEFAULT_TICK;
    f.step = step;
    let (mut app, kite) = f.app();
    app.world_mut().resource_mut::<PhysicsSettings>().islands = false;
    app.world_mut()
        .get_mut::<KiteSteering>(kite)
        .expect("the flight's kite steers")
        .input = 1.0;
    let shapes = [
        ObstacleShape::Cylinder {
            radius: 0.1,
            half_length: 2.0,
        },
        ObstacleShape::cuboid(bevy::math::DVec3::new(0.5, 2.0, 0.5)),
    ];
    for k in 0..case.obstacles {
        app.world_mut()
            .spawn((Obstacle::new(shapes[k % 2].clone()), obstacle_placement(k)));
    }
    (app, kite)
}

/// One timing run's means per tick, s.
#[derive(Clone, Copy, Debug, Default)]
pub struct TickCost {
    /// The plugin's systems ([`PhysicsTimings::plugin_seconds`]).
    pub plugin: f64,
    /// The engine's step alone ([`PhysicsTimings::step_seconds`]).
    pub engine: f64,
    /// The whole `App::update` (Bevy's own frame included).
    pub frame: f64,
    /// Obstacle contacts over the run (the worlds' obstacles stand clear of
    /// the kite and its line: any contact means the table timed something
    /// else).
    pub obstacle_contacts: usize,
}

/// Runs `ticks` ticks and returns their mean costs.
pub fn time_ticks(app: &mut App, ticks: usize) -> TickCost {
    let mut sum = TickCost::default();
    for _ in 0..ticks {
        let start = Instant::now();
        app.update();
        sum.frame += start.elapsed().as_secs_f64();
        let t = app.world().resource::<PhysicsTimings>();
        sum.plugin += t.plugin_seconds;
        sum.engine += t.step_seconds;
        sum.obstacle_contacts += app
            .world()
            .resource::<Messages<ObstacleContact>>()
            .iter_current_update_messages()
            .len();
    }
    let n = ticks.max(1) as f64;
    TickCost {
        plugin: sum.plugin / n,
        engine: sum.engine / n,
        frame: sum.frame / n,
        obstacle_contacts: sum.obstacle_contacts,
    }
}

/// The turn after `seconds` of full right input: the mean steering angle
/// and tether tension over the last third (`None` if the kite did not fly
/// to the end).
pub fn steady_turn_of(app: &mut App, kite: Entity, seconds: f64) -> Option<Steady> {
    let (mut angle, mut tension, mut count) = (0.0, 0.0, 0usize);
    let ticks = (seconds / DEFAULT_TICK).ceil() as usize;
    for i in 0..ticks {
        app.update();
        if 3 * i >= 2 * ticks {
            let s = app.world().get::<KiteSample>(kite)?;
            if s.state != FlightState::Flying {
                return None;
            }
            angle += s.steering_angle;
            tension += s.tether_tension;
            count += 1;
        }
    }
    (count > 0 && healthy(app)).then(|| Steady {
        angle: angle / count as f64,
        tension: tension / count as f64,
    })
}

/// One row of the world table.
#[derive(Clone, Debug)]
pub struct WorldRow {
    /// What the world holds.
    pub case: WorldCase,
    /// The step the plugin chose, s, and why, in words.
    pub step: (f64, String),
    /// Medians over the timing runs, s per tick.
    pub cost: TickCost,
    /// Whether the timed world stayed healthy.
    pub healthy: bool,
    /// The steady turn at the chosen step.
    pub turn: Option<Steady>,
    /// The steady turn of the same world at [`REFERENCE_STEP`].
    pub reference: Option<Steady>,
}

impl WorldRow {
    /// Simulated seconds per wall second of the plugin's systems.
    pub fn real_time_factor(&self) -> f64 {
        DEFAULT_TICK / self.cost.plugin
    }

    /// The turn's relative changes against the reference, `(angle,
    /// tension)`, when both flew.
    pub fn turn_change(&self) -> Option<(f64, f64)> {
        let (t, r) = (self.turn?, self.reference?);
        Some((t.angle / r.angle - 1.0, t.tension / r.tension - 1.0))
    }
}

/// Times every world of [`world_cases`]: each warmed up for `warm_seconds`,
/// then `repeats` runs of `run_seconds`, the worlds taking turns run by run
/// so that the machine's noise falls on all alike (medians kept); then each
/// world's turn over `turn_seconds` at the chosen step and at
/// [`REFERENCE_STEP`].
pub fn world_table(
    lab: &Lab,
    (warm_seconds, run_seconds, repeats): (f64, f64, usize),
    turn_seconds: f64,
    mut progress: impl FnMut(&str),
) -> Vec<WorldRow> {
    let cases = world_cases();
    let warm = (warm_seconds / DEFAULT_TICK).ceil() as usize;
    let ticks = ((run_seconds / DEFAULT_TICK).ceil() as usize).max(1);
    let mut apps: Vec<(App, Entity)> = cases
        .iter()
        .map(|&case| {
            progress(&format!("building {}", case.name));
            let (mut app, kite) = world_app(lab, case, StepMode::default());
            for _ in 0..warm {
                app.update();
            }
            (app, kite)
        })
        .collect();
    let mut runs = vec![Vec::new(); cases.len()];
    for r in 0..repeats.max(1) {
        progress(&format!("timing run {} of {}", r + 1, repeats.max(1)));
        for (k, (app, _)) in apps.iter_mut().enumerate() {
            runs[k].push(time_ticks(app, ticks));
        }
    }
    let median_of = |runs: &[TickCost], part: fn(&TickCost) -> f64| {
        crate::stats::median(&runs.iter().map(part).collect::<Vec<_>>()).unwrap_or(f64::NAN)
    };
    cases
        .iter()
        .zip(apps.iter_mut())
        .zip(&runs)
        .map(|((&case, (app, _)), runs)| {
            let clock = app.world().resource::<SimulationClock>();
            let step = (clock.dt, clock.step_words());
            let fine = healthy(app);
            progress(&format!("turning {}", case.name));
            let (mut a, kite) = world_app(lab, case, StepMode::default());
            let turn = steady_turn_of(&mut a, kite, turn_seconds);
            let (mut a, kite) = world_app(lab, case, StepMode::Fixed(REFERENCE_STEP));
            let reference = steady_turn_of(&mut a, kite, turn_seconds);
            WorldRow {
                case,
                step,
                cost: TickCost {
                    plugin: median_of(runs, |c| c.plugin),
                    engine: median_of(runs, |c| c.engine),
                    frame: median_of(runs, |c| c.frame),
                    obstacle_contacts: runs.iter().map(|c| c.obstacle_contacts).sum(),
                },
                healthy: fine,
                turn,
                reference,
            }
        })
        .collect()
}

/// The world table as markdown.
pub fn world_markdown(rows: &[WorldRow]) -> String {
    let mut md = String::from(
        "| world | step | plugin us/tick | plugin RTF | engine us/tick | whole frame us/tick | frame RTF | steering angle (deg) vs 1 ms | tether tension (N) vs 1 ms |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let turn = |get: fn(&Steady) -> f64, digits: usize, unit: &str| match (r.turn, r.reference)
        {
            (Some(t), Some(f)) => format!(
                "{:.digits$} vs {:.digits$} ({:+.digits$} {unit}, {:+.2}%)",
                get(&t),
                get(&f),
                get(&t) - get(&f),
                100.0 * (get(&t) / get(&f) - 1.0)
            ),
            (Some(t), None) => format!("{:.digits$} (1 ms run failed)", get(&t)),
            (None, _) => "did not fly".to_owned(),
        };
        md += &format!(
            "| {}{} | {} | {:.2} | {:.0}x | {:.2} | {:.2} | {:.0}x | {} | {} |\n",
            r.case.name,
            match (r.healthy, r.cost.obstacle_contacts) {
                (true, 0) => String::new(),
                (true, n) => format!(" ({n} obstacle contacts)"),
                (false, _) => " (went unhealthy)".to_owned(),
            },
            r.step.1,
            r.cost.plugin * 1e6,
            r.real_time_factor(),
            r.cost.engine * 1e6,
            r.cost.frame * 1e6,
            DEFAULT_TICK / r.cost.frame,
            turn(|s| s.angle, 3, "deg"),
            turn(|s| s.tension, 2, "N"),
        );
    }
    md
}

/// The command's last line for the whole world (the table's last row):
/// `world: <factor>x real time at dt <step> ms`.
pub fn world_line(rows: &[WorldRow]) -> Option<String> {
    let r = rows.last()?;
    Some(format!(
        "world: {:.0}x real time at dt {:.3} ms",
        r.real_time_factor(),
        r.step.0 * 1e3
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_obstacles_stand_apart_and_clear_of_the_line() {
        let at: Vec<Vec3> = (0..WORLD_OBSTACLES)
            .map(|k| obstacle_placement(k).translation)
            .collect();
        for (k, a) in at.iter().enumerate() {
            assert!(
                !(a.z.abs() < 5.0 && a.x > -3.0),
                "obstacle {k} at {a} is in the line's strip"
            );
            for b in &at[..k] {
                assert!(a.distance(*b) > 5.0, "obstacles at {a} and {b} overlap");
            }
        }
    }
}
