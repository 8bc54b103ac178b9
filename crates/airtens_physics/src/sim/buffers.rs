//! The step's working state: every particle's state in contiguous arrays,
//! structure by structure, and every element compiled to array indices
//! (built by `layout`, stepped by `substep`).

use super::cable_coupling::CableLinks;
use super::elements::{CableId, FoilId, ParticleId, RodId, TetherId};
use super::settings::Integrator;
use crate::Vector3;
use crate::forces::foil::{FoilAero, FoilModel};
use crate::forces::spring::SpringParams;
use crate::sim::solvers::chain::ChainSolver;
use crate::sim::solvers::implicit::{NodeCoupling, RodSolver};
use crate::structure::attachment::AttachPoint;
use crate::structure::motor::MotorLimits;
use crate::structure::rod::RodConstants;

/// A rod compiled to a contiguous range of particles.
#[derive(Clone, Debug)]
pub(crate) struct RodRuntime {
    pub id: RodId,
    pub first: usize,
    pub count: usize,
    pub constants: RodConstants,
    pub solver: RodSolver,
}

/// A cable compiled to attachment points.
#[derive(Clone, Debug)]
pub(crate) struct CableRuntime {
    pub id: CableId,
    pub ends: [AttachPoint; 2],
    pub params: SpringParams,
    pub motor: Option<(MotorLimits, f64)>,
    pub tension: f64,
    pub length: f64,
}

/// A foil compiled to attachment points.
#[derive(Clone, Debug)]
pub(crate) struct FoilRuntime {
    pub id: FoilId,
    pub corners: [AttachPoint; 3],
    pub split_masses: Option<[f64; 3]>,
    pub model: FoilModel,
    pub aero: Option<FoilAero>,
    /// The wind it felt in the last substep, m/s.
    pub wind: Vector3,
}

/// A tether compiled to its anchor position and an attachment point.
#[derive(Clone, Debug)]
pub(crate) struct TetherRuntime {
    pub id: TetherId,
    pub anchor: Vector3,
    pub anchor_velocity: Vector3,
    pub end: AttachPoint,
    /// The points the line runs through, from the anchor's side.
    pub via: Vec<AttachPoint>,
    /// The particles of `via`, and their implicit step (a segmented line).
    pub chain_nodes: Vec<usize>,
    pub chain: Option<ChainSolver>,
    /// The wind at each segment's middle in the last substep (for the
    /// drag's damping; zero for a line without drag).
    pub segment_winds: Vec<Vector3>,
    pub params: SpringParams,
    pub drag: crate::forces::line::LineDrag,
    pub reel_rate: f64,
    pub limits: MotorLimits,
    pub winch: Option<crate::structure::winch::Winch>,
    pub tension: f64,
    pub length: f64,
    /// The pull on the anchor, N.
    pub pull: Vector3,
}

impl TetherRuntime {
    /// How many straight segments it has.
    pub fn segments(&self) -> usize {
        self.via.len() + 1
    }

    /// One segment's spring (a share of the whole line's).
    pub fn segment_params(&self) -> SpringParams {
        let n = self.segments() as f64;
        SpringParams {
            rest_length: self.params.rest_length / n,
            stiffness: self.params.stiffness * n,
            damping: self.params.damping * n,
        }
    }

    /// Its points after the anchor: `via`, then the end.
    pub fn points(&self) -> impl Iterator<Item = &AttachPoint> {
        self.via.iter().chain(std::iter::once(&self.end))
    }

    /// The segments between its points (every one but the anchor's), from
    /// the anchor's side.
    pub fn inner_segments(&self) -> impl Iterator<Item = [AttachPoint; 2]> + '_ {
        (0..self.via.len()).map(|k| self.inner_segment(k))
    }

    /// The `k`-th of [`Self::inner_segments`]: from `via[k]` to the next point.
    pub fn inner_segment(&self, k: usize) -> [AttachPoint; 2] {
        [
            self.via[k],
            self.via.get(k + 1).copied().unwrap_or(self.end),
        ]
    }

    /// Every attachment point moved by `f` (islands re-index them).
    pub fn shift_points(&mut self, f: impl Fn(AttachPoint) -> AttachPoint) {
        self.end = f(self.end);
        for p in &mut self.via {
            *p = f(*p);
        }
        for (n, p) in self.chain_nodes.iter_mut().zip(&self.via) {
            *n = p.i;
        }
    }
}

/// An obstacle as the step sees it.
#[derive(Clone, Debug)]
pub(crate) struct ObstacleRuntime {
    pub id: super::elements::ObstacleId,
    pub shape: crate::contact::obstacle::Shape,
    pub placement: crate::contact::obstacle::Placement,
    pub material: crate::contact::ground::GroundMaterial,
    /// A world box around it over the whole advance (`None`: unbounded).
    pub bounds: Option<(Vector3, Vector3)>,
    /// Whether it passed its checks (one that did not is left out until it
    /// is fixed).
    pub active: bool,
    /// Whether it moves or turns (its box is then taken at every advance).
    pub moving: bool,
}

impl ObstacleRuntime {
    /// Takes `from`'s shape, placement and material, and its box if it is
    /// still (the box over the advance of a moving one is the advance's).
    pub fn take(&mut self, from: &super::elements::Obstacle) {
        self.placement.clone_from(&from.placement);
        self.material = from.material;
        if self.shape != from.shape {
            self.shape.clone_from(&from.shape);
        }
        let p = &self.placement;
        self.moving = p.velocity != Vector3::zeros() || p.angular_velocity != Vector3::zeros();
        if !self.moving {
            self.bounds = p.world_bounds(&self.shape, 0.0);
        }
    }
}

/// Calls the macro `$m` with the names of the arrays of [`Buffers`] that
/// hold one row per particle (then `$extra`), so that the code that splits,
/// copies and appends rows names them in one place.
macro_rules! particle_columns {
    ($m:ident $(, $extra:ident)*) => {
        $m!(
            ids,
            user_data,
            position,
            velocity,
            force,
            external,
            mass,
            inv_mass,
            radius,
            pinned,
            tick_start_position,
            coupling
            $(, $extra)*
        )
    };
}
pub(crate) use particle_columns;

/// The arrays.
#[derive(Default, Debug)]
pub(crate) struct Buffers {
    pub ids: Vec<ParticleId>,
    /// The row of each particle by its handle's slot (`usize::MAX`: none).
    pub slot_to_index: Vec<usize>,
    pub user_data: Vec<u64>,
    pub position: Vec<Vector3>,
    pub velocity: Vec<Vector3>,
    pub force: Vec<Vector3>,
    pub external: Vec<Vector3>,
    pub mass: Vec<f64>,
    pub inv_mass: Vec<f64>,
    pub radius: Vec<f64>,
    /// Structure (connected group) of each particle.
    pub group: Vec<usize>,
    /// First particle of each group (structures are contiguous), and the
    /// particle count at the end.
    pub group_start: Vec<usize>,
    /// Particles held still (frozen by the user or by an error).
    pub pinned: Vec<bool>,
    /// Name of each group, for messages.
    pub group_names: Vec<String>,
    /// Groups frozen because their state went non-finite.
    pub group_frozen: Vec<bool>,
    /// Positions at the start of the advance, restored into a group that goes non-finite.
    pub tick_start_position: Vec<Vector3>,
    pub rods: Vec<RodRuntime>,
    pub cables: Vec<CableRuntime>,
    pub foils: Vec<FoilRuntime>,
    pub tethers: Vec<TetherRuntime>,
    pub obstacles: Vec<ObstacleRuntime>,
    /// Where each obstacle is in `obstacles`.
    pub obstacle_index: std::collections::HashMap<super::elements::ObstacleId, usize>,
    pub dt: f64,
    pub wind: Vector3,
    pub gravity: Vector3,
    pub air_density: f64,
    pub integrator: Integrator,
    /// Particles that are no rod's node (advanced on their own by the implicit integrator).
    pub free: Vec<usize>,
    /// Per particle: the tether's and the foils' linearisation taken into
    /// the implicit step, refreshed when the rods' matrices are.
    pub coupling: Vec<NodeCoupling>,
    /// Steps since the couplings were refreshed, and the step they were for.
    pub coupling_age: u32,
    pub coupling_dt: f64,
    /// The cables' implicit terms.
    pub cable_links: CableLinks,
    /// A segment of a segmented tether went taut or slack since its terms
    /// were built: rebuild them in this substep (a stiff line segment left
    /// out of the implicit step would be unstable).
    pub links_stale: bool,
    /// Scratch: this step's velocity change of every particle.
    pub dv: Vec<Vector3>,
    /// The rod each particle is a node of (`usize::MAX` for none).
    pub rod_of: Vec<usize>,
    /// Scratch: each rod's bounding box and largest node radius.
    pub rod_boxes: Vec<((Vector3, Vector3), f64)>,
    /// Scratch: rods sorted along the sweep axis, and the candidate pairs.
    pub rod_order: Vec<usize>,
    pub rod_pairs: Vec<(usize, usize)>,
    /// Scratch: `(cell, rod)` for the rod pairs of a large world.
    pub rod_cells: Vec<(u64, usize)>,
    /// Scratch: the rod and line segments checked against obstacles.
    pub segment_scratch: Vec<(usize, usize)>,
    /// Scratch: the boxes of runs of particles, and which of them an
    /// obstacle meets (the obstacles' broad phase).
    pub chunk_scratch: Vec<(Vector3, Vector3)>,
    pub chunk_hits: Vec<bool>,
    /// Scratch: the obstacles within the particles' box this step.
    pub reached_scratch: Vec<usize>,
    /// Scratch: the fraction of its step each rod, then each particle, goes
    /// back to.
    pub rollback_scratch: Vec<f64>,
    /// Scratch: the particle of each rod, then each particle, that touched
    /// the ground first in this step's impacts.
    pub ground_first_scratch: Vec<usize>,
    /// Foils that felt a non-finite wind: the foil, where, what, and when.
    pub wind_failures: Vec<(FoilId, Vector3, Vector3, f64)>,
    /// Whether laying these arrays out refused an element (one that may
    /// become valid when others change: the world is then laid out again
    /// whole at the next change, see `relayout`).
    pub refused: bool,
}

impl Buffers {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Where the structures from `g` on begin in the element lists: rods,
    /// cables, foils and tethers (each list is in structure order).
    pub fn elements_from(&self, g: usize) -> [usize; 4] {
        let (group, first) = (&self.group, self.group_start[g]);
        [
            self.rods.partition_point(|r| r.first < first),
            self.cables.partition_point(|c| group[c.ends[0].i] < g),
            self.foils.partition_point(|f| group[f.corners[0].i] < g),
            self.tethers.partition_point(|t| group[t.end.i] < g),
        ]
    }

    /// Moves every element's particle indices by `by` (the arrays were
    /// re-indexed: split off from others, or about to join them after
    /// others). The cable terms move on their own.
    pub fn shift_elements(&mut self, by: isize) {
        for r in &mut self.rods {
            r.first = r
                .first
                .checked_add_signed(by)
                .expect("a shifted index stays in range");
        }
        for c in &mut self.cables {
            c.ends = c.ends.map(|p| p.shifted(by));
        }
        for f in &mut self.foils {
            f.corners = f.corners.map(|p| p.shifted(by));
        }
        for t in &mut self.tethers {
            t.shift_points(|p| p.shifted(by));
        }
    }

    /// Whether every given position, velocity and mass is finite (a quick
    /// test before [`Self::freeze_groups`] looks particle by particle).
    pub fn given_finite(&self) -> bool {
        self.all_finite() && self.mass.iter().sum::<f64>().is_finite()
    }

    /// Whether every particle's state is finite (one sum per coordinate: a
    /// NaN or an infinity anywhere makes the sum non-finite).
    pub fn all_finite(&self) -> bool {
        let mut sum = 0.0;
        for (x, v) in self.position.iter().zip(&self.velocity) {
            sum += x.x + x.y + x.z + v.x + v.y + v.z;
        }
        sum.is_finite()
    }
}
