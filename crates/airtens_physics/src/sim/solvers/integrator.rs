//! The symplectic (semi-implicit) Euler step and its stability limit.
//!
//! `v += F / m dt`, then `x += v dt`. For a mode of angular frequency `omega`
//! and damping rate `gamma` (`x'' = -omega^2 x - gamma x'`) the step is stable
//! when `omega^2 dt^2 + 2 gamma dt < 4` (from its characteristic polynomial
//! `z^2 - (2 - gamma dt - omega^2 dt^2) z + (1 - gamma dt)`). The highest
//! `omega^2` and `gamma` of a structure are bounded per particle by
//! Gershgorin's theorem: a spring of stiffness `c` adds `2 c / m` at each end,
//! a bending triple with `beta = k / l^2` adds `4 beta / m` at its ends and
//! `8 beta / m` at its middle, and damping adds in the same pattern. For a
//! uniform chain this is exact: `(c dt^2 + 2 d dt) / m < 1`.

use crate::Vector3;

/// One symplectic Euler step over all particles. `inv_mass` of zero holds a
/// particle still (frozen or pinned).
pub fn symplectic_euler(
    x: &mut [Vector3],
    v: &mut [Vector3],
    force: &[Vector3],
    inv_mass: &[f64],
    dt: f64,
) {
    for (((x, v), f), &w) in x.iter_mut().zip(v.iter_mut()).zip(force).zip(inv_mass) {
        if w == 0.0 {
            *v = Vector3::zeros();
            continue;
        }
        *v += f * (w * dt);
        *x += *v * dt;
    }
}

/// Per-particle bounds on the highest squared frequency (`stiffness`, 1/s^2)
/// and damping rate (`damping`, 1/s), accumulated element by element.
#[derive(Clone, Debug, Default)]
pub struct StabilityBound {
    stiffness: Vec<f64>,
    damping: Vec<f64>,
}

impl StabilityBound {
    /// Bounds for `particles` particles, all zero.
    pub fn new(particles: usize) -> Self {
        StabilityBound {
            stiffness: vec![0.0; particles],
            damping: vec![0.0; particles],
        }
    }

    /// Adds a stiffness and damping acting on particle `i` with weight `share`
    /// of the element's row sum (2 for a two-ended spring, 1 for a spring to a
    /// fixed point, 4 and 8 for the ends and middle of a bending triple).
    pub fn add(&mut self, i: usize, share: f64, stiffness: f64, damping: f64) {
        self.stiffness[i] += share * stiffness;
        self.damping[i] += share * damping;
    }

    /// Largest `dt` for which `omega^2 dt^2 + 2 gamma dt < 4` at every particle,
    /// where `inv_mass` scales the accumulated sums (zero skips the particle).
    pub fn max_dt(&self, inv_mass: &[f64]) -> f64 {
        let mut best = f64::INFINITY;
        for ((&k, &d), &w) in self.stiffness.iter().zip(&self.damping).zip(inv_mass) {
            best = best.min(max_stable_dt(k * w, d * w));
        }
        best
    }
}

/// Largest `dt` with `omega2 dt^2 + 2 gamma dt < 4`.
pub fn max_stable_dt(omega2: f64, gamma: f64) -> f64 {
    if omega2 <= 0.0 {
        return if gamma > 0.0 {
            2.0 / gamma
        } else {
            f64::INFINITY
        };
    }
    (-gamma + (gamma * gamma + 4.0 * omega2).sqrt()) / omega2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_updates_velocity_before_position() {
        let mut x = [Vector3::zeros()];
        let mut v = [Vector3::new(1.0, 0.0, 0.0)];
        symplectic_euler(&mut x, &mut v, &[Vector3::new(0.0, 2.0, 0.0)], &[0.5], 0.1);
        assert!((v[0] - Vector3::new(1.0, 0.1, 0.0)).norm() < 1e-15);
        assert!((x[0] - Vector3::new(0.1, 0.01, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn frozen_particles_do_not_move() {
        let mut x = [Vector3::new(1.0, 1.0, 1.0)];
        let mut v = [Vector3::new(1.0, 0.0, 0.0)];
        symplectic_euler(&mut x, &mut v, &[Vector3::new(5.0, 0.0, 0.0)], &[0.0], 0.1);
        assert_eq!(x[0], Vector3::new(1.0, 1.0, 1.0));
        assert_eq!(v[0], Vector3::zeros());
    }

    #[test]
    fn stability_limit_of_an_oscillator_is_sharp() {
        // x'' = -omega^2 x: stable for dt < 2 / omega.
        let omega2 = 400.0;
        assert!((max_stable_dt(omega2, 0.0) - 0.1).abs() < 1e-15);
        let run = |dt: f64| {
            let (mut x, mut v) = (1.0f64, 0.0f64);
            for _ in 0..300 {
                v -= omega2 * x * dt;
                x += v * dt;
            }
            x.abs()
        };
        assert!(run(0.099) < 10.0);
        assert!(run(0.101) > 1e6);
        // With damping the limit is lower and still sharp.
        let gamma = 10.0;
        let limit = max_stable_dt(omega2, gamma);
        let run_damped = |dt: f64| {
            let (mut x, mut v) = (1.0f64, 0.0f64);
            for _ in 0..3000 {
                v += (-omega2 * x - gamma * v) * dt;
                x += v * dt;
            }
            x.abs()
        };
        assert!(run_damped(limit * 0.99) < 10.0);
        assert!(run_damped(limit * 1.01) > 1e3);
    }

    #[test]
    fn gershgorin_bound_is_exact_for_one_spring() {
        // Two equal masses m on a spring c: omega^2 = 2 c / m.
        let mut b = StabilityBound::new(2);
        for i in 0..2 {
            b.add(i, 2.0, 100.0, 0.0);
        }
        let dt = b.max_dt(&[1.0, 1.0]);
        assert!((dt - 2.0 / 200f64.sqrt()).abs() < 1e-12);
    }
}
