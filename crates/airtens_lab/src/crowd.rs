//! `bench`'s crowd table: many kites of one design in one world, through the
//! plugin at its defaults (the step it chooses, Bevy's 64 Hz tick): how long
//! spawning them takes, what a kite-step costs on one thread and with
//! islands on both cores, the real-time factor, and the heap each kite
//! holds (engine and ECS together).

use crate::bench::median;
use airtens_harness::{DEFAULT_TICK, healthy, stepped_app};
use airtens_physics::design::KiteDesign;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_airtens::PhysicsTimings;
use bevy_airtens::prelude::*;
use std::time::Instant;

/// Kites across the wind in a row of the crowd's grid.
pub const CROWD_ROW: usize = 100;
/// Spacing of the anchors across the wind, m.
pub const CROWD_ACROSS: f64 = 20.0;
/// Spacing of the rows along the wind, m (the reference kite flies about
/// 17 m downwind of its anchor).
pub const CROWD_ALONG: f64 = 60.0;

/// Ticks flown before timing (half a simulated second).
pub const WARM_UP_TICKS: usize = 32;

/// Where the `i`-th kite of the crowd is anchored: rows of [`CROWD_ROW`]
/// across the wind (+z), rows one behind the other downwind (+x).
pub fn crowd_anchor(i: usize) -> DVec3 {
    DVec3::new(
        CROWD_ALONG * (i / CROWD_ROW) as f64,
        0.0,
        CROWD_ACROSS * (i % CROWD_ROW) as f64,
    )
}

/// One row of the crowd table.
#[derive(Clone, Debug)]
pub struct CrowdRow {
    /// Kites in the world.
    pub kites: usize,
    /// Wall seconds to spawn them (every `spawn_kite_design`) and run the
    /// first tick, which lays them out.
    pub spawn_seconds: f64,
    /// Steps per tick the plugin chose.
    pub substeps: u64,
    /// Median wall microseconds per kite-step of a whole tick (`App::update`),
    /// all kites on one thread.
    pub us_one_thread: f64,
    /// The same with islands (the plugin's default) on Bevy's task pool.
    pub us_islands: f64,
    /// Islands the last tick with islands used.
    pub islands: usize,
    /// Live heap of the app per kite (engine and ECS), bytes, against the
    /// same app with no kite.
    pub heap_per_kite: Option<f64>,
    /// Whether every kite stayed finite, unfrozen and under 100 m/s.
    pub healthy: bool,
}

impl CrowdRow {
    /// Simulated seconds per wall second at the defaults (islands).
    pub fn real_time_factor(&self) -> f64 {
        DEFAULT_TICK * 1e6 / (self.us_islands * (self.kites as u64 * self.substeps) as f64)
    }
}

/// A headless app at the plugin's defaults with `count` kites of `design`
/// at N = `nodes` on the crowd's grid, all at full right input, after its
/// first tick; and the wall seconds the spawning and that tick took.
pub fn crowd_app(design: &KiteDesign, nodes: usize, count: usize) -> (App, f64) {
    let mut app = stepped_app(DEFAULT_TICK, StepMode::default());
    let design = design.with_nodes(nodes);
    let start = Instant::now();
    let world = app.world_mut();
    for i in 0..count {
        let kite = world
            .spawn_kite_design(&design, crowd_anchor(i), DVec3::X)
            .expect("the design builds");
        world.entity_mut(kite).insert(KiteSteering::new(1.0));
    }
    app.update();
    (app, start.elapsed().as_secs_f64())
}

/// Median wall seconds of an `App::update` of the crowd's app with no kite
/// (Bevy's own frame, which every row's ticks include), over `updates`.
pub fn empty_frame_seconds(updates: usize) -> f64 {
    let mut app = stepped_app(DEFAULT_TICK, StepMode::default());
    let times = (0..updates.max(1))
        .map(|_| {
            let start = Instant::now();
            app.update();
            start.elapsed().as_secs_f64()
        })
        .collect();
    median(times)
}

/// Rows for crowds of `counts` kites: each timed over `steps` kite-steps a
/// run (at least 4 ticks, after one untimed tick in the run's mode),
/// `repeats` runs on one thread alternating with as many with islands. `live_bytes` (if given) reads the live heap;
/// `progress` hears of each crowd.
pub fn crowd_table(
    design: &KiteDesign,
    nodes: usize,
    counts: &[usize],
    steps: usize,
    repeats: usize,
    live_bytes: Option<&dyn Fn() -> usize>,
    mut progress: impl FnMut(&str),
) -> Vec<CrowdRow> {
    // The heap of an app with no kite, measured as the crowds' are (after
    // a first app made what the process keeps once: task pools, registries).
    let empty = live_bytes.map(|f| {
        drop(stepped_app(DEFAULT_TICK, StepMode::default()));
        let before = f();
        let mut app = stepped_app(DEFAULT_TICK, StepMode::default());
        for _ in 0..=WARM_UP_TICKS {
            app.update();
        }
        f().saturating_sub(before)
    });
    let mut rows = Vec::new();
    for &count in counts {
        progress(&format!("{count} kites"));
        let before = live_bytes.map(|f| f());
        let (mut app, spawn_seconds) = crowd_app(design, nodes, count);
        for _ in 0..WARM_UP_TICKS {
            app.update();
        }
        let heap_per_kite = match (before, empty, live_bytes) {
            (Some(b), Some(e), Some(f)) => {
                Some((f().saturating_sub(b) as f64 - e as f64).max(0.0) / count as f64)
            }
            _ => None,
        };
        let ticks = (steps / count).max(4);
        let (mut one, mut islands) = (Vec::new(), Vec::new());
        let mut substeps = 1;
        for _ in 0..repeats.max(1) {
            for (parallel, out) in [(false, &mut one), (true, &mut islands)] {
                app.world_mut().resource_mut::<PhysicsSettings>().islands = parallel;
                // One tick untimed: switching moves the kites into the
                // islands or back, which a world that stays one way never
                // pays again.
                app.update();
                let (mut wall, mut steps_run) = (0.0, 0);
                for _ in 0..ticks {
                    let start = Instant::now();
                    app.update();
                    wall += start.elapsed().as_secs_f64();
                    let t = app.world().resource::<PhysicsTimings>();
                    steps_run += t.substeps;
                    substeps = t.substeps;
                }
                out.push(wall * 1e6 / (steps_run.max(1) as f64 * count as f64));
            }
        }
        rows.push(CrowdRow {
            kites: count,
            spawn_seconds,
            substeps,
            us_one_thread: median(one),
            us_islands: median(islands),
            islands: app.world().resource::<PhysicsTimings>().islands,
            heap_per_kite,
            healthy: healthy(&mut app),
        });
    }
    rows
}

/// The crowd table as markdown.
pub fn crowd_markdown(rows: &[CrowdRow]) -> String {
    let mut md = String::from(
        "| kites | spawn + first tick (s) | steps per tick | us per kite-step, one thread | us per kite-step, islands | islands | real time (islands) | heap per kite (KiB) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let heap = r
            .heap_per_kite
            .map_or("-".to_owned(), |b| format!("{:.1}", b / 1024.0));
        md += &format!(
            "| {} | {:.3} | {} | {:.2} | {:.2} | {} | {:.2}x{} | {heap} |\n",
            r.kites,
            r.spawn_seconds,
            r.substeps,
            r.us_one_thread,
            r.us_islands,
            r.islands,
            r.real_time_factor(),
            if r.healthy { "" } else { " (went unhealthy)" },
        );
    }
    md
}

/// The machine-readable last line: the largest crowd's real-time factor,
/// `<kites> kites: <factor>x real time`.
pub fn crowd_line(rows: &[CrowdRow]) -> Option<String> {
    let r = rows.iter().max_by_key(|r| r.kites)?;
    Some(format!(
        "{} kites: {:.2}x real time",
        r.kites,
        r.real_time_factor()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(kites: usize, us_islands: f64) -> CrowdRow {
        CrowdRow {
            kites,
            spawn_seconds: 0.5,
            substeps: 1,
            us_one_thread: 2.0 * us_islands,
            us_islands,
            islands: 2,
            heap_per_kite: Some(20.0 * 1024.0),
            healthy: true,
        }
    }

    #[test]
    fn the_factor_is_the_tick_over_the_wall_time_of_a_tick() {
        // 1,000 kites at 1.5625 us a kite-step, one step a tick: 1.5625 ms
        // of wall time for a 15.625 ms tick.
        let r = row(1000, 1.5625);
        assert!((r.real_time_factor() - 10.0).abs() < 1e-9);
        let two_steps = CrowdRow { substeps: 2, ..r };
        assert!((two_steps.real_time_factor() - 5.0).abs() < 1e-9);
    }

    #[test]
    fn the_last_line_names_the_largest_crowd() {
        let rows = [row(10_000, 1.5625), row(1, 10.0)];
        assert_eq!(
            crowd_line(&rows).as_deref(),
            Some("10000 kites: 1.00x real time")
        );
        let md = crowd_markdown(&rows);
        assert!(md.contains("| 10000 | 0.500 | 1 | 3.12 | 1.56 | 2 | 1.00x | 20.0 |"));
    }

    #[test]
    fn the_grid_puts_rows_of_kites_across_the_wind() {
        assert_eq!(crowd_anchor(0), DVec3::ZERO);
        assert_eq!(crowd_anchor(1), DVec3::new(0.0, 0.0, CROWD_ACROSS));
        assert_eq!(crowd_anchor(CROWD_ROW), DVec3::new(CROWD_ALONG, 0.0, 0.0));
    }
}
