//! `airtens_lab`: the report's experiments from the command line.
//!
//! ```text
//! airtens_lab stability   # Figure 3: oscillation by kite size
//! airtens_lab steer       # Figure 4: steering angle during a turn
//! airtens_lab tensions    # Figure 5: cable tensions during the turn
//! airtens_lab reproduce   # all three and summary.md
//! airtens_lab wind        # the turbulence field against its model
//! airtens_lab foils       # both foil models' lift and drag
//! airtens_lab trim        # the trim and modes at --wind
//! airtens_lab envelope    # trim, stability and flights from 2 to 14 m/s
//! airtens_lab line        # the tether's weight and drag at 30 and 100 m
//! airtens_lab impact      # tensegrity against rigid into a wall, a pole, the ground
//! airtens_lab track       # the steering-angle hold's step response
//! airtens_lab track --figure-eight  # figure-eights on the wind window
//! airtens_lab sweep       # every combination of parameter ranges (shardable)
//! airtens_lab merge       # sweep shards into the unsharded run's output
//! airtens_lab smallest-stable  # the smallest size that flies, by bisection
//! ```

use airtens_lab::checked::{above, count, within};
use airtens_lab::experiments::{
    Lab, WindCase, convergence, failure, fly_turn, stability, write_steer, write_tensions,
};
use airtens_lab::summary::summary;
use airtens_physics::design::KiteDesign;
use airtens_physics::forces::foil::FoilModel;
use airtens_physics::wind::iec::TurbulenceClass;
use airtens_physics::wind::{
    Intensity, REPORT_NOISE_MAX_STEP, Shear, TurbulenceGrid, TurbulenceSpec,
};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    version,
    about = "Reproduces the tensegrity-kite report's experiments: CSV data and PNG plots"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    common: Common,
}

#[derive(Args)]
struct Common {
    /// Kite design file.
    #[arg(long, global = true, default_value = "assets/kites/reference.kite.ron")]
    design: PathBuf,
    /// Output folder (created if missing).
    #[arg(long, global = true, default_value = "out")]
    out: PathBuf,
    /// Seed of the wind noise.
    #[arg(long, global = true, default_value_t = 1, value_parser = count(0u64, u64::MAX))]
    seed: u64,
    /// Nodes per rod.
    #[arg(long, global = true, default_value_t = 10, value_parser = count(3usize, 200))]
    nodes: usize,
    /// Physics step, s. Without it the step is chosen as the plugin chooses
    /// it by default: the fewest steps per 64 Hz tick within the engine's
    /// stable step and the 40 ms accuracy cap, at most 1 ms in the report's
    /// per-step noise (whose effect depends on the step; given, it must be
    /// at most 1e-3 s there); `impact` takes its own converged 1e-5 s.
    #[arg(long, global = true, value_parser = above(0.0, 0.05, "s"))]
    dt: Option<f64>,
    /// Winds to fly in (default: the report's noise and gusts for
    /// `stability`, and steady wind too for the turn).
    #[arg(long, global = true, value_delimiter = ',')]
    winds: Option<Vec<WindArg>>,
    /// Mean wind speed, m/s.
    #[arg(long, global = true, default_value_t = 6.0, value_parser = within(0.0, 60.0, "m/s"))]
    wind: f64,
    /// Lowest speed of the report's uniform noise, m/s.
    #[arg(long, global = true, default_value_t = 5.0, value_parser = within(0.0, 60.0, "m/s"))]
    noise_min: f64,
    /// Highest speed of the report's uniform noise, m/s.
    #[arg(long, global = true, default_value_t = 7.0, value_parser = within(0.0, 60.0, "m/s"))]
    noise_max: f64,
    /// Gusts: standard deviation of the speed, m/s (0.58 matches the uniform 5-7 noise).
    #[arg(long, global = true, default_value_t = 0.58, value_parser = within(0.0, 30.0, "m/s"))]
    gust_speed: f64,
    /// Gusts: standard deviation of the direction, degrees.
    #[arg(long, global = true, default_value_t = 5.0, value_parser = within(0.0, 90.0, "degrees"))]
    gust_direction: f64,
    /// Gusts: correlation time, s.
    #[arg(long, global = true, default_value_t = 2.0, value_parser = above(0.0, 3600.0, "s"))]
    gust_time: f64,
    /// Worker threads (0: one per core).
    #[arg(long, global = true, default_value_t = 0, value_parser = count(0usize, 1024))]
    threads: usize,
    /// Integrator of the experiments: `implicit` (rods implicit) or
    /// `explicit` (the report's symplectic Euler).
    #[arg(long, global = true, default_value = "implicit")]
    integrator: IntegratorArg,
    /// The wind's height profile, for every wind: `none`,
    /// `power:EXPONENT[:REFERENCE_HEIGHT]` or `log:ROUGHNESS[:REFERENCE_HEIGHT]`
    /// (reference height 10 m unless given; IEC's normal profile is power:0.2).
    #[arg(long, global = true, default_value = "none", value_parser = parse_shear)]
    shear: Shear,
    /// Turbulence category of the IEC normal turbulence model (A+, A, B, C),
    /// for `--winds turbulence` and the size of the IEC gust events.
    #[arg(long, global = true, default_value = "A", value_parser = parse_class)]
    turbulence_class: TurbulenceClass,
    /// A given turbulence intensity sigma_1 / V instead of the category's.
    #[arg(long, global = true, value_parser = within(0.0, 1.0, ""))]
    turbulence_intensity: Option<f64>,
    /// The height that sets the turbulence's length scales (IEC's hub height), m.
    #[arg(long, global = true, default_value_t = 25.0, value_parser = above(0.0, 1000.0, "m"))]
    turbulence_height: f64,
    /// Turbulence grid cells along, across and up the wind.
    #[arg(
        long,
        global = true,
        value_delimiter = ',',
        default_value = "2048,32,32",
        value_parser = count(1usize, 1 << 16)
    )]
    turbulence_cells: Vec<usize>,
    /// Turbulence grid spacing, m.
    #[arg(long, global = true, default_value_t = 2.0, value_parser = above(0.0, 1000.0, "m"))]
    turbulence_spacing: f64,
    /// When the IEC operating gust and direction change begin, s.
    #[arg(long, global = true, default_value_t = 30.0, value_parser = within(0.0, 1e7, "s"))]
    gust_start: f64,
    /// The foil model, overriding the design's: `report` (the report's
    /// curves) or `flat-plate` (a flat plate of the sail's aspect ratio).
    #[arg(long, global = true)]
    foil_model: Option<FoilModelArg>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum FoilModelArg {
    Report,
    FlatPlate,
}

/// Parses `--shear`.
fn parse_shear(s: &str) -> Result<Shear, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let number = |i: usize, what: &str| -> Result<f64, String> {
        parts[i]
            .parse::<f64>()
            .map_err(|_| format!("{what} `{}` is not a number", parts[i]))
    };
    let reference = |what| {
        if parts.len() > 2 {
            number(2, what)
        } else {
            Ok(10.0)
        }
    };
    let shear = match (parts[0], parts.len()) {
        ("none" | "uniform", 1) => Shear::Uniform,
        ("power", 2 | 3) => Shear::PowerLaw {
            exponent: number(1, "exponent")?,
            reference_height: reference("reference height")?,
        },
        ("log", 2 | 3) => Shear::LogLaw {
            roughness: number(1, "roughness length")?,
            reference_height: reference("reference height")?,
        },
        _ => {
            return Err(format!(
                "`{s}`: expected none, power:EXPONENT[:REFERENCE_HEIGHT] or \
                 log:ROUGHNESS[:REFERENCE_HEIGHT]"
            ));
        }
    };
    shear.validate().map_err(|e| e.to_string())?;
    Ok(shear)
}

/// Parses `--turbulence-class`.
fn parse_class(s: &str) -> Result<TurbulenceClass, String> {
    match s.to_ascii_uppercase().as_str() {
        "A+" => Ok(TurbulenceClass::APlus),
        "A" => Ok(TurbulenceClass::A),
        "B" => Ok(TurbulenceClass::B),
        "C" => Ok(TurbulenceClass::C),
        _ => Err(format!("`{s}`: expected A+, A, B or C")),
    }
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum WindArg {
    /// Steady wind.
    Steady,
    /// The report's uniform speed noise, redrawn every step.
    Noise,
    /// Correlated gusts in speed and direction.
    Gusts,
    /// Frozen IEC Kaimal turbulence carried by the mean wind.
    Turbulence,
    /// The IEC extreme operating gust (at --gust-start).
    Eog,
    /// The IEC extreme direction change (at --gust-start).
    Edc,
}

impl From<WindArg> for WindCase {
    fn from(w: WindArg) -> Self {
        match w {
            WindArg::Steady => WindCase::Steady,
            WindArg::Noise => WindCase::Noise,
            WindArg::Gusts => WindCase::Gusts,
            WindArg::Turbulence => WindCase::Turbulence,
            WindArg::Eog => WindCase::OperatingGust,
            WindArg::Edc => WindCase::DirectionChange,
        }
    }
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum IntegratorArg {
    Implicit,
    Explicit,
}

#[derive(Subcommand)]
enum Command {
    /// The size study (section 3.2.1, Figure 3).
    Stability(StabilityArgs),
    /// The turn (section 3.2.2, Figure 4).
    Steer(TurnArgs),
    /// Cable tensions during the turn (Figure 5).
    Tensions(TurnArgs),
    /// The held steering angle and tether tension at several N (convergence in N).
    Converge(ConvergeArgs),
    /// Speed: time per step, stable step and accuracy at several N with both
    /// integrators; cost per kite as kites are added; memory per kite.
    Bench(BenchArgs),
    /// The turbulence field against its model: standard deviations,
    /// spectra, cross-wind correlation, slices and cost.
    Wind,
    /// Lift and drag of both foil models against the angle of attack.
    Foils,
    /// The trim at --wind (a Newton solve on the whole structure) and the
    /// modes there, least stable first.
    Trim(TrimArgs),
    /// The flight envelope: trim, least-damped mode and flights against
    /// wind speed (and size).
    Envelope(EnvelopeArgs),
    /// The collision study: the reference kite and a rigid one into a wall,
    /// a pole and the ground, over seeded orientations and speeds.
    Impact(ImpactArgs),
    /// The tether's weight and drag: the kite on a massless line, a
    /// sagging chain and a chain in the wind, at each length.
    Line(LineArgs),
    /// The steering-angle hold's step response against open-loop full
    /// input, in steady wind and gusts.
    Track(TrackArgs),
    /// Every combination of parameter ranges and seeds, one CSV row per
    /// run (sweep.csv, and sweep.png for two parameters), or one shard of
    /// it (--shard I/N, or a Slurm array's or an indexed Job's index).
    Sweep(SweepArgs),
    /// The smallest size that flies the whole run in every seed, by
    /// bisection.
    SmallestStable(SmallestStableArgs),
    /// Joins sweep shard files into sweep.csv and sweep.png in --out.
    Merge {
        /// The shard files (sweep.shard-I-of-N.csv), or folders holding
        /// them (a Slurm job's output folder).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// All three, and summary.md beside the report's figures.
    Reproduce {
        #[command(flatten)]
        stability: StabilityArgs,
        #[command(flatten)]
        turn: TurnArgs,
    },
}

#[derive(Args, Clone)]
struct ConvergeArgs {
    /// Nodes per rod to compare.
    #[arg(long, value_delimiter = ',', default_value = "10,20,40", value_parser = count(3usize, 200))]
    resolutions: Vec<usize>,
    /// Seconds of full input from launch.
    #[arg(long, default_value_t = 60.0, value_parser = above(0.0, 1e7, "s"))]
    duration: f64,
}

#[derive(Args, Clone)]
struct TrimArgs {
    /// Modes to list.
    #[arg(long, default_value_t = 12, value_parser = count(1usize, 100_000))]
    modes: usize,
    /// List only the modes under this frequency, Hz.
    #[arg(long, default_value_t = airtens_lab::envelope::FLIGHT_MODE_MAX_HZ, value_parser = above(0.0, 1e4, "Hz"))]
    below_hz: f64,
    /// Steering input held, in [-1, 1] (the turned trim: the steering
    /// angle the kite holds).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = within(-1.0, 1.0, ""))]
    input: f64,
}

#[derive(Args, Clone)]
struct ImpactArgs {
    /// Cases per kite (wall, pole and ground in turn).
    #[arg(long, default_value_t = 210, value_parser = count(1usize, 1_000_000))]
    cases: usize,
    /// Cases flown again at half the step to show the figures converged
    /// (the first ones; 0: all).
    #[arg(long, default_value_t = 0, value_parser = count(0usize, 1_000_000))]
    convergence_cases: usize,
}

#[derive(Args, Clone)]
struct LineArgs {
    /// Line lengths, m.
    #[arg(long, value_delimiter = ',', default_values_t = [30.0, 100.0], value_parser = above(0.0, 1e4, "m"))]
    lengths: Vec<f64>,
    /// Segments of the chain.
    #[arg(long, default_value_t = 30, value_parser = count(1usize, 1000))]
    segments: usize,
}

#[derive(Args, Clone)]
struct TrackArgs {
    /// The step, degrees.
    #[arg(long, default_value_t = 15.0, value_parser = within(-90.0, 90.0, "degrees"))]
    target: f64,
    /// The kite's steady angle at full input, degrees (for the tuning).
    #[arg(long, default_value_t = 20.0, value_parser = above(0.0, 90.0, "degrees"))]
    authority: f64,
    /// Its dead time after a step of the input, s.
    #[arg(long, default_value_t = 2.0, value_parser = above(0.0, 600.0, "s"))]
    delay: f64,
    /// Its time constant after the dead time, s.
    #[arg(long, default_value_t = 2.0, value_parser = above(0.0, 3600.0, "s"))]
    lag: f64,
    /// Fly figure-eights instead of the step (eights.csv, .md, .png).
    #[arg(long)]
    figure_eight: bool,
    /// The eight's centre: azimuth, degrees.
    #[arg(long, default_value_t = 0.0, value_parser = within(-90.0, 90.0, "degrees"))]
    centre_azimuth: f64,
    /// The eight's centre: elevation, degrees.
    #[arg(long, default_value_t = 62.0, value_parser = within(0.0, 90.0, "degrees"))]
    centre_elevation: f64,
    /// The eight's width, degrees of azimuth.
    #[arg(long, default_value_t = 60.0, value_parser = above(0.0, 180.0, "degrees"))]
    width: f64,
    /// The eight's height, degrees of elevation.
    #[arg(long, default_value_t = 8.0, value_parser = above(0.0, 90.0, "degrees"))]
    height: f64,
    /// Seconds per loop of the azimuth follower's target.
    #[arg(long, default_value_t = 30.0, value_parser = above(0.0, 3600.0, "s"))]
    period: f64,
    /// How far ahead the azimuth follower aims, in loops.
    #[arg(long, default_value_t = 0.05, value_parser = within(0.0, 1.0, "loops"))]
    look_ahead: f64,
    /// Minutes of figure-eights (after the 20 s climb).
    #[arg(long, default_value_t = 10.0, value_parser = above(0.0, 1e5, "minutes"))]
    minutes: f64,
}

#[derive(Args, Clone)]
struct SweepArgs {
    /// PATH=LO:HI:N (N values from LO to HI), repeated.
    #[arg(long = "param", required = true)]
    params: Vec<String>,
    /// Wind seeds per combination.
    #[arg(long, default_value_t = 1, value_parser = count(1u64, 1_000_000))]
    seeds: u64,
    /// Seconds flown.
    #[arg(long, default_value_t = 60.0, value_parser = above(0.0, 1e7, "s"))]
    duration: f64,
    /// Steering input held from 10 s.
    #[arg(long, default_value_t = 1.0, value_parser = within(-1.0, 1.0, ""))]
    input: f64,
    /// This process's shard, I/N (else SLURM_ARRAY_TASK_ID and _COUNT,
    /// or JOB_COMPLETION_INDEX with --shards).
    #[arg(long)]
    shard: Option<String>,
    /// The number of shards, with JOB_COMPLETION_INDEX.
    #[arg(long, value_parser = count(1usize, 1_000_000))]
    shards: Option<usize>,
}

#[derive(Args, Clone)]
struct SmallestStableArgs {
    /// Smallest size tried, m.
    #[arg(long, default_value_t = 1.5, value_parser = above(0.0, 100.0, "m"))]
    from: f64,
    /// Largest size tried, m.
    #[arg(long, default_value_t = 5.8, value_parser = above(0.0, 100.0, "m"))]
    to: f64,
    /// Wind seeds per size.
    #[arg(long, default_value_t = 4, value_parser = count(1u64, 1_000_000))]
    seeds: u64,
    /// Seconds flown.
    #[arg(long, default_value_t = 60.0, value_parser = above(0.0, 1e7, "s"))]
    duration: f64,
    /// Stop when the bracket is this narrow, m.
    #[arg(long, default_value_t = 0.05, value_parser = above(0.0, 100.0, "m"))]
    tolerance: f64,
}

#[derive(Args, Clone)]
struct BenchArgs {
    /// Nodes per rod to time.
    #[arg(long, value_delimiter = ',', default_value = "5,10,20,40", value_parser = count(3usize, 200))]
    resolutions: Vec<usize>,
    /// The implicit integrator's step, s (the same at every N).
    #[arg(long, default_value_t = 16e-3, value_parser = above(0.0, 0.05, "s"))]
    implicit_dt: f64,
    /// Explicit rows run at this fraction of the plugin's stability estimate.
    #[arg(long, default_value_t = 0.9, value_parser = above(0.0, 1.0, ""))]
    explicit_fraction: f64,
    /// Steps per timing run.
    #[arg(long, default_value_t = 20_000, value_parser = count(1usize, 1_000_000_000))]
    steps: usize,
    /// Timing runs per configuration (the median is reported).
    #[arg(long, default_value_t = 9, value_parser = count(1usize, 10_000))]
    repeats: usize,
    /// Seconds of full right input for the steady turn of each row (0 skips).
    #[arg(long, default_value_t = 60.0, value_parser = within(0.0, 1e7, "s"))]
    accuracy_seconds: f64,
    /// Skip the search for the largest stable step.
    #[arg(long)]
    no_stability_search: bool,
    /// Kites per world for the scaling table.
    #[arg(long, value_delimiter = ',', default_value = "1,8,64,256", value_parser = count(1usize, 1_000_000))]
    kites: Vec<usize>,
    /// Nodes per rod in the scaling and wind tables.
    #[arg(long, default_value_t = 20, value_parser = count(3usize, 200))]
    scaling_nodes: usize,
    /// Skip the table of step cost per wind model.
    #[arg(long)]
    no_wind_table: bool,
    /// Only the game's world table: the reference kite through the plugin at
    /// its defaults on one core, plain and with a 30-segment line, IEC
    /// turbulence with shear and 100 static obstacles, each row's turn
    /// against a 1 ms run; the last line is `world: <factor>x real time at
    /// dt <ms> ms`.
    #[arg(long)]
    world: bool,
    /// Only the changes table: in worlds of `--change-kites` reference kites
    /// at the default step on one core, the extra time of the tick one kite
    /// or one obstacle is spawned or despawned in, and the plugin's systems
    /// against the engine's step.
    #[arg(long)]
    changes: bool,
    /// Only the churn soak: `--churn-kites` reference kites fly for
    /// `--churn-seconds` of simulated time while one kite and one obstacle
    /// are spawned and the previous ones despawned every simulated second;
    /// fails on any error, a non-finite state or a heap that grows. The last
    /// line is `churn: <kites> kites, <n> spawned and despawned over <h> h,
    /// heap <a> -> <half way> -> <b> MiB`.
    #[arg(long)]
    churn: bool,
    /// Kites flying in the churn soak.
    #[arg(long, default_value_t = 100, value_parser = count(1usize, 1_000_000))]
    churn_kites: usize,
    /// Simulated seconds of the churn soak.
    #[arg(long, default_value_t = 3600.0, value_parser = above(0.0, 1e7, "s"))]
    churn_seconds: f64,
    /// Kites per world for the changes table.
    #[arg(long, value_delimiter = ',', default_value = "10,100,400,1000", value_parser = count(1usize, 1_000_000))]
    change_kites: Vec<usize>,
    /// Simulated seconds per timing run of the world table.
    #[arg(long, default_value_t = 40.0, value_parser = above(0.0, 1e7, "s"))]
    world_seconds: f64,
    /// Seconds of full right input for the world table's turns (the turn
    /// settles slowly: 90 s puts the steady wind's within 0.1% of its end).
    #[arg(long, default_value_t = 90.0, value_parser = above(0.0, 1e7, "s"))]
    world_turn_seconds: f64,
}

#[derive(Args, Clone)]
struct EnvelopeArgs {
    /// Kite sizes (spine length), m (default: the design's own).
    #[arg(long, value_delimiter = ',', value_parser = above(0.0, 100.0, "m"))]
    sizes: Option<Vec<f64>>,
    /// The analysis' wind speeds: from,to,step in m/s.
    #[arg(long, value_delimiter = ',', default_value = "2,14,0.25", value_parser = within(0.0, 60.0, "m/s"))]
    speeds: Vec<f64>,
    /// Wind speeds to fly, m/s.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "2,3,4,5,6,7,8,9,10,11,12,13,14",
        value_parser = within(0.0, 60.0, "m/s")
    )]
    flight_speeds: Vec<f64>,
    /// Seconds per flight.
    #[arg(long, default_value_t = 120.0, value_parser = above(0.0, 1e7, "s"))]
    flight_duration: f64,
    /// Gust seeds per speed and integrator (0: the steady flights only).
    #[arg(long, default_value_t = 2, value_parser = count(0usize, 1_000_000))]
    seeds: usize,
    /// Integrators to fly.
    #[arg(long, value_delimiter = ',', default_value = "implicit,explicit")]
    integrators: Vec<IntegratorArg>,
    /// The implicit flights' step, s (default: chosen, as the plugin does).
    #[arg(long, value_parser = above(0.0, 0.05, "s"))]
    implicit_dt: Option<f64>,
    /// The explicit flights' step, s (default: chosen, as the plugin does:
    /// half its stability bound).
    #[arg(long, value_parser = above(0.0, 0.05, "s"))]
    explicit_dt: Option<f64>,
    /// Sideways launch offset, degrees (seeds the asymmetric modes).
    #[arg(long, default_value_t = 2.0, value_parser = within(-90.0, 90.0, "degrees"))]
    yaw_kick: f64,
    /// Only the analysis, no flights.
    #[arg(long)]
    no_flights: bool,
}

#[derive(Args, Clone)]
struct StabilityArgs {
    /// Kite sizes (spine length), m.
    #[arg(long, value_delimiter = ',', default_value = "2.9,3.3,3.9,5.8", value_parser = above(0.0, 100.0, "m"))]
    sizes: Vec<f64>,
    /// Simulated seconds per size.
    #[arg(long, default_value_t = 120.0, value_parser = above(0.0, 1e7, "s"))]
    duration: f64,
    /// Sideways launch offset of the size study, degrees (excites the
    /// sideways modes that speed-only noise cannot).
    #[arg(long, default_value_t = 10.0, value_parser = within(-90.0, 90.0, "degrees"))]
    yaw_kick: f64,
    /// Wind seeds per size (from --seed on); with more than one,
    /// `stability_summary.md` gives crashes and spans over the seeds.
    #[arg(long, default_value_t = 1, value_parser = count(1usize, 1_000_000))]
    seeds: usize,
}

#[derive(Args, Clone)]
struct TurnArgs {
    /// When full right input starts, s.
    #[arg(long, default_value_t = 20.0, value_parser = within(0.0, 1e7, "s"))]
    turn_start: f64,
    /// When it is released, s.
    #[arg(long, default_value_t = 100.0, value_parser = within(0.0, 1e7, "s"))]
    turn_end: f64,
    /// Simulated seconds.
    #[arg(long, default_value_t = 160.0, value_parser = above(0.0, 1e7, "s"))]
    turn_duration: f64,
}

/// Seconds at the start left out of the summary's measures (launch transient).
const SETTLE: f64 = 20.0;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => match e.strip_prefix(airtens_lab::sweep::USAGE) {
            // A command line that cannot be carried out: exit code 2.
            Some(usage) => {
                eprintln!("error: {usage}");
                ExitCode::from(2)
            }
            None => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
    }
}

/// The winds a command flies in: those asked for, or `default`; refused
/// with the step if one of them needs a smaller one.
fn winds(c: &Common, default: &[WindCase]) -> Result<Vec<WindCase>, String> {
    let winds: Vec<WindCase> = match &c.winds {
        Some(w) => w.iter().map(|&w| w.into()).collect(),
        None => default.to_vec(),
    };
    if let Some(dt) = c.dt
        && dt > REPORT_NOISE_MAX_STEP
        && winds.iter().any(|w| w.needs_small_step())
    {
        return Err(format!(
            "--dt {dt} s with the report's uniform noise: that noise is redrawn every step, so its \
             effect on the kite depends on the step (it shrinks as the step shrinks); its runs \
             need --dt <= {REPORT_NOISE_MAX_STEP} s (or no --dt: the chosen step keeps it). For \
             a larger step fly the other winds, e.g. --winds steady,gusts"
        ));
    }
    Ok(winds)
}

/// The one wind of a command that flies in one (`--winds`, or `default`),
/// with the same step check as [`winds`].
fn one_wind(c: &Common, default: WindCase) -> Result<WindCase, String> {
    match winds(c, &[default])?.as_slice() {
        &[wind] => Ok(wind),
        more => Err(format!(
            "{}this command flies in one wind, --winds gave {}",
            airtens_lab::sweep::USAGE,
            more.len()
        )),
    }
}

/// The three grid sizes of `--turbulence-cells`.
fn turbulence_cells(points: &[usize]) -> Result<[usize; 3], String> {
    <[usize; 3]>::try_from(points).map_err(|_| {
        format!(
            "--turbulence-cells takes three counts (along, across, up), got {}",
            points.len()
        )
    })
}

/// Says on stderr which flights failed (froze or went non-finite) and
/// errs, after their outputs were written with the failure marked.
fn check_flights(failures: Vec<String>, total: usize) -> Result<(), String> {
    if failures.is_empty() {
        return Ok(());
    }
    for f in &failures {
        eprintln!("error: {f}");
    }
    Err(format!(
        "{} of {total} flights failed; their CSV rows are marked `failed` and the figures stop \
         where they froze",
        failures.len()
    ))
}

fn run(cli: Cli) -> Result<(), String> {
    let c = &cli.common;
    // Merging shard files reads no design and flies nothing.
    if let Command::Merge { files } = &cli.command {
        std::fs::create_dir_all(&c.out).map_err(|e| format!("{}: {e}", c.out.display()))?;
        for path in airtens_lab::sweep::merge(&c.out, files)? {
            println!("wrote {}", path.display());
        }
        return Ok(());
    }
    let lab = &lab_from(c)?;
    match &cli.command {
        Command::Stability(s) => run_stability(lab, c, s),
        Command::Steer(t) => run_turn(lab, c, t, false),
        Command::Tensions(t) => run_turn(lab, c, t, true),
        Command::Converge(a) => run_converge(lab, c, a),
        Command::Bench(b) => bench(lab, b),
        Command::Trim(a) => trim(lab, a.modes, a.below_hz, a.input),
        Command::Envelope(e) => envelope(lab, e),
        Command::Impact(a) => run_impact(lab, a),
        Command::Track(a) => run_track(lab, a),
        Command::Sweep(a) => run_sweep_command(lab, c, a),
        Command::SmallestStable(a) => run_smallest(lab, c, a),
        Command::Merge { .. } => unreachable!("merged above"),
        Command::Line(a) => run_line(lab, a),
        Command::Wind => run_wind(lab),
        Command::Foils => run_foils(lab),
        Command::Reproduce { stability, turn } => run_reproduce(lab, c, stability, turn),
    }
}

/// The lab the command line describes: its design loaded, its output folder made.
fn lab_from(c: &Common) -> Result<Lab, String> {
    // (Every number was checked where it was parsed: see `checked`.)
    let design = KiteDesign::load(&c.design).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&c.out).map_err(|e| format!("{}: {e}", c.out.display()))?;
    let lab = Lab {
        design,
        nodes: c.nodes,
        dt: c.dt,
        seed: c.seed,
        wind_speed: c.wind,
        noise: (c.noise_min, c.noise_max),
        gusts: (c.gust_speed, c.gust_direction, c.gust_time),
        yaw_kick: 0.0,
        threads: c.threads,
        integrator: match c.integrator {
            IntegratorArg::Implicit => airtens_physics::sim::Integrator::ImplicitRods,
            IntegratorArg::Explicit => airtens_physics::sim::Integrator::SymplecticEuler,
        },
        shear: c.shear,
        turbulence: TurbulenceSpec {
            intensity: match c.turbulence_intensity {
                Some(i) => Intensity::Given(i),
                None => Intensity::Class(c.turbulence_class),
            },
            height: c.turbulence_height,
            grid: TurbulenceGrid {
                cells: turbulence_cells(&c.turbulence_cells)?,
                spacing: [c.turbulence_spacing; 3],
            },
            seed: c.seed,
        },
        gust_class: c.turbulence_class,
        gust_start: c.gust_start,
        foil_model: c.foil_model.map(|m| match m {
            FoilModelArg::Report => FoilModel::Report,
            FoilModelArg::FlatPlate => FoilModel::FlatPlate,
        }),
        out: c.out.clone(),
    };
    lab.turbulence.validate().map_err(|e| e.to_string())?;
    Ok(lab)
}

/// The winds of the size study, unless --winds says.
const SIZE_WINDS: [WindCase; 2] = [WindCase::Noise, WindCase::Gusts];

/// The winds of the turn, unless --winds says.
const TURN_WINDS: [WindCase; 3] = [WindCase::Steady, WindCase::Noise, WindCase::Gusts];

/// The turn of `t` in `winds`.
fn turn_of(lab: &Lab, t: &TurnArgs, winds: &[WindCase]) -> airtens_lab::experiments::TurnRuns {
    fly_turn(lab, winds, (t.turn_start, t.turn_end), t.turn_duration)
}

/// The size study's failed flights, named.
fn size_failures(runs: &[airtens_lab::experiments::SizeRun]) -> Vec<String> {
    runs.iter()
        .filter_map(|r| {
            failure(
                &format!("{} m kite in {}", r.size, r.wind.name()),
                &r.record,
            )
        })
        .collect()
}

/// The turn's failed flights, named.
fn turn_failures(t: &airtens_lab::experiments::TurnRuns) -> Vec<String> {
    t.runs
        .iter()
        .filter_map(|(w, r)| failure(&format!("the turn in {}", w.name()), r))
        .collect()
}

/// Prints the steps the flights took.
fn steps_of(records: Vec<&airtens_harness::FlightRecord>) {
    println!(
        "steps: {}",
        airtens_harness::StepsTaken::of_all(records).describe()
    );
}

/// Prints the files written into the lab's output folder.
fn wrote(lab: &Lab, names: &[&str]) {
    for n in names {
        println!("wrote {}", lab.out.join(n).display());
    }
}

/// `stability`: the size study.
fn run_stability(lab: &Lab, c: &Common, s: &StabilityArgs) -> Result<(), String> {
    let winds = winds(c, &SIZE_WINDS)?;
    let runs = stability(
        &lab.with_yaw_kick(s.yaw_kick),
        &winds,
        &s.sizes,
        s.duration,
        s.seeds,
    )?;
    for r in &runs {
        println!(
            "{:>12} {:>4} m seed {}: {}, oscillation span {:.2} m{}",
            r.wind.name(),
            r.size,
            r.seed,
            r.record
                .crashed_at
                .map_or("no crash".into(), |t| format!("crashed at {t:.1} s")),
            r.oscillation_span(SETTLE),
            airtens_lab::summary::margin_note(r.record.smallest_margin.as_ref())
        );
    }
    steps_of(runs.iter().map(|r| &r.record).collect());
    wrote(lab, &["stability.csv", "stability.png"]);
    if s.seeds > 1 {
        print!(
            "{}",
            airtens_lab::experiments::seed_summary(
                &runs,
                airtens_lab::experiments::SEED_SUMMARY_SETTLE
            )
        );
        wrote(lab, &["stability_summary.md"]);
    }
    check_flights(size_failures(&runs), runs.len())?;
    Ok(())
}

/// `converge`: the held angle and tension at several N.
fn run_converge(lab: &Lab, c: &Common, a: &ConvergeArgs) -> Result<(), String> {
    let ConvergeArgs {
        resolutions,
        duration,
    } = a;
    if c.winds.is_some() {
        return Err("converge flies in steady wind only; drop --winds".into());
    }
    let runs = convergence(lab, resolutions, *duration);
    println!("| N | dt (ms) | steering angle (deg) | tether tension (N) | wall (s) |");
    println!("|---|---|---|---|---|");
    for r in &runs {
        println!(
            "| {} | {:.4} | {:.3} | {:.2} | {:.1} |{}",
            r.nodes,
            r.dt * 1e3,
            r.angle,
            r.tension,
            r.wall,
            if r.failure.is_some() { " FAILED" } else { "" }
        );
    }
    let failed: Vec<String> = runs.iter().filter_map(|r| r.failure.clone()).collect();
    check_flights(failed, runs.len())?;
    Ok(())
}

/// `impact`: the collision study.
fn run_impact(lab: &Lab, a: &ImpactArgs) -> Result<(), String> {
    let ImpactArgs {
        cases,
        convergence_cases,
    } = a;
    if *cases < 3 || convergence_cases > cases {
        return Err(format!(
            "--cases must be at least 3 and --convergence-cases at most --cases, got \
                 {cases} and {convergence_cases}"
        ));
    }
    let again = if *convergence_cases == 0 {
        *cases
    } else {
        *convergence_cases
    };
    let (md, converged) = airtens_lab::impact::impact_study(lab, *cases, again)?;
    print!("{md}");
    std::fs::write(lab.out.join("impact.md"), &md).map_err(|e| e.to_string())?;
    wrote(lab, &["impact.csv", "impact.md", "impact.png"]);
    if !converged {
        return Err(
            "a median moved by 5 % or more when the step was halved: the figures have not \
                 converged; try a smaller --dt"
                .into(),
        );
    }
    Ok(())
}

/// `track`: the angle hold's step response, or figure-eights.
fn run_track(lab: &Lab, a: &TrackArgs) -> Result<(), String> {
    let TrackArgs {
        target,
        authority,
        delay,
        lag,
        figure_eight,
        centre_azimuth,
        centre_elevation,
        width,
        height,
        period,
        look_ahead,
        minutes,
    } = a;
    let tuning = airtens_lab::track::Tuning {
        authority: *authority,
        delay: *delay,
        lag: *lag,
    };
    if *figure_eight {
        let path = airtens_physics::control::guidance::FigureEight {
            centre: airtens_physics::control::guidance::WindowPoint {
                azimuth: *centre_azimuth,
                elevation: *centre_elevation,
            },
            width: *width,
            height: *height,
        };
        path.check()
            .map_err(|e| format!("{}{e}", airtens_lab::sweep::USAGE))?;
        let plan = airtens_lab::eights::EightPlan {
            path,
            period: *period,
            look_ahead: *look_ahead,
            tuning,
            duration: airtens_lab::eights::JOIN_AT + 60.0 * minutes,
        };
        let md = airtens_lab::eights::eights_study(lab, &plan)?;
        print!("{md}");
        wrote(lab, &["eights.csv", "eights.md", "eights.png"]);
        return Ok(());
    }
    if !target.is_finite() || *target == 0.0 {
        return Err(format!("--target must be finite and not 0, got {target}"));
    }
    let md = airtens_lab::track::track_study(lab, *target, tuning)?;
    print!("{md}");
    wrote(lab, &["track.csv", "track.md", "track.png"]);
    Ok(())
}

/// `sweep`: every combination of parameter ranges, or one shard of it.
fn run_sweep_command(lab: &Lab, c: &Common, a: &SweepArgs) -> Result<(), String> {
    use airtens_lab::sweep::{Param, Sweep, USAGE, run_sweep, shard_from};
    let SweepArgs {
        params,
        seeds,
        duration,
        input,
        shard,
        shards,
    } = a;
    let params = params
        .iter()
        .map(|p| Param::parse(p, &lab.design))
        .collect::<Result<Vec<_>, _>>()?;
    if !(duration.is_finite() && *duration > airtens_lab::sweep::STEER_AT) {
        return Err(format!(
            "{USAGE}--duration must be longer than {} s, got {duration}",
            airtens_lab::sweep::STEER_AT
        ));
    }
    let wind = one_wind(c, WindCase::Steady)?;
    let shard = shard_from(shard.as_deref(), *shards)?;
    let sweep = Sweep {
        params,
        seeds: *seeds,
        duration: *duration,
        input: *input,
        wind,
    };
    for path in run_sweep(lab, &sweep, shard)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// `smallest-stable`: the smallest size that flies every seed.
fn run_smallest(lab: &Lab, c: &Common, a: &SmallestStableArgs) -> Result<(), String> {
    use airtens_lab::sweep::USAGE;
    let SmallestStableArgs {
        from,
        to,
        seeds,
        duration,
        tolerance,
    } = a;
    if from >= to {
        return Err(format!(
            "{USAGE}--from and --to must be sizes with from < to, got {from} and {to}"
        ));
    }
    let wind = one_wind(c, WindCase::Gusts)?;
    let found = airtens_lab::smallest::smallest_stable(
        lab,
        wind,
        (*from, *to),
        *seeds,
        *duration,
        *tolerance,
    );
    let md = airtens_lab::smallest::report(&found, wind, *seeds, *duration);
    std::fs::write(lab.out.join("smallest_stable.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    wrote(lab, &["smallest_stable.md"]);
    Ok(())
}

/// `line`: the tether's weight and drag.
fn run_line(lab: &Lab, a: &LineArgs) -> Result<(), String> {
    let LineArgs { lengths, segments } = a;
    if *segments < 2 {
        return Err(format!(
            "--segments must be at least 2 (a chain), got {segments}"
        ));
    }
    print!(
        "{}",
        airtens_lab::line::line_study(lab, lengths, *segments)?
    );
    wrote(lab, &["line.csv", "line.md", "line.png"]);
    Ok(())
}

/// `wind`: the turbulence field against its model.
fn run_wind(lab: &Lab) -> Result<(), String> {
    print!("{}", airtens_lab::turbulence::turbulence_report(lab)?);
    wrote(
        lab,
        &[
            "turbulence.md",
            "turbulence_spectra.csv",
            "turbulence_spectra.png",
            "turbulence_correlation.csv",
            "turbulence_correlation.png",
            "turbulence_slices.png",
        ],
    );
    Ok(())
}

/// `foils`: lift and drag of both foil models.
fn run_foils(lab: &Lab) -> Result<(), String> {
    airtens_lab::foil_curves::foil_curves(lab)?;
    println!(
        "| sail of the {} m kite, steady {} m/s, 60 s | angle of attack (deg) | aspect ratio |",
        lab.design.size, lab.wind_speed
    );
    println!("|---|---|---|");
    for (name, alpha, aspect) in airtens_lab::foil_curves::operating_points(lab, 60.0) {
        println!("| {name} | {alpha:.1} | {aspect:.2} |");
    }
    wrote(lab, &["foils.csv", "foils.png"]);
    Ok(())
}

/// `reproduce`: the size study, the turn and the summary beside the report.
fn run_reproduce(lab: &Lab, c: &Common, s: &StabilityArgs, turn: &TurnArgs) -> Result<(), String> {
    if c.winds.is_some() {
        return Err("reproduce flies every wind of the report's figures; drop --winds".into());
    }
    let runs = stability(
        &lab.with_yaw_kick(s.yaw_kick),
        &winds(c, &SIZE_WINDS)?,
        &s.sizes,
        s.duration,
        s.seeds,
    )?;
    let turn = turn_of(lab, turn, &winds(c, &TURN_WINDS)?);
    write_steer(lab, &turn)?;
    write_tensions(lab, &turn)?;
    let md = summary(&runs, &turn, SETTLE)?;
    std::fs::write(lab.out.join("summary.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    steps_of(
        runs.iter()
            .map(|r| &r.record)
            .chain(turn.runs.iter().map(|(_, r)| r))
            .collect(),
    );
    wrote(
        lab,
        &[
            "stability.csv",
            "stability.png",
            "steer.csv",
            "steer.png",
            "tensions.csv",
            "tensions.png",
            "summary.md",
        ],
    );
    let mut failed = size_failures(&runs);
    failed.extend(turn_failures(&turn));
    check_flights(failed, runs.len() + turn.runs.len())?;
    Ok(())
}

/// `steer` and `tensions`: the turn, and what each writes of it.
fn run_turn(lab: &Lab, c: &Common, t: &TurnArgs, tensions: bool) -> Result<(), String> {
    let runs = turn_of(lab, t, &winds(c, &TURN_WINDS)?);
    let files = if tensions {
        write_tensions(lab, &runs)?;
        ["tensions.csv", "tensions.png"]
    } else {
        write_steer(lab, &runs)?;
        ["steer.csv", "steer.png"]
    };
    steps_of(runs.runs.iter().map(|(_, r)| r).collect());
    wrote(lab, &files);
    check_flights(turn_failures(&runs), runs.runs.len())?;
    Ok(())
}

/// Prints the trim at the lab's wind and its modes; errs if there is none.
fn trim(lab: &Lab, modes: usize, below_hz: f64, input: f64) -> Result<(), String> {
    let (mut sim, id) = airtens_lab::envelope::kite_sim(lab, lab.design.size, lab.wind_speed)?;
    if let Some(k) = sim.kite_mut(id) {
        k.input = input;
    }
    let start = std::time::Instant::now();
    let s = sim
        .kite_stability(id, &airtens_physics::analysis::TrimOptions::default())
        .map_err(|e| e.to_string())?;
    println!(
        "{} at {} m/s, input {input}: trim in {} Newton steps (largest force left {:.1e} N), \
         elevation {:.2} deg, steering angle {:.2} deg, tether tension {:.2} N; {} modes ({}); \
         analysis {:.0} ms",
        lab.design.name,
        lab.wind_speed,
        s.trim.iterations,
        s.trim.residual,
        s.elevation,
        sim.kite(id)
            .and_then(|k| k.sample())
            .map_or(f64::NAN, |k| k.steering_angle),
        s.tether_tension,
        s.modes.len(),
        if s.is_stable() {
            "all decay"
        } else {
            "some grow"
        },
        start.elapsed().as_secs_f64() * 1e3
    );
    println!(
        "| mode | frequency (Hz) | damping ratio | growth (1/s) | lateral | elevation | radial | roll | pitch | yaw | deformation |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for m in s
        .modes
        .iter()
        .filter(|m| m.mode.frequency() < below_hz)
        .take(modes)
    {
        let h = m.shares;
        println!(
            "| {} | {:.3} | {:+.4} | {:+.4} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
            m.kind,
            m.mode.frequency(),
            m.mode.damping_ratio(),
            m.mode.growth_rate(),
            h.lateral,
            h.elevation,
            h.radial,
            h.roll,
            h.pitch,
            h.yaw,
            h.deformation
        );
    }
    Ok(())
}

/// The flight envelope (see `airtens_lab::envelope`).
fn envelope(lab: &Lab, e: &EnvelopeArgs) -> Result<(), String> {
    use airtens_lab::envelope::*;
    let [from, to, step] = <[f64; 3]>::try_from(e.speeds.as_slice()).map_err(|_| {
        format!(
            "--speeds takes from,to,step, got {} numbers",
            e.speeds.len()
        )
    })?;
    if !(from > 0.0 && to >= from && step > 0.0 && (to - from) / step <= 1000.0) {
        return Err(format!(
            "--speeds {from},{to},{step}: need 0 < from <= to and a step giving at most 1000 speeds"
        ));
    }
    let mut speeds: Vec<f64> = (0..=((to - from) / step + 1e-9).floor() as usize)
        .map(|k| from + k as f64 * step)
        .collect();
    // Every speed flown is analysed too.
    if !e.no_flights {
        speeds.extend(e.flight_speeds.iter().copied());
    }
    speeds.sort_by(f64::total_cmp);
    speeds.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let plan = EnvelopePlan {
        sizes: e.sizes.clone().unwrap_or_else(|| vec![lab.design.size]),
        speeds,
        flight_speeds: if e.no_flights {
            Vec::new()
        } else {
            e.flight_speeds.clone()
        },
        flight_duration: e.flight_duration,
        seeds: e.seeds,
        integrators: e
            .integrators
            .iter()
            .map(|i| match i {
                IntegratorArg::Implicit => (
                    airtens_physics::sim::Integrator::ImplicitRods,
                    e.implicit_dt,
                ),
                IntegratorArg::Explicit => (
                    airtens_physics::sim::Integrator::SymplecticEuler,
                    e.explicit_dt,
                ),
            })
            .collect(),
        yaw_kick: e.yaw_kick,
    };
    let mut points = Vec::new();
    let mut onsets = Vec::new();
    for &size in &plan.sizes {
        eprintln!(
            "analysing the {size} m kite at {} speeds",
            plan.speeds.len()
        );
        let (p, onset) = sweep(lab, size, &plan.speeds)?;
        for q in &p {
            if let Err(why) = &q.result {
                eprintln!("{size} m at {} m/s: {why}", q.speed);
            }
        }
        points.extend(p);
        onsets.extend(onset);
    }
    if points.iter().all(|p| p.result.is_err()) {
        return Err("no trim at any speed swept".into());
    }
    let flights = fly(lab, &plan);
    let md = write_envelope(lab, &plan, &points, &onsets, &flights)?;
    print!("{md}");
    for n in [
        "envelope.csv",
        "envelope_modes.csv",
        "envelope_flights.csv",
        "envelope.png",
        "envelope.md",
    ] {
        println!("wrote {}", lab.path(n).display());
    }
    let failed: Vec<String> = flights
        .iter()
        .filter(|f| f.verdict == "failed")
        .map(|f| {
            format!(
                "{} m at {} m/s in {} ({}): the flight went non-finite",
                f.size,
                f.speed,
                f.wind.name(),
                f.integrator_name()
            )
        })
        .collect();
    check_flights(failed, flights.len())
}

/// Counts live heap bytes, for the memory per kite.
struct CountingAllocator;

static LIVE_BYTES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts sizes.
unsafe impl std::alloc::GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        LIVE_BYTES.fetch_add(layout.size(), std::sync::atomic::Ordering::Relaxed);
        // SAFETY: the caller's layout is passed on unchanged.
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        LIVE_BYTES.fetch_sub(layout.size(), std::sync::atomic::Ordering::Relaxed);
        // SAFETY: `ptr` came from `alloc` with this layout.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn live_bytes() -> usize {
    LIVE_BYTES.load(std::sync::atomic::Ordering::Relaxed)
}

/// `bench --world`: the game's world table, written to `world.md`; fails
/// when a world went unhealthy or did not fly its turn.
fn world_bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    use airtens_lab::world::*;
    if lab.dt.is_some() {
        return Err(
            "bench --world measures the plugin's default (chosen) step: drop --dt".to_owned(),
        );
    }
    eprintln!(
        "world: the design of --design at N = {WORLD_NODES}, the implicit rods, the chosen step \
         and the worlds' own winds (--nodes, --integrator, --winds, --shear and the turbulence \
         intensity are not used; the turbulence grid and seed are)"
    );
    let rows = world_table(
        lab,
        (10.0, b.world_seconds, b.repeats.max(1)),
        b.world_turn_seconds,
        |what| eprintln!("world: {what}"),
    );
    let mut md = format!(
        "The game's world ({}, N = {WORLD_NODES}, through the plugin at its default settings \
         (the step chosen), Bevy's 64 Hz tick, one core: single-threaded schedules, no islands; \
         medians of {} runs of {} s after 10 s of warm-up, full right input; the line: {WORLD_SEGMENTS} \
         segments of the `line` study's line; the wind: IEC turbulence at {} % with power-law \
         shear 0.2 at 25 m; the obstacles: poles and boxes 6 m apart around the anchor, clear of \
         the line. Plugin: the plugin's systems per tick; whole frame: `App::update`, Bevy's own \
         frame included. Turns: mean over the last third of {} s, against the same world at a \
         fixed 1 ms step):\n\n",
        lab.design.name,
        b.repeats.max(1),
        b.world_seconds,
        100.0 * WORLD_TURBULENCE_INTENSITY,
        b.world_turn_seconds,
    );
    md += &world_markdown(&rows);
    std::fs::write(lab.out.join("world.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    println!("wrote {}", lab.out.join("world.md").display());
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| {
            !r.healthy || r.turn.is_none() || r.reference.is_none() || r.cost.obstacle_contacts > 0
        })
        .map(|r| r.case.name)
        .collect();
    if let Some(line) = world_line(&rows) {
        println!("{line}");
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "these worlds went unhealthy, touched an obstacle or did not fly their turn: {}",
            failed.join(", ")
        ))
    }
}

/// `bench --churn`: the churn soak, written to `churn.md`; fails on an
/// error, a non-finite state or a growing heap.
fn churn_bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    let r = airtens_lab::changes::churn_soak(
        &lab.design,
        b.scaling_nodes,
        b.churn_kites,
        b.churn_seconds,
        Some(&live_bytes),
        |what| eprintln!("churn: {what}"),
    );
    let mib = |b: usize| b as f64 / 1048576.0;
    let heap = r.heap.map_or(
        "not measured (under two minutes)".to_owned(),
        |[a, h, b]| format!("{:.2} -> {:.2} -> {:.2} MiB", mib(a), mib(h), mib(b)),
    );
    let md = format!(
        "Churn soak ({}, N = {}, the chosen step, one core): {} kites flying for {:.0} s of \
         simulated time while one kite and one obstacle were spawned and the previous ones \
         despawned every simulated second ({} of each), in {:.0} s of wall time. Errors: {}. \
         Every particle finite at every check: {}. Heap after the first minute, half way and \
         at the end: {heap}{}.\n",
        lab.design.name,
        b.scaling_nodes,
        r.kites,
        r.seconds,
        r.churned,
        r.wall_seconds,
        r.errors.len(),
        if r.finite { "yes" } else { "no" },
        if r.heap_flat() {
            " (flat over the second half)"
        } else {
            " (it grew over the second half)"
        },
    );
    std::fs::write(lab.out.join("churn.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    for e in r.errors.iter().take(10) {
        eprintln!("error: {e}");
    }
    println!(
        "churn: {} kites, {} spawned and despawned over {:.2} h, heap {heap}",
        r.kites,
        r.churned,
        r.seconds / 3600.0
    );
    if r.passed() {
        Ok(())
    } else {
        Err("the churn soak failed: an error, a non-finite state or a growing heap".to_owned())
    }
}

/// `bench --changes`: what a change to the world costs, written to
/// `changes.md`.
fn changes_bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    let rows = airtens_lab::changes::change_table(
        &lab.design,
        b.scaling_nodes,
        &b.change_kites,
        b.repeats.max(1),
        |what| eprintln!("changes: {what}"),
    );
    let md = format!(
        "Changes to the world ({}, N = {}, the chosen step, one core): the plugin's systems \
         per 64 Hz tick, the engine's step in it, and the extra time of the tick a kite or an \
         obstacle is spawned or despawned in (medians of {} changes each).\n\n{}",
        lab.design.name,
        b.scaling_nodes,
        b.repeats.max(1),
        airtens_lab::changes::change_markdown(&rows)
    );
    std::fs::write(lab.out.join("changes.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    println!("wrote {}", lab.out.join("changes.md").display());
    Ok(())
}

fn bench(lab: &Lab, b: &BenchArgs) -> Result<(), String> {
    use airtens_harness::{SUBSTEPS, Workload, steady_turn};
    use airtens_lab::bench::*;
    if b.world {
        return world_bench(lab, b);
    }
    if b.churn {
        return churn_bench(lab, b);
    }
    if b.changes {
        return changes_bench(lab, b);
    }
    let plan = BenchPlan {
        design: lab.design.clone(),
        resolutions: b.resolutions.clone(),
        implicit_dt: b.implicit_dt,
        explicit_fraction: b.explicit_fraction,
        steps: b.steps,
        repeats: b.repeats.max(1),
        search_stability: !b.no_stability_search,
        accuracy_seconds: b.accuracy_seconds,
    };
    let reference = (b.accuracy_seconds > 0.0).then(|| {
        eprintln!("reference turn: N = 40, explicit, half the stability estimate");
        let w = Workload::Design(Box::new(lab.design.clone()));
        let dt =
            0.5 * stability_estimate(&w, 40, airtens_physics::sim::Integrator::SymplecticEuler);
        steady_turn(
            &lab.design,
            40,
            airtens_physics::sim::Integrator::SymplecticEuler,
            dt,
            b.accuracy_seconds,
        )
        .map(|s| (40, dt, s))
    });
    let reference = reference.flatten();
    let rows = step_table(&plan, |what| eprintln!("timing {what}"));
    let mut md = format!(
        "Step table (medians of {} runs of {} steps, {} substeps per fixed tick, one core):\n\n",
        plan.repeats, plan.steps, SUBSTEPS
    );
    md += &step_table_markdown(&rows, reference);
    eprintln!("timing many kites");
    let scaling = scaling_table(
        &lab.design,
        b.scaling_nodes,
        &b.kites,
        b.implicit_dt,
        plan.steps,
        plan.repeats,
        Some(&live_bytes),
    );
    md += &format!(
        "\nMany kites (reference kite, N = {}, implicit rods, dt = {} ms):\n\n",
        b.scaling_nodes,
        b.implicit_dt * 1e3
    );
    md += &scaling_markdown(&scaling);
    if !b.no_wind_table {
        eprintln!("timing the winds");
        let winds = wind_table(
            lab,
            b.scaling_nodes,
            b.implicit_dt,
            plan.steps,
            plan.repeats,
        );
        md += &format!(
            "\nWinds (reference kite, N = {}, implicit rods, dt = {} ms, full right input; \
             shear: power law 0.2 at 25 m; turbulence: intensity {} %, {:?} cells):\n\n",
            b.scaling_nodes,
            b.implicit_dt * 1e3,
            100.0 * airtens_lab::bench::BENCH_TURBULENCE_INTENSITY,
            lab.turbulence.grid.cells
        );
        md += &wind_markdown(&winds);
    }
    eprintln!("timing obstacles");
    md += &format!(
        "\nObstacles (reference kite, N = {}, implicit rods, dt = {} ms, full right input, steady wind; poles and boxes nearby, none touched):\n\n",
        b.scaling_nodes,
        b.implicit_dt * 1e3
    );
    md += &obstacle_table(
        lab,
        b.scaling_nodes,
        b.implicit_dt,
        plan.steps,
        plan.repeats,
    );
    eprintln!("timing segmented tethers");
    md += &format!(
        "\nThe tether as a chain ({}, N = {}, implicit, dt = {} ms, full right input, the `line` \
         study's line: 2.5 g/m, 2 mm, sagging and dragged), through the plugin:\n\n",
        lab.design.name,
        b.scaling_nodes,
        b.implicit_dt * 1e3,
    );
    md += &airtens_lab::bench::line_table(
        lab,
        b.scaling_nodes,
        b.implicit_dt,
        (plan.steps, plan.repeats),
        plan.search_stability,
    );
    eprintln!("timing the trim and stability analysis");
    md += &format!(
        "\nTrim from launch and stability analysis ({}, steady 6 m/s, medians of {} runs, one core):\n\n",
        lab.design.name, plan.repeats
    );
    md += &analysis_table(&lab.design, &[10, 20], plan.repeats);
    std::fs::write(lab.out.join("bench.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    println!("wrote {}", lab.out.join("bench.md").display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;
    use clap::error::ErrorKind;

    /// Every option that takes a value refuses `NaN` unless it takes a
    /// name, a path or a list of words: an option for a number added
    /// without its check at the door fails here.
    #[test]
    fn every_numeric_option_refuses_nan() {
        let words = ["design", "out", "param", "shard"];
        let cli = Cli::command();
        let mut refused = 0;
        for sub in cli.get_subcommands() {
            let global = cli.get_arguments().map(|a| (a, true));
            for (arg, is_global) in global.chain(sub.get_arguments().map(|a| (a, false))) {
                let Some(long) = arg.get_long() else { continue };
                if !arg.get_action().takes_values() {
                    continue;
                }
                let flag = format!("--{long}=NaN");
                let args = if is_global {
                    ["airtens_lab", flag.as_str(), sub.get_name()]
                } else {
                    ["airtens_lab", sub.get_name(), flag.as_str()]
                };
                let kind = Cli::try_parse_from(args).err().map(|e| e.kind());
                let refused_here = matches!(
                    kind,
                    Some(ErrorKind::ValueValidation | ErrorKind::InvalidValue)
                );
                assert!(
                    refused_here || words.contains(&long),
                    "{} --{long} takes NaN ({kind:?})",
                    sub.get_name()
                );
                refused += usize::from(refused_here);
            }
        }
        assert!(refused > 100, "{refused} refusals");
    }

    /// A seeded fuzz of whole command lines: 5,000 draws of a command and up
    /// to four of its and the shared options, with values inside, on and
    /// past every range, malformed lists and words. Each parses, or is
    /// refused with an error that names the flag; none that parses took a
    /// non-finite number for an option that is not a word.
    #[test]
    fn thousands_of_drawn_command_lines_parse_or_name_the_flag() {
        use rand::{RngExt, SeedableRng};
        let words = ["design", "out", "param", "shard"];
        let values = [
            "NaN",
            "inf",
            "-inf",
            "0",
            "-0",
            "1",
            "-1",
            "1e308",
            "1e-308",
            "0.5",
            "6",
            "60",
            "61",
            "200",
            "201",
            "3",
            "2",
            "x",
            "",
            "1,2",
            "1,,2",
            "a,b",
            "2,14,0.25",
            "power:0.2",
            "log:NaN",
            "steady",
            "noise,gusts",
            "implicit",
            "A+",
            "0/4",
            "5/4",
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let cli = Cli::command();
        let long = |a: &clap::Arg| a.get_long().is_some();
        let globals: Vec<clap::Arg> = cli.get_arguments().filter(|a| long(a)).cloned().collect();
        let commands: Vec<clap::Command> = cli.get_subcommands().cloned().collect();
        let (mut parsed, mut refused) = (0, 0);
        for _ in 0..5000 {
            let command = &commands[rng.random_range(0..commands.len())];
            let own: Vec<clap::Arg> = command
                .get_arguments()
                .filter(|a| long(a))
                .cloned()
                .collect();
            let mut args = vec!["airtens_lab".to_owned(), command.get_name().to_owned()];
            let mut non_finite = Vec::new();
            for _ in 0..rng.random_range(0..5) {
                let pool = if !own.is_empty() && rng.random_bool(0.5) {
                    &own
                } else {
                    &globals
                };
                let arg = &pool[rng.random_range(0..pool.len())];
                let name = arg.get_long().expect("a long flag");
                if arg.get_action().takes_values() {
                    let value = values[rng.random_range(0..values.len())];
                    if value.parse::<f64>().is_ok_and(|x| !x.is_finite()) && !words.contains(&name)
                    {
                        non_finite.push(name);
                    }
                    args.push(format!("--{name}={value}"));
                } else {
                    args.push(format!("--{name}"));
                }
            }
            match Cli::try_parse_from(&args) {
                Ok(_) => {
                    parsed += 1;
                    assert!(
                        non_finite.is_empty(),
                        "{args:?} took a non-finite {non_finite:?}"
                    );
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::ValueValidation | ErrorKind::InvalidValue
                    ) =>
                {
                    refused += 1;
                    let text = e.to_string();
                    assert!(
                        text.contains("'--"),
                        "{args:?}: the refusal names no flag: {text}"
                    );
                }
                Err(_) => {}
            }
        }
        assert!(
            parsed > 500 && refused > 500,
            "{parsed} parsed, {refused} refused"
        );
    }

    /// Every command's defaults pass their own range checks (clap parses a
    /// default through the option's parser).
    #[test]
    fn every_commands_defaults_pass_the_checks_at_the_door() {
        let names: Vec<String> = Cli::command()
            .get_subcommands()
            .map(|c| c.get_name().to_owned())
            .collect();
        assert!(names.len() > 10, "{names:?}");
        for name in names {
            if let Err(e) = Cli::try_parse_from(["airtens_lab", &name]) {
                assert!(
                    !matches!(
                        e.kind(),
                        ErrorKind::ValueValidation | ErrorKind::InvalidValue
                    ),
                    "{name}: {e}"
                );
            }
        }
    }
}
