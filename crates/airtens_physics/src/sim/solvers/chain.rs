//! The linearly implicit Euler step of a tether's chain of point masses.
//!
//! A segmented tether is a chain: the anchor, the line's points (light
//! particles, a few grams each) and its end on the kite. Its segments are
//! stiff tension-only springs under the kite's pull, so with an explicit step
//! both their stretch and the transverse stiffness of their tension (`T / l`
//! across each segment) set a step far below a kite's. Here the chain's
//! points are advanced together by one backward Euler step, as a rod's nodes
//! are (see [`crate::sim::solvers::implicit`]):
//!
//! `(M + dt D + dt^2 K) dv = dt (f - dt K v)`,
//!
//! where `K` holds every taut segment between the anchor and the last point
//! (its axial stiffness and the geometric term `T / l (I - u u^T)`, see
//! [`axial_stiffness`]) and `D` their damping along the line and the line's
//! cross-flow drag ([`crate::forces::line::segment_drag_damping`]). Each segment
//! couples only neighbouring points, so the matrix is block-tridiagonal
//! ([`BlockTridiagonal`]) and its factorisation and solve cost is linear in
//! the segments. The segment
//! from the last point to the line's end is not in the chain (its end is on
//! the kite, in another block): the engine takes it in with the kite's cables
//! (see `sim::cable_coupling`), and only its drag's share on the last point
//! is here. The anchor segment's stiffness acts on the first point's
//! velocity relative to the anchor's.

use crate::Vector3;
use crate::forces::line::{LineDrag, segment_drag_damping};
use crate::forces::spring::SpringParams;
use crate::sim::solvers::implicit::{
    BlockTridiagonal, Mat3, NodeCoupling, NotPositiveDefinite, axial_stiffness,
};

/// The line a chain belongs to, as the chain's step sees it: its two ends
/// outside the chain, each segment's spring, the drag and the wind at each
/// segment's middle.
#[derive(Clone, Copy, Debug)]
pub struct ChainLine<'a> {
    /// The anchor's position and velocity.
    pub anchor: (Vector3, Vector3),
    /// The line's end (after the last point): position and velocity.
    pub end: (Vector3, Vector3),
    /// One segment's spring (every segment has the same).
    pub segment: SpringParams,
    /// The line's drag.
    pub drag: LineDrag,
    /// Air density, kg/m^3.
    pub air_density: f64,
    /// The wind at each segment's middle, from the anchor's (one more than
    /// the points).
    pub winds: &'a [Vector3],
}

/// The particle arrays a chain's points are read from, indexed by the
/// chain's `nodes`.
#[derive(Clone, Copy, Debug)]
pub struct ChainArrays<'a> {
    /// Positions.
    pub position: &'a [Vector3],
    /// Velocities.
    pub velocity: &'a [Vector3],
    /// Inverse masses (zero: held still).
    pub inv_mass: &'a [f64],
    /// What other elements add to each particle's matrix.
    pub coupling: &'a [NodeCoupling],
}

/// Working storage of one chain's implicit step.
#[derive(Clone, Debug, Default)]
pub struct ChainSolver {
    matrix: BlockTridiagonal,
    /// The anchor segment's stiffness block at the factorisation.
    anchor_stiffness: Mat3,
    /// Each inner segment's stiffness block (point `k` to `k + 1`).
    stiffness: Vec<Mat3>,
    /// Each point's coupling stiffness at the factorisation.
    coupling_stiffness: Vec<Mat3>,
    /// Which segments were active (anchor's first, the last one's too),
    /// and each one's direction and stretch then.
    taut: Vec<bool>,
    built_on: Vec<(Vector3, f64)>,
    /// The largest turn of a segment, rad, the matrix stays valid for, and
    /// its cosine.
    max_turn: f64,
    max_turn_cos: f64,
    rhs: Vec<Vector3>,
    any_held: bool,
    factorised: bool,
}

/// Whether a line segment of `length` stretching at `rate` is in this
/// step's implicit solve: taut now, or taut at the end of the step if its
/// ends kept their velocities. A slack segment that the step will pull taut
/// must be in it: left out, it would snap taut between two steps with the
/// whole of its stiffness explicit, and a falling line would whip.
pub fn segment_active(length: f64, rate: f64, rest: f64, dt: f64) -> bool {
    length > rest || length + dt * rate > rest
}

#[cfg(test)]
/// A line segment's force in a step of `dt`: an active segment (see
/// [`segment_active`]) is a linear spring-damper for the step (so its force
/// is the one the implicit step linearises: a segment about to go taut is
/// pulled taut by the end of the step, not in one jump), an inactive one
/// does nothing. Returns the force on `a` (the negative on `b`), whether it
/// is active, and the tension-only law's tension and length (what the
/// segment carries now, for reports).
pub fn segment_force(
    xa: &Vector3,
    xb: &Vector3,
    va: &Vector3,
    vb: &Vector3,
    p: &SpringParams,
    dt: f64,
) -> (Vector3, bool, crate::forces::spring::LinkForce) {
    let cable = crate::forces::spring::cable_force(xa, xb, va, vb, p);
    let d = xb - xa;
    let length = d.norm();
    if !(length > 0.0 && length.is_finite()) {
        return (cable.on_a, false, cable);
    }
    let u = d / length;
    let rate = (vb - va).dot(&u);
    if !segment_active(length, rate, p.rest_length, dt) {
        return (Vector3::zeros(), false, cable);
    }
    let tension = p.stiffness * (length - p.rest_length) + p.damping * rate;
    (u * tension, true, cable)
}

/// One segment of a chain in a step, from its end `a` to its end `b`: the
/// forces on its ends (its spring as [`segment_force`] takes it, and its
/// cross-flow drag in `wind`, half on each end, see
/// [`crate::forces::line::segment_drag`]), whether it is active, and the
/// tension-only law's tension and its length (for reports). The same as
/// those two functions, with the segment's axis found once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentStep {
    /// Force on `a`, N.
    pub on_a: Vector3,
    /// Force on `b`, N.
    pub on_b: Vector3,
    /// Whether it is in the step's implicit solve (see [`segment_active`]).
    pub active: bool,
    /// The tension it carries now, N (zero when slack).
    pub tension: f64,
    /// Its length, m.
    pub length: f64,
    /// Unit vector from `a` to `b` (zero for a segment of no length).
    pub direction: Vector3,
}

/// See [`SegmentStep`].
#[allow(clippy::too_many_arguments)]
pub fn segment_step(
    (xa, va): (&Vector3, &Vector3),
    (xb, vb): (&Vector3, &Vector3),
    p: &SpringParams,
    drag: &LineDrag,
    wind: &Vector3,
    rho: f64,
    dt: f64,
) -> SegmentStep {
    let d = xb - xa;
    let length = d.norm();
    if !(length > 0.0 && length.is_finite()) {
        return SegmentStep {
            on_a: Vector3::zeros(),
            on_b: Vector3::zeros(),
            active: false,
            tension: 0.0,
            length,
            direction: Vector3::zeros(),
        };
    }
    let u = d / length;
    let rate = (vb - va).dot(&u);
    let stretch = length - p.rest_length;
    let spring = p.stiffness * stretch + p.damping * rate;
    let tension = if stretch > 0.0 { spring.max(0.0) } else { 0.0 };
    let active = segment_active(length, rate, p.rest_length, dt);
    let pull = if active { u * spring } else { Vector3::zeros() };
    let mut step = SegmentStep {
        on_a: pull,
        on_b: -pull,
        active,
        tension,
        length,
        direction: u,
    };
    if !drag.is_none() {
        let force = crate::forces::line::crossflow_drag(
            &crate::forces::line::crossflow(&u, va, vb, wind),
            length,
            rho,
            drag,
        );
        step.on_a += force * 0.5;
        step.on_b += force * 0.5;
    }
    step
}

/// A segment's unit vector and length when it is active.
fn active(
    a: (Vector3, Vector3),
    b: (Vector3, Vector3),
    rest: f64,
    dt: f64,
) -> Option<(Vector3, f64)> {
    let d = b.0 - a.0;
    let len = d.norm();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    let u = d / len;
    segment_active(len, (b.1 - a.1).dot(&u), rest, dt).then_some((u, len))
}

impl ChainSolver {
    /// Storage for a chain of `points` points.
    pub fn new(points: usize) -> Self {
        ChainSolver {
            matrix: BlockTridiagonal::new(points),
            anchor_stiffness: Mat3::zeros(),
            stiffness: vec![Mat3::zeros(); points.saturating_sub(1)],
            coupling_stiffness: vec![Mat3::zeros(); points],
            taut: vec![false; points + 1],
            built_on: vec![(Vector3::zeros(), 0.0); points + 1],
            max_turn: 0.0,
            max_turn_cos: 1.0,
            rhs: vec![Vector3::zeros(); points],
            any_held: false,
            factorised: false,
        }
    }

    /// Forces a factorisation at the next step.
    pub fn invalidate(&mut self) {
        self.factorised = false;
    }

    /// Whether the matrix is factorised (and not invalidated since).
    pub fn is_factorised(&self) -> bool {
        self.factorised
    }

    /// Whether segment `k` (0 from the anchor, the last one to the line's
    /// end) was active (see [`segment_active`]) when the matrix was last
    /// factorised.
    pub fn was_active(&self, k: usize) -> bool {
        self.taut.get(k).copied().unwrap_or(false)
    }

    /// Whether the matrix still holds for segment `k`, now `length` long
    /// along `u` and `active` (see [`segment_active`]): the same activity,
    /// turned by less than the matrix allows and stretched by at most 20%
    /// more than when it was built (its tension's transverse stiffness, left
    /// out beyond that, is explicit).
    pub fn still_holds(&self, k: usize, active: bool, u: &Vector3, length: f64, rest: f64) -> bool {
        if active != self.was_active(k) {
            return false;
        }
        if !active {
            return true;
        }
        let (built_u, built_stretch) = self.built_on[k];
        let turned = u.dot(&built_u) < self.max_turn_cos;
        let stretched = length - rest > 1.2 * built_stretch.max(0.0) + 1e-6 * rest;
        !(turned || stretched)
    }

    /// Assembles and factorises `M + dt D + dt^2 K` for the points `nodes`
    /// (indices into `arrays`, from the anchor's side) of `line`. An error
    /// for a non-finite or degenerate state (the solver is then not
    /// factorised).
    pub fn factorise(
        &mut self,
        nodes: &[usize],
        arrays: &ChainArrays<'_>,
        line: &ChainLine<'_>,
        dt: f64,
    ) -> Result<(), NotPositiveDefinite> {
        let m = nodes.len();
        debug_assert_eq!(self.matrix.rows(), m);
        debug_assert_eq!(line.winds.len(), m + 1);
        self.factorised = false;
        let a = &mut self.matrix;
        a.clear();
        for (k, &i) in nodes.iter().enumerate() {
            let w = arrays.inv_mass[i];
            let mass = if w > 0.0 { 1.0 / w } else { 1.0 };
            let c = arrays.coupling[i];
            self.coupling_stiffness[k] = c.stiffness;
            let block =
                Mat3::from_diagonal_element(mass) + c.damping * dt + c.stiffness * (dt * dt);
            a.add(k, k, &block);
        }
        let params = &line.segment;
        let point = |k: usize| -> (Vector3, Vector3) {
            match k {
                0 => line.anchor,
                k if k > m => line.end,
                k => (arrays.position[nodes[k - 1]], arrays.velocity[nodes[k - 1]]),
            }
        };
        // Segment k joins point k - 1 (the anchor for k = 0) to point k (the
        // end for k = m): chain points k - 1 and k.
        for k in 0..=m {
            let ((xa, va), (xb, vb)) = (point(k), point(k + 1));
            let spring = active((xa, va), (xb, vb), params.rest_length, dt);
            self.taut[k] = spring.is_some();
            self.built_on[k] = spring.map_or((Vector3::zeros(), 0.0), |(u, len)| {
                (u, len - params.rest_length)
            });
            let mut spring_block = Mat3::zeros();
            let mut stiff = Mat3::zeros();
            if let Some((u, len)) = spring
                && k < m
            {
                stiff = axial_stiffness(&u, len, params.rest_length, params.stiffness);
                spring_block = u * u.transpose() * (dt * params.damping) + stiff * (dt * dt);
            }
            let drag = segment_drag_damping(
                &xa,
                &xb,
                &va,
                &vb,
                &line.winds[k],
                line.air_density,
                &line.drag,
            ) * (0.25 * dt);
            match k {
                0 => {
                    self.anchor_stiffness = stiff;
                    if m > 0 {
                        a.add(0, 0, &(spring_block + drag));
                    }
                }
                k if k == m => a.add(m - 1, m - 1, &drag),
                k => {
                    self.stiffness[k - 1] = stiff;
                    let on_both = spring_block + drag;
                    a.add(k - 1, k - 1, &on_both);
                    a.add(k, k, &on_both);
                    a.add(k, k - 1, &(drag - spring_block));
                }
            }
        }
        // A segment that turned by `theta` since leaves `c theta^2` of its
        // axial stiffness out of the matrix across it: explicit, fine while
        // `c theta^2 dt^2 / m` stays well below one for the lightest point.
        let lightest = nodes
            .iter()
            .map(|&i| arrays.inv_mass[i])
            .filter(|&w| w > 0.0)
            .map(|w| 1.0 / w)
            .fold(f64::INFINITY, f64::min);
        self.max_turn = (0.5 * (lightest / (params.stiffness * dt * dt)).sqrt()).clamp(1e-3, 0.1);
        self.max_turn_cos = self.max_turn.cos();
        self.any_held = false;
        for (k, &i) in nodes.iter().enumerate() {
            if arrays.inv_mass[i] == 0.0 {
                a.pin(k);
                self.any_held = true;
            }
        }
        a.factor()?;
        self.factorised = true;
        Ok(())
    }

    /// The step's velocity change of the points (into [`Self::dv`], in
    /// chain order) for their total forces `force` (indexed like the
    /// arrays), with the current factorisation; `anchor_velocity` is the
    /// anchor's now.
    pub fn velocity_change(
        &mut self,
        nodes: &[usize],
        arrays: &ChainArrays<'_>,
        force: &[Vector3],
        anchor_velocity: &Vector3,
        dt: f64,
    ) {
        let mut b = std::mem::take(&mut self.rhs);
        let dt2 = dt * dt;
        let v = |k: usize| arrays.velocity[nodes[k]];
        for (k, &i) in nodes.iter().enumerate() {
            b[k] = force[i] * dt - self.coupling_stiffness[k] * v(k) * dt2;
        }
        if let Some(first) = b.first_mut() {
            *first -= self.anchor_stiffness * (v(0) - anchor_velocity) * dt2;
        }
        for (k, stiff) in self.stiffness.iter().enumerate() {
            let kv = stiff * (v(k) - v(k + 1)) * dt2;
            b[k] -= kv;
            b[k + 1] += kv;
        }
        self.solve(nodes, arrays.inv_mass, &mut b);
        self.rhs = b;
    }

    /// Solves `A x = b` in place (`b` in chain order) with the current
    /// factorisation; held points get zero.
    pub fn solve(&self, nodes: &[usize], inv_mass: &[f64], b: &mut [Vector3]) {
        if self.any_held {
            for (k, &i) in nodes.iter().enumerate() {
                if inv_mass[i] == 0.0 {
                    b[k] = Vector3::zeros();
                }
            }
        }
        self.matrix.solve(b);
    }

    /// The last [`Self::velocity_change`], in chain order.
    pub fn dv(&self) -> &[Vector3] {
        &self.rhs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::line::segment_drag;
    use crate::forces::spring::cable_force;

    const DRAG: LineDrag = LineDrag {
        diameter: 0.004,
        drag_coefficient: 1.2,
    };

    /// Three points between an anchor at the origin and an end 3.3 m away
    /// that leaves the last segment slack, the others stretched, in a wind
    /// across the line.
    struct Case {
        x: Vec<Vector3>,
        v: Vec<Vector3>,
        end: Vector3,
        params: SpringParams,
        wind: Vector3,
    }

    fn case() -> Case {
        Case {
            x: vec![
                Vector3::new(1.05, 0.1, 0.0),
                Vector3::new(2.1, 0.15, 0.05),
                Vector3::new(3.15, 0.1, 0.1),
            ],
            v: vec![
                Vector3::new(0.1, -0.2, 0.3),
                Vector3::new(0.0, 0.4, -0.1),
                Vector3::new(-0.2, 0.1, 0.2),
            ],
            end: Vector3::new(3.3, 0.1, 0.1),
            params: SpringParams {
                rest_length: 1.0,
                stiffness: 3000.0,
                damping: 2.0,
            },
            wind: Vector3::new(0.0, 0.0, 8.0),
        }
    }

    /// The forces on the three points by the force laws the engine uses:
    /// the tension-only springs and each segment's drag, half on each end.
    fn forces(c: &Case, x: &[Vector3], v: &[Vector3]) -> Vec<Vector3> {
        let mut f = vec![Vector3::zeros(); 3];
        let zero = Vector3::zeros();
        let points: Vec<(Vector3, Vector3, Option<usize>)> = std::iter::once((zero, zero, None))
            .chain((0..3).map(|k| (x[k], v[k], Some(k))))
            .chain(std::iter::once((c.end, zero, None)))
            .collect();
        for s in points.windows(2) {
            let ((xa, va, a), (xb, vb, b)) = (s[0], s[1]);
            let spring = cable_force(&xa, &xb, &va, &vb, &c.params);
            let drag = segment_drag(&xa, &xb, &va, &vb, &c.wind, 1.2, &DRAG);
            if let Some(a) = a {
                f[a] += spring.on_a + drag * 0.5;
            }
            if let Some(b) = b {
                f[b] += -spring.on_a + drag * 0.5;
            }
        }
        f
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // dense matrix arithmetic reads clearer by index
    fn the_step_solves_the_linearised_backward_euler_equations() {
        // (M + dt D + dt^2 K) dv = dt (f - dt K v), with K and D by central
        // differences of the force laws (K of the springs at rest, as the
        // step leaves out the position dependence of damping and drag).
        let c = case();
        let (masses, dt) = ([0.003, 0.002, 0.004], 0.016);
        let inv_mass: Vec<f64> = masses.iter().map(|m| 1.0 / m).collect();
        let coupling = vec![NodeCoupling::default(); 3];
        let arrays = ChainArrays {
            position: &c.x,
            velocity: &c.v,
            inv_mass: &inv_mass,
            coupling: &coupling,
        };
        let zero = Vector3::zeros();
        let mids = [zero, c.x[0], c.x[1], c.x[2], c.end];
        let winds: Vec<Vector3> = mids.windows(2).map(|_| c.wind).collect();
        let line = ChainLine {
            anchor: (zero, zero),
            end: (c.end, zero),
            segment: c.params,
            drag: DRAG,
            air_density: 1.2,
            winds: &winds,
        };
        let nodes = [0, 1, 2];
        let mut solver = ChainSolver::new(3);
        solver.factorise(&nodes, &arrays, &line, dt).unwrap();
        assert!(solver.was_active(0) && solver.was_active(2) && !solver.was_active(3));
        let f0 = forces(&c, &c.x, &c.v);
        solver.velocity_change(&nodes, &arrays, &f0, &zero, dt);
        let dv: Vec<f64> = solver.dv().iter().flat_map(|d| [d.x, d.y, d.z]).collect();
        let h = 1e-7;
        let rest = vec![Vector3::zeros(); 3];
        let jacobian = |by_velocity: bool| -> Vec<Vec<f64>> {
            let mut j = vec![vec![0.0; 9]; 9];
            for col in 0..9 {
                let (p, axis) = (col / 3, col % 3);
                let shifted = |sign: f64| {
                    let (mut x, mut v) = (
                        c.x.clone(),
                        if by_velocity {
                            c.v.clone()
                        } else {
                            rest.clone()
                        },
                    );
                    let target = if by_velocity { &mut v } else { &mut x };
                    target[p][axis] += sign * h;
                    let mut f = forces(&c, &x, &v);
                    if !by_velocity {
                        // Springs only: take the drag out at rest velocities.
                        let f_drag = forces(
                            &Case {
                                params: SpringParams {
                                    stiffness: 0.0,
                                    damping: 0.0,
                                    ..c.params
                                },
                                x: x.clone(),
                                v: v.clone(),
                                ..case()
                            },
                            &x,
                            &v,
                        );
                        for (f, d) in f.iter_mut().zip(f_drag) {
                            *f -= d;
                        }
                    }
                    f
                };
                let (fp, fm) = (shifted(1.0), shifted(-1.0));
                for row in 0..9 {
                    j[row][col] = -(fp[row / 3][row % 3] - fm[row / 3][row % 3]) / (2.0 * h);
                }
            }
            j
        };
        let (kx, dx) = (jacobian(false), jacobian(true));
        let vflat: Vec<f64> = c.v.iter().flat_map(|v| [v.x, v.y, v.z]).collect();
        for row in 0..9 {
            let lhs: f64 = masses[row / 3] * dv[row]
                + (0..9)
                    .map(|col| (dt * dx[row][col] + dt * dt * kx[row][col]) * dv[col])
                    .sum::<f64>();
            let kv: f64 = (0..9).map(|col| kx[row][col] * vflat[col]).sum();
            let rhs = dt * (f0[row / 3][row % 3] - dt * kv);
            assert!(
                (lhs - rhs).abs() < 1e-6 * rhs.abs().max(1e-3),
                "row {row}: {lhs} vs {rhs}"
            );
        }
    }

    #[test]
    fn a_segments_step_is_its_spring_and_its_drag() {
        // Against segment_force and segment_drag, taut, slack, and slack but
        // pulled taut within the step.
        let p = SpringParams {
            rest_length: 1.0,
            stiffness: 3000.0,
            damping: 2.0,
        };
        let wind = Vector3::new(6.0, 0.5, -1.0);
        let (xa, va) = (Vector3::new(0.1, 0.2, 0.0), Vector3::new(0.3, -0.1, 0.2));
        for (stretch, vb) in [
            (1.02, Vector3::new(-0.2, 0.4, 0.1)),
            (0.95, Vector3::new(0.0, 0.1, 0.0)),
            (0.999, Vector3::new(0.9, 0.8, 0.0)),
        ] {
            let xb = xa + Vector3::new(0.6, 0.8, 0.0) * stretch;
            let dt = 0.016;
            let s = segment_step((&xa, &va), (&xb, &vb), &p, &DRAG, &wind, 1.2, dt);
            let (spring, active, cable) = segment_force(&xa, &xb, &va, &vb, &p, dt);
            let drag = segment_drag(&xa, &xb, &va, &vb, &wind, 1.2, &DRAG);
            assert!((s.on_a - (spring + drag * 0.5)).norm() < 1e-9, "{stretch}");
            assert!((s.on_b - (-spring + drag * 0.5)).norm() < 1e-9, "{stretch}");
            assert_eq!(s.active, active);
            assert!((s.tension - cable.tension).abs() < 1e-9);
            assert!((s.length - cable.length).abs() < 1e-15);
        }
    }

    #[test]
    fn a_held_point_stays_and_a_slack_chain_falls_freely() {
        // Every segment slack and no wind: each point's step is m dv = dt f.
        let mut c = case();
        c.params.rest_length = 2.0;
        c.v = vec![Vector3::zeros(); 3];
        let (mass, dt) = (0.003, 0.01);
        let mut inv_mass = vec![1.0 / mass; 3];
        inv_mass[1] = 0.0;
        let coupling = vec![NodeCoupling::default(); 3];
        let arrays = ChainArrays {
            position: &c.x,
            velocity: &c.v,
            inv_mass: &inv_mass,
            coupling: &coupling,
        };
        let zero = Vector3::zeros();
        let winds = vec![zero; 4];
        let line = ChainLine {
            anchor: (zero, zero),
            end: (c.end, zero),
            segment: c.params,
            drag: DRAG,
            air_density: 1.2,
            winds: &winds,
        };
        let nodes = [0, 1, 2];
        let mut solver = ChainSolver::new(3);
        solver.factorise(&nodes, &arrays, &line, dt).unwrap();
        let gravity = Vector3::new(0.0, -9.81 * mass, 0.0);
        solver.velocity_change(&nodes, &arrays, &[gravity; 3], &zero, dt);
        let dv = solver.dv();
        assert_eq!(dv[1], Vector3::zeros());
        for k in [0, 2] {
            // The drag of the still line in still air is zero.
            assert!(
                (dv[k] - Vector3::new(0.0, -9.81 * dt, 0.0)).norm() < 1e-12,
                "{}",
                dv[k]
            );
        }
    }
}
