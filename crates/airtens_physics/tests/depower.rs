//! The depower actuator: its input drives its cables' motors to
//! `rest + gain * d * stroke` at the motor's speed, the power kite's sails
//! then meet the wind at a smaller angle and pull less, and a design whose
//! depower cannot work is refused by name.

use airtens_physics::Vector3;
use airtens_physics::analysis::TrimOptions;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{CableId, KiteId, Settings, Simulation};
use airtens_physics::wind::{WindSpec, WindState};

const POWER: &str = include_str!("../../../assets/kites/power.kite.ron");

fn power() -> KiteDesign {
    KiteDesign::from_ron(POWER, "power.kite.ron").unwrap()
}

/// The power kite launched in a steady 6 m/s wind, at 64 Hz, and its
/// rear bridle leg (the depower's cable).
fn launched() -> (Simulation, KiteId, CableId) {
    let design = power();
    let anchor = Vector3::zeros();
    let pose = KitePose::launch(&design, anchor, Vector3::x());
    let mut sim = Simulation::new(Settings {
        dt: 1.0 / 64.0,
        ..Settings::default()
    });
    sim.set_wind(WindState::new(WindSpec::default(), 1));
    let id = sim.add_kite(&design.build(&pose, anchor).unwrap());
    let parts = sim.kite(id).unwrap().parts();
    let k = parts
        .cable_names
        .iter()
        .position(|n| n == "bridle-rear")
        .unwrap();
    let cable = parts.cables[k];
    (sim, id, cable)
}

#[test]
fn the_input_lets_the_cable_out_at_the_motors_speed_and_no_further() {
    let (mut sim, id, cable) = launched();
    let parts = sim.kite(id).unwrap().parts().clone();
    assert_eq!(parts.depower.len(), 1);
    assert_eq!(parts.depower[0].cable, cable);
    assert!((parts.depower_stroke - 0.9).abs() < 1e-12);
    let rest = parts.depower[0].rest_length;
    sim.advance(64);
    assert!((sim.cable(cable).unwrap().spring.rest_length - rest).abs() < 1e-12);
    // Half depower: 0.45 m out at 0.3 m/s, so 1.5 s on the way.
    sim.kite_mut(id).unwrap().depower = 0.5;
    sim.advance(64);
    let after_1s = sim.cable(cable).unwrap().spring.rest_length - rest;
    assert!((after_1s - 0.3).abs() < 0.3 / 64.0 + 1e-9, "{after_1s}");
    sim.advance(64);
    let c = sim.cable(cable).unwrap();
    assert!((c.spring.rest_length - (rest + 0.45)).abs() < 1e-9);
    // Clamped to [0, 1]; a non-finite input is 0.
    for (given, in_force) in [(3.0, 1.0), (-2.0, 0.0), (f64::NAN, 0.0)] {
        sim.kite_mut(id).unwrap().depower = given;
        sim.advance(6 * 64);
        let out = sim.cable(cable).unwrap().spring.rest_length - rest;
        assert!((out - 0.9 * in_force).abs() < 1e-9, "{given}: {out}");
        let s = sim.kite(id).unwrap().sample().unwrap();
        assert_eq!(s.depower_input, in_force);
    }
}

/// Trimmed at depower 0 and 1 in 6 m/s: the sails meet the wind at a
/// smaller angle and lift less, and both trims are stable.
#[test]
fn depowered_the_sails_fly_flatter_and_pull_less() {
    let mut trims = Vec::new();
    for depower in [0.0, 1.0] {
        let (mut sim, id, _) = launched();
        sim.kite_mut(id).unwrap().depower = depower;
        let s = sim.kite_stability(id, &TrimOptions::default()).unwrap();
        assert!(s.is_stable(), "depower {depower}: {:?}", s.least_damped());
        let aero = sim.kite_aero_in_mean_wind(id).unwrap();
        trims.push((aero.mean_angle_of_attack(), aero.lift, s.tether_tension));
    }
    let ((a0, l0, t0), (a1, l1, t1)) = (trims[0], trims[1]);
    assert!(a1 < a0 - 1.0, "{trims:?}");
    assert!(l1 < 0.7 * l0 && t1 < 0.5 * t0, "{trims:?}");
}

#[test]
fn a_depower_that_cannot_work_is_refused_by_name() {
    let with = |from: &str, to: &str| {
        assert_eq!(POWER.matches(from).count(), 1, "{from}");
        KiteDesign::from_ron(&POWER.replace(from, to), "bad.kite.ron")
    };
    let depower = r#"cables: [("bridle-rear", 1.0)],"#;
    for (to, says) in [
        (
            r#"cables: [("bridle-back", 1.0)],"#,
            "drives a cable 'bridle-back' that the design does not have",
        ),
        (
            r#"cables: [("tail-right", 1.0)],"#,
            "cable 'tail-right' is driven by the steering already",
        ),
        (
            r#"cables: [("bridle-rear", NaN)],"#,
            "gain of 'bridle-rear'",
        ),
    ] {
        let e = with(depower, to).expect_err(to).to_string();
        assert!(e.contains("depower") && e.contains(says), "{to}: {e}");
    }
    let e = with("stroke: 0.9,", "stroke: -0.9,")
        .unwrap_err()
        .to_string();
    assert!(e.contains("depower") && e.contains("stroke"), "{e}");
    // A stroke longer than the leg is refused too (the file is built to
    // check it).
    let e = with("stroke: 0.9,", "stroke: 9.0,")
        .unwrap_err()
        .to_string();
    assert!(e.contains("depower") && e.contains("to nothing"), "{e}");
}
