//! The engine inside the app: the core's [`Simulation`] in a resource, the
//! map from entities to its handles, and the copy of the components into it
//! (`AirtensSystems::Prepare`). Elements added or removed are added to or
//! removed from the engine, in the order they were added, each reference
//! checked; a replaced element (or a removal that leaves an element naming
//! what went) builds the engine's elements again from every component.

use crate::attachment::Attachment;
use crate::cable::{Cable, CableActuator, CableHandle};
use crate::convert::to_bevy;
use crate::convert::to_core;
use crate::foil::{Foil, FoilHandle};
use crate::kite::{Kite, KiteSteering};
use crate::messages::SimulationError;
use crate::obstacle::{Obstacle, ObstacleMotion};
use crate::particle::{Held, Particle, ParticleHandle};
use crate::registry::{Changes, Kind, Registry};
use crate::rod::Rod;
use crate::telemetry::KiteFlight;
use crate::tether::{GroundAnchor, Tether};
use crate::winch::TetherWinch;
use crate::wind::Wind;
use airtens_physics::analysis::{KiteStability, StabilityError, TrimOptions};
use airtens_physics::forces::spring::SpringParams;
use airtens_physics::sim::{
    self, CableId, CableMotor, ElementId, ErrorKind, FoilId, ForceLaw, ForceLawId, KiteId,
    KiteParts, ObstacleId, ParticleId, Point, RodId, Simulation, SteeredCable, TetherId,
};
use airtens_physics::structure::motor::MotorLimits;
use airtens_physics::wind::{Shear, TurbulenceField, TurbulenceSpec, WindState};
use bevy::platform::collections::HashMap;
use bevy::prelude::*;
use std::sync::Arc;

/// The engine and which entity is which of its elements. Read the
/// simulation through [`PhysicsEngine::simulation`]; add forces of your own
/// with [`PhysicsEngine::add_force_law`] (they keep the fast path and the
/// islands). Components are the source of truth: an element is added from
/// its component when the component is added (a spawned structure's are
/// added by the engine and bound to the entities spawned from them), and
/// every element is built again from the components after a replacement.
#[derive(Resource, Default, Reflect)]
#[reflect(Resource)]
pub struct PhysicsEngine {
    #[reflect(ignore)]
    pub(crate) sim: Simulation,
    #[reflect(ignore)]
    pub(crate) maps: EntityMaps,
    /// Errors found while rebuilding, sent with the next tick's messages.
    #[reflect(ignore)]
    pub(crate) pending_errors: Vec<SimulationError>,
    /// The wind's reseed count the engine last followed.
    pub(crate) wind_reseeds: u64,
    /// The turbulence the engine has, and the spec it was generated from.
    #[reflect(ignore)]
    pub(crate) turbulence: Option<(TurbulenceSpec, Arc<TurbulenceField>)>,
    /// A turbulence spec that failed to generate or fit (not retried until
    /// it changes).
    #[reflect(ignore)]
    pub(crate) failed_turbulence: Option<TurbulenceSpec>,
    /// The shear last handed to the engine (which checks it).
    #[reflect(ignore)]
    pub(crate) given_shear: Option<airtens_physics::wind::Shear>,
}

/// Entities and their handles, in simulation order.
#[derive(Default, Debug)]
pub(crate) struct EntityMaps {
    pub particles: Vec<(Entity, ParticleId)>,
    pub particle: HashMap<Entity, ParticleId>,
    pub rods: Vec<(Entity, RodId)>,
    pub rod: HashMap<Entity, RodId>,
    pub cables: Vec<(Entity, CableId)>,
    pub cable: HashMap<Entity, CableId>,
    pub foils: Vec<(Entity, FoilId)>,
    pub foil: HashMap<Entity, FoilId>,
    pub tethers: Vec<(Entity, TetherId, Entity)>,
    pub kites: Vec<(Entity, KiteId)>,
    pub obstacle: HashMap<Entity, ObstacleId>,
    /// Every entity the engine has an element of.
    pub live: bevy::platform::collections::HashSet<Entity>,
    /// The elements that name each entity (a rod its nodes, a cable its
    /// ends, a kite its parts, ...), and what each element names.
    pub referrers: HashMap<Entity, Vec<Entity>>,
    pub targets: HashMap<Entity, Vec<Entity>>,
}

impl EntityMaps {
    /// `from` is in the engine and names `to`.
    fn refer(&mut self, from: Entity, to: impl IntoIterator<Item = Entity>) {
        self.live.insert(from);
        let to: Vec<Entity> = to.into_iter().collect();
        for &t in &to {
            self.referrers.entry(t).or_default().push(from);
        }
        if !to.is_empty() {
            self.targets.insert(from, to);
        }
    }

    /// Whether an element that stays names one of `gone`.
    fn named_by_one_that_stays(&self, gone: &bevy::platform::collections::HashSet<Entity>) -> bool {
        gone.iter().any(|g| {
            self.referrers.get(g).is_some_and(|by| {
                by.iter()
                    .any(|x| !gone.contains(x) && self.live.contains(x))
            })
        })
    }

    /// Forgets `gone`: what they named, and who named them.
    fn forget(&mut self, gone: &bevy::platform::collections::HashSet<Entity>) {
        for g in gone {
            self.live.remove(g);
            self.referrers.remove(g);
            for t in self.targets.remove(g).unwrap_or_default() {
                if let Some(by) = self.referrers.get_mut(&t) {
                    by.retain(|x| x != g);
                }
            }
        }
    }
}

impl PhysicsEngine {
    /// The simulation (read-only: it is rebuilt from the components).
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The engine's handle of a particle entity.
    pub fn particle_id(&self, entity: Entity) -> Option<ParticleId> {
        self.maps.particle.get(&entity).copied()
    }

    /// A particle's live position as of the last tick, through its handle
    /// (no lookup of the entity): how the render crate draws a kite.
    pub fn particle_position(&self, handle: &ParticleHandle) -> Option<bevy::math::DVec3> {
        Some(to_bevy(&self.sim.particle(handle.0?)?.position))
    }

    /// A particle entity's live state and parameters, as of the last tick
    /// (a blueprint's part without [`crate::SyncParticle`] keeps only its
    /// spawn state in its component).
    pub fn particle(&self, entity: Entity) -> Option<Particle> {
        let p = self.sim.particle(self.particle_id(entity)?)?;
        Some(Particle {
            mass: p.mass,
            position: to_bevy(&p.position),
            velocity: to_bevy(&p.velocity),
            force: to_bevy(&p.force),
            external_force: to_bevy(&p.external_force),
            radius: p.radius,
            frozen: p.frozen,
        })
    }

    /// The trim and linear stability of a kite in the engine's current mean
    /// wind (see `airtens_physics::analysis`), found on a copy of the engine
    /// (`Simulation::snapshot`): nothing in the app moves. The trim starts
    /// from where the kite is now; the kite must have been through a tick.
    pub fn kite_stability(
        &self,
        kite: Entity,
        options: &TrimOptions,
    ) -> Result<KiteAnalysis, StabilityError> {
        let Some(&(_, id)) = self.maps.kites.iter().find(|(e, _)| *e == kite) else {
            return Err(StabilityError::NoKite);
        };
        let mut copy = self.sim.snapshot();
        let stability = copy.kite_stability(id, options)?;
        let entity_of: HashMap<ParticleId, Entity> =
            self.maps.particles.iter().map(|&(e, p)| (p, e)).collect();
        let particles = stability
            .linearisation
            .particles
            .iter()
            .map(|p| entity_of.get(p).copied().unwrap_or(Entity::PLACEHOLDER))
            .collect();
        Ok(KiteAnalysis {
            stability,
            particles,
        })
    }

    /// Registers a force law run in every substep after the built-in forces;
    /// its particles' `user_data` are their entities' bits
    /// (`Entity::from_bits`).
    pub fn add_force_law(&mut self, law: impl ForceLaw) -> ForceLawId {
        self.sim.add_force_law(law)
    }

    /// Removes a force law; false if it was not there.
    pub fn remove_force_law(&mut self, id: ForceLawId) -> bool {
        self.sim.remove_force_law(id)
    }
}

/// A kite's trim and named modes (see [`PhysicsEngine::kite_stability`]).
#[derive(Clone, Debug)]
pub struct KiteAnalysis {
    /// The trim, the linearisation about it and the named modes.
    pub stability: KiteStability,
    /// The entity of each of `stability.linearisation.particles`, in order.
    pub particles: Vec<Entity>,
}

/// A readable label for an entity: its `Name`, or its id.
pub(crate) fn label(world: &World, entity: Entity) -> String {
    match world.get::<Name>(entity) {
        Some(name) => format!("'{}' ({entity})", name.as_str()),
        None => format!("{entity}"),
    }
}

/// Follows the registry's changes: only what was added or removed, or,
/// after a replacement (or a removal that leaves something naming what went),
/// everything from the components again; each new particle entity gets its
/// engine handle.
pub(crate) fn rebuild(world: &mut World) {
    if !world.resource::<Registry>().dirty {
        return;
    }
    world.resource_scope(|world, mut registry: Mut<Registry>| {
        registry.dirty = false;
        let changes = std::mem::take(&mut registry.changes);
        world.resource_scope(|world, mut engine: Mut<PhysicsEngine>| {
            let incremental = !changes.replaced && engine.follow(world, &changes);
            let (new_particles, from_components) = if incremental {
                (&changes.added[0][..], None)
            } else {
                let carried = engine.rebuild(world, &registry, &changes.reinserted);
                (&registry.particles[..], Some(carried))
            };
            let (new_cables, new_foils) = if incremental {
                (&changes.added[2][..], &changes.added[3][..])
            } else {
                (&registry.cables[..], &registry.foils[..])
            };
            engine.hand_out(world, new_cables, new_foils);
            for &e in new_particles {
                let id = engine.maps.particle.get(&e).copied();
                let carried = from_components.as_ref().is_some_and(|c| c.contains(&e));
                let Some(held) = world.get::<Particle>(e).map(Held::of) else {
                    continue;
                };
                if let Some(mut handle) = world.get_mut::<ParticleHandle>(e) {
                    // The engine took its state from its component, unless it
                    // was carried over or bound at its spawn (then it keeps
                    // what its component held: the copy in takes the game's
                    // changes since against it).
                    let bound = handle.0.is_some() && from_components.is_none();
                    if !carried && !bound {
                        handle.1 = held;
                    }
                    handle.0 = id;
                }
            }
        });
    });
}

/// The tick at which [`crate::writeback::write_back`] last ran: a component
/// changed later was changed by the game, and is copied in.
#[derive(Resource, Reflect, Default)]
#[reflect(Resource)]
pub(crate) struct WrittenBack(#[reflect(ignore)] pub bevy::ecs::change_detection::Tick);

impl WrittenBack {
    /// Whether a component last changed at `tick` was changed by the game
    /// (after the copy out), as seen by the system running with `ticks`.
    pub fn by_game(
        &self,
        tick: bevy::ecs::change_detection::Tick,
        ticks: &bevy::ecs::system::SystemChangeTick,
    ) -> bool {
        tick.is_newer_than(self.0, ticks.this_run())
    }
}

impl PhysicsEngine {
    fn refuse(&mut self, entity: Entity, kind: ErrorKind, message: String) {
        self.pending_errors.push(SimulationError {
            kind,
            entity,
            time: self.sim.time(),
            message,
        });
    }

    /// Builds the engine's elements again from every component, in the
    /// order they were added. A particle the engine had goes on from its
    /// state in the engine (its component may hold a stale one: see
    /// [`crate::SyncParticle`]) unless it was inserted again (`reinserted`);
    /// returns the particles carried over so.
    fn rebuild(
        &mut self,
        world: &World,
        registry: &Registry,
        reinserted: &bevy::platform::collections::HashSet<Entity>,
    ) -> bevy::platform::collections::HashSet<Entity> {
        let carried: HashMap<Entity, sim::Particle> = self
            .maps
            .particles
            .iter()
            .filter(|(e, _)| !reinserted.contains(e))
            .filter_map(|&(e, id)| Some((e, self.sim.particle(id)?.clone())))
            .collect();
        self.sim.clear();
        self.maps = EntityMaps::default();
        let r = registry;
        self.add_particles(world, &r.particles, &carried);
        self.add(
            world,
            [
                &[][..],
                &r.rods,
                &r.cables,
                &r.foils,
                &r.tethers,
                &r.kites,
                &r.obstacles,
            ],
        );
        carried.into_keys().collect()
    }

    /// Adds the elements of these entities, given by kind in the order of
    /// [`Changes::added`] (particles, rods, cables, foils, tethers, kites,
    /// obstacles), each kind after the kinds it names.
    fn add(
        &mut self,
        world: &World,
        [particles, rods, cables, foils, tethers, kites, obstacles]: [&[Entity]; 7],
    ) {
        self.add_particles(world, particles, &HashMap::default());
        self.add_rods(world, rods);
        self.add_cables(world, cables);
        self.add_foils(world, foils);
        self.add_tethers(world, tethers);
        self.add_obstacles(world, obstacles);
        self.add_kites(world, kites);
    }

    /// Removes what was removed and adds what was added; false (nothing
    /// done that a rebuild would not redo) when a removal leaves an element
    /// naming what went, which a rebuild refuses with its error.
    fn follow(&mut self, world: &World, changes: &Changes) -> bool {
        if !changes.removed.is_empty() && !self.remove(&changes.removed) {
            return false;
        }
        self.add(world, changes.added.each_ref().map(Vec::as_slice));
        true
    }

    /// Removes the engine's elements of removed entities; false if an
    /// element that stays names one of them.
    fn remove(&mut self, removed: &[(Kind, Entity)]) -> bool {
        let gone: bevy::platform::collections::HashSet<Entity> =
            removed.iter().map(|&(_, e)| e).collect();
        if self.maps.named_by_one_that_stays(&gone) {
            return false;
        }
        let maps = &mut self.maps;
        for &(kind, e) in removed {
            match kind {
                Kind::Particle => {
                    if let Some(id) = maps.particle.remove(&e) {
                        self.sim.remove_particle(id);
                    }
                }
                Kind::Rod => {
                    if let Some(id) = maps.rod.remove(&e) {
                        self.sim.remove_rod(id);
                    }
                }
                Kind::Cable => {
                    if let Some(id) = maps.cable.remove(&e) {
                        self.sim.remove_cable(id);
                    }
                }
                Kind::Foil => {
                    if let Some(id) = maps.foil.remove(&e) {
                        self.sim.remove_foil(id);
                    }
                }
                Kind::Tether => {
                    if let Some(&(_, id, _)) = maps.tethers.iter().find(|t| t.0 == e) {
                        self.sim.remove_tether(id);
                    }
                }
                Kind::Kite => {
                    if let Some(&(_, id)) = maps.kites.iter().find(|k| k.0 == e) {
                        self.sim.forget_kite(id);
                    }
                }
                Kind::Obstacle => {
                    if let Some(id) = maps.obstacle.remove(&e) {
                        self.sim.remove_obstacle(id);
                    }
                }
                Kind::Anchor => {}
            }
        }
        maps.particles.retain(|p| !gone.contains(&p.0));
        maps.rods.retain(|p| !gone.contains(&p.0));
        maps.cables.retain(|p| !gone.contains(&p.0));
        maps.foils.retain(|p| !gone.contains(&p.0));
        maps.tethers.retain(|p| !gone.contains(&p.0));
        maps.kites.retain(|p| !gone.contains(&p.0));
        maps.forget(&gone);
        true
    }

    /// The engine's point of an attachment, or why there is none.
    fn point(
        &self,
        world: &World,
        owner: Entity,
        what: &str,
        a: &Attachment,
    ) -> Result<Point, String> {
        match *a {
            Attachment::Particle(p) => self
                .maps
                .particle
                .get(&p)
                .map(|&id| Point::Particle(id))
                .ok_or_else(|| {
                    format!(
                        "{what} of {} names {}, which is not a particle",
                        label(world, owner),
                        label(world, p)
                    )
                }),
            Attachment::OnRod { rod, fraction } => self
                .maps
                .rod
                .get(&rod)
                .map(|&rod| Point::OnRod { rod, fraction })
                .ok_or_else(|| {
                    format!(
                        "{what} of {} names {}, which is not a rod",
                        label(world, owner),
                        label(world, rod)
                    )
                }),
        }
    }

    /// The particles of `entities`: their parameters from their components,
    /// their state from `carried` where it has them, else from their
    /// components.
    fn add_particles(
        &mut self,
        world: &World,
        entities: &[Entity],
        carried: &HashMap<Entity, sim::Particle>,
    ) {
        let mut structures = StructureLabels::default();
        for &e in entities {
            let Some(p) = world.get::<Particle>(e) else {
                continue;
            };
            if self.maps.particle.contains_key(&e) {
                continue;
            }
            let mut particle = sim::Particle::new(p.mass, to_core(p.position))
                .with_velocity(to_core(p.velocity))
                .with_radius(p.radius);
            particle.external_force = to_core(p.external_force);
            particle.frozen = p.frozen;
            if let Some(old) = carried.get(&e) {
                particle.position = old.position;
                particle.velocity = old.velocity;
                particle.force = old.force;
                particle.frozen = old.frozen;
            }
            name_particle(world, e, &mut particle, &mut structures);
            let id = self.sim.add_particle(particle);
            self.record_particle(e, id);
        }
    }

    /// Maps particle `id` and its entity `e` to each other.
    fn record_particle(&mut self, e: Entity, id: ParticleId) {
        self.maps.particles.push((e, id));
        self.maps.particle.insert(e, id);
        self.maps.live.insert(e);
    }

    /// The rods of `entities` (their nodes must be in).
    fn add_rods(&mut self, world: &World, entities: &[Entity]) {
        for &e in entities {
            let Some(rod) = world.get::<Rod>(e) else {
                continue;
            };
            if self.maps.rod.contains_key(&e) {
                continue;
            }
            let nodes: Result<Vec<ParticleId>, Entity> = rod
                .nodes
                .iter()
                .map(|n| self.maps.particle.get(n).copied().ok_or(*n))
                .collect();
            match nodes {
                Ok(nodes) => {
                    let id = self.sim.add_rod(sim::Rod::new(nodes, rod.spec.clone()));
                    self.record_rod(world, e, id);
                }
                Err(node) => self.refuse(
                    e,
                    ErrorKind::MissingReference,
                    format!(
                        "rod {} node {} has no Particle; it is not simulated",
                        label(world, e),
                        label(world, node)
                    ),
                ),
            }
        }
    }

    /// Names rod `id` after its entity `e` and maps one to the other.
    fn record_rod(&mut self, world: &World, e: Entity, id: RodId) {
        let r = self.sim.rod_mut(id).expect("in the engine");
        r.label = label(world, e);
        r.user_data = e.to_bits();
        self.maps.rods.push((e, id));
        self.maps.rod.insert(e, id);
        let nodes = world
            .get::<Rod>(e)
            .map(|r| r.nodes.clone())
            .unwrap_or_default();
        self.maps.refer(e, nodes);
    }

    /// The cables of `entities`.
    fn add_cables(&mut self, world: &World, entities: &[Entity]) {
        for &e in entities {
            let Some(c) = world.get::<Cable>(e) else {
                continue;
            };
            if self.maps.cable.contains_key(&e) {
                continue;
            }
            match (
                self.point(world, e, "end a", &c.a),
                self.point(world, e, "end b", &c.b),
            ) {
                (Ok(a), Ok(b)) => {
                    let mut cable =
                        sim::Cable::new(a, b, spring(c.rest_length, c.stiffness, c.damping));
                    cable.motor = world.get::<CableActuator>(e).map(motor);
                    let id = self.sim.add_cable(cable);
                    self.record_cable(world, e, id);
                }
                (Err(m), _) | (_, Err(m)) => self.refuse(
                    e,
                    ErrorKind::MissingReference,
                    format!("cable {m}; it is not simulated"),
                ),
            }
        }
    }

    /// Names cable `id` after its entity `e` and maps one to the other.
    fn record_cable(&mut self, world: &World, e: Entity, id: CableId) {
        let cable = self.sim.cable_mut(id).expect("in the engine");
        cable.label = label(world, e);
        cable.user_data = e.to_bits();
        self.maps.cables.push((e, id));
        self.maps.cable.insert(e, id);
        let ends = world.get::<Cable>(e).map(|c| [c.a.entity(), c.b.entity()]);
        self.maps.refer(e, ends.into_iter().flatten());
    }

    /// The foils of `entities`.
    fn add_foils(&mut self, world: &World, entities: &[Entity]) {
        for &e in entities {
            let Some(f) = world.get::<Foil>(e) else {
                continue;
            };
            if self.maps.foil.contains_key(&e) {
                continue;
            }
            let corners: Result<Vec<Point>, String> = f
                .corners
                .iter()
                .enumerate()
                .map(|(k, c)| self.point(world, e, &format!("corner {}", k + 1), c))
                .collect();
            match corners {
                Ok(c) => {
                    let mut foil = sim::Foil::new([c[0], c[1], c[2]]);
                    foil.split_masses = f.split_masses;
                    foil.model = f.model;
                    let id = self.sim.add_foil(foil);
                    self.record_foil(world, e, id);
                }
                Err(m) => self.refuse(
                    e,
                    ErrorKind::MissingReference,
                    format!("foil {m}; it is not simulated"),
                ),
            }
        }
    }

    /// Names foil `id` after its entity `e` and maps one to the other.
    fn record_foil(&mut self, world: &World, e: Entity, id: FoilId) {
        let foil = self.sim.foil_mut(id).expect("in the engine");
        foil.label = label(world, e);
        foil.user_data = e.to_bits();
        self.maps.foils.push((e, id));
        self.maps.foil.insert(e, id);
        let corners = world.get::<Foil>(e).map(|f| f.corners.map(|c| c.entity()));
        self.maps.refer(e, corners.into_iter().flatten());
    }

    /// The tethers of `entities`.
    fn add_tethers(&mut self, world: &World, entities: &[Entity]) {
        for &e in entities {
            let Some(t) = world.get::<Tether>(e) else {
                continue;
            };
            if self.maps.tethers.iter().any(|b| b.0 == e) {
                continue;
            }
            let Some(anchor) = world.get::<GroundAnchor>(t.anchor) else {
                self.refuse(
                    e,
                    ErrorKind::MissingReference,
                    format!(
                        "tether {} names {}, which is not a GroundAnchor; it is not simulated",
                        label(world, e),
                        label(world, t.anchor)
                    ),
                );
                continue;
            };
            let via: Result<Vec<_>, _> = t
                .via
                .iter()
                .enumerate()
                .map(|(k, &p)| {
                    let what = format!("point {} of the line", k + 1);
                    self.point(world, e, &what, &Attachment::Particle(p))
                })
                .collect();
            match self
                .point(world, e, "end", &t.end)
                .and_then(|end| Ok((end, via?)))
            {
                Ok((end, via)) => {
                    let mut tether = sim::Tether::new(
                        to_core(anchor.position),
                        end,
                        spring(t.rest_length, t.stiffness, t.damping),
                        reel(t),
                    )
                    .through(via);
                    tether.drag = line_drag(t);
                    tether.reel_rate = t.reel_rate;
                    let id = self.sim.add_tether(tether);
                    self.record_tether(world, e, id);
                }
                Err(m) => self.refuse(
                    e,
                    ErrorKind::MissingReference,
                    format!("tether {m}; it is not simulated"),
                ),
            }
        }
    }

    /// Names tether `id` after its entity `e` and maps one to the other.
    fn record_tether(&mut self, world: &World, e: Entity, id: TetherId) {
        let tether = self.sim.tether_mut(id).expect("in the engine");
        tether.label = label(world, e);
        tether.user_data = e.to_bits();
        let t = world.get::<Tether>(e).expect("a tether");
        self.maps.tethers.push((e, id, t.anchor));
        let named = [t.anchor, t.end.entity()]
            .into_iter()
            .chain(t.via.iter().copied());
        self.maps.refer(e, named.collect::<Vec<_>>());
    }

    /// The obstacles of `entities`.
    fn add_obstacles(&mut self, world: &World, entities: &[Entity]) {
        for &e in entities {
            let (Some(o), Some(motion)) =
                (world.get::<Obstacle>(e), world.get::<ObstacleMotion>(e))
            else {
                continue;
            };
            let mut obstacle = sim::Obstacle::new(o.shape.clone(), motion.placement());
            obstacle.material.restitution = o.restitution;
            obstacle.material.friction = o.friction;
            obstacle.label = label(world, e);
            obstacle.user_data = e.to_bits();
            let id = self.sim.add_obstacle(obstacle);
            self.maps.obstacle.insert(e, id);
            self.maps.live.insert(e);
        }
    }

    /// The kites of `entities` (their parts must be in).
    fn add_kites(&mut self, world: &World, entities: &[Entity]) {
        for &e in entities {
            let Some(kite) = world.get::<Kite>(e) else {
                continue;
            };
            if self.maps.kites.iter().any(|k| k.0 == e) {
                continue;
            }
            match self.kite_parts(kite) {
                Ok(parts) => {
                    let id = self.sim.add_kite_parts(parts);
                    self.record_kite(world, e, id);
                }
                Err(part) => self.refuse(
                    e,
                    ErrorKind::MissingReference,
                    format!(
                        "kite {}: its part {} is not simulated; the kite is not measured",
                        label(world, e),
                        label(world, part)
                    ),
                ),
            }
        }
    }

    /// Marks kite `id` as its entity `e`'s and maps one to the other.
    fn record_kite(&mut self, world: &World, e: Entity, id: KiteId) {
        self.sim.kite_mut(id).expect("in the engine").user_data = e.to_bits();
        self.maps.kites.push((e, id));
        let kite = world.get::<Kite>(e).expect("a kite");
        let parts = kite
            .particles
            .iter()
            .chain(&kite.rods)
            .chain([&kite.tether])
            .chain(&kite.cables)
            .chain(&kite.foils)
            .copied()
            .collect::<Vec<_>>();
        self.maps.refer(e, parts);
    }

    /// Gives the entities of new cables and foils their engine handles.
    fn hand_out(&self, world: &mut World, cables: &[Entity], foils: &[Entity]) {
        for &e in cables {
            if let Some(mut handle) = world.get_mut::<CableHandle>(e) {
                handle.0 = self.maps.cable.get(&e).copied();
            }
        }
        for &e in foils {
            if let Some(mut handle) = world.get_mut::<FoilHandle>(e) {
                handle.0 = self.maps.foil.get(&e).copied();
            }
        }
    }

    /// Binds entities spawned from the engine's own elements to them
    /// (`crate::spawn_blueprint` and the kites' spawns: the engine added
    /// the structure, and its parts were spawned from what it returned).
    pub(crate) fn bind(&mut self, world: &mut World, parts: &[(Entity, ElementId)]) {
        let mut structures = StructureLabels::default();
        for &(e, element) in parts {
            match element {
                ElementId::Particle(id) => {
                    let particle = self.sim.particle_mut(id).expect("in the engine");
                    name_particle(world, e, particle, &mut structures);
                    self.record_particle(e, id);
                    let held = world.get::<Particle>(e).map(Held::of).unwrap_or_default();
                    if let Some(mut handle) = world.get_mut::<ParticleHandle>(e) {
                        *handle = ParticleHandle(Some(id), held);
                    }
                }
                ElementId::Rod(id) => self.record_rod(world, e, id),
                ElementId::Cable(id) => {
                    self.record_cable(world, e, id);
                    self.hand_out(world, &[e], &[]);
                }
                ElementId::Foil(id) => {
                    self.record_foil(world, e, id);
                    self.hand_out(world, &[], &[e]);
                }
                ElementId::Tether(id) => self.record_tether(world, e, id),
                ElementId::Kite(id) => self.record_kite(world, e, id),
                // (A spawned structure has neither.)
                ElementId::Obstacle(_) | ElementId::World => {}
            }
        }
    }

    /// A kite's parts as handles, or the first part that has none.
    fn kite_parts(&self, kite: &Kite) -> Result<KiteParts, Entity> {
        let m = &self.maps;
        let rod = |e: Entity| m.rod.get(&e).copied().ok_or(e);
        let particle = |e: Entity| m.particle.get(&e).copied().ok_or(e);
        let cable = |e: Entity| m.cable.get(&e).copied().ok_or(e);
        let tether = m
            .tethers
            .iter()
            .find(|t| t.0 == kite.tether)
            .map(|t| t.1)
            .ok_or(kite.tether)?;
        let driven = |cables: &[crate::kite::SteeredCable]| {
            cables
                .iter()
                .map(|s| {
                    Ok::<_, Entity>(SteeredCable {
                        cable: cable(s.cable)?,
                        gain: s.gain,
                        rest_length: s.rest_length,
                    })
                })
                .collect::<Result<Vec<_>, _>>()
        };
        Ok(KiteParts {
            name: kite.design.clone(),
            size: kite.size,
            spine: rod(kite.spine)?,
            spar: rod(kite.spar)?,
            rods: kite
                .rods
                .iter()
                .map(|&r| rod(r))
                .collect::<Result<_, _>>()?,
            particles: kite
                .particles
                .iter()
                .map(|&p| particle(p))
                .collect::<Result<_, _>>()?,
            cables: kite
                .cables
                .iter()
                .map(|&c| cable(c))
                .collect::<Result<_, _>>()?,
            cable_names: kite.cable_names.clone(),
            foils: kite
                .foils
                .iter()
                .map(|&f| m.foil.get(&f).copied().ok_or(f))
                .collect::<Result<_, _>>()?,
            tether,
            steering: driven(&kite.steering)?,
            stroke: kite.stroke,
            depower: driven(&kite.depower)?,
            depower_stroke: kite.depower_stroke,
            limits: kite.limits.clone(),
        })
    }
}

/// The label of the structure (the named parent) of each particle named in
/// a row, the last parent's kept: a kite's particles share one.
#[derive(Default)]
struct StructureLabels(Option<(Entity, Option<String>)>);

impl StructureLabels {
    /// The label of `e`'s named parent, if it has one.
    fn of(&mut self, world: &World, e: Entity) -> Option<String> {
        let parent = world.get::<ChildOf>(e)?.parent();
        match &self.0 {
            Some((last, label)) if *last == parent => label.clone(),
            _ => {
                let label = world.get::<Name>(parent).map(|_| label(world, parent));
                self.0 = Some((parent, label.clone()));
                label
            }
        }
    }
}

/// Names `particle` after its entity `e` (and its structure, the root).
fn name_particle(
    world: &World,
    e: Entity,
    particle: &mut sim::Particle,
    structures: &mut StructureLabels,
) {
    particle.label = label(world, e);
    particle.user_data = e.to_bits();
    particle.structure = structures.of(world, e);
}

fn line_drag(t: &Tether) -> airtens_physics::forces::line::LineDrag {
    airtens_physics::forces::line::LineDrag {
        diameter: t.diameter,
        drag_coefficient: t.drag_coefficient,
    }
}

fn spring(rest_length: f64, stiffness: f64, damping: f64) -> SpringParams {
    SpringParams {
        rest_length,
        stiffness,
        damping,
    }
}

fn motor(a: &CableActuator) -> CableMotor {
    CableMotor {
        limits: MotorLimits {
            max_speed: a.max_speed,
            min_length: a.min_length,
            max_length: a.max_length,
        },
        target_length: a.target_length,
    }
}

fn reel(t: &Tether) -> MotorLimits {
    MotorLimits {
        max_speed: t.max_reel_speed,
        min_length: t.min_length,
        max_length: t.max_length,
    }
}

/// The obstacles that moved or changed since the last tick.
type ChangedObstacles<'w, 's> = Query<
    'w,
    's,
    (Entity, Ref<'static, Obstacle>, &'static ObstacleMotion),
    Or<(Changed<Obstacle>, Changed<ObstacleMotion>)>,
>;

/// The particles changed since the last copy in (by the game, or by the
/// last copy out: [`WrittenBack`] tells them apart).
type ChangedParticles<'w, 's> =
    Query<'w, 's, (&'static mut ParticleHandle, Ref<'static, Particle>), Changed<Particle>>;

/// The cables changed since the last copy in.
type ChangedCables<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        Ref<'static, Cable>,
        Option<Ref<'static, CableActuator>>,
    ),
    Or<(Changed<Cable>, Changed<CableActuator>)>,
>;

/// Copies what the game changed since the last tick (Bevy's change
/// detection: a component written by the last copy out and not since is
/// left alone; the engine goes on from its own state), the kites' inputs
/// and the wind into the engine.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sync_in(
    mut engine: ResMut<PhysicsEngine>,
    wind: Res<Wind>,
    written: Res<WrittenBack>,
    ticks: bevy::ecs::system::SystemChangeTick,
    mut particles: ChangedParticles,
    rods: Query<(Entity, &Rod), Changed<Rod>>,
    cables: ChangedCables,
    foils: Query<(Entity, Ref<Foil>), Changed<Foil>>,
    tethers: Query<(Ref<Tether>, Option<Ref<TetherWinch>>)>,
    mut unwinched: RemovedComponents<TetherWinch>,
    anchors: Query<Ref<GroundAnchor>>,
    kites: Query<(&KiteSteering, &KiteFlight)>,
    obstacles: ChangedObstacles,
) {
    let by_game = |tick| written.by_game(tick, &ticks);
    let PhysicsEngine { sim, maps, .. } = &mut *engine;
    // Only the obstacles that moved or changed (the engine takes in only
    // those it hands out).
    for (e, o, motion) in &obstacles {
        let Some(&id) = maps.obstacle.get(&e) else {
            continue;
        };
        if let Some(r) = sim.obstacle_mut(id) {
            r.placement = motion.placement();
            r.material.restitution = o.restitution;
            r.material.friction = o.friction;
            if o.is_changed() {
                r.shape.clone_from(&o.shape);
            }
        }
    }
    // A state field is taken when the game wrote a value other than the
    // one the component held (a blueprint's part keeps a stale state, which
    // must not teleport it back); the parameters always are.
    for (mut handle, p) in &mut particles {
        if !by_game(p.last_changed()) {
            continue;
        }
        let handle = handle.bypass_change_detection();
        let held = handle.1;
        if let Some(r) = handle.0.and_then(|id| sim.particle_mut(id)) {
            r.mass = p.mass;
            if p.position != held.position {
                r.position = to_core(p.position);
            }
            if p.velocity != held.velocity {
                r.velocity = to_core(p.velocity);
            }
            if p.frozen != held.frozen {
                r.frozen = p.frozen;
            }
            r.external_force = to_core(p.external_force);
            r.radius = p.radius;
        }
        handle.1 = Held::of(&p);
    }
    for (e, rod) in &rods {
        if let Some(r) = maps.rod.get(&e).and_then(|&id| sim.rod_mut(id)) {
            r.spec.clone_from(&rod.spec);
        }
    }
    for (e, c, actuator) in &cables {
        let changed = by_game(c.last_changed())
            || actuator.as_ref().is_some_and(|a| by_game(a.last_changed()));
        if !changed {
            continue;
        }
        if let Some(r) = maps.cable.get(&e).and_then(|&id| sim.cable_mut(id)) {
            r.spring = spring(c.rest_length, c.stiffness, c.damping);
            r.motor = actuator.as_deref().map(motor);
        }
    }
    for (e, f) in &foils {
        if !by_game(f.last_changed()) {
            continue;
        }
        if let Some(r) = maps.foil.get(&e).and_then(|&id| sim.foil_mut(id)) {
            r.split_masses = f.split_masses;
            r.model = f.model;
        }
    }
    let unwinched: Vec<Entity> = unwinched.read().collect();
    for &(e, id, anchor) in &maps.tethers {
        let (Ok((t, winch)), Some(r)) = (tethers.get(e), sim.tether_mut(id)) else {
            continue;
        };
        if by_game(t.last_changed()) {
            r.spring = spring(t.rest_length, t.stiffness, t.damping);
            r.drag = line_drag(&t);
            r.reel_rate = t.reel_rate;
            r.reel = reel(&t);
        }
        match winch {
            // New: taken whole. Changed by the game: its set point and
            // machine (the drum's state is the engine's).
            Some(w) if w.is_added() || r.winch.is_none() => r.winch = Some(w.0),
            Some(w) if by_game(w.last_changed()) => {
                if let Some(running) = &mut r.winch {
                    running.torque = w.0.torque;
                    running.machine = w.0.machine;
                }
            }
            Some(_) => {}
            None if unwinched.contains(&e) => r.winch = None,
            None => {}
        }
        if let Ok(a) = anchors.get(anchor)
            && by_game(a.last_changed())
        {
            r.anchor = to_core(a.position);
            r.anchor_velocity = to_core(a.velocity);
        }
    }
    for &(e, id) in &maps.kites {
        if let (Ok((steering, state)), Some(k)) = (kites.get(e), sim.kite_mut(id)) {
            k.input = steering.input;
            k.depower = steering.depower;
            k.state = **state;
        }
    }
    engine.sync_wind(&wind);
}

/// Whether two turbulence specs give the same field (the intensity only
/// scales it).
fn same_field(a: &TurbulenceSpec, b: &TurbulenceSpec) -> bool {
    (a.height, a.grid, a.seed) == (b.height, b.grid, b.seed)
}

/// Whether two shears are the same bit for bit (a NaN one too, so that a
/// refused one is handed over, and reported, once).
fn identical(a: &Shear, b: &Shear) -> bool {
    let bits = |s: &Shear| match *s {
        Shear::Uniform => (0, 0, 0),
        Shear::PowerLaw {
            exponent,
            reference_height,
        } => (1, exponent.to_bits(), reference_height.to_bits()),
        Shear::LogLaw {
            roughness,
            reference_height,
        } => (2, roughness.to_bits(), reference_height.to_bits()),
    };
    bits(a) == bits(b)
}

impl PhysicsEngine {
    /// The wind resource into the engine's wind; turbulence generated when
    /// its spec changes (an error once if it cannot be).
    fn sync_wind(&mut self, wind: &Res<Wind>) {
        // The engine drops a turbulence it refused (a grid too small for a
        // kite) and says why once: keep it off until the spec changes.
        if let (Some((spec, _)), None) = (&self.turbulence, self.sim.wind().turbulence()) {
            self.failed_turbulence = Some(*spec);
            self.turbulence = None;
        }
        if wind.is_added() || wind.reseeds() != self.wind_reseeds {
            self.wind_reseeds = wind.reseeds();
            self.sim
                .set_wind(WindState::new(wind.spec(), wind.seed()).with_ramp_up(wind.ramp_up));
            // (A new wind state is uniform until it is given the shear.)
            self.given_shear = None;
        }
        let turbulence = match &wind.turbulence {
            None => {
                self.failed_turbulence = None;
                None
            }
            Some(spec) => match &self.turbulence {
                Some((have, field)) if same_field(have, spec) => Some((*spec, field.clone())),
                // Refused before: not again until any of it changes (compared
                // as printed, so that a NaN matches itself).
                _ if self
                    .failed_turbulence
                    .is_some_and(|f| format!("{f:?}") == format!("{spec:?}")) =>
                {
                    None
                }
                _ => match TurbulenceField::shared(spec) {
                    Ok(field) => {
                        info!(
                            "wind turbulence: {:?} cells ({:.0} MB) generated in {:.2} s",
                            spec.grid.cells,
                            field.size_bytes() as f64 / 1e6,
                            field.generation_seconds
                        );
                        Some((*spec, field))
                    }
                    Err(e) => {
                        self.failed_turbulence = Some(*spec);
                        let message = format!("{e}; the turbulence is off");
                        error!("{message}");
                        self.pending_errors.push(SimulationError {
                            kind: ErrorKind::InvalidWind,
                            entity: Entity::PLACEHOLDER,
                            time: self.sim.time(),
                            message,
                        });
                        None
                    }
                },
            },
        };
        self.turbulence = turbulence.clone();
        let w = self.sim.wind_mut();
        w.spec = wind.spec();
        w.ramp_up = wind.ramp_up;
        // Only a new shear is handed over: the engine checks it, says once
        // why it refused one and goes on uniform (until the shear changes).
        if !self.given_shear.is_some_and(|s| identical(&s, &wind.shear)) {
            self.given_shear = Some(wind.shear);
            w.shear = wind.shear;
        }
        w.gust = wind.gust;
        w.set_field(wind.field.as_ref().map(|f| f.0.clone()));
        let keep = turbulence.map(|(spec, field)| (spec.intensity, field));
        let same = match (w.turbulence(), &keep) {
            (Some((i, f)), Some((j, g))) => i == j && Arc::ptr_eq(f, g),
            (None, None) => true,
            _ => false,
        };
        if !same {
            w.set_turbulence(keep);
        }
    }
}
