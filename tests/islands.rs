//! Kites far apart stepped in parallel (islands): the same trajectory, bit
//! for bit, as in the shared arrays; a kite going non-finite in an island
//! frozen and reported as in the shared arrays; kites close together not
//! split; a field whose middle falls inside a row split between rows.

mod common;

use airtens::prelude::*;
use bevy::prelude::*;
use common::many_kites_app;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `count` steered reference kites at N = 10 in a row 20 m apart, implicit,
/// at 4 ms steps, with or without islands.
fn kites_in_a_row(count: usize, parallel: bool) -> App {
    let mut app = many_kites_app(
        &common::reference_design(),
        10,
        count,
        Integrator::ImplicitRods,
        4e-3,
    );
    app.world_mut().resource_mut::<PhysicsSettings>().islands = parallel;
    app
}

/// Six steered kites 20 m apart, with or without islands.
fn six_kites(parallel: bool) -> App {
    kites_in_a_row(6, parallel)
}

fn islands(app: &App) -> usize {
    app.world().resource::<SimulationClock>().islands
}

/// This update's errors.
fn errors(app: &App) -> Vec<String> {
    let messages = app.world().resource::<Messages<SimulationError>>();
    messages
        .iter_current_update_messages()
        .map(|e| e.message.clone())
        .collect()
}

#[test]
fn kites_in_islands_fly_as_in_the_shared_arrays_bit_for_bit() {
    let mut parallel = six_kites(true);
    let mut shared = six_kites(false);
    let mut split_ticks = 0;
    for _ in 0..150 {
        parallel.update();
        shared.update();
        assert_eq!(islands(&shared), 0);
        if islands(&parallel) >= 2 {
            split_ticks += 1;
        }
    }
    let time = parallel.world().resource::<SimulationClock>().time;
    assert!(time > 2.0, "only {time} s simulated");
    assert!(
        split_ticks > 100,
        "only {split_ticks} of 150 ticks used islands"
    );
    assert_eq!(
        common::state_bits(&mut parallel),
        common::state_bits(&mut shared)
    );
    let tensions = |app: &mut App| {
        let world = app.world_mut();
        let mut q = world.query::<&Cable>();
        let mut t: Vec<u64> = q.iter(world).map(|c| c.tension.to_bits()).collect();
        t.sort_unstable();
        t
    };
    assert_eq!(tensions(&mut parallel), tensions(&mut shared));
}

#[test]
fn a_kite_going_non_finite_in_an_island_is_frozen_as_in_the_shared_arrays() {
    let mut parallel = six_kites(true);
    let mut shared = six_kites(false);
    for _ in 0..20 {
        parallel.update();
        shared.update();
    }
    // A huge push on the last kite's outermost particle overflows its state.
    for app in [&mut parallel, &mut shared] {
        let world = app.world_mut();
        let mut q = world.query::<&mut Particle>();
        let mut far = q
            .iter_mut(world)
            .max_by(|a, b| a.position.z.total_cmp(&b.position.z))
            .expect("particles");
        far.external_force = bevy::math::DVec3::new(1e300, 1e300, 0.0);
    }
    let (mut in_islands, mut in_shared) = (Vec::new(), Vec::new());
    for _ in 0..20 {
        parallel.update();
        shared.update();
        in_islands.extend(errors(&parallel));
        in_shared.extend(errors(&shared));
    }
    assert!(islands(&parallel) >= 2);
    assert_eq!(in_islands.len(), 1, "{in_islands:?} / shared {in_shared:?}");
    assert!(
        in_islands[0].contains("became non-finite"),
        "{in_islands:?}"
    );
    assert_eq!(in_islands, in_shared);
    assert_eq!(
        common::state_bits(&mut parallel),
        common::state_bits(&mut shared)
    );
}

/// Nine kites in three rows of three (rows 60 m apart along the wind,
/// kites 20 m apart across it), spawned row by row: half of them ends
/// inside the middle row.
fn three_rows(parallel: bool) -> App {
    let mut app = kites_in_a_row(1, parallel);
    let design = common::reference_design().with_nodes(10);
    for i in 1..9 {
        let anchor = DVec3::new(60.0 * (i / 3) as f64, 0.0, 20.0 * (i % 3) as f64);
        common::spawn_steering_right(&mut app, &design, anchor);
    }
    app
}

#[test]
fn a_field_whose_middle_falls_inside_a_row_is_split_between_rows() {
    let mut parallel = three_rows(true);
    let mut shared = three_rows(false);
    for _ in 0..20 {
        parallel.update();
        shared.update();
    }
    // The cut moves from the middle of the particles (inside the second
    // row, where the two halves' boxes overlap) to a boundary between rows.
    assert!(islands(&parallel) >= 2, "not split");
    assert_eq!(
        common::state_bits(&mut parallel),
        common::state_bits(&mut shared)
    );
}

#[test]
fn kites_close_together_are_not_split() {
    let mut app = six_kites(true);
    app.update();
    assert!(islands(&app) >= 2);
    // A seventh kite launched 1 m beside the first.
    app.world_mut()
        .spawn_kite_design(
            &common::reference_design().with_nodes(10),
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::X,
        )
        .expect("the design builds");
    app.update();
    app.update();
    assert_eq!(islands(&app), 0);
}

#[test]
fn a_users_force_law_acts_in_every_substep_and_keeps_the_islands() {
    let calls = Arc::new(AtomicUsize::new(0));
    let counted = calls.clone();
    let mut app = six_kites(true);
    // A ball far from the kites, slowed by linear drag applied through the
    // extension point (the plugin's one path: no schedule of its own).
    let ball = app
        .world_mut()
        .spawn(Particle::new(2.0, DVec3::new(0.0, 50.0, 300.0)).with_velocity(DVec3::X * 3.0))
        .id();
    let drag = 0.4;
    app.add_force_law(move |ctx: &mut ForceContext| {
        counted.fetch_add(1, Ordering::SeqCst);
        for i in 0..ctx.len() {
            if Entity::try_from_bits(ctx.user_data(i)) == Some(ball) {
                let f = -drag * ctx.velocity(i);
                ctx.add_force(i, f);
            }
        }
    });
    app.world_mut()
        .resource_mut::<PhysicsSettings>()
        .set_gravity(DVec3::ZERO);
    let mut island_runs = 0;
    let ticks = 20;
    for _ in 0..ticks {
        app.update();
        island_runs += islands(&app);
    }
    assert!(island_runs >= 2 * ticks, "islands used: {island_runs}");
    let dt = app.world().resource::<SimulationClock>().dt;
    let expected = 3.0 * (1.0 - drag * dt / 2.0f64).powi(16 * ticks as i32);
    let v = common::particle(&app, ball).velocity.x;
    assert!(
        (v - expected).abs() < 1e-12,
        "{v} vs {expected} (per substep)"
    );
    assert_eq!(calls.load(Ordering::SeqCst), island_runs * 16);
}
