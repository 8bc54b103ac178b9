//! The engine: a [`Simulation`] owns every element (particles, rods, cables,
//! foils, tethers, kites), the wind and the settings, and runs the whole step
//! on contiguous arrays: motors, forces, your [`ForceLaw`]s, the integrator
//! (implicit rods with the cables coupled in, or symplectic Euler), ground
//! and rod contacts, validation (a structure going non-finite is frozen and
//! named in an error), the kites' measures, and islands (structures far
//! apart stepped in parallel on a [`Parallel`] you pass in). No Bevy here:
//! the Bevy plugin maps entities to these handles and copies in and out.
//!
//! ```
//! use airtens_physics::Vector3;
//! use airtens_physics::design::{KiteDesign, KitePose};
//! use airtens_physics::sim::{Settings, Simulation};
//! use airtens_physics::wind::{WindSpec, WindState};
//!
//! let design = KiteDesign::load(concat!(
//!     env!("CARGO_MANIFEST_DIR"),
//!     "/../../assets/kites/reference.kite.ron"
//! ))
//! .unwrap();
//! let anchor = Vector3::zeros();
//! let kite = design
//!     .build(&KitePose::launch(&design, anchor, Vector3::x()), anchor)
//!     .unwrap();
//! let mut sim = Simulation::new(Settings { dt: 4e-3, ..Default::default() });
//! sim.set_wind(WindState::new(WindSpec::default(), 1).with_ramp_up(kite.wind_ramp));
//! let id = sim.add_kite(&kite);
//! sim.kite_mut(id).unwrap().input = 1.0;
//! sim.advance(250); // one second
//! let sample = sim.kite(id).unwrap().sample().unwrap();
//! assert!(sample.tether_tension > 0.0);
//! ```

mod buffers;
mod cable_coupling;
mod clock;
mod contacts;
mod elements;
mod equations;
mod events;
mod force_law;
mod ids;
mod islands;
mod kite;
mod layout;
pub mod margins;
mod parallel;
mod relayout;
mod settings;
#[cfg(feature = "internals")]
pub mod solvers;
#[cfg(not(feature = "internals"))]
pub(crate) mod solvers;
mod stable_step;
mod step_rule;
mod substep;
mod validate;

pub use elements::{
    Cable, CableId, CableMotor, Foil, FoilId, Obstacle, ObstacleId, Particle, ParticleId, Point,
    Rod, RodId, Tether, TetherId,
};
pub use equations::{Equations, ForceTerm, JACOBIAN_STEP};
pub use events::{
    ElementId, ErrorKind, Events, GroundContact, KiteCrash, ObstacleContact, RodContact,
    SimulationError, Warning,
};
pub use force_law::{ForceContext, ForceLaw, ForceLawId};
pub use ids::{Id, Slots};
pub use islands::{ISLAND_GAP, PARALLEL_MIN_WORK};
pub use kite::{CRASH_HOLD, FlightState, Kite, KiteId, KiteParts, KiteSample, SteeredCable, Touch};
pub use parallel::{Parallel, ScopedThreads, Serial};
pub use settings::{Integrator, Settings};
pub use stable_step::{ESTIMATE_EVERY, GROUND_REACH, GROUND_TRAVEL, StableLimit, StableStep};
pub use step_rule::{
    ACCURACY_CAP, EXPLICIT_FRACTION, HYSTERESIS, MAX_SUBSTEPS, STABLE_FRACTION, StepChoice,
    StepConditions, StepLimit, StepRule,
};

use crate::design::KiteBlueprint;
use crate::structure::blueprint::{Blueprint, BlueprintPoint};
use crate::wind::WindState;
use buffers::Buffers;
use islands::{IslandStep, Islands};
use layout::{Elements, compile};
use validate::Frozen;

/// The handles of a blueprint's elements, in blueprint order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BlueprintIds {
    /// Its free particles.
    pub particles: Vec<ParticleId>,
    /// Its rods.
    pub rods: Vec<RodId>,
    /// Each rod's nodes.
    pub rod_nodes: Vec<Vec<ParticleId>>,
    /// Its cables.
    pub cables: Vec<CableId>,
    /// Its foils.
    pub foils: Vec<FoilId>,
    /// Its tethers.
    pub tethers: Vec<TetherId>,
}

/// A tensegrity simulation: elements, wind, settings and the stepping state.
#[derive(Default)]
pub struct Simulation {
    settings: Settings,
    wind: WindState,
    elements: Elements,
    kites: Slots<Kite>,
    law_ids: Vec<ForceLawId>,
    laws: Vec<Box<dyn ForceLaw>>,
    next_law: u64,
    buffers: Buffers,
    dirty: bool,
    islands: Islands,
    events: Events,
    steps: u64,
    time: f64,
    /// Where the current `dt` took over (see [`Simulation::time`]).
    clock: clock::StepClock,
    /// The last stable-step estimate, when it was taken, and whether the
    /// next advance must take it again (the layout changed).
    stable: StableStep,
    stable_at: f64,
    stable_due: bool,
    /// The steps per tick [`Simulation::advance_by`] chose last.
    chosen_substeps: Option<u32>,
    islands_used: usize,
    /// Obstacles handed out to change since the last advance.
    touched_obstacles: Vec<ObstacleId>,
    /// Particles handed out to change since the last advance.
    touched_particles: Vec<ParticleId>,
    /// Obstacles were added or removed since the last advance.
    obstacles_changed: bool,
    /// Particles the last advance took in from their elements.
    particles_taken_in: usize,
    /// The first of the structures appended since the stable step was
    /// estimated (estimated on their own after the advance).
    fresh_groups: Option<usize>,
    /// Whether every addition or removal lays the world out again.
    lay_out_whole: bool,
    /// What was added and removed since the last layout.
    log: relayout::ChangeLog,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("time", &self.time)
            .field("particles", &self.elements.particles.len())
            .field("rods", &self.elements.rods.len())
            .field("cables", &self.elements.cables.len())
            .field("foils", &self.elements.foils.len())
            .field("tethers", &self.elements.tethers.len())
            .field("kites", &self.kites.len())
            .field("force_laws", &self.laws.len())
            .finish()
    }
}

macro_rules! element_access {
    ($kind:ident, $field:ident, $id:ty, $add:ident, $remove:ident, $get:ident, $get_mut:ident, $all:ident) => {
        element_access!(@shared $kind, $field, $id, $add, $remove, $get, $all, dirty);

        #[doc = concat!("The ", stringify!($kind), " to change its parameters or state between advances.")]
        pub fn $get_mut(&mut self, id: $id) -> Option<&mut $kind> {
            self.elements.$field.get_mut(id)
        }
    };
    // Everything but the mutable access (for a kind whose own says what
    // changed); an addition or a removal sets `$changed` (`dirty`: the
    // layout is compiled again).
    (@shared $kind:ident, $field:ident, $id:ty, $add:ident, $remove:ident, $get:ident, $all:ident, $changed:ident) => {
        #[doc = concat!("Adds a ", stringify!($kind), " (simulated from the next advance).")]
        pub fn $add(&mut self, mut element: $kind) -> $id {
            let id = self.elements.$field.insert(element.clone());
            if element.label.is_empty() {
                element.label = format!("{id:?}");
                *self.elements.$field.get_mut(id).expect("just added") = element;
            }
            self.$changed = true;
            self.log.note_added(ElementId::from(id));
            id
        }

        #[doc = concat!("Removes a ", stringify!($kind), ", returning it if it was there.")]
        pub fn $remove(&mut self, id: $id) -> Option<$kind> {
            let removed = self.elements.$field.remove(id);
            self.$changed |= removed.is_some();
            if removed.is_some() {
                self.log.note_removed(ElementId::from(id));
            }
            removed
        }

        #[doc = concat!("The ", stringify!($kind), ", if the handle is live.")]
        pub fn $get(&self, id: $id) -> Option<&$kind> {
            self.elements.$field.get(id)
        }

        #[doc = concat!("Every ", stringify!($kind), " in the order they were added.")]
        pub fn $all(&self) -> impl Iterator<Item = ($id, &$kind)> {
            self.elements.$field.iter()
        }
    };
}

impl Simulation {
    /// An empty simulation with these settings, in the default (steady) wind.
    pub fn new(settings: Settings) -> Self {
        Simulation {
            settings,
            ..Default::default()
        }
    }

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The settings, to change between advances.
    pub fn settings_mut(&mut self) -> &mut Settings {
        &mut self.settings
    }

    /// The wind.
    pub fn wind(&self) -> &WindState {
        &self.wind
    }

    /// The wind at `position` (m) in the last step, m/s: shear, turbulence
    /// and a field of your own included (what a foil whose centroid is
    /// there felt).
    pub fn wind_at(&self, position: &crate::Vector3) -> crate::Vector3 {
        self.wind.at(&self.wind.last_sample(), position, self.time)
    }

    /// The wind, to change between advances.
    pub fn wind_mut(&mut self) -> &mut WindState {
        &mut self.wind
    }

    /// Replaces the wind (its noise starts from its own seed).
    pub fn set_wind(&mut self, wind: WindState) {
        self.wind = wind;
    }

    /// Simulated time, s: the steps taken times the step, counted on from
    /// where it was when the step changed (step `k` after a change at step
    /// `k0`, time `t0`, is at `t0 + (k - k0) dt`; with one step throughout
    /// that is `k dt`, bit for bit).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The engine's estimate of its longest stable step and what sets it
    /// (see [`StableStep`]): taken at the end of an advance, again every
    /// [`ESTIMATE_EVERY`] simulated seconds, after elements were added or
    /// removed and when the integrator changed.
    pub fn stable_step(&self) -> StableStep {
        self.stable
    }

    /// [`Self::stable_step`]'s step, s (infinite when nothing limits it).
    pub fn stable_dt(&self) -> f64 {
        self.stable.step
    }

    /// Advances by `tick` seconds in the fewest steps `rule` allows at the
    /// engine's stable step (what the Bevy plugin's default step does each
    /// fixed tick), on `pool`; returns the choice. The steps per tick chosen
    /// last are kept while fewer would only just fit (see
    /// [`StepRule::choose`]).
    pub fn advance_by(&mut self, tick: f64, rule: &StepRule, pool: &dyn Parallel) -> StepChoice {
        let choice = rule.choose(tick, &StepConditions::of(self), self.chosen_substeps);
        self.chosen_substeps = Some(choice.substeps);
        self.settings.dt = choice.dt;
        self.advance_in(u64::from(choice.substeps), pool);
        choice
    }

    /// Islands the last advance used: 0 when it stepped the shared arrays.
    pub fn islands_used(&self) -> usize {
        self.islands_used
    }

    /// Particles laid out at the last advance (the ones being simulated).
    pub fn simulated_particles(&self) -> usize {
        self.buffers.len()
    }

    /// FNV-1a over every particle's position and velocity bits, sorted: two
    /// simulations have the same hash when their states are equal bit for
    /// bit (up to a collision), whatever order their particles were added in.
    pub fn state_hash(&self) -> u64 {
        let mut bits: Vec<[u64; 6]> = self
            .particles()
            .map(|(_, p)| {
                let (x, v) = (p.position, p.velocity);
                [x.x, x.y, x.z, v.x, v.y, v.z].map(f64::to_bits)
            })
            .collect();
        bits.sort_unstable();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for word in bits.iter().flatten() {
            for byte in word.to_le_bytes() {
                h ^= u64::from(byte);
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
        h
    }

    /// How many particles the last advance took in from their elements: all
    /// of them after the world was laid out whole, the new structures'
    /// after structures were added on their own (see
    /// [`Self::lay_out_whole_on_change`]), and those handed out by
    /// [`Self::particle_mut`] since the advance before (a particle handed
    /// out twice counts twice).
    pub fn particles_taken_in(&self) -> usize {
        self.particles_taken_in
    }

    /// What the last advance reported.
    pub fn events(&self) -> &Events {
        &self.events
    }

    element_access!(
        @shared Particle,
        particles,
        ParticleId,
        add_particle,
        remove_particle,
        particle,
        particles,
        dirty
    );

    /// The particle, to change its parameters or state between advances:
    /// the next advance takes it in again (and only the particles handed out
    /// here: the others go on from where the last advance left them).
    pub fn particle_mut(&mut self, id: ParticleId) -> Option<&mut Particle> {
        let p = self.elements.particles.get_mut(id)?;
        self.touched_particles.push(id);
        Some(p)
    }
    element_access!(Rod, rods, RodId, add_rod, remove_rod, rod, rod_mut, rods);
    element_access!(
        Cable,
        cables,
        CableId,
        add_cable,
        remove_cable,
        cable,
        cable_mut,
        cables
    );
    element_access!(
        Foil,
        foils,
        FoilId,
        add_foil,
        remove_foil,
        foil,
        foil_mut,
        foils
    );
    element_access!(
        Tether,
        tethers,
        TetherId,
        add_tether,
        remove_tether,
        tether,
        tether_mut,
        tethers
    );
    // An obstacle added or removed lays out only the obstacles again.
    element_access!(
        @shared Obstacle,
        obstacles,
        ObstacleId,
        add_obstacle,
        remove_obstacle,
        obstacle,
        obstacles,
        obstacles_changed
    );

    /// The obstacle, to move it or change its shape or surface between
    /// advances: the next advance takes it in again (and only the obstacles
    /// handed out here: a still obstacle left alone costs nothing).
    pub fn obstacle_mut(&mut self, id: ObstacleId) -> Option<&mut Obstacle> {
        let o = self.elements.obstacles.get_mut(id)?;
        self.touched_obstacles.push(id);
        Some(o)
    }

    /// Removes every element and kite (the wind, settings, clock and force
    /// laws stay).
    pub fn clear(&mut self) {
        let e = &mut self.elements;
        e.particles.clear();
        e.rods.clear();
        e.cables.clear();
        e.foils.clear();
        e.tethers.clear();
        e.obstacles.clear();
        self.kites.clear();
        self.dirty = true;
        self.log.whole = true;
    }

    /// Adds every element of `blueprint`. Each corner of a foil carries a
    /// third of the foil's sail mass (see [`Blueprint::corner_masses`]);
    /// labels are the blueprint's names, rod nodes `rod[i]`.
    pub fn add_blueprint(&mut self, blueprint: &Blueprint) -> BlueprintIds {
        let structure = Some(format!("'{}'", blueprint.name));
        let (extra_particle, extra_node) = blueprint.corner_masses();
        let mut ids = BlueprintIds::default();
        for (p, extra) in blueprint.particles.iter().zip(&extra_particle) {
            let mut particle = Particle::new(p.mass + extra, p.position)
                .with_radius(p.radius)
                .with_label(format!("'{}'", p.name));
            particle.structure = structure.clone();
            ids.particles.push(self.add_particle(particle));
        }
        for ((entry, nodes), extra) in blueprint.rods.iter().zip(&extra_node) {
            let m = entry.spec.mass / entry.spec.nodes as f64;
            let node_ids: Vec<ParticleId> = nodes
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    let mut node = Particle::new(m + extra[i], *x)
                        .with_radius(entry.spec.node_radius)
                        .with_label(format!("'{}[{i}]'", entry.name));
                    node.structure = structure.clone();
                    self.add_particle(node)
                })
                .collect();
            let mut rod = Rod::new(node_ids.clone(), entry.spec.clone());
            rod.label = format!("'{}'", entry.name);
            ids.rods.push(self.add_rod(rod));
            ids.rod_nodes.push(node_ids);
        }
        let point = |ids: &BlueprintIds, p: &BlueprintPoint| match *p {
            BlueprintPoint::Particle(i) => Point::Particle(ids.particles[i]),
            BlueprintPoint::OnRod { rod, fraction } => Point::OnRod {
                rod: ids.rods[rod],
                fraction,
            },
        };
        for (entry, ends, params) in &blueprint.cables {
            let mut cable = Cable::new(point(&ids, &ends[0]), point(&ids, &ends[1]), *params);
            cable.motor = entry.actuator.map(|limits| CableMotor {
                limits,
                target_length: params.rest_length,
            });
            cable.label = format!("'{}'", entry.name);
            let id = self.add_cable(cable);
            ids.cables.push(id);
        }
        for (entry, corners) in &blueprint.foils {
            let mut foil = Foil::new(corners.map(|c| point(&ids, &c)));
            foil.split_masses = entry.split_masses;
            foil.model = entry.model;
            foil.label = format!("'{}'", entry.name);
            let id = self.add_foil(foil);
            ids.foils.push(id);
        }
        for t in &blueprint.tethers {
            let entry = &t.entry;
            let via = t.via.iter().map(|&i| Point::Particle(ids.particles[i]));
            let mut tether =
                Tether::new(entry.anchor, point(&ids, &t.end), entry.spring, entry.reel)
                    .through(via.collect());
            tether.drag = entry.line.drag;
            tether.label = format!("'{}'", entry.name);
            let id = self.add_tether(tether);
            ids.tethers.push(id);
        }
        ids
    }

    /// Removes every element of a blueprint added with [`Self::add_blueprint`].
    pub fn remove_blueprint(&mut self, ids: &BlueprintIds) {
        for &p in ids.particles.iter().chain(ids.rod_nodes.iter().flatten()) {
            self.remove_particle(p);
        }
        for &r in &ids.rods {
            self.remove_rod(r);
        }
        for &c in &ids.cables {
            self.remove_cable(c);
        }
        for &f in &ids.foils {
            self.remove_foil(f);
        }
        for &t in &ids.tethers {
            self.remove_tether(t);
        }
    }

    /// Adds a built kite: its structure and the kite (steering, measures,
    /// flight state).
    pub fn add_kite(&mut self, kite: &KiteBlueprint) -> KiteId {
        self.add_kite_with_ids(kite).0
    }

    /// Adds a built kite and returns the kite and the handles of its
    /// structure's elements, in blueprint order (the Bevy plugin spawns an
    /// entity for each).
    pub fn add_kite_with_ids(&mut self, kite: &KiteBlueprint) -> (KiteId, BlueprintIds) {
        let ids = self.add_blueprint(&kite.blueprint);
        let driven = |plan: &crate::design::SteeringPlan| -> Vec<SteeredCable> {
            plan.cables
                .iter()
                .map(|&(index, gain, rest_length)| SteeredCable {
                    cable: ids.cables[index],
                    gain,
                    rest_length,
                })
                .collect()
        };
        let parts = KiteParts {
            name: kite.blueprint.name.clone(),
            size: kite.size,
            spine: ids.rods[kite.spine],
            spar: ids.rods[kite.spar],
            rods: ids.rods.clone(),
            // The kite without its line's points.
            particles: ids
                .particles
                .iter()
                .enumerate()
                .filter(|(i, _)| !kite.blueprint.tethers.iter().any(|t| t.via.contains(i)))
                .map(|(_, p)| p)
                .chain(ids.rod_nodes.iter().flatten())
                .copied()
                .collect(),
            cable_names: kite
                .blueprint
                .cables
                .iter()
                .map(|(c, _, _)| c.name.clone())
                .collect(),
            cables: ids.cables.clone(),
            foils: ids.foils.clone(),
            tether: ids.tethers[0],
            steering: driven(&kite.steering),
            stroke: kite.steering.stroke,
            depower: driven(&kite.depower),
            depower_stroke: kite.depower.stroke,
            limits: kite.limits.clone(),
        };
        (self.add_kite_parts(parts), ids)
    }

    /// Makes a kite of parts already added (the Bevy plugin does this for
    /// kites spawned as entities).
    pub fn add_kite_parts(&mut self, parts: KiteParts) -> KiteId {
        self.kites.insert(Kite::new(parts))
    }

    /// Follows the elements added and removed since the last layout in the
    /// arrays (see `relayout`), if they allow it: returns how many particles
    /// it laid out, or `None` when the world must be laid out whole.
    fn follow_changes(&mut self) -> Option<usize> {
        let log = std::mem::take(&mut self.log);
        if self.lay_out_whole || self.buffers.len() == 0 {
            return None;
        }
        let change = self.buffers.change_since_layout(&self.elements, &log)?;
        self.buffers.remove_groups(&change.removed_groups);
        if change.added.is_empty() {
            return Some(0);
        }
        let mut fresh = layout::compile_only(
            &self.elements,
            Some(&change.added),
            self.time,
            &mut self.events.errors,
        );
        fresh.load_particles(&self.elements.particles);
        fresh.load_elements(&self.elements, &self.settings);
        // The wind each new foil and line segment feels now (the step's own
        // refresh takes the last substep's).
        let wind = |x: &crate::Vector3| self.wind_at(x);
        for f in &mut fresh.foils {
            let centre = f
                .corners
                .iter()
                .map(|c| c.sample(&fresh.position))
                .sum::<crate::Vector3>()
                / 3.0;
            f.wind = wind(&centre);
        }
        for t in &mut fresh.tethers {
            let mut from = t.anchor;
            let points: Vec<crate::Vector3> =
                t.points().map(|p| p.sample(&fresh.position)).collect();
            for (w, to) in t.segment_winds.iter_mut().zip(points) {
                *w = wind(&((from + to) * 0.5));
                from = to;
            }
        }
        fresh.prepare_implicit();
        let count = fresh.len();
        let first_group = self.buffers.group_frozen.len();
        self.fresh_groups = Some(
            self.fresh_groups
                .map_or(first_group, |g| g.min(first_group)),
        );
        self.buffers.append(fresh);
        Some(count)
    }

    /// Lays the whole world out again at every addition or removal, as
    /// before the arrays followed changes (for comparisons: the
    /// trajectories are the same, bit for bit, when the changes come between
    /// advances that step nothing).
    pub fn lay_out_whole_on_change(&mut self, whole: bool) {
        self.lay_out_whole = whole;
    }

    /// Removes a kite and every one of its parts.
    pub fn remove_kite(&mut self, id: KiteId) -> Option<Kite> {
        let kite = self.kites.remove(id)?;
        let parts = kite.parts();
        for &p in &parts.particles {
            self.remove_particle(p);
        }
        for &r in &parts.rods {
            self.remove_rod(r);
        }
        for &c in &parts.cables {
            self.remove_cable(c);
        }
        for &f in &parts.foils {
            self.remove_foil(f);
        }
        self.remove_tether(parts.tether);
        Some(kite)
    }

    /// Removes a kite's steering and measures, leaving its parts simulated
    /// (as elements of their own).
    pub fn forget_kite(&mut self, id: KiteId) -> Option<Kite> {
        self.kites.remove(id)
    }

    /// The kite, if the handle is live.
    pub fn kite(&self, id: KiteId) -> Option<&Kite> {
        self.kites.get(id)
    }

    /// The kite, to set its input or flight state.
    pub fn kite_mut(&mut self, id: KiteId) -> Option<&mut Kite> {
        self.kites.get_mut(id)
    }

    /// Every kite in the order they were added.
    pub fn kites(&self) -> impl Iterator<Item = (KiteId, &Kite)> {
        self.kites.iter()
    }

    /// Registers a force law, applied in every substep after the built-in
    /// forces (see [`ForceLaw`]).
    pub fn add_force_law(&mut self, law: impl ForceLaw) -> ForceLawId {
        let id = ForceLawId(self.next_law);
        self.next_law += 1;
        self.law_ids.push(id);
        self.laws.push(Box::new(law));
        id
    }

    /// Removes a force law; false if it was not there.
    pub fn remove_force_law(&mut self, id: ForceLawId) -> bool {
        match self.law_ids.iter().position(|&l| l == id) {
            Some(k) => {
                self.law_ids.remove(k);
                self.laws.remove(k);
                true
            }
            None => false,
        }
    }

    /// Runs `steps` steps of `settings().dt` on the calling thread.
    pub fn advance(&mut self, steps: u64) -> &Events {
        self.advance_in(steps, &Serial)
    }

    /// Runs `steps` steps of `settings().dt`, splitting them into islands on
    /// `pool` when the structures allow it. The elements' parameters and
    /// state are read at the start and written back at the end; errors,
    /// contacts and crashes of the whole advance are in the returned events.
    /// With `steps == 0` nothing moves, but inputs are still checked and the
    /// kites measured.
    pub fn advance_in(&mut self, steps: u64, pool: &dyn Parallel) -> &Events {
        self.events.clear();
        self.take_in(steps, pool);
        self.step_advance(steps, pool);
        self.report_wind_failures();
        self.estimate_stable_step();
        let elements = &mut self.elements;
        self.islands
            .for_each_holder(&mut self.buffers, |b, _| b.store(elements));
        self.measure_advance(pool);
        &self.events
    }

    /// Takes in what changed since the last advance of `steps` steps: the
    /// layout, the obstacles, the kites' steering, the particles handed
    /// out, the elements' parameters and the settings, each checked (each
    /// island's parameters read on a thread of `pool`).
    fn take_in(&mut self, steps: u64, pool: &dyn Parallel) {
        let mut compiled = false;
        let mut new_particles = 0;
        if self.dirty {
            self.dirty = false;
            self.islands.release(&mut self.buffers);
            match self.follow_changes() {
                Some(added) => new_particles = added,
                None => {
                    compiled = true;
                    self.obstacles_changed = false;
                    self.stable_due = true;
                    self.buffers = compile(&self.elements, self.time, &mut self.events.errors);
                }
            }
        }
        if self.obstacles_changed {
            // Obstacles are not part of the structures' layout: only theirs.
            self.obstacles_changed = false;
            (self.buffers.obstacles, self.buffers.obstacle_index) =
                layout::lay_out_obstacles(&self.elements, self.time, &mut self.events.errors);
        }
        if self.buffers.integrator != self.settings.integrator {
            self.stable_due = true;
        }
        for (_, kite) in self.kites.iter() {
            kite.steer(&mut self.elements);
        }
        if compiled {
            self.buffers.load_particles(&self.elements.particles);
            self.particles_taken_in = self.buffers.len();
        } else {
            // The arrays hold what the last advance stored; only the
            // particles handed out since may differ.
            self.particles_taken_in = new_particles
                + self.islands.load_touched_particles(
                    &mut self.buffers,
                    &self.elements.particles,
                    &self.touched_particles,
                );
        }
        self.touched_particles.clear();
        let mut given = Vec::new();
        self.islands
            .for_each_holder(&mut self.buffers, |b, first_group| {
                if !b.given_finite() {
                    given.extend(b.freeze_groups().into_iter().map(|mut f| {
                        f.group += first_group;
                        f
                    }));
                }
            });
        for f in given {
            self.report_frozen(
                f,
                self.time,
                ErrorKind::GivenNonFinite,
                "was given a non-finite state",
            );
        }
        self.buffers.load_settings(&self.settings);
        let (elements, settings) = (&self.elements, &self.settings);
        self.islands.each_holder_in(&mut self.buffers, pool, &|b| {
            b.load_elements(elements, settings)
        });
        self.refuse_bad_winches();
        self.refresh_obstacles();
        let sweep = self.settings.dt * steps as f64;
        for o in self.buffers.obstacles.iter_mut().filter(|o| o.moving) {
            let p = &o.placement;
            // Its box over the advance: grown by how far it moves, and by
            // its spin's reach for a rotating one (no box then).
            o.bounds = if p.angular_velocity == crate::Vector3::zeros() {
                p.world_bounds(&o.shape, p.velocity.norm() * sweep)
            } else {
                None
            };
        }
        if !self.wind.is_uniform() {
            self.check_wind();
        }
    }

    /// Runs the advance's steps: in islands on `pool` if they allow it,
    /// else in the shared arrays.
    fn step_advance(&mut self, steps: u64, pool: &dyn Parallel) {
        let dt = self.settings.dt;
        self.clock.take(dt, self.steps, self.time);
        let mut frozen = Vec::new();
        self.islands_used = if steps > 0 {
            self.islands.run(
                &mut self.buffers,
                &mut self.wind,
                IslandStep {
                    steps,
                    first_step: self.steps,
                    clock: self.clock,
                    settings: &self.settings,
                    laws: &self.laws,
                    pool,
                },
                &mut self.events,
                &mut frozen,
            )
        } else {
            0
        };
        if self.islands_used > 0 {
            self.steps += steps;
            self.time = self.clock.time_at(self.steps);
            for (f, time) in frozen {
                self.report_frozen(f, time, ErrorKind::BecameNonFinite, "became non-finite");
            }
        } else {
            for _ in 0..steps {
                let sample = self.wind.step(dt);
                let air = self.wind.air(sample, self.time);
                self.buffers
                    .substep(&air, &self.settings, &self.laws, &mut self.events);
                if !self.buffers.all_finite() {
                    for f in self.buffers.freeze_groups() {
                        self.report_frozen(
                            f,
                            self.time,
                            ErrorKind::BecameNonFinite,
                            "became non-finite",
                        );
                    }
                }
                self.steps += 1;
                self.time = self.clock.time_at(self.steps);
            }
        }
    }

    /// Estimates the stable step again when it is due, or for the
    /// structures appended since the last estimate.
    fn estimate_stable_step(&mut self) {
        let since = self.time - self.stable_at;
        let fresh_groups = self.fresh_groups.take();
        if self.stable_due || since >= ESTIMATE_EVERY || since.is_nan() {
            let (ground, mut stable) = (self.settings.ground, StableStep::default());
            self.islands.for_each_holder(&mut self.buffers, |b, _| {
                stable = stable.min(b.stable_step(ground));
            });
            self.stable = stable;
            self.stable_at = self.time;
            self.stable_due = false;
        } else if let Some(g) = fresh_groups {
            // Structures appended since: the others' estimate stands.
            self.islands.release(&mut self.buffers);
            let fresh = self.buffers.take_groups_from(g);
            self.stable = self.stable.min(fresh.stable_step(self.settings.ground));
            self.buffers.append(fresh);
        }
    }

    /// Measures every kite after an advance (its sample, state and crash),
    /// in runs of kites on the threads of `pool` when there are many; the
    /// crashes in the kites' order either way.
    fn measure_advance(&mut self, pool: &dyn Parallel) {
        let mean_wind = self.wind.spec.mean();
        let (elements, time, wind) = (&self.elements, self.time, &self.wind);
        let sample = wind.last_sample();
        let wind_at = |p: &crate::Vector3| wind.at(&sample, p, time);
        let Events {
            ground_contacts,
            obstacle_contacts,
            crashes,
            ..
        } = &mut self.events;
        let touching = kite::Touching::new(ground_contacts, obstacle_contacts);
        let threads = pool
            .threads()
            .min(self.kites.len() / islands::SHARE_PER_THREAD);
        if threads < 2 {
            self.kites.for_each_mut(|id, kite| {
                let crash = kite.measure(id, elements, time, &mean_wind, &wind_at, &touching);
                crashes.extend(crash);
            });
            return;
        }
        let mut kites = self.kites.values_mut();
        let per = kites.len().div_ceil(threads);
        let mut found: Vec<Vec<KiteCrash>> = vec![Vec::new(); threads];
        let runs = kites.chunks_mut(per).zip(&mut found).map(|(run, found)| {
            let (touching, wind_at, mean_wind) = (&touching, &wind_at, &mean_wind);
            move || {
                for (id, kite) in run.iter_mut() {
                    found.extend(kite.measure(*id, elements, time, mean_wind, wind_at, touching));
                }
            }
        });
        parallel::run_each(pool, runs);
        crashes.extend(found.into_iter().flatten());
    }

    /// A copy of the elements, kites, wind, settings and clock, without the
    /// force laws (they are not cloneable) and without the stepping state
    /// (laid out again at its first use): for analyses and what-ifs that
    /// must not touch this simulation. Handles stay valid in the copy.
    pub fn snapshot(&self) -> Simulation {
        Simulation {
            settings: self.settings.clone(),
            wind: self.wind.clone(),
            elements: self.elements.clone(),
            kites: self.kites.clone(),
            dirty: true,
            steps: self.steps,
            time: self.time,
            clock: self.clock,
            ..Default::default()
        }
    }

    /// Takes in the obstacles handed out by [`Simulation::obstacle_mut`]
    /// since the last advance (their placement, material and shape): one
    /// that became unusable is left out with an error (once: it is taken
    /// back when it is fixed).
    /// Takes a winch whose machine is not physical off its tether (the line
    /// then holds its length), saying why once: the next store writes the
    /// tether back without it.
    fn refuse_bad_winches(&mut self) {
        let (elements, events, time) = (&self.elements, &mut self.events, self.time);
        self.islands.for_each_holder(&mut self.buffers, |b, _| {
            for t in &mut b.tethers {
                let Some(why) = t.winch.as_ref().and_then(|w| w.machine.problem()) else {
                    continue;
                };
                t.winch = None;
                let label = elements.tethers.get(t.id).map_or("", |e| e.label.as_str());
                events.errors.push(SimulationError {
                    kind: ErrorKind::InvalidTether,
                    element: ElementId::Tether(t.id),
                    time,
                    message: format!("tether '{label}': {why}; its winch is off"),
                });
            }
        });
    }

    fn refresh_obstacles(&mut self) {
        let mut touched = std::mem::take(&mut self.touched_obstacles);
        // A moving obstacle's copy moves with the steps: every advance
        // starts it from its element again (as the islands' copies do).
        touched.extend(
            self.buffers
                .obstacles
                .iter()
                .filter(|o| o.moving && o.active)
                .map(|o| o.id),
        );
        // (Live handles of one kind have distinct indices.)
        touched.sort_unstable_by_key(|id| id.index());
        touched.dedup();
        for id in touched.drain(..) {
            let (b, e) = (&mut self.buffers, &self.elements);
            let (Some(&k), Some(from)) = (b.obstacle_index.get(&id), e.obstacles.get(id)) else {
                continue;
            };
            let o = &mut b.obstacles[k];
            match layout::obstacle_problem(from) {
                None => {
                    o.active = true;
                    o.take(from);
                }
                Some(why) => {
                    if o.active {
                        self.events.errors.push(SimulationError {
                            kind: ErrorKind::InvalidObstacle,
                            element: ElementId::Obstacle(id),
                            time: self.time,
                            message: format!(
                                "obstacle {}: {why}; it is left out until it is fixed",
                                from.label
                            ),
                        });
                    }
                    o.active = false;
                }
            }
        }
        self.touched_obstacles = touched;
    }

    /// Measures every kite where its particles are now (after the
    /// particles were placed by hand, as the trim does), with no contacts.
    pub(crate) fn measure_kites(&mut self) {
        let mean_wind = self.wind.spec.mean();
        let (elements, time) = (&self.elements, self.time);
        let mean = self.wind.mean_part();
        let sample = mean.mean_sample();
        let wind_at = |p: &crate::Vector3| mean.at(&sample, p, time);
        self.kites.for_each_mut(|id, kite| {
            let touching = kite::Touching::default();
            kite.measure(id, elements, time, &mean_wind, &wind_at, &touching);
        });
    }

    /// Refuses a wind that cannot be used, with an error naming it: bad
    /// shear or turbulence parameters (the shear becomes uniform, the
    /// turbulence is removed), or a turbulence grid less than twice as wide
    /// or as high as a structure (the kite would meet the same eddy at both
    /// tips; the turbulence is removed).
    fn check_wind(&mut self) {
        let refuse = |events: &mut Events, time: f64, message: String| {
            events.errors.push(SimulationError {
                kind: ErrorKind::InvalidWind,
                element: ElementId::World,
                time,
                message,
            });
        };
        if let Err(e) = self.wind.shear.validate() {
            refuse(
                &mut self.events,
                self.time,
                format!("{e}; the wind is uniform with height instead"),
            );
            self.wind.shear = crate::wind::Shear::Uniform;
        }
        let Some((intensity, field)) = self.wind.turbulence().cloned() else {
            return;
        };
        let mut spec = *field.spec();
        spec.intensity = intensity;
        if let Err(e) = spec.validate() {
            refuse(
                &mut self.events,
                self.time,
                format!("{e}; the turbulence is off"),
            );
            self.wind.set_turbulence(None);
            return;
        }
        let across = self.wind.spec.direction.cross(&crate::Vector3::y());
        let across = across
            .try_normalize(1e-12)
            .unwrap_or_else(crate::Vector3::z);
        let [_, width, height] = spec.grid.extent();
        let mut too_small = None;
        self.islands.for_each_holder(&mut self.buffers, |b, _| {
            for g in 0..b.group_start.len().saturating_sub(1) {
                if too_small.is_some() {
                    return;
                }
                let range = b.group_start[g]..b.group_start[g + 1];
                let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                for x in &b.position[range] {
                    let c = [x.dot(&across), x.y];
                    for k in 0..2 {
                        lo[k] = lo[k].min(c[k]);
                        hi[k] = hi[k].max(c[k]);
                    }
                }
                let size = [hi[0] - lo[0], hi[1] - lo[1]];
                if size[0] > 0.5 * width || size[1] > 0.5 * height {
                    too_small = Some((b.group_names[g].clone(), size));
                }
            }
        });
        if let Some((name, size)) = too_small {
            refuse(
                &mut self.events,
                self.time,
                format!(
                    "the wind's turbulence grid ({width} m across, {height} m up) is too small \
                     for {name} ({:.1} m across, {:.1} m up): it must be at least twice as wide \
                     and as high; the turbulence is off",
                    size[0], size[1]
                ),
            );
            self.wind.set_turbulence(None);
        }
    }

    /// Names the wind in an error for each foil that felt a non-finite one
    /// (its structure was frozen with it).
    fn report_wind_failures(&mut self) {
        for (foil, at, wind, time) in std::mem::take(&mut self.buffers.wind_failures) {
            let label = self
                .elements
                .foils
                .get(foil)
                .map_or(format!("{foil:?}"), |f| f.label.clone());
            self.events.errors.push(SimulationError {
                kind: ErrorKind::NonFiniteWind,
                element: ElementId::Foil(foil),
                time,
                message: format!(
                    "the wind gave a non-finite velocity ({:?}, {:?}, {:?}) m/s at ({:.2}, {:.2}, \
                     {:.2}) m for foil {label} at t = {time:.4} s; its structure is frozen \
                     (check the wind field)",
                    wind.x, wind.y, wind.z, at.x, at.y, at.z
                ),
            });
        }
    }

    /// Names a frozen structure in an error.
    fn report_frozen(&mut self, frozen: Frozen, time: f64, kind: ErrorKind, what: &str) {
        let label = self
            .elements
            .particles
            .get(frozen.particle)
            .map_or(format!("{:?}", frozen.particle), |p| p.label.clone());
        let message = format!(
            "{}: particle {label} {what} at t = {time:.4} s; froze its {} particles \
             (check stiffness, time step and inputs)",
            self.buffers.group_names[frozen.group], frozen.count
        );
        self.events.errors.push(SimulationError {
            kind,
            element: ElementId::Particle(frozen.particle),
            time,
            message,
        });
    }
}
