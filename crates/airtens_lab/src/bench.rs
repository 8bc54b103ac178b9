//! The speed benchmark: time per step through the plugin and on the bare
//! engine, the largest stable step, and the accuracy each
//! configuration reaches, for the reference kite and the `bench-kite.md`
//! workload, at several rod resolutions and with either integrator.

use airtens_harness::{SUBSTEPS, Steady, Workload, bench_app, bench_engine, healthy, steady_turn};
use airtens_physics::design::KiteDesign;
use airtens_physics::sim::Integrator;
use airtens_physics::structure::presets::BenchVariant;
use airtens_physics::wind::Shear;
use bevy::prelude::*;
use bevy_airtens::prelude::*;
use std::time::Instant;

/// Wall microseconds per step through the plugin over `steps` steps.
pub fn plugin_step_cost(app: &mut App, steps: usize) -> f64 {
    let ticks = steps.div_ceil(SUBSTEPS as usize).max(1);
    let start = Instant::now();
    for _ in 0..ticks {
        app.update();
    }
    start.elapsed().as_secs_f64() * 1e6 / (ticks * SUBSTEPS as usize) as f64
}

/// Wall microseconds per step of the same flight on the bare engine
/// ([`airtens_physics::sim::Simulation::advance`], [`SUBSTEPS`] steps at a
/// time, as the plugin calls it), over `steps` steps after one warm-up
/// advance; and whether it stayed healthy.
pub fn engine_step_cost(
    workload: &Workload,
    nodes: usize,
    integrator: Integrator,
    dt: f64,
    steps: usize,
) -> (f64, bool) {
    let mut sim = bench_engine(workload, nodes, integrator, dt);
    sim.advance(u64::from(SUBSTEPS));
    let ticks = steps.div_ceil(SUBSTEPS as usize).max(1);
    let start = Instant::now();
    let mut failed = false;
    for _ in 0..ticks {
        failed |= !sim.advance(u64::from(SUBSTEPS)).errors.is_empty();
    }
    let us = start.elapsed().as_secs_f64() * 1e6 / (ticks * SUBSTEPS as usize) as f64;
    let fast = sim.particles().all(|(_, p)| {
        !p.frozen && p.position.iter().all(|c| c.is_finite()) && p.velocity.norm() < 100.0
    });
    (us, fast && !failed)
}

/// Flies `seconds` at `dt` and says whether it stayed healthy throughout.
pub fn stable_at(
    workload: &Workload,
    nodes: usize,
    integrator: Integrator,
    dt: f64,
    seconds: f64,
) -> bool {
    let mut app = bench_app(workload, nodes, integrator, dt);
    let ticks = (seconds / (dt * f64::from(SUBSTEPS))).ceil() as usize;
    for i in 0..ticks {
        app.update();
        if (i % 64 == 0 || i + 1 == ticks) && !healthy(&mut app) {
            return false;
        }
    }
    true
}

/// The largest step that flies `seconds` healthily, by bisection in log(dt)
/// between `low` (assumed stable) and `high`, to a ratio of `1.05`; `high`
/// itself if it is stable.
pub fn largest_stable_dt(
    workload: &Workload,
    nodes: usize,
    integrator: Integrator,
    (low, high): (f64, f64),
    seconds: f64,
) -> f64 {
    if stable_at(workload, nodes, integrator, high, seconds) {
        return high;
    }
    let (mut lo, mut hi) = (low, high);
    while hi / lo > 1.05 {
        let mid = (lo * hi).sqrt();
        if stable_at(workload, nodes, integrator, mid, seconds) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Median of `values` (NaN if there are none).
pub fn median(values: Vec<f64>) -> f64 {
    crate::stats::median(&values).unwrap_or(f64::NAN)
}

/// One row of the step table.
#[derive(Clone, Debug)]
pub struct StepRow {
    /// Workload name.
    pub kite: String,
    /// Integrator.
    pub integrator: Integrator,
    /// Nodes per rod.
    pub nodes: usize,
    /// Step used, s.
    pub dt: f64,
    /// The plugin's stability estimate, s.
    pub estimate: f64,
    /// Largest stable step measured, s (`None` if not measured).
    pub largest_stable: Option<f64>,
    /// Median wall microseconds per step through the plugin.
    pub plugin_us: f64,
    /// Median wall microseconds per step of the bare engine.
    pub engine_us: f64,
    /// Steady turn, if measured.
    pub steady: Option<Steady>,
    /// Whether every timing run stayed healthy to its end.
    pub healthy: bool,
}

/// What the benchmark measures.
#[derive(Clone, Debug)]
pub struct BenchPlan {
    /// The reference kite design.
    pub design: KiteDesign,
    /// Nodes per rod to time.
    pub resolutions: Vec<usize>,
    /// The implicit integrator's step, s (the same at every N).
    pub implicit_dt: f64,
    /// Explicit rows run at this fraction of the plugin's stability estimate.
    pub explicit_fraction: f64,
    /// Steps per timing run.
    pub steps: usize,
    /// Timing runs per row (the median is kept).
    pub repeats: usize,
    /// Measure the largest stable step (bisection, 10 s flights).
    pub search_stability: bool,
    /// Seconds of full right input for the accuracy flights (0: skip).
    pub accuracy_seconds: f64,
}

/// The engine's stable step for a workload, s: the smallest it gave at
/// launch and over the first 5 s of flight (the foils' damping, which sets
/// it with the implicit rods, needs the wind: at launch it is still ramping
/// up), flown at 1 ms with the implicit rods and at half the launch figure
/// with the explicit scheme.
pub fn stability_estimate(workload: &Workload, nodes: usize, integrator: Integrator) -> f64 {
    let mut sim = bench_engine(workload, nodes, integrator, 1e-4);
    sim.advance(0);
    let launch = sim.stable_dt();
    let dt = match integrator {
        Integrator::ImplicitRods => 1e-3,
        Integrator::SymplecticEuler => 0.5 * launch,
    };
    let mut sim = bench_engine(workload, nodes, integrator, dt);
    let per_quarter = (0.25 / dt).ceil() as u64;
    let mut smallest = launch;
    for _ in 0..20 {
        sim.advance(per_quarter);
        smallest = smallest.min(sim.stable_dt());
    }
    smallest
}

/// Times one configuration: medians of `repeats` runs of `steps` steps,
/// through the plugin and on the bare engine (the two alternate run by run,
/// so that the machine's noise falls on both alike), after a warm-up tick;
/// and whether every run stayed healthy.
pub fn time_configuration(
    workload: &Workload,
    nodes: usize,
    integrator: Integrator,
    dt: f64,
    steps: usize,
    repeats: usize,
) -> (f64, f64, bool) {
    let mut plugin = Vec::new();
    let mut engine = Vec::new();
    let mut all_healthy = true;
    for _ in 0..repeats {
        let mut app = bench_app(workload, nodes, integrator, dt);
        app.update();
        plugin.push(plugin_step_cost(&mut app, steps));
        all_healthy &= healthy(&mut app);
        let (us, fine) = engine_step_cost(workload, nodes, integrator, dt, steps);
        engine.push(us);
        all_healthy &= fine;
    }
    (median(plugin), median(engine), all_healthy)
}

/// Runs the step table: the reference kite and the `spec` bench kite with
/// both integrators at every resolution.
pub fn step_table(plan: &BenchPlan, mut progress: impl FnMut(&str)) -> Vec<StepRow> {
    let workloads = [
        Workload::Design(Box::new(plan.design.clone())),
        Workload::Bench(BenchVariant::Spec),
    ];
    let mut rows = Vec::new();
    for workload in &workloads {
        for integrator in [Integrator::ImplicitRods, Integrator::SymplecticEuler] {
            for &n in &plan.resolutions {
                progress(&format!("{} {integrator:?} N = {n}", workload.name()));
                let estimate = stability_estimate(workload, n, integrator);
                // Explicit instability is a fast mode (seconds show it);
                // the implicit step's limit comes from the flight, so it is
                // searched over a minute.
                let largest_stable = plan.search_stability.then(|| match integrator {
                    Integrator::ImplicitRods => {
                        largest_stable_dt(workload, n, integrator, (1e-3, 5e-2), 60.0)
                    }
                    Integrator::SymplecticEuler => largest_stable_dt(
                        workload,
                        n,
                        integrator,
                        (0.5 * estimate, 4.0 * estimate),
                        10.0,
                    ),
                });
                // The implicit rows fly the planned step unless their
                // measured limit is below it (then 0.8 of the limit).
                let dt = match (integrator, largest_stable) {
                    (Integrator::ImplicitRods, Some(limit)) => plan.implicit_dt.min(0.8 * limit),
                    (Integrator::ImplicitRods, None) => plan.implicit_dt,
                    (Integrator::SymplecticEuler, _) => plan.explicit_fraction * estimate,
                };
                let (plugin_us, engine_us, healthy) =
                    time_configuration(workload, n, integrator, dt, plan.steps, plan.repeats);
                let steady = match workload {
                    Workload::Design(d) if plan.accuracy_seconds > 0.0 => {
                        steady_turn(d, n, integrator, dt, plan.accuracy_seconds)
                    }
                    _ => None,
                };
                rows.push(StepRow {
                    kite: workload.name(),
                    integrator,
                    nodes: n,
                    dt,
                    estimate,
                    largest_stable,
                    plugin_us,
                    engine_us,
                    steady,
                    healthy,
                });
            }
        }
    }
    rows
}

/// The step table as markdown, with each steady turn against `reference`.
pub fn step_table_markdown(rows: &[StepRow], reference: Option<(usize, f64, Steady)>) -> String {
    let mut md = String::from(
        "| kite | integrator | N | dt (ms) | stable step estimate (ms) | largest stable dt (ms) | plugin us/step | plugin RTF | engine us/step | engine RTF | plugin / engine | steering angle (deg) | tether tension (N) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let integrator = match r.integrator {
            Integrator::ImplicitRods => "implicit rods",
            Integrator::SymplecticEuler => "explicit",
        };
        let stable = r
            .largest_stable
            .map_or("-".to_owned(), |s| format!("{:.4}", s * 1e3));
        let (angle, tension) = match (r.steady, reference) {
            (Some(s), Some((_, _, reference))) => (
                format!("{:.3} ({:+.3})", s.angle, s.angle - reference.angle),
                format!(
                    "{:.2} ({:+.2}%)",
                    s.tension,
                    100.0 * (s.tension / reference.tension - 1.0)
                ),
            ),
            (Some(s), None) => (format!("{:.3}", s.angle), format!("{:.2}", s.tension)),
            (None, _) => ("-".to_owned(), "-".to_owned()),
        };
        md += &format!(
            "| {} | {integrator} | {} | {:.4}{} | {:.2} | {stable} | {:.2} | {:.0}x | {:.2} | {:.0}x | {:.2} | {angle} | {tension} |\n",
            r.kite,
            r.nodes,
            r.dt * 1e3,
            if r.healthy { "" } else { " (went unhealthy)" },
            r.estimate * 1e3,
            r.plugin_us,
            r.dt * 1e6 / r.plugin_us,
            r.engine_us,
            r.dt * 1e6 / r.engine_us,
            r.plugin_us / r.engine_us,
        );
    }
    if let Some((n, dt, s)) = reference {
        md += &format!(
            "\nReference for the steady turn: N = {n}, explicit, dt = {:.4} ms: {:.3} deg, {:.2} N (in brackets: each row's difference).\n",
            dt * 1e3,
            s.angle,
            s.tension
        );
    }
    md
}

/// One row of the wind table.
#[derive(Clone, Debug)]
pub struct WindRow {
    /// What the wind is.
    pub wind: String,
    /// Median wall microseconds per step through the plugin.
    pub plugin_us: f64,
    /// Wall seconds the turbulence took to generate (once, before timing).
    pub generation_seconds: Option<f64>,
    /// Whether every timing run stayed healthy.
    pub healthy: bool,
}

/// The turbulence intensity the wind table flies in.
pub const BENCH_TURBULENCE_INTENSITY: f64 = 0.05;

/// The winds the wind table times, with the shear each flies under: every
/// model, shear alone (the per-foil sampling), turbulence alone and both.
pub fn wind_table_cases() -> Vec<(&'static str, crate::experiments::WindCase, Shear)> {
    use crate::experiments::WindCase;
    let power = Shear::PowerLaw {
        exponent: 0.2,
        reference_height: 25.0,
    };
    vec![
        ("steady", WindCase::Steady, Shear::Uniform),
        ("report noise", WindCase::Noise, Shear::Uniform),
        ("gusts", WindCase::Gusts, Shear::Uniform),
        (
            "IEC operating gust",
            WindCase::OperatingGust,
            Shear::Uniform,
        ),
        ("steady + power-law shear", WindCase::Steady, power),
        ("IEC turbulence", WindCase::Turbulence, Shear::Uniform),
        ("IEC turbulence + shear", WindCase::Turbulence, power),
    ]
}

/// Times the reference kite at `nodes` per rod and step `dt` in each wind
/// of [`wind_table_cases`] (full right input, the implicit integrator):
/// medians of `repeats` runs of `steps` steps, the winds taking turns run by
/// run; the turbulence is generated before the timing. The turbulence is
/// the lab's grid at [`BENCH_TURBULENCE_INTENSITY`], mild enough that the kite
/// flies through every run (a lookup costs the same at any intensity).
pub fn wind_table(
    lab: &crate::experiments::Lab,
    nodes: usize,
    dt: f64,
    steps: usize,
    repeats: usize,
) -> Vec<WindRow> {
    let cases = wind_table_cases();
    let mut apps: Vec<(App, Option<f64>)> = cases
        .iter()
        .map(|&(_, case, shear)| {
            let lab = crate::experiments::Lab {
                shear,
                turbulence: airtens_physics::wind::TurbulenceSpec {
                    intensity: airtens_physics::wind::Intensity::Given(BENCH_TURBULENCE_INTENSITY),
                    ..lab.turbulence
                },
                nodes,
                dt: Some(dt),
                integrator: Integrator::ImplicitRods,
                ..lab.clone()
            };
            let f = lab.flight(lab.design.size, case, 0.0);
            let (mut app, kite) = f.app();
            app.world_mut().get_mut::<KiteSteering>(kite).unwrap().input = 1.0;
            app.update();
            let generated = app
                .world()
                .resource::<PhysicsEngine>()
                .simulation()
                .wind()
                .turbulence()
                .map(|(_, field)| field.generation_seconds);
            (app, generated)
        })
        .collect();
    let mut times = vec![Vec::new(); cases.len()];
    let mut fine = vec![true; cases.len()];
    for _ in 0..repeats {
        for (k, (app, _)) in apps.iter_mut().enumerate() {
            times[k].push(plugin_step_cost(app, steps));
            fine[k] &= healthy(app);
        }
    }
    cases
        .iter()
        .zip(apps)
        .zip(times)
        .zip(fine)
        .map(|((((name, ..), (_, generated)), t), healthy)| WindRow {
            wind: name.to_string(),
            plugin_us: median(t),
            generation_seconds: generated,
            healthy,
        })
        .collect()
}

/// The wind table as markdown, each row against the steady wind.
pub fn wind_markdown(rows: &[WindRow]) -> String {
    let mut md = String::from(
        "| wind | us/step, plugin | vs steady | turbulence generated in (s) |\n|---|---|---|---|\n",
    );
    let steady = rows.first().map_or(f64::NAN, |r| r.plugin_us);
    for r in rows {
        md += &format!(
            "| {}{} | {:.2} | {:+.0} % | {} |\n",
            r.wind,
            if r.healthy { "" } else { " (FAILED)" },
            r.plugin_us,
            100.0 * (r.plugin_us / steady - 1.0),
            r.generation_seconds
                .map_or("-".to_owned(), |s| format!("{s:.2}"))
        );
    }
    md
}

/// The trim (from the launch pose) and the whole eigen-analysis of the
/// design in steady 6 m/s wind at each N: median wall seconds over
/// `repeats` runs, with the split into trim and analysis and the state's size.
pub fn analysis_table(design: &KiteDesign, nodes: &[usize], repeats: usize) -> String {
    use airtens_physics::Vector3;
    use airtens_physics::analysis::TrimOptions;
    use airtens_physics::design::KitePose;
    use airtens_physics::sim::{Settings, Simulation};
    use airtens_physics::wind::{WindSpec, WindState};
    let mut md = String::from(
        "| N | state size | trim (ms) | linearise + eigen + names (ms) | total (ms) | Newton steps |\n\
         |---|---|---|---|---|---|\n",
    );
    for &n in nodes {
        let d = design.with_nodes(n);
        let anchor = Vector3::zeros();
        let Ok(kite) = d.build(&KitePose::launch(&d, anchor, Vector3::x()), anchor) else {
            continue;
        };
        let (mut trims, mut totals, mut steps, mut size) = (Vec::new(), Vec::new(), 0, 0);
        for _ in 0..repeats.max(1) {
            let mut sim = Simulation::new(Settings::default());
            sim.set_wind(WindState::new(WindSpec::default(), 1));
            let id = sim.add_kite(&kite);
            let start = std::time::Instant::now();
            let Ok(trim) = sim.trim(&TrimOptions::default()) else {
                break;
            };
            let trimmed = start.elapsed().as_secs_f64();
            // The analysis proper, from the trim just found.
            let Ok(s) = sim.kite_stability(id, &TrimOptions::default()) else {
                break;
            };
            let whole = start.elapsed().as_secs_f64();
            // kite_stability re-solved an already solved trim (no steps):
            // the rest is the linearisation, the eigen-solve and the names.
            trims.push(trimmed);
            totals.push(whole);
            steps = trim.iterations;
            size = 2 * s.linearisation.dofs();
        }
        let (Some(t), Some(all)) = (crate::stats::median(&trims), crate::stats::median(&totals))
        else {
            md += &format!("| {n} | - | no trim | | | |\n");
            continue;
        };
        md += &format!(
            "| {n} | {size} | {:.1} | {:.1} | {:.1} | {steps} |\n",
            t * 1e3,
            (all - t) * 1e3,
            all * 1e3
        );
    }
    md
}

/// Times the reference kite at `nodes` per rod and step `dt` (full right
/// input, implicit rods, steady wind) with 0, 10 and 100 static obstacles
/// nearby: poles and boxes on a grid 4 m apart around and beside the kite's
/// flight, none touching it. Medians of `repeats` runs of `steps` steps,
/// taking turns; markdown against the empty world.
pub fn obstacle_table(
    lab: &crate::experiments::Lab,
    nodes: usize,
    dt: f64,
    steps: usize,
    repeats: usize,
) -> String {
    use bevy_airtens::{Obstacle, ObstacleShape};
    let counts = [0usize, 10, 100];
    let mut apps: Vec<App> = counts
        .iter()
        .map(|&count| {
            let lab = crate::experiments::Lab {
                nodes,
                dt: Some(dt),
                integrator: Integrator::ImplicitRods,
                ..lab.clone()
            };
            let f = lab.flight(lab.design.size, crate::experiments::WindCase::Steady, 0.0);
            let (mut app, kite) = f.app();
            app.world_mut().get_mut::<KiteSteering>(kite).unwrap().input = 1.0;
            for k in 0..count {
                // A 10 x 10 grid, 4 m apart, on the ground beside the line
                // (z from -60 to -24 m: within reach, never touched).
                let (i, j) = (k % 10, k / 10);
                let at = Transform::from_xyz(4.0 * i as f32, 2.0, -24.0 - 4.0 * j as f32);
                let shape = if k % 2 == 0 {
                    ObstacleShape::Cylinder {
                        radius: 0.1,
                        half_length: 2.0,
                    }
                } else {
                    ObstacleShape::cuboid(bevy::math::DVec3::new(0.5, 2.0, 0.5))
                };
                app.world_mut().spawn((Obstacle::new(shape), at));
            }
            app.update();
            app
        })
        .collect();
    compare_apps(
        &mut apps,
        &counts,
        steps,
        repeats,
        ("static obstacles", "none"),
    )
}

/// The lab's design with its tether as the `line` study's line of
/// `segments` segments (the massless spring for one).
pub fn line_design(lab: &crate::experiments::Lab, segments: usize) -> KiteDesign {
    let mut design = lab.design.clone();
    if segments > 1 {
        let t = &mut design.tether;
        t.segments = segments;
        t.line_density = crate::line::LINE_DENSITY;
        t.diameter = crate::line::LINE_DIAMETER;
        t.drag_coefficient = crate::line::LINE_DRAG_COEFFICIENT;
    }
    design
}

/// Times the reference kite at `nodes` per rod and step `dt` (full right
/// input, implicit rods, steady wind) on its massless one-segment tether
/// and on a line of 10 and 30 segments that sags and drags (the `line`
/// study's line). Medians of `repeats` runs of `steps` steps, taking turns;
/// markdown against the single segment, with each line's largest stable
/// step when `search_stability` (bisection over 60 s flights of full input,
/// as the step table's).
pub fn line_table(
    lab: &crate::experiments::Lab,
    nodes: usize,
    dt: f64,
    (steps, repeats): (usize, usize),
    search_stability: bool,
) -> String {
    let segments = [1usize, 10, 30];
    let mut apps: Vec<App> = segments
        .iter()
        .map(|&n| {
            let lab = crate::experiments::Lab {
                nodes,
                dt: Some(dt),
                integrator: Integrator::ImplicitRods,
                design: line_design(lab, n),
                ..lab.clone()
            };
            let f = lab.flight(lab.design.size, crate::experiments::WindCase::Steady, 0.0);
            let (mut app, kite) = f.app();
            app.world_mut().get_mut::<KiteSteering>(kite).unwrap().input = 1.0;
            app.update();
            app
        })
        .collect();
    let mut md = compare_apps(
        &mut apps,
        &segments,
        steps,
        repeats,
        ("tether segments", "one segment"),
    );
    if search_stability {
        md += "\nLargest stable step (60 s of full right input, bisected to 5%; 50 ms is the top of the search):\n\n| tether segments | largest stable dt (ms) |\n|---|---|\n";
        for &n in &segments {
            let w = Workload::Design(Box::new(line_design(lab, n)));
            let largest =
                largest_stable_dt(&w, nodes, Integrator::ImplicitRods, (1e-3, 5e-2), 60.0);
            md += &format!("| {n} | {:.2} |\n", largest * 1e3);
        }
    }
    md
}

/// Times each app (labelled by `labels`) `repeats` times for `steps` steps,
/// taking turns, and writes the medians as markdown against the first
/// (`names`: the label column's header and what the first row is).
fn compare_apps(
    apps: &mut [App],
    labels: &[usize],
    steps: usize,
    repeats: usize,
    (header, first): (&str, &str),
) -> String {
    let mut times = vec![Vec::new(); apps.len()];
    let mut fine = vec![true; apps.len()];
    for _ in 0..repeats {
        for (k, app) in apps.iter_mut().enumerate() {
            times[k].push(plugin_step_cost(app, steps));
            fine[k] &= healthy(app);
        }
    }
    let medians: Vec<f64> = times.into_iter().map(median).collect();
    let mut md = format!("| {header} | us/step, plugin | vs {first} |\n|---|---|---|\n");
    for ((label, us), ok) in labels.iter().zip(&medians).zip(fine) {
        md += &format!(
            "| {label}{} | {us:.2} | {:+.0} % |\n",
            if ok { "" } else { " (FAILED)" },
            100.0 * (us / medians[0] - 1.0)
        );
    }
    md
}
