//! The `foils` command: the lift and drag coefficients of both foil models
//! against the angle of attack, at a few aspect ratios.

use crate::experiments::{Lab, csv_file};
use crate::plot::{Panel, Series, line_charts};
use airtens_physics::forces::foil::{FoilModel, flat_plate_stall_angle};

/// The aspect ratios drawn.
pub const ASPECTS: [f64; 3] = [0.5, 1.0, 2.0];

/// Where each sail of the lab's kite flies on the curves: its name, angle
/// of attack (degrees) and aspect ratio, averaged over the last 10 of
/// `seconds` of steady flight (neutral steering).
pub fn operating_points(lab: &Lab, seconds: f64) -> Vec<(String, f64, f64)> {
    use bevy::prelude::*;
    use bevy_airtens::Foil;
    let f = lab.flight(
        lab.design.size,
        crate::experiments::WindCase::Steady,
        seconds,
    );
    let (mut app, _) = f.app();
    let tick = f.tick;
    let ticks = (seconds / tick).ceil() as usize;
    let from = ticks.saturating_sub((10.0 / tick) as usize);
    let mut sums: Vec<(String, f64, f64)> = Vec::new();
    for i in 0..ticks {
        app.update();
        if i < from {
            continue;
        }
        let mut q = app.world_mut().query::<(&Name, &Foil)>();
        for (k, (name, foil)) in q.iter(app.world()).enumerate() {
            if sums.len() <= k {
                sums.push((name.to_string(), 0.0, 0.0));
            }
            sums[k].1 += foil.state.alpha.to_degrees();
            sums[k].2 += foil.state.aspect;
        }
    }
    let n = (ticks - from).max(1) as f64;
    sums.into_iter()
        .map(|(name, a, r)| (name, a / n, r / n))
        .collect()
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
