//! The engine's stable step: its estimate of the longest step its integrator
//! takes without going unstable, and what sets it. With the explicit
//! integrator that is the bound of every spring, cable and tether (see
//! [`crate::sim::solvers::integrator::StabilityBound`]) and of the foils' aerodynamic
//! damping. With the implicit rods the rods, cables, tethers and lines are in
//! the step's matrices, and what stays explicit is the foils' aerodynamic
//! damping outside their normal (the normal's is in the matrices too): a
//! foil's force changes with the air's speed relative to it, and an explicit
//! damping `lambda` on the foil's mass `m` is stable for steps below
//! `2 m / lambda`. The estimate is taken at the state the simulation is in;
//! it falls as the airspeed rises.
//!
//! The ground adds a limit that is not one of stability: a particle diving
//! toward it is put back on it after the step, and a step that lets it
//! sink far below its neighbours kinks its rod and can blow the structure
//! up (a kite flown into the ground at 30 m/s under a 400 N line did, at
//! 15.6 ms). So a particle within [`GROUND_REACH`] seconds of the ground at
//! its downward speed `w` limits the step to [`GROUND_TRAVEL`]` / w`: the
//! plugin's chosen step takes more substeps through the impact and goes
//! back to its step once the kite lies still or has climbed away.

use super::ParticleId;
use super::buffers::Buffers;
use super::elements::FoilId;
use super::settings::Integrator;
use crate::Vector3;
use crate::forces::foil::foil_aero_with;
use crate::sim::solvers::implicit::Mat3;

/// Simulated seconds between two estimates of the whole world (taken also
/// at the first advance after the world was laid out whole; structures laid
/// out on their own, a kite spawned, are estimated after their first advance
/// and join the estimate that stands, and a removal leaves it standing): the
/// foils' damping changes with the flight, slowly next to a step.
pub const ESTIMATE_EVERY: f64 = 0.25;

/// How far a particle diving toward the ground may travel in one step, m
/// ([`StableLimit::GroundApproach`]).
pub const GROUND_TRAVEL: f64 = 0.05;

/// How far ahead a particle's dive toward the ground is looked at, s: twice
/// [`ESTIMATE_EVERY`], so that an estimate sees an impact coming before the
/// step that makes it.
pub const GROUND_REACH: f64 = 2.0 * ESTIMATE_EVERY;

/// What sets the stable step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StableLimit {
    /// Nothing: no element limits the step (no foil in the air yet).
    #[default]
    Nothing,
    /// The explicit integrator's bound on the rods, cables and tethers.
    Springs,
    /// A foil's aerodynamic damping that the step leaves explicit.
    Foil(FoilId),
    /// A particle diving toward the ground (see the module's doc).
    GroundApproach(ParticleId),
}

/// The engine's estimate of its longest stable step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StableStep {
    /// The step, s (infinite when nothing limits it).
    pub step: f64,
    /// What sets it.
    pub limit: StableLimit,
}

impl Default for StableStep {
    fn default() -> Self {
        StableStep {
            step: f64::INFINITY,
            limit: StableLimit::Nothing,
        }
    }
}

impl StableStep {
    /// The shorter of the two.
    pub(crate) fn min(self, other: StableStep) -> StableStep {
        if other.step < self.step { other } else { self }
    }
}

/// The difference step of the foils' damping, m/s (as in the implicit
/// step's own linearisation).
const VELOCITY_STEP: f64 = 1e-2;

impl Buffers {
    /// The stable step at the current state (see the module's doc), with
    /// the ground's limit when there is a `ground`.
    pub(crate) fn stable_step(&self, ground: bool) -> StableStep {
        let springs = match self.integrator {
            Integrator::SymplecticEuler => StableStep {
                step: self.stability_limit(),
                limit: StableLimit::Springs,
            },
            Integrator::ImplicitRods => StableStep::default(),
        };
        let approach = if ground {
            self.ground_approach_step()
        } else {
            StableStep::default()
        };
        self.foils_stable_step().min(springs).min(approach)
    }

    /// [`GROUND_TRAVEL`] over the downward speed of the fastest particle
    /// that would reach the ground within [`GROUND_REACH`] seconds at it
    /// (held particles left out).
    fn ground_approach_step(&self) -> StableStep {
        let mut best = StableStep::default();
        for i in 0..self.position.len() {
            let down = -self.velocity[i].y;
            let gap = self.position[i].y - self.radius[i];
            if self.pinned[i] || down.is_nan() || down <= 0.0 || gap > down * GROUND_REACH {
                continue;
            }
            best = best.min(StableStep {
                step: GROUND_TRAVEL / down,
                limit: StableLimit::GroundApproach(self.ids[i]),
            });
        }
        best
    }

    /// The shortest `2 m / lambda` of the foils: `lambda` the largest
    /// damping (eigenvalue of the symmetric part of `-dF/dv`, `v` the foil's
    /// velocity, by central differences) that the integrator leaves
    /// explicit, `m` the masses the foil's force is shared by.
    fn foils_stable_step(&self) -> StableStep {
        let b = self;
        let mut best = StableStep::default();
        for f in &b.foils {
            // A foil held still (frozen, its structure gone non-finite, or
            // pinned) steps nothing.
            let held =
                |c: &crate::structure::attachment::AttachPoint| b.pinned[c.i] && b.pinned[c.j];
            if f.corners.iter().all(held) {
                continue;
            }
            let x = f.corners.map(|c| c.sample(&b.position));
            let v = f.corners.map(|c| c.sample(&b.velocity));
            let wind = f.wind;
            let force =
                |dv: Vector3| foil_aero_with(&x, &v.map(|v| v + dv), &wind, b.air_density, f.model);
            let Some(aero) = force(Vector3::zeros()) else {
                continue;
            };
            let mut jacobian = Mat3::zeros();
            for axis in 0..3 {
                let mut e = Vector3::zeros();
                e[axis] = VELOCITY_STEP;
                let (Some(plus), Some(minus)) = (force(e), force(-e)) else {
                    continue;
                };
                jacobian.set_column(axis, &(-(plus.force - minus.force) / (2.0 * VELOCITY_STEP)));
            }
            let mut damping = (jacobian + jacobian.transpose()) * 0.5;
            if b.integrator == Integrator::ImplicitRods {
                // The normal's damping is in the matrices.
                let n = aero.frame.normal;
                let gamma = n.dot(&(damping * n)).max(0.0);
                damping -= n * n.transpose() * gamma;
            }
            let lambda = damping
                .symmetric_eigenvalues()
                .iter()
                .copied()
                .fold(0.0, f64::max);
            let masses = f
                .split_masses
                .unwrap_or_else(|| f.corners.map(|c| c.sample_scalar(&b.mass)));
            let mass: f64 = masses.iter().sum();
            if lambda > 0.0 && mass > 0.0 && lambda.is_finite() {
                best = best.min(StableStep {
                    step: 2.0 * mass / lambda,
                    limit: StableLimit::Foil(f.id),
                });
            }
        }
        best
    }
}
