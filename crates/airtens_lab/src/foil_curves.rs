//! The `foils` command: the lift and drag coefficients of both foil models
//! against the angle of attack, at a few aspect ratios.

use crate::experiments::{Lab, csv_file};
use crate::plot::{Panel, Series, line_charts};
use airtens_physics::forces::foil::{FoilModel, flat_plate_stall_angle};

/// The aspect ratios drawn.
pub const ASPECTS: [f64; 3] = [0.5, 1.0, 2.0];

/// Where a kite's sails fly on the curves, averaged over the last 10 s of a
/// steady flight.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OperatingPoints {
    /// Each sail's name, angle of attack (degrees) and aspect ratio.
    pub sails: Vec<(String, f64, f64)>,
    /// The length of the sails' lifts summed (each across the wind it
    /// felt), N.
    pub lift: f64,
    /// The length of their drags summed (each along it), N.
    pub drag: f64,
}

/// Where each sail of the lab's kite flies on the curves, averaged over the
/// last 10 of `seconds` of steady flight (neutral steering) at `depower`.
pub fn operating_points(lab: &Lab, seconds: f64, depower: f64) -> OperatingPoints {
    use bevy::prelude::*;
    use bevy_airtens::{Foil, KiteSteering};
    let f = lab.flight(
        lab.design.size,
        crate::experiments::WindCase::Steady,
        seconds,
    );
    let (mut app, kite) = f.app();
    if let Some(mut steering) = app.world_mut().get_mut::<KiteSteering>(kite) {
        steering.depower = depower;
    }
    let tick = f.tick;
    let ticks = (seconds / tick).ceil() as usize;
    let from = ticks.saturating_sub((10.0 / tick) as usize);
    let mut points = OperatingPoints::default();
    for i in 0..ticks {
        let (mut lift, mut drag) = (Vec3::ZERO.as_dvec3(), Vec3::ZERO.as_dvec3());
        app.update();
        if i < from {
            continue;
        }
        let mut q = app.world_mut().query::<(&Name, &Foil)>();
        for (k, (name, foil)) in q.iter(app.world()).enumerate() {
            if points.sails.len() <= k {
                points.sails.push((name.to_string(), 0.0, 0.0));
            }
            points.sails[k].1 += foil.state.alpha.to_degrees();
            points.sails[k].2 += foil.state.aspect;
            lift += foil.state.lift;
            drag += foil.state.drag;
        }
        points.lift += lift.length();
        points.drag += drag.length();
    }
    let n = (ticks - from).max(1) as f64;
    for s in &mut points.sails {
        s.1 /= n;
        s.2 /= n;
    }
    points.lift /= n;
    points.drag /= n;
    points
}

/// Writes `foils.csv` and `foils.png`: `C_L` and `C_D` of the report's
/// model and the flat plate, 0 to 90 degrees, at each of [`ASPECTS`].
pub fn foil_curves(lab: &Lab) -> Result<(), String> {
    let models = [
        (FoilModel::Report, "report"),
        (FoilModel::FlatPlate, "flat plate"),
    ];
    let mut header = vec!["alpha_deg".to_string()];
    for (_, name) in models {
        for a in ASPECTS {
            let tag = name.replace(' ', "_");
            header.push(format!("cl_{tag}_ar{a}"));
            header.push(format!("cd_{tag}_ar{a}"));
        }
    }
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut csv = csv_file(&lab.path("foils.csv"), &refs)?;
    let angles: Vec<f64> = (0..=180).map(|i| i as f64 * 0.5).collect();
    for &deg in &angles {
        let mut row = vec![deg];
        for (model, _) in models {
            for a in ASPECTS {
                let (cl, cd) = model.coefficients(deg.to_radians(), a);
                row.extend([cl, cd]);
            }
        }
        csv.row(&row).map_err(|e| e.to_string())?;
    }
    csv.finish().map_err(|e| e.to_string())?;
    let curves = |lift: bool| -> Vec<Series> {
        models
            .iter()
            .flat_map(|&(model, name)| {
                ASPECTS.iter().map(move |&a| Series {
                    name: match model {
                        FoilModel::FlatPlate => format!(
                            "{name}, A = {a} (stall {:.0} deg)",
                            flat_plate_stall_angle(a)
                        ),
                        FoilModel::Report => format!("{name}, A = {a}"),
                    },
                    points: (0..=180)
                        .map(|i| {
                            let deg = i as f64 * 0.5;
                            let (cl, cd) = model.coefficients(deg.to_radians(), a);
                            (deg, if lift { cl } else { cd })
                        })
                        .collect(),
                    marks: vec![],
                })
            })
            .collect()
    };
    line_charts(
        &lab.path("foils.png"),
        &[
            Panel {
                title: "Lift coefficient: the report's foil model and a stalling flat plate".into(),
                x_label: "angle of attack (deg)".into(),
                y_label: "C_L".into(),
                series: curves(true),
            },
            Panel {
                title: "Drag coefficient".into(),
                x_label: "angle of attack (deg)".into(),
                y_label: "C_D".into(),
                series: curves(false),
            },
        ],
    )
}
