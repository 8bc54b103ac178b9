//! From the elements to the arrays and back: the layout is compiled when
//! elements were added or removed (every element checked, each problem an
//! error naming it); each advance copies the elements' parameters and state
//! into the arrays, and afterwards the state and outputs back.

use super::buffers::{Buffers, CableRuntime, FoilRuntime, RodRuntime, TetherRuntime};
use super::elements::{
    Cable, CableId, Foil, FoilId, Particle, ParticleId, Point, Rod, RodId, Tether, TetherId,
};
use super::events::{ElementId, ErrorKind, SimulationError};
use super::ids::{Id, Slots};
use super::relayout::Added;
use super::settings::{Integrator, Settings};
use crate::Vector3;
use crate::sim::solvers::chain::ChainSolver;
use crate::sim::solvers::implicit::RodSolver;
use crate::sim::solvers::integrator::StabilityBound;
use crate::structure::attachment::AttachPoint;
use std::collections::HashMap;

/// Every element of a simulation, by kind.
#[derive(Clone, Debug, Default)]
pub(crate) struct Elements {
    pub particles: Slots<Particle>,
    pub rods: Slots<Rod>,
    pub cables: Slots<Cable>,
    pub foils: Slots<Foil>,
    pub tethers: Slots<Tether>,
    pub obstacles: Slots<super::elements::Obstacle>,
}

/// An element that cannot be simulated: why, as an error at `time`.
fn refuse(
    errors: &mut Vec<SimulationError>,
    time: f64,
    kind: ErrorKind,
    element: ElementId,
    message: String,
) {
    errors.push(SimulationError {
        kind,
        element,
        time,
        message,
    });
}

/// Compiles the elements into arrays: rod nodes first (each rod
/// contiguous), then the free particles, all grouped into structures
/// (particles joined by any element) stored one after the other. Elements
/// that cannot be simulated are left out with an error each.
pub(crate) fn compile(e: &Elements, time: f64, errors: &mut Vec<SimulationError>) -> Buffers {
    compile_only(e, None, time, errors)
}

/// The elements of one kind to lay out, in the order they were added: all
/// of them, or those of `only` that exist.
fn chosen<'a, T>(slots: &'a Slots<T>, only: Option<&[Id<T>]>) -> Vec<(Id<T>, &'a T)> {
    match only {
        None => slots.iter().collect(),
        Some(ids) => ids
            .iter()
            .filter_map(|&id| Some((id, slots.get(id)?)))
            .collect(),
    }
}

/// The particles laid out so far, in order, and where each one is.
#[derive(Default)]
struct Placed {
    ids: Vec<ParticleId>,
    index: HashMap<ParticleId, usize>,
    /// Each laid-out rod's place among the rods and its first node's index.
    rod_index: HashMap<RodId, (usize, usize)>,
}

/// [`compile`] for the elements in `only` (all when `None`), which must
/// name no particle or rod outside it; obstacles are laid out only for the
/// whole world. The structures of `only` are laid out exactly as a
/// [`compile`] of the world would lay them out after the others.
pub(crate) fn compile_only(
    e: &Elements,
    only: Option<&Added>,
    time: f64,
    errors: &mut Vec<SimulationError>,
) -> Buffers {
    let errors_before = errors.len();
    let mut placed = Placed {
        ids: Vec::with_capacity(e.particles.len()),
        ..Default::default()
    };
    let mut rods = lay_out_rods(
        e,
        chosen(&e.rods, only.map(|a| &a.rods[..])),
        &mut placed,
        time,
        errors,
    );
    // Rod nodes come first: a particle index below this is a rod's node.
    let rod_nodes = placed.ids.len();
    for (p, _) in chosen(&e.particles, only.map(|a| &a.particles[..])) {
        if let std::collections::hash_map::Entry::Vacant(slot) = placed.index.entry(p) {
            slot.insert(placed.ids.len());
            placed.ids.push(p);
        }
    }
    let points = Resolver { e, placed: &placed };
    let mut cables = lay_out_cables(
        &points,
        chosen(&e.cables, only.map(|a| &a.cables[..])),
        time,
        errors,
    );
    let mut foils = lay_out_foils(
        &points,
        chosen(&e.foils, only.map(|a| &a.foils[..])),
        time,
        errors,
    );
    let mut tethers = lay_out_tethers(
        &points,
        chosen(&e.tethers, only.map(|a| &a.tethers[..])),
        rod_nodes,
        time,
        errors,
    );
    let Placed { ids, .. } = placed;

    let n = ids.len();
    let (group, roots) = structures(n, &rods, &cables, &foils, &tethers);
    let group_names = roots
        .iter()
        .map(|&root| {
            let p = e
                .particles
                .get(ids[root])
                .expect("a laid-out particle exists");
            match &p.structure {
                Some(s) => format!("structure {s}"),
                None => format!("structure of particle {}", p.label),
            }
        })
        .collect::<Vec<_>>();
    let groups = roots.len();
    let (ids, group) =
        structure_major(ids, group, &mut rods, &mut cables, &mut foils, &mut tethers);
    let mut group_start = vec![0; groups + 1];
    for &g in &group {
        group_start[g + 1] += 1;
    }
    for g in 0..groups {
        group_start[g + 1] += group_start[g];
    }
    let mut rod_of = vec![usize::MAX; n];
    for (k, r) in rods.iter().enumerate() {
        rod_of[r.first..r.first + r.count].fill(k);
    }
    let (obstacles, obstacle_index) = match only {
        None => lay_out_obstacles(e, time, errors),
        Some(_) => Default::default(),
    };
    let zeros = vec![Vector3::zeros(); n];
    let mut slot_to_index = vec![
        usize::MAX;
        ids.iter()
            .map(|p| p.index() as usize + 1)
            .max()
            .unwrap_or(0)
    ];
    for (i, p) in ids.iter().enumerate() {
        slot_to_index[p.index() as usize] = i;
    }
    Buffers {
        slot_to_index,
        user_data: ids
            .iter()
            .map(|&p| e.particles.get(p).map_or(0, |p| p.user_data))
            .collect(),
        ids,
        position: zeros.clone(),
        velocity: zeros.clone(),
        force: zeros.clone(),
        external: zeros.clone(),
        tick_start_position: zeros.clone(),
        dv: zeros,
        mass: vec![0.0; n],
        inv_mass: vec![0.0; n],
        radius: vec![0.0; n],
        pinned: vec![false; n],
        group,
        group_start,
        group_names,
        group_frozen: vec![false; groups],
        free: {
            let on_lines: std::collections::HashSet<usize> = tethers
                .iter()
                .flat_map(|t| t.chain_nodes.iter().copied())
                .collect();
            (0..n)
                .filter(|&i| rod_of[i] == usize::MAX && !on_lines.contains(&i))
                .collect()
        },
        rod_of,
        coupling: vec![Default::default(); n],
        coupling_age: u32::MAX,
        rods,
        cables,
        foils,
        tethers,
        obstacles,
        obstacle_index,
        refused: errors.len() > errors_before,
        ..Default::default()
    }
}

/// Why `rod` cannot be simulated, if it cannot: too few nodes, a node count
/// its spec does not say, a node that is not a particle, already another
/// rod's or listed twice, or a spec out of range.
fn rod_problem(
    e: &Elements,
    rod: &Rod,
    index: &HashMap<ParticleId, usize>,
) -> Option<(ErrorKind, String)> {
    let nodes = rod.nodes();
    if nodes.len() < 3 {
        Some((
            ErrorKind::InvalidRod,
            format!("has {} nodes, needs at least 3", nodes.len()),
        ))
    } else if nodes.len() != rod.spec.nodes {
        Some((
            ErrorKind::InvalidRod,
            format!(
                "lists {} nodes but its spec says N = {}",
                nodes.len(),
                rod.spec.nodes
            ),
        ))
    } else if let Some(bad) = nodes.iter().find(|&&n| !e.particles.contains(n)) {
        Some((
            ErrorKind::MissingReference,
            format!("node {bad:?} is not a particle of the simulation"),
        ))
    } else if let Some(taken) = nodes.iter().find(|n| index.contains_key(*n)) {
        Some((
            ErrorKind::InvalidRod,
            format!(
                "node {} already belongs to another rod",
                e.particles.get(*taken).map_or("?", |p| &p.label)
            ),
        ))
    } else if nodes
        .iter()
        .enumerate()
        .any(|(k, n)| nodes[..k].contains(n))
    {
        Some((ErrorKind::InvalidRod, "lists a node twice".to_owned()))
    } else {
        rod.spec
            .validate(&rod.label)
            .err()
            .map(|e| (ErrorKind::InvalidRod, e.detail()))
    }
}

/// Lays out the rods that can be simulated, each rod's nodes contiguous
/// in `placed`; each one that cannot is refused.
fn lay_out_rods(
    e: &Elements,
    chosen: Vec<(RodId, &Rod)>,
    placed: &mut Placed,
    time: f64,
    errors: &mut Vec<SimulationError>,
) -> Vec<RodRuntime> {
    let mut rods = Vec::new();
    for (rod_id, rod) in chosen {
        if let Some((kind, problem)) = rod_problem(e, rod, &placed.index) {
            refuse(
                errors,
                time,
                kind,
                ElementId::Rod(rod_id),
                format!("rod {} {problem}; it is not simulated", rod.label),
            );
            continue;
        }
        let nodes = rod.nodes();
        let first = placed.ids.len();
        for &node in nodes {
            placed.index.insert(node, placed.ids.len());
            placed.ids.push(node);
        }
        placed.rod_index.insert(rod_id, (rods.len(), first));
        rods.push(RodRuntime {
            id: rod_id,
            first,
            count: nodes.len(),
            constants: rod.spec.constants(),
            solver: RodSolver::new(nodes.len()),
        });
    }
    rods
}

/// Turns an element's [`Point`]s into places in the arrays laid out so far.
struct Resolver<'a> {
    e: &'a Elements,
    placed: &'a Placed,
}

impl Resolver<'_> {
    /// Where `point` (the `what` of element `owner`) is, or why it is not.
    fn resolve(
        &self,
        owner: &str,
        what: &str,
        point: &Point,
    ) -> Result<AttachPoint, (ErrorKind, String)> {
        match *point {
            Point::Particle(p) => self
                .placed
                .index
                .get(&p)
                .map(|&i| AttachPoint::on(i))
                .ok_or_else(|| {
                    (
                        ErrorKind::MissingReference,
                        format!(
                            "{what} of {owner} names particle {p:?}, which is not in the simulation"
                        ),
                    )
                }),
            Point::OnRod { rod, fraction } => {
                let Some(&(_, first)) = self.placed.rod_index.get(&rod) else {
                    let name = self
                        .e
                        .rods
                        .get(rod)
                        .map_or(format!("{rod:?}"), |r| r.label.clone());
                    return Err((
                        ErrorKind::MissingReference,
                        format!("{what} of {owner} names rod {name}, which is not simulated"),
                    ));
                };
                if !(0.0..=1.0).contains(&fraction) {
                    return Err((
                        ErrorKind::OutOfRange,
                        format!("{what} of {owner}: rod fraction {fraction} is outside [0, 1]"),
                    ));
                }
                let spec = &self.e.rods.get(rod).expect("a simulated rod exists").spec;
                let (i, j, w) = spec.point_at(fraction);
                Ok(AttachPoint {
                    i: first + i,
                    j: first + j,
                    w,
                })
            }
        }
    }
}

/// Lays out the cables whose ends resolve to two different points.
fn lay_out_cables(
    points: &Resolver,
    chosen: Vec<(CableId, &Cable)>,
    time: f64,
    errors: &mut Vec<SimulationError>,
) -> Vec<CableRuntime> {
    let mut cables = Vec::new();
    for (id, c) in chosen {
        let [a, b] = c.ends();
        let element = ElementId::Cable(id);
        match (
            points.resolve(&c.label, "end a", &a),
            points.resolve(&c.label, "end b", &b),
        ) {
            (Ok(a), Ok(b)) if a == b => refuse(
                errors,
                time,
                ErrorKind::RepeatedPoint,
                element,
                format!(
                    "cable {} has both ends on the same point; it is not simulated",
                    c.label
                ),
            ),
            (Ok(a), Ok(b)) => cables.push(CableRuntime {
                id,
                ends: [a, b],
                params: c.spring,
                motor: None,
                tension: 0.0,
                length: 0.0,
            }),
            (Err((kind, m)), _) | (_, Err((kind, m))) => refuse(
                errors,
                time,
                kind,
                element,
                format!("cable {m}; it is not simulated"),
            ),
        }
    }
    cables
}

/// Lays out the foils whose three corners resolve to three different points.
fn lay_out_foils(
    points: &Resolver,
    chosen: Vec<(FoilId, &Foil)>,
    time: f64,
    errors: &mut Vec<SimulationError>,
) -> Vec<FoilRuntime> {
    let mut foils = Vec::new();
    for (id, f) in chosen {
        let corners: Result<Vec<AttachPoint>, _> = f
            .corners()
            .iter()
            .enumerate()
            .map(|(k, c)| points.resolve(&f.label, &format!("corner {}", k + 1), c))
            .collect();
        let element = ElementId::Foil(id);
        match corners {
            Ok(c) if c[0] == c[1] || c[1] == c[2] || c[0] == c[2] => refuse(
                errors,
                time,
                ErrorKind::RepeatedPoint,
                element,
                format!(
                    "foil {} names the same corner twice; it is not simulated",
                    f.label
                ),
            ),
            Ok(c) => foils.push(FoilRuntime {
                id,
                corners: [c[0], c[1], c[2]],
                split_masses: f.split_masses,
                model: f.model,
                aero: None,
                wind: Vector3::zeros(),
            }),
            Err((kind, m)) => refuse(
                errors,
                time,
                kind,
                element,
                format!("foil {m}; it is not simulated"),
            ),
        }
    }
    foils
}

/// Lays out the tethers whose end and line points resolve and make a line
/// (see [`line_problem`]); `rod_nodes` is the number of rod nodes.
fn lay_out_tethers(
    points: &Resolver,
    chosen: Vec<(TetherId, &Tether)>,
    rod_nodes: usize,
    time: f64,
    errors: &mut Vec<SimulationError>,
) -> Vec<TetherRuntime> {
    let mut tethers = Vec::new();
    // Particles some line already runs through.
    let mut line_points: HashMap<usize, String> = HashMap::new();
    for (id, t) in chosen {
        let via: Result<Vec<_>, _> = t
            .via()
            .iter()
            .enumerate()
            .map(|(k, p)| points.resolve(&t.label, &format!("point {} of the line", k + 1), p))
            .collect();
        let checked = points
            .resolve(&t.label, "end", &t.end())
            .and_then(|end| Ok((end, via?)))
            .and_then(|(end, via)| {
                line_problem(&t.label, &end, &via, rod_nodes, &line_points)
                    .map_or(Ok((end, via)), |m| Err((ErrorKind::InvalidTether, m)))
            });
        match checked {
            Ok((end, via)) => tethers.push(TetherRuntime {
                id,
                anchor: t.anchor,
                anchor_velocity: t.anchor_velocity,
                end,
                chain_nodes: {
                    line_points.extend(via.iter().map(|p| (p.i, t.label.clone())));
                    via.iter().map(|p| p.i).collect()
                },
                chain: (!via.is_empty()).then(|| ChainSolver::new(via.len())),
                segment_winds: vec![Vector3::zeros(); via.len() + 1],
                via,
                params: t.spring,
                drag: t.drag,
                reel_rate: 0.0,
                limits: t.reel,
                winch: t.winch,
                tension: 0.0,
                length: 0.0,
                pull: Vector3::zeros(),
            }),
            Err((kind, m)) => refuse(
                errors,
                time,
                kind,
                ElementId::Tether(id),
                format!("tether {m}; it is not simulated"),
            ),
        }
    }
    tethers
}

/// Structures: particles joined by any element form one group. Returns
/// each of the `n` particles' group (numbered in the order their first
/// particle comes) and each group's root particle.
fn structures(
    n: usize,
    rods: &[RodRuntime],
    cables: &[CableRuntime],
    foils: &[FoilRuntime],
    tethers: &[TetherRuntime],
) -> (Vec<usize>, Vec<usize>) {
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
    for r in rods {
        for k in r.first + 1..r.first + r.count {
            join(r.first, k);
        }
    }
    let linked = cables
        .iter()
        .map(|c| c.ends.to_vec())
        .chain(foils.iter().map(|f| f.corners.to_vec()));
    for points in linked.chain(tethers.iter().map(|t| t.points().copied().collect())) {
        for p in &points {
            join(p.i, p.j);
            join(points[0].i, p.i);
        }
    }
    // Groups are numbered in the order their first particle comes.
    let mut roots: Vec<usize> = Vec::new();
    let mut group_of_root = vec![usize::MAX; n];
    let group: Vec<usize> = (0..n)
        .map(|i| {
            let root = find(&mut parent, i);
            if group_of_root[root] == usize::MAX {
                group_of_root[root] = roots.len();
                roots.push(root);
            }
            group_of_root[root]
        })
        .collect();
    (group, roots)
}

/// Structure-major order: each structure's particles contiguous (its rods'
/// nodes, then its free particles, each in the order laid out) and every
/// element list sorted by structure, so that a run of structures is a
/// self-contained range of every array (see `islands`). Returns the
/// particles and their groups in that order, the elements moved to it.
fn structure_major(
    ids: Vec<ParticleId>,
    group: Vec<usize>,
    rods: &mut [RodRuntime],
    cables: &mut [CableRuntime],
    foils: &mut [FoilRuntime],
    tethers: &mut [TetherRuntime],
) -> (Vec<ParticleId>, Vec<usize>) {
    let n = ids.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| group[i]);
    let mut new_index = vec![0; n];
    for (new, &old) in order.iter().enumerate() {
        new_index[old] = new;
    }
    let ids: Vec<ParticleId> = order.iter().map(|&i| ids[i]).collect();
    let group: Vec<usize> = order.iter().map(|&i| group[i]).collect();
    let moved = |p: &mut AttachPoint| {
        p.i = new_index[p.i];
        p.j = new_index[p.j];
    };
    for r in rods.iter_mut() {
        r.first = new_index[r.first];
    }
    rods.sort_by_key(|r| r.first);
    for c in cables.iter_mut() {
        c.ends.iter_mut().for_each(moved);
    }
    cables.sort_by_key(|c| group[c.ends[0].i]);
    for f in foils.iter_mut() {
        f.corners.iter_mut().for_each(moved);
    }
    foils.sort_by_key(|f| group[f.corners[0].i]);
    for t in tethers.iter_mut() {
        t.shift_points(|mut p| {
            moved(&mut p);
            p
        });
    }
    tethers.sort_by_key(|t| group[t.end.i]);
    (ids, group)
}

/// The obstacles' runtimes and where each is among them (each checked; one
/// that cannot be used is left out with an error until it is fixed). Laid
/// out again on their own when only obstacles were added or removed.
#[allow(clippy::type_complexity)]
pub(crate) fn lay_out_obstacles(
    e: &Elements,
    time: f64,
    errors: &mut Vec<SimulationError>,
) -> (
    Vec<super::buffers::ObstacleRuntime>,
    HashMap<super::elements::ObstacleId, usize>,
) {
    let mut obstacles = Vec::new();
    let mut obstacle_index = HashMap::new();
    for (id, o) in e.obstacles.iter() {
        let mut runtime = super::buffers::ObstacleRuntime {
            id,
            shape: o.shape.clone(),
            placement: o.placement.clone(),
            material: o.material,
            bounds: None,
            active: true,
            moving: false,
        };
        match obstacle_problem(o) {
            None => runtime.take(o),
            Some(why) => {
                runtime.active = false;
                refuse(
                    errors,
                    time,
                    ErrorKind::InvalidObstacle,
                    ElementId::Obstacle(id),
                    format!(
                        "obstacle {}: {why}; it is left out until it is fixed",
                        o.label
                    ),
                );
            }
        }
        obstacle_index.insert(id, obstacles.len());
        obstacles.push(runtime);
    }
    (obstacles, obstacle_index)
}

/// What is wrong with a segmented line's points, if anything: each must be
/// a particle that is no rod's node (index at or past `rod_nodes`), not the
/// line's end and not a point of another line (`taken`, with that line's
/// name) or twice of this one.
fn line_problem(
    label: &str,
    end: &AttachPoint,
    via: &[AttachPoint],
    rod_nodes: usize,
    taken: &HashMap<usize, String>,
) -> Option<String> {
    for (k, p) in via.iter().enumerate() {
        let what = format!("tether {label}: point {} of its line", k + 1);
        if p.w != 0.0 || p.i != p.j || p.i < rod_nodes {
            return Some(format!(
                "{what} is on a rod; a line's points must be particles of their own, \
                 it is not simulated"
            ));
        }
        if p.i == end.i || p.i == end.j {
            return Some(format!("{what} is its end; it is not simulated"));
        }
        if via[..k].iter().any(|q| q.i == p.i) {
            return Some(format!("{what} is listed twice; it is not simulated"));
        }
        if let Some(other) = taken.get(&p.i) {
            return Some(format!(
                "{what} is also a point of the line of tether {other}; it is not simulated"
            ));
        }
    }
    None
}

/// What is wrong with an obstacle, if anything: its shape's sizes, or a
/// placement or material that is not finite.
pub(crate) fn obstacle_problem(o: &super::elements::Obstacle) -> Option<String> {
    if let Err(e) = o.shape.validate() {
        return Some(format!("shape {e}"));
    }
    let p = &o.placement;
    let q = p.rotation.coords;
    let sum = p.position.sum() + p.velocity.sum() + p.angular_velocity.sum() + q.sum();
    if !sum.is_finite() {
        return Some("its placement (position, rotation or velocity) is not finite".into());
    }
    let m = &o.material;
    if !(m.restitution.is_finite() && m.friction.is_finite() && m.rest_speed.is_finite()) {
        return Some("its material is not finite".into());
    }
    None
}

impl Buffers {
    /// Copies the particles' state into the arrays (forces cleared).
    pub(crate) fn load_particles(&mut self, particles: &Slots<Particle>) {
        for i in 0..self.ids.len() {
            if let Some(p) = particles.get(self.ids[i]) {
                self.load_particle(i, p);
            }
        }
        self.force.fill(Vector3::zeros());
    }

    /// Copies only the `touched` particles' state into the arrays (the
    /// others hold what the last advance stored); forces cleared. Returns
    /// how many rows it copied.
    pub(crate) fn load_touched_particles(
        &mut self,
        particles: &Slots<Particle>,
        touched: &[ParticleId],
    ) -> usize {
        let mut copied = 0;
        for &id in touched {
            let slot = id.index() as usize;
            let Some(&i) = self.slot_to_index.get(slot) else {
                continue;
            };
            if let (true, Some(p)) = (self.ids.get(i) == Some(&id), particles.get(id)) {
                self.load_particle(i, p);
                copied += 1;
            }
        }
        self.force.fill(Vector3::zeros());
        copied
    }

    /// Copies one particle into row `i`.
    pub(crate) fn load_particle(&mut self, i: usize, p: &Particle) {
        let b = self;
        b.position[i] = p.position;
        b.velocity[i] = p.velocity;
        b.external[i] = p.external_force;
        b.mass[i] = p.mass;
        b.radius[i] = p.radius;
        b.user_data[i] = p.user_data;
        b.pinned[i] = p.frozen || b.group_frozen[b.group[i]];
        b.inv_mass[i] = if b.pinned[i] || p.mass.is_nan() || p.mass <= 0.0 {
            0.0
        } else {
            1.0 / p.mass
        };
    }

    /// Copies the elements' parameters into the arrays, and the settings;
    /// the positions now are where a structure going non-finite returns to.
    pub(crate) fn load_elements(&mut self, e: &Elements, settings: &Settings) {
        self.load_settings(settings);
        let b = self;
        b.tick_start_position.clone_from(&b.position);
        for r in &mut b.rods {
            if let Some(rod) = e.rods.get(r.id) {
                r.constants = rod.spec.constants();
            }
        }
        for c in &mut b.cables {
            if let Some(cable) = e.cables.get(c.id) {
                c.params = cable.spring;
                c.motor = cable.motor.map(|m| (m.limits, m.target_length));
            }
        }
        for f in &mut b.foils {
            if let Some(foil) = e.foils.get(f.id) {
                f.split_masses = foil.split_masses;
                f.model = foil.model;
            }
        }
        for t in &mut b.tethers {
            if let Some(tether) = e.tethers.get(t.id) {
                t.params = tether.spring;
                t.drag = tether.drag;
                t.reel_rate = tether.reel_rate;
                t.limits = tether.reel;
                t.winch = tether.winch;
                t.anchor = tether.anchor;
                t.anchor_velocity = tether.anchor_velocity;
            }
        }
    }

    /// Copies the settings the step reads.
    pub(crate) fn load_settings(&mut self, settings: &Settings) {
        self.gravity = settings.gravity;
        self.air_density = settings.air_density;
        self.integrator = settings.integrator;
        self.dt = settings.dt;
    }

    /// Copies the state and the outputs back into the elements.
    pub(crate) fn store(&self, e: &mut Elements) {
        let b = self;
        for i in 0..b.ids.len() {
            let Some(p) = e.particles.get_mut(b.ids[i]) else {
                continue;
            };
            p.position = b.position[i];
            p.velocity = b.velocity[i];
            p.force = b.force[i];
            p.frozen = p.frozen || b.group_frozen[b.group[i]];
        }
        for c in &b.cables {
            if let Some(cable) = e.cables.get_mut(c.id) {
                cable.spring.rest_length = c.params.rest_length;
                cable.tension = c.tension;
                cable.length = c.length;
            }
        }
        for f in &b.foils {
            if let Some(foil) = e.foils.get_mut(f.id) {
                foil.aero = f.aero;
                foil.wind = f.wind;
            }
        }
        for t in &b.tethers {
            if let Some(tether) = e.tethers.get_mut(t.id) {
                tether.spring.rest_length = t.params.rest_length;
                tether.tension = t.tension;
                tether.length = t.length;
                tether.pull = t.pull;
                tether.winch = t.winch;
            }
        }
    }

    /// The explicit step's stability limit for the current structures (see
    /// [`crate::sim::solvers::integrator`]); infinite with [`Integrator::ImplicitRods`],
    /// whose matrices take the rods, taut cables and tethers in (its limit,
    /// near 40 ms for the reference kite, is measured by the lab's `bench`).
    pub(crate) fn stability_limit(&self) -> f64 {
        let b = self;
        if b.integrator == Integrator::ImplicitRods {
            return f64::INFINITY;
        }
        let mut bound = StabilityBound::new(b.ids.len());
        let spring = |bound: &mut StabilityBound, p: &AttachPoint, c: f64, d: f64, share: f64| {
            bound.add(p.i, share * (1.0 - p.w), c, d);
            if p.w > 0.0 {
                bound.add(p.j, share * p.w, c, d);
            }
        };
        for r in &b.rods {
            let k = &r.constants;
            for n in r.first..r.first + r.count - 1 {
                for end in [n, n + 1] {
                    spring(
                        &mut bound,
                        &AttachPoint::on(end),
                        k.segment_stiffness,
                        k.segment_damping,
                        2.0,
                    );
                }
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
            let params = t.segment_params();
            // The first segment holds one point to the anchor; the others
            // join two points.
            for (k, p) in t.points().enumerate() {
                let share = if k == 0 { 1.0 } else { 2.0 };
                spring(&mut bound, p, params.stiffness, params.damping, share);
                if let Some(a) = k.checked_sub(1).map(|j| &t.via[j]) {
                    spring(&mut bound, a, params.stiffness, params.damping, 2.0);
                }
            }
        }
        bound.max_dt(&b.inv_mass)
    }
}
