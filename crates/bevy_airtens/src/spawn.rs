//! Spawning a [`Blueprint`] or a built kite: the engine adds it, and an
//! entity is spawned for each element it returns, with components made from
//! that element and bound to it (one spawn path: what the plugin spawns is
//! what the engine has).

use crate::attachment::Attachment;
use crate::cable::{Cable, CableActuator};
use crate::convert::to_bevy;
use crate::engine::PhysicsEngine;
use crate::foil::Foil;
use crate::kite::{Kite, SteeredCable};
use crate::particle::Particle;
use crate::placement::BlueprintPart;
use crate::rod::Rod;
use crate::tether::{GroundAnchor, Tether};
use airtens_physics::design::{DesignError, KiteBlueprint, KiteDesign};
use airtens_physics::sim::{
    BlueprintIds, CableId, ElementId, KiteParts, ParticleId, Point, RodId, Simulation,
};
use airtens_physics::structure::blueprint::Blueprint;
use bevy::math::DVec3;
use bevy::platform::collections::HashMap;
use bevy::prelude::*;

/// The root entity of a spawned structure; its parts are its children, so
/// despawning it removes them all.
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component)]
#[require(Transform)]
pub struct Structure {
    /// The structure's name.
    pub name: String,
}

/// Spawns `blueprint` under a new root entity and returns the root. The
/// engine adds it (`Simulation::add_blueprint`) and an entity is spawned for
/// every element it returns, when the commands are applied. Rod nodes are
/// named `rod[i]`; every element carries its blueprint name.
pub fn spawn_blueprint(commands: &mut Commands, blueprint: &Blueprint) -> Entity {
    let root = commands.spawn_empty().id();
    let blueprint = blueprint.clone();
    commands.queue(move |world: &mut World| {
        spawn_built(world, root, Built::Structure(&blueprint));
    });
    root
}

/// What to spawn: a structure, or a kite (a structure with roles).
pub(crate) enum Built<'a> {
    /// A blueprint.
    Structure(&'a Blueprint),
    /// A built kite.
    Kite(&'a KiteBlueprint),
}

/// The entities of a spawned blueprint, in blueprint order.
struct SpawnedParts {
    particles: Vec<Entity>,
    rods: Vec<Entity>,
    rod_nodes: Vec<Vec<Entity>>,
    cables: Vec<Entity>,
    foils: Vec<Entity>,
    tethers: Vec<Entity>,
    anchors: Vec<Entity>,
    /// The entity of each of the engine's particles (free ones and nodes).
    particle_of: HashMap<ParticleId, Entity>,
}

/// Adds `built` to the app's engine and spawns its parts as children of
/// `root` (made its [`Structure`], and for a kite its [`Kite`]), each from
/// the element the engine made of it and bound to that element. Without
/// the plugin's engine a scratch one makes the elements, and the parts are
/// added from their components once the plugin is there. Does nothing if
/// `root` is gone.
pub(crate) fn spawn_built(world: &mut World, root: Entity, built: Built) {
    if world.get_entity(root).is_err() {
        return;
    }
    let spawned = world.try_resource_scope(|world, mut engine: Mut<PhysicsEngine>| {
        spawn_from(world, &mut engine, root, &built, true);
    });
    if spawned.is_none() {
        spawn_from(world, &mut PhysicsEngine::default(), root, &built, false);
    }
}

/// See [`spawn_built`]; `bind` says whether `engine` is the app's.
fn spawn_from(
    world: &mut World,
    engine: &mut PhysicsEngine,
    root: Entity,
    built: &Built,
    bind: bool,
) {
    let (blueprint, kite, ids) = match *built {
        Built::Structure(blueprint) => (blueprint, None, engine.sim.add_blueprint(blueprint)),
        Built::Kite(kite) => {
            let (id, ids) = engine.sim.add_kite_with_ids(kite);
            (&kite.blueprint, Some(id), ids)
        }
    };
    world.entity_mut(root).insert((
        Structure {
            name: blueprint.name.clone(),
        },
        Name::new(blueprint.name.clone()),
    ));
    let parts = spawn_parts(world, &engine.sim, root, blueprint, &ids);
    if let Some(id) = kite {
        let kite = engine.sim.kite(id).expect("just added").parts();
        let component = kite_component(kite, &ids, &parts);
        world.entity_mut(root).insert(component);
    }
    if bind {
        let particles = ids.particles.iter().chain(ids.rod_nodes.iter().flatten());
        let particle_entities = parts
            .particles
            .iter()
            .chain(parts.rod_nodes.iter().flatten());
        let mut bound: Vec<(Entity, ElementId)> = particle_entities
            .zip(particles)
            .map(|(&e, &id)| (e, ElementId::Particle(id)))
            .collect();
        let rods = ids.rods.iter().map(|&id| ElementId::Rod(id));
        let cables = ids.cables.iter().map(|&id| ElementId::Cable(id));
        let foils = ids.foils.iter().map(|&id| ElementId::Foil(id));
        let tethers = ids.tethers.iter().map(|&id| ElementId::Tether(id));
        bound.extend(parts.rods.iter().copied().zip(rods));
        bound.extend(parts.cables.iter().copied().zip(cables));
        bound.extend(parts.foils.iter().copied().zip(foils));
        bound.extend(parts.tethers.iter().copied().zip(tethers));
        bound.extend(kite.map(|id| (root, ElementId::Kite(id))));
        engine.bind(world, &bound);
    }
}

/// Spawns an entity for each of the engine's elements `ids` (of `blueprint`)
/// under `root`, its components made from the element.
fn spawn_parts(
    world: &mut World,
    sim: &Simulation,
    root: Entity,
    blueprint: &Blueprint,
    ids: &BlueprintIds,
) -> SpawnedParts {
    let spawn_particle = |world: &mut World, id: ParticleId, name: String| {
        let p = sim.particle(id).expect("just added");
        let particle = Particle {
            velocity: to_bevy(&p.velocity),
            external_force: to_bevy(&p.external_force),
            frozen: p.frozen,
            ..Particle::new(p.mass, to_bevy(&p.position)).with_radius(p.radius)
        };
        world
            .spawn((Name::new(name), particle, BlueprintPart, ChildOf(root)))
            .id()
    };
    let particles: Vec<Entity> = ids
        .particles
        .iter()
        .zip(&blueprint.particles)
        .map(|(&id, p)| spawn_particle(world, id, p.name.clone()))
        .collect();
    let rod_nodes: Vec<Vec<Entity>> = ids
        .rod_nodes
        .iter()
        .zip(&blueprint.rods)
        .map(|(nodes, (entry, _))| {
            let name = |i| format!("{}[{i}]", entry.name);
            let spawn = |(i, &id)| spawn_particle(world, id, name(i));
            nodes.iter().enumerate().map(spawn).collect()
        })
        .collect();
    let rods: Vec<Entity> = ids
        .rods
        .iter()
        .zip(&blueprint.rods)
        .zip(&rod_nodes)
        .map(|((&id, (entry, _)), nodes)| {
            let rod = Rod {
                nodes: nodes.clone(),
                spec: sim.rod(id).expect("just added").spec.clone(),
            };
            let name = Name::new(entry.name.clone());
            world.spawn((name, rod, BlueprintPart, ChildOf(root))).id()
        })
        .collect();
    let particle_of: HashMap<ParticleId, Entity> = ids
        .particles
        .iter()
        .chain(ids.rod_nodes.iter().flatten())
        .copied()
        .zip(particles.iter().chain(rod_nodes.iter().flatten()).copied())
        .collect();
    let rod_entity: HashMap<RodId, Entity> =
        ids.rods.iter().copied().zip(rods.iter().copied()).collect();
    let point = |p: Point| match p {
        Point::Particle(id) => Attachment::Particle(particle_of[&id]),
        Point::OnRod { rod, fraction } => Attachment::OnRod {
            rod: rod_entity[&rod],
            fraction,
        },
    };
    let cables = ids
        .cables
        .iter()
        .zip(&blueprint.cables)
        .map(|(&id, (entry, _, _))| {
            let c = sim.cable(id).expect("just added");
            let [a, b] = c.ends().map(point);
            let spring = c.spring;
            let cable = Cable::new(a, b, spring.rest_length, spring.stiffness, spring.damping);
            let mut cable = world.spawn((Name::new(entry.name.clone()), cable, ChildOf(root)));
            if let Some(m) = c.motor {
                cable.insert(CableActuator {
                    target_length: m.target_length,
                    max_speed: m.limits.max_speed,
                    min_length: m.limits.min_length,
                    max_length: m.limits.max_length,
                });
            }
            cable.id()
        })
        .collect();
    let foils = ids
        .foils
        .iter()
        .zip(&blueprint.foils)
        .map(|(&id, (entry, _))| {
            let f = sim.foil(id).expect("just added");
            let foil = Foil {
                split_masses: f.split_masses,
                model: f.model,
                ..Foil::new(f.corners().map(point))
            };
            world
                .spawn((
                    Name::new(entry.name.clone()),
                    foil,
                    BlueprintPart,
                    ChildOf(root),
                ))
                .id()
        })
        .collect();
    let (tethers, anchors) = spawn_tethers(world, sim, root, blueprint, ids, &point);
    SpawnedParts {
        particles,
        rods,
        rod_nodes,
        cables,
        foils,
        tethers,
        anchors,
        particle_of,
    }
}

/// Spawns each tether of `ids` (of `blueprint`) and its anchor under
/// `root`; `point` is an engine point's attachment. Returns the tethers and
/// the anchors.
fn spawn_tethers(
    world: &mut World,
    sim: &Simulation,
    root: Entity,
    blueprint: &Blueprint,
    ids: &BlueprintIds,
    point: &impl Fn(Point) -> Attachment,
) -> (Vec<Entity>, Vec<Entity>) {
    let (mut tethers, mut anchors) = (Vec::new(), Vec::new());
    for (&id, t) in ids.tethers.iter().zip(&blueprint.tethers) {
        let line = sim.tether(id).expect("just added");
        let name = &t.entry.name;
        let anchor = world
            .spawn((
                Name::new(format!("{name} anchor")),
                GroundAnchor::at(to_bevy(&line.anchor)),
                ChildOf(root),
            ))
            .id();
        let via = line.via().iter().map(|&p| point(p).entity()).collect();
        let tether = Tether {
            anchor,
            end: point(line.end()),
            via,
            diameter: line.drag.diameter,
            drag_coefficient: line.drag.drag_coefficient,
            rest_length: line.spring.rest_length,
            stiffness: line.spring.stiffness,
            damping: line.spring.damping,
            reel_rate: line.reel_rate,
            max_reel_speed: line.reel.max_speed,
            min_length: line.reel.min_length,
            max_length: line.reel.max_length,
            tension: 0.0,
            length: 0.0,
        };
        anchors.push(anchor);
        tethers.push(
            world
                .spawn((Name::new(name.clone()), tether, ChildOf(root)))
                .id(),
        );
    }
    (tethers, anchors)
}

/// The [`Kite`] component of the engine's kite `parts`, its handles turned
/// into the spawned entities.
fn kite_component(parts: &KiteParts, ids: &BlueprintIds, spawned: &SpawnedParts) -> Kite {
    let index = |list: &[RodId], id: RodId| list.iter().position(|&r| r == id).expect("a part");
    let rod = |id: RodId| spawned.rods[index(&ids.rods, id)];
    let nodes = |id: RodId| spawned.rod_nodes[index(&ids.rods, id)].clone();
    let cable =
        |id: CableId| spawned.cables[ids.cables.iter().position(|&c| c == id).expect("a part")];
    let tether = ids
        .tethers
        .iter()
        .position(|&t| t == parts.tether)
        .expect("a part");
    let driven = |cables: &[airtens_physics::sim::SteeredCable]| -> Vec<SteeredCable> {
        cables
            .iter()
            .map(|s| SteeredCable {
                cable: cable(s.cable),
                gain: s.gain,
                rest_length: s.rest_length,
            })
            .collect()
    };
    Kite {
        design: parts.name.clone(),
        size: parts.size,
        spine: rod(parts.spine),
        spar: rod(parts.spar),
        rods: parts.rods.iter().map(|&r| rod(r)).collect(),
        spine_nodes: nodes(parts.spine),
        spar_nodes: nodes(parts.spar),
        particles: parts
            .particles
            .iter()
            .map(|p| spawned.particle_of[p])
            .collect(),
        cables: parts.cables.iter().map(|&c| cable(c)).collect(),
        cable_names: parts.cable_names.clone(),
        foils: parts
            .foils
            .iter()
            .map(|&f| spawned.foils[ids.foils.iter().position(|&x| x == f).expect("a part")])
            .collect(),
        tether: spawned.tethers[tether],
        anchor: spawned.anchors[tether],
        steering: driven(&parts.steering),
        stroke: parts.stroke,
        depower: driven(&parts.depower),
        depower_stroke: parts.depower_stroke,
        limits: parts.limits.clone(),
    }
}

/// Spawning straight into a [`World`] (tests, tools, headless runs): the same
/// as the functions of the same names on `Commands`, applied at once.
pub trait AirtensWorldExt {
    /// See [`spawn_blueprint`].
    fn spawn_blueprint(&mut self, blueprint: &Blueprint) -> Entity;
    /// See [`crate::spawn_kite`].
    fn spawn_kite(&mut self, kite: &KiteBlueprint) -> Entity;
    /// See [`crate::spawn_kite_design`].
    fn spawn_kite_design(
        &mut self,
        design: &KiteDesign,
        anchor: DVec3,
        downwind: DVec3,
    ) -> Result<Entity, DesignError>;
}

impl AirtensWorldExt for World {
    fn spawn_blueprint(&mut self, blueprint: &Blueprint) -> Entity {
        let root = spawn_blueprint(&mut self.commands(), blueprint);
        self.flush();
        root
    }

    fn spawn_kite(&mut self, kite: &KiteBlueprint) -> Entity {
        let root = crate::spawn_kite(&mut self.commands(), kite);
        self.flush();
        root
    }

    fn spawn_kite_design(
        &mut self,
        design: &KiteDesign,
        anchor: DVec3,
        downwind: DVec3,
    ) -> Result<Entity, DesignError> {
        let root = crate::spawn_kite_design(&mut self.commands(), design, anchor, downwind);
        self.flush();
        root
    }
}
