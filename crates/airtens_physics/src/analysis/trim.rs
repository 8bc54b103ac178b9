//! Trim: the steady state of a structure in the mean wind (every free
//! particle at rest, every force balanced), found by a nonlinear solve on
//! the full structure rather than by flying it until it settles.
//!
//! The solve is Newton's method on `f(x, 0) = 0` with the finite-difference
//! stiffness `K = df/dx` (the same forces the step runs), globalised by
//! pseudo-transient continuation. Each iteration first tries Newton's own
//! step `dx`, shortened (halved up to five times) until it lowers the
//! residual or, if no length does, until it passes Deuflhard's natural
//! monotonicity test (the next
//! correction `K^-1 f(x + t dx)`, with the same matrix, is shorter than
//! `(1 - t/4) |dx|`). The test measures the residual in displacements, not
//! forces: a stiff rod segment turned by a millimetre shows a force of tens
//! of newtons (its stretch goes with the square of the turn) but a tiny
//! correction, so with real tubes' axial stiffness (a million N/m) the
//! force alone refused every Newton step and the solve crawled. If no
//! shortened step passes, it takes the mass-damped step `(K - mu M) dx = -f`, a
//! heavily damped static relaxation that heads for a stable balance from a
//! rough start even through larger forces, with `mu` (1/s^2) following the
//! residual (switched evolution relaxation) and raised when a step blows
//! up. Near the balance Newton's steps win and converge quadratically.
//! Started near an unstable trim (say, from the trim at a slightly lower
//! wind) it converges to that trim as well: Newton does not care about
//! stability, which is what a stability analysis needs.

use crate::Vector3;
use crate::sim::{CableId, ForceTerm, ParticleId, Simulation, SimulationError, TetherId};
use nalgebra::{DMatrix, DVector};
use std::fmt;

/// How hard to try.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrimOptions {
    /// The largest force left on any particle at the solution, N.
    pub tolerance: f64,
    /// Newton steps at most (each one a finite-difference stiffness and a
    /// dense LU solve).
    pub max_iterations: usize,
    /// The first steps' mass damping `mu`, 1/s^2 (see the module docs).
    pub initial_damping: f64,
}

impl Default for TrimOptions {
    fn default() -> Self {
        TrimOptions {
            tolerance: 1e-7,
            max_iterations: 200,
            initial_damping: 100.0,
        }
    }
}

/// A solved trim.
#[derive(Clone, Debug)]
pub struct Trim {
    /// Newton steps taken.
    pub iterations: usize,
    /// The largest force left on a free particle, N.
    pub residual: f64,
    /// Every particle's trim position, m (free and fixed).
    pub positions: Vec<(ParticleId, Vector3)>,
    /// Each tether's tension (N) and length (m) at the trim.
    pub tethers: Vec<(TetherId, f64, f64)>,
    /// Each cable's tension (N) and length (m) at the trim.
    pub cables: Vec<(CableId, f64, f64)>,
    /// The wind speed it was solved for, m/s.
    pub wind_speed: f64,
}

/// Why there is no trim.
#[derive(Clone, Debug, PartialEq)]
pub enum TrimError {
    /// Elements that cannot be simulated.
    InvalidElements(Vec<SimulationError>),
    /// No particle is free to move.
    NothingToTrim,
    /// The foils cannot hold the weight up at this wind.
    TooLittleWind {
        /// Wind speed, m/s.
        speed: f64,
        /// The greatest force the foils could make together, N.
        greatest_aero_force: f64,
        /// Total weight, N.
        weight: f64,
    },
    /// Newton's method stopped before the residual met the tolerance.
    NotConverged {
        /// Steps taken.
        iterations: usize,
        /// The largest force left on a particle, N.
        residual: f64,
        /// Wind speed, m/s.
        speed: f64,
    },
    /// The balance found has a slack tether (the structure is not held by
    /// its line: with too little wind it rests on the ground).
    SlackTether {
        /// Wind speed, m/s.
        speed: f64,
    },
    /// The balance found is below the ground.
    BelowGround {
        /// The lowest particle's height, m.
        height: f64,
        /// Wind speed, m/s.
        speed: f64,
    },
}

impl fmt::Display for TrimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrimError::InvalidElements(errors) => {
                write!(f, "no trim: the elements cannot be simulated:")?;
                for e in errors {
                    write!(f, " {};", e.message)?;
                }
                Ok(())
            }
            TrimError::NothingToTrim => write!(f, "no trim: no particle is free to move"),
            TrimError::TooLittleWind {
                speed,
                greatest_aero_force,
                weight,
            } => write!(
                f,
                "no trim at {speed:.2} m/s: too little wind to fly (the sails' greatest force, \
                 {greatest_aero_force:.2} N, is below the weight, {weight:.2} N)"
            ),
            TrimError::NotConverged {
                iterations,
                residual,
                speed,
            } => write!(
                f,
                "no trim at {speed:.2} m/s: the solve did not converge in {iterations} Newton \
                 steps (iteration limit; a force of {residual:.3e} N is left unbalanced); there \
                 may be no steady state near the start"
            ),
            TrimError::SlackTether { speed } => write!(
                f,
                "no trim at {speed:.2} m/s: the only balance found has a slack tether (too \
                 little wind to hold the line taut)"
            ),
            TrimError::BelowGround { height, speed } => write!(
                f,
                "no trim at {speed:.2} m/s: the balance found is below the ground (lowest \
                 particle at {height:.2} m): too little lift"
            ),
        }
    }
}

impl std::error::Error for TrimError {}

/// The natural test is used while the largest force left is above this
/// many times the tolerance.
const NATURAL_ABOVE: f64 = 1e3;

/// How much larger the residual may grow in one step of the continuation.
const GROWTH_LIMIT: f64 = 4.0;

fn largest_force(f: &DVector<f64>) -> f64 {
    f.as_slice()
        .chunks(3)
        .map(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt())
        .fold(0.0, |a, b| if b.is_nan() { f64::NAN } else { a.max(b) })
}

impl Simulation {
    /// Solves for the trim in the mean wind, starting from the current
    /// state, with every kite's current steering input (see the
    /// [module docs](crate::analysis::trim)). On success the particles are
    /// placed at the trim at rest, the tethers' and cables' tensions are set,
    /// and the kites are measured there; on failure nothing changes.
    pub fn trim(&mut self, options: &TrimOptions) -> Result<Trim, TrimError> {
        // Motors take their targets from the kites' inputs.
        self.advance(0);
        let speed = self.wind().spec.speed;
        let mut eq = self.equations().map_err(TrimError::InvalidElements)?;
        if eq.dofs() == 0 {
            return Err(TrimError::NothingToTrim);
        }
        let masses = eq.masses();
        let weight = masses.sum() / 3.0 * eq.gravity().norm();
        let greatest = eq.greatest_aero_force(speed);
        if eq.has_foils() && greatest < weight {
            return Err(TrimError::TooLittleWind {
                speed,
                greatest_aero_force: greatest,
                weight,
            });
        }
        let (mut x, _) = eq.state();
        let rest = DVector::zeros(eq.dofs());
        let all = &ForceTerm::ALL;
        let mut f = eq.forces(&x, None, all);
        let mut norm = f.norm();
        let mut mu = options.initial_damping.max(0.0);
        let mut iterations = 0;
        while largest_force(&f) > options.tolerance {
            if iterations >= options.max_iterations || !norm.is_finite() {
                return Err(TrimError::NotConverged {
                    iterations,
                    residual: largest_force(&f),
                    speed,
                });
            }
            iterations += 1;
            let (k, _) = eq.jacobians(&x, &rest, all, false);
            let mut accepted = false;
            // Newton's own step first, shortened until it lowers the
            // residual or, failing that, passes the natural test.
            let newton = (mu > 0.0).then(|| k.clone().lu());
            if let Some(lu) = &newton
                && let Some(dx) = lu.solve(&(-&f))
            {
                // Deuflhard's restricted monotonicity test: the next Newton
                // correction (with this step's matrix) is shorter.
                // Only far from the balance: near it the forces are a fair
                // measure again (Newton's steps lower them quadratically),
                // and at their rounding floor a step along a nearly free
                // motion (a pinned rod turning about its pins) can pass the
                // test without getting anywhere.
                let step = dx.norm();
                let far = largest_force(&f) > NATURAL_ABOVE * options.tolerance;
                let natural = |ft: &DVector<f64>, fraction: f64| {
                    far && lu
                        .solve(&(-ft))
                        .is_some_and(|c| c.norm() < (1.0 - fraction / 4.0) * step)
                };
                let mut fraction = 1.0;
                for _ in 0..6 {
                    let trial = &x + &dx * fraction;
                    let ft = eq.forces(&trial, None, all);
                    let nt = ft.norm();
                    if nt.is_finite() && (nt < norm || natural(&ft, fraction)) {
                        x = trial;
                        f = ft;
                        norm = nt;
                        accepted = true;
                        break;
                    }
                    fraction *= 0.5;
                }
            }
            for _ in 0..30 {
                if accepted {
                    break;
                }
                let shifted = &k - DMatrix::from_diagonal(&(&masses * mu));
                if let Some(dx) = shifted.lu().solve(&(-&f)) {
                    let trial = &x + dx;
                    let ft = eq.forces(&trial, None, all);
                    let nt = ft.norm();
                    // Pseudo-transient continuation: the path to a balance
                    // may pass through larger forces, so a step is taken
                    // unless it blows up; `mu` follows the residual
                    // (switched evolution relaxation).
                    if nt.is_finite() && nt < GROWTH_LIMIT * norm {
                        mu *= nt / norm;
                        if mu < 1e-9 {
                            mu = 0.0;
                        }
                        x = trial;
                        f = ft;
                        norm = nt;
                        accepted = true;
                        break;
                    }
                }
                mu = if mu == 0.0 { 1e-3 } else { mu * 8.0 };
            }
            if !accepted {
                return Err(TrimError::NotConverged {
                    iterations,
                    residual: largest_force(&f),
                    speed,
                });
            }
        }
        let tethers = eq.tether_tensions();
        let pulls = eq.tether_pulls();
        let cables = eq.cable_tensions();
        if tethers.iter().any(|&(_, tension, _)| tension <= 0.0) {
            return Err(TrimError::SlackTether { speed });
        }
        let (low, radius) = eq.lowest(&x);
        if self.settings().ground && low < radius {
            return Err(TrimError::BelowGround { height: low, speed });
        }
        let positions = eq.positions_at(&x);
        let residual = largest_force(&f);
        drop(eq);
        self.place_at_trim(&positions, &tethers, &pulls, &cables);
        self.measure_kites();
        Ok(Trim {
            iterations,
            residual,
            positions,
            tethers,
            cables,
            wind_speed: speed,
        })
    }

    /// Puts the trim into the elements: the particles (not frozen, not
    /// massless) at their places at rest, the tethers' and cables' tensions,
    /// lengths and pulls, and each motor's cable at its target.
    fn place_at_trim(
        &mut self,
        positions: &[(ParticleId, Vector3)],
        tethers: &[(TetherId, f64, f64)],
        pulls: &[(TetherId, Vector3)],
        cables: &[(CableId, f64, f64)],
    ) {
        for &(id, p) in positions {
            if let Some(particle) = self.particle_mut(id)
                && !particle.frozen
                && particle.mass > 0.0
            {
                particle.position = p;
                particle.velocity = Vector3::zeros();
            }
        }
        for (&(id, tension, length), &(_, pull)) in tethers.iter().zip(pulls) {
            if let Some(t) = self.tether_mut(id) {
                t.tension = tension;
                t.length = length;
                t.pull = pull;
            }
        }
        for &(id, tension, length) in cables {
            if let Some(c) = self.cable_mut(id) {
                c.tension = tension;
                c.length = length;
                if let Some(m) = c.motor {
                    c.spring.rest_length = m.target_length;
                }
            }
        }
    }
}
