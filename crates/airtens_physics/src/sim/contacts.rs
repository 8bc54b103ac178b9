//! Contacts after each integration: particles kept above the ground, and
//! rods against rods (every rod node a sphere of its rod's node radius, every
//! segment a capsule of that radius; a node of one rod that overlaps a
//! segment of another is pushed out with restitution and friction, see
//! [`crate::contact::collide`]). Each contact is recorded in the events.

use super::buffers::{Buffers, ObstacleRuntime};
use super::events::Events;
use super::events::ObstacleContact;
use super::settings::Settings;
use crate::Vector3;
use crate::contact::collide::{ContactBodies, resolve_segment_contact, sphere_segment};
use crate::contact::ground::{GroundMaterial, resolve_ground};
use crate::contact::obstacle::{deepest_on_segment, resolve_particle};

/// Particles per chunk of the obstacles' broad phase.
const CHUNK: usize = 8;

/// The fastest dive into the ground that goes back to where it touched,
/// m/s: faster than anything flies, a structure blowing apart, which is left
/// to go non-finite and be frozen and reported (going back every step would
/// hold its wreck finite and silent).
const MAX_IMPACT_SPEED: f64 = 100.0;

/// Most path samples per contact test (a node moving this many radii in a
/// step is still caught).
const MAX_PATH_SAMPLES: usize = 32;

/// The first of `samples` evenly spaced fractions along a step's path at
/// which `touches` holds (1 if it holds only at the end, `None` if never).
fn first_touch(samples: usize, mut touches: impl FnMut(f64) -> bool) -> Option<f64> {
    (1..=samples)
        .map(|k| k as f64 / samples as f64)
        .find(|&f| touches(f))
}

impl Buffers {
    /// Keeps every free particle above the ground: what sank through it
    /// this step first goes back to where its path touched it (see
    /// [`Self::roll_back_ground_impacts`]), then every overlap is pushed out
    /// with restitution and friction.
    pub(crate) fn resolve_ground_contacts(&mut self, settings: &Settings, events: &mut Events) {
        self.roll_back_ground_impacts();
        for i in 0..self.position.len() {
            if self.pinned[i] {
                continue;
            }
            if let Some(hit) = resolve_ground(
                &mut self.position[i],
                &mut self.velocity[i],
                self.radius[i],
                &settings.ground_material,
            ) {
                events.ground(self.ids[i], hit);
            }
        }
    }

    /// A particle whose centre went below the ground this step from above
    /// its radius (an impact faster than a radius a step, slower than
    /// [`MAX_IMPACT_SPEED`]) goes back along its
    /// path (it came from `x - v dt`) to where it first touched, and its rod
    /// with it, the rod's shape kept; the node that touched first is put on
    /// the surface, where the ground's push then bounces it. Put back alone,
    /// a node of a rod that dived into the ground would stand on the surface
    /// above its sunken neighbours, and the kinked rod would release that as
    /// a blow at a long step (a kite dropped without air at 15.6 ms blew
    /// apart). A contact that began the step touching is resolved where it
    /// is, so a kite resting or sliding on the ground keeps its motion.
    fn roll_back_ground_impacts(&mut self) {
        let n = self.position.len();
        // Most steps nothing dives in: one pass over the particles, nothing
        // filled.
        if !(0..n).any(|i| self.ground_impact(i).is_some()) {
            return;
        }
        // Each rod's, then each particle's, fraction of the step and the
        // particle that touched first.
        let units = self.rods.len() + n;
        let mut back = std::mem::take(&mut self.rollback_scratch);
        back.clear();
        back.resize(units, 1.0);
        let mut first = std::mem::take(&mut self.ground_first_scratch);
        first.clear();
        first.resize(units, usize::MAX);
        for i in 0..n {
            let Some(f) = self.ground_impact(i) else {
                continue;
            };
            let unit = self.rollback_unit(i);
            if f < back[unit] {
                back[unit] = f;
                first[unit] = i;
            }
        }
        self.move_back(&back);
        for &i in first.iter().filter(|&&i| i != usize::MAX) {
            self.position[i].y = self.radius[i];
        }
        self.rollback_scratch = back;
        self.ground_first_scratch = first;
    }

    /// The fraction of its step at which free particle `i` touched the
    /// ground, if its centre went below it this step from above its radius,
    /// slower than [`MAX_IMPACT_SPEED`].
    fn ground_impact(&self, i: usize) -> Option<f64> {
        let (y, r) = (self.position[i].y, self.radius[i]);
        let down = -self.velocity[i].y;
        let from = y + down * self.dt;
        // (A NaN compares false: no impact.)
        let came_in = y < 0.0 && from > r && down < MAX_IMPACT_SPEED;
        (came_in && !self.pinned[i]).then(|| (from - r) / (from - y))
    }

    /// What goes back with particle `i` (see [`Self::move_back`]): its
    /// rod's index, or, past the rods, its own.
    fn rollback_unit(&self, i: usize) -> usize {
        match self.rod_of[i] {
            usize::MAX => self.rods.len() + i,
            r => r,
        }
    }

    /// Every free particle moved back along its step's path (it came from
    /// `x - v dt`) to the fraction `back` gives its [`Self::rollback_unit`]
    /// (rods first, then particles; 1 leaves it where it is).
    fn move_back(&mut self, back: &[f64]) {
        if !back.iter().any(|&f| f < 1.0) {
            return;
        }
        let dt = self.dt;
        for i in 0..self.position.len() {
            let f = back[self.rollback_unit(i)];
            if f < 1.0 && !self.pinned[i] {
                let from = self.position[i] - self.velocity[i] * dt;
                self.position[i] = from + (self.position[i] - from) * f;
            }
        }
    }

    /// Keeps every free particle and every rod and line segment out of the
    /// obstacles, looking along the step's path (each particle came from
    /// `x - v dt`) so that nothing passes through a thin obstacle; a moving
    /// obstacle moves on by its velocity. In two passes: what came into an
    /// obstacle from outside during the step first goes back to where its
    /// path first touched, a rod all of it (its shape kept: moving some of its
    /// nodes back and not their neighbours would stretch the rod by as much,
    /// and at a long step release that as a blow), a free particle on its
    /// own; then every overlap is resolved where it is, pushed out along the
    /// normal with restitution and friction.
    pub(crate) fn resolve_obstacle_contacts(&mut self, events: &mut Events) {
        let dt = self.dt;
        let max_push = crate::contact::obstacle::max_push(dt);
        let mut chunks = std::mem::take(&mut self.chunk_scratch);
        let (lo, hi) = self.swept_boxes(&mut chunks, dt);
        let mut segments = std::mem::take(&mut self.segment_scratch);
        self.contact_segments(&mut segments);
        let mut obstacles = std::mem::take(&mut self.obstacles);
        for o in obstacles.iter_mut().filter(|o| o.moving) {
            o.placement.position += o.placement.velocity * dt;
        }
        let in_reach = |o: &ObstacleRuntime| {
            o.active
                && match &o.bounds {
                    Some(b) => boxes_overlap(*b, (lo, hi), 0.0),
                    None => true,
                }
        };
        let mut near_chunks = std::mem::take(&mut self.chunk_hits);
        let mut reached = std::mem::take(&mut self.reached_scratch);
        reached.clear();
        reached.extend((0..obstacles.len()).filter(|&k| in_reach(&obstacles[k])));
        // First pass: back along the path to where it first touched.
        self.roll_back(&obstacles, &reached, &chunks, &mut near_chunks, &segments);
        // Second pass: every overlap where it is now.
        for o in reached.iter().map(|&k| &obstacles[k]) {
            chunks_met(o, &chunks, &mut near_chunks);
            self.resolve_particle_overlaps(o, &near_chunks, max_push, events);
            if o.shape.is_convex_solid() {
                self.resolve_segment_overlaps(o, &near_chunks, &segments, max_push, events);
            }
        }
        self.obstacles = obstacles;
        self.segment_scratch = segments;
        self.chunk_scratch = chunks;
        self.chunk_hits = near_chunks;
        self.reached_scratch = reached;
    }

    /// Broad phase: the box of each run of [`CHUNK`] particles (neighbours
    /// in the arrays are neighbours on a rod or a line) swept this step,
    /// grown by their largest radius, into `chunks`; returns the box of
    /// them all.
    fn swept_boxes(&self, chunks: &mut Vec<(Vector3, Vector3)>, dt: f64) -> (Vector3, Vector3) {
        let n = self.position.len();
        chunks.clear();
        let (mut lo, mut hi) = (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN));
        for start in (0..n).step_by(CHUNK) {
            let (mut clo, mut chi) = (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN));
            let mut reach: f64 = 0.0;
            for i in start..(start + CHUNK).min(n) {
                if self.pinned[i] {
                    continue;
                }
                let (x, from) = (self.position[i], self.position[i] - self.velocity[i] * dt);
                clo = clo.inf(&x).inf(&from);
                chi = chi.sup(&x).sup(&from);
                reach = reach.max(self.radius[i]);
            }
            let grow = Vector3::repeat(reach);
            let (clo, chi) = (clo - grow, chi + grow);
            lo = lo.inf(&clo);
            hi = hi.sup(&chi);
            chunks.push((clo, chi));
        }
        (lo, hi)
    }

    /// The segments that touch obstacles: every rod's, and every line
    /// segment between two particles (a line's end on a rod point is held
    /// by the rod's).
    fn contact_segments(&self, segments: &mut Vec<(usize, usize)>) {
        segments.clear();
        for r in &self.rods {
            segments.extend((r.first..r.first + r.count - 1).map(|a| (a, a + 1)));
        }
        for t in &self.tethers {
            segments.extend(
                t.inner_segments()
                    .filter(|[a, b]| a.w == 0.0 && b.w == 0.0 && a.i != b.i)
                    .map(|[a, b]| (a.i, b.i)),
            );
        }
    }

    /// The first pass: how far back along its path each rod and each free
    /// particle goes (the least of what its nodes and segments came into),
    /// then every particle moved back there.
    fn roll_back(
        &mut self,
        obstacles: &[ObstacleRuntime],
        reached: &[usize],
        chunks: &[(Vector3, Vector3)],
        near_chunks: &mut Vec<bool>,
        segments: &[(usize, usize)],
    ) {
        let (dt, n) = (self.dt, self.position.len());
        // Rods first in the list, then particles.
        let mut back = std::mem::take(&mut self.rollback_scratch);
        back.clear();
        back.resize(self.rods.len() + n, 1.0);
        let unit = |i: usize| self.rollback_unit(i);
        for o in reached.iter().map(|&k| &obstacles[k]) {
            chunks_met(o, chunks, near_chunks);
            for (c, _) in near_chunks.iter().enumerate().filter(|(_, hit)| **hit) {
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    if !self.pinned[i]
                        && let Some(f) = self.particle_came_in(i, o, dt)
                    {
                        back[unit(i)] = back[unit(i)].min(f);
                    }
                }
            }
            if !o.shape.is_convex_solid() {
                continue;
            }
            for &(a, b) in segments {
                if segment_near(
                    near_chunks,
                    o,
                    (a, b),
                    (&self.position, &self.velocity, &self.radius),
                    dt,
                ) && !(self.pinned[a] && self.pinned[b])
                    && let Some(f) = self.segment_came_in(a, b, o, dt)
                {
                    for end in [a, b] {
                        back[unit(end)] = back[unit(end)].min(f);
                    }
                }
            }
        }
        self.move_back(&back);
        self.rollback_scratch = back;
    }

    /// Every particle in the chunks `o` meets that overlaps it, pushed out
    /// where it is.
    fn resolve_particle_overlaps(
        &mut self,
        o: &ObstacleRuntime,
        near_chunks: &[bool],
        max_push: f64,
        events: &mut Events,
    ) {
        let (dt, n) = (self.dt, self.position.len());
        let candidates = near_chunks
            .iter()
            .enumerate()
            .filter(|(_, hit)| **hit)
            .flat_map(|(c, _)| c * CHUNK..((c + 1) * CHUNK).min(n));
        for i in candidates {
            if self.pinned[i] || !near_bounds(o, &self.position[i], self.radius[i]) {
                continue;
            }
            if let Some(hit) = resolve_particle(
                &mut self.position[i],
                &mut self.velocity[i],
                self.radius[i],
                &o.shape,
                &o.placement,
                &o.material,
                max_push,
            ) {
                let impulse = hit.normal_speed_change * self.mass[i];
                events.obstacle(ObstacleContact {
                    particle: self.ids[i],
                    obstacle: o.id,
                    point: hit.point,
                    normal: hit.normal,
                    impulse,
                    peak_force: impulse / dt,
                });
            }
        }
    }

    /// Rod and line segments whose middle touches the convex obstacle `o`
    /// (a pole between two nodes), pushed out through their two nodes.
    fn resolve_segment_overlaps(
        &mut self,
        o: &ObstacleRuntime,
        near_chunks: &[bool],
        segments: &[(usize, usize)],
        max_push: f64,
        events: &mut Events,
    ) {
        let dt = self.dt;
        for &(a, b) in segments {
            if !segment_near(
                near_chunks,
                o,
                (a, b),
                (&self.position, &self.velocity, &self.radius),
                dt,
            ) || (self.pinned[a] && self.pinned[b])
            {
                continue;
            }
            let (xa, xb) = (self.position[a], self.position[b]);
            let radius = self.radius[a].max(self.radius[b]);
            let mid = (xa + xb) * 0.5;
            if !near_bounds(o, &mid, radius + 0.5 * (xb - xa).norm()) {
                continue;
            }
            let (t, d, n) = deepest_on_segment(&xa, &xb, &o.shape, &o.placement);
            if !(d < radius && within(t, radius, &xa, &xb)) {
                continue;
            }
            let c = xa + (xb - xa) * t;
            let mut surface = c - n * d;
            let mut surface_velocity = o.placement.velocity_at(&surface);
            let contact = crate::contact::collide::SegmentContact {
                t,
                normal: -n,
                depth: (radius - d).min(max_push),
            };
            let (xa, xb) = two_mut(&mut self.position, a, b);
            let (va, vb) = two_mut(&mut self.velocity, a, b);
            let jn = resolve_segment_contact(
                ContactBodies {
                    x: [&mut surface, xa, xb],
                    v: [&mut surface_velocity, va, vb],
                    inv_mass: [0.0, self.inv_mass[a], self.inv_mass[b]],
                },
                &contact,
                &o.material,
            );
            let node = if t < 0.5 { a } else { b };
            events.obstacle(ObstacleContact {
                particle: self.ids[node],
                obstacle: o.id,
                point: surface,
                normal: n,
                impulse: jn,
                peak_force: jn / dt,
            });
        }
    }

    /// The fraction of its step particle `i` goes back to, if it came into
    /// obstacle `o` from outside (or through it) this step: where its path
    /// first touched. An overlap at the end of the step with its centre
    /// outside, on the side it came from (the surface's normal there as at
    /// the start), or inside after starting the step in contact (pressed
    /// in, as a line pulled over a branch is at a long step), is not: it is
    /// resolved where it is. Going back only for what came in keeps a resting
    /// or sliding contact from undoing the step's motion.
    fn particle_came_in(
        &self,
        i: usize,
        o: &super::buffers::ObstacleRuntime,
        dt: f64,
    ) -> Option<f64> {
        let (x, v, r) = (self.position[i], self.velocity[i], self.radius[i]);
        let from = x - v * dt;
        let travel = (x - from).norm();
        let near = match &o.bounds {
            None => true,
            Some((lo, hi)) => {
                (0..3).all(|k| x[k] >= lo[k] - r - travel && x[k] <= hi[k] + r + travel)
            }
        };
        if !(travel.is_finite() && near) {
            return None;
        }
        let (end, n_end) = o.placement.distance(&o.shape, &x);
        if end >= r && travel <= r {
            return None;
        }
        let (start, n_start) = o.placement.distance(&o.shape, &from);
        let same_side = n_start.dot(&n_end) > 0.5;
        let pressed_in = end < 0.0 && start < r;
        if ((0.0..r).contains(&end) || pressed_in) && same_side {
            return None;
        }
        let samples = ((travel / r.max(1e-3)).ceil() as usize).clamp(1, MAX_PATH_SAMPLES);
        first_touch(samples, |f| {
            o.placement.distance(&o.shape, &(from + (x - from) * f)).0 < r
        })
        .filter(|&f| f < 1.0)
    }

    /// As [`Self::particle_came_in`], for the segment from `a` to `b`
    /// touching a convex obstacle along its middle.
    fn segment_came_in(
        &self,
        a: usize,
        b: usize,
        o: &super::buffers::ObstacleRuntime,
        dt: f64,
    ) -> Option<f64> {
        let (xa, xb) = (self.position[a], self.position[b]);
        let (fa, fb) = (xa - self.velocity[a] * dt, xb - self.velocity[b] * dt);
        let radius = self.radius[a].max(self.radius[b]);
        let travel = (xa - fa).norm().max((xb - fb).norm());
        let mid = (xa + xb) * 0.5;
        let reach = radius + travel + 0.5 * (xb - xa).norm();
        let near = match &o.bounds {
            None => true,
            Some((lo, hi)) => (0..3).all(|k| mid[k] >= lo[k] - reach && mid[k] <= hi[k] + reach),
        };
        if !(travel.is_finite() && near) {
            return None;
        }
        let (t, d, n) = deepest_on_segment(&xa, &xb, &o.shape, &o.placement);
        if d >= radius && travel <= radius {
            return None;
        }
        let (_, d_start, n_start) = deepest_on_segment(&fa, &fb, &o.shape, &o.placement);
        let same_side = n_start.dot(&n) > 0.5;
        let pressed_in = d < 0.0 && d_start < radius;
        if within(t, radius, &xa, &xb) && ((0.0..radius).contains(&d) || pressed_in) && same_side {
            return None;
        }
        let samples = ((travel / radius.max(1e-3)).ceil() as usize).clamp(1, MAX_PATH_SAMPLES);
        first_touch(samples, |f| {
            let (sa, sb) = (fa + (xa - fa) * f, fb + (xb - fb) * f);
            let (t, d, _) = deepest_on_segment(&sa, &sb, &o.shape, &o.placement);
            d < radius && within(t, radius, &sa, &sb)
        })
        .filter(|&f| f < 1.0)
    }

    /// Pushes every rod node out of every other rod's segments.
    pub(crate) fn resolve_rod_contacts(&mut self, material: &GroundMaterial, events: &mut Events) {
        let rods = self.rods.len();
        let largest = |r: &[f64]| r.iter().copied().fold(0.0, f64::max);
        // Each rod's box and largest node radius, once per substep (in a
        // buffer kept between substeps: no allocation).
        let mut boxes = std::mem::take(&mut self.rod_boxes);
        boxes.clear();
        boxes.extend(self.rods.iter().map(|r| {
            let range = r.first..r.first + r.count;
            (
                bounds(&self.position[range.clone()]),
                largest(&self.radius[range]),
            )
        }));
        // A rod whose state went non-finite touches nothing (validation
        // freezes its structure after this substep; it must not spread).
        let mut order = std::mem::take(&mut self.rod_order);
        order.clear();
        order.extend((0..rods).filter(|&r| {
            let ((lo, hi), radius) = boxes[r];
            (lo.x + lo.y + lo.z + hi.x + hi.y + hi.z + radius).is_finite()
        }));
        let mut pairs = std::mem::take(&mut self.rod_pairs);
        pairs.clear();
        if order.len() > SWEEP_MAX_RODS {
            let mut cells = std::mem::take(&mut self.rod_cells);
            rod_pairs_by_cells(&boxes, &order, &mut cells, &mut pairs);
            self.rod_cells = cells;
        } else {
            rod_pairs_by_sweep(&boxes, &mut order, &mut pairs);
        }
        // Each pair is resolved both ways, node of one against the other's
        // segments, in the order of the rods' indices (once: cells may meet
        // a pair more than once).
        pairs.sort_unstable();
        pairs.dedup();
        for &(ra, rb) in &pairs {
            let (a, b) = (&self.rods[ra], &self.rods[rb]);
            let (ia, na) = (a.first, a.count);
            let (ib, nb) = (b.first, b.count);
            let ((a_box, a_radius), (b_box, b_radius)) = (boxes[ra], boxes[rb]);
            let reach = a_radius + b_radius;
            if !boxes_overlap(a_box, b_box, reach) {
                continue;
            }
            let rod = b.id;
            for p in ia..ia + na {
                // Only nodes near the other rod's box can touch it: for
                // two crossing rods that is the few nodes at the crossing.
                let x = self.position[p];
                if !(0..3).all(|k| x[k] >= b_box.0[k] - reach && x[k] <= b_box.1[k] + reach) {
                    continue;
                }
                for s in ib..ib + nb - 1 {
                    let Some(contact) = sphere_segment(
                        &self.position[p],
                        self.radius[p],
                        &self.position[s],
                        &self.position[s + 1],
                        self.radius[s].max(self.radius[s + 1]),
                    ) else {
                        continue;
                    };
                    let inv = |i: usize| {
                        if self.pinned[i] {
                            0.0
                        } else {
                            self.inv_mass[i]
                        }
                    };
                    let inv_mass = [inv(p), inv(s), inv(s + 1)];
                    let (mut xp, mut xa, mut xb) =
                        (self.position[p], self.position[s], self.position[s + 1]);
                    let (mut vp, mut va, mut vb) =
                        (self.velocity[p], self.velocity[s], self.velocity[s + 1]);
                    resolve_segment_contact(
                        ContactBodies {
                            x: [&mut xp, &mut xa, &mut xb],
                            v: [&mut vp, &mut va, &mut vb],
                            inv_mass,
                        },
                        &contact,
                        material,
                    );
                    (self.position[p], self.position[s], self.position[s + 1]) = (xp, xa, xb);
                    (self.velocity[p], self.velocity[s], self.velocity[s + 1]) = (vp, va, vb);
                    events.rod(self.ids[p], rod, contact.depth);
                }
            }
        }
        self.rod_boxes = boxes;
        self.rod_order = order;
        self.rod_pairs = pairs;
    }
}

/// Above this many rods the rod pairs are found by cells of space (a crowd
/// of kites on a field spreads in two directions, where a sweep along one
/// pairs every kite with the whole row beside it); up to it, by a sweep.
const SWEEP_MAX_RODS: usize = 64;

/// Sweep and prune along the axis the rods spread most: sorts `order` by
/// the boxes' low end there and pushes both orders of every pair whose
/// boxes (grown by their node radii) overlap along it.
fn rod_pairs_by_sweep(
    boxes: &[((Vector3, Vector3), f64)],
    order: &mut [usize],
    pairs: &mut Vec<(usize, usize)>,
) {
    let axis = spread_axis(boxes);
    order.sort_by(|&a, &b| {
        boxes[a].0.0[axis]
            .total_cmp(&boxes[b].0.0[axis])
            .then(a.cmp(&b))
    });
    // The sweep along a rod stops where no later rod can reach it, however
    // wide that rod's nodes are.
    let widest = order.iter().map(|&r| boxes[r].1).fold(0.0, f64::max);
    for (k, &ra) in order.iter().enumerate() {
        let ((_, a_hi), a_radius) = boxes[ra];
        let reach = a_hi[axis] + a_radius + widest;
        for &rb in &order[k + 1..] {
            let ((b_lo, _), b_radius) = boxes[rb];
            if b_lo[axis] > reach {
                break;
            }
            if b_lo[axis] > a_hi[axis] + a_radius + b_radius {
                continue;
            }
            pairs.push((ra.min(rb), ra.max(rb)));
            pairs.push((ra.max(rb), ra.min(rb)));
        }
    }
}

/// The rod pairs whose boxes overlap (grown by their node radii, as
/// [`boxes_overlap`] tests them), both orders, found by cells of space as
/// wide as the widest grown box: two boxes that overlap share a cell. Each
/// rod of `order` goes into the cells its box meets (at most two along each
/// axis), `cells` holding `(cell, rod)` sorted; a pair that shares several
/// cells is pushed for each (the caller sorts and deduplicates).
fn rod_pairs_by_cells(
    boxes: &[((Vector3, Vector3), f64)],
    order: &[usize],
    cells: &mut Vec<(u64, usize)>,
    pairs: &mut Vec<(usize, usize)>,
) {
    // Each box is grown by its radius and by a little more than rounding
    // could take off the test's sums.
    let grown = |r: usize| {
        let ((lo, hi), radius) = boxes[r];
        let size = lo.abs().max().max(hi.abs().max());
        let pad = radius + 1e-9 * (1.0 + size);
        (lo.add_scalar(-pad), hi.add_scalar(pad))
    };
    let width = order
        .iter()
        .map(|&r| {
            let (lo, hi) = grown(r);
            (hi - lo).max()
        })
        .fold(f64::MIN_POSITIVE, f64::max);
    cells.clear();
    for &r in order {
        let (lo, hi) = grown(r);
        let cell = |x: f64| (x / width).floor() as i64;
        for i in cell(lo.x)..=cell(hi.x) {
            for j in cell(lo.y)..=cell(hi.y) {
                for k in cell(lo.z)..=cell(hi.z) {
                    // (Two cells may share a key: that only adds pairs the
                    // box test then drops.)
                    let key = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                        ^ (j as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
                        ^ (k as u64).wrapping_mul(0x1656_67B1_9E37_79F9);
                    cells.push((key, r));
                }
            }
        }
    }
    cells.sort_unstable();
    for run in cells.chunk_by(|a, b| a.0 == b.0) {
        for (n, &(_, ra)) in run.iter().enumerate() {
            for &(_, rb) in &run[n + 1..] {
                let reach = boxes[ra].1 + boxes[rb].1;
                if ra != rb && boxes_overlap(boxes[ra].0, boxes[rb].0, reach) {
                    pairs.push((ra.min(rb), ra.max(rb)));
                    pairs.push((ra.max(rb), ra.min(rb)));
                }
            }
        }
    }
}

/// The bounding box (lowest and highest corner) of a node set.
pub(crate) fn bounds(x: &[Vector3]) -> (Vector3, Vector3) {
    x.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

/// The axis (0, 1, 2) along which the boxes' centres spread most.
fn spread_axis(boxes: &[((Vector3, Vector3), f64)]) -> usize {
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for ((a, b), _) in boxes {
        let c = (a + b) / 2.0;
        lo = lo.inf(&c);
        hi = hi.sup(&c);
    }
    let spread = hi - lo;
    (0..3).fold(0, |best, k| if spread[k] > spread[best] { k } else { best })
}

/// Which of `chunks` the box of `o` meets (all for an unbounded one), into
/// `hits`.
fn chunks_met(o: &ObstacleRuntime, chunks: &[(Vector3, Vector3)], hits: &mut Vec<bool>) {
    hits.clear();
    hits.extend(chunks.iter().map(|c| match &o.bounds {
        Some(b) => boxes_overlap(*b, *c, 0.0),
        None => true,
    }));
}

/// Whether `x` is within `reach` of the box of `o` (always for an
/// unbounded one).
fn near_bounds(o: &ObstacleRuntime, x: &Vector3, reach: f64) -> bool {
    match &o.bounds {
        None => true,
        Some((lo, hi)) => (0..3).all(|k| x[k] >= lo[k] - reach && x[k] <= hi[k] + reach),
    }
}

/// Whether two bounding boxes, grown by `margin`, overlap (a NaN corner
/// counts as overlapping: on the safe side).
/// Whether the segment `a`-`b` may meet `o` this step: its chunk's box was
/// met (`hits`), or, for a segment across two chunks (every eighth, and a
/// line's end on a rod), which need not lie inside either chunk's box (a pole
/// may stand between its ends), its own swept box meets the obstacle's.
fn segment_near(
    hits: &[bool],
    o: &super::buffers::ObstacleRuntime,
    (a, b): (usize, usize),
    (position, velocity, radius): (&[Vector3], &[Vector3], &[f64]),
    dt: f64,
) -> bool {
    if a / CHUNK == b / CHUNK {
        return hits[a / CHUNK];
    }
    let Some(bounds) = o.bounds else {
        return true;
    };
    let ends = [a, b].map(|i| (position[i], position[i] - velocity[i] * dt));
    let (mut lo, mut hi) = (ends[0].0, ends[0].0);
    for (x, from) in ends {
        lo = lo.inf(&x).inf(&from);
        hi = hi.sup(&x).sup(&from);
    }
    boxes_overlap(bounds, (lo, hi), radius[a].max(radius[b]))
}

pub(crate) fn boxes_overlap(
    (alo, ahi): (Vector3, Vector3),
    (blo, bhi): (Vector3, Vector3),
    margin: f64,
) -> bool {
    (0..3).all(|k| !(alo[k] - margin > bhi[k] || blo[k] - margin > ahi[k]))
}

/// Whether the point at fraction `t` of the segment `a`-`b` of `radius` is
/// clear of its ends' spheres (touches there are the nodes').
fn within(t: f64, radius: f64, a: &Vector3, b: &Vector3) -> bool {
    let edge = (radius / (b - a).norm()).min(0.02);
    t > edge && t < 1.0 - edge
}

/// Two distinct elements of a slice, both mutable.
fn two_mut<T>(items: &mut [T], a: usize, b: usize) -> (&mut T, &mut T) {
    assert_ne!(a, b, "a segment joins two different particles");
    if a < b {
        let (left, right) = items.split_at_mut(b);
        (&mut left[a], &mut right[0])
    } else {
        let (left, right) = items.split_at_mut(a);
        (&mut right[0], &mut left[b])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    type RodBox = ((Vector3, Vector3), f64);

    /// The pairs the sweep finds that the contact pass keeps (their boxes
    /// overlap), sorted.
    fn swept(boxes: &[RodBox]) -> Vec<(usize, usize)> {
        let mut order: Vec<usize> = (0..boxes.len()).collect();
        let mut pairs = Vec::new();
        rod_pairs_by_sweep(boxes, &mut order, &mut pairs);
        pairs.retain(|&(a, b)| boxes_overlap(boxes[a].0, boxes[b].0, boxes[a].1 + boxes[b].1));
        pairs.sort_unstable();
        pairs
    }

    /// The pairs the cells find, sorted, each once (as the contact pass
    /// takes them).
    fn by_cells(boxes: &[RodBox]) -> Vec<(usize, usize)> {
        let order: Vec<usize> = (0..boxes.len()).collect();
        let (mut cells, mut pairs) = (Vec::new(), Vec::new());
        rod_pairs_by_cells(boxes, &order, &mut cells, &mut pairs);
        pairs.sort_unstable();
        pairs.dedup();
        pairs
    }

    #[test]
    fn cells_find_the_pairs_the_sweep_finds() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        // Rods of up to 2 m scattered in a 10 m cube (many overlaps), and
        // boxes that just touch through their radii.
        let mut boxes: Vec<RodBox> = (0..400)
            .map(|_| {
                let lo = Vector3::from_fn(|_, _| rng.random_range(-5.0..5.0));
                let size = Vector3::from_fn(|_, _| rng.random_range(0.0..2.0));
                ((lo, lo + size), rng.random_range(0.0..0.05))
            })
            .collect();
        let lo = Vector3::new(100.0, 3.0, -7.0);
        boxes.push(((lo, lo + Vector3::repeat(1.0)), 0.25));
        let next = lo + Vector3::new(1.5, 0.0, 0.0);
        boxes.push(((next, next + Vector3::repeat(1.0)), 0.25));
        let pairs = by_cells(&boxes);
        let sweep = swept(&boxes);
        let only_cells: Vec<_> = pairs.iter().filter(|p| !sweep.contains(p)).collect();
        let only_sweep: Vec<_> = sweep.iter().filter(|p| !pairs.contains(p)).collect();
        assert!(
            only_cells.is_empty() && only_sweep.is_empty(),
            "{only_cells:?} {only_sweep:?}"
        );
        assert!(pairs.contains(&(400, 401)) && pairs.contains(&(401, 400)));
        assert!(
            pairs.len() > 400,
            "{} pairs: the test must have overlaps",
            pairs.len()
        );
    }

    #[test]
    fn a_field_of_kites_pairs_each_kites_rods_only() {
        // Two crossing 1 m rods per kite, kites 20 m apart in a 30 x 30 grid
        // far from the origin: each rod pairs with its kite's other rod.
        let mut boxes = Vec::new();
        for i in 0..30 {
            for k in 0..30 {
                let c = Vector3::new(5_000.0 + 20.0 * i as f64, 25.0, -3_000.0 + 20.0 * k as f64);
                let spine = (
                    c - Vector3::new(0.5, 0.0, 0.05),
                    c + Vector3::new(0.5, 0.0, 0.05),
                );
                let spar = (
                    c - Vector3::new(0.05, 0.0, 0.5),
                    c + Vector3::new(0.05, 0.0, 0.5),
                );
                boxes.push((spine, 0.01));
                boxes.push((spar, 0.01));
            }
        }
        let pairs = by_cells(&boxes);
        assert_eq!(pairs, swept(&boxes));
        assert_eq!(pairs.len(), boxes.len());
        assert!(pairs.iter().all(|&(a, b)| a / 2 == b / 2 && a != b));
    }
}
