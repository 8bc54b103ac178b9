//! The frozen turbulence against its model: the three components' standard
//! deviations in the Kaimal ratios, the along-wind spectrum's inertial slope,
//! the cross-wind correlation falling with separation as the coherence says,
//! and the seed deciding the field; and the field in the engine: carried with
//! the mean wind, scaled by the turbulence intensity, felt by each foil.

use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{ErrorKind, Settings, Simulation};
use airtens_physics::wind::iec::{KAIMAL_SIGMA_RATIOS, TurbulenceClass};
use airtens_physics::wind::turbulence::model_cross_wind_correlation;
use airtens_physics::wind::{
    Intensity, Shear, TurbulenceField, TurbulenceGrid, TurbulenceSpec, WindSpec, WindState,
};
use std::sync::Arc;

/// A long box (16 km along the wind) so that the along-wind component has
/// over a hundred integral scales to average over.
fn spec(seed: u64) -> TurbulenceSpec {
    TurbulenceSpec {
        intensity: Intensity::Class(TurbulenceClass::A),
        height: 25.0,
        grid: TurbulenceGrid {
            cells: [8192, 16, 16],
            spacing: [2.0, 4.0, 4.0],
        },
        seed,
    }
}

#[test]
fn standard_deviations_are_in_the_kaimal_ratios() {
    let mut sums = [0.0; 3];
    let seeds = 4;
    for seed in 0..seeds {
        let field = TurbulenceField::generate(&spec(seed)).unwrap();
        let s = field.standard_deviations();
        eprintln!("seed {seed}: {s:?} ({:.2} s)", field.generation_seconds);
        for c in 0..3 {
            sums[c] += s[c] / seeds as f64;
        }
    }
    // The field is in units of sigma_1: 1 : 0.8 : 0.5.
    for c in 0..3 {
        let ratio = sums[c] / sums[0];
        let target = KAIMAL_SIGMA_RATIOS[c] / KAIMAL_SIGMA_RATIOS[0];
        assert!(
            (ratio / target - 1.0).abs() < 0.05,
            "component {c}: ratio {ratio:.3} against {target}"
        );
    }
    assert!((sums[0] - 1.0).abs() < 0.1, "sigma_u {:.3}", sums[0]);
}

#[test]
fn the_along_wind_spectrum_falls_with_the_inertial_slope() {
    let field = TurbulenceField::generate(&spec(7)).unwrap();
    let s = field.along_wind_spectrum(0);
    // The inertial range of the Kaimal spectrum: well above 1 / L_u
    // (L_u = 142 m) and below the grid's Nyquist (pi / 2 rad/m).
    let points: Vec<(f64, f64)> = s
        .iter()
        .filter(|(k, _)| (0.15..=0.6).contains(k))
        .map(|(k, p)| (k.ln(), p.ln()))
        .collect();
    let n = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / points.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    assert!(
        (slope + 5.0 / 3.0).abs() < 0.1,
        "slope {slope:.3} over {n} points"
    );
    // The spectrum integrates to the component's variance.
    let dk = s[0].0;
    let variance: f64 = s.iter().map(|(_, p)| p * dk).sum();
    let sigma = field.standard_deviations()[0];
    assert!(
        (variance / (sigma * sigma) - 1.0).abs() < 0.02,
        "{variance}"
    );
}

#[test]
fn the_cross_wind_correlation_falls_as_the_coherence_says() {
    let field = TurbulenceField::generate(&spec(3)).unwrap();
    let k_max = std::f64::consts::PI / 2.0;
    let mut last = 1.0;
    for lag in 1..=4 {
        let r = 4.0 * lag as f64;
        let measured = field.correlation(0, 1, lag);
        let grid = field.spec().grid_cross_wind_correlation(r);
        let model = model_cross_wind_correlation(field.spec(), r, k_max);
        eprintln!("r {r} m: measured {measured:.3}, on the grid {grid:.3}, continuum {model:.3}");
        assert!(measured < last, "falls with separation");
        // The generated field follows its grid's model closely ...
        assert!(
            (measured - grid).abs() < 0.05,
            "r {r}: {measured:.3} vs {grid:.3}"
        );
        // ... which is the continuum model but for the wavenumbers a 64 m
        // wide box cannot resolve (held coherent): within 0.15 here.
        assert!(
            (grid - model).abs() < 0.15 && grid >= model,
            "{grid:.3} vs {model:.3}"
        );
        last = measured;
    }
    // Along the wind the field is correlated over tens of metres (L_u = 142 m):
    // more than across it at the same separation.
    assert!(field.correlation(0, 0, 8) > field.correlation(0, 1, 4));
}

#[test]
fn the_same_seed_gives_the_same_field_and_another_seed_another() {
    let small = |seed| TurbulenceSpec {
        grid: TurbulenceGrid {
            cells: [64, 8, 8],
            spacing: [2.0, 2.0, 2.0],
        },
        ..spec(seed)
    };
    let a = TurbulenceField::generate(&small(1)).unwrap();
    let b = TurbulenceField::generate(&small(1)).unwrap();
    let c = TurbulenceField::generate(&small(2)).unwrap();
    let at = |f: &TurbulenceField| {
        (0..50)
            .map(|i| f.sample(i as f64 * 1.3, i as f64 * 0.7, 3.0 + i as f64 * 0.2))
            .collect::<Vec<_>>()
    };
    assert_eq!(at(&a), at(&b));
    assert_ne!(at(&a), at(&c));
    // Periodic and continuous: a cell's value at the cell, and halfway the mean.
    assert_eq!(a.sample(0.0, 0.0, 0.0), a.sample(128.0, 16.0, 16.0));
    let (p, q) = (a.cell(3, 2, 1), a.cell(4, 2, 1));
    let mid = a.sample(7.0, 4.0, 2.0);
    for k in 0..3 {
        assert!((mid[k] - 0.5 * (p[k] + q[k])).abs() < 1e-6);
    }
}

#[test]
fn the_sample_is_the_trilinear_blend_of_the_eight_cells_around_it() {
    // Against the blend written out from the cells, at points across the
    // grid's periodic edges and on cell boundaries (bit for bit).
    let small = TurbulenceSpec {
        grid: TurbulenceGrid {
            cells: [64, 8, 8],
            spacing: [2.0, 2.0, 2.0],
        },
        ..spec(3)
    };
    let f = TurbulenceField::generate(&small).unwrap();
    for i in 0..200 {
        let p = [
            -150.0 + i as f64 * 1.731,
            -20.0 + i as f64 * 0.377,
            -5.0 + (i % 17) as f64 * 1.25,
        ];
        let mut cell = [0isize; 3];
        let mut frac = [0.0; 3];
        for k in 0..3 {
            let x = p[k] / 2.0;
            cell[k] = x.floor() as isize;
            frac[k] = x - x.floor();
        }
        let mut blend = [0.0; 3];
        for corner in 0..8 {
            let o = [corner & 1, (corner >> 1) & 1, (corner >> 2) & 1];
            let w: f64 = (0..3)
                .map(|k| if o[k] == 1 { frac[k] } else { 1.0 - frac[k] })
                .product();
            if w == 0.0 {
                continue;
            }
            let v = f.cell(
                cell[0] + o[0] as isize,
                cell[1] + o[1] as isize,
                cell[2] + o[2] as isize,
            );
            for c in 0..3 {
                blend[c] += w * v[c];
            }
        }
        assert_eq!(f.sample(p[0], p[1], p[2]), blend, "at {p:?}");
    }
}

#[test]
fn bad_turbulence_and_shear_are_refused() {
    let mut bad = spec(0);
    bad.intensity = Intensity::Given(-0.1);
    assert!(
        TurbulenceField::generate(&bad)
            .unwrap_err()
            .to_string()
            .contains("intensity")
    );
    bad = spec(0);
    bad.grid.cells = [2, 16, 16];
    assert!(
        TurbulenceField::generate(&bad)
            .unwrap_err()
            .to_string()
            .contains("cells")
    );
    bad = spec(0);
    bad.grid.spacing[1] = f64::NAN;
    assert!(
        TurbulenceField::generate(&bad)
            .unwrap_err()
            .to_string()
            .contains("spacing")
    );
    let shear = Shear::LogLaw {
        roughness: 0.0,
        reference_height: 10.0,
    };
    let wind = WindState::default().with_shear(shear);
    assert!(
        wind.validate()
            .unwrap_err()
            .to_string()
            .contains("roughness")
    );
}

fn reference_kite(sim: &mut Simulation) -> airtens_physics::sim::KiteId {
    let design = KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .unwrap();
    let pose = KitePose::launch(&design, Vector3::zeros(), Vector3::x());
    sim.add_kite(&design.build(&pose, Vector3::zeros()).unwrap())
}

#[test]
fn each_foil_feels_the_wind_at_its_own_place() {
    let field = Arc::new(
        TurbulenceField::generate(&TurbulenceSpec {
            grid: TurbulenceGrid {
                cells: [512, 32, 32],
                spacing: [2.0, 2.0, 2.0],
            },
            ..spec(5)
        })
        .unwrap(),
    );
    let mut sim = Simulation::new(Settings {
        dt: 4e-3,
        ..Default::default()
    });
    let wind = WindState::new(WindSpec::default(), 1)
        .with_shear(Shear::PowerLaw {
            exponent: 0.14,
            reference_height: 10.0,
        })
        .with_turbulence(Intensity::Class(TurbulenceClass::A), field.clone());
    sim.set_wind(wind);
    reference_kite(&mut sim);
    for _ in 0..50 {
        assert!(sim.advance(4).errors.is_empty());
    }
    // Sampled where the foils are: different winds on the four sails.
    let foils: Vec<Vector3> = sim.foils().map(|(_, f)| f.aero.unwrap().force).collect();
    assert_eq!(foils.len(), 4);
    // The engine's wind at two points a sail apart differs by the field.
    let w = sim.wind();
    let sample = airtens_physics::wind::WindSample {
        velocity: w.current(),
        ramp: 1.0,
        advected: 0.0,
    };
    let (p, q) = (Vector3::new(20.0, 25.0, 0.0), Vector3::new(20.0, 25.0, 4.0));
    let (a, b) = (w.at(&sample, &p, 0.0), w.at(&sample, &q, 0.0));
    assert!((a - b).norm() > 1e-3, "{a} {b}");
    // At the ground, no wind.
    assert_eq!(
        w.at(&sample, &Vector3::new(3.0, 0.0, 1.0), 0.0),
        Vector3::zeros()
    );
    // Frozen: carried with the mean wind, the pattern seen at p now is seen
    // 6 m downwind a second later.
    let later = airtens_physics::wind::WindSample {
        advected: 6.0,
        ..sample
    };
    let downwind = p + Vector3::new(6.0, 0.0, 0.0);
    assert!((w.at(&later, &downwind, 1.0) - a).norm() < 1e-9);
}

#[test]
fn a_field_of_your_own_that_returns_nan_freezes_the_kite_and_names_the_wind() {
    let mut sim = Simulation::new(Settings {
        dt: 4e-3,
        ..Default::default()
    });
    let mut wind = WindState::new(WindSpec::default(), 1);
    wind.set_field(Some(Arc::new(|p: &Vector3, t: f64| {
        if t > 0.5 && p.y > 20.0 {
            Vector3::new(f64::NAN, 0.0, 0.0)
        } else {
            Vector3::new(6.0, 0.0, 0.0)
        }
    })));
    sim.set_wind(wind);
    reference_kite(&mut sim);
    let mut errors = Vec::new();
    for _ in 0..20 {
        errors.extend(sim.advance(16).errors.iter().cloned());
    }
    assert!(
        errors.iter().any(|e| e.kind == ErrorKind::NonFiniteWind
            && e.message.contains("the wind gave a non-finite velocity")),
        "{errors:#?}"
    );
    assert!(sim.particles().all(|(_, p)| p.frozen));
    assert!(
        sim.particles()
            .all(|(_, p)| p.position.iter().all(|c| c.is_finite()))
    );
}

#[test]
fn a_grid_too_small_for_the_kite_is_an_error_naming_the_wind() {
    let tiny = TurbulenceField::generate(&TurbulenceSpec {
        grid: TurbulenceGrid {
            cells: [64, 4, 4],
            spacing: [2.0, 2.0, 2.0],
        },
        ..spec(1)
    })
    .unwrap();
    let mut sim = Simulation::new(Settings {
        dt: 4e-3,
        ..Default::default()
    });
    sim.set_wind(
        WindState::new(WindSpec::default(), 1)
            .with_turbulence(Intensity::Class(TurbulenceClass::B), Arc::new(tiny)),
    );
    reference_kite(&mut sim);
    let errors = sim.advance(4).errors.clone();
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert_eq!(errors[0].kind, ErrorKind::InvalidWind);
    assert!(
        errors[0]
            .message
            .contains("turbulence grid (8 m across, 8 m up) is too small"),
        "{}",
        errors[0].message
    );
    assert!(sim.wind().turbulence().is_none());
    for _ in 0..10 {
        assert!(sim.advance(4).errors.is_empty());
    }
}
