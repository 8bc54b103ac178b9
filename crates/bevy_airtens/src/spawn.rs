//! Spawning a validated [`Blueprint`] as entities.

use crate::attachment::Attachment;
use crate::cable::{Cable, CableActuator};
use crate::convert::to_bevy;
use crate::foil::Foil;
use crate::particle::Particle;
use crate::rod::Rod;
use crate::tether::{GroundAnchor, Tether};
use airtens_physics::blueprint::{Blueprint, BlueprintPoint};
use airtens_physics::design::{DesignError, KiteBlueprint, KiteDesign};
use bevy::math::DVec3;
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

/// Spawns `blueprint` under a new root entity and returns the root. Rod nodes
/// are named `rod[i]`; every element carries its blueprint name.
pub fn spawn_blueprint(commands: &mut Commands, blueprint: &Blueprint) -> Entity {
    let root = commands.spawn_empty().id();
    spawn_parts(commands, root, blueprint).root
}

/// The entities of a spawned blueprint, in blueprint order.
#[derive(Clone, Debug)]
pub(crate) struct SpawnedParts {
    pub root: Entity,
    pub particles: Vec<Entity>,
    pub rods: Vec<Entity>,
    pub rod_nodes: Vec<Vec<Entity>>,
    pub cables: Vec<Entity>,
    pub foils: Vec<Entity>,
    pub tethers: Vec<Entity>,
    pub anchors: Vec<Entity>,
}

/// Spawns `blueprint`'s parts as children of `root` and makes `root` its
/// [`Structure`].
pub(crate) fn spawn_parts(
    commands: &mut Commands,
    root: Entity,
    blueprint: &Blueprint,
) -> SpawnedParts {
    commands.entity(root).insert((
        Structure {
            name: blueprint.name.clone(),
        },
        Name::new(blueprint.name.clone()),
    ));
    let (extra_particle, extra_node) = blueprint.corner_masses();
    let particles: Vec<Entity> = blueprint
        .particles
        .iter()
        .zip(&extra_particle)
        .map(|(p, extra)| {
            commands
                .spawn((
                    Name::new(p.name.clone()),
                    Particle::new(p.mass + extra, to_bevy(&p.position)).with_radius(p.radius),
                    ChildOf(root),
                ))
                .id()
        })
        .collect();
    let mut rods = Vec::new();
    let mut rod_nodes = Vec::new();
    for ((entry, nodes), extra) in blueprint.rods.iter().zip(&extra_node) {
        let m = entry.spec.mass / entry.spec.nodes as f64;
        let node_entities: Vec<Entity> = nodes
            .iter()
            .enumerate()
            .map(|(i, x)| {
                commands
                    .spawn((
                        Name::new(format!("{}[{i}]", entry.name)),
                        Particle::new(m + extra[i], to_bevy(x)).with_radius(entry.spec.node_radius),
                        ChildOf(root),
                    ))
                    .id()
            })
            .collect();
        rod_nodes.push(node_entities.clone());
        let rod = commands
            .spawn((
                Name::new(entry.name.clone()),
                Rod {
                    nodes: node_entities,
                    spec: entry.spec.clone(),
                },
                ChildOf(root),
            ))
            .id();
        rods.push(rod);
    }
    let point = |p: &BlueprintPoint| match *p {
        BlueprintPoint::Particle(i) => Attachment::Particle(particles[i]),
        BlueprintPoint::OnRod { rod, fraction } => Attachment::OnRod {
            rod: rods[rod],
            fraction,
        },
    };
    let mut cables = Vec::new();
    for (entry, ends, params) in &blueprint.cables {
        let mut cable = commands.spawn((
            Name::new(entry.name.clone()),
            Cable::new(
                point(&ends[0]),
                point(&ends[1]),
                params.rest_length,
                params.stiffness,
                params.damping,
            ),
            ChildOf(root),
        ));
        if let Some(m) = entry.actuator {
            cable.insert(CableActuator {
                target_length: params.rest_length,
                max_speed: m.max_speed,
                min_length: m.min_length,
                max_length: m.max_length,
            });
        }
        cables.push(cable.id());
    }
    let mut foils = Vec::new();
    for (entry, corners) in &blueprint.foils {
        let foil = commands.spawn((
            Name::new(entry.name.clone()),
            Foil {
                split_masses: entry.split_masses,
                model: entry.model,
                ..Foil::new(corners.map(|c| point(&c)))
            },
            ChildOf(root),
        ));
        foils.push(foil.id());
    }
    let (mut tethers, mut anchors) = (Vec::new(), Vec::new());
    for t in &blueprint.tethers {
        let (entry, end) = (&t.entry, &t.end);
        let anchor = commands
            .spawn((
                Name::new(format!("{} anchor", entry.name)),
                GroundAnchor::at(to_bevy(&entry.anchor)),
                ChildOf(root),
            ))
            .id();
        anchors.push(anchor);
        let tether = commands.spawn((
            Name::new(entry.name.clone()),
            Tether {
                anchor,
                end: point(end),
                via: t.via.iter().map(|&i| particles[i]).collect(),
                diameter: entry.line.drag.diameter,
                drag_coefficient: entry.line.drag.drag_coefficient,
                rest_length: entry.spring.rest_length,
                stiffness: entry.spring.stiffness,
                damping: entry.spring.damping,
                reel_rate: 0.0,
                max_reel_speed: entry.reel.max_speed,
                min_length: entry.reel.min_length,
                max_length: entry.reel.max_length,
                tension: 0.0,
                length: 0.0,
            },
            ChildOf(root),
        ));
        tethers.push(tether.id());
    }
    SpawnedParts {
        root,
        particles,
        rods,
        rod_nodes,
        cables,
        foils,
        tethers,
        anchors,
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
