//! The flight envelope: for each kite size and wind speed, the trim
//! (elevation, tether tension), its least-damped flight mode from the
//! linear stability analysis, where an eigenvalue first crosses into the
//! right half-plane (the onset), and what flights show there (holds the
//! middle, drifts off, oscillates, crashes) in steady wind and gusts with
//! both integrators. CSV, a root-locus style plot and a markdown table.

use crate::experiments::{Lab, WindCase};
use crate::parallel::run_flights;
use crate::plot::{Panel, Series, line_charts};
use airtens_harness::FlightRecord;
use airtens_physics::Vector3;
use airtens_physics::analysis::{KiteStability, TrimOptions};
use airtens_physics::sim::{Integrator, KiteId, ParticleId, Settings, Simulation};
use airtens_physics::wind::{WindSpec, WindState};
use std::fmt::Write as _;

/// The envelope's least-damped mode is the least damped below this, Hz
/// (above it are the rods' and cables' own vibrations).
pub use airtens_physics::analysis::FLIGHT_MODE_MAX_HZ;

/// What to sweep.
#[derive(Clone, Debug)]
pub struct EnvelopePlan {
    /// Kite sizes (spine length), m.
    pub sizes: Vec<f64>,
    /// Wind speeds of the analysis, m/s (ascending).
    pub speeds: Vec<f64>,
    /// Wind speeds flown, m/s.
    pub flight_speeds: Vec<f64>,
    /// Seconds per flight.
    pub flight_duration: f64,
    /// Gust seeds per speed.
    pub seeds: usize,
    /// The integrators flown, each with its step, s (`None`: chosen).
    pub integrators: Vec<(Integrator, Option<f64>)>,
    /// The launch's sideways offset, degrees (seeds the asymmetric modes
    /// in steady wind).
    pub yaw_kick: f64,
}

/// One mode, summarised.
#[derive(Clone, Debug)]
pub struct ModeSummary {
    /// What it does.
    pub kind: String,
    /// Growth rate (real part of the eigenvalue), 1/s.
    pub growth: f64,
    /// Frequency, Hz.
    pub frequency: f64,
    /// Damping ratio.
    pub damping: f64,
}

/// The analysis at one size and speed.
#[derive(Clone, Debug)]
pub struct TrimPoint {
    /// Kite size, m.
    pub size: f64,
    /// Wind speed, m/s.
    pub speed: f64,
    /// The trim and modes, or why there is none.
    pub result: Result<TrimSummary, String>,
}

/// A trim and its modes.
#[derive(Clone, Debug)]
pub struct TrimSummary {
    /// Tether elevation, degrees.
    pub elevation: f64,
    /// Tether tension, N.
    pub tension: f64,
    /// Newton steps.
    pub iterations: usize,
    /// The least-damped mode below [`FLIGHT_MODE_MAX_HZ`].
    pub least: ModeSummary,
    /// The largest growth rate of any mode, 1/s.
    pub least_any: f64,
    /// Every mode below [`FLIGHT_MODE_MAX_HZ`].
    pub flight_modes: Vec<ModeSummary>,
    /// Wall time of the trim and the analysis, s.
    pub seconds: f64,
}

/// Where the least stable flight mode first grows.
#[derive(Clone, Debug)]
pub struct Onset {
    /// Kite size, m.
    pub size: f64,
    /// Wind speed, m/s (bisected to 0.005 m/s).
    pub speed: f64,
    /// The mode that crosses.
    pub mode: ModeSummary,
}

/// What a flight showed.
#[derive(Clone, Debug)]
pub struct FlightVerdict {
    /// Kite size, m.
    pub size: f64,
    /// Wind speed, m/s.
    pub speed: f64,
    /// The wind.
    pub wind: WindCase,
    /// Its seed.
    pub seed: u64,
    /// The integrator.
    pub integrator: Integrator,
    /// Holds the middle, drifts off, oscillates, crashes, or failed.
    pub verdict: &'static str,
    /// Mean steering angle over the second half, degrees.
    pub mean_angle: f64,
    /// Peak-to-peak steering angle over the second half, degrees.
    pub angle_span: f64,
    /// The steering angle's swing over the second half (see [`swing`]), degrees.
    pub swing: f64,
    /// Lowest tether elevation over the second half, degrees.
    pub lowest_elevation: f64,
    /// When it crashed, s.
    pub crashed_at: Option<f64>,
}

/// Steering angles within this of the middle hold it (steady wind), degrees.
pub const HOLD_ANGLE: f64 = 5.0;
/// In gusts, the mean over the second half within this holds it, degrees.
pub const HOLD_ANGLE_GUSTS: f64 = 10.0;
/// A swing (see [`swing`]) above this oscillates (steady wind), degrees.
pub const OSCILLATION_SWING: f64 = 0.5;
/// In gusts, a swing above this oscillates, degrees.
pub const OSCILLATION_SWING_GUSTS: f64 = 2.0;
/// The window of [`swing`], s.
pub const SWING_WINDOW: f64 = 2.0;

/// The kite's bank: the angle of its sail's normal out of the plane of the
/// tether and the vertical, degrees.
pub fn bank(sample: &bevy_airtens::KiteSample) -> f64 {
    let t = &sample.tether;
    let lateral = airtens_physics::Vector3::new(t.x, t.y, t.z)
        .cross(&airtens_physics::Vector3::y())
        .try_normalize(1e-12)
        .unwrap_or_else(airtens_physics::Vector3::z);
    let n = &sample.normal;
    (n.x * lateral.x + n.y * lateral.y + n.z * lateral.z)
        .clamp(-1.0, 1.0)
        .asin()
        .to_degrees()
}

/// The kite's oscillation about its slow drift: the median over
/// [`SWING_WINDOW`]-second windows of half the peak-to-peak bank (see
/// [`bank`]) in each, degrees. It sees the kite's fast modes (the 2.4 Hz
/// roll of the reference kite) and not a slow drift or a settled offset.
pub fn swing(samples: &[&bevy_airtens::KiteSample]) -> f64 {
    let mut halves = Vec::new();
    let mut k = 0;
    while k < samples.len() {
        let start = samples[k].time;
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        let mut count = 0;
        while k < samples.len() && samples[k].time < start + SWING_WINDOW {
            let b = bank(samples[k]);
            lo = lo.min(b);
            hi = hi.max(b);
            k += 1;
            count += 1;
        }
        if count > 2 {
            halves.push(0.5 * (hi - lo));
        }
    }
    crate::stats::median(&halves).unwrap_or(0.0)
}

/// The design at `size` in a simulation in steady wind of `speed`.
pub fn kite_sim(lab: &Lab, size: f64, speed: f64) -> Result<(Simulation, KiteId), String> {
    let design = lab.fly_as(lab.design.scaled_to(size));
    crate::experiments::launched(
        &design,
        Settings::default(),
        WindState::new(
            WindSpec {
                speed,
                ..Default::default()
            },
            lab.seed,
        )
        .with_shear(lab.shear),
    )
}

fn summarise(s: &KiteStability, seconds: f64) -> TrimSummary {
    let summary = |m: &airtens_physics::analysis::KiteMode| ModeSummary {
        kind: m.kind.to_string(),
        growth: m.mode.growth_rate(),
        frequency: m.mode.frequency(),
        damping: m.mode.damping_ratio(),
    };
    let flight_modes: Vec<ModeSummary> = s
        .modes
        .iter()
        .filter(|m| m.mode.frequency() < FLIGHT_MODE_MAX_HZ)
        .map(summary)
        .collect();
    TrimSummary {
        elevation: s.elevation,
        tension: s.tether_tension,
        iterations: s.trim.iterations,
        least: flight_modes.first().cloned().unwrap_or(ModeSummary {
            kind: "none".into(),
            growth: f64::NAN,
            frequency: f64::NAN,
            damping: f64::NAN,
        }),
        least_any: s.modes.first().map_or(f64::NAN, |m| m.mode.growth_rate()),
        flight_modes,
        seconds,
    }
}

fn analyse(sim: &mut Simulation, id: KiteId, speed: f64) -> Result<TrimSummary, String> {
    sim.wind_mut().spec.speed = speed;
    let start = std::time::Instant::now();
    let s = sim
        .kite_stability(id, &TrimOptions::default())
        .map_err(|e| e.to_string())?;
    Ok(summarise(&s, start.elapsed().as_secs_f64()))
}

/// The largest change of wind speed between two trims of a continuation, m/s.
pub const CONTINUATION_STEP: f64 = 0.5;

/// Every particle's position.
type Placement = Vec<(ParticleId, Vector3)>;

fn place(sim: &mut Simulation, positions: &[(ParticleId, Vector3)]) {
    for &(id, x) in positions {
        if let Some(p) = sim.particle_mut(id) {
            p.position = x;
            p.velocity = Vector3::zeros();
        }
    }
}

fn positions(sim: &Simulation) -> Vec<(ParticleId, Vector3)> {
    sim.particles().map(|(id, p)| (id, p.position)).collect()
}

/// Trims and analyses the design at `size` at every speed, by continuation
/// from the lab's wind speed (the trim at each speed starts from its
/// neighbour's, through intermediate trims at most [`CONTINUATION_STEP`]
/// apart; a speed that still fails is tried from the launch pose), and
/// bisects the onset: the lowest speed above which a flight mode grows.
pub fn sweep(
    lab: &Lab,
    size: f64,
    speeds: &[f64],
) -> Result<(Vec<TrimPoint>, Option<Onset>), String> {
    let mut sorted = speeds.to_vec();
    sorted.sort_by(f64::total_cmp);
    let start = sorted
        .iter()
        .position(|&s| s >= lab.wind_speed)
        .unwrap_or(sorted.len().saturating_sub(1));
    let mut points: Vec<TrimPoint> = Vec::new();
    let mut onset = None;
    // Up from the start, then down from it.
    for (branch, list) in [
        sorted[start..].to_vec(),
        sorted[..start].iter().rev().copied().collect::<Vec<_>>(),
    ]
    .into_iter()
    .enumerate()
    {
        let (mut sim, id) = kite_sim(lab, size, lab.wind_speed)?;
        let mut last: Option<(f64, Placement, TrimSummary)> = None;
        if branch == 1 {
            // Start the lower branch from the start speed's trim.
            if let Ok(s) = analyse(&mut sim, id, sorted[start]) {
                last = Some((sorted[start], positions(&sim), s));
            }
        }
        for &speed in &list {
            // Walk from the last good trim in steps of at most
            // CONTINUATION_STEP; if that fails, try again from the launch.
            if let Some((previous, _, _)) = &last {
                let previous = *previous;
                let legs = ((speed - previous).abs() / CONTINUATION_STEP).ceil() as usize;
                // Only the trims: the modes between are not wanted.
                for k in 1..legs {
                    sim.wind_mut().spec.speed =
                        previous + (speed - previous) * k as f64 / legs as f64;
                    sim.trim(&TrimOptions::default()).ok();
                }
            }
            let mut result = analyse(&mut sim, id, speed);
            if result.is_err() {
                let (mut fresh, fresh_id) = kite_sim(lab, size, speed)?;
                if let Ok(r) = analyse(&mut fresh, fresh_id, speed) {
                    (sim, result) = (fresh, Ok(r));
                } else if let Some((_, at, _)) = &last {
                    place(&mut sim, at);
                }
            }
            if let Ok(summary) = &result {
                if branch == 0
                    && onset.is_none()
                    && let Some((previous, at, before)) = &last
                    && before.least.growth < 0.0
                    && summary.least.growth >= 0.0
                {
                    onset = bisect(&mut sim, id, size, (*previous, at.clone()), speed);
                    analyse(&mut sim, id, speed).ok();
                }
                last = Some((speed, positions(&sim), summary.clone()));
            }
            points.push(TrimPoint {
                size,
                speed,
                result,
            });
        }
    }
    points.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok((points, onset))
}

/// Bisects between a stable trim (`stable`, its speed and positions) and
/// an unstable speed to 0.005 m/s.
fn bisect(
    sim: &mut Simulation,
    id: KiteId,
    size: f64,
    stable: (f64, Vec<(ParticleId, Vector3)>),
    unstable: f64,
) -> Option<Onset> {
    let (mut lo, mut at) = stable;
    let mut hi = unstable;
    let mut crossing = None;
    while hi - lo > 0.005 {
        let mid = 0.5 * (lo + hi);
        place(sim, &at);
        match analyse(sim, id, mid) {
            Ok(s) if s.least.growth < 0.0 => {
                lo = mid;
                at = positions(sim);
            }
            Ok(s) => {
                hi = mid;
                crossing = Some(s.least);
            }
            Err(_) => break,
        }
    }
    if crossing.is_none() {
        place(sim, &at);
        crossing = analyse(sim, id, hi).ok().map(|s| s.least);
    }
    crossing.map(|mode| Onset {
        size,
        speed: 0.5 * (lo + hi),
        mode,
    })
}

/// The verdict on a flight from its second half, with its mean steering
/// angle, peak-to-peak angle, swing and lowest elevation (degrees).
pub fn verdict(record: &FlightRecord, wind: WindCase, duration: f64) -> (&'static str, [f64; 4]) {
    let window: Vec<_> = record
        .samples
        .iter()
        .filter(|s| s.time >= 0.5 * duration)
        .collect();
    let angles: Vec<f64> = window.iter().map(|s| s.steering_angle).collect();
    let mean = angles.iter().sum::<f64>() / angles.len().max(1) as f64;
    let (lo, hi) = angles
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &a| (lo.min(a), hi.max(a)));
    let span = if lo > hi { 0.0 } else { hi - lo };
    let swing = swing(window.as_slice());
    let lowest = window.iter().map(|s| s.elevation).fold(f64::MAX, f64::min);
    let (hold, oscillation) = if wind == WindCase::Steady {
        (HOLD_ANGLE, OSCILLATION_SWING)
    } else {
        (HOLD_ANGLE_GUSTS, OSCILLATION_SWING_GUSTS)
    };
    let word = if record.failed_at().is_some() {
        "failed"
    } else if record.crashed_at.is_some() {
        "crashes"
    } else if swing > oscillation {
        "oscillates"
    } else if mean.abs() > hold || (wind == WindCase::Steady && lo.abs().max(hi.abs()) > hold) {
        "drifts off"
    } else {
        "holds the middle"
    };
    (word, [mean, span, swing, lowest])
}

/// Flies every size at every flight speed in steady wind (one flight per
/// integrator) and in gusts (each seed, each integrator). The gusts keep
/// the lab's intensity: their speed spread scales with the wind.
pub fn fly(lab: &Lab, plan: &EnvelopePlan) -> Vec<FlightVerdict> {
    let mut flights = Vec::new();
    let mut labels = Vec::new();
    let intensity = lab.gusts.0 / lab.wind_speed.max(1e-9);
    for &size in &plan.sizes {
        for &speed in &plan.flight_speeds {
            for &(integrator, dt) in &plan.integrators {
                for (wind, seeds) in [(WindCase::Steady, 1), (WindCase::Gusts, plan.seeds)] {
                    for k in 0..seeds as u64 {
                        let at = Lab {
                            wind_speed: speed,
                            gusts: (intensity * speed, lab.gusts.1, lab.gusts.2),
                            dt,
                            integrator,
                            yaw_kick: plan.yaw_kick,
                            seed: lab.seed.wrapping_add(k),
                            ..lab.clone()
                        };
                        flights.push(at.flight(size, wind, plan.flight_duration));
                        labels.push((size, speed, wind, at.seed, integrator));
                    }
                }
            }
        }
    }
    let records = run_flights(&flights, lab.threads, "envelope flights");
    labels
        .into_iter()
        .zip(records)
        .map(|((size, speed, wind, seed, integrator), record)| {
            let (verdict, [mean_angle, angle_span, swing, lowest_elevation]) =
                verdict(&record, wind, plan.flight_duration);
            FlightVerdict {
                size,
                speed,
                wind,
                seed,
                integrator,
                verdict,
                mean_angle,
                angle_span,
                swing,
                lowest_elevation,
                crashed_at: record.crashed_at,
            }
        })
        .collect()
}

impl FlightVerdict {
    /// The integrator's name.
    pub fn integrator_name(&self) -> &'static str {
        integrator_name(self.integrator)
    }
}

/// How the tables name an integrator: `implicit` or `explicit`.
pub(crate) fn integrator_name(i: Integrator) -> &'static str {
    match i {
        Integrator::ImplicitRods => "implicit",
        Integrator::SymplecticEuler => "explicit",
    }
}

/// Writes `envelope.csv`, `envelope_modes.csv`, `envelope_flights.csv`,
/// `envelope.png` and `envelope.md`, and returns the markdown.
pub fn write_envelope(
    lab: &Lab,
    plan: &EnvelopePlan,
    points: &[TrimPoint],
    onsets: &[Onset],
    flights: &[FlightVerdict],
) -> Result<String, String> {
    let io = |e: std::io::Error| e.to_string();
    write_trim_csvs(lab, points)?;
    write_flights_csv(lab, flights)?;
    plot_modes(lab, plan, points)?;
    let mut md = String::new();
    onsets_and_growth(&mut md, lab, plan, points, onsets);
    size_tables(&mut md, plan, points, flights);
    std::fs::write(lab.path("envelope.md"), &md).map_err(io)?;
    Ok(md)
}

/// `envelope.csv` (a row per trim) and `envelope_modes.csv` (a row per
/// flight mode at each trim).
fn write_trim_csvs(lab: &Lab, points: &[TrimPoint]) -> Result<(), String> {
    let io = |e: std::io::Error| e.to_string();
    let mut csv = String::from(
        "size_m,wind_m_s,trimmed,elevation_deg,tension_n,newton_steps,least_mode,least_growth_per_s,\
         least_frequency_hz,least_damping_ratio,largest_growth_any_mode_per_s,analysis_s,error\n",
    );
    let mut modes_csv =
        String::from("size_m,wind_m_s,mode,growth_per_s,frequency_hz,damping_ratio\n");
    for p in points {
        match &p.result {
            Ok(s) => {
                let _ = writeln!(
                    csv,
                    "{},{},1,{:.4},{:.3},{},{},{:.6},{:.5},{:.5},{:.6},{:.4},",
                    p.size,
                    p.speed,
                    s.elevation,
                    s.tension,
                    s.iterations,
                    s.least.kind,
                    s.least.growth,
                    s.least.frequency,
                    s.least.damping,
                    s.least_any,
                    s.seconds
                );
                for m in &s.flight_modes {
                    let _ = writeln!(
                        modes_csv,
                        "{},{},{},{:.6},{:.5},{:.5}",
                        p.size, p.speed, m.kind, m.growth, m.frequency, m.damping
                    );
                }
            }
            Err(e) => {
                let _ = writeln!(
                    csv,
                    "{},{},0,,,,,,,,,,\"{}\"",
                    p.size,
                    p.speed,
                    e.replace('"', "'")
                );
            }
        }
    }
    std::fs::write(lab.path("envelope.csv"), csv).map_err(io)?;
    std::fs::write(lab.path("envelope_modes.csv"), modes_csv).map_err(io)?;
    Ok(())
}

/// `envelope_flights.csv`: a row per flight and its verdict.
fn write_flights_csv(lab: &Lab, flights: &[FlightVerdict]) -> Result<(), String> {
    let io = |e: std::io::Error| e.to_string();
    let mut fcsv = String::from(
        "size_m,wind_m_s,wind_model,seed,integrator,verdict,mean_angle_deg,angle_span_deg,\
         swing_deg,lowest_elevation_deg,crashed_at_s\n",
    );
    for f in flights {
        let _ = writeln!(
            fcsv,
            "{},{},{},{},{},{},{:.3},{:.3},{:.3},{:.3},{}",
            f.size,
            f.speed,
            f.wind.column(),
            f.seed,
            integrator_name(f.integrator),
            f.verdict,
            f.mean_angle,
            f.angle_span,
            f.swing,
            f.lowest_elevation,
            f.crashed_at.map_or(String::new(), |t| format!("{t:.2}"))
        );
    }
    std::fs::write(lab.path("envelope_flights.csv"), fcsv).map_err(io)?;
    Ok(())
}

/// `envelope.png`, root-locus style: each flight mode's growth rate against
/// the wind, a panel per size.
fn plot_modes(lab: &Lab, plan: &EnvelopePlan, points: &[TrimPoint]) -> Result<(), String> {
    let mut panels = Vec::new();
    for &size in &plan.sizes {
        let mut by_kind: Vec<Series> = Vec::new();
        for p in points.iter().filter(|p| p.size == size) {
            let Ok(s) = &p.result else { continue };
            for m in &s.flight_modes {
                let series = match by_kind.iter_mut().find(|k| k.name == m.kind) {
                    Some(k) => k,
                    None => {
                        by_kind.push(Series {
                            name: m.kind.clone(),
                            points: Vec::new(),
                            marks: Vec::new(),
                        });
                        by_kind.last_mut().expect("just pushed")
                    }
                };
                series.marks.push((p.speed, m.growth.max(-3.0)));
            }
        }
        let (lo, hi) = (
            plan.speeds.first().copied().unwrap_or(0.0),
            plan.speeds.last().copied().unwrap_or(1.0),
        );
        by_kind.insert(
            0,
            Series {
                name: "stable below".into(),
                points: vec![(lo, 0.0), (hi, 0.0)],
                marks: Vec::new(),
            },
        );
        panels.push(Panel {
            title: format!(
                "{size} m kite: real part of each mode under {FLIGHT_MODE_MAX_HZ} Hz at its trim"
            ),
            x_label: "wind speed (m/s)".into(),
            y_label: "growth rate (1/s), clipped at -3".into(),
            series: by_kind,
        });
    }
    line_charts(&lab.path("envelope.png"), &panels)?;
    Ok(())
}

/// The markdown's head: what was done, each size's onset, and every run of
/// speeds at which a flight mode grows.
fn onsets_and_growth(
    md: &mut String,
    lab: &Lab,
    plan: &EnvelopePlan,
    points: &[TrimPoint],
    onsets: &[Onset],
) {
    let md = &mut *md;
    let _ = writeln!(
        md,
        "Flight envelope of {} (N = {}): trim and least-damped flight mode (under {} Hz) \
         by linear stability; flights of {} s launched {} degrees off the middle, verdict over \
         the second half.\n",
        lab.design.name, lab.nodes, FLIGHT_MODE_MAX_HZ, plan.flight_duration, plan.yaw_kick
    );
    for o in onsets {
        let _ = writeln!(
            md,
            "- {} m: onset at {:.3} m/s: {} at {:.2} Hz crosses into growth",
            o.size, o.speed, o.mode.kind, o.mode.frequency
        );
    }
    for &size in &plan.sizes {
        if !onsets.iter().any(|o| o.size == size) {
            let _ = writeln!(md, "- {size} m: no onset in the speeds swept");
        }
        // Every run of speeds at which a flight mode grows.
        let mut runs: Vec<(f64, f64, String)> = Vec::new();
        let mut open = false;
        for p in points.iter().filter(|p| p.size == size) {
            match &p.result {
                Ok(s) if s.least.growth >= 0.0 => {
                    if open && let Some(last) = runs.last_mut() {
                        last.1 = p.speed;
                    } else {
                        runs.push((p.speed, p.speed, s.least.kind.clone()));
                    }
                    open = true;
                }
                _ => open = false,
            }
        }
        for (from, to, kind) in runs {
            let _ = writeln!(
                md,
                "- {size} m: a flight mode grows from {from} to {to} m/s ({kind} at {from} m/s)"
            );
        }
    }
}

/// A table per size: each wind's trim and least-damped mode beside the
/// flights' verdicts.
fn size_tables(
    md: &mut String,
    plan: &EnvelopePlan,
    points: &[TrimPoint],
    flights: &[FlightVerdict],
) {
    let md = &mut *md;
    let headers: Vec<String> = plan
        .integrators
        .iter()
        .flat_map(|&(i, _)| {
            [
                format!("steady, {}", integrator_name(i)),
                format!("gusts, {} ({} seeds)", integrator_name(i), plan.seeds),
            ]
        })
        .collect();
    for &size in &plan.sizes {
        let _ = writeln!(
            md,
            "\n{size} m:\n\n| wind (m/s) | elevation (deg) | tension (N) | least-damped flight mode | {} |",
            headers.join(" | ")
        );
        let _ = writeln!(md, "|---|---|---|---|{}", "---|".repeat(headers.len()));
        for p in points.iter().filter(|p| p.size == size) {
            let analysis = match &p.result {
                Ok(s) => format!(
                    "{:.1} | {:.1} | {} {:.2} Hz, growth {:+.3}/s, damping {:+.3}",
                    s.elevation,
                    s.tension,
                    s.least.kind,
                    s.least.frequency,
                    s.least.growth,
                    s.least.damping
                ),
                Err(e) => format!("- | - | {e}"),
            };
            let mut cells = Vec::new();
            for &(integrator, _) in &plan.integrators {
                for wind in [WindCase::Steady, WindCase::Gusts] {
                    let these: Vec<&FlightVerdict> = flights
                        .iter()
                        .filter(|f| {
                            f.size == size
                                && (f.speed - p.speed).abs() < 1e-9
                                && f.wind == wind
                                && f.integrator == integrator
                        })
                        .collect();
                    cells.push(if these.is_empty() {
                        String::new()
                    } else {
                        let mut words: Vec<&str> = these.iter().map(|f| f.verdict).collect();
                        words.sort_unstable();
                        words.dedup();
                        let worst = these
                            .iter()
                            .max_by(|a, b| a.swing.total_cmp(&b.swing))
                            .expect("not empty");
                        format!(
                            "{} ({:+.0} deg, swing {:.1})",
                            words.join(" / "),
                            worst.mean_angle,
                            worst.swing
                        )
                    });
                }
            }
            let _ = writeln!(md, "| {} | {analysis} | {} |", p.speed, cells.join(" | "));
        }
    }
}
