//! Pumping cycles through the plugin, headless: a `PumpingPilot` on the
//! power kite puts a winch on its tether, reels out in figure-eights,
//! depowers, reels in and again, and the line delivers energy at the drum
//! over each cycle.

use airtens::prelude::*;
use bevy::prelude::*;

const MACHINE: WinchMachine = WinchMachine {
    radius: 0.1,
    inertia: 0.05,
    coulomb_friction: 0.5,
    viscous_friction: 0.05,
    max_torque: 500.0,
    max_speed: 100.0,
};

#[test]
fn the_pilot_pumps_the_power_kite_and_the_line_delivers_energy() {
    let design = KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/kites/power.kite.ron"
    ))
    .expect("power loads");
    let mut app = airtens_harness::headless_app(1.0 / 64.0, 1);
    app.insert_resource(Wind::steady(6.0).with_seed(1).with_ramp_up(1.0));
    let kite = app
        .world_mut()
        .spawn_kite_design(&design, DVec3::ZERO, DVec3::X)
        .expect("builds");
    for _ in 0..20 * 64 {
        app.update();
    }
    let plan = PumpingPlan::power_kite();
    app.world_mut()
        .entity_mut(kite)
        .insert(PumpingPilot::new(plan, MACHINE).unwrap());
    let tether = app.world().get::<Kite>(kite).unwrap().tether;
    let mut phases = vec![PumpingPhase::ReelOut];
    let (mut shortest, mut longest) = (f64::INFINITY, 0.0_f64);
    for _ in 0..300 * 64 {
        app.update();
        let pilot = app.world().get::<PumpingPilot>(kite).unwrap();
        if *phases.last().unwrap() != pilot.cycle.phase() {
            phases.push(pilot.cycle.phase());
        }
        let length = app.world().get::<Tether>(tether).unwrap().rest_length;
        (shortest, longest) = (shortest.min(length), longest.max(length));
        let sample = app.world().get::<KiteSample>(kite).unwrap();
        assert_eq!(sample.state, FlightState::Flying, "at {:.1} s", sample.time);
        // Depowered while it goes in, powered while it goes out.
        let depowered = matches!(
            pilot.cycle.phase(),
            PumpingPhase::ToReelIn | PumpingPhase::ReelIn
        );
        assert_eq!(sample.depower_input, if depowered { 1.0 } else { 0.0 });
    }
    use PumpingPhase::*;
    assert!(
        phases.starts_with(&[ReelOut, ToReelIn, ReelIn, ToReelOut, ReelOut]),
        "{phases:?}"
    );
    // Reeled between the plan's lengths (and a little past them while the
    // switch takes effect; powering up, the drum takes in the line the kite
    // leaves slack until it pulls `reel_in_force` again).
    assert!(
        shortest > plan.short - 25.0 && shortest < plan.short + 1.0,
        "{shortest}"
    );
    // Reel-out ends on a climbing leg of the eight, at most OVERRUN long.
    assert!(
        longest > plan.long
            && longest < plan.long * airtens::physics::control::pumping::OVERRUN + 5.0,
        "{longest}"
    );
    let pilot = app.world().get::<PumpingPilot>(kite).unwrap();
    for c in pilot.cycle.cycles() {
        println!(
            "cycle: {:.1} s, {:.0} J, mean {:.1} W; out {:.1} s at {:.2} m/s, in {:.1} s at {:.2} m/s; peak {:.0} N; duty {:.2}",
            c.duration,
            c.energy,
            c.mean_power(),
            c.reel_out_time,
            c.reel_out_speed(),
            c.reel_in_time,
            c.reel_in_speed(),
            c.peak_force,
            c.duty_cycle()
        );
    }
    let cycle = pilot.cycle.cycles()[0];
    assert!(cycle.energy > 5_000.0, "{cycle:?}");
    assert!(
        cycle.reel_out_speed() > 0.5 && cycle.reel_in_speed() > 0.5,
        "{cycle:?}"
    );
    assert!(cycle.peak_force > plan.reel_out_force, "{cycle:?}");
    // The winch's own energy, written back, is where the cycle's came from.
    let winch = app.world().get::<TetherWinch>(tether).unwrap().0;
    assert!(winch.energy > cycle.energy * 0.5, "{winch:?}");
    assert!(winch.friction_energy > 0.0);
}
