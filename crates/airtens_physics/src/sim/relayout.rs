//! Following additions and removals without laying the world out again. A
//! change that only removes whole structures and adds structures that name
//! nothing already laid out (a kite spawned, a kite despawned) is followed
//! in the arrays: the removed structures' rows and elements are cut out and
//! the rest moved up, and the new structures are laid out on their own
//! (`layout::compile_only`) and appended, each new rod factorised and each
//! new structure's cable terms built there. The structures that stay keep
//! their state, their factorisations and their terms, so the change costs
//! in proportion to what changed (plus moving the rows after a removed
//! structure). Anything else (an element added to a laid-out structure, a
//! removal inside one, a world with a refused element) lays out everything.
//!
//! The arrays come out as a whole layout of the same elements would make
//! them (structures in the order they were laid out, each contiguous, every
//! element list in structure order).

use super::buffers::{Buffers, particle_columns};
use super::elements::{CableId, FoilId, ParticleId, Point, RodId, TetherId};
use super::events::ElementId;
use super::layout::Elements;
use std::collections::HashSet;

/// What was added and removed since the last layout (the simulation's
/// `add_*` and `remove_*` note it; obstacles are laid out on their own).
#[derive(Debug, Default)]
pub(crate) struct ChangeLog {
    /// Added elements, in the order they were added.
    pub added: Vec<ElementId>,
    /// Removed elements.
    pub removed: Vec<ElementId>,
    /// Something changed that the log does not say (everything cleared).
    pub whole: bool,
}

impl ChangeLog {
    /// Notes an element added.
    pub fn note_added(&mut self, id: ElementId) {
        if !matches!(id, ElementId::Obstacle(_)) {
            self.added.push(id);
        }
    }

    /// Notes an element removed.
    pub fn note_removed(&mut self, id: ElementId) {
        if !matches!(id, ElementId::Obstacle(_)) {
            self.removed.push(id);
        }
    }
}

/// Elements added since the arrays were laid out (still there), each kind
/// in the order they were added.
#[derive(Debug, Default)]
pub(crate) struct Added {
    pub particles: Vec<ParticleId>,
    pub rods: Vec<RodId>,
    pub cables: Vec<CableId>,
    pub foils: Vec<FoilId>,
    pub tethers: Vec<TetherId>,
    particle_set: HashSet<ParticleId>,
    rod_set: HashSet<RodId>,
}

impl Added {
    /// Whether nothing was added.
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
            && self.rods.is_empty()
            && self.cables.is_empty()
            && self.foils.is_empty()
            && self.tethers.is_empty()
    }

    /// Whether `p` names only added particles and rods.
    fn names_only_added(&self, p: &Point) -> bool {
        match *p {
            Point::Particle(id) => self.particle_set.contains(&id),
            Point::OnRod { rod, .. } => self.rod_set.contains(&rod),
        }
    }
}

/// A change the arrays can follow: whole structures removed and new
/// structures added.
#[derive(Debug, Default)]
pub(crate) struct Change {
    /// The removed structures (groups), ascending.
    pub removed_groups: Vec<usize>,
    /// The new elements.
    pub added: Added,
}

impl Buffers {
    /// What `log` says changed in `e` since these arrays were laid out, if
    /// the arrays can follow it (`None`: lay everything out again). Costs in
    /// proportion to the change (and the removed structures' sizes).
    pub(crate) fn change_since_layout(&self, e: &Elements, log: &ChangeLog) -> Option<Change> {
        if self.refused || log.whole {
            return None;
        }
        // What is new (and still there).
        let mut added = Added::default();
        for &id in &log.added {
            match id {
                ElementId::Particle(p) if e.particles.contains(p) => added.particles.push(p),
                ElementId::Rod(r) if e.rods.contains(r) => added.rods.push(r),
                ElementId::Cable(c) if e.cables.contains(c) => added.cables.push(c),
                ElementId::Foil(f) if e.foils.contains(f) => added.foils.push(f),
                ElementId::Tether(t) if e.tethers.contains(t) => added.tethers.push(t),
                _ => {}
            }
        }
        added.particle_set = added.particles.iter().copied().collect();
        added.rod_set = added.rods.iter().copied().collect();
        let added_ids: HashSet<ElementId> = log.added.iter().copied().collect();
        // The structures that lost a particle: each must go whole.
        let row = |id: ParticleId| {
            let i = *self.slot_to_index.get(id.index() as usize)?;
            (self.ids.get(i) == Some(&id)).then_some(i)
        };
        let mut removed_groups: Vec<usize> = log
            .removed
            .iter()
            .filter_map(|&id| match id {
                ElementId::Particle(p) => row(p).map(|i| self.group[i]),
                _ => None,
            })
            .collect();
        removed_groups.sort_unstable();
        removed_groups.dedup();
        let mut went = [0usize; 4];
        for &g in &removed_groups {
            let (p0, p1) = (self.group_start[g], self.group_start[g + 1]);
            if self.ids[p0..p1].iter().any(|&id| e.particles.contains(id)) {
                return None;
            }
            let ([r0, c0, f0, t0], [r1, c1, f1, t1]) =
                (self.elements_from(g), self.elements_from(g + 1));
            let (rods, cables, foils, tethers) = (r0..r1, c0..c1, f0..f1, t0..t1);
            let all_gone = self.rods[rods.clone()]
                .iter()
                .all(|r| !e.rods.contains(r.id))
                && self.cables[cables.clone()]
                    .iter()
                    .all(|c| !e.cables.contains(c.id))
                && self.foils[foils.clone()]
                    .iter()
                    .all(|f| !e.foils.contains(f.id))
                && self.tethers[tethers.clone()]
                    .iter()
                    .all(|t| !e.tethers.contains(t.id));
            if !all_gone {
                return None;
            }
            for (count, range) in went.iter_mut().zip([rods, cables, foils, tethers]) {
                *count += range.len();
            }
        }
        // Every other removal was of something never laid out (added and
        // removed since): a removal inside a structure that stays is not.
        let mut removed = [0usize; 4];
        for id in log.removed.iter().filter(|id| !added_ids.contains(id)) {
            match id {
                ElementId::Rod(_) => removed[0] += 1,
                ElementId::Cable(_) => removed[1] += 1,
                ElementId::Foil(_) => removed[2] += 1,
                ElementId::Tether(_) => removed[3] += 1,
                _ => {}
            }
        }
        if removed != went {
            return None;
        }
        // The new elements must name only new particles and rods.
        let closed = added.rods.iter().all(|&r| {
            e.rods
                .get(r)
                .is_some_and(|r| r.nodes().iter().all(|n| added.particle_set.contains(n)))
        }) && added.cables.iter().all(|&c| {
            e.cables
                .get(c)
                .is_some_and(|c| c.ends().iter().all(|p| added.names_only_added(p)))
        }) && added.foils.iter().all(|&f| {
            e.foils
                .get(f)
                .is_some_and(|f| f.corners().iter().all(|p| added.names_only_added(p)))
        }) && added.tethers.iter().all(|&t| {
            e.tethers.get(t).is_some_and(|t| {
                added.names_only_added(&t.end())
                    && t.via().iter().all(|p| added.names_only_added(p))
            })
        });
        if !closed {
            return None;
        }
        Some(Change {
            removed_groups,
            added,
        })
    }

    /// Cuts the structures `groups` (ascending) out, moving the ones after
    /// each up.
    pub(crate) fn remove_groups(&mut self, groups: &[usize]) {
        // Runs of consecutive structures, from the last.
        let mut k = groups.len();
        while k > 0 {
            let end = groups[k - 1] + 1;
            let mut start = end - 1;
            k -= 1;
            while k > 0 && groups[k - 1] + 1 == start {
                start -= 1;
                k -= 1;
            }
            let tail = self.take_groups_from(end);
            drop(self.take_groups_from(start));
            self.append(tail);
        }
    }

    /// Moves the structures from `g0` on into arrays of their own,
    /// re-indexed from 0 (obstacles stay).
    pub(crate) fn take_groups_from(&mut self, g0: usize) -> Buffers {
        let p0 = self.group_start[g0];
        let mut d = Buffers::default();
        macro_rules! take {
            ($($field:ident),*) => {$(
                d.$field = self.$field.split_off(p0);
            )*};
        }
        let [rods, cables, foils, tethers] = self.elements_from(g0);
        let free = self.free.partition_point(|&i| i < p0);
        particle_columns!(take, dv);
        d.group = self
            .group
            .split_off(p0)
            .into_iter()
            .map(|g| g - g0)
            .collect();
        d.group_start = self.group_start[g0..].iter().map(|p| p - p0).collect();
        self.group_start.truncate(g0 + 1);
        d.group_frozen = self.group_frozen.split_off(g0);
        d.group_names = self.group_names.split_off(g0);
        d.rods = self.rods.split_off(rods);
        d.cables = self.cables.split_off(cables);
        d.foils = self.foils.split_off(foils);
        d.tethers = self.tethers.split_off(tethers);
        d.shift_elements(-(p0 as isize));
        d.rod_of = self
            .rod_of
            .split_off(p0)
            .into_iter()
            .map(|r| if r == usize::MAX { r } else { r - rods })
            .collect();
        d.free = self
            .free
            .split_off(free)
            .into_iter()
            .map(|i| i - p0)
            .collect();
        self.cable_links.split_off_into(g0, p0, &mut d.cable_links);
        for id in &d.ids {
            self.slot_to_index[id.index() as usize] = usize::MAX;
        }
        d.slot_to_index = Vec::new();
        for (i, id) in d.ids.iter().enumerate() {
            let slot = id.index() as usize;
            if d.slot_to_index.len() <= slot {
                d.slot_to_index.resize(slot + 1, usize::MAX);
            }
            d.slot_to_index[slot] = i;
        }
        d.dt = self.dt;
        d.wind = self.wind;
        d.gravity = self.gravity;
        d.air_density = self.air_density;
        d.integrator = self.integrator;
        d.coupling_age = self.coupling_age;
        d.coupling_dt = self.coupling_dt;
        d.refused = self.refused;
        d
    }

    /// Appends `other`'s structures after these (its obstacles, scratch and
    /// stepping counters are dropped: these arrays' stay).
    pub(crate) fn append(&mut self, mut other: Buffers) {
        let (p0, g0, r0) = (self.len(), self.group_frozen.len(), self.rods.len());
        macro_rules! extend {
            ($($field:ident),*) => {$(
                self.$field.append(&mut other.$field);
            )*};
        }
        particle_columns!(extend, dv, group_frozen, group_names, wind_failures);
        self.group.extend(other.group.iter().map(|g| g + g0));
        if self.group_start.is_empty() {
            self.group_start.push(0);
        }
        self.group_start
            .extend(other.group_start.iter().skip(1).map(|p| p + p0));
        other.shift_elements(p0 as isize);
        self.rods.append(&mut other.rods);
        self.cables.append(&mut other.cables);
        self.foils.append(&mut other.foils);
        self.tethers.append(&mut other.tethers);
        self.rod_of.extend(
            other
                .rod_of
                .iter()
                .map(|&r| if r == usize::MAX { r } else { r + r0 }),
        );
        self.free.extend(other.free.iter().map(|i| i + p0));
        self.cable_links.append_from(&mut other.cable_links, p0, g0);
        for i in p0..self.len() {
            let slot = self.ids[i].index() as usize;
            if self.slot_to_index.len() <= slot {
                self.slot_to_index.resize(slot + 1, usize::MAX);
            }
            self.slot_to_index[slot] = i;
        }
        self.refused |= other.refused;
    }
}
