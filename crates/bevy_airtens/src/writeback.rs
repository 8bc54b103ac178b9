//! `AirtensSystems::Writeback`: the engine's state and outputs back into the
//! components (positions into `Transform`), and the tick's errors, contacts,
//! kite samples and crashes out as messages.

use crate::cable::{Cable, CableActuator, CableHandle};
use crate::convert::to_bevy;
use crate::engine::{PhysicsEngine, WrittenBack};
use crate::foil::{Foil, FoilHandle, FoilState};
use crate::messages::{GroundContact, RodContact, SimulationError, StructureFrozen};
use crate::particle::{Held, Particle, ParticleHandle, StateFollowsEngine};
use crate::placement::{FollowsEngine, FrameCache, Parents, Placed};
use crate::rod::Rod;
use crate::telemetry::{KiteCrashed, KiteFlight, KiteSample, KiteTelemetry};
use crate::tether::{AnchorPull, GroundAnchor, Tether};
use crate::winch::TetherWinch;
use crate::wind::Wind;
use airtens_physics::sim::{ElementId, ErrorKind, Simulation};
use bevy::math::DVec3;
use bevy::prelude::*;

/// The particles whose `Transform`s follow the engine.
type PlacedParticles<'w, 's> = Query<
    'w,
    's,
    (
        &'static ParticleHandle,
        &'static mut Transform,
        Option<&'static ChildOf>,
    ),
    (With<Particle>, FollowsEngine),
>;

/// The particles whose `Particle` state follows the engine.
type StatedParticles<'w, 's> =
    Query<'w, 's, (&'static mut ParticleHandle, &'static mut Particle), StateFollowsEngine>;

/// Copies state and outputs back into the components.
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_back(
    engine: Res<PhysicsEngine>,
    mut written: ResMut<WrittenBack>,
    ticks: bevy::ecs::system::SystemChangeTick,
    mut particles: ParamSet<(StatedParticles, PlacedParticles)>,
    mut cables: Query<(&CableHandle, &mut Cable, Option<&mut CableActuator>)>,
    mut foils: Query<(&FoilHandle, &mut Foil)>,
    mut tethers: Query<(&mut Tether, Option<&mut TetherWinch>)>,
    mut anchors: Query<
        (
            &GroundAnchor,
            &mut AnchorPull,
            &mut Transform,
            Option<&ChildOf>,
        ),
        Without<Particle>,
    >,
    parents: Parents<(Without<Particle>, Without<GroundAnchor>)>,
    mut wind: ResMut<Wind>,
) {
    let mut frames = FrameCache::default();
    written.0 = ticks.this_run();
    let (sim, maps) = (&engine.sim, &engine.maps);
    for (mut handle, mut p) in &mut particles.p0() {
        let handle = handle.bypass_change_detection();
        let Some(r) = handle.0.and_then(|id| sim.particle(id)) else {
            continue;
        };
        p.position = to_bevy(&r.position);
        p.velocity = to_bevy(&r.velocity);
        p.force = to_bevy(&r.force);
        p.frozen = r.frozen;
        handle.1 = Held::of(&p);
    }
    for (handle, mut transform, parent) in &mut particles.p1() {
        let Some(r) = handle.0.and_then(|id| sim.particle(id)) else {
            continue;
        };
        let t = to_bevy(&r.position).as_vec3();
        if t.is_finite() {
            frames.place(&parents, parent, t, None, &mut transform);
        }
    }
    for (handle, mut cable, actuator) in &mut cables {
        let Some(r) = handle.0.and_then(|id| sim.cable(id)) else {
            continue;
        };
        cable.rest_length = r.spring.rest_length;
        cable.tension = r.tension;
        cable.length = r.length;
        if let (Some(mut a), Some(m)) = (actuator, &r.motor)
            && a.target_length != m.target_length
        {
            a.target_length = m.target_length;
        }
    }
    for (handle, mut foil) in &mut foils {
        let Some(r) = handle.0.and_then(|id| sim.foil(id)) else {
            continue;
        };
        foil.state = match &r.aero {
            Some(a) => FoilState {
                force: to_bevy(&a.force),
                lift: to_bevy(&a.lift),
                drag: to_bevy(&a.drag),
                centre_of_pressure: to_bevy(&a.centre_of_pressure),
                normal: to_bevy(&a.frame.normal),
                alpha: a.alpha,
                area: a.area,
                aspect: a.aspect,
                wind: to_bevy(&r.wind),
            },
            None => FoilState {
                wind: to_bevy(&r.wind),
                ..FoilState::default()
            },
        };
    }
    for (_, mut pull, _, _) in &mut anchors {
        *pull = AnchorPull::default();
    }
    for &(e, id, anchor) in &maps.tethers {
        let (Ok((mut tether, winch)), Some(r)) = (tethers.get_mut(e), sim.tether(id)) else {
            continue;
        };
        if let (Some(mut w), Some(running)) = (winch, r.winch) {
            w.0 = running;
        }
        tether.rest_length = r.spring.rest_length;
        tether.tension = r.tension;
        tether.length = r.length;
        if let Ok((_, mut pull, _, _)) = anchors.get_mut(anchor) {
            pull.force += to_bevy(&r.pull);
            pull.tension += r.tension;
        }
    }
    for (anchor, _, mut transform, parent) in &mut anchors {
        let t = anchor.position.as_vec3();
        if t.is_finite() {
            frames.place(&parents, parent, t, None, &mut transform);
        }
    }
    wind.current = to_bevy(&sim.wind().current());
}

/// Places each rod at its nodes' centroid, its local Y axis from its first
/// node to its last, and each foil at its centre of pressure, its local Y
/// axis along its normal (once it has felt the wind): in the world, under
/// any parent. Only the parts that follow the engine ([`FollowsEngine`]).
pub(crate) fn place_parts(
    engine: Res<PhysicsEngine>,
    mut rods: Placed<(With<Rod>, Without<Foil>, FollowsEngine)>,
    mut foils: Placed<(With<Foil>, Without<Rod>, FollowsEngine)>,
    parents: Parents<(Without<Rod>, Without<Foil>)>,
) {
    let (sim, maps) = (&engine.sim, &engine.maps);
    let mut frames = FrameCache::default();
    for &(e, id) in &maps.rods {
        let (Ok((mut transform, parent)), Some(rod)) = (rods.get_mut(e), sim.rod(id)) else {
            continue;
        };
        let nodes = rod.nodes();
        let at = |k: usize| sim.particle(nodes[k]).map(|p| to_bevy(&p.position));
        let (Some(first), Some(last)) = (at(0), nodes.len().checked_sub(1).and_then(at)) else {
            continue;
        };
        let mut centre = DVec3::ZERO;
        for k in 0..nodes.len() {
            centre += at(k).unwrap_or(DVec3::NAN);
        }
        let centre = centre / nodes.len() as f64;
        let along = (last - first).normalize_or_zero();
        if !centre.is_finite() {
            continue;
        }
        let turn = Quat::from_rotation_arc(Vec3::Y, along.as_vec3().normalize_or(Vec3::Y));
        frames.place(
            &parents,
            parent,
            centre.as_vec3(),
            Some(turn),
            &mut transform,
        );
    }
    for &(e, id) in &maps.foils {
        let (Ok((mut transform, parent)), Some(foil)) = (foils.get_mut(e), sim.foil(id)) else {
            continue;
        };
        // Where its force acts, once it has felt the wind.
        let Some(aero) = &foil.aero else { continue };
        let centre = to_bevy(&aero.centre_of_pressure);
        if !centre.is_finite() {
            continue;
        }
        let normal = to_bevy(&aero.frame.normal).as_vec3();
        let turn = Some(Quat::from_rotation_arc(
            Vec3::Y,
            normal.normalize_or(Vec3::Y),
        ));
        frames.place(&parents, parent, centre.as_vec3(), turn, &mut transform);
    }
}

/// The entity an engine element belongs to (its user data).
fn entity_of(sim: &Simulation, element: ElementId) -> Entity {
    let bits = match element {
        ElementId::Particle(id) => sim.particle(id).map(|e| e.user_data),
        ElementId::Rod(id) => sim.rod(id).map(|e| e.user_data),
        ElementId::Cable(id) => sim.cable(id).map(|e| e.user_data),
        ElementId::Foil(id) => sim.foil(id).map(|e| e.user_data),
        ElementId::Tether(id) => sim.tether(id).map(|e| e.user_data),
        ElementId::Kite(id) => sim.kite(id).map(|e| e.user_data),
        ElementId::Obstacle(id) => sim.obstacle(id).map(|e| e.user_data),
        ElementId::World => None,
    };
    bits.and_then(Entity::try_from_bits)
        .unwrap_or(Entity::PLACEHOLDER)
}

/// Messages, telemetry and the kites' flight states.
#[allow(clippy::too_many_arguments)]
pub(crate) fn publish(
    mut engine: ResMut<PhysicsEngine>,
    mut errors: MessageWriter<SimulationError>,
    mut ground: MessageWriter<GroundContact>,
    mut rods: MessageWriter<RodContact>,
    mut obstacles: MessageWriter<crate::obstacle::ObstacleContact>,
    mut samples: MessageWriter<KiteSample>,
    mut crashes: MessageWriter<KiteCrashed>,
    mut frozen: MessageWriter<StructureFrozen>,
    mut telemetry: ResMut<KiteTelemetry>,
    mut kites: Query<(&mut KiteSample, &mut KiteFlight)>,
    parents: Query<&ChildOf>,
) {
    let pending = std::mem::take(&mut engine.pending_errors);
    // The engine dropped the turbulence (its grid is too small for a kite):
    // do not hand it back until the spec changes.
    if engine.sim.wind().turbulence().is_none()
        && let Some((spec, _)) = engine.turbulence.take()
    {
        engine.failed_turbulence = Some(spec);
    }
    let sim = &engine.sim;
    let events = sim.events();
    let from_engine = events.errors.iter().map(|e| SimulationError {
        kind: e.kind,
        entity: entity_of(sim, e.element),
        time: e.time,
        message: e.message.clone(),
    });
    for error in pending.into_iter().chain(from_engine) {
        error!("{}", error.message);
        if matches!(
            error.kind,
            ErrorKind::BecameNonFinite | ErrorKind::GivenNonFinite
        ) {
            frozen.write(StructureFrozen {
                structure: parents
                    .get(error.entity)
                    .map_or(error.entity, ChildOf::parent),
                particle: error.entity,
                kind: error.kind,
                time: error.time,
                message: error.message.clone(),
            });
        }
        errors.write(error);
    }
    ground.write_batch(events.ground_contacts.iter().map(|c| GroundContact {
        entity: entity_of(sim, ElementId::Particle(c.particle)),
        depth: c.depth,
        speed_change: c.speed_change,
    }));
    rods.write_batch(events.rod_contacts.iter().map(|c| RodContact {
        node: entity_of(sim, ElementId::Particle(c.node)),
        rod: entity_of(sim, ElementId::Rod(c.rod)),
        depth: c.depth,
    }));
    obstacles.write_batch(events.obstacle_contacts.iter().map(|c| {
        crate::obstacle::ObstacleContact {
            particle: entity_of(sim, ElementId::Particle(c.particle)),
            obstacle: entity_of(sim, ElementId::Obstacle(c.obstacle)),
            point: to_bevy(&c.point),
            normal: to_bevy(&c.normal),
            impulse: c.impulse,
            peak_force: c.peak_force,
        }
    }));
    // (The samples already held are overwritten in place: their lists keep
    // their allocations.)
    let mut kept = 0;
    for &(e, id) in &engine.maps.kites {
        let Some(kite) = sim.kite(id) else { continue };
        let Some(s) = kite.sample() else { continue };
        if let Ok((mut on_kite, mut state)) = kites.get_mut(e) {
            on_kite.kite = e;
            on_kite.engine.clone_from(s);
            let now = kite.state;
            if **state != now {
                **state = now;
            }
        }
        samples.write(KiteSample::from_engine(e, s));
        match telemetry.samples.get_mut(kept) {
            Some(held) => {
                held.kite = e;
                held.engine.clone_from(s);
            }
            None => telemetry.samples.push(KiteSample::from_engine(e, s)),
        }
        kept += 1;
    }
    telemetry.samples.truncate(kept);
    crashes.write_batch(events.crashes.iter().map(|c| KiteCrashed {
        kite: entity_of(sim, ElementId::Kite(c.kite)),
        time: c.time,
        position: to_bevy(&c.position),
        flipped: c.flipped,
    }));
    for w in &events.warnings {
        warn!("{w}");
    }
}
