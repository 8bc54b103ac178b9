//! A kite on a winch: the tether pays out as the drum turns under the line's
//! tension against the motor's torque, and the winch measures the force,
//! the reel speed, the power and the energy.

use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{ErrorKind, KiteId, Settings, Simulation, TetherId};
use airtens_physics::structure::winch::{Winch, WinchMachine};

const MACHINE: WinchMachine = WinchMachine {
    radius: 0.1,
    inertia: 0.02,
    coulomb_friction: 0.2,
    viscous_friction: 0.01,
    max_torque: 100.0,
    max_speed: 40.0,
};

/// The reference design.
fn reference() -> KiteDesign {
    KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .unwrap()
}

/// `design` after 5 s of flight at 64 Hz, and its tether.
fn flown(design: &KiteDesign) -> (Simulation, KiteId, TetherId) {
    let anchor = Vector3::zeros();
    let pose = KitePose::launch(design, anchor, Vector3::x());
    let mut sim = Simulation::new(Settings {
        dt: 1.0 / 64.0,
        ..Settings::default()
    });
    let id = sim.add_kite(&design.build(&pose, anchor).unwrap());
    sim.advance(5 * 64);
    let tether = sim.kite(id).unwrap().parts().tether;
    (sim, id, tether)
}

/// The reference kite after 5 s of flight at 64 Hz, and its tether.
fn flying() -> (Simulation, KiteId, TetherId) {
    flown(&reference())
}

/// The reference kite on a line of ten segments whose points carry its
/// mass and drag (the lab's `line` study's line: 2.5 g/m, 2 mm) after 5 s
/// of flight at 64 Hz, and its tether.
fn flying_on_a_chain() -> (Simulation, TetherId) {
    let mut design = reference();
    design.tether.segments = 10;
    design.tether.line_density = 2.5e-3;
    design.tether.diameter = 2e-3;
    design.tether.drag_coefficient = 1.0;
    let (sim, _, tether) = flown(&design);
    assert_eq!(sim.tether(tether).unwrap().segments(), 10);
    (sim, tether)
}

fn on_winch(sim: &mut Simulation, tether: TetherId, torque: f64) {
    let t = sim.tether_mut(tether).unwrap();
    t.reel.max_length = 60.0;
    t.reel.min_length = 5.0;
    t.winch = Some(Winch {
        torque,
        ..Winch::new(MACHINE)
    });
}

#[test]
fn a_light_holding_torque_pays_the_line_out_and_generates() {
    let (mut sim, _, tether) = flying();
    let before = sim.tether(tether).unwrap().spring.rest_length;
    let tension = sim.tether(tether).unwrap().tension;
    // Holding back half the line's torque.
    on_winch(&mut sim, tether, 0.5 * tension * MACHINE.radius);
    sim.advance(2 * 64);
    let t = sim.tether(tether).unwrap();
    let w = t.winch.unwrap();
    let paid = t.spring.rest_length - before;
    assert!(paid > 0.5, "paid out {paid} m");
    assert!(w.reel_speed() > 0.0 && w.force > 0.0);
    // The line's work is the force times what it paid out, near enough
    // (the force varies as the kite gives way).
    assert!(w.energy > 0.0 && w.motor_energy > 0.0, "{w:?}");
    let mean_force = w.energy / paid;
    assert!(
        (0.3 * tension..1.5 * tension).contains(&mean_force),
        "{mean_force} N against {tension} N"
    );
    // What the drum gained is what the line gave less the motor and friction.
    let balance = w.energy - w.motor_energy - w.friction_energy - w.kinetic_energy();
    assert!(balance.abs() < 1e-6 * w.energy, "{balance}");
}

#[test]
fn a_torque_above_the_line_s_reels_it_in_against_the_kite() {
    let (mut sim, _, tether) = flying();
    let before = sim.tether(tether).unwrap().spring.rest_length;
    let tension = sim.tether(tether).unwrap().tension;
    on_winch(&mut sim, tether, 2.0 * tension * MACHINE.radius);
    sim.advance(64);
    let t = sim.tether(tether).unwrap();
    let w = t.winch.unwrap();
    assert!(
        t.spring.rest_length < before - 0.2,
        "{} from {before}",
        t.spring.rest_length
    );
    assert!(w.energy < 0.0, "the motor did the work: {w:?}");
}

#[test]
fn at_its_longest_the_line_stops_the_drum() {
    let (mut sim, _, tether) = flying();
    on_winch(&mut sim, tether, 0.0);
    sim.tether_mut(tether).unwrap().reel.max_length = 31.0;
    sim.advance(4 * 64);
    let t = sim.tether(tether).unwrap();
    assert_eq!(t.spring.rest_length, 31.0);
    assert!(t.winch.unwrap().speed.abs() < 1e-9, "{:?}", t.winch);
}

#[test]
fn a_winch_with_a_bad_machine_is_taken_off_naming_the_field_and_the_line_holds() {
    let (mut sim, _, tether) = flying();
    on_winch(&mut sim, tether, 0.0);
    sim.tether_mut(tether)
        .unwrap()
        .winch
        .as_mut()
        .unwrap()
        .machine
        .radius = 0.0;
    let before = sim.tether(tether).unwrap().spring.rest_length;
    let errors = sim.advance(1).errors.clone();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].kind, ErrorKind::InvalidTether);
    assert!(
        errors[0].message.contains("radius"),
        "{}",
        errors[0].message
    );
    sim.advance(64);
    assert!(sim.advance(1).errors.is_empty(), "said once");
    let t = sim.tether(tether).unwrap();
    assert!(t.winch.is_none());
    assert_eq!(t.spring.rest_length, before);
}

/// A kite that goes non-finite is frozen, and its winch stops with it: the
/// line neither pays out nor reels in, whatever the frozen state's tension.
#[test]
fn the_winch_of_a_frozen_kite_stops_and_the_line_holds() {
    let (mut sim, id, tether) = flying();
    let tension = sim.tether(tether).unwrap().tension;
    // Holding back a tenth of the line's torque: it would pay out fast.
    on_winch(&mut sim, tether, 0.1 * tension * MACHINE.radius);
    sim.advance(16);
    let p = sim.kite(id).unwrap().parts().particles[0];
    sim.particle_mut(p).unwrap().velocity.x = f64::NAN;
    sim.advance(1);
    let held = sim.tether(tether).unwrap().spring.rest_length;
    sim.advance(2 * 64);
    let t = sim.tether(tether).unwrap();
    assert_eq!(t.spring.rest_length, held);
    assert_eq!(t.winch.unwrap().speed, 0.0);
    assert!(sim.particle(p).unwrap().frozen);
}

#[test]
fn a_segmented_line_follows_its_drum_out_and_in() {
    /// The length along the chain's points less the paid-out length, and
    /// the stretch the tension at its end makes on the whole line's spring.
    fn stretch(sim: &Simulation, tether: TetherId) -> (f64, f64) {
        let t = sim.tether(tether).unwrap();
        (
            t.length - t.spring.rest_length,
            t.tension / t.spring.stiffness,
        )
    }
    let (mut sim, tether) = flying_on_a_chain();
    let follows = |sim: &Simulation, when: &str| {
        let (along, elastic) = stretch(sim, tether);
        assert!(
            (along - elastic).abs() < 0.01 + 0.2 * elastic,
            "{when}: the chain is {along} m longer than paid out, its tension stretches it {elastic} m"
        );
    };
    let rest = sim.tether(tether).unwrap().spring.rest_length;
    let tension = sim.tether(tether).unwrap().tension;
    assert!(tension > 10.0, "{tension} N");
    follows(&sim, "flying");
    // Holding back half the line's torque pays it out: every segment's
    // share grows with it, and the chain's length follows the drum.
    on_winch(&mut sim, tether, 0.5 * tension * MACHINE.radius);
    sim.advance(2 * 64);
    let t = sim.tether(tether).unwrap();
    let w = t.winch.unwrap();
    assert!(
        t.spring.rest_length - rest > 0.5,
        "paid out {} m",
        t.spring.rest_length - rest
    );
    follows(&sim, "paid out");
    // The drum turns under the tension at the anchor's segment.
    assert!(w.force > 0.0 && w.energy > 0.0, "{w:?}");
    let balance = w.energy - w.motor_energy - w.friction_energy - w.kinetic_energy();
    assert!(balance.abs() < 1e-6 * w.energy, "{balance}");
    // A torque above the line's reels it back in, and the chain shortens
    // with it.
    let (out, pull) = (t.spring.rest_length, t.tension);
    on_winch(&mut sim, tether, 2.0 * pull * MACHINE.radius);
    sim.advance(64);
    let t = sim.tether(tether).unwrap();
    assert!(
        out - t.spring.rest_length > 0.2,
        "reeled in {} m",
        out - t.spring.rest_length
    );
    follows(&sim, "reeled in");
    assert!(t.winch.unwrap().energy < 0.0, "the motor did the work");
}
