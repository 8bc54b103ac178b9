//! The continuous-time equations of motion of a simulation, `M a = f(x, v)`,
//! in its mean wind: the same force code the step runs (gravity, rods,
//! cables, foils, tethers, external forces and your force laws), evaluated
//! at any state of the free particles without integrating. The trim solve
//! and the linear stability analysis (`crate::analysis`) are built on it.

use super::buffers::Buffers;
use super::events::SimulationError;
use super::force_law::ForceLaw;
use super::layout::compile;
use super::{ParticleId, Simulation};
use crate::Vector3;
use crate::forces::foil::foil_aero_with;
use crate::wind::WindState;
use nalgebra::{DMatrix, DVector};

/// One kind of force, to evaluate (or differentiate) a part of `f(x, v)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ForceTerm {
    /// Each particle's constant external force.
    External,
    /// Weight.
    Gravity,
    /// The rods' segment springs and end-to-end dampers.
    RodStretch,
    /// The rods' torsion (bending) springs.
    RodBending,
    /// Cables.
    Cables,
    /// Lift and drag on the foils.
    Foils,
    /// Tethers.
    Tethers,
    /// The force laws registered with the simulation.
    ForceLaws,
}

impl ForceTerm {
    /// Every term: the whole of `f(x, v)`.
    pub const ALL: [ForceTerm; 8] = [
        ForceTerm::External,
        ForceTerm::Gravity,
        ForceTerm::RodStretch,
        ForceTerm::RodBending,
        ForceTerm::Cables,
        ForceTerm::Foils,
        ForceTerm::Tethers,
        ForceTerm::ForceLaws,
    ];
}

/// The equations of motion of a simulation's free particles (not frozen,
/// with a positive mass) in the mean of its wind (no noise, gust,
/// turbulence or ramp; shear and a field of your own kept), with every cable
/// motor at its target length. The state is a flat vector of coordinates,
/// three per free particle, in [`Equations::particles`] order.
pub struct Equations<'a> {
    buffers: Buffers,
    wind: WindState,
    laws: &'a [Box<dyn ForceLaw>],
    free: Vec<usize>,
    time: f64,
}

impl std::fmt::Debug for Equations<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Equations")
            .field("free_particles", &self.free.len())
            .field("time", &self.time)
            .finish()
    }
}

impl Simulation {
    /// The equations of motion about the simulation's current state (see
    /// [`Equations`]); the errors of elements that cannot be simulated (a
    /// rod with too few nodes, a cable to a missing particle) if any.
    pub fn equations(&self) -> Result<Equations<'_>, Vec<SimulationError>> {
        let mut errors = Vec::new();
        let mut b = compile(&self.elements, self.time, &mut errors);
        if !errors.is_empty() {
            return Err(errors);
        }
        b.load_particles(&self.elements.particles);
        b.load_elements(&self.elements, &self.settings);
        b.dt = self.settings.dt;
        for c in &mut b.cables {
            if let Some((_, target)) = c.motor {
                c.params.rest_length = target;
            }
        }
        let free = (0..b.len()).filter(|&i| b.inv_mass[i] > 0.0).collect();
        Ok(Equations {
            buffers: b,
            wind: self.wind.mean_part(),
            laws: &self.laws,
            free,
            time: self.time,
        })
    }
}

/// A finite-difference step in position (m) and velocity (m/s) for the
/// Jacobians: central differences, so the error is of order `h^2` times the
/// third derivative, far below the forces' own rounding at these scales.
pub const JACOBIAN_STEP: f64 = 1e-6;

impl Equations<'_> {
    /// The free particles, in state order.
    pub fn particles(&self) -> Vec<ParticleId> {
        self.free.iter().map(|&i| self.buffers.ids[i]).collect()
    }

    /// Number of coordinates (three per free particle).
    pub fn dofs(&self) -> usize {
        3 * self.free.len()
    }

    /// Each coordinate's mass, kg.
    pub fn masses(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.dofs(),
            self.free.iter().flat_map(|&i| [self.buffers.mass[i]; 3]),
        )
    }

    /// The current positions and velocities.
    pub fn state(&self) -> (DVector<f64>, DVector<f64>) {
        let flat = |a: &[Vector3]| {
            DVector::from_iterator(
                self.dofs(),
                self.free.iter().flat_map(|&i| [a[i].x, a[i].y, a[i].z]),
            )
        };
        (flat(&self.buffers.position), flat(&self.buffers.velocity))
    }

    /// The positions (m) of every particle, free or not, at state `x`.
    pub fn positions_at(&mut self, x: &DVector<f64>) -> Vec<(ParticleId, Vector3)> {
        self.set_state(x, None);
        let b = &self.buffers;
        b.ids
            .iter()
            .copied()
            .zip(b.position.iter().copied())
            .collect()
    }

    fn set_state(&mut self, x: &DVector<f64>, v: Option<&DVector<f64>>) {
        let b = &mut self.buffers;
        for (k, &i) in self.free.iter().enumerate() {
            b.position[i] = Vector3::new(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
            b.velocity[i] = match v {
                Some(v) => Vector3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2]),
                None => Vector3::zeros(),
            };
        }
    }

    /// The forces `terms` put on the free particles at positions `x` and
    /// velocities `v` (`None`: at rest), N.
    pub fn forces(
        &mut self,
        x: &DVector<f64>,
        v: Option<&DVector<f64>>,
        terms: &[ForceTerm],
    ) -> DVector<f64> {
        self.set_state(x, v);
        let air = self.wind.air(self.wind.mean_sample(), self.time);
        let b = &mut self.buffers;
        b.wind = air.velocity();
        b.force.fill(Vector3::zeros());
        for term in terms {
            match term {
                ForceTerm::External => {
                    for (f, e) in b.force.iter_mut().zip(&b.external) {
                        *f += e;
                    }
                }
                ForceTerm::Gravity => b.apply_gravity(),
                ForceTerm::RodStretch => b.rod_stretch_forces(),
                ForceTerm::RodBending => b.rod_bending_forces(),
                ForceTerm::Cables => b.cable_forces(),
                ForceTerm::Foils => b.aero_forces(&air),
                ForceTerm::Tethers => b.tether_forces(&air),
                ForceTerm::ForceLaws => b.force_law_forces(&air, self.laws),
            }
        }
        b.wind_failures.clear();
        DVector::from_iterator(
            3 * self.free.len(),
            self.free.iter().flat_map(|&i| {
                let f = b.force[i];
                [f.x, f.y, f.z]
            }),
        )
    }

    /// The Jacobians of the forces of `terms` at `(x, v)`: `K = df/dx`
    /// (N/m) and `D = df/dv` (N s/m), by central differences of
    /// [`JACOBIAN_STEP`] (`D` is skipped, and zero, when `damping` is false).
    pub fn jacobians(
        &mut self,
        x: &DVector<f64>,
        v: &DVector<f64>,
        terms: &[ForceTerm],
        damping: bool,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.dofs();
        let h = JACOBIAN_STEP;
        let mut k = DMatrix::zeros(n, n);
        let mut d = DMatrix::zeros(n, n);
        for j in 0..n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            let column =
                (self.forces(&xp, Some(v), terms) - self.forces(&xm, Some(v), terms)) / (2.0 * h);
            k.set_column(j, &column);
            if damping {
                let (mut vp, mut vm) = (v.clone(), v.clone());
                vp[j] += h;
                vm[j] -= h;
                let column = (self.forces(x, Some(&vp), terms) - self.forces(x, Some(&vm), terms))
                    / (2.0 * h);
                d.set_column(j, &column);
            }
        }
        (k, d)
    }

    /// The tension (N) and length (m) of each tether at the last evaluation
    /// that included [`ForceTerm::Tethers`], in the order they were added.
    pub fn tether_tensions(&self) -> Vec<(super::TetherId, f64, f64)> {
        let b = &self.buffers;
        b.tethers
            .iter()
            .map(|t| (t.id, t.tension, t.length))
            .collect()
    }

    /// Each tether's pull on its anchor (N) at the last evaluation that
    /// included [`ForceTerm::Tethers`].
    pub fn tether_pulls(&self) -> Vec<(super::TetherId, Vector3)> {
        self.buffers
            .tethers
            .iter()
            .map(|t| (t.id, t.pull))
            .collect()
    }

    /// The tension (N) and length (m) of each cable at the last evaluation
    /// that included [`ForceTerm::Cables`].
    pub fn cable_tensions(&self) -> Vec<(super::CableId, f64, f64)> {
        let b = &self.buffers;
        b.cables
            .iter()
            .map(|c| (c.id, c.tension, c.length))
            .collect()
    }

    /// The rods: each one's id and the state indices of its free nodes'
    /// first coordinate (in node order; a frozen node has none).
    pub fn rods(&self) -> Vec<(super::RodId, Vec<Option<usize>>)> {
        let b = &self.buffers;
        b.rods
            .iter()
            .map(|r| {
                let nodes = (r.first..r.first + r.count)
                    .map(|i| self.free.iter().position(|&f| f == i).map(|k| 3 * k))
                    .collect();
                (r.id, nodes)
            })
            .collect()
    }

    /// The lowest free particle's height (m) at state `x` and its radius
    /// (the ground is at `y = 0`).
    pub fn lowest(&self, x: &DVector<f64>) -> (f64, f64) {
        let mut low = (f64::INFINITY, 0.0);
        for (k, &i) in self.free.iter().enumerate() {
            let y = x[3 * k + 1];
            if y < low.0 {
                low = (y, self.buffers.radius[i]);
            }
        }
        low
    }

    /// The greatest aerodynamic force (N) the foils could make together in
    /// a wind of `speed` from any direction, each at its shape in the
    /// current state: the sum over foils of the largest force over 400
    /// directions on a sphere. A kite whose weight is more cannot fly.
    pub fn greatest_aero_force(&self, speed: f64) -> f64 {
        let b = &self.buffers;
        let still = [Vector3::zeros(); 3];
        let mut total = 0.0;
        for f in &b.foils {
            let x = f.corners.map(|c| c.sample(&b.position));
            let mut best: f64 = 0.0;
            for i in 0..20 {
                let polar = std::f64::consts::PI * (i as f64 + 0.5) / 20.0;
                for j in 0..20 {
                    let azimuth = std::f64::consts::TAU * j as f64 / 20.0;
                    let d = Vector3::new(
                        polar.sin() * azimuth.cos(),
                        polar.cos(),
                        polar.sin() * azimuth.sin(),
                    );
                    if let Some(a) =
                        foil_aero_with(&x, &still, &(d * speed), b.air_density, f.model)
                    {
                        best = best.max(a.force.norm());
                    }
                }
            }
            total += best;
        }
        total
    }

    /// Whether there are foils (a structure without any needs no wind).
    pub fn has_foils(&self) -> bool {
        !self.buffers.foils.is_empty()
    }

    /// The mean wind's velocity (m/s) at full strength, before shear.
    pub fn wind(&self) -> Vector3 {
        self.wind.spec.mean()
    }

    /// Air density, kg/m^3.
    pub fn air_density(&self) -> f64 {
        self.buffers.air_density
    }

    /// Gravity, m/s^2.
    pub fn gravity(&self) -> Vector3 {
        self.buffers.gravity
    }
}
