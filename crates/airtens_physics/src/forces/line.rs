//! A line's aerodynamic drag: a tether segment is a thin cylinder, and only
//! the wind across it pushes it (the cross-flow principle). The drag on a
//! straight segment from `a` to `b` moving with the mean of its ends'
//! velocities, in a wind `w`, is
//!
//! `F = 1/2 rho C_d d L |v_n| v_n`, with `v_n = v - (v . t) t`,
//!
//! where `v = w - (v_a + v_b)/2` is the air's velocity relative to the
//! segment, `t` its unit direction, `L` its length and `d` its diameter.
//! The skin friction along the line (about a hundredth of the cross-flow
//! drag at the same speed) is left out.

use crate::Vector3;

/// A line's drag: diameter and cross-flow drag coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineDrag {
    /// Diameter, m (zero: no drag).
    pub diameter: f64,
    /// Drag coefficient of the cylinder across the flow (about 1.0 to 1.2
    /// for a braided line at a kite's Reynolds numbers).
    pub drag_coefficient: f64,
}

impl LineDrag {
    /// No drag (a line of zero diameter).
    pub const NONE: LineDrag = LineDrag {
        diameter: 0.0,
        drag_coefficient: 1.2,
    };

    /// Whether it pushes at all.
    pub fn is_none(&self) -> bool {
        self.diameter <= 0.0 || self.drag_coefficient <= 0.0
    }
}

impl Default for LineDrag {
    fn default() -> Self {
        LineDrag::NONE
    }
}

/// The cross-flow drag on the straight segment `xa`-`xb` (whose ends move at
/// `va` and `vb`) in the wind `wind` and air density `rho`, N: the whole
/// segment's force, to be shared between its ends.
pub fn segment_drag(
    xa: &Vector3,
    xb: &Vector3,
    va: &Vector3,
    vb: &Vector3,
    wind: &Vector3,
    rho: f64,
    drag: &LineDrag,
) -> Vector3 {
    if drag.is_none() {
        return Vector3::zeros();
    }
    let d = xb - xa;
    let length = d.norm();
    if length <= 0.0 || !length.is_finite() {
        return Vector3::zeros();
    }
    crossflow_drag(&crossflow(&(d / length), va, vb, wind), length, rho, drag)
}

/// The air's velocity across a segment along the unit vector `t` whose ends
/// move at `va` and `vb` (relative to the mean of theirs), m/s.
pub fn crossflow(t: &Vector3, va: &Vector3, vb: &Vector3, wind: &Vector3) -> Vector3 {
    let relative = wind - (va + vb) * 0.5;
    relative - t * relative.dot(t)
}

/// The cross-flow drag on a segment `length` long in the air's velocity
/// `across` it ([`crossflow`]), N: `1/2 rho C_d d L |v_n| v_n`.
pub fn crossflow_drag(across: &Vector3, length: f64, rho: f64, drag: &LineDrag) -> Vector3 {
    across * (0.5 * rho * drag.drag_coefficient * drag.diameter * length * across.norm())
}

/// The drag's damping, `-dF/dv` for the velocity `v` of the segment (the
/// mean of its ends'), N s/m: with `a = v_n` the air's velocity across the
/// segment and `P = I - t t^T`, `F = k |a| a` with `k = 1/2 rho C_d d L`, so
/// `-dF/dv = k (|a| P + a a^T / |a|)`, symmetric and positive
/// semi-definite (nothing along the line; twice as much along the crossflow
/// as across it). Each end carries half of `F` and moves the mean by half
/// its own velocity: its own share of the damping is a quarter of this, and
/// so is its coupling with the other end.
pub fn segment_drag_damping(
    xa: &Vector3,
    xb: &Vector3,
    va: &Vector3,
    vb: &Vector3,
    wind: &Vector3,
    rho: f64,
    drag: &LineDrag,
) -> nalgebra::Matrix3<f64> {
    let zero = nalgebra::Matrix3::zeros();
    if drag.is_none() {
        return zero;
    }
    let d = xb - xa;
    let length = d.norm();
    if length <= 0.0 || !length.is_finite() {
        return zero;
    }
    let t = d / length;
    let across = crossflow(&t, va, vb, wind);
    let speed = across.norm();
    if speed <= 0.0 || !speed.is_finite() {
        return zero;
    }
    let k = 0.5 * rho * drag.drag_coefficient * drag.diameter * length;
    let p = nalgebra::Matrix3::identity() - t * t.transpose();
    (p * speed + across * across.transpose() / speed) * k
}

#[cfg(test)]
mod tests {
    use super::*;

    const DYNEEMA: LineDrag = LineDrag {
        diameter: 0.002,
        drag_coefficient: 1.2,
    };

    #[test]
    fn a_line_across_the_wind_feels_the_cylinder_drag() {
        // 1/2 * 1.225 * 1.2 * 0.002 m * 3 m * (10 m/s)^2 = 0.441 N.
        let f = segment_drag(
            &Vector3::zeros(),
            &Vector3::new(0.0, 3.0, 0.0),
            &Vector3::zeros(),
            &Vector3::zeros(),
            &Vector3::new(10.0, 0.0, 0.0),
            1.225,
            &DYNEEMA,
        );
        assert!((f - Vector3::new(0.441, 0.0, 0.0)).norm() < 1e-12, "{f}");
    }

    #[test]
    fn only_the_wind_across_the_line_pushes() {
        let (a, b) = (Vector3::zeros(), Vector3::new(1.0, 1.0, 0.0));
        let still = Vector3::zeros();
        let along = segment_drag(
            &a,
            &b,
            &still,
            &still,
            &Vector3::new(5.0, 5.0, 0.0),
            1.2,
            &DYNEEMA,
        );
        assert!(along.norm() < 1e-15);
        // At 45 degrees the cross-flow speed is v sin 45: the force is half
        // the perpendicular one and points across the line.
        let wind = Vector3::new(8.0, 0.0, 0.0);
        let f = segment_drag(&a, &b, &still, &still, &wind, 1.2, &DYNEEMA);
        let length = 2f64.sqrt();
        let full = 0.5 * 1.2 * 1.2 * 0.002 * length * 64.0;
        assert!((f.norm() - full / 2.0).abs() < 1e-12);
        assert!(f.dot(&(b - a)).abs() < 1e-15);
    }

    #[test]
    fn the_drag_damping_is_the_derivative_of_the_drag() {
        // Against central differences of the drag in the segment's velocity
        // (both ends moved together), at an oblique wind.
        let (a, b) = (Vector3::new(0.2, -0.1, 0.0), Vector3::new(1.0, 2.0, 0.5));
        let (va, vb) = (Vector3::new(0.3, 0.1, -0.2), Vector3::new(-0.1, 0.4, 0.0));
        let wind = Vector3::new(7.0, 1.0, -2.0);
        let damping = segment_drag_damping(&a, &b, &va, &vb, &wind, 1.2, &DYNEEMA);
        let h = 1e-6;
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let plus = segment_drag(&a, &b, &(va + e), &(vb + e), &wind, 1.2, &DYNEEMA);
            let minus = segment_drag(&a, &b, &(va - e), &(vb - e), &wind, 1.2, &DYNEEMA);
            let column = -(plus - minus) / (2.0 * h);
            assert!(
                (column - damping.column(k)).norm() < 1e-7,
                "{column} vs {}",
                damping.column(k)
            );
        }
        // Symmetric, nothing along the line, positive across it.
        assert!((damping - damping.transpose()).norm() < 1e-15);
        let t = (b - a).normalize();
        assert!((damping * t).norm() < 1e-12);
        assert!(damping.symmetric_eigenvalues().iter().all(|&l| l > -1e-12));
        let none = segment_drag_damping(&a, &b, &va, &vb, &wind, 1.2, &LineDrag::NONE);
        assert_eq!(none, nalgebra::Matrix3::zeros());
    }

    #[test]
    fn a_line_moving_with_the_wind_feels_none_and_zero_diameter_is_none() {
        let (a, b) = (Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0));
        let v = Vector3::new(4.0, 1.0, 0.0);
        assert!(segment_drag(&a, &b, &v, &v, &v, 1.2, &DYNEEMA).norm() < 1e-15);
        // The ends' mean velocity is what counts.
        let f = segment_drag(&a, &b, &(v * 2.0), &Vector3::zeros(), &v, 1.2, &DYNEEMA);
        assert!(f.norm() < 1e-15);
        let none = segment_drag(
            &a,
            &b,
            &Vector3::zeros(),
            &Vector3::zeros(),
            &v,
            1.2,
            &LineDrag::NONE,
        );
        assert_eq!(none, Vector3::zeros());
    }
}
