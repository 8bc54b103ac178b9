//! Cables in the implicit step. A taut cable's linearisation, stiffness
//! and damping along it, joins two points that may lie on different rods,
//! so it cannot go into a rod's band. Each is a rank-one term `s w w^T`
//! (`w` maps the velocity change to the cable's rate of extension), and the
//! whole step's matrix is the block-diagonal rods-and-particles matrix `A0`
//! plus `W S W^T`. The Woodbury identity solves it with the rods'
//! factorisations: `A^-1 = A0^-1 - Y (S^-1 + W^T Y)^-1 Y^T` with
//! `Y = A0^-1 W`, one small dense system per structure. `Y` and the
//! capacitance matrix are refreshed with the rods' factorisations.

use super::buffers::Buffers;
use crate::Vector3;
use crate::sim::solvers::implicit::{Envelope, dense_cholesky, dense_solve, free_particle_matrix};
use crate::structure::attachment::AttachPoint;

/// One taut cable's term.
#[derive(Clone, Debug)]
pub(crate) struct CableLink {
    /// The cable's ends (`w` is `-u` on the first, `+u` on the second).
    ends: [AttachPoint; 2],
    /// Unit vector from the first end to the second.
    u: Vector3,
    /// `dt d + dt^2 c`.
    s: f64,
    /// `dt^2 c`, for the right side's `-dt^2 K v`.
    k_dt2: f64,
    /// The structure.
    group: usize,
    /// `A0^-1 w`, by particle index from the structure's first particle
    /// (so that moving the structure moves none of them).
    y: Vec<(usize, Vector3)>,
}

/// The cables of one structure: a range of links and their capacitance
/// matrix `S^-1 + W^T Y` (factorised) and `W^T Y`.
#[derive(Clone, Debug, Default)]
pub(crate) struct LinkGroup {
    first: usize,
    count: usize,
    factor: Vec<f64>,
    /// Where the factor's non-zeros are.
    envelope: Envelope,
    wty: Vec<f64>,
}

/// All cable terms and scratch space (kept between substeps).
#[derive(Clone, Debug, Default)]
pub(crate) struct CableLinks {
    links: Vec<CableLink>,
    groups: Vec<LinkGroup>,
    scatter: Vec<Vector3>,
    /// Scratch: `(particle, link)` for every link end, sorted.
    touch: Vec<(usize, usize)>,
    /// Scratch: the column each row's entry was last computed for.
    seen: Vec<usize>,
    /// Scratch: each particle's chain (tether index, place) or `usize::MAX`.
    chain_of: Vec<(usize, usize)>,
    rhs: Vec<Vector3>,
    q: Vec<f64>,
    k: Vec<f64>,
}

impl CableLink {
    /// `w^T x` for a per-particle vector `x`: the rate of extension.
    fn dot(&self, x: &[Vector3]) -> f64 {
        let [a, b] = self.ends;
        let at = |p: &AttachPoint| x[p.i] * (1.0 - p.w) + x[p.j] * p.w;
        self.u.dot(&(at(&b) - at(&a)))
    }
}

/// A line's vector and length between `ends` when it is taut (longer than
/// its rest length), the condition for its implicit term.
pub(crate) fn taut_axis(
    ends: &[AttachPoint; 2],
    params: &crate::forces::spring::SpringParams,
    position: &[Vector3],
) -> Option<(Vector3, f64)> {
    let d = ends[1].sample(position) - ends[0].sample(position);
    let len = d.norm();
    (len.is_finite() && len > params.rest_length && len > 0.0).then_some((d, len))
}

/// A line segment's vector and length between `ends` when it is active
/// (taut now or by the end of a step of `dt`, see
/// [`crate::sim::solvers::chain::segment_active`]).
fn active_axis(
    ends: &[AttachPoint; 2],
    params: &crate::forces::spring::SpringParams,
    position: &[Vector3],
    velocity: &[Vector3],
    dt: f64,
) -> Option<(Vector3, f64)> {
    let d = ends[1].sample(position) - ends[0].sample(position);
    let len = d.norm();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    let rate = (ends[1].sample(velocity) - ends[0].sample(velocity)).dot(&(d / len));
    crate::sim::solvers::chain::segment_active(len, rate, params.rest_length, dt)
        .then_some((d, len))
}

/// Above this many links in a structure, `W^T Y` is built from the links
/// that touch each column's particles rather than row by row.
const SPARSE_LINKS: usize = 32;

/// Two unit vectors perpendicular to the unit vector `u` and to each other.
fn perpendiculars(u: &Vector3) -> (Vector3, Vector3) {
    let helper = if u.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = u.cross(&helper).normalize();
    (e1, u.cross(&e1))
}

impl Buffers {
    /// Rebuilds the cable terms from the current positions and the rods'
    /// current factorisations.
    pub(crate) fn build_cable_links(&mut self, dt: f64) {
        let mut links = std::mem::take(&mut self.cable_links);
        self.collect_links(&mut links, dt);
        self.links_stale = false;
        self.solve_link_columns(&mut links, dt);
        factor_link_groups(&mut links, &self.group_start);
        self.cable_links = links;
    }

    /// The links of this step: one along each taut cable and each active
    /// last segment of a line (with two across it), grouped by structure,
    /// and which chain each particle is a point of.
    fn collect_links(&self, links: &mut CableLinks, dt: f64) {
        let n = self.position.len();
        links.scatter.resize(n, Vector3::zeros());
        let mut count = 0;
        // The cables, then each segmented tether's last segment, from its
        // chain's last point to its end on the kite (the others are in the
        // chain's own step). A line segment also takes its tension's
        // transverse stiffness `T / l` in, across it in two directions: a
        // light line under a kite's pull would otherwise whip (its waves are
        // far faster than a step).
        let chains = self.tethers.iter().filter_map(|t| {
            let last = t.via.last()?;
            Some(([*last, t.end], t.segment_params(), true))
        });
        let (position, velocity) = (&self.position, &self.velocity);
        let segments = self
            .cables
            .iter()
            .map(|c| (c.ends, c.params, false))
            .chain(chains);
        for (ends, params, line) in segments {
            let a = ends[0];
            // A line's segment is taken in as the chain takes its own (see
            // `chain::segment_active`), a cable when it is taut.
            let axis = if line {
                active_axis(&ends, &params, position, velocity, dt)
            } else {
                taut_axis(&ends, &params, position)
            };
            let Some((d, len)) = axis else {
                continue;
            };
            let u = d / len;
            let axial = dt * dt * params.stiffness;
            let mut terms = [(u, dt * params.damping + axial, axial); 3];
            let mut used = 1;
            let across = dt * dt * params.stiffness * (len - params.rest_length) / len;
            // (Left out when barely taut: a vanishing term would make the
            // capacitance matrix singular.)
            if line && across > 1e-6 * axial {
                let (e1, e2) = perpendiculars(&u);
                terms[1] = (e1, across, across);
                terms[2] = (e2, across, across);
                used = 3;
            }
            for &(u, s, k_dt2) in &terms[..used] {
                if links.links.len() <= count {
                    links.links.push(CableLink {
                        ends,
                        u: Vector3::zeros(),
                        s: 0.0,
                        k_dt2: 0.0,
                        group: 0,
                        y: Vec::new(),
                    });
                }
                let link = &mut links.links[count];
                count += 1;
                link.ends = ends;
                link.u = u;
                link.s = s;
                link.k_dt2 = k_dt2;
                link.group = self.group[a.i];
                link.y.clear();
            }
        }
        links.links.truncate(count);
        // Which chain (tether, and place in it) each particle is a point of.
        links.chain_of.clear();
        links.chain_of.resize(n, (usize::MAX, 0));
        for (k, t) in self.tethers.iter().enumerate() {
            for (place, &i) in t.chain_nodes.iter().enumerate() {
                links.chain_of[i] = (k, place);
            }
        }
        links.links.sort_by_key(|l| l.group);
    }

    /// Each link's column `Y = A0^-1 w`, solved block by block (a rod, a
    /// chain, or a free particle) with the current factorisations.
    fn solve_link_columns(&self, links: &mut CableLinks, dt: f64) {
        // Y = A0^-1 w, block by block (a rod, or a free particle).
        for li in 0..links.links.len() {
            let link = &links.links[li];
            let [a, b] = link.ends;
            let entries = [
                (a.i, -(1.0 - a.w)),
                (a.j, -a.w),
                (b.i, 1.0 - b.w),
                (b.j, b.w),
            ];
            let (u, base) = (link.u, self.group_start[link.group]);
            let mut y = std::mem::take(&mut links.links[li].y);
            let mut done: [Option<usize>; 4] = [None; 4];
            for (e, &(p, _)) in entries.iter().enumerate() {
                // A rod, a chain (keys past the rods), or a free particle
                // (keys past the chains).
                let block = self.rod_of[p];
                let chain = links.chain_of[p].0;
                let key = if block != usize::MAX {
                    block
                } else if chain != usize::MAX {
                    self.rods.len() + chain
                } else {
                    self.rods.len() + self.tethers.len() + p
                };
                if done[..e].contains(&Some(key)) {
                    continue;
                }
                done[e] = Some(key);
                if block != usize::MAX {
                    let r = &self.rods[block];
                    let range = r.first..r.first + r.count;
                    links.rhs.clear();
                    links.rhs.resize(r.count, Vector3::zeros());
                    for &(q, weight) in &entries {
                        if self.rod_of[q] == block {
                            links.rhs[q - r.first] += u * weight;
                        }
                    }
                    r.solver
                        .solve(&mut links.rhs, &self.inv_mass[range], &r.constants, dt);
                    y.extend(
                        links
                            .rhs
                            .iter()
                            .enumerate()
                            .map(|(k, v)| (r.first + k - base, *v)),
                    );
                } else if chain != usize::MAX {
                    let t = &self.tethers[chain];
                    let nodes = &t.chain_nodes;
                    links.rhs.clear();
                    links.rhs.resize(nodes.len(), Vector3::zeros());
                    for &(q, weight) in &entries {
                        if links.chain_of[q].0 == chain {
                            links.rhs[links.chain_of[q].1] += u * weight;
                        }
                    }
                    if let Some(solver) = &t.chain {
                        solver.solve(nodes, &self.inv_mass, &mut links.rhs);
                        y.extend(nodes.iter().zip(&links.rhs).map(|(&i, v)| (i - base, *v)));
                    }
                } else if self.inv_mass[p] > 0.0 {
                    let weight: f64 = entries
                        .iter()
                        .filter(|(q, _)| *q == p)
                        .map(|(_, w)| w)
                        .sum();
                    let m = free_particle_matrix(self.inv_mass[p], &self.coupling[p], dt);
                    if let Some(c) = m.cholesky() {
                        y.push((p - base, c.solve(&(u * weight))));
                    }
                }
            }
            links.links[li].y = y;
        }
    }
}

/// One capacitance matrix per structure, factorised (storage kept between
/// refreshes: no allocation once the sizes have been seen).
fn factor_link_groups(links: &mut CableLinks, group_start: &[usize]) {
    let mut groups = std::mem::take(&mut links.groups);
    let mut used = 0;
    let mut start = 0;
    while start < links.links.len() {
        let group = links.links[start].group;
        let end = start
            + links.links[start..]
                .iter()
                .take_while(|l| l.group == group)
                .count();
        let (m, base) = (end - start, group_start[group]);
        if groups.len() <= used {
            groups.push(LinkGroup::default());
        }
        let g = &mut groups[used];
        used += 1;
        g.wty.clear();
        g.wty.resize(m * m, 0.0);
        // A column's entries are non-zero only in the rows of links that
        // touch its `y`: with many links (a tether chain's touch their
        // neighbours' only) only those are computed, found by particle.
        let sparse = m > SPARSE_LINKS;
        let touch = &mut links.touch;
        touch.clear();
        if sparse {
            for arow in 0..m {
                let [a, b] = links.links[start + arow].ends;
                touch.extend([a.i, a.j, b.i, b.j].map(|p| (p, arow)));
            }
            touch.sort_unstable();
            touch.dedup();
        }
        links.seen.clear();
        links.seen.resize(m, usize::MAX);
        for bcol in 0..m {
            let column = &links.links[start + bcol].y;
            for &(p, v) in column {
                links.scatter[base + p] = v;
            }
            if sparse {
                for &(p, _) in column {
                    let p = base + p;
                    let from = touch.partition_point(|t| t.0 < p);
                    for &(_, arow) in touch[from..].iter().take_while(|t| t.0 == p) {
                        if links.seen[arow] != bcol {
                            links.seen[arow] = bcol;
                            g.wty[arow * m + bcol] = links.links[start + arow].dot(&links.scatter);
                        }
                    }
                }
            } else {
                for arow in 0..m {
                    g.wty[arow * m + bcol] = links.links[start + arow].dot(&links.scatter);
                }
            }
            for &(p, _) in column {
                links.scatter[base + p] = Vector3::zeros();
            }
        }
        // Symmetrise (W^T A0^-1 W is symmetric up to rounding).
        g.factor.clear();
        for i in 0..m {
            let wty = &g.wty;
            g.factor
                .extend((0..m).map(|j| 0.5 * (wty[i * m + j] + wty[j * m + i])));
        }
        for i in 0..m {
            g.factor[i * m + i] += 1.0 / links.links[start + i].s;
        }
        let ok = dense_cholesky(&mut g.factor, m, &mut g.envelope);
        g.first = start;
        g.count = if ok { m } else { 0 };
        start = end;
    }
    groups.truncate(used);
    links.groups = groups;
}

impl Buffers {
    /// Corrects the velocity change `dv` (solved with the rods and particles
    /// alone) for the cables' implicit terms.
    pub(crate) fn apply_cable_links(&mut self) {
        let mut links = std::mem::take(&mut self.cable_links);
        let CableLinks {
            links: list,
            groups,
            q,
            k,
            ..
        } = &mut links;
        for g in groups.iter() {
            let m = g.count;
            if m == 0 {
                continue;
            }
            let group = &list[g.first..g.first + m];
            // (A group's links are one structure's: its `y` count from its
            // first particle.)
            let base = self.group_start[group[0].group];
            q.clear();
            k.clear();
            for l in group {
                q.push(l.dot(&self.dv));
                k.push(l.k_dt2 * l.dot(&self.velocity));
            }
            // t = W^T z' with z' = z - Y k, then C y = t.
            for (a, qa) in q.iter_mut().enumerate() {
                let row = &g.wty[a * m..(a + 1) * m];
                *qa -= row.iter().zip(k.iter()).map(|(w, k)| w * k).sum::<f64>();
            }
            dense_solve(&g.factor, m, &g.envelope, q);
            for (a, l) in group.iter().enumerate() {
                let alpha = k[a] + q[a];
                for &(p, v) in &l.y {
                    self.dv[base + p] -= v * alpha;
                }
            }
        }
        self.cable_links = links;
    }
}

impl CableLinks {
    /// Moves the links of the structures before `group_end` (the front of
    /// the list: links are in structure order) into `into`, re-indexed so
    /// that particle `first` and structure `group_first` become 0.
    pub(crate) fn move_front_into(
        &mut self,
        group_end: usize,
        first: usize,
        group_first: usize,
        into: &mut CableLinks,
    ) {
        let links = self.links.partition_point(|l| l.group < group_end);
        let groups = self.groups.partition_point(|g| g.first < links);
        into.links.clear();
        into.groups.clear();
        into.links.extend(self.links.drain(..links).map(|mut l| {
            l.shift(-(first as isize), -(group_first as isize));
            l
        }));
        into.groups.extend(self.groups.drain(..groups));
        for g in &mut self.groups {
            g.first -= links;
        }
    }

    /// Moves the links of the structures from `group_start` on (the back of
    /// the list) into `into`, re-indexed so that particle `first` and
    /// structure `group_start` become 0.
    pub(crate) fn split_off_into(
        &mut self,
        group_start: usize,
        first: usize,
        into: &mut CableLinks,
    ) {
        let links = self.links.partition_point(|l| l.group < group_start);
        let groups = self.groups.partition_point(|g| g.first < links);
        into.links.clear();
        into.groups.clear();
        into.links.extend(self.links.drain(links..).map(|mut l| {
            l.shift(-(first as isize), -(group_start as isize));
            l
        }));
        into.groups.extend(self.groups.drain(groups..).map(|mut g| {
            g.first -= links;
            g
        }));
    }

    /// Appends `from`'s links (emptying it), re-indexed so that its particle
    /// 0 becomes `first` and its structure 0 becomes `group_first`.
    pub(crate) fn append_from(&mut self, from: &mut CableLinks, first: usize, group_first: usize) {
        let offset = self.links.len();
        self.links.extend(from.links.drain(..).map(|mut l| {
            l.shift(first as isize, group_first as isize);
            l
        }));
        self.groups.extend(from.groups.drain(..).map(|mut g| {
            g.first += offset;
            g
        }));
    }
}

impl CableLink {
    /// Moves the link's particle indices by `particles` and its structure
    /// index by `groups` (the arrays were re-indexed).
    fn shift(&mut self, particles: isize, groups: isize) {
        let moved = |k: usize, by: isize| {
            k.checked_add_signed(by)
                .expect("a shifted index stays in range")
        };
        self.ends = self.ends.map(|p| p.shifted(particles));
        self.group = moved(self.group, groups);
    }
}
