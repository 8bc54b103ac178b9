//! The linearly implicit (backward) Euler step for rods.
//!
//! The stiff parts of a kite are inside its rods: the axial springs and
//! their damping, the bending springs and their damping, and the end-to-end
//! damper. With the explicit step their highest modes set the step, which
//! falls as `1 / N^2`. Here each rod's velocities are advanced by one
//! linearised backward Euler step (Baraff and Witkin):
//!
//! `(M + dt D + dt^2 K) dv = dt (f - dt K v)`, then `v += dv`, `x += dt v`,
//!
//! where `f` is every force on the rod's nodes (rod, cables, foils, gravity,
//! tether), and `K = -df/dx`, `D = -df/dv` are the rod's own internal
//! Jacobians. Everything outside the rods stays explicit. The matrix couples
//! node `i` only with `i +- 1` (axial) and `i +- 2` (bending), so it is a
//! symmetric positive definite band of 3x3 blocks two blocks wide,
//! factorised by block Cholesky in `O(N)`; the end damper couples the two end nodes along the
//! chord, a rank-one term solved with the Sherman-Morrison formula.
//!
//! The axial stiffness uses `c (u u^T + max(0, 1 - l/L) (I - u u^T))`: the
//! transverse (geometric) part is dropped for a compressed segment, which
//! keeps the matrix positive definite. The report's torsion law has no
//! smooth Jacobian at the straight shape; it is linearised with the
//! curvature law's Hessian, which has the same small-bend stiffness.

use crate::Vector3;
use crate::forces::bending::BendingLaw;
use crate::structure::rod::RodConstants;

/// A 3x3 block.
pub type Mat3 = nalgebra::Matrix3<f64>;

/// Stiffness and damping that other elements put on one node, taken into
/// the node's implicit step (symmetric, positive semi-definite 3x3 blocks,
/// N/m and N s/m): a tether's pull on its end, the aerodynamic damping of
/// the foils the node carries. Their forces stay in `f`; only their
/// linearisation is added to the matrix, so the step stays consistent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeCoupling {
    /// `-df/dx`, N/m.
    pub stiffness: Mat3,
    /// `-df/dv`, N s/m.
    pub damping: Mat3,
}

impl Default for NodeCoupling {
    fn default() -> Self {
        NodeCoupling {
            stiffness: Mat3::zeros(),
            damping: Mat3::zeros(),
        }
    }
}

/// The stiffness block of a spring of stiffness `c` and rest length `rest`
/// stretched along `u` to length `len`: `c (u u^T + max(0, 1 - rest/len)
/// (I - u u^T))` (the transverse, geometric part dropped when compressed,
/// which keeps it positive semi-definite).
pub fn axial_stiffness(u: &Vector3, len: f64, rest: f64, c: f64) -> Mat3 {
    let uu = u * u.transpose();
    let geometric = (1.0 - rest / len).max(0.0);
    (uu * (1.0 - geometric) + Mat3::from_diagonal_element(geometric)) * c
}

/// A free particle's velocity change in the linearly implicit Euler step
/// with its couplings, `(m + dt D + dt^2 K) dv = dt (f - dt K v)` (the
/// explicit one when they are zero); zero for a held particle.
pub fn free_particle_dv(
    v: &Vector3,
    f: &Vector3,
    inv_mass: f64,
    coupling: &NodeCoupling,
    dt: f64,
) -> Vector3 {
    if inv_mass == 0.0 {
        return Vector3::zeros();
    }
    let rhs = (f - coupling.stiffness * v * dt) * dt;
    let a = free_particle_matrix(inv_mass, coupling, dt);
    a.cholesky().map_or(rhs * inv_mass, |c| c.solve(&rhs))
}

/// `v += dv`, `x += dt v` for every particle; held ones (`inv_mass == 0`)
/// stop.
pub fn apply_velocity_change(
    x: &mut [Vector3],
    v: &mut [Vector3],
    dv: &[Vector3],
    inv_mass: &[f64],
    dt: f64,
) {
    for (((x, v), dv), &w) in x.iter_mut().zip(v.iter_mut()).zip(dv).zip(inv_mass) {
        if w == 0.0 {
            *v = Vector3::zeros();
            continue;
        }
        *v += dv;
        *x += *v * dt;
    }
}

#[cfg(any(test, feature = "internals"))]
/// One free particle's linearly implicit Euler step with its couplings.
pub fn free_particle_step(
    x: &mut Vector3,
    v: &mut Vector3,
    f: &Vector3,
    inv_mass: f64,
    coupling: &NodeCoupling,
    dt: f64,
) {
    let dv = free_particle_dv(v, f, inv_mass, coupling, dt);
    apply_velocity_change(
        std::slice::from_mut(x),
        std::slice::from_mut(v),
        &[dv],
        &[inv_mass],
        dt,
    );
}

/// A symmetric positive definite matrix of 3x3 blocks in which block row
/// `j` couples only with `j - 1` and `j - 2` (a band of two blocks),
/// factorised in place as `L L^T` with lower-triangular diagonal blocks.
#[derive(Clone, Debug, Default)]
pub struct BlockBand {
    /// `blocks[j] = [A(j, j), A(j, j - 1), A(j, j - 2)]`; after factorising,
    /// `[L(j, j)^-1, L(j, j - 1), L(j, j - 2)]`.
    blocks: Vec<[Mat3; 3]>,
}

/// The matrix was not positive definite at this block row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotPositiveDefinite(pub usize);

/// The lower Cholesky factor of a 3x3 block, inverted; `None` if the block
/// is not positive definite.
fn inverse_cholesky(a: &Mat3) -> Option<Mat3> {
    let l00 = a[(0, 0)];
    if l00.is_nan() || l00 <= 0.0 {
        return None;
    }
    let l00 = l00.sqrt();
    let l10 = a[(1, 0)] / l00;
    let l20 = a[(2, 0)] / l00;
    let d1 = a[(1, 1)] - l10 * l10;
    if d1.is_nan() || d1 <= 0.0 {
        return None;
    }
    let l11 = d1.sqrt();
    let l21 = (a[(2, 1)] - l20 * l10) / l11;
    let d2 = a[(2, 2)] - l20 * l20 - l21 * l21;
    if d2.is_nan() || d2 <= 0.0 || !d2.is_finite() {
        return None;
    }
    let l22 = d2.sqrt();
    // Invert the lower-triangular factor.
    let (i00, i11, i22) = (1.0 / l00, 1.0 / l11, 1.0 / l22);
    let i10 = -l10 * i00 * i11;
    let i21 = -l21 * i11 * i22;
    let i20 = -(l20 * i00 + l21 * i10) * i22;
    Some(Mat3::new(i00, 0.0, 0.0, i10, i11, 0.0, i20, i21, i22))
}

/// `l v` for a lower-triangular `l` (an [`inverse_cholesky`]), the zeros
/// left out: the same sums, in the same order, as the full product.
#[inline]
fn lower_mul(l: &Mat3, v: &Vector3) -> Vector3 {
    Vector3::new(
        l[(0, 0)] * v.x,
        l[(1, 0)] * v.x + l[(1, 1)] * v.y,
        l[(2, 0)] * v.x + l[(2, 1)] * v.y + l[(2, 2)] * v.z,
    )
}

/// `l^T v` for a lower-triangular `l`, the zeros left out.
#[inline]
fn lower_tr_mul(l: &Mat3, v: &Vector3) -> Vector3 {
    Vector3::new(
        l[(0, 0)] * v.x + l[(1, 0)] * v.y + l[(2, 0)] * v.z,
        l[(1, 1)] * v.y + l[(2, 1)] * v.z,
        l[(2, 2)] * v.z,
    )
}

impl BlockBand {
    /// A zero matrix of `n` block rows.
    pub fn new(n: usize) -> Self {
        BlockBand {
            blocks: vec![[Mat3::zeros(); 3]; n],
        }
    }

    #[cfg(any(test, feature = "internals"))]
    /// Adds `m` to block `(i, j)` (and its transpose to `(j, i)`), `i - j` in `0..=2`.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, m: &Mat3) {
        self.blocks[i][i - j] += m;
    }

    #[cfg(any(test, feature = "internals"))]
    /// Block `(i, j)` for `i - j` in `0..=2` (before factorising).
    pub fn block(&self, i: usize, j: usize) -> Mat3 {
        self.blocks[i][i - j]
    }

    /// Makes block row and column `j` those of the identity (fixed unknowns).
    pub fn pin(&mut self, j: usize) {
        self.blocks[j] = [Mat3::identity(), Mat3::zeros(), Mat3::zeros()];
        for (i, k) in [(j + 1, 1), (j + 2, 2)] {
            if let Some(row) = self.blocks.get_mut(i) {
                row[k] = Mat3::zeros();
            }
        }
    }

    /// Factorises in place (`A = L L^T`).
    pub fn factor(&mut self) -> Result<(), NotPositiveDefinite> {
        let n = self.blocks.len();
        for j in 0..n {
            // L(j, j-1) and L(j, j-2) are final (set while factorising
            // columns j-1 and j-2); the diagonal block comes next.
            let [ajj, lj1, lj2] = self.blocks[j];
            let s = ajj - lj1 * lj1.transpose() - lj2 * lj2.transpose();
            let inv = inverse_cholesky(&s).ok_or(NotPositiveDefinite(j))?;
            self.blocks[j][0] = inv;
            let inv_t = inv.transpose();
            if j + 1 < n {
                // L(j+1, j) = (A(j+1, j) - L(j+1, j-1) L(j, j-1)^T) L(j, j)^-T
                let [_, a, l_prev] = self.blocks[j + 1];
                self.blocks[j + 1][1] = (a - l_prev * lj1.transpose()) * inv_t;
            }
            if j + 2 < n {
                let a = self.blocks[j + 2][2];
                self.blocks[j + 2][2] = a * inv_t;
            }
        }
        Ok(())
    }

    /// Solves `A x = b` in place after [`Self::factor`].
    pub fn solve(&self, b: &mut [Vector3]) {
        let n = self.blocks.len();
        // The forward pass leaves leading zero rows zero (a coupling term's
        // right side is often non-zero only near a rod's far end).
        let first = b
            .iter()
            .position(|v| v.x != 0.0 || v.y != 0.0 || v.z != 0.0)
            .unwrap_or(n);
        for j in first..n {
            let [inv, l1, l2] = &self.blocks[j];
            let mut t = b[j];
            if j >= 1 {
                t -= l1 * b[j - 1];
            }
            if j >= 2 {
                t -= l2 * b[j - 2];
            }
            b[j] = lower_mul(inv, &t);
        }
        for j in (0..n).rev() {
            let mut t = b[j];
            if j + 1 < n {
                t -= self.blocks[j + 1][1].tr_mul(&b[j + 1]);
            }
            if j + 2 < n {
                t -= self.blocks[j + 2][2].tr_mul(&b[j + 2]);
            }
            b[j] = lower_tr_mul(&self.blocks[j][0], &t);
        }
    }
}

/// A symmetric positive definite block-tridiagonal matrix of 3x3 blocks
/// (block row `j` couples only with `j - 1`: a chain of point masses),
/// factorised in place as `L L^T`; a third less work than [`BlockBand`].
#[derive(Clone, Debug, Default)]
pub struct BlockTridiagonal {
    /// `blocks[j] = [A(j, j), A(j, j - 1)]`; after factorising,
    /// `[L(j, j)^-1, L(j, j - 1)]`.
    blocks: Vec<[Mat3; 2]>,
}

impl BlockTridiagonal {
    /// A zero matrix of `n` block rows.
    pub fn new(n: usize) -> Self {
        BlockTridiagonal {
            blocks: vec![[Mat3::zeros(); 2]; n],
        }
    }

    /// Number of block rows.
    pub fn rows(&self) -> usize {
        self.blocks.len()
    }

    /// Sets every block to zero.
    pub fn clear(&mut self) {
        self.blocks.fill([Mat3::zeros(); 2]);
    }

    /// Adds `m` to block `(i, j)` (and its transpose to `(j, i)`), `i - j` in `0..=1`.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, m: &Mat3) {
        self.blocks[i][i - j] += m;
    }

    /// Makes block row and column `j` those of the identity (fixed unknowns).
    pub fn pin(&mut self, j: usize) {
        self.blocks[j] = [Mat3::identity(), Mat3::zeros()];
        if let Some(row) = self.blocks.get_mut(j + 1) {
            row[1] = Mat3::zeros();
        }
    }

    /// Factorises in place (`A = L L^T`).
    pub fn factor(&mut self) -> Result<(), NotPositiveDefinite> {
        let n = self.blocks.len();
        for j in 0..n {
            let [ajj, lj1] = self.blocks[j];
            let s = ajj - lj1 * lj1.transpose();
            let inv = inverse_cholesky(&s).ok_or(NotPositiveDefinite(j))?;
            self.blocks[j][0] = inv;
            if j + 1 < n {
                // L(j+1, j) = A(j+1, j) L(j, j)^-T
                let a = self.blocks[j + 1][1];
                self.blocks[j + 1][1] = a * inv.transpose();
            }
        }
        Ok(())
    }

    /// Solves `A x = b` in place after [`Self::factor`].
    pub fn solve(&self, b: &mut [Vector3]) {
        let n = self.blocks.len();
        for j in 0..n {
            let [inv, l1] = &self.blocks[j];
            let mut t = b[j];
            if j >= 1 {
                t -= l1 * b[j - 1];
            }
            b[j] = lower_mul(inv, &t);
        }
        for j in (0..n).rev() {
            let mut t = b[j];
            if j + 1 < n {
                t -= self.blocks[j + 1][1].tr_mul(&b[j + 1]);
            }
            b[j] = lower_tr_mul(&self.blocks[j][0], &t);
        }
    }
}

/// Where a dense factor's non-zeros are: each row's first non-zero column,
/// and for each column the rows below the diagonal that reach it (in
/// order), for the back substitution.
#[derive(Clone, Debug, Default)]
pub struct Envelope {
    first: Vec<usize>,
    below_start: Vec<usize>,
    below: Vec<usize>,
}

/// Factorises the dense symmetric `m x m` matrix `a` (row-major) in place
/// as `L L^T` (lower triangle); `false` if it is not positive definite.
/// Only each row's envelope is worked on (from its first non-zero column;
/// the factor fills no entry outside it), so a banded matrix, such as a
/// tether chain's links, costs its band and not `m^3`. The skipped terms are
/// exact zeros: the factor is the dense one, bit for bit.
pub fn dense_cholesky(a: &mut [f64], m: usize, envelope: &mut Envelope) -> bool {
    let first = &mut envelope.first;
    first.clear();
    first.extend((0..m).map(|i| (0..i).find(|&k| a[i * m + k] != 0.0).unwrap_or(i)));
    for j in 0..m {
        let row_j = &a[j * m..j * m + j];
        let mut d = a[j * m + j];
        for x in &row_j[first[j]..] {
            d -= x * x;
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j * m + j] = d;
        for i in j + 1..m {
            if first[i] > j {
                continue;
            }
            let from = first[i].max(first[j]);
            let mut t = a[i * m + j];
            for k in from..j {
                t -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = t / d;
        }
    }
    envelope.below_start.clear();
    envelope.below.clear();
    for i in 0..m {
        envelope.below_start.push(envelope.below.len());
        envelope
            .below
            .extend((i + 1..m).filter(|&k| envelope.first[k] <= i));
    }
    envelope.below_start.push(envelope.below.len());
    true
}

/// Solves `L L^T x = b` in place with a factor and envelope from
/// [`dense_cholesky`].
pub fn dense_solve(l: &[f64], m: usize, envelope: &Envelope, b: &mut [f64]) {
    let first = &envelope.first;
    for i in 0..m {
        let mut t = b[i];
        for k in first[i]..i {
            t -= l[i * m + k] * b[k];
        }
        b[i] = t / l[i * m + i];
    }
    for i in (0..m).rev() {
        let mut t = b[i];
        let below = &envelope.below[envelope.below_start[i]..envelope.below_start[i + 1]];
        for &k in below {
            t -= l[k * m + i] * b[k];
        }
        b[i] = t / l[i * m + i];
    }
}

/// The 3x3 matrix of a free particle's implicit step, `m + dt D + dt^2 K`.
pub fn free_particle_matrix(inv_mass: f64, coupling: &NodeCoupling, dt: f64) -> Mat3 {
    Mat3::from_diagonal_element(1.0 / inv_mass)
        + coupling.damping * dt
        + coupling.stiffness * (dt * dt)
}

/// Steps between refactorisations of a rod's matrix by default.
pub const REFACTOR_EVERY: u32 = 4;

/// The longest a simulation reuses its matrices, s: a lagged Jacobian goes
/// stale with the time the structure has turned in, not with the steps, so
/// at steps longer than 16 ms they are refactorised more often than every
/// [`REFACTOR_EVERY`] steps (the reference kite's largest stable step rose
/// from 42 to about 60 ms with it; at 16 ms and below nothing changes).
pub const REFACTOR_WITHIN: f64 = 0.064;

/// Steps between refactorisations at a step of `dt`: [`REFACTOR_EVERY`],
/// fewer when they would span more than [`REFACTOR_WITHIN`], at least one.
pub fn refactor_steps(dt: f64) -> u32 {
    // (The small allowance keeps exactly 16 ms at four steps.)
    let within = (REFACTOR_WITHIN / dt * (1.0 + 1e-9)).floor();
    if within.is_finite() {
        (within.min(f64::from(REFACTOR_EVERY)) as u32).max(1)
    } else {
        REFACTOR_EVERY
    }
}

/// Working storage of one rod's implicit step (allocated once per layout).
///
/// The matrix depends on the segments' directions, which turn slowly next to
/// the step; it is factorised every [`RodSolver::refactor_every`] steps and
/// reused in between (a lagged Jacobian: the forces on the right side are
/// always the current ones, so the step stays consistent; only its
/// implicitness is that of a slightly older linearisation). The end
/// damper's Sherman-Morrison vector is lagged with it.
#[derive(Clone, Debug)]
pub struct RodSolver {
    matrix: BlockBand,
    rhs: Vec<Vector3>,
    /// `A^-1 w` of the end damper, and its chord direction.
    coupling: Vec<Vector3>,
    chord: Option<Vector3>,
    /// The segments' stiffness blocks of the factorised matrix.
    stiffness: Vec<Mat3>,
    /// The nodes' coupling stiffness of the factorised matrix.
    coupling_stiffness: Vec<Mat3>,
    /// Steps taken with the current factorisation, and its `dt`.
    age: u32,
    factored_dt: f64,
    /// Whether any node is held (then its rows are the identity's).
    any_held: bool,
    /// Steps between refactorisations (1 for every step).
    pub refactor_every: u32,
}

impl Default for RodSolver {
    fn default() -> Self {
        RodSolver::new(0)
    }
}

impl RodSolver {
    /// Storage for a rod of `nodes` nodes.
    pub fn new(nodes: usize) -> Self {
        RodSolver {
            matrix: BlockBand::new(nodes),
            rhs: vec![Vector3::zeros(); nodes],
            coupling: vec![Vector3::zeros(); nodes],
            chord: None,
            stiffness: vec![Mat3::zeros(); nodes.saturating_sub(1)],
            coupling_stiffness: vec![Mat3::zeros(); nodes],
            age: u32::MAX,
            factored_dt: 0.0,
            any_held: false,
            refactor_every: REFACTOR_EVERY,
        }
    }

    /// Forces a refactorisation at the next step (after a teleport, a
    /// change of constants or of held nodes).
    pub fn invalidate(&mut self) {
        self.age = u32::MAX;
    }

    /// Whether the next step will factorise the matrix again (every
    /// `refactor_every` steps, or when `dt` changed).
    pub fn due(&self, dt: f64) -> bool {
        self.age >= self.refactor_every || self.factored_dt != dt
    }

    #[cfg(any(test, feature = "internals"))]
    /// Advances one rod's nodes by the linearly implicit Euler step: `x`,
    /// `v`, `f` (the total force), `inv_mass` and `coupling` (what other
    /// elements add to the matrix, read only when it is factorised) are the
    /// rod's slices, node 0 first. A node with `inv_mass == 0` is held still.
    /// Returns an error if the matrix is not positive definite (a
    /// non-finite or degenerate state); the state is then left as it was.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        k: &RodConstants,
        x: &mut [Vector3],
        v: &mut [Vector3],
        f: &[Vector3],
        inv_mass: &[f64],
        coupling: &[NodeCoupling],
        dt: f64,
    ) -> Result<(), NotPositiveDefinite> {
        self.refactor_if_due(k, x, inv_mass, coupling, dt)?;
        self.velocity_change(k, v, f, inv_mass, dt);
        self.apply(x, v, inv_mass, dt);
        Ok(())
    }

    /// Factorises the matrix if it is due (see [`Self::due`]).
    pub fn refactor_if_due(
        &mut self,
        k: &RodConstants,
        x: &[Vector3],
        inv_mass: &[f64],
        coupling: &[NodeCoupling],
        dt: f64,
    ) -> Result<(), NotPositiveDefinite> {
        if self.due(dt)
            && let Err(e) = self.factorise(k, x, inv_mass, coupling, dt)
        {
            self.age = u32::MAX;
            return Err(e);
        }
        Ok(())
    }

    /// The step's velocity change `dv` (into [`Self::dv`]) with the current
    /// factorisation, for velocities `v` and total forces `f`.
    pub fn velocity_change(
        &mut self,
        k: &RodConstants,
        v: &[Vector3],
        f: &[Vector3],
        inv_mass: &[f64],
        dt: f64,
    ) {
        let n = v.len();
        debug_assert_eq!(self.rhs.len(), n);
        self.age = self.age.saturating_add(1);
        let mut b = std::mem::take(&mut self.rhs);
        for i in 0..n {
            b[i] = f[i] * dt;
        }
        // The right side's -dt^2 K v with the factorised stiffness.
        let dt2 = dt * dt;
        for (i, stiff) in self.stiffness.iter().enumerate() {
            let kv = stiff * (v[i] - v[i + 1]) * dt2;
            b[i] -= kv;
            b[i + 1] += kv;
        }
        for (i, stiff) in self.coupling_stiffness.iter().enumerate() {
            b[i] -= stiff * v[i] * dt2;
        }
        let kb = dt2 * bending_constants(k).0;
        for p in 1..n - 1 {
            let rate = (v[p - 1] - 2.0 * v[p] + v[p + 1]) * kb;
            b[p - 1] -= rate;
            b[p] += rate * 2.0;
            b[p + 1] -= rate;
        }
        self.solve(&mut b, inv_mass, k, dt);
        self.rhs = b;
    }

    /// Solves `A x = b` in place with the current factorisation, the end
    /// damper included (Sherman-Morrison); held nodes get zero.
    pub fn solve(&self, b: &mut [Vector3], inv_mass: &[f64], k: &RodConstants, dt: f64) {
        let n = b.len();
        if self.any_held {
            for i in (0..n).filter(|&i| inv_mass[i] == 0.0) {
                b[i] = Vector3::zeros();
            }
        }
        self.matrix.solve(b);
        // The end damper: + dt e w w^T with w = (e_0 - e_last) (x) u, with
        // the factorisation's y = A^-1 w.
        if let Some(u) = self.chord {
            let y = &self.coupling;
            let wz = u.dot(&(b[0] - b[n - 1]));
            let wy = u.dot(&(y[0] - y[n - 1]));
            let e = dt * k.end_damping;
            let scale = e * wz / (1.0 + e * wy);
            for (bi, yi) in b.iter_mut().zip(y.iter()) {
                *bi -= yi * scale;
            }
        }
    }

    /// The last [`Self::velocity_change`], node 0 first.
    pub fn dv(&self) -> &[Vector3] {
        &self.rhs
    }

    #[cfg(any(test, feature = "internals"))]
    /// `v += dv`, `x += dt v` (held nodes stay).
    pub fn apply(&self, x: &mut [Vector3], v: &mut [Vector3], inv_mass: &[f64], dt: f64) {
        apply_velocity_change(x, v, &self.rhs, inv_mass, dt);
    }

    /// Assembles and factorises `M + dt D + dt^2 K` at the current positions.
    fn factorise(
        &mut self,
        k: &RodConstants,
        x: &[Vector3],
        inv_mass: &[f64],
        coupling: &[NodeCoupling],
        dt: f64,
    ) -> Result<(), NotPositiveDefinite> {
        let n = x.len();
        let a = &mut self.matrix;
        for (i, &w) in inv_mass.iter().enumerate().take(n) {
            let m = if w > 0.0 { 1.0 / w } else { 1.0 };
            let c = coupling.get(i).copied().unwrap_or_default();
            self.coupling_stiffness[i] = c.stiffness;
            a.blocks[i] = [
                Mat3::from_diagonal_element(m) + c.damping * dt + c.stiffness * (dt * dt),
                Mat3::zeros(),
                Mat3::zeros(),
            ];
        }
        // Axial springs and their damping: J on (i, i) and (i+1, i+1), -J
        // on (i+1, i).
        let (c_ax, d_ax, rest) = (k.segment_stiffness, k.segment_damping, k.segment_length);
        for i in 0..n - 1 {
            let d = x[i + 1] - x[i];
            let len = d.norm();
            if len.is_nan() || len <= 0.0 || !len.is_finite() {
                return Err(NotPositiveDefinite(i));
            }
            let u = d / len;
            let stiff = axial_stiffness(&u, len, rest, c_ax);
            let block = u * u.transpose() * (dt * d_ax) + stiff * (dt * dt);
            self.stiffness[i] = stiff;
            a.blocks[i][0] += block;
            a.blocks[i + 1][0] += block;
            a.blocks[i + 1][1] -= block;
        }
        // Bending: beta s s^T (x) I with s = (1, -2, 1), damping gamma likewise.
        let (beta, gamma) = bending_constants(k);
        let w = dt * gamma + dt * dt * beta;
        let (w1, w2, w4) = (
            Mat3::from_diagonal_element(w),
            Mat3::from_diagonal_element(-2.0 * w),
            Mat3::from_diagonal_element(4.0 * w),
        );
        for p in 1..n - 1 {
            a.blocks[p - 1][0] += w1;
            a.blocks[p][0] += w4;
            a.blocks[p + 1][0] += w1;
            a.blocks[p][1] += w2;
            a.blocks[p + 1][1] += w2;
            a.blocks[p + 1][2] += w1;
        }
        // Held nodes: identity rows, no change.
        self.any_held = false;
        for i in (0..n).filter(|&i| inv_mass[i] == 0.0) {
            a.pin(i);
            self.any_held = true;
        }
        a.factor()?;
        // The end damper's y = A^-1 w.
        let chord = x[n - 1] - x[0];
        let chord_len = chord.norm();
        self.chord = None;
        self.coupling.fill(Vector3::zeros());
        if k.end_damping > 0.0 && chord_len > 0.0 {
            let u = chord / chord_len;
            let y = &mut self.coupling;
            y.fill(Vector3::zeros());
            if inv_mass[0] > 0.0 {
                y[0] = u;
            }
            if inv_mass[n - 1] > 0.0 {
                y[n - 1] = -u;
            }
            a.solve(y);
            self.chord = Some(u);
        }
        self.age = 0;
        self.factored_dt = dt;
        Ok(())
    }
}

/// The bending stiffness and damping per unit `|A - 2P + B|`, `k / l^2` and
/// `g / l^2` (the report's torsion law linearised without damping).
fn bending_constants(k: &RodConstants) -> (f64, f64) {
    let inv_l2 = 1.0 / (k.segment_length * k.segment_length);
    match k.law {
        BendingLaw::Curvature { .. } => (k.torsion_stiffness * inv_l2, k.torsion_damping * inv_l2),
        BendingLaw::ReportTorsion => (k.torsion_stiffness * inv_l2, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::bending::TorsionScaling;

    #[test]
    fn block_band_solves_against_a_dense_product() {
        // A symmetric, diagonally dominant block band; check A x = b.
        let n = 7;
        let mut a = BlockBand::new(n);
        let entry = |r: usize, c: usize| ((r * 7 + c * 3) % 5) as f64 * 0.3 - 0.5;
        for i in 0..n {
            for k in 0..=2.min(i) {
                let j = i - k;
                let mut m = Mat3::from_fn(|r, c| entry(3 * i + r, 3 * j + c));
                if k == 0 {
                    m = (m + m.transpose()) / 2.0 + Mat3::from_diagonal_element(20.0);
                }
                a.add(i, j, &m);
            }
        }
        let full = |r: usize, c: usize| band_entry(&a, r, c);
        let x_true: Vec<Vector3> = (0..n)
            .map(|i| Vector3::new((i as f64).sin(), (2.0 * i as f64).cos(), i as f64 * 0.1))
            .collect();
        let mut b = dense_product(n, full, &x_true);
        let original = a.clone();
        a.factor().unwrap();
        a.solve(&mut b);
        for (x, t) in b.iter().zip(&x_true) {
            assert!((x - t).norm() < 1e-12, "{x} vs {t}");
        }
        // A right side zero in its leading rows (the forward pass starts at
        // its first non-zero row): still A x = b.
        let mut rhs = vec![Vector3::zeros(); n];
        rhs[n - 2] = Vector3::new(0.0, 1.5, -2.0);
        rhs[n - 1] = Vector3::new(0.5, 0.0, 1.0);
        let mut x = rhs.clone();
        a.solve(&mut x);
        let full = |r: usize, c: usize| band_entry(&original, r, c);
        for (got, want) in dense_product(n, full, &x).iter().zip(&rhs) {
            assert!((got - want).norm() < 1e-12, "{got} vs {want}");
        }
        assert!(x[0].norm() > 0.0, "the solution reaches the first row");
    }

    /// Entry `(r, c)` of the symmetric matrix a (not factorised) band holds.
    fn band_entry(a: &BlockBand, r: usize, c: usize) -> f64 {
        let (i, j) = (r / 3, c / 3);
        if i >= j && i - j <= 2 {
            a.block(i, j)[(r % 3, c % 3)]
        } else if j > i && j - i <= 2 {
            a.block(j, i)[(c % 3, r % 3)]
        } else {
            0.0
        }
    }

    /// `A x` for a block matrix of `n` block rows given entry by entry.
    fn dense_product(n: usize, full: impl Fn(usize, usize) -> f64, x: &[Vector3]) -> Vec<Vector3> {
        (0..n)
            .map(|i| {
                Vector3::from_fn(|r, _| {
                    (0..3 * n)
                        .map(|c| full(3 * i + r, c) * x[c / 3][c % 3])
                        .sum()
                })
            })
            .collect()
    }

    #[test]
    fn block_tridiagonal_solves_against_a_dense_product_and_refuses_indefinite() {
        let n = 6;
        let mut a = BlockTridiagonal::new(n);
        let entry = |r: usize, c: usize| ((r * 5 + c * 7) % 9) as f64 * 0.2 - 0.8;
        let mut blocks = vec![[Mat3::zeros(); 2]; n];
        for (i, row) in blocks.iter_mut().enumerate() {
            for (k, block) in row.iter_mut().enumerate().take(i.min(1) + 1) {
                let mut m = Mat3::from_fn(|r, c| entry(3 * i + r, 3 * (i - k) + c));
                if k == 0 {
                    m = (m + m.transpose()) / 2.0 + Mat3::from_diagonal_element(12.0);
                }
                *block = m;
                a.add(i, i - k, &m);
            }
        }
        let full = |r: usize, c: usize| -> f64 {
            let (i, j) = (r / 3, c / 3);
            match i as isize - j as isize {
                0 => blocks[i][0][(r % 3, c % 3)],
                1 => blocks[i][1][(r % 3, c % 3)],
                -1 => blocks[j][1][(c % 3, r % 3)],
                _ => 0.0,
            }
        };
        let x_true: Vec<Vector3> = (0..n)
            .map(|i| Vector3::new((i as f64).cos(), 0.3 * i as f64, -(i as f64).sin()))
            .collect();
        let mut b = dense_product(n, full, &x_true);
        a.factor().unwrap();
        a.solve(&mut b);
        for (x, t) in b.iter().zip(&x_true) {
            assert!((x - t).norm() < 1e-12, "{x} vs {t}");
        }
        let mut bad = BlockTridiagonal::new(2);
        bad.add(0, 0, &Mat3::identity());
        bad.add(1, 1, &Mat3::identity());
        bad.add(1, 0, &Mat3::from_diagonal_element(2.0));
        assert_eq!(bad.factor(), Err(NotPositiveDefinite(1)));
    }

    #[test]
    fn dense_cholesky_solves() {
        let mut a = vec![4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0];
        let full = a.clone();
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| full[i * 3 + j] * x[j]).sum())
            .collect();
        let mut envelope = Envelope::default();
        assert!(dense_cholesky(&mut a, 3, &mut envelope));
        dense_solve(&a, 3, &envelope, &mut b);
        for (got, want) in b.iter().zip(x) {
            assert!((got - want).abs() < 1e-12);
        }
        assert!(!dense_cholesky(&mut [1.0, 2.0, 2.0, 1.0], 2, &mut envelope));
    }

    #[test]
    fn the_envelope_factor_is_the_dense_one_and_solves_a_banded_system() {
        // A tridiagonal block with two dense rows at the end (a chain whose
        // last links touch the rest of a structure).
        let m = 12;
        let mut a = vec![0.0; m * m];
        for i in 0..m {
            a[i * m + i] = 4.0 + i as f64 * 0.1;
            if i > 0 && i < m - 2 {
                a[i * m + i - 1] = -1.0;
                a[(i - 1) * m + i] = -1.0;
            }
        }
        for i in m - 2..m {
            for j in 0..i {
                a[i * m + j] = 0.05 * (1 + i + j) as f64 / m as f64;
                a[j * m + i] = a[i * m + j];
            }
        }
        let x: Vec<f64> = (0..m).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut b: Vec<f64> = (0..m)
            .map(|i| (0..m).map(|j| a[i * m + j] * x[j]).sum())
            .collect();
        let mut envelope = Envelope::default();
        let mut factor = a.clone();
        assert!(dense_cholesky(&mut factor, m, &mut envelope));
        let first = envelope.first.clone();
        assert_eq!(&first[..4], &[0, 0, 1, 2]);
        assert_eq!(first[m - 1], 0);
        // L L^T gives back the matrix.
        for i in 0..m {
            for j in 0..=i {
                let lij: f64 = (0..=j)
                    .map(|k| {
                        let l =
                            |r: usize, c: usize| if c < first[r] { 0.0 } else { factor[r * m + c] };
                        l(i, k) * l(j, k)
                    })
                    .sum();
                assert!((lij - a[i * m + j]).abs() < 1e-12, "({i}, {j})");
            }
        }
        dense_solve(&factor, m, &envelope, &mut b);
        for (got, want) in b.iter().zip(&x) {
            assert!((got - want).abs() < 1e-12);
        }
    }

    #[test]
    fn matrices_are_reused_for_at_most_four_steps_and_64_ms() {
        assert_eq!(refactor_steps(1e-3), 4);
        assert_eq!(refactor_steps(0.016), 4);
        assert_eq!(refactor_steps(1.0 / 64.0), 4);
        assert_eq!(refactor_steps(0.02), 3);
        assert_eq!(refactor_steps(0.032), 2);
        assert_eq!(refactor_steps(0.05), 1);
        assert_eq!(refactor_steps(0.5), 1);
    }

    #[test]
    fn indefinite_matrix_is_refused() {
        let mut a = BlockBand::new(2);
        a.add(0, 0, &Mat3::identity());
        a.add(1, 1, &Mat3::identity());
        a.add(1, 0, &Mat3::from_diagonal_element(2.0));
        assert_eq!(a.factor(), Err(NotPositiveDefinite(1)));
    }

    fn constants(nodes: usize) -> RodConstants {
        let spec = crate::structure::rod::RodSpec {
            bending_law: BendingLaw::Curvature { damping: 0.3 },
            end_damping: 4.0,
            torsion_scaling: TorsionScaling::Uniform,
            ..crate::structure::rod::RodSpec::new(nodes, 0.35, 2.0, 20_000.0, 2.0, 60.0)
        };
        spec.constants()
    }

    /// The rod's own forces, by the force laws the explicit step uses.
    fn rod_forces(k: &RodConstants, x: &[Vector3], v: &[Vector3]) -> Vec<Vector3> {
        let mut f = vec![Vector3::zeros(); x.len()];
        crate::forces::rod_forces::add_segment_forces(k, x, v, &mut f);
        crate::forces::rod_forces::add_bending_forces(k, x, v, &mut f);
        f
    }

    fn perturbed_rod(n: usize) -> (Vec<Vector3>, Vec<Vector3>) {
        let k = constants(n);
        let x = (0..n)
            .map(|i| {
                let s = i as f64 * k.segment_length * 1.002;
                Vector3::new(s, 0.03 * (s * 2.0).sin(), 0.01 * s * s)
            })
            .collect();
        let v = (0..n)
            .map(|i| Vector3::new(0.1 * (i as f64).cos(), 0.2, -0.05 * i as f64))
            .collect();
        (x, v)
    }

    /// A perturbed rod of `n` nodes, its forces, and its velocities after
    /// one implicit step of `dt`.
    struct OneStep {
        k: RodConstants,
        x0: Vec<Vector3>,
        v0: Vec<Vector3>,
        f0: Vec<Vector3>,
        inv_mass: Vec<f64>,
        v: Vec<Vector3>,
    }

    fn one_step(n: usize, dt: f64) -> OneStep {
        let k = constants(n);
        let (x0, v0) = perturbed_rod(n);
        let f0 = rod_forces(&k, &x0, &v0);
        let inv_mass = vec![1.0 / k.node_mass; n];
        let (mut x, mut v) = (x0.clone(), v0.clone());
        RodSolver::new(n)
            .step(&k, &mut x, &mut v, &f0, &inv_mass, &[], dt)
            .unwrap();
        OneStep {
            k,
            x0,
            v0,
            f0,
            inv_mass,
            v,
        }
    }

    #[test]
    fn small_steps_match_the_explicit_step() {
        // As dt -> 0 the implicit update agrees with symplectic Euler to
        // first order: compare the velocity change per unit time.
        let (n, dt) = (6, 1e-7);
        let OneStep {
            v0,
            f0: f,
            inv_mass,
            v,
            ..
        } = one_step(n, dt);
        for i in 0..n {
            let implicit = (v[i] - v0[i]) / dt;
            let explicit = f[i] * inv_mass[i];
            assert!(
                (implicit - explicit).norm() < 1e-3 * explicit.norm().max(1.0),
                "node {i}: {implicit} vs {explicit}"
            );
        }
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // dense matrix arithmetic reads clearer by index
    fn step_solves_the_linearised_backward_euler_equations() {
        // Check (M + dt D + dt^2 K) dv = dt (f - dt K v) against Jacobians
        // taken by central differences of the force laws themselves.
        let (n, dt) = (5, 2e-3);
        let OneStep {
            k, x0, v0, f0, v, ..
        } = one_step(n, dt);
        let dv: Vec<f64> = (0..n)
            .flat_map(|i| (0..3).map(move |c| (i, c)))
            .map(|(i, c)| v[i][c] - v0[i][c])
            .collect();
        let m = 3 * n;
        let h = 1e-7;
        let v_rest = vec![Vector3::zeros(); n];
        let jac_at = |v_at: &[Vector3], by_velocity: bool| -> Vec<Vec<f64>> {
            let mut j = vec![vec![0.0; m]; m];
            for col in 0..m {
                let (node, c) = (col / 3, col % 3);
                let (mut xp, mut vp) = (x0.clone(), v_at.to_vec());
                let (mut xm, mut vm) = (x0.clone(), v_at.to_vec());
                if by_velocity {
                    vp[node][c] += h;
                    vm[node][c] -= h;
                } else {
                    xp[node][c] += h;
                    xm[node][c] -= h;
                }
                let (fp, fm) = (rod_forces(&k, &xp, &vp), rod_forces(&k, &xm, &vm));
                for row in 0..m {
                    j[row][col] = -(fp[row / 3][row % 3] - fm[row / 3][row % 3]) / (2.0 * h);
                }
            }
            j
        };
        // K at rest velocities: the step leaves out the position dependence
        // of the damping forces (their direction), as Baraff and Witkin do.
        let (kx, dx) = (jac_at(&v_rest, false), jac_at(&v0, true));
        let vflat: Vec<f64> = (0..m).map(|r| v0[r / 3][r % 3]).collect();
        for row in 0..m {
            let lhs: f64 = k.node_mass * dv[row]
                + (0..m)
                    .map(|c| (dt * dx[row][c] + dt * dt * kx[row][c]) * dv[c])
                    .sum::<f64>();
            let kv: f64 = (0..m).map(|c| kx[row][c] * vflat[c]).sum();
            let rhs = dt * (f0[row / 3][row % 3] - dt * kv);
            // The segments are stretched (geometric term kept), so the
            // linearisation is exact up to the difference quotients.
            assert!(
                (lhs - rhs).abs() < 1e-6 * rhs.abs().max(1e-3),
                "row {row}: {lhs} vs {rhs}"
            );
        }
    }

    #[test]
    fn free_particle_with_a_coupled_spring_is_backward_euler() {
        // m x'' = -c x - d x': one step of the coupled update against the
        // backward Euler formula solved by hand.
        let (m, c, d, dt) = (0.1, 1000.0, 2.0, 0.01);
        let axis = Vector3::new(0.0, 1.0, 0.0);
        let uu = axis * axis.transpose();
        let coupling = NodeCoupling {
            stiffness: uu * c,
            damping: uu * d,
        };
        let (x0, v0) = (0.02, -0.3);
        let mut x = axis * x0;
        let mut v = axis * v0;
        let f = axis * (-c * x0 - d * v0);
        free_particle_step(&mut x, &mut v, &f, 1.0 / m, &coupling, dt);
        let dv = dt * (-c * x0 - d * v0 - dt * c * v0) / (m + dt * d + dt * dt * c);
        assert!((v.y - (v0 + dv)).abs() < 1e-12);
        assert!((x.y - (x0 + dt * (v0 + dv))).abs() < 1e-12);
        // Far past the explicit limit (omega dt = 1) it still decays.
        let mut e = f64::INFINITY;
        for _ in 0..200 {
            let f = axis * (-c * x.y - d * v.y);
            free_particle_step(&mut x, &mut v, &f, 1.0 / m, &coupling, dt);
            let energy = 0.5 * m * v.y * v.y + 0.5 * c * x.y * x.y;
            assert!(energy <= e + 1e-15);
            e = energy;
        }
    }

    #[test]
    fn held_node_stays_and_others_move() {
        let n = 5;
        let k = constants(n);
        let (mut x, mut v) = perturbed_rod(n);
        let x_held = x[0];
        let f = vec![Vector3::new(0.0, 0.0, -1.0); n];
        let mut inv_mass = vec![1.0 / k.node_mass; n];
        inv_mass[0] = 0.0;
        RodSolver::new(n)
            .step(&k, &mut x, &mut v, &f, &inv_mass, &[], 1e-3)
            .unwrap();
        assert_eq!(x[0], x_held);
        assert_eq!(v[0], Vector3::zeros());
        assert!(v[n - 1].norm() > 0.0);
    }

    #[test]
    fn large_step_of_a_stiff_rod_stays_bounded() {
        // 500 steps of 10 ms, far beyond the explicit limit (about 0.03 ms
        // here): a free rod released stretched and bent settles instead of
        // blowing up.
        let n = 20;
        let k = constants(n);
        let mut x: Vec<Vector3> = (0..n)
            .map(|i| Vector3::new(i as f64 * k.segment_length * 1.01, 0.0, 0.0))
            .collect();
        x[n / 2].y += 0.05;
        let mut v = vec![Vector3::zeros(); n];
        let inv_mass = vec![1.0 / k.node_mass; n];
        let mut solver = RodSolver::new(n);
        for _ in 0..500 {
            let f = rod_forces(&k, &x, &v);
            solver
                .step(&k, &mut x, &mut v, &f, &inv_mass, &[], 0.01)
                .unwrap();
        }
        // The vibration is gone: what moves is a rigid spin (the linearised
        // step does not conserve angular momentum exactly; it picks up a
        // slow spin from the released bend), so relative velocities vanish.
        let com: Vector3 = x.iter().sum::<Vector3>() / n as f64;
        let axis = (x[n - 1] - x[0]).normalize();
        let spin = (v[n - 1] - v[0]) / (x[n - 1] - x[0]).norm();
        for i in 0..n {
            let along = (x[i] - com).dot(&axis);
            let rigid = spin * along;
            assert!(
                (v[i] - rigid).norm() < 1e-3,
                "node {i} vibrates: {}",
                (v[i] - rigid).norm()
            );
            let off_line = ((x[i] - com) - axis * along).norm();
            assert!(off_line < 1e-3, "node {i} still bent: {off_line}");
        }
        assert!(spin.norm() < 0.05, "spurious spin {} rad/s", spin.norm());
        let length: f64 = x.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        assert!((length / (k.segment_length * (n - 1) as f64) - 1.0).abs() < 1e-3);
        // Momentum: internal forces only, so the centre of mass stays put.
        let com: Vector3 = x.iter().sum::<Vector3>() / n as f64;
        assert!((com.x - k.segment_length * 1.01 * (n - 1) as f64 / 2.0).abs() < 1e-6);
    }
}
