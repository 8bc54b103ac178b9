//! `PhysicsSet::Prepare`: (re)build the array layout when elements were
//! added or removed, then copy this tick's component state into the arrays.

use crate::attachment::Attachment;
use crate::buffers::{CableRuntime, FoilRuntime, RodRuntime, SimulationBuffers, TetherRuntime};
use crate::cable::{Cable, CableActuator};
use crate::clock::SimulationClock;
use crate::contacts::GroundContacts;
use crate::convert::to_na;
use crate::diagnostics::SimulationError;
use crate::foil::Foil;
use crate::particle::Particle;
use crate::registry::Registry;
use crate::rod::Rod;
use crate::settings::PhysicsSettings;
use crate::tether::{GroundAnchor, Tether};
use crate::validate::freeze_non_finite;
use airtens_physics::Vec3;
use airtens_physics::attachment::AttachPoint;
use airtens_physics::integrator::StabilityBound;
use airtens_physics::motor::MotorLimits;
use airtens_physics::spring::SpringParams;
use bevy::platform::collections::HashMap;
use bevy::prelude::*;

/// A readable label for an entity: its `Name`, or its id.
pub(crate) fn label(world: &World, entity: Entity) -> String {
    match world.get::<Name>(entity) {
        Some(name) => format!("'{}' ({entity})", name.as_str()),
        None => format!("{entity}"),
    }
}

/// Rebuilds the layout if the registry says anything changed.
pub(crate) fn rebuild_layout(world: &mut World) {
    if !world.resource::<Registry>().dirty {
        return;
    }
    world.resource_mut::<Registry>().dirty = false;
    let time = world.resource::<SimulationClock>().time;
    let mut errors: Vec<(Entity, String)> = Vec::new();
    let registry = world.resource::<Registry>();
    let (rod_list, particle_list) = (registry.rods.clone(), registry.particles.clone());
    let (cable_list, foil_list, tether_list) = (
        registry.cables.clone(),
        registry.foils.clone(),
        registry.tethers.clone(),
    );

    // Rod nodes first, each rod contiguous, then the free particles.
    let mut entities: Vec<Entity> = Vec::with_capacity(particle_list.len());
    let mut index: HashMap<Entity, usize> = HashMap::default();
    let mut rods = Vec::new();
    let mut rod_index: HashMap<Entity, (usize, usize)> = HashMap::default();
    for &rod_entity in &rod_list {
        let rod = world
            .get::<Rod>(rod_entity)
            .expect("registered rod has a Rod");
        let problem = if rod.nodes.len() < 3 {
            Some(format!("has {} nodes, needs at least 3", rod.nodes.len()))
        } else if rod.nodes.len() != rod.spec.nodes {
            Some(format!(
                "lists {} nodes but its spec says N = {}",
                rod.nodes.len(),
                rod.spec.nodes
            ))
        } else if let Some(&bad) = rod
            .nodes
            .iter()
            .find(|&&e| world.get::<Particle>(e).is_none())
        {
            Some(format!("node {} has no Particle", label(world, bad)))
        } else if let Some(&taken) = rod.nodes.iter().find(|e| index.contains_key(*e)) {
            Some(format!(
                "node {} already belongs to another rod",
                label(world, taken)
            ))
        } else {
            rod.spec
                .validate(&label(world, rod_entity))
                .err()
                .map(|e| e.to_string())
        };
        if let Some(problem) = problem {
            errors.push((
                rod_entity,
                format!(
                    "rod {} {problem}; it is not simulated",
                    label(world, rod_entity)
                ),
            ));
            continue;
        }
        let first = entities.len();
        for &node in &rod.nodes {
            index.insert(node, entities.len());
            entities.push(node);
        }
        rod_index.insert(rod_entity, (rods.len(), first));
        rods.push(RodRuntime {
            entity: rod_entity,
            first,
            count: rod.nodes.len(),
            constants: rod.spec.constants(),
            solver: airtens_physics::implicit::RodSolver::new(rod.nodes.len()),
        });
    }
    for &p in &particle_list {
        if !index.contains_key(&p) {
            index.insert(p, entities.len());
            entities.push(p);
        }
    }

    let resolve = |world: &World,
                   owner: Entity,
                   what: &str,
                   att: &Attachment|
     -> Result<AttachPoint, String> {
        match *att {
            Attachment::Particle(e) => {
                index.get(&e).map(|&i| AttachPoint::on(i)).ok_or_else(|| {
                    format!(
                        "{what} of {} names {}, which is not a particle",
                        label(world, owner),
                        label(world, e)
                    )
                })
            }
            Attachment::OnRod { rod, fraction } => {
                let Some(&(r, first)) = rod_index.get(&rod) else {
                    return Err(format!(
                        "{what} of {} names {}, which is not a simulated rod",
                        label(world, owner),
                        label(world, rod)
                    ));
                };
                if !(0.0..=1.0).contains(&fraction) {
                    return Err(format!(
                        "{what} of {}: rod fraction {fraction} is outside [0, 1]",
                        label(world, owner)
                    ));
                }
                let spec = &world.get::<Rod>(rods[r].entity).expect("rod").spec;
                let (i, j, w) = spec.point_at(fraction);
                Ok(AttachPoint {
                    i: first + i,
                    j: first + j,
                    w,
                })
            }
        }
    };

    let mut cables = Vec::new();
    for &e in &cable_list {
        let c = world.get::<Cable>(e).expect("registered cable");
        match (
            resolve(world, e, "end a", &c.a),
            resolve(world, e, "end b", &c.b),
        ) {
            (Ok(a), Ok(b)) if a == b => errors.push((
                e,
                format!("cable {} has both ends on the same point", label(world, e)),
            )),
            (Ok(a), Ok(b)) => cables.push(CableRuntime {
                entity: e,
                ends: [a, b],
                params: SpringParams {
                    rest_length: c.rest_length,
                    stiffness: c.stiffness,
                    damping: c.damping,
                },
                motor: None,
                tension: 0.0,
                length: 0.0,
            }),
            (Err(m), _) | (_, Err(m)) => {
                errors.push((e, format!("cable {m}; it is not simulated")))
            }
        }
    }
    let mut foils = Vec::new();
    for &e in &foil_list {
        let f = world.get::<Foil>(e).expect("registered foil");
        let corners: Result<Vec<AttachPoint>, String> = f
            .corners
            .iter()
            .enumerate()
            .map(|(k, c)| resolve(world, e, &format!("corner {}", k + 1), c))
            .collect();
        match corners {
            Ok(c) if c[0] == c[1] || c[1] == c[2] || c[0] == c[2] => errors.push((
                e,
                format!(
                    "foil {} names the same corner twice; it is not simulated",
                    label(world, e)
                ),
            )),
            Ok(c) => foils.push(FoilRuntime {
                entity: e,
                corners: [c[0], c[1], c[2]],
                split_masses: f.split_masses,
                aero: None,
            }),
            Err(m) => errors.push((e, format!("foil {m}; it is not simulated"))),
        }
    }
    let mut tethers = Vec::new();
    for &e in &tether_list {
        let t = world.get::<Tether>(e).expect("registered tether");
        let Some(anchor) = world.get::<GroundAnchor>(t.anchor) else {
            errors.push((
                e,
                format!(
                    "tether {} names {}, which is not a GroundAnchor; it is not simulated",
                    label(world, e),
                    label(world, t.anchor)
                ),
            ));
            continue;
        };
        match resolve(world, e, "end", &t.end) {
            Ok(end) => tethers.push(TetherRuntime {
                entity: e,
                anchor_entity: t.anchor,
                anchor: to_na(anchor.position),
                end,
                params: SpringParams {
                    rest_length: t.rest_length,
                    stiffness: t.stiffness,
                    damping: t.damping,
                },
                reel_rate: 0.0,
                limits: MotorLimits {
                    max_speed: t.max_reel_speed,
                    min_length: t.min_length,
                    max_length: t.max_length,
                },
                tension: 0.0,
                length: 0.0,
            }),
            Err(m) => errors.push((e, format!("tether {m}; it is not simulated"))),
        }
    }

    // Structures: particles joined by any element form one group.
    let n = entities.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut join = |a: usize, b: usize| {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    };
    for r in &rods {
        for k in r.first + 1..r.first + r.count {
            join(r.first, k);
        }
    }
    let linked = cables
        .iter()
        .map(|c| c.ends.to_vec())
        .chain(foils.iter().map(|f| f.corners.to_vec()));
    for points in linked.chain(tethers.iter().map(|t| vec![t.end])) {
        for p in &points {
            join(p.i, p.j);
            join(points[0].i, p.i);
        }
    }
    let mut roots: Vec<usize> = Vec::new();
    let group: Vec<usize> = (0..n)
        .map(|i| {
            let root = find(&mut parent, i);
            roots.iter().position(|&r| r == root).unwrap_or_else(|| {
                roots.push(root);
                roots.len() - 1
            })
        })
        .collect();
    let group_names = roots
        .iter()
        .map(|&root| {
            let e = entities[root];
            let owner = world
                .get::<ChildOf>(e)
                .map(|c| c.parent())
                .filter(|&p| world.get::<Name>(p).is_some());
            match owner {
                Some(p) => format!("structure {}", label(world, p)),
                None => format!("structure of particle {}", label(world, e)),
            }
        })
        .collect::<Vec<_>>();

    let groups = roots.len();
    // Structure-major order: each structure's particles contiguous (its rods'
    // nodes, then its free particles, each in the order above) and every
    // element list sorted by structure, so that a run of structures is a
    // self-contained range of every array (see `islands`).
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| group[i]);
    let mut new_index = vec![0; n];
    for (new, &old) in order.iter().enumerate() {
        new_index[old] = new;
    }
    let entities: Vec<Entity> = order.iter().map(|&i| entities[i]).collect();
    let group: Vec<usize> = order.iter().map(|&i| group[i]).collect();
    let index: HashMap<Entity, usize> = entities.iter().enumerate().map(|(i, &e)| (e, i)).collect();
    let moved = |p: &mut AttachPoint| {
        p.i = new_index[p.i];
        p.j = new_index[p.j];
    };
    for r in &mut rods {
        r.first = new_index[r.first];
    }
    rods.sort_by_key(|r| r.first);
    for c in &mut cables {
        c.ends.iter_mut().for_each(moved);
    }
    cables.sort_by_key(|c| group[c.ends[0].i]);
    for f in &mut foils {
        f.corners.iter_mut().for_each(moved);
    }
    foils.sort_by_key(|f| group[f.corners[0].i]);
    for t in &mut tethers {
        moved(&mut t.end);
    }
    tethers.sort_by_key(|t| group[t.end.i]);
    let mut group_start = vec![0; groups + 1];
    for &g in &group {
        group_start[g + 1] += 1;
    }
    for g in 0..groups {
        group_start[g + 1] += group_start[g];
    }

    let mut b = world.resource_mut::<SimulationBuffers>();
    b.group_start = group_start;
    b.index = index;
    b.position = vec![Vec3::zeros(); n];
    b.velocity = vec![Vec3::zeros(); n];
    b.force = vec![Vec3::zeros(); n];
    b.external = vec![Vec3::zeros(); n];
    b.tick_start_position = vec![Vec3::zeros(); n];
    b.mass = vec![0.0; n];
    b.inv_mass = vec![0.0; n];
    b.radius = vec![0.0; n];
    b.pinned = vec![false; n];
    b.entities = entities;
    b.group = group;
    b.group_names = group_names;
    b.group_frozen = vec![false; groups];
    let mut rod_of = vec![usize::MAX; n];
    for (k, r) in rods.iter().enumerate() {
        rod_of[r.first..r.first + r.count].fill(k);
    }
    b.free = (0..n).filter(|&i| rod_of[i] == usize::MAX).collect();
    b.rod_of = rod_of;
    b.dv = vec![Vec3::zeros(); n];
    b.coupling = vec![Default::default(); n];
    b.coupling_age = u32::MAX;
    b.rods = rods;
    b.cables = cables;
    b.foils = foils;
    b.tethers = tethers;
    for (entity, message) in errors {
        error!("{message}");
        world.write_message(SimulationError {
            entity,
            time,
            message,
        });
    }
}

/// Copies this tick's component state into the arrays.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gather_state(
    mut buffers: ResMut<SimulationBuffers>,
    mut clock: ResMut<SimulationClock>,
    mut contacts: ResMut<GroundContacts>,
    mut rod_contacts: ResMut<crate::RodContacts>,
    settings: Res<PhysicsSettings>,
    particles: Query<&Particle>,
    rods: Query<&Rod>,
    cables: Query<(&Cable, Option<&CableActuator>)>,
    foils: Query<&Foil>,
    tethers: Query<&Tether>,
    anchors: Query<&GroundAnchor>,
    names: Query<&Name>,
    mut errors: MessageWriter<SimulationError>,
) {
    contacts.contacts.clear();
    rod_contacts.contacts.clear();
    let b = &mut *buffers;
    b.gravity = to_na(settings.gravity);
    b.air_density = settings.air_density;
    for i in 0..b.entities.len() {
        let Ok(p) = particles.get(b.entities[i]) else {
            continue;
        };
        b.position[i] = to_na(p.position);
        b.velocity[i] = to_na(p.velocity);
        b.external[i] = to_na(p.external_force);
        b.mass[i] = p.mass;
        b.radius[i] = p.radius;
        b.pinned[i] = p.frozen || b.group_frozen[b.group[i]];
        b.inv_mass[i] = if b.pinned[i] || p.mass.is_nan() || p.mass <= 0.0 {
            0.0
        } else {
            1.0 / p.mass
        };
    }
    b.force.fill(Vec3::zeros());
    freeze_non_finite(
        b,
        clock.time,
        "was given a non-finite state",
        &names,
        &mut errors,
    );
    b.tick_start_position.clone_from(&b.position);
    for r in &mut b.rods {
        if let Ok(rod) = rods.get(r.entity) {
            r.constants = rod.spec.constants();
        }
    }
    for c in &mut b.cables {
        if let Ok((cable, actuator)) = cables.get(c.entity) {
            c.params = SpringParams {
                rest_length: cable.rest_length,
                stiffness: cable.stiffness,
                damping: cable.damping,
            };
            c.motor = actuator.map(|a| {
                (
                    MotorLimits {
                        max_speed: a.max_speed,
                        min_length: a.min_length,
                        max_length: a.max_length,
                    },
                    a.target_length,
                )
            });
        }
    }
    for f in &mut b.foils {
        if let Ok(foil) = foils.get(f.entity) {
            f.split_masses = foil.split_masses;
        }
    }
    for t in &mut b.tethers {
        if let Ok(tether) = tethers.get(t.entity) {
            t.params = SpringParams {
                rest_length: tether.rest_length,
                stiffness: tether.stiffness,
                damping: tether.damping,
            };
            t.reel_rate = tether.reel_rate;
            t.limits = MotorLimits {
                max_speed: tether.max_reel_speed,
                min_length: tether.min_length,
                max_length: tether.max_length,
            };
        }
        if let Ok(anchor) = anchors.get(t.anchor_entity) {
            t.anchor = to_na(anchor.position);
        }
    }
    b.integrator = settings.integrator;
    clock.stable_dt = stability_limit(b);
}

/// The explicit step's stability limit for the current structures (see
/// [`airtens_physics::integrator`]). With [`crate::Integrator::ImplicitRods`]
/// the rods' own forces are implicit and left out: the bound is then that of
/// the explicit elements (cables, tethers) on the node masses, an estimate on
/// the safe side (a node is held by its rod, so it moves with more inertia).
pub(crate) fn stability_limit(b: &SimulationBuffers) -> f64 {
    // The implicit step takes the rods, taut cables and tethers into its
    // matrices: no explicit bound applies (its limit, near 40 ms for the
    // reference kite, is measured by the lab's `bench`).
    if b.integrator == crate::Integrator::ImplicitRods {
        return f64::INFINITY;
    }
    let mut bound = StabilityBound::new(b.entities.len());
    let spring = |bound: &mut StabilityBound, p: &AttachPoint, c: f64, d: f64, share: f64| {
        bound.add(p.i, share * (1.0 - p.w), c, d);
        if p.w > 0.0 {
            bound.add(p.j, share * p.w, c, d);
        }
    };
    for r in &b.rods {
        let k = &r.constants;
        for n in r.first..r.first + r.count - 1 {
            spring(
                &mut bound,
                &AttachPoint::on(n),
                k.segment_stiffness,
                k.segment_damping,
                2.0,
            );
            spring(
                &mut bound,
                &AttachPoint::on(n + 1),
                k.segment_stiffness,
                k.segment_damping,
                2.0,
            );
        }
        let inv_l2 = 1.0 / (k.segment_length * k.segment_length);
        for n in r.first + 1..r.first + r.count - 1 {
            let (beta, gamma) = (k.torsion_stiffness * inv_l2, k.torsion_damping * inv_l2);
            bound.add(n - 1, 4.0, beta, gamma);
            bound.add(n, 8.0, beta, gamma);
            bound.add(n + 1, 4.0, beta, gamma);
        }
        bound.add(r.first, 2.0, 0.0, k.end_damping);
        bound.add(r.first + r.count - 1, 2.0, 0.0, k.end_damping);
    }
    for c in &b.cables {
        for e in &c.ends {
            spring(&mut bound, e, c.params.stiffness, c.params.damping, 2.0);
        }
    }
    for t in &b.tethers {
        spring(
            &mut bound,
            &t.end,
            t.params.stiffness,
            t.params.damping,
            1.0,
        );
    }
    bound.max_dt(&b.inv_mass)
}
