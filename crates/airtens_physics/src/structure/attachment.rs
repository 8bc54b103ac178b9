//! Points that sit between two particles.
//!
//! A cable end, a foil corner or a tether may attach to a particle or to a
//! point along a rod between two of its nodes. Such a point is
//! `(1 - w) x_i + w x_j`; its velocity is interpolated the same way, a force on
//! it is shared `(1 - w)` to `i` and `w` to `j`, and so is its mass. A point on
//! a single particle has `i == j` and `w == 0`.

use crate::Vector3;

/// A point interpolated between particles `i` and `j` with weight `w` on `j`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttachPoint {
    /// First particle index.
    pub i: usize,
    /// Second particle index (equal to `i` for a point on one particle).
    pub j: usize,
    /// Weight of `j`, in `[0, 1]`.
    pub w: f64,
}

impl AttachPoint {
    /// A point exactly on particle `i`.
    pub fn on(i: usize) -> Self {
        AttachPoint { i, j: i, w: 0.0 }
    }

    /// Interpolates a per-particle quantity (position, velocity).
    #[inline]
    pub fn sample(&self, values: &[Vector3]) -> Vector3 {
        if self.w == 0.0 {
            values[self.i]
        } else {
            values[self.i] * (1.0 - self.w) + values[self.j] * self.w
        }
    }

    /// Interpolates a per-particle scalar (mass).
    #[inline]
    pub fn sample_scalar(&self, values: &[f64]) -> f64 {
        values[self.i] * (1.0 - self.w) + values[self.j] * self.w
    }

    /// Adds `force` at this point, shared between the two particles.
    #[inline]
    pub fn apply(&self, forces: &mut [Vector3], force: Vector3) {
        if self.w == 0.0 {
            forces[self.i] += force;
        } else {
            forces[self.i] += force * (1.0 - self.w);
            forces[self.j] += force * self.w;
        }
    }

    /// The same point after its particles' arrays were re-indexed by
    /// `delta` (both indices move together).
    pub fn shifted(self, delta: isize) -> Self {
        let shift = |k: usize| {
            k.checked_add_signed(delta)
                .expect("a shifted particle index stays in range")
        };
        AttachPoint {
            i: shift(self.i),
            j: shift(self.j),
            w: self.w,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_shares_by_the_same_weights() {
        let x = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(4.0, 0.0, 0.0)];
        let p = AttachPoint {
            i: 0,
            j: 1,
            w: 0.25,
        };
        assert_eq!(p.sample(&x), Vector3::new(1.0, 0.0, 0.0));
        assert_eq!(p.sample_scalar(&[2.0, 6.0]), 3.0);
        let mut f = [Vector3::zeros(); 2];
        p.apply(&mut f, Vector3::new(0.0, 8.0, 0.0));
        assert_eq!(f[0], Vector3::new(0.0, 6.0, 0.0));
        assert_eq!(f[1], Vector3::new(0.0, 2.0, 0.0));
        // The shared force has the same total and the same moment about the origin.
        let moment: Vector3 = (0..2).map(|k| x[k].cross(&f[k])).sum();
        assert!((moment - p.sample(&x).cross(&Vector3::new(0.0, 8.0, 0.0))).norm() < 1e-12);
        let single = AttachPoint::on(1);
        assert_eq!(single.sample(&x), x[1]);
    }

    #[test]
    fn shifting_moves_both_indices_and_keeps_the_weight() {
        let p = AttachPoint {
            i: 5,
            j: 6,
            w: 0.25,
        };
        assert_eq!(
            p.shifted(-5),
            AttachPoint {
                i: 0,
                j: 1,
                w: 0.25
            }
        );
        assert_eq!(p.shifted(-5).shifted(5), p);
    }
}
