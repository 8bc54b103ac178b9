//! The groups of options the commands share, each flattened into the
//! commands it applies to (so a command's `--help` lists only what it
//! uses), and the lab they describe.

use airtens_lab::checked::{above, count, within};
use airtens_lab::experiments::{Lab, WindCase};
use airtens_physics::design::KiteDesign;
use airtens_physics::forces::foil::FoilModel;
use airtens_physics::wind::iec::TurbulenceClass;
use airtens_physics::wind::{
    Intensity, REPORT_NOISE_MAX_STEP, Shear, TurbulenceGrid, TurbulenceSpec,
};
use clap::{Args, FromArgMatches};
use std::path::PathBuf;

/// Where a command writes.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Output")]
pub struct Output {
    /// Output folder (created if missing).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

/// The kite design file.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "The kite")]
pub struct DesignOption {
    /// Kite design file.
    #[arg(long, default_value = "assets/kites/reference.kite.ron")]
    pub design: PathBuf,
}

/// The kite a command flies.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "The kite")]
pub struct KiteOptions {
    #[command(flatten)]
    pub design: DesignOption,
    /// Nodes per rod.
    #[arg(long, default_value_t = 10, value_parser = count(3usize, 200))]
    pub nodes: usize,
}

/// The foil model a command's sails fly with.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "The kite")]
pub struct FoilOption {
    /// The foil model, overriding the design's: `report` (the report's
    /// curves) or `flat-plate` (a flat plate of the sail's aspect ratio).
    #[arg(long)]
    pub foil_model: Option<FoilModelArg>,
}

/// How a command's flights are stepped (the analyses and studies with their
/// own steps do not take it).
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "The kite")]
pub struct StepOptions {
    /// Physics step, s. Without it the step is chosen as the plugin chooses
    /// it by default: the fewest steps per 64 Hz tick within the engine's
    /// stable step and the 40 ms accuracy cap, at most 1 ms in the report's
    /// per-step noise (whose effect depends on the step; given, it must be
    /// at most 1e-3 s there); `impact` takes its own converged 1e-5 s.
    #[arg(long, value_parser = above(0.0, 0.05, "s"))]
    pub dt: Option<f64>,
    /// Integrator: `implicit` (rods implicit) or `explicit` (the report's
    /// symplectic Euler).
    #[arg(long, default_value = "implicit")]
    pub integrator: IntegratorArg,
}

/// The seed of the wind's noise, gusts and turbulence.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Runs")]
pub struct SeedOption {
    /// Seed of the wind noise.
    #[arg(long, default_value_t = 1, value_parser = count(0u64, u64::MAX))]
    pub seed: u64,
}

/// How many flights run at once.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Runs")]
pub struct ThreadsOption {
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0, value_parser = count(0usize, 1024))]
    pub threads: usize,
}

/// The mean wind speed.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Wind")]
pub struct WindSpeedOption {
    /// Mean wind speed, m/s.
    #[arg(long, default_value_t = 6.0, value_parser = within(0.0, 60.0, "m/s"))]
    pub wind: f64,
}

/// The mean wind and its height profile.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Wind")]
pub struct WindOptions {
    #[command(flatten)]
    pub speed: WindSpeedOption,
    /// The wind's height profile, for every wind: `none`,
    /// `power:EXPONENT[:REFERENCE_HEIGHT]` or `log:ROUGHNESS[:REFERENCE_HEIGHT]`
    /// (reference height 10 m unless given; IEC's normal profile is power:0.2).
    #[arg(long, default_value = "none", value_parser = parse_shear)]
    pub shear: Shear,
}

/// The report's uniform speed noise.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Wind")]
pub struct NoiseOptions {
    /// Lowest speed of the report's uniform noise, m/s.
    #[arg(long, default_value_t = 5.0, value_parser = within(0.0, 60.0, "m/s"))]
    pub noise_min: f64,
    /// Highest speed of the report's uniform noise, m/s.
    #[arg(long, default_value_t = 7.0, value_parser = within(0.0, 60.0, "m/s"))]
    pub noise_max: f64,
}

/// Correlated gusts in speed and direction.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Wind")]
pub struct GustOptions {
    /// Gusts: standard deviation of the speed, m/s (0.58 matches the uniform 5-7 noise).
    #[arg(long, default_value_t = 0.58, value_parser = within(0.0, 30.0, "m/s"))]
    pub gust_speed: f64,
    /// Gusts: standard deviation of the direction, degrees.
    #[arg(long, default_value_t = 5.0, value_parser = within(0.0, 90.0, "degrees"))]
    pub gust_direction: f64,
    /// Gusts: correlation time, s.
    #[arg(long, default_value_t = 2.0, value_parser = above(0.0, 3600.0, "s"))]
    pub gust_time: f64,
}

/// When the IEC gust events begin.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Wind")]
pub struct GustEventOption {
    /// When the IEC operating gust and direction change begin, s.
    #[arg(long, default_value_t = 30.0, value_parser = within(0.0, 1e7, "s"))]
    pub gust_start: f64,
}

/// The IEC turbulence: its category or a given intensity.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Turbulence")]
pub struct TurbulenceOptions {
    /// Turbulence category of the IEC normal turbulence model (A+, A, B, C),
    /// for `--winds turbulence` and the size of the IEC gust events.
    #[arg(long, default_value = "A", value_parser = parse_class)]
    pub turbulence_class: TurbulenceClass,
    /// A given turbulence intensity sigma_1 / V instead of the category's.
    #[arg(long, value_parser = within(0.0, 1.0, ""))]
    pub turbulence_intensity: Option<f64>,
}

/// The turbulence field's length scales and grid.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Turbulence")]
pub struct TurbulenceGridOptions {
    /// The height that sets the turbulence's length scales (IEC's hub height), m.
    #[arg(long, default_value_t = 25.0, value_parser = above(0.0, 1000.0, "m"))]
    pub turbulence_height: f64,
    /// Turbulence grid cells along, across and up the wind.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "2048,32,32",
        value_parser = count(1usize, 1 << 16)
    )]
    pub turbulence_cells: Vec<usize>,
    /// Turbulence grid spacing, m.
    #[arg(long, default_value_t = 2.0, value_parser = above(0.0, 1000.0, "m"))]
    pub turbulence_spacing: f64,
}

/// The winds a command flies in.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Wind")]
pub struct WindsOption {
    /// Winds to fly in (default: the report's noise and gusts for
    /// `stability`; steady wind, the noise and gusts for the turn; steady
    /// wind for `sweep`; gusts for `smallest-stable`).
    #[arg(long, value_delimiter = ',')]
    pub winds: Option<Vec<WindArg>>,
}

/// The foil models of `--foil-model`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum FoilModelArg {
    Report,
    FlatPlate,
}

/// The integrators of `--integrator`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum IntegratorArg {
    Implicit,
    Explicit,
}

impl IntegratorArg {
    /// The engine's integrator.
    pub fn engine(self) -> airtens_physics::sim::Integrator {
        match self {
            IntegratorArg::Implicit => airtens_physics::sim::Integrator::ImplicitRods,
            IntegratorArg::Explicit => airtens_physics::sim::Integrator::SymplecticEuler,
        }
    }
}

/// The winds of `--winds`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindArg {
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

/// A group of options at its defaults (for a command that does not take
/// it: the lab it builds is the one the defaults describe).
pub fn defaults<T: Args + FromArgMatches>() -> T {
    let command = T::augment_args(clap::Command::new("defaults"));
    T::from_arg_matches(&command.get_matches_from(["defaults"])).expect("the defaults parse")
}

/// Every group of a command that flies in the report's winds and the
/// IEC's: the kite, runs, the wind, its models, the turbulence, output.
#[derive(Args, Clone, Debug)]
pub struct FlightGroups {
    #[command(flatten)]
    pub kite: KiteOptions,
    #[command(flatten)]
    pub foil: FoilOption,
    #[command(flatten)]
    pub step: StepOptions,
    #[command(flatten)]
    pub seed: SeedOption,
    #[command(flatten)]
    pub threads: ThreadsOption,
    #[command(flatten)]
    pub wind: WindOptions,
    #[command(flatten)]
    pub noise: NoiseOptions,
    #[command(flatten)]
    pub gusts: GustOptions,
    #[command(flatten)]
    pub events: GustEventOption,
    #[command(flatten)]
    pub turbulence: TurbulenceOptions,
    #[command(flatten)]
    pub grid: TurbulenceGridOptions,
    #[command(flatten)]
    pub output: Output,
}

impl FlightGroups {
    /// The lab these options describe.
    pub fn lab(&self) -> Result<Lab, String> {
        LabOptions {
            kite: Some(&self.kite),
            foil: Some(&self.foil),
            step: Some(&self.step),
            seed: Some(&self.seed),
            threads: Some(&self.threads),
            wind: Some(&self.wind),
            noise: Some(&self.noise),
            gusts: Some(&self.gusts),
            events: Some(&self.events),
            turbulence: Some(&self.turbulence),
            grid: Some(&self.grid),
            output: Some(&self.output),
        }
        .lab()
    }
}

/// The kite, runs and output: what every command that flies a kite in
/// its own winds takes.
#[derive(Args, Clone, Debug)]
pub struct KiteGroups {
    #[command(flatten)]
    pub kite: KiteOptions,
    #[command(flatten)]
    pub seed: SeedOption,
    #[command(flatten)]
    pub threads: ThreadsOption,
    #[command(flatten)]
    pub output: Output,
}

impl KiteGroups {
    /// The lab these options describe, with the `foil` model, the `step`,
    /// the `wind` and its `gusts` when the command takes them.
    pub fn lab(
        &self,
        foil: Option<&FoilOption>,
        step: Option<&StepOptions>,
        wind: Option<&WindOptions>,
        gusts: Option<&GustOptions>,
    ) -> Result<Lab, String> {
        LabOptions {
            kite: Some(&self.kite),
            foil,
            step,
            seed: Some(&self.seed),
            threads: Some(&self.threads),
            wind,
            gusts,
            output: Some(&self.output),
            ..LabOptions::default()
        }
        .lab()
    }
}

impl KiteGroups {
    /// The lab of a command that flies in IEC turbulence too: the kite
    /// groups with the `foil` model, the `step`, the `wind`, its `gusts`
    /// (when it takes them) and the turbulence and its grid.
    pub fn turbulent_lab(
        &self,
        foil: &FoilOption,
        step: &StepOptions,
        wind: Option<&WindOptions>,
        gusts: Option<&GustOptions>,
        turbulence: (&TurbulenceOptions, &TurbulenceGridOptions),
    ) -> Result<Lab, String> {
        LabOptions {
            kite: Some(&self.kite),
            foil: Some(foil),
            step: Some(step),
            seed: Some(&self.seed),
            threads: Some(&self.threads),
            wind,
            gusts,
            turbulence: Some(turbulence.0),
            grid: Some(turbulence.1),
            output: Some(&self.output),
            ..LabOptions::default()
        }
        .lab()
    }
}

/// What a lab is made of: the groups a command takes (`None`: the group's
/// defaults, for a command that does not take it).
#[derive(Default)]
pub struct LabOptions<'a> {
    pub kite: Option<&'a KiteOptions>,
    pub foil: Option<&'a FoilOption>,
    pub step: Option<&'a StepOptions>,
    pub seed: Option<&'a SeedOption>,
    pub threads: Option<&'a ThreadsOption>,
    pub wind: Option<&'a WindOptions>,
    pub noise: Option<&'a NoiseOptions>,
    pub gusts: Option<&'a GustOptions>,
    pub events: Option<&'a GustEventOption>,
    pub turbulence: Option<&'a TurbulenceOptions>,
    pub grid: Option<&'a TurbulenceGridOptions>,
    pub output: Option<&'a Output>,
}

/// A group given, or its defaults.
fn given<T: Args + FromArgMatches + Clone>(group: Option<&T>) -> T {
    group.cloned().unwrap_or_else(defaults)
}

impl LabOptions<'_> {
    /// The lab these options describe: its design loaded, its output folder
    /// made. (Every number was checked where it was parsed: see `checked`.)
    pub fn lab(&self) -> Result<Lab, String> {
        let path = given(self.kite).design.design;
        let design = KiteDesign::load(&path).map_err(|e| e.to_string())?;
        self.lab_of(design)
    }

    /// [`Self::lab`] with `design` instead of the file's.
    pub fn lab_of(&self, design: KiteDesign) -> Result<Lab, String> {
        let (k, w, t, grid) = (
            given(self.kite),
            given(self.wind),
            given(self.turbulence),
            given(self.grid),
        );
        let (noise, gusts) = (given(self.noise), given(self.gusts));
        let gust_start = given(self.events).gust_start;
        let foil_model = given(self.foil).foil_model;
        let (seed, threads) = (given(self.seed).seed, given(self.threads).threads);
        let step = given(self.step);
        let out = given(self.output).out;
        std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
        let lab = Lab {
            design,
            nodes: k.nodes,
            dt: step.dt,
            seed,
            wind_speed: w.speed.wind,
            noise: (noise.noise_min, noise.noise_max),
            gusts: (gusts.gust_speed, gusts.gust_direction, gusts.gust_time),
            yaw_kick: 0.0,
            threads,
            integrator: step.integrator.engine(),
            shear: w.shear,
            turbulence: TurbulenceSpec {
                intensity: match t.turbulence_intensity {
                    Some(i) => Intensity::Given(i),
                    None => Intensity::Class(t.turbulence_class),
                },
                height: grid.turbulence_height,
                grid: TurbulenceGrid {
                    cells: turbulence_cells(&grid.turbulence_cells)?,
                    spacing: [grid.turbulence_spacing; 3],
                },
                seed,
            },
            gust_class: t.turbulence_class,
            gust_start,
            foil_model: foil_model.map(|m| match m {
                FoilModelArg::Report => FoilModel::Report,
                FoilModelArg::FlatPlate => FoilModel::FlatPlate,
            }),
            out,
        };
        lab.turbulence.validate().map_err(|e| e.to_string())?;
        Ok(lab)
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

impl WindsOption {
    /// The winds to fly in: those asked for, or `default`; refused with the
    /// step if one of them needs a smaller one than `dt`.
    pub fn winds(&self, dt: Option<f64>, default: &[WindCase]) -> Result<Vec<WindCase>, String> {
        let winds: Vec<WindCase> = match &self.winds {
            Some(w) => w.iter().map(|&w| w.into()).collect(),
            None => default.to_vec(),
        };
        if let Some(dt) = dt
            && dt > REPORT_NOISE_MAX_STEP
            && winds.iter().any(|w| w.needs_small_step())
        {
            return Err(format!(
                "--dt {dt} s with the report's uniform noise: that noise is redrawn every step, so \
                 its effect on the kite depends on the step (it shrinks as the step shrinks); its \
                 runs need --dt <= {REPORT_NOISE_MAX_STEP} s (or no --dt: the chosen step keeps \
                 it). For a larger step fly the other winds, e.g. --winds steady,gusts"
            ));
        }
        Ok(winds)
    }

    /// The one wind of a command that flies in one (`--winds`, or
    /// `default`), with the same step check as [`Self::winds`].
    pub fn one(&self, dt: Option<f64>, default: WindCase) -> Result<WindCase, String> {
        match self.winds(dt, &[default])?.as_slice() {
            &[wind] => Ok(wind),
            more => Err(format!(
                "{}this command flies in one wind, --winds gave {}",
                airtens_lab::sweep::USAGE,
                more.len()
            )),
        }
    }
}
