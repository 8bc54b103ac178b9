//! A mass hanging on a cable oscillates with the analytic period and, with
//! no damping, conserves energy.

mod common;

use airtens::prelude::*;
use bevy::math::DVec3;
use bevy::prelude::*;
use common::*;

#[test]
fn mass_on_a_spring_has_the_analytic_period_and_conserves_energy() {
    let (mass, stiffness, rest) = (1.0, 100.0, 1.0);
    let g = 9.81;
    let mut app = headless_app(64.0, 16);
    app.world_mut().resource_mut::<PhysicsSettings>().ground = false;
    let world = app.world_mut();
    let top = world
        .spawn(Particle {
            frozen: true,
            ..Particle::new(1.0, DVec3::new(0.0, 10.0, 0.0))
        })
        .id();
    // Equilibrium 1 + mg/c below the top; start 5 cm below it so the cable stays taut.
    let y_eq = 10.0 - rest - mass * g / stiffness;
    let bob = world
        .spawn(Particle::new(mass, DVec3::new(0.0, y_eq - 0.05, 0.0)))
        .id();
    world.spawn(Cable::new(
        Attachment::Particle(top),
        Attachment::Particle(bob),
        rest,
        stiffness,
        0.0,
    ));

    let energy = |p: &Particle| {
        let stretch = 10.0 - p.position.y - rest;
        0.5 * mass * p.velocity.length_squared()
            + 0.5 * stiffness * stretch * stretch
            + mass * g * p.position.y
    };
    let e0 = energy(&particle(&app, bob));
    let mut crossings = vec![];
    let mut last = particle(&app, bob).position.y - y_eq;
    let mut max_drift: f64 = 0.0;
    for _ in 0..64 * 8 {
        run(&mut app, 1);
        let p = particle(&app, bob);
        let t = app.world().resource::<SimulationClock>().time;
        let now = p.position.y - y_eq;
        if last < 0.0 && now >= 0.0 {
            // Linear interpolation of the upward zero crossing.
            let dt = 1.0 / 64.0;
            crossings.push(t - dt * now / (now - last));
        }
        last = now;
        max_drift = max_drift.max((energy(&p) - e0).abs() / e0.abs());
    }
    let periods = crossings.len() - 1;
    let measured = (crossings[periods] - crossings[0]) / periods as f64;
    let analytic = 2.0 * std::f64::consts::PI * (mass / stiffness).sqrt();
    assert!(periods >= 10, "{periods} periods");
    assert!(
        (measured - analytic).abs() / analytic < 0.01,
        "period {measured} vs {analytic}"
    );
    // Symplectic Euler keeps the energy error bounded (it oscillates, it does not grow).
    assert!(max_drift < 1e-3, "relative energy drift {max_drift}");
    assert!(
        particle(&app, top).position == DVec3::new(0.0, 10.0, 0.0),
        "a frozen particle stays put"
    );
}
