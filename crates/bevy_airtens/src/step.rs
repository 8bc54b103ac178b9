//! `AirtensSystems::Step`: this tick's steps on the engine, the step chosen
//! from the engine's stable step (or given), at the time scale asked for,
//! with islands on Bevy's task pools.

use crate::clock::SimulationClock;
use crate::engine::PhysicsEngine;
use crate::settings::{PhysicsSettings, StepMode};
use airtens_physics::sim::{Parallel, Serial, StableLimit, StepConditions, StepLimit};
use bevy::prelude::*;
use std::time::Instant;

/// What the last tick's step cost and did (the diagnostics plugin reports
/// it; always measured, a clock read on each side of the step and of the
/// plugin's systems).
#[derive(Resource, Reflect, Clone, Debug, Default, PartialEq)]
#[reflect(Resource)]
pub struct PhysicsTimings {
    /// Wall time of the engine's step, s.
    pub step_seconds: f64,
    /// Wall time of all the plugin's systems in the tick (controllers,
    /// preparing, the step, the copy back and the messages), s: what the
    /// physics costs a game per tick.
    pub plugin_seconds: f64,
    /// Steps it ran.
    pub substeps: u64,
    /// Islands it used (0: the shared arrays).
    pub islands: usize,
    /// Particles simulated.
    pub particles: usize,
    /// Particles the engine took in from their components this tick: only
    /// those the game changed since the last copy out (all of them after
    /// elements were added or removed).
    pub particles_taken_in: usize,
    /// Ticks measured so far.
    pub ticks: u64,
}

/// The task pool to spread work over from inside a system: Bevy's compute
/// task pool, or its async compute pool when the compute pool has a single
/// thread. Under Bevy's multi-threaded executor a system runs on a compute
/// thread, and `TaskPoolPlugin` gives that pool one thread on a machine with
/// two cores: work spawned on it would wait for the system to finish, then
/// run one piece after another. The async compute pool's threads are idle
/// unless the game runs background tasks, and a scope's calling thread runs
/// whatever they have not started when its own part is done.
pub fn work_pool() -> &'static bevy::tasks::TaskPool {
    let compute = bevy::tasks::ComputeTaskPool::get_or_init(Default::default);
    if compute.thread_num() > 1 {
        compute
    } else {
        bevy::tasks::AsyncComputeTaskPool::get_or_init(Default::default)
    }
}

/// [`work_pool`] as the engine's [`Parallel`]: the first island runs on the
/// calling thread, the others on the pool's threads.
#[cfg(feature = "parallel")]
struct ComputePool;

#[cfg(feature = "parallel")]
impl Parallel for ComputePool {
    fn threads(&self) -> usize {
        let compute = bevy::tasks::ComputeTaskPool::get_or_init(Default::default).thread_num();
        if compute > 1 {
            compute
        } else {
            compute + work_pool().thread_num()
        }
    }

    fn run(&self, jobs: &mut [&mut (dyn FnMut() + Send)]) {
        let Some((first, rest)) = jobs.split_first_mut() else {
            return;
        };
        work_pool().scope(|scope| {
            for job in rest.iter_mut() {
                scope.spawn(async move { job() });
            }
            first();
        });
    }
}

/// The pool islands run on.
fn pool() -> &'static dyn Parallel {
    #[cfg(feature = "parallel")]
    return &ComputePool;
    #[cfg(not(feature = "parallel"))]
    return &Serial;
}

/// Runs this tick's steps: the step chosen (or given) by
/// [`PhysicsSettings::step`], as many steps as fit the tick at a time scale
/// of 1, and proportionally more or fewer otherwise (the step stays the same).
pub(crate) fn step(
    time: Res<Time>,
    wind: Res<crate::Wind>,
    mut settings: ResMut<PhysicsSettings>,
    mut clock: ResMut<SimulationClock>,
    mut engine: ResMut<PhysicsEngine>,
    mut timings: ResMut<PhysicsTimings>,
) {
    let tick = time.delta_secs_f64();
    let steps = if tick > 0.0 {
        let single = std::mem::take(&mut settings.single_step);
        let (per_tick, dt, limit) = match settings.step {
            StepMode::Auto(rule) => {
                let conditions = StepConditions {
                    stable: engine.sim.stable_dt(),
                    integrator: settings.integrator,
                    per_step_noise: wind.model.depends_on_step(),
                };
                let choice = rule.choose(tick, &conditions, clock.chosen);
                clock.chosen = Some(choice.substeps);
                (f64::from(choice.substeps), choice.dt, choice.limit)
            }
            StepMode::Substeps(n) => {
                let n = n.max(1);
                (f64::from(n), tick / f64::from(n), StepLimit::Given)
            }
            StepMode::Fixed(dt) if dt > 0.0 && dt.is_finite() => (tick / dt, dt, StepLimit::Given),
            StepMode::Fixed(_) => (1.0, tick, StepLimit::Given),
        };
        if !matches!(settings.step, StepMode::Auto(_)) {
            clock.chosen = None;
        }
        clock.dt = dt;
        clock.steps_per_tick = per_tick;
        clock.step_limit = limit;
        if settings.paused {
            if single { per_tick.ceil() as u64 } else { 0 }
        } else {
            clock.pending_steps += settings.time_scale.max(0.0) * per_tick;
            // (A whole number of steps per tick stays whole: no rounding
            // carried from one tick to the next.)
            let whole = (clock.pending_steps + 1e-9).floor();
            clock.pending_steps = (clock.pending_steps - whole).max(0.0);
            whole as u64
        }
    } else {
        0
    };
    *engine.sim.settings_mut() = settings.engine_settings(clock.dt);
    let start = Instant::now();
    let pool = if settings.islands { pool() } else { &Serial };
    engine.sim.advance_in(steps, pool);
    let sim = &engine.sim;
    *timings = PhysicsTimings {
        step_seconds: start.elapsed().as_secs_f64(),
        substeps: steps,
        islands: sim.islands_used(),
        particles: sim.simulated_particles(),
        particles_taken_in: sim.particles_taken_in(),
        ticks: timings.ticks + 1,
        plugin_seconds: timings.plugin_seconds,
    };
    clock.steps = sim.steps();
    clock.time = sim.time();
    clock.islands = sim.islands_used();
    let stable = sim.stable_step();
    clock.stable_dt = stable.step;
    let foil = match stable.limit {
        StableLimit::Foil(id) => Some(id),
        _ => None,
    };
    if foil != clock.stable_foil_id {
        clock.stable_foil_id = foil;
        clock.stable_foil =
            foil.and_then(|id| engine.maps.foils.iter().find(|f| f.1 == id).map(|f| f.0));
    }
    // Warn once per combination of a given step and estimate that exceeds it.
    let over = clock.step_limit == StepLimit::Given && clock.dt > clock.stable_dt;
    if over && clock.warned_for != (clock.dt, clock.stable_dt) {
        warn!(
            "physics step {:.3e} s exceeds the engine's stable step {:.3e} s: use \
             StepMode::Auto, more substeps or a shorter step",
            clock.dt, clock.stable_dt
        );
    }
    clock.warned_for = if over {
        (clock.dt, clock.stable_dt)
    } else {
        (0.0, 0.0)
    };
}

/// When this tick's plugin systems began (not reflected: a moment of the
/// wall clock).
#[derive(Resource, Reflect, Default)]
#[reflect(Resource)]
pub(crate) struct TickStart(#[reflect(ignore)] Option<Instant>);

/// Starts the clock of the plugin's systems (before the controllers).
pub(crate) fn start_tick_clock(mut start: ResMut<TickStart>) {
    start.0 = Some(Instant::now());
}

/// Stops it (after the messages): [`PhysicsTimings::plugin_seconds`].
pub(crate) fn stop_tick_clock(start: Res<TickStart>, mut timings: ResMut<PhysicsTimings>) {
    if let Some(at) = start.0 {
        timings.plugin_seconds = at.elapsed().as_secs_f64();
    }
}

#[cfg(all(test, feature = "parallel"))]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    /// Sets `mine`, then waits up to 5 s for `theirs`: true if the other job
    /// ran meanwhile (on another thread; run one after the other, the first
    /// job never sees the second).
    fn meet(mine: &AtomicBool, theirs: &AtomicBool) -> bool {
        mine.store(true, Ordering::SeqCst);
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(5) {
            if theirs.load(Ordering::SeqCst) {
                return true;
            }
            std::thread::yield_now();
        }
        false
    }

    #[test]
    fn two_islands_run_at_once_from_a_compute_thread() {
        // The pools Bevy's `TaskPoolPlugin` makes on two cores: one thread
        // each (no other test here makes them).
        let one = || bevy::tasks::TaskPoolBuilder::new().num_threads(1).build();
        let compute = bevy::tasks::ComputeTaskPool::get_or_init(one);
        bevy::tasks::AsyncComputeTaskPool::get_or_init(one);
        assert!(
            ComputePool.threads() >= 2,
            "{} threads",
            ComputePool.threads()
        );
        // As under Bevy's multi-threaded executor: the step runs on one of
        // the compute pool's threads.
        let step = compute.spawn(async {
            let (a, b) = (AtomicBool::new(false), AtomicBool::new(false));
            let (mut met_a, mut met_b) = (false, false);
            let mut first = || met_a = meet(&a, &b);
            let mut second = || met_b = meet(&b, &a);
            ComputePool.run(&mut [&mut first, &mut second]);
            met_a && met_b
        });
        assert!(
            bevy::tasks::block_on(step),
            "the islands ran one after the other"
        );
    }
}
