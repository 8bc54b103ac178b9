//! The report's three experiments: the size study (Figure 3), the turn
//! (Figure 4) and the cable tensions during it (Figure 5), each written as
//! CSV and a PNG plot, and a summary beside the report's figures.

use crate::parallel::run_flights;
use crate::plot::{Panel, Series, line_charts};
use crate::stats::median;
use airtens_harness::{Flight, FlightRecord, turn};
use airtens_physics::design::KiteDesign;
use airtens_physics::forces::foil::FoilModel;
use airtens_physics::telemetry::CsvWriter;
use airtens_physics::wind::iec::{GustEvent, TurbulenceClass, WindClass};
use airtens_physics::wind::{Shear, TurbulenceSpec, WindModel, WindSpec};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// The winds an experiment flies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WindCase {
    /// Steady wind at the mean speed.
    Steady,
    /// The report's noise: speed uniform in a range, redrawn every step
    /// (white noise: its effect depends on the step).
    Noise,
    /// Correlated gusts in speed and direction (independent of the step).
    Gusts,
    /// Frozen IEC Kaimal turbulence carried by the mean wind.
    Turbulence,
    /// The IEC extreme operating gust on the steady wind.
    OperatingGust,
    /// The IEC extreme direction change on the steady wind.
    DirectionChange,
}

impl WindCase {
    /// Its name in plots and summaries.
    pub fn name(self) -> &'static str {
        match self {
            WindCase::Steady => "steady wind",
            WindCase::Noise => "report noise",
            WindCase::Gusts => "gusts",
            WindCase::Turbulence => "IEC turbulence",
            WindCase::OperatingGust => "IEC operating gust",
            WindCase::DirectionChange => "IEC direction change",
        }
    }

    /// Its name in CSV column names.
    pub fn column(self) -> &'static str {
        match self {
            WindCase::Steady => "steady",
            WindCase::Noise => "report_noise",
            WindCase::Gusts => "gusts",
            WindCase::Turbulence => "turbulence",
            WindCase::OperatingGust => "eog",
            WindCase::DirectionChange => "edc",
        }
    }

    /// Its code in the `wind_model` CSV column: 0 report noise, 1 gusts, 2
    /// steady, 3 turbulence, 4 operating gust, 5 direction change.
    pub fn code(self) -> f64 {
        match self {
            WindCase::Noise => 0.0,
            WindCase::Gusts => 1.0,
            WindCase::Steady => 2.0,
            WindCase::Turbulence => 3.0,
            WindCase::OperatingGust => 4.0,
            WindCase::DirectionChange => 5.0,
        }
    }

    /// Whether its effect depends on the step, so that it is only flown at
    /// steps of at most [`NOISE_MAX_DT`].
    pub fn needs_small_step(self) -> bool {
        self == WindCase::Noise
    }
}

/// The largest step the report's per-step noise is flown at, s: its effect on
/// the kite shrinks as the step shrinks, so its runs compare only at small,
/// equal steps.
pub const NOISE_MAX_DT: f64 = 1e-3;

/// How a command's step is set, in words: "step 0.001 s (given)", or
/// "the step chosen from the engine's stable step at 64 Hz".
pub fn step_words(dt: Option<f64>) -> String {
    match dt {
        Some(dt) => format!("step {dt} s (given)"),
        None => "the step chosen from the engine's stable step at a 64 Hz tick".to_owned(),
    }
}

/// A failed flight's message (it froze, or went non-finite), if it failed.
pub fn failure(what: &str, record: &FlightRecord) -> Option<String> {
    let (time, message) = record.errors.first()?;
    let mut said = format!(
        "{what}: the flight failed at t = {time:.2} s ({} error(s)): {message}",
        record.errors.len()
    );
    if let Some((last_time, last)) = record.errors.last().filter(|_| record.errors.len() > 1) {
        said.push_str(&format!("; the last, at t = {last_time:.2} s: {last}"));
    }
    Some(said)
}

/// The one launch of the bare engine's studies: `design` built at its
/// launch pose, anchored at the origin with the wind along +X, in a
/// simulation of `settings` with `wind`. Returns the simulation and the
/// kite.
pub fn launched(
    design: &KiteDesign,
    settings: airtens_physics::sim::Settings,
    wind: airtens_physics::wind::WindState,
) -> Result<
    (
        airtens_physics::sim::Simulation,
        airtens_physics::sim::KiteId,
    ),
    String,
> {
    use airtens_physics::Vector3;
    use airtens_physics::design::KitePose;
    let anchor = Vector3::zeros();
    let kite = design
        .build(&KitePose::launch(design, anchor, Vector3::x()), anchor)
        .map_err(|e| e.to_string())?;
    let mut sim = airtens_physics::sim::Simulation::new(settings);
    sim.set_wind(wind);
    let id = sim.add_kite(&kite);
    Ok((sim, id))
}

/// 1 from the first error of `record` on, 0 before, for a CSV column.
fn failed_by(record: &FlightRecord, time: f64) -> f64 {
    match record.failed_at() {
        Some(t) if time >= t => 1.0,
        _ => 0.0,
    }
}

/// Settings shared by the experiments.
#[derive(Clone, Debug)]
pub struct Lab {
    /// The kite design (at its own size).
    pub design: KiteDesign,
    /// Nodes per rod.
    pub nodes: usize,
    /// The physics step, s, when it is given (`--dt`); `None`: the plugin
    /// chooses it from the engine's stable step ([`bevy_airtens::StepMode::Auto`],
    /// at Bevy's 64 Hz tick; at most 1 ms in the report's per-step noise).
    pub dt: Option<f64>,
    /// Seed of the wind noise.
    pub seed: u64,
    /// Mean wind speed, m/s.
    pub wind_speed: f64,
    /// The report's noise: speed uniform in this range, m/s.
    pub noise: (f64, f64),
    /// Gusts: speed standard deviation (m/s), direction standard deviation
    /// (degrees), correlation time (s).
    pub gusts: (f64, f64, f64),
    /// Sideways launch offset, degrees.
    pub yaw_kick: f64,
    /// The wind's height profile (every wind).
    pub shear: Shear,
    /// The turbulence of [`WindCase::Turbulence`] (its seed is the flight's).
    pub turbulence: TurbulenceSpec,
    /// The turbulence category the IEC gust events are sized for.
    pub gust_class: TurbulenceClass,
    /// When the IEC gust events begin, s.
    pub gust_start: f64,
    /// The foil model, if it overrides the design's.
    pub foil_model: Option<FoilModel>,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// How the flights are integrated.
    pub integrator: airtens_physics::sim::Integrator,
    /// Output folder.
    pub out: PathBuf,
}

impl Lab {
    /// The same lab with another sideways launch offset, degrees.
    pub fn with_yaw_kick(&self, degrees: f64) -> Lab {
        Lab {
            yaw_kick: degrees,
            ..self.clone()
        }
    }

    /// The wind of `case` in time (turbulence and gust events come on top,
    /// see [`Lab::flight`]).
    pub fn wind(&self, case: WindCase) -> WindSpec {
        match case {
            WindCase::Steady
            | WindCase::Turbulence
            | WindCase::OperatingGust
            | WindCase::DirectionChange => self.steady(),
            WindCase::Noise => self.report_noise(),
            WindCase::Gusts => self.gust_wind(),
        }
    }

    /// Steady wind at the mean speed.
    pub fn steady(&self) -> WindSpec {
        WindSpec {
            speed: self.wind_speed,
            ..Default::default()
        }
    }

    /// The report's noise: speed uniform in `noise`, redrawn every step.
    pub fn report_noise(&self) -> WindSpec {
        WindSpec {
            speed: self.wind_speed,
            model: WindModel::UniformSpeed {
                min: self.noise.0,
                max: self.noise.1,
            },
            ..Default::default()
        }
    }

    /// Correlated gusts in speed and direction.
    pub fn gust_wind(&self) -> WindSpec {
        WindSpec {
            speed: self.wind_speed,
            model: WindModel::Gusts {
                speed_sigma: self.gusts.0,
                direction_sigma: self.gusts.1.to_radians(),
                time_scale: self.gusts.2,
            },
            ..Default::default()
        }
    }

    /// `design` as the lab flies it: its rods at [`Lab::nodes`], and the
    /// foil model of `--foil-model` on every sail when one is given.
    pub fn fly_as(&self, design: KiteDesign) -> KiteDesign {
        let mut design = design.with_nodes(self.nodes);
        if let Some(model) = self.foil_model {
            design.foil_model = model;
            for f in &mut design.foils {
                f.model = None;
            }
        }
        design
    }

    /// A flight of the design at `size` in `case`, seeded with the lab's seed.
    pub fn flight(&self, size: f64, case: WindCase, duration: f64) -> Flight {
        let design = self.fly_as(self.design.scaled_to(size));
        let mut f = Flight::new(design, duration);
        f.wind = self.wind(case);
        f.shear = self.shear;
        f.seed = self.seed;
        let height = self.turbulence.height;
        f.turbulence = (case == WindCase::Turbulence).then_some(TurbulenceSpec {
            seed: self.seed,
            ..self.turbulence
        });
        f.gust = match case {
            WindCase::OperatingGust => Some(GustEvent::operating_gust(
                self.gust_start,
                self.wind_speed,
                height,
                size,
                self.gust_class,
                WindClass::II,
            )),
            WindCase::DirectionChange => Some(GustEvent::direction_change(
                self.gust_start,
                self.wind_speed,
                height,
                size,
                self.gust_class,
            )),
            _ => None,
        };
        if let Some(dt) = self.dt {
            f.set_step(dt);
        }
        f.integrator = self.integrator;
        f.yaw_kick = self.yaw_kick;
        // About 20 samples per simulated second.
        f.record_every = ((0.05 / f.tick).round() as usize).max(1);
        f
    }

    /// The output file `name`.
    pub fn path(&self, name: &str) -> PathBuf {
        self.out.join(name)
    }
}

/// One flight of the size study.
#[derive(Clone, Debug)]
pub struct SizeRun {
    /// The wind.
    pub wind: WindCase,
    /// Kite size, m.
    pub size: f64,
    /// Seed of its wind.
    pub seed: u64,
    /// What it recorded.
    pub record: FlightRecord,
}

impl SizeRun {
    /// Peak-to-peak oscillation after the first `settle` seconds (until a crash), m.
    pub fn oscillation_span(&self, settle: f64) -> f64 {
        let end = self.record.crashed_at.unwrap_or(f64::INFINITY);
        let xs = self
            .record
            .samples
            .iter()
            .filter(|s| s.time >= settle && s.time <= end)
            .map(|s| s.oscillation);
        let (lo, hi) = xs.fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)));
        if lo > hi { 0.0 } else { hi - lo }
    }

    /// Lowest tether elevation after `settle` seconds (until a crash), degrees.
    pub fn lowest_elevation(&self, settle: f64) -> f64 {
        let end = self.record.crashed_at.unwrap_or(f64::INFINITY);
        self.record
            .samples
            .iter()
            .filter(|s| s.time >= settle && s.time <= end)
            .map(|s| s.elevation)
            .fold(f64::MAX, f64::min)
    }
}

/// The size study (section 3.2.1, Figure 3): every size in each of
/// `winds` (the report's noise and gusts by default), each with `seeds`
/// wind seeds from the lab's seed on. Writes `stability.csv` (every
/// flight), `stability.png` (the first seed's flights) and, with more than
/// one seed, `stability_summary.md` (see [`seed_summary`]).
pub fn stability(
    lab: &Lab,
    winds: &[WindCase],
    sizes: &[f64],
    duration: f64,
    seeds: usize,
) -> Result<Vec<SizeRun>, String> {
    if seeds == 0 {
        return Err("the size study needs at least one seed".into());
    }
    let mut flights = Vec::new();
    let mut labels = Vec::new();
    for &wind in winds {
        for &size in sizes {
            for k in 0..seeds as u64 {
                let seed = lab.seed.wrapping_add(k);
                let mut flight = lab.flight(size, wind, duration);
                flight.seed = seed;
                if let Some(t) = &mut flight.turbulence {
                    t.seed = seed;
                }
                flights.push(flight);
                labels.push((wind, size, seed));
            }
        }
    }
    let records = run_flights(&flights, lab.threads, "stability");
    let runs: Vec<SizeRun> = labels
        .into_iter()
        .zip(records)
        .map(|((wind, size, seed), record)| SizeRun {
            wind,
            size,
            seed,
            record,
        })
        .collect();
    let mut csv = csv_file(
        &lab.path("stability.csv"),
        &[
            "wind_model",
            "size_m",
            "seed",
            "time_s",
            "oscillation_m",
            "elevation_deg",
            "crashed",
            "failed",
        ],
    )?;
    for (k, run) in runs.iter().enumerate() {
        for s in &run.record.samples {
            csv.row(&[
                run.wind.code(),
                run.size,
                run.seed as f64,
                s.time,
                s.oscillation,
                s.elevation,
                if s.state.crashed() { 1.0 } else { 0.0 },
                failed_by(&run.record, s.time),
            ])
            .map_err(|e| format!("stability.csv row {k}: {e}"))?;
        }
    }
    csv.finish().map_err(|e| e.to_string())?;
    let panels: Vec<Panel> = winds
        .iter()
        .map(|&wind| Panel {
            title: format!(
                "Oscillation by kite size, {} m/s mean wind, {}, {} deg launch offset (x: crash)",
                lab.wind_speed,
                wind.name(),
                lab.yaw_kick
            ),
            x_label: "time (s)".into(),
            y_label: "oscillation (m)".into(),
            series: runs
                .iter()
                .filter(|r| r.wind == wind && r.seed == lab.seed)
                .map(oscillation_series)
                .collect(),
        })
        .collect();
    line_charts(&lab.path("stability.png"), &panels)?;
    if seeds > 1 {
        let md = seed_summary(&runs, SEED_SUMMARY_SETTLE);
        std::fs::write(lab.path("stability_summary.md"), md)
            .map_err(|e| format!("stability_summary.md: {e}"))?;
    }
    Ok(runs)
}

/// Seconds at the start of each flight the seed summary leaves out.
pub const SEED_SUMMARY_SETTLE: f64 = 20.0;

/// Markdown: per wind and size over its seeds, how many flights crashed
/// (and the median crash time), the median and worst oscillation span and
/// the lowest tether elevation after `settle` seconds; failed flights are
/// counted apart.
pub fn seed_summary(runs: &[SizeRun], settle: f64) -> String {
    use std::fmt::Write;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "| wind | size (m) | flights | crashed | median crash time (s) | median span after {settle} s (m) | worst span (m) | lowest elevation (deg) | failed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    let mut keys: Vec<(WindCase, f64)> = Vec::new();
    for r in runs {
        if !keys.contains(&(r.wind, r.size)) {
            keys.push((r.wind, r.size));
        }
    }
    for (wind, size) in keys {
        let group: Vec<&SizeRun> = runs
            .iter()
            .filter(|r| r.wind == wind && r.size == size)
            .collect();
        let crashes: Vec<f64> = group.iter().filter_map(|r| r.record.crashed_at).collect();
        let spans: Vec<f64> = group.iter().map(|r| r.oscillation_span(settle)).collect();
        let lowest = group
            .iter()
            .map(|r| r.lowest_elevation(settle))
            .fold(f64::MAX, f64::min);
        let failed = group
            .iter()
            .filter(|r| r.record.failed_at().is_some())
            .count();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.2} | {:.2} | {:.1} | {} |",
            wind.name(),
            size,
            group.len(),
            crashes.len(),
            median(&crashes).map_or("-".into(), |t| format!("{t:.0}")),
            median(&spans).unwrap_or(f64::NAN),
            spans.iter().copied().fold(0.0, f64::max),
            lowest,
            failed
        );
    }
    md
}

/// A size run's oscillation, held flat after a crash (as the report draws it).
fn oscillation_series(r: &SizeRun) -> Series {
    let crash = r.record.crashed_at;
    let mut held = None;
    let points = r
        .record
        .samples
        .iter()
        .map(|s| {
            if crash.is_some_and(|c| s.time >= c) {
                let y = *held.get_or_insert(s.oscillation);
                (s.time, y)
            } else {
                (s.time, s.oscillation)
            }
        })
        .collect();
    let marks = crash
        .and_then(|c| r.record.samples.iter().find(|s| s.time >= c))
        .map(|s| vec![(s.time, s.oscillation)])
        .unwrap_or_default();
    Series {
        name: format!("{} m", r.size),
        points,
        marks,
    }
}

/// The turn (section 3.2.2, Figures 4 and 5), in each wind flown.
#[derive(Clone, Debug)]
pub struct TurnRuns {
    /// When full input starts and ends, s.
    pub turn: (f64, f64),
    /// Each wind and its flight.
    pub runs: Vec<(WindCase, FlightRecord)>,
}

impl TurnRuns {
    /// The flight in `wind`, if it was flown.
    pub fn get(&self, wind: WindCase) -> Option<&FlightRecord> {
        self.runs.iter().find(|(w, _)| *w == wind).map(|(_, r)| r)
    }

    /// Mean steering angle over the last quarter of the turn, degrees.
    pub fn held_angle(record: &FlightRecord, turn: (f64, f64)) -> f64 {
        let from = turn.1 - 0.25 * (turn.1 - turn.0);
        mean(
            record
                .samples
                .iter()
                .filter(|s| s.time >= from && s.time < turn.1)
                .map(|s| s.steering_angle),
        )
    }

    /// Range of the steering angle over the second half of the turn, degrees.
    pub fn angle_range(record: &FlightRecord, turn: (f64, f64)) -> (f64, f64) {
        let from = 0.5 * (turn.0 + turn.1);
        record
            .samples
            .iter()
            .filter(|s| s.time >= from && s.time < turn.1)
            .map(|s| s.steering_angle)
            .fold((f64::MAX, f64::MIN), |(lo, hi), a| (lo.min(a), hi.max(a)))
    }

    /// Highest cable tension after `settle` seconds, and which cable, N.
    pub fn peak_tension(record: &FlightRecord, settle: f64) -> (f64, String) {
        let mut best = (0.0, String::new());
        for s in record.samples.iter().filter(|s| s.time >= settle) {
            for (t, name) in s.cable_tensions.iter().zip(&record.cable_names) {
                if *t > best.0 {
                    best = (*t, name.clone());
                }
            }
        }
        best
    }
}

fn mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 { f64::NAN } else { sum / n as f64 }
}

/// Flies the turn: neutral, full right input from `turn.0` to `turn.1`,
/// neutral again, in each of `winds`.
pub fn fly_turn(lab: &Lab, winds: &[WindCase], turn_at: (f64, f64), duration: f64) -> TurnRuns {
    let size = lab.design.size;
    let flights: Vec<Flight> = winds
        .iter()
        .map(|&w| {
            let mut f = lab.flight(size, w, duration);
            f.steering = turn(turn_at.0, turn_at.1, 1.0);
            f
        })
        .collect();
    let records = run_flights(&flights, lab.threads, "turn");
    TurnRuns {
        turn: turn_at,
        runs: winds.iter().copied().zip(records).collect(),
    }
}

/// Writes `steer.csv` and `steer.png` (Figure 4).
pub fn write_steer(lab: &Lab, turn: &TurnRuns) -> Result<(), String> {
    let Some((_, first)) = turn.runs.first() else {
        return Err("no wind to fly the turn in".into());
    };
    let mut header = vec!["time_s".to_owned(), "steering_input".to_owned()];
    header.extend(
        turn.runs
            .iter()
            .map(|(w, _)| format!("angle_{}_deg", w.column())),
    );
    header.extend(
        turn.runs
            .iter()
            .map(|(w, _)| format!("failed_{}", w.column())),
    );
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut csv = csv_file(&lab.path("steer.csv"), &refs)?;
    for (k, s) in first.samples.iter().enumerate() {
        let mut row = vec![s.time, s.steering_input];
        row.extend(
            turn.runs
                .iter()
                .map(|(_, r)| r.samples.get(k).map_or(f64::NAN, |s| s.steering_angle)),
        );
        row.extend(turn.runs.iter().map(|(_, r)| failed_by(r, s.time)));
        csv.row(&row).map_err(|e| e.to_string())?;
    }
    csv.finish().map_err(|e| e.to_string())?;
    let mut series: Vec<Series> = turn
        .runs
        .iter()
        .map(|(w, r)| Series {
            name: match w {
                WindCase::Noise => "report noise (uniform 5-7 m/s)".into(),
                other => other.name().into(),
            },
            points: r
                .samples
                .iter()
                .map(|s| (s.time, s.steering_angle))
                .collect(),
            marks: vec![],
        })
        .collect();
    series.push(Series {
        name: "steering input x 10".into(),
        points: first
            .samples
            .iter()
            .map(|s| (s.time, s.steering_input * 10.0))
            .collect(),
        marks: vec![],
    });
    line_charts(
        &lab.path("steer.png"),
        &[Panel {
            title: format!(
                "Steering angle, {} m kite, {} m/s wind, full right input {}-{} s",
                lab.design.size, lab.wind_speed, turn.turn.0, turn.turn.1
            ),
            x_label: "time (s)".into(),
            y_label: "steering angle (deg)".into(),
            series,
        }],
    )
}

/// Writes `tensions.csv` and `tensions.png` (Figure 5) from the turn in
/// steady wind (or the first wind flown).
pub fn write_tensions(lab: &Lab, runs: &TurnRuns) -> Result<(), String> {
    let (wind, r) = runs
        .runs
        .iter()
        .find(|(w, _)| *w == WindCase::Steady)
        .or(runs.runs.first())
        .ok_or("no wind to fly the turn in")?;
    let mut header = vec!["time_s".to_string(), "tether_N".to_string()];
    header.extend(r.cable_names.iter().map(|n| format!("{n}_N")));
    header.push("failed".to_string());
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut csv = csv_file(&lab.path("tensions.csv"), &refs)?;
    for s in &r.samples {
        let mut row = vec![s.time, s.tether_tension];
        row.extend(&s.cable_tensions);
        row.push(failed_by(r, s.time));
        csv.row(&row).map_err(|e| e.to_string())?;
    }
    csv.finish().map_err(|e| e.to_string())?;
    let series = r
        .cable_names
        .iter()
        .enumerate()
        .map(|(k, name)| Series {
            name: name.clone(),
            points: r
                .samples
                .iter()
                .map(|s| (s.time, s.cable_tensions[k]))
                .collect(),
            marks: vec![],
        })
        .collect();
    line_charts(
        &lab.path("tensions.png"),
        &[Panel {
            title: format!(
                "Cable tensions during the turn ({}-{} s), {} m/s {}",
                runs.turn.0,
                runs.turn.1,
                lab.wind_speed,
                wind.name()
            ),
            x_label: "time (s)".into(),
            y_label: "tension (N)".into(),
            series,
        }],
    )
}

pub(crate) fn csv_file(path: &Path, header: &[&str]) -> Result<CsvWriter<BufWriter<File>>, String> {
    let file = File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header: Vec<String> = header.iter().map(|s| s.to_string()).collect();
    CsvWriter::new(BufWriter::new(file), &header).map_err(|e| format!("{}: {e}", path.display()))
}

/// One resolution of the convergence study.
#[derive(Clone, Debug)]
pub struct ConvergenceRun {
    /// Nodes per rod.
    pub nodes: usize,
    /// The step used, s.
    pub dt: f64,
    /// Steering angle held at the end of the turn, degrees.
    pub angle: f64,
    /// Tether tension then, N.
    pub tension: f64,
    /// Wall seconds.
    pub wall: f64,
    /// Why the flight failed, if it did.
    pub failure: Option<String>,
}

/// The same design at each N in `nodes`, full right input from launch for
/// `duration` s in steady wind, each at its chosen step (or, with a given
/// `lab.dt`, at 0.8 of its stable step and at most `lab.dt`): the held
/// steering angle and tether tension should converge.
pub fn convergence(lab: &Lab, nodes: &[usize], duration: f64) -> Vec<ConvergenceRun> {
    let flights: Vec<Flight> = nodes
        .iter()
        .map(|&n| {
            let mut f = Flight::new(lab.design.with_nodes(n), duration);
            f.integrator = lab.integrator;
            f.wind = lab.steady();
            f.steering = turn(0.0, f64::INFINITY, 1.0);
            if let Some(dt) = lab.dt {
                f.set_step((0.8 * f.stable_dt()).min(dt));
            }
            f.record_every = 50;
            f
        })
        .collect();
    let records = run_flights(&flights, lab.threads, "convergence");
    flights
        .iter()
        .zip(records)
        .map(|(f, r)| {
            let end = r.samples.last().cloned();
            let from = duration - 2.0;
            ConvergenceRun {
                nodes: f.design.nodes_per_rod,
                dt: r.steps.longest,
                angle: mean(
                    r.samples
                        .iter()
                        .filter(|s| s.time >= from)
                        .map(|s| s.steering_angle),
                ),
                tension: end.map_or(f64::NAN, |s| s.tether_tension),
                wall: r.wall_seconds,
                failure: failure(&format!("N = {}", f.design.nodes_per_rod), &r),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use airtens_physics::wind::{Intensity, TurbulenceGrid};

    /// The lab of the command line's defaults, flying `design`.
    fn lab(design: KiteDesign) -> Lab {
        Lab {
            design,
            nodes: 7,
            dt: None,
            seed: 1,
            wind_speed: 6.0,
            noise: (5.0, 7.0),
            gusts: (0.58, 5.0, 2.0),
            yaw_kick: 0.0,
            shear: Shear::Uniform,
            turbulence: TurbulenceSpec {
                intensity: Intensity::Class(TurbulenceClass::A),
                height: 25.0,
                grid: TurbulenceGrid {
                    cells: [256, 16, 16],
                    spacing: [2.0; 3],
                },
                seed: 1,
            },
            gust_class: TurbulenceClass::A,
            gust_start: 30.0,
            foil_model: None,
            threads: 1,
            integrator: airtens_physics::sim::Integrator::ImplicitRods,
            out: "out".into(),
        }
    }

    /// `--foil-model` reaches every design the lab flies (a flight's, and
    /// the line study's through `fly_as`), and `--nodes` with it.
    #[test]
    fn the_foil_model_and_nodes_given_reach_the_flown_design() {
        let design = KiteDesign::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/kites/reference.kite.ron"
        ))
        .expect("the reference design loads");
        let mut lab = lab(design.clone());
        assert_eq!(lab.fly_as(design.clone()).foil_model, design.foil_model);
        let other = match design.foil_model {
            FoilModel::Report => FoilModel::FlatPlate,
            _ => FoilModel::Report,
        };
        lab.foil_model = Some(other);
        let flown = lab.fly_as(design.clone());
        assert_eq!(flown.foil_model, other);
        let mut expected = design.clone().with_nodes(7);
        expected.foil_model = other;
        assert_eq!(flown, expected);
        let flight = lab.flight(design.size, WindCase::Steady, 1.0);
        assert_eq!(flight.design.foil_model, other);
    }
}
