//! What the tether's own weight and drag do to the kite (lab command
//! `line`). The reference kite flies 60 s in steady wind on lines of each
//! length three ways: the massless straight spring the report uses, a chain
//! of point masses that sags under its weight, and that chain in the wind
//! as well (cylinder drag on every segment). Over the last 20 s: the
//! kite's elevation, the tension at the kite and at the anchor, the angle
//! the line leaves the ground at, and the sag below the chord; the chain
//! with half the segments shows the figures have converged in the segment
//! count.

use crate::experiments::Lab;
use crate::plot::{Panel, Series, line_charts};
use airtens_harness::{DEFAULT_TICK, StepsTaken};
use airtens_physics::forces::line::LineDrag;
use airtens_physics::sim::{Point, Serial, Settings, StepLimit, StepRule};
use airtens_physics::wind::{WindSpec, WindState};
use std::fmt::Write as _;

/// Mass per metre of the line, kg/m (a 2 mm braided Dyneema line, about
/// 300 kg breaking strength).
pub const LINE_DENSITY: f64 = 0.0025;
/// Its diameter, m.
pub const LINE_DIAMETER: f64 = 0.002;
/// Its cross-flow drag coefficient (a cylinder at a Reynolds number near
/// 1000: 6 m/s across 2 mm).
pub const LINE_DRAG_COEFFICIENT: f64 = 1.0;
/// Seconds flown, and the last seconds averaged.
pub const FLY_SECONDS: f64 = 60.0;
/// The last seconds of the flight that are averaged.
pub const AVERAGE_SECONDS: f64 = 20.0;

/// One way of modelling the line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineModel {
    /// How the table names it.
    pub name: &'static str,
    /// Segments.
    pub segments: usize,
    /// Mass per metre, kg/m.
    pub density: f64,
    /// Its drag.
    pub drag: LineDrag,
}

/// The three models at `segments` (and the full one at half of them).
pub fn models(segments: usize) -> Vec<LineModel> {
    let drag = LineDrag {
        diameter: LINE_DIAMETER,
        drag_coefficient: LINE_DRAG_COEFFICIENT,
    };
    let chain = |name, segments, drag| LineModel {
        name,
        segments,
        density: LINE_DENSITY,
        drag,
    };
    vec![
        LineModel {
            name: "spring (massless, no drag)",
            segments: 1,
            density: 0.0,
            drag: LineDrag::NONE,
        },
        chain("weight", segments, LineDrag::NONE),
        chain("weight + drag", segments, drag),
        chain(
            "weight + drag, half the segments",
            (segments / 2).max(2),
            drag,
        ),
    ]
}

/// One flight's averages.
#[derive(Clone, Debug)]
pub struct LineRow {
    /// Line length, m.
    pub length: f64,
    /// The model.
    pub model: LineModel,
    /// Kite elevation, degrees.
    pub elevation: f64,
    /// Tension at the kite, N.
    pub kite_tension: f64,
    /// Tension at the anchor, N.
    pub anchor_tension: f64,
    /// The angle the line leaves the anchor at, above the horizontal, degrees.
    pub anchor_angle: f64,
    /// The largest distance of the line below its chord at the end, m.
    pub sag: f64,
    /// The line's distance below the chord against the distance along it
    /// from the anchor, at the end, m.
    pub shape: Vec<(f64, f64)>,
    /// The steps it was flown in.
    pub steps: StepsTaken,
}

/// Flies the lab's design on a line of `length` modelled as `model`.
pub fn fly_line(lab: &Lab, length: f64, model: &LineModel) -> Result<LineRow, String> {
    let mut design = lab.fly_as(lab.design.clone());
    let t = &mut design.tether;
    // The same line material at any length: EA and the damping per metre stay.
    let (ea, damping) = (t.stiffness * t.length, t.damping * t.length);
    t.length = length;
    t.max_length = t.max_length.max(length);
    t.stiffness = ea / length;
    t.damping = damping / length;
    t.segments = model.segments;
    t.line_density = model.density;
    t.diameter = model.drag.diameter;
    t.drag_coefficient = model.drag.drag_coefficient;
    let (mut sim, id) = crate::experiments::launched(
        &design,
        Settings {
            dt: lab.dt.unwrap_or(DEFAULT_TICK),
            integrator: lab.integrator,
            ..Default::default()
        },
        WindState::new(
            WindSpec {
                speed: lab.wind_speed,
                ..Default::default()
            },
            lab.seed,
        )
        .with_shear(lab.shear)
        .with_ramp_up(design.launch.wind_ramp),
    )?;
    let tether = sim.kite(id).map(|k| k.parts().tether).ok_or("no kite")?;
    // A given step in chunks of 0.1 s; the chosen one tick by tick, as the
    // plugin chooses it.
    let chunk = lab.dt.map(|dt| ((0.1 / dt).round() as u64).max(1));
    let (mut n, mut sums) = (0.0, [0.0; 4]);
    let mut steps = StepsTaken::default();
    let label = format!("{length} m line, {}", model.name);
    while sim.time() < FLY_SECONDS - 1e-9 {
        let limit = match chunk {
            Some(chunk) => {
                sim.advance(chunk);
                StepLimit::Given
            }
            None => {
                sim.advance_by(DEFAULT_TICK, &StepRule::default(), &Serial)
                    .limit
            }
        };
        steps.note_step(sim.settings().dt, sim.stable_dt(), limit);
        let events = sim.events();
        if let Some(e) = events.errors.first() {
            return Err(format!("{label}: at {:.2} s: {}", e.time, e.message));
        }
        let sample = sim.kite(id).and_then(|k| k.sample()).ok_or("no sample")?;
        if sample.state.crashed() {
            return Err(format!("{label}: the kite crashed at {:.2} s", sim.time()));
        }
        if sim.time() > FLY_SECONDS - AVERAGE_SECONDS {
            let t = sim.tether(tether).ok_or("no tether")?;
            let horizontal = (t.pull.x * t.pull.x + t.pull.z * t.pull.z).sqrt();
            let values = [
                sample.elevation,
                t.tension,
                t.pull.norm(),
                t.pull.y.atan2(horizontal).to_degrees(),
            ];
            for (s, v) in sums.iter_mut().zip(values) {
                *s += v;
            }
            n += 1.0;
        }
    }
    let t = sim.tether(tether).ok_or("no tether")?;
    let end = sim
        .kite(id)
        .and_then(|k| k.sample())
        .ok_or("no sample")?
        .tether
        + t.anchor;
    let chord = (end - t.anchor).normalize();
    let mut shape = vec![(0.0, 0.0)];
    let mut along = 0.0;
    let mut last = t.anchor;
    for p in t.via() {
        let Point::Particle(p) = p else { continue };
        let x = sim.particle(*p).ok_or("a line point is gone")?.position;
        along += (x - last).norm();
        last = x;
        let off = x - t.anchor;
        let across = off - chord * off.dot(&chord);
        // Below the chord is positive.
        shape.push((
            along,
            across.norm() * if across.y < 0.0 { 1.0 } else { -1.0 },
        ));
    }
    shape.push((along + (end - last).norm(), 0.0));
    let sag = shape.iter().map(|p| p.1).fold(0.0, f64::max);
    let mean = |k: usize| sums[k] / n;
    Ok(LineRow {
        length,
        model: *model,
        elevation: mean(0),
        kite_tension: mean(1),
        anchor_tension: mean(2),
        anchor_angle: mean(3),
        sag,
        shape,
        steps,
    })
}

/// Every model at every length, in parallel; writes `line.csv`, `line.md`
/// and `line.png` and returns the table.
pub fn line_study(lab: &Lab, lengths: &[f64], segments: usize) -> Result<String, String> {
    let cases: Vec<(f64, LineModel)> = lengths
        .iter()
        .flat_map(|&l| models(segments).into_iter().map(move |m| (l, m)))
        .collect();
    let rows: Vec<LineRow> =
        crate::parallel::map(lab.threads, &cases, "line", |(l, m)| fly_line(lab, *l, m))
            .into_iter()
            .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(&lab.out).map_err(|e| e.to_string())?;
    let mut csv = String::from(
        "length_m,model,segments,elevation_deg,kite_tension_n,anchor_tension_n,anchor_angle_deg,sag_m,step_ms\n",
    );
    let mut md = format!(
        "Reference kite, N = {}, steady {} m/s, {}, {FLY_SECONDS} s flights averaged over \
         the last {AVERAGE_SECONDS} s. Line: EA {:.0} N, {} g/m, {} mm, C_d {}.\n\n\
         | line | model | segments | elevation (deg) | tension at the kite (N) | tension at the anchor (N) | angle at the anchor (deg) | sag (m) | step |\n\
         |---|---|---|---|---|---|---|---|---|\n",
        lab.nodes,
        lab.wind_speed,
        crate::experiments::step_words(lab.dt),
        lab.design.tether.stiffness * lab.design.tether.length,
        LINE_DENSITY * 1e3,
        LINE_DIAMETER * 1e3,
        LINE_DRAG_COEFFICIENT,
    );
    for r in &rows {
        let _ = writeln!(
            csv,
            "{},{},{},{:.4},{:.3},{:.3},{:.4},{:.4},{:.4}",
            r.length,
            r.model.name.replace(',', ";"),
            r.model.segments,
            r.elevation,
            r.kite_tension,
            r.anchor_tension,
            r.anchor_angle,
            r.sag,
            r.steps.longest * 1e3
        );
        let _ = writeln!(
            md,
            "| {} m | {} | {} | {:.2} | {:.1} | {:.1} | {:.2} | {:.3} | {} |",
            r.length,
            r.model.name,
            r.model.segments,
            r.elevation,
            r.kite_tension,
            r.anchor_tension,
            r.anchor_angle,
            r.sag,
            r.steps.describe()
        );
    }
    std::fs::write(lab.out.join("line.csv"), csv).map_err(|e| e.to_string())?;
    std::fs::write(lab.out.join("line.md"), &md).map_err(|e| e.to_string())?;
    let panels: Vec<Panel> = lengths
        .iter()
        .map(|&l| Panel {
            title: format!("{l} m line: distance below the straight chord, after {FLY_SECONDS} s"),
            x_label: "along the line from the anchor (m)".into(),
            y_label: "below the chord (m)".into(),
            series: rows
                .iter()
                .filter(|r| r.length == l && r.model.segments > 1)
                .map(|r| Series {
                    name: format!("{} ({} segments)", r.model.name, r.model.segments),
                    points: r.shape.clone(),
                    marks: vec![],
                })
                .collect(),
        })
        .collect();
    line_charts(&lab.out.join("line.png"), &panels)?;
    Ok(md)
}
