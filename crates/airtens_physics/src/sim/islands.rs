//! Structures stepped in parallel. Structures (kites) share nothing but the
//! wind, and rod contacts between them need them close. When an advance has
//! enough work and the structures split into runs whose boxes lie far apart,
//! each run (an island) is moved into arrays of its own and steps the whole
//! advance on a thread of the [`Parallel`] given. The islands then keep the
//! structures from advance to advance (the simulation reads and writes each
//! island's arrays in their place) for as long as their boxes stay apart and
//! the world's structures do not change; only then is everything moved back
//! into the shared arrays ([`Islands::release`]). An island steps exactly as
//! the same structures do in the shared arrays (the layout keeps each
//! structure's particles contiguous and its elements in order), so a
//! trajectory is the same bit for bit with or without islands, and whatever
//! the thread count.

use super::buffers::{Buffers, particle_columns};
use super::clock::StepClock;
use super::contacts::{bounds, boxes_overlap};
use super::elements::{Particle, ParticleId};
use super::events::{Events, Warning};
use super::force_law::ForceLaw;
use super::ids::Slots;
use super::parallel::{Parallel, run_each};
use super::settings::Settings;
use super::validate::Frozen;
use crate::Vector3;
use crate::wind::{WindSample, WindState};

/// An advance is split only if it has at least this many particle steps
/// (below that, handing work to another thread costs more than it saves).
pub const PARALLEL_MIN_WORK: u64 = 256;

/// Kites (structures) per thread below which the work an advance does once
/// per kite (reading the elements' parameters, measuring the kites) stays on
/// the calling thread: handing a share to another thread costs about what
/// that work does for this many.
pub(crate) const SHARE_PER_THREAD: usize = 128;

/// Islands' boxes at the start of an advance must be this far apart, plus
/// twice the largest particle radius and twice the distance the fastest
/// particle covers in the advance at its speed, m.
pub const ISLAND_GAP: f64 = 1.0;

/// A run of whole structures stepped on its own for one advance.
#[derive(Default)]
struct Island {
    buffers: Buffers,
    /// Its first particle and first structure in the shared arrays.
    first: usize,
    first_group: usize,
    events: Events,
    /// Structures frozen during the advance, with the time.
    frozen: Vec<(Frozen, f64)>,
    /// Box of every position it took during the advance.
    swept: (Vector3, Vector3),
}

/// How far apart islands' boxes must lie for an advance of `steps` steps of
/// `dt` (see [`ISLAND_GAP`]), with `widest` the largest particle radius and
/// `fastest` the fastest particle's speed, m.
fn island_gap(widest: f64, fastest: f64, steps: u64, dt: f64) -> f64 {
    ISLAND_GAP + 2.0 * widest + 2.0 * fastest * steps as f64 * dt
}

/// A box: its lowest and highest corners, m.
type Box3 = (Vector3, Vector3);

/// The islands' storage, kept between advances so that splitting allocates
/// little once the sizes have been seen.
#[derive(Default)]
pub(crate) struct Islands {
    islands: Vec<Island>,
    /// How many of `islands` hold the structures between advances (0: the
    /// shared arrays hold them; else their element lists are empty and
    /// their particle rows are stale).
    held: usize,
    winds: Vec<WindSample>,
    cuts: Vec<usize>,
    /// Scratch of the cuts: boxes of the structures before and after each
    /// boundary (`before` also holds the held islands' boxes).
    before: Vec<Box3>,
    after: Vec<Box3>,
    warned: bool,
}

/// What an island step needs besides the arrays.
pub(crate) struct IslandStep<'a> {
    pub steps: u64,
    pub first_step: u64,
    /// Where the current `dt` took over.
    pub clock: StepClock,
    pub settings: &'a Settings,
    pub laws: &'a [Box<dyn ForceLaw>],
    pub pool: &'a dyn Parallel,
}

impl Islands {
    /// Runs the advance's substeps in islands if it allows it, returning the
    /// number of islands used (0 when it did not split: the caller then steps
    /// the shared arrays). Contacts and warnings go into `events`, frozen
    /// structures (with the shared arrays' group index and the time) into
    /// `frozen`.
    pub(crate) fn run(
        &mut self,
        b: &mut Buffers,
        wind: &mut WindState,
        step: IslandStep<'_>,
        events: &mut Events,
        frozen: &mut Vec<(Frozen, f64)>,
    ) -> usize {
        let IslandStep {
            steps,
            first_step,
            clock,
            settings,
            laws,
            pool,
        } = step;
        let allowed = settings.islands
            && pool.threads() >= 2
            && b.group_start.len() >= 3
            && (b.len() as u64) * steps >= PARALLEL_MIN_WORK;
        if self.held > 0 && !(allowed && self.held_apart(steps, b.dt)) {
            self.release(b);
        }
        if !allowed {
            return 0;
        }
        if self.held == 0 {
            let widest = b.radius.iter().copied().fold(0.0, f64::max);
            if !choose_cuts(
                b,
                steps,
                pool.threads(),
                widest,
                &mut self.cuts,
                (&mut self.before, &mut self.after),
            ) {
                return 0;
            }
            let count = self.cuts.len() - 1;
            self.islands
                .resize_with(self.islands.len().max(count), Island::default);
            split(b, &self.cuts, &mut self.islands[..count]);
            self.held = count;
        }
        let count = self.held;
        for island in &mut self.islands[..count] {
            island.buffers.obstacles.clone_from(&b.obstacles);
        }
        let dt = b.dt;
        let widest = self.islands[..count]
            .iter()
            .flat_map(|island| island.buffers.radius.iter().copied())
            .fold(0.0, f64::max);
        self.winds.clear();
        self.winds.extend((0..steps).map(|_| wind.step(dt)));
        let wind = &*wind;

        let winds = &self.winds[..];
        run_each(
            pool,
            self.islands[..count]
                .iter_mut()
                .map(|island| move || island.run(winds, wind, settings, laws, (first_step, clock))),
        );

        let islands = &mut self.islands[..count];
        if !self.warned && swept_boxes_meet(islands, widest) {
            self.warned = true;
            events.warnings.push(Warning::IslandsMet);
        }
        for island in islands.iter_mut() {
            events
                .ground_contacts
                .append(&mut island.events.ground_contacts);
            events.rod_contacts.append(&mut island.events.rod_contacts);
            for c in island.events.obstacle_contacts.drain(..) {
                events.obstacle(c);
            }
            frozen.extend(island.frozen.drain(..).map(|(mut f, time)| {
                f.group += island.first_group;
                (f, time)
            }));
            b.wind_failures.append(&mut island.buffers.wind_failures);
        }
        b.wind = self.winds.last().expect("at least one step").velocity;
        count
    }

    /// Moves the structures the islands hold back into the shared arrays
    /// (nothing if they hold none): before the shared arrays are stepped,
    /// laid out again or read whole.
    pub(crate) fn release(&mut self, b: &mut Buffers) {
        let held = std::mem::take(&mut self.held);
        merge(b, &mut self.islands[..held]);
    }

    /// Calls `f` with each array that holds structures now and the shared
    /// index of its first structure: the held islands', in order, or the
    /// shared arrays alone.
    pub(crate) fn for_each_holder(
        &mut self,
        b: &mut Buffers,
        mut f: impl FnMut(&mut Buffers, usize),
    ) {
        if self.held == 0 {
            f(b, 0);
        }
        for island in &mut self.islands[..self.held] {
            f(&mut island.buffers, island.first_group);
        }
    }

    /// Calls `f` with each array that holds structures now, as
    /// [`Self::for_each_holder`] does, each held island's on a thread of
    /// `pool` when they hold at least [`SHARE_PER_THREAD`] structures each
    /// on average.
    pub(crate) fn each_holder_in(
        &mut self,
        b: &mut Buffers,
        pool: &dyn Parallel,
        f: &(dyn Fn(&mut Buffers) + Sync),
    ) {
        let structures = b.group_start.len().saturating_sub(1);
        if self.held < 2 || pool.threads() < 2 || structures < SHARE_PER_THREAD * self.held {
            return self.for_each_holder(b, |b, _| f(b));
        }
        run_each(
            pool,
            self.islands[..self.held].iter_mut().map(|island| {
                let d = &mut island.buffers;
                move || f(d)
            }),
        );
    }

    /// Copies the `touched` particles' state into the rows that hold them
    /// (the shared arrays' or an island's), forces cleared; returns how many
    /// rows it copied (see [`Buffers::load_touched_particles`]).
    pub(crate) fn load_touched_particles(
        &mut self,
        b: &mut Buffers,
        particles: &Slots<Particle>,
        touched: &[ParticleId],
    ) -> usize {
        let islands = &mut self.islands[..self.held];
        if islands.is_empty() {
            return b.load_touched_particles(particles, touched);
        }
        let mut copied = 0;
        for &id in touched {
            let Some(&i) = b.slot_to_index.get(id.index() as usize) else {
                continue;
            };
            let (true, Some(p)) = (b.ids.get(i) == Some(&id), particles.get(id)) else {
                continue;
            };
            let k = islands.partition_point(|island| island.first <= i) - 1;
            let island = &mut islands[k];
            island.buffers.load_particle(i - island.first, p);
            copied += 1;
        }
        for island in islands {
            island.buffers.force.fill(Vector3::zeros());
        }
        copied
    }

    /// Whether the held islands' boxes still lie apart by the gap an
    /// advance of `steps` steps of `dt` needs (see [`ISLAND_GAP`]).
    fn held_apart(&mut self, steps: u64, dt: f64) -> bool {
        let islands = &self.islands[..self.held];
        let (mut widest, mut fastest) = (0.0f64, 0.0f64);
        for d in islands.iter().map(|island| &island.buffers) {
            widest = d.radius.iter().copied().fold(widest, f64::max);
            fastest = d.velocity.iter().map(|v| v.norm()).fold(fastest, f64::max);
        }
        let gap = island_gap(widest, fastest, steps, dt);
        if !gap.is_finite() {
            return false;
        }
        let boxes = &mut self.before;
        boxes.clear();
        boxes.extend(
            islands
                .iter()
                .map(|island| bounds(&island.buffers.position)),
        );
        boxes
            .iter()
            .enumerate()
            .all(|(i, &a)| boxes[i + 1..].iter().all(|&c| !boxes_overlap(a, c, gap)))
    }
}

/// Chooses where to split (structure indices, first 0 and last the count)
/// into at most `threads` runs of about equal particle count, for an advance
/// the caller found large enough. Each cut is the structure boundary nearest
/// its share of the particles (within a quarter of the structures of it)
/// where every structure before it lies apart from every structure after
/// it, so the runs' boxes lie apart pairwise: a field of kites spawned row
/// by row splits between two rows even when its middle falls inside one.
/// False if no cut separates (`widest` is the largest particle radius);
/// `before` and `after` are scratch.
fn choose_cuts(
    b: &Buffers,
    steps: u64,
    threads: usize,
    widest: f64,
    cuts: &mut Vec<usize>,
    (before, after): (&mut Vec<Box3>, &mut Vec<Box3>),
) -> bool {
    let groups = b.group_start.len() - 1;
    let n = b.len();
    let runs = threads.min(groups);
    if runs < 2 {
        return false;
    }
    let fastest = b.velocity.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let gap = island_gap(widest, fastest, steps, b.dt);
    if !gap.is_finite() {
        return false;
    }
    // The box of the structures before each boundary, and from it on:
    // each structure's box (in `after`, once), then their running unions.
    let union = |(alo, ahi): Box3, (blo, bhi): Box3| (alo.inf(&blo), ahi.sup(&bhi));
    let empty = bounds(&[]);
    after.clear();
    after.extend(
        b.group_start
            .windows(2)
            .map(|w| bounds(&b.position[w[0]..w[1]])),
    );
    after.push(empty);
    before.clear();
    before.push(empty);
    for &group in &after[..groups] {
        let last = *before.last().expect("the empty box");
        before.push(union(last, group));
    }
    for g in (0..groups).rev() {
        after[g] = union(after[g + 1], after[g]);
    }
    let separates = |g: usize| !boxes_overlap(before[g], after[g], gap);
    let reach = (groups / (2 * runs)).max(1);
    cuts.clear();
    cuts.push(0);
    for k in 1..runs {
        let target = k * n / runs;
        let g0 = b.group_start.partition_point(|&p| p < target).min(groups);
        let last = *cuts.last().expect("cuts");
        let nearest = (0..=reach)
            .flat_map(|d| [g0.checked_sub(d), Some(g0 + d)])
            .flatten()
            .find(|&g| g > last && g < groups && separates(g));
        if let Some(g) = nearest {
            cuts.push(g);
        }
    }
    cuts.push(groups);
    cuts.len() >= 3
}

/// Whether any two islands' swept boxes came within contact range
/// (`widest` is the largest particle radius).
fn swept_boxes_meet(islands: &[Island], widest: f64) -> bool {
    let reach = 2.0 * widest;
    islands.iter().enumerate().any(|(i, a)| {
        islands[i + 1..]
            .iter()
            .any(|c| boxes_overlap(a.swept, c.swept, reach))
    })
}

/// Moves the structures `cuts[k]..cuts[k + 1]` of the shared arrays into
/// island `k`, re-indexed from 0. The shared element lists are left empty.
fn split(b: &mut Buffers, cuts: &[usize], islands: &mut [Island]) {
    let mut rods_before = 0;
    for (island, w) in islands.iter_mut().zip(cuts.windows(2)) {
        let (g0, g1) = (w[0], w[1]);
        let (p0, p1) = (b.group_start[g0], b.group_start[g1]);
        island.first = p0;
        island.first_group = g0;
        let d = &mut island.buffers;
        macro_rules! copy {
            ($($field:ident),*) => {$(
                d.$field.clear();
                d.$field.extend_from_slice(&b.$field[p0..p1]);
            )*};
        }
        particle_columns!(copy);
        d.group.clear();
        d.group.extend(b.group[p0..p1].iter().map(|g| g - g0));
        d.group_start.clear();
        d.group_start
            .extend(b.group_start[g0..=g1].iter().map(|p| p - p0));
        d.group_frozen.clear();
        d.group_frozen.extend_from_slice(&b.group_frozen[g0..g1]);
        d.group_names.clear();
        d.group_names.extend_from_slice(&b.group_names[g0..g1]);
        d.dv.clear();
        d.dv.resize(p1 - p0, Vector3::zeros());

        // (The islands before this one took their elements already.)
        let [rods, cables, foils, tethers] = b.elements_from(g1);
        d.rods.clear();
        d.rods.extend(b.rods.drain(..rods));
        d.cables.clear();
        d.cables.extend(b.cables.drain(..cables));
        d.foils.clear();
        d.foils.extend(b.foils.drain(..foils));
        d.tethers.clear();
        d.tethers.extend(b.tethers.drain(..tethers));
        d.shift_elements(-(p0 as isize));
        d.rod_of.clear();
        d.rod_of.extend(
            b.rod_of[p0..p1]
                .iter()
                .map(|&r| if r == usize::MAX { r } else { r - rods_before }),
        );
        rods_before += rods;
        let free = b.free.partition_point(|&i| i < p0)..b.free.partition_point(|&i| i < p1);
        d.free.clear();
        d.free.extend(b.free[free].iter().map(|i| i - p0));

        b.cable_links
            .move_front_into(g1, p0, g0, &mut d.cable_links);

        d.obstacles.clone_from(&b.obstacles);
        d.dt = b.dt;
        d.wind = b.wind;
        d.gravity = b.gravity;
        d.air_density = b.air_density;
        d.integrator = b.integrator;
        d.coupling_age = b.coupling_age;
        d.coupling_dt = b.coupling_dt;
    }
    debug_assert!(b.rods.is_empty() && b.cables.is_empty());
    debug_assert!(b.foils.is_empty() && b.tethers.is_empty());
    // While the islands hold the structures nothing reads the shared rows
    // but the handles (which find a particle's island): the rest is freed.
    let ids = std::mem::take(&mut b.ids);
    macro_rules! free {
        ($($field:ident),*) => {$(
            b.$field = Vec::new();
        )*};
    }
    particle_columns!(free);
    b.ids = ids;
}

/// Moves every island's state back into the shared arrays, in order: the
/// islands hold every structure, so the particle rows (freed by [`split`];
/// while islands hold them, the simulation writes the particles' inputs
/// into the islands' rows) are the islands' rows one after the other.
fn merge(b: &mut Buffers, islands: &mut [Island]) {
    if islands.is_empty() {
        return;
    }
    macro_rules! clear {
        ($($field:ident),*) => {$(
            b.$field.clear();
        )*};
    }
    particle_columns!(clear);
    for island in islands.iter_mut() {
        let (p0, g0) = (island.first, island.first_group);
        let d = &mut island.buffers;
        debug_assert_eq!(b.position.len(), p0, "the islands hold every row, in order");
        macro_rules! append {
            ($($field:ident),*) => {$(
                b.$field.extend_from_slice(&d.$field);
            )*};
        }
        particle_columns!(append);
        let g1 = g0 + d.group_frozen.len();
        b.group_frozen[g0..g1].copy_from_slice(&d.group_frozen);
        d.shift_elements(p0 as isize);
        b.rods.append(&mut d.rods);
        b.cables.append(&mut d.cables);
        b.foils.append(&mut d.foils);
        b.tethers.append(&mut d.tethers);
        b.cable_links.append_from(&mut d.cable_links, p0, g0);
        b.coupling_age = d.coupling_age;
        b.coupling_dt = d.coupling_dt;
    }
}

impl Island {
    /// Steps the island through the advance, one substep per wind sample.
    fn run(
        &mut self,
        winds: &[WindSample],
        wind: &WindState,
        settings: &Settings,
        laws: &[Box<dyn ForceLaw>],
        (first_step, clock): (u64, StepClock),
    ) {
        self.events.clear();
        self.frozen.clear();
        self.swept = bounds(&self.buffers.position);
        for (s, &sample) in winds.iter().enumerate() {
            let time = clock.time_at(first_step + s as u64);
            let air = wind.air(sample, time);
            self.buffers.substep(&air, settings, laws, &mut self.events);
            if !self.buffers.all_finite() {
                for f in self.buffers.freeze_groups() {
                    self.frozen.push((f, time));
                }
            }
            let (lo, hi) = bounds(&self.buffers.position);
            self.swept = (self.swept.0.inf(&lo), self.swept.1.sup(&hi));
        }
    }
}
