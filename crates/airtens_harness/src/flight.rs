//! One headless kite flight through the plugin (`MinimalPlugins`), recorded.

use crate::app::{single_threaded_schedules, stepped_app};
use airtens_physics::design::KiteDesign;
use airtens_physics::sim::Integrator;
use airtens_physics::wind::iec::GustEvent;
use airtens_physics::wind::{Shear, TurbulenceSpec, WindSpec};
use bevy::prelude::*;
use bevy_airtens::MemberMargin;
use bevy_airtens::prelude::*;

/// A steering input as a function of simulated time.
pub type SteeringProgram = std::sync::Arc<dyn Fn(f64) -> f64 + Send + Sync>;

/// Full input `input` from `start` to `end` seconds, neutral otherwise.
pub fn turn(start: f64, end: f64, input: f64) -> SteeringProgram {
    std::sync::Arc::new(move |t| if t >= start && t < end { input } else { 0.0 })
}

/// What to fly and how.
#[derive(Clone)]
pub struct Flight {
    /// The design (already scaled and at its N).
    pub design: KiteDesign,
    /// Wind.
    pub wind: WindSpec,
    /// Its height profile.
    pub shear: Shear,
    /// Frozen turbulence, if any.
    pub turbulence: Option<TurbulenceSpec>,
    /// An IEC gust event, if any.
    pub gust: Option<GustEvent>,
    /// Seed of the wind noise.
    pub seed: u64,
    /// The fixed tick, s (Bevy's default 64 Hz unless set).
    pub tick: f64,
    /// How the physics step is set (the plugin's default: chosen from the
    /// engine's stable step; see [`Flight::with_step`] for a given one).
    pub step: StepMode,
    /// Simulated seconds.
    pub duration: f64,
    /// Extra sideways launch turn, degrees (added to the design's).
    pub yaw_kick: f64,
    /// Steering input against time.
    pub steering: SteeringProgram,
    /// Record one sample every this many ticks.
    pub record_every: usize,
    /// How the step advances particles.
    pub integrator: Integrator,
}

/// What a flight recorded.
#[derive(Clone, Debug, Default)]
pub struct FlightRecord {
    /// Cable names, in the order of each sample's tensions.
    pub cable_names: Vec<String>,
    /// Samples, every `record_every` ticks.
    pub samples: Vec<KiteSample>,
    /// Time of the crash, if it crashed.
    pub crashed_at: Option<f64>,
    /// Simulation errors reported, with their time (a structure that went
    /// non-finite is frozen: its flight is not a flight any more).
    pub errors: Vec<(f64, String)>,
    /// Wall-clock seconds the flight took.
    pub wall_seconds: f64,
    /// The member nearest its limit over the whole flight, checked every
    /// tick (`None` if no member states a limit).
    pub smallest_margin: Option<MemberMargin>,
    /// The steps the flight was taken in.
    pub steps: StepsTaken,
}

/// The physics steps a flight was taken in, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct StepsTaken {
    /// The shortest and longest step, s.
    pub shortest: f64,
    /// The longest step, s.
    pub longest: f64,
    /// The shortest stable-step estimate the engine gave, s.
    pub smallest_stable: f64,
    /// What set the steps, each once, in the order first seen.
    pub limits: Vec<StepLimit>,
}

impl Default for StepsTaken {
    fn default() -> Self {
        StepsTaken {
            shortest: f64::INFINITY,
            longest: 0.0,
            smallest_stable: f64::INFINITY,
            limits: Vec::new(),
        }
    }
}

impl StepsTaken {
    /// Takes in one tick's clock.
    pub fn note(&mut self, clock: &SimulationClock) {
        self.note_step(clock.dt, clock.stable_dt, clock.step_limit);
    }

    /// Takes in one tick's step `dt`, the stable step then and what set the
    /// step.
    pub fn note_step(&mut self, dt: f64, stable: f64, limit: StepLimit) {
        if dt > 0.0 {
            self.shortest = self.shortest.min(dt);
            self.longest = self.longest.max(dt);
        }
        self.smallest_stable = self.smallest_stable.min(stable);
        if !self.limits.contains(&limit) {
            self.limits.push(limit);
        }
    }

    /// Takes in another flight's steps (for a command's summary of all its
    /// flights).
    pub fn merge(&mut self, other: &StepsTaken) {
        self.shortest = self.shortest.min(other.shortest);
        self.longest = self.longest.max(other.longest);
        self.smallest_stable = self.smallest_stable.min(other.smallest_stable);
        for l in &other.limits {
            if !self.limits.contains(l) {
                self.limits.push(*l);
            }
        }
    }

    /// The steps of all of `records`, merged.
    pub fn of_all<'a>(records: impl IntoIterator<Item = &'a FlightRecord>) -> StepsTaken {
        let mut all = StepsTaken::default();
        for r in records {
            all.merge(&r.steps);
        }
        all
    }

    /// The steps and why, for tables and logs: "15.625 ms (the tick; stable
    /// step at least 22.7 ms)".
    pub fn describe(&self) -> String {
        if self.longest <= 0.0 {
            return "no step taken".to_owned();
        }
        let steps = if self.shortest < self.longest {
            format!("{:.4} to {:.4} ms", self.shortest * 1e3, self.longest * 1e3)
        } else {
            format!("{:.4} ms", self.longest * 1e3)
        };
        let why: Vec<&str> = self.limits.iter().map(|l| l.words()).collect();
        let stable = if self.smallest_stable.is_finite() {
            format!(
                "; stable step at least {:.1} ms",
                self.smallest_stable * 1e3
            )
        } else {
            String::new()
        };
        format!("{steps} ({}{stable})", why.join(", "))
    }
}

impl FlightRecord {
    /// When the first error came, if any.
    pub fn failed_at(&self) -> Option<f64> {
        self.errors.first().map(|e| e.0)
    }
}

/// Bevy's default fixed tick, s (64 Hz).
pub const DEFAULT_TICK: f64 = 1.0 / 64.0;

/// Steps per tick of a flight given its step ([`Flight::with_step`]).
pub const GIVEN_SUBSTEPS: u32 = 16;

impl Flight {
    /// The design in steady wind for `duration` seconds, with defaults (the
    /// plugin's chosen step at 64 Hz).
    pub fn new(design: KiteDesign, duration: f64) -> Self {
        Flight::new_with_defaults(design, duration)
    }

    /// The same flight at a given step `dt`, s: [`GIVEN_SUBSTEPS`] steps per
    /// tick of `16 dt` (the lab's and the tests' given steps).
    pub fn with_step(mut self, dt: f64) -> Self {
        self.set_step(dt);
        self
    }

    /// Sets a given step `dt`, s (see [`Flight::with_step`]).
    pub fn set_step(&mut self, dt: f64) {
        self.set_steps(dt, GIVEN_SUBSTEPS);
    }

    /// Sets a given step `dt`, s, `substeps` per tick (the tick `substeps
    /// dt`).
    pub fn set_steps(&mut self, dt: f64, substeps: u32) {
        self.tick = dt * f64::from(substeps);
        self.step = StepMode::Substeps(substeps);
    }

    /// The step when it is given, s (`None` when the plugin chooses it).
    pub fn given_step(&self) -> Option<f64> {
        match self.step {
            StepMode::Auto(_) => None,
            StepMode::Substeps(n) => Some(self.tick / f64::from(n.max(1))),
            StepMode::Fixed(dt) => Some(dt),
        }
    }

    fn new_with_defaults(design: KiteDesign, duration: f64) -> Self {
        Flight {
            design,
            wind: WindSpec::default(),
            shear: Shear::Uniform,
            turbulence: None,
            gust: None,
            seed: 0,
            tick: DEFAULT_TICK,
            step: StepMode::default(),
            duration,
            yaw_kick: 0.0,
            steering: std::sync::Arc::new(|_| 0.0),
            record_every: 1,
            integrator: Integrator::default(),
        }
    }

    /// A headless app with the kite spawned, ready to tick (every update is
    /// one fixed tick); returns it and the kite.
    pub fn app(&self) -> (App, Entity) {
        let mut app = stepped_app(self.tick, self.step);
        let mut wind = Wind::from_spec(&self.wind, self.seed)
            .with_ramp_up(self.design.launch.wind_ramp)
            .with_shear(self.shear);
        wind.turbulence = self.turbulence;
        wind.gust = self.gust;
        app.insert_resource(wind);
        single_threaded_schedules(&mut app);
        app.world_mut().resource_mut::<PhysicsSettings>().integrator = self.integrator;
        let mut design = self.design.clone();
        design.launch.yaw_deg += self.yaw_kick;
        let root = app
            .world_mut()
            .spawn_kite_design(
                &design,
                DVec3::ZERO,
                crate::workload::dvec(self.wind.direction),
            )
            .expect("a checked design builds");
        (app, root)
    }

    /// Flies and records, calling `progress` with the fraction done now and then.
    pub fn run_with_progress(&self, progress: impl FnMut(f64)) -> FlightRecord {
        let steering = self.steering.clone();
        let steer = move |world: &mut World, kite: Entity, t: f64| {
            if let Some(mut s) = world.get_mut::<KiteSteering>(kite) {
                s.input = steering(t);
            }
        };
        self.run_piloted(steer, |_, _, _, _| true, progress)
    }

    /// The one flight loop: flies and records (samples every `record_every`
    /// ticks, crash, errors, smallest margin, steps), calling `pilot` before
    /// each tick with the world, the kite and the time (to steer it, or to
    /// set a controller's target), and `watch` after each tick that has a
    /// sample with the world, the kite, the tick's index and the sample; the
    /// flight stops early when `watch` returns false. `progress` hears the
    /// fraction done now and then.
    pub fn run_piloted(
        &self,
        mut pilot: impl FnMut(&mut World, Entity, f64),
        mut watch: impl FnMut(&World, Entity, usize, &KiteSample) -> bool,
        mut progress: impl FnMut(f64),
    ) -> FlightRecord {
        let start = std::time::Instant::now();
        let (mut app, kite) = self.app();
        let ticks = (self.duration / self.tick).round() as usize;
        let mut record = FlightRecord {
            cable_names: app
                .world()
                .get::<Kite>(kite)
                .map_or(vec![], |k| k.cable_names.clone()),
            ..Default::default()
        };
        let mut errors = app
            .world_mut()
            .resource_mut::<Messages<SimulationError>>()
            .get_cursor();
        for i in 0..ticks {
            let t = app.world().resource::<SimulationClock>().time;
            pilot(app.world_mut(), kite, t);
            app.update();
            record.steps.note(app.world().resource::<SimulationClock>());
            let messages = app.world().resource::<Messages<SimulationError>>();
            record
                .errors
                .extend(errors.read(messages).map(|e| (e.time, e.message.clone())));
            if i % 1000 == 0 {
                progress(i as f64 / ticks as f64);
            }
            let Some(sample) = app.world().get::<KiteSample>(kite) else {
                continue;
            };
            if let Some(m) = sample.smallest_margin()
                && record
                    .smallest_margin
                    .as_ref()
                    .is_none_or(|s| m.margin() < s.margin())
            {
                record.smallest_margin = Some(m.clone());
            }
            if record.crashed_at.is_none()
                && let FlightState::Crashed { at } = sample.state
            {
                record.crashed_at = Some(at);
            }
            if i % self.record_every.max(1) == 0 {
                record.samples.push(sample.clone());
            }
            if !watch(app.world(), kite, i, sample) {
                break;
            }
        }
        progress(1.0);
        record.wall_seconds = start.elapsed().as_secs_f64();
        record
    }

    /// The engine's estimate of the largest stable step for this kite after
    /// its first tick, s (see `Simulation::stable_step`).
    pub fn stable_dt(&self) -> f64 {
        let (mut app, _) = self.app();
        app.update();
        app.world().resource::<SimulationClock>().stable_dt
    }

    /// Flies and records.
    pub fn run(&self) -> FlightRecord {
        self.run_with_progress(|_| {})
    }
}

/// Whether the app's state is sane: nothing frozen by a non-finite state,
/// every particle finite and slower than 100 m/s.
pub fn healthy(app: &mut App) -> bool {
    let engine = app.world().resource::<PhysicsEngine>();
    engine.simulation().particles().all(|(_, p)| {
        !p.frozen && p.position.iter().all(|x| x.is_finite()) && p.velocity.norm() < 100.0
    })
}

/// The steady result of a turn: the mean steering angle over the last two
/// seconds and the tether tension at the end, after `seconds` of full right
/// input from launch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steady {
    /// Steering angle, degrees.
    pub angle: f64,
    /// Tether tension, N.
    pub tension: f64,
}

/// Flies `design` at `nodes` with full right input for `seconds` in steps of
/// `dt` ([`crate::SUBSTEPS`] per tick), and returns its steady angle and
/// tension, or `None` if it crashed or failed.
pub fn steady_turn(
    design: &KiteDesign,
    nodes: usize,
    integrator: Integrator,
    dt: f64,
    seconds: f64,
) -> Option<Steady> {
    let mut f = Flight::new(design.with_nodes(nodes), seconds);
    f.tick = dt * f64::from(crate::workload::SUBSTEPS);
    f.step = StepMode::Substeps(crate::workload::SUBSTEPS);
    f.integrator = integrator;
    f.steering = turn(0.0, f64::INFINITY, 1.0);
    f.record_every = 8;
    let r = f.run();
    if r.crashed_at.is_some() || !r.errors.is_empty() {
        return None;
    }
    let tail: Vec<&KiteSample> = r
        .samples
        .iter()
        .filter(|s| s.time >= seconds - 2.0)
        .collect();
    let end = tail.last()?;
    Some(Steady {
        angle: tail.iter().map(|s| s.steering_angle).sum::<f64>() / tail.len() as f64,
        tension: end.tether_tension,
    })
}
