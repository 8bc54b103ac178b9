//! One headless kite flight through the plugin (`MinimalPlugins`), recorded.

use airtens_physics::Vec3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::wind::WindSpec;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_airtens::prelude::*;
use std::time::Duration;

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
    /// Seed of the wind noise.
    pub seed: u64,
    /// Physics step, s.
    pub dt: f64,
    /// Substeps per fixed tick.
    pub substeps: u32,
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
    /// Simulation errors reported.
    pub errors: Vec<String>,
    /// Wall-clock seconds the flight took.
    pub wall_seconds: f64,
}

impl Flight {
    /// The design in steady wind for `duration` seconds, with defaults.
    pub fn new(design: KiteDesign, duration: f64) -> Self {
        Flight {
            design,
            wind: WindSpec::default(),
            seed: 0,
            dt: 2e-4,
            substeps: 16,
            duration,
            yaw_kick: 0.0,
            steering: std::sync::Arc::new(|_| 0.0),
            record_every: 1,
            integrator: Integrator::default(),
        }
    }

    /// A headless app with the kite spawned, ready to tick; returns it and the kite.
    pub fn app(&self) -> (App, Entity) {
        let mut app = App::new();
        let tick = self.dt * self.substeps as f64;
        app.add_plugins((MinimalPlugins, AirtensPlugin::default()))
            .insert_resource(Time::<Fixed>::from_duration(Duration::from_secs_f64(tick)))
            .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
            .insert_resource(
                Wind::new(self.wind, self.seed).with_ramp_up(self.design.launch.wind_ramp),
            );
        single_threaded_schedules(&mut app);
        {
            let mut settings = app.world_mut().resource_mut::<PhysicsSettings>();
            settings.substeps = self.substeps;
            settings.integrator = self.integrator;
        }
        app.update();
        let mut design = self.design.clone();
        design.launch.yaw_deg += self.yaw_kick;
        let pose = KitePose::launch(&design, Vec3::zeros(), self.wind.direction);
        let kite = design
            .build(&pose, Vec3::zeros())
            .expect("a checked design builds");
        let world = app.world_mut();
        let mut queue = bevy::ecs::world::CommandQueue::default();
        let root = {
            let mut commands = Commands::new(&mut queue, world);
            spawn_kite(&mut commands, &kite)
        };
        queue.apply(world);
        (app, root)
    }

    /// Flies and records, calling `progress` with the fraction done now and then.
    pub fn run_with_progress(&self, mut progress: impl FnMut(f64)) -> FlightRecord {
        let start = std::time::Instant::now();
        let (mut app, kite) = self.app();
        let tick = self.dt * self.substeps as f64;
        let ticks = (self.duration / tick).round() as usize;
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
            let input = (self.steering)(t);
            if let Some(mut s) = app.world_mut().get_mut::<KiteSteering>(kite) {
                s.input = input;
            }
            app.update();
            let sample = app.world().resource::<KiteTelemetry>().get(kite).cloned();
            if let Some(sample) = sample {
                if record.crashed_at.is_none()
                    && let FlightState::Crashed { at } = sample.state
                {
                    record.crashed_at = Some(at);
                }
                if i % self.record_every.max(1) == 0 {
                    record.samples.push(sample);
                }
            }
            let messages = app.world().resource::<Messages<SimulationError>>();
            record
                .errors
                .extend(errors.read(messages).map(|e| e.message.clone()));
            if i % 1000 == 0 {
                progress(i as f64 / ticks as f64);
            }
        }
        progress(1.0);
        record.wall_seconds = start.elapsed().as_secs_f64();
        record
    }

    /// The plugin's estimate of the largest stable step for this kite at
    /// launch, s (its explicit stability bound).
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

/// Runs every schedule of `app` on the calling thread. The lab runs many
/// flights at once, one per thread, and times the plugin on one core; the
/// physics may still split a tick into islands on the compute task pool.
pub fn single_threaded_schedules(app: &mut App) {
    let mut schedules = app.world_mut().resource_mut::<Schedules>();
    for (_, schedule) in schedules.iter_mut() {
        schedule.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
    }
}
