//! Linear stability: the equations of motion `M a = f(x, v)` linearised
//! about a state in continuous time (not the integrator's step map, whose
//! numerical damping would enter the answer),
//!
//! ```text
//! d/dt [dx]   [    0        I    ] [dx]
//!      [dv] = [ M^-1 K   M^-1 D  ] [dv],   K = df/dx,  D = df/dv,
//! ```
//!
//! and its eigenvalues and mode shapes. `K` and `D` are central finite
//! differences of the same force code the step runs. The eigen-solve is a
//! dense real Schur decomposition (nalgebra's), with each eigenvector found
//! by back-substitution on the quasi-triangular factor.

use crate::sim::{ForceTerm, ParticleId, RodId, Simulation, SimulationError};
use nalgebra::{Complex, DMatrix, DVector};

/// The force terms whose stiffness is kept apart to tell where a mode
/// stores its strain energy.
pub const ENERGY_TERMS: [ForceTerm; 5] = [
    ForceTerm::RodStretch,
    ForceTerm::RodBending,
    ForceTerm::Cables,
    ForceTerm::Tethers,
    ForceTerm::Foils,
];

/// The equations of motion linearised about a state.
#[derive(Clone, Debug)]
pub struct Linearisation {
    /// The free particles, in state order (three coordinates each).
    pub particles: Vec<ParticleId>,
    /// The positions linearised about, m.
    pub positions: DVector<f64>,
    /// The velocities linearised about, m/s (zero at a trim).
    pub velocities: DVector<f64>,
    /// Each coordinate's mass, kg.
    pub masses: DVector<f64>,
    /// `K = df/dx`, N/m.
    pub stiffness: DMatrix<f64>,
    /// `D = df/dv`, N s/m.
    pub damping: DMatrix<f64>,
    /// The stiffness of each of [`ENERGY_TERMS`] alone.
    pub term_stiffness: Vec<(ForceTerm, DMatrix<f64>)>,
    /// Each rod and the state index of its free nodes' first coordinate.
    pub rods: Vec<(RodId, Vec<Option<usize>>)>,
}

/// One mode: an eigenvalue of the state matrix and its shape. Of a complex
/// pair only the one with a positive imaginary part is kept.
#[derive(Clone, Debug)]
pub struct Mode {
    /// The eigenvalue `lambda`, 1/s: the motion goes as `exp(lambda t)`.
    pub eigenvalue: Complex<f64>,
    /// The displacement of each coordinate (the positions' part of the
    /// eigenvector; the velocities' is `lambda` times it), scaled so that
    /// `sum m |shape|^2 = 1` with the largest entry real and positive.
    pub shape: DVector<Complex<f64>>,
}

impl Mode {
    /// The rate at which the mode grows (positive: unstable), 1/s.
    pub fn growth_rate(&self) -> f64 {
        self.eigenvalue.re
    }

    /// The damped frequency, Hz (0 for a non-oscillating mode).
    pub fn frequency(&self) -> f64 {
        self.eigenvalue.im.abs() / std::f64::consts::TAU
    }

    /// The damping ratio `-Re(lambda) / |lambda|`: 1 or more is no
    /// overshoot, 0 is undamped, negative is unstable.
    pub fn damping_ratio(&self) -> f64 {
        let m = self.eigenvalue.norm();
        if m > 0.0 {
            -self.eigenvalue.re / m
        } else {
            0.0
        }
    }

    /// Whether it oscillates.
    pub fn is_oscillatory(&self) -> bool {
        self.eigenvalue.im.abs() > 1e-9 * self.eigenvalue.norm().max(1e-300)
    }
}

/// Why the linearisation could not be made or solved.
#[derive(Clone, Debug, PartialEq)]
pub enum LinearError {
    /// Elements that cannot be simulated.
    InvalidElements(Vec<SimulationError>),
    /// No particle is free to move.
    NothingToLinearise,
    /// The state or its Jacobians are not finite.
    NonFinite,
    /// The eigen-solve did not converge.
    EigenSolve,
}

impl std::fmt::Display for LinearError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinearError::InvalidElements(errors) => {
                write!(f, "cannot linearise: the elements cannot be simulated:")?;
                for e in errors {
                    write!(f, " {};", e.message)?;
                }
                Ok(())
            }
            LinearError::NothingToLinearise => {
                write!(f, "cannot linearise: no particle is free to move")
            }
            LinearError::NonFinite => write!(
                f,
                "cannot linearise: the state or its stiffness is not finite (solve the trim first)"
            ),
            LinearError::EigenSolve => write!(
                f,
                "the eigen-solve (real Schur decomposition) did not converge"
            ),
        }
    }
}

impl std::error::Error for LinearError {}

impl Simulation {
    /// The equations of motion linearised about the current state (solve
    /// the [`trim`](Simulation::trim) first for a stability analysis), in
    /// the mean wind with the motors at their targets.
    pub fn linearise(&self) -> Result<Linearisation, LinearError> {
        let mut eq = self.equations().map_err(LinearError::InvalidElements)?;
        if eq.dofs() == 0 {
            return Err(LinearError::NothingToLinearise);
        }
        let (x, v) = eq.state();
        let (stiffness, damping) = eq.jacobians(&x, &v, &ForceTerm::ALL, true);
        if !(stiffness.iter().all(|k| k.is_finite()) && damping.iter().all(|d| d.is_finite())) {
            return Err(LinearError::NonFinite);
        }
        let term_stiffness = ENERGY_TERMS
            .iter()
            .map(|&t| (t, eq.jacobians(&x, &v, &[t], false).0))
            .collect();
        Ok(Linearisation {
            particles: eq.particles(),
            masses: eq.masses(),
            rods: eq.rods(),
            positions: x,
            velocities: v,
            stiffness,
            damping,
            term_stiffness,
        })
    }
}

impl Linearisation {
    /// Number of coordinates (the state has twice as many).
    pub fn dofs(&self) -> usize {
        self.masses.len()
    }

    /// The state matrix `A` (see the module docs), `2n x 2n`.
    pub fn state_matrix(&self) -> DMatrix<f64> {
        let n = self.dofs();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            let inv = 1.0 / self.masses[i];
            for j in 0..n {
                a[(n + i, j)] = self.stiffness[(i, j)] * inv;
                a[(n + i, n + j)] = self.damping[(i, j)] * inv;
            }
        }
        a
    }

    /// Every mode, the least stable (largest real part) first.
    pub fn modes(&self) -> Result<Vec<Mode>, LinearError> {
        let a = self.state_matrix();
        if !a.iter().all(|v| v.is_finite()) {
            return Err(LinearError::NonFinite);
        }
        let n = self.dofs();
        let (q, t) = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 1_000_000)
            .ok_or(LinearError::EigenSolve)?
            .unpack();
        let mut modes = Vec::new();
        for (start, lambda) in schur_blocks(&t) {
            let y = quasi_triangular_eigenvector(&t, start, lambda);
            let full = multiply(&q, &y);
            let mut shape = DVector::from_iterator(n, full.iter().take(n).copied());
            normalise(&mut shape, &self.masses);
            modes.push(Mode {
                eigenvalue: lambda,
                shape,
            });
        }
        modes.sort_by(|a, b| b.eigenvalue.re.total_cmp(&a.eigenvalue.re));
        Ok(modes)
    }
}

/// Each diagonal block of a real Schur factor: its first row and its
/// eigenvalue (for a 2 x 2 block, the one with the positive imaginary part).
fn schur_blocks(t: &DMatrix<f64>) -> Vec<(usize, Complex<f64>)> {
    let n = t.nrows();
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < n {
        if i + 1 < n && is_block(t, i) {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let mean = 0.5 * (a + d);
            let disc = 0.25 * (a - d) * (a - d) + b * c;
            if disc < 0.0 {
                blocks.push((i, Complex::new(mean, (-disc).sqrt())));
            } else {
                // Real pair left in a block: both, as 1 x 1 problems of the
                // block (rare; nalgebra splits real pairs).
                let r = disc.sqrt();
                blocks.push((i, Complex::new(mean + r, 0.0)));
                blocks.push((i, Complex::new(mean - r, 0.0)));
            }
            i += 2;
        } else {
            blocks.push((i, Complex::new(t[(i, i)], 0.0)));
            i += 1;
        }
    }
    blocks
}

fn is_block(t: &DMatrix<f64>, i: usize) -> bool {
    let sub = t[(i + 1, i)].abs();
    sub > 0.0 && sub > 1e-14 * (t[(i, i)].abs() + t[(i + 1, i + 1)].abs())
}

/// An eigenvector `y` of the quasi-triangular `t` for the eigenvalue
/// `lambda` of the block starting at `start`: `y` is zero below the block,
/// the block's null vector in it, and found by back-substitution above.
fn quasi_triangular_eigenvector(
    t: &DMatrix<f64>,
    start: usize,
    lambda: Complex<f64>,
) -> Vec<Complex<f64>> {
    let n = t.nrows();
    let zero = Complex::new(0.0, 0.0);
    let mut y = vec![zero; n];
    let scale = t.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    let small = 1e-14 * scale;
    let two = start + 1 < n && is_block(t, start);
    let end = if two {
        let (a, b, c, d) = (
            t[(start, start)],
            t[(start, start + 1)],
            t[(start + 1, start)],
            t[(start + 1, start + 1)],
        );
        // (B - lambda I) z = 0 from whichever row is better conditioned.
        let first = (Complex::new(b, 0.0), lambda - a);
        let second = (lambda - d, Complex::new(c, 0.0));
        let z = if first.0.norm() + first.1.norm() >= second.0.norm() + second.1.norm() {
            first
        } else {
            second
        };
        y[start] = z.0;
        y[start + 1] = z.1;
        start + 2
    } else {
        y[start] = Complex::new(1.0, 0.0);
        start + 1
    };
    // Blocks above, bottom up.
    let mut i = start;
    while i > 0 {
        let two_above = i >= 2 && is_block(t, i - 2);
        let top = if two_above { i - 2 } else { i - 1 };
        let rhs = |r: usize, y: &[Complex<f64>]| {
            let mut s = zero;
            for (j, yj) in y.iter().enumerate().take(end).skip(i) {
                s -= *yj * t[(r, j)];
            }
            s
        };
        if two_above {
            let (r0, r1) = (rhs(top, &y), rhs(top + 1, &y));
            let a = Complex::new(t[(top, top)], 0.0) - lambda;
            let b = Complex::new(t[(top, top + 1)], 0.0);
            let c = Complex::new(t[(top + 1, top)], 0.0);
            let d = Complex::new(t[(top + 1, top + 1)], 0.0) - lambda;
            let mut det = a * d - b * c;
            if det.norm() < small * small {
                det = Complex::new(small * small, 0.0);
            }
            y[top] = (r0 * d - b * r1) / det;
            y[top + 1] = (a * r1 - c * r0) / det;
        } else {
            let mut denom = Complex::new(t[(top, top)], 0.0) - lambda;
            if denom.norm() < small {
                denom = Complex::new(small, 0.0);
            }
            y[top] = rhs(top, &y) / denom;
        }
        i = top;
    }
    y
}

fn multiply(q: &DMatrix<f64>, y: &[Complex<f64>]) -> Vec<Complex<f64>> {
    let n = q.nrows();
    let mut out = vec![Complex::new(0.0, 0.0); n];
    for (j, yj) in y.iter().enumerate() {
        if yj.re == 0.0 && yj.im == 0.0 {
            continue;
        }
        let column = q.column(j);
        for (o, qij) in out.iter_mut().zip(column.iter()) {
            *o += *yj * *qij;
        }
    }
    out
}

/// Scales to unit mass-weighted norm with the largest entry real positive.
fn normalise(shape: &mut DVector<Complex<f64>>, masses: &DVector<f64>) {
    let norm = shape
        .iter()
        .zip(masses.iter())
        .map(|(s, m)| s.norm_sqr() * m)
        .sum::<f64>()
        .sqrt();
    let Some(largest) = shape
        .iter()
        .copied()
        .max_by(|a, b| a.norm_sqr().total_cmp(&b.norm_sqr()))
    else {
        return;
    };
    if norm > 0.0 && largest.norm() > 0.0 {
        let phase = largest.conj() / largest.norm();
        for s in shape.iter_mut() {
            *s = *s * phase / norm;
        }
    }
}
