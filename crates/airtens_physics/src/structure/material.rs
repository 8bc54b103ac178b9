//! Rods as a builder buys them: a tube of a material (Young's modulus,
//! density, strength) with an outer diameter and a wall, instead of the
//! report's raw `C`, `K` and `M`.
//!
//! A rod of length `L` and `N` nodes is a chain of `N - 1` segments of
//! length `l = L / (N - 1)`. Its axial stiffness is that of the tube,
//! `C = E A / L` (each segment `c = C (N - 1) = E A / l`). Its bending: a
//! torsion spring `k` at each interior node resists the angle `theta`
//! between the two segments there with a moment `k theta`; over one segment
//! that angle is the curvature times the segment length, `theta = kappa l`,
//! so the chain carries `M = k l kappa`, a beam of `EI = k l`. With the
//! default [`TorsionScaling::Uniform`] (`k = K (N - 1)`) that is
//! `EI = K L` at every N, so `K = E I / L`. (The report's rule,
//! `k = K (N - 2)`, would need a `K` that depends on N, so a tube rod uses
//! the uniform one.) The mass is the tube's, `M = rho A L`.
//!
//! Checked against beam theory in `tests/beam.rs`: a rod simply supported
//! at its ends under a small central load deflects `P L^3 / (48 E I)`, and a
//! rod bowed by a string between its ends buckles at the Euler load
//! `pi^2 E I / L^2`.

use crate::forces::bending::TorsionScaling;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// What a rod is made of. The presets are typical values for kite spars
/// (makers' data sheets vary by a factor of about 1.5; give your own with
/// [`Material::Custom`] for a real design).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Material {
    /// Pultruded carbon fibre tube: E = 120 GPa, 1550 kg/m^3, 1.2 GPa.
    CarbonFibre,
    /// Pultruded glass fibre tube: E = 40 GPa, 1900 kg/m^3, 0.7 GPa.
    GlassFibre,
    /// Bamboo cane: E = 18 GPa, 700 kg/m^3, 0.1 GPa.
    Bamboo,
    /// A material of your own.
    Custom {
        /// Young's modulus, Pa.
        youngs_modulus: f64,
        /// Density, kg/m^3.
        density: f64,
        /// Stress at which it fails (the smaller of tension and
        /// compression), Pa.
        strength: f64,
    },
}

impl Material {
    /// Young's modulus, Pa.
    pub fn youngs_modulus(&self) -> f64 {
        match self {
            Material::CarbonFibre => 120e9,
            Material::GlassFibre => 40e9,
            Material::Bamboo => 18e9,
            Material::Custom { youngs_modulus, .. } => *youngs_modulus,
        }
    }

    /// Density, kg/m^3.
    pub fn density(&self) -> f64 {
        match self {
            Material::CarbonFibre => 1550.0,
            Material::GlassFibre => 1900.0,
            Material::Bamboo => 700.0,
            Material::Custom { density, .. } => *density,
        }
    }

    /// Failure stress, Pa.
    pub fn strength(&self) -> f64 {
        match self {
            Material::CarbonFibre => 1.2e9,
            Material::GlassFibre => 0.7e9,
            Material::Bamboo => 0.1e9,
            Material::Custom { strength, .. } => *strength,
        }
    }
}

/// A round tube: its material, outer diameter and wall thickness.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tube {
    /// What it is made of.
    pub material: Material,
    /// Outer diameter, m.
    pub outer_diameter: f64,
    /// Wall thickness, m (less than half the diameter).
    pub wall: f64,
}

/// The report's rod parameters derived from a tube.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodParameters {
    /// Total mass `M`, kg.
    pub mass: f64,
    /// Axial stiffness `C = E A / L`, N/m.
    pub stiffness: f64,
    /// Bending stiffness `K = E I / L`, N m / rad (with uniform torsion
    /// scaling).
    pub bending: f64,
}

impl Tube {
    /// Checks the numbers; the error names the field.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let positive = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err((field, format!("must be positive and finite, got {v}")))
            }
        };
        if let Material::Custom {
            youngs_modulus,
            density,
            strength,
        } = self.material
        {
            positive("youngs_modulus", youngs_modulus)?;
            positive("density", density)?;
            positive("strength", strength)?;
        }
        positive("outer_diameter", self.outer_diameter)?;
        positive("wall", self.wall)?;
        if self.outer_diameter <= 2.0 * self.wall {
            return Err((
                "wall",
                format!(
                    "a tube of {} m across needs a wall thinner than half of it, got {} m",
                    self.outer_diameter, self.wall
                ),
            ));
        }
        Ok(())
    }

    /// Inner diameter, m.
    pub fn inner_diameter(&self) -> f64 {
        self.outer_diameter - 2.0 * self.wall
    }

    /// Cross-section area `A = pi/4 (D^2 - d^2)`, m^2.
    pub fn area(&self) -> f64 {
        let (outer, inner) = (self.outer_diameter, self.inner_diameter());
        PI / 4.0 * (outer * outer - inner * inner)
    }

    /// Second moment of area `I = pi/64 (D^4 - d^4)`, m^4. (Products, not
    /// `powi`, which rounds differently with and without optimisation.)
    pub fn second_moment(&self) -> f64 {
        let fourth = |x: f64| (x * x) * (x * x);
        PI / 64.0 * (fourth(self.outer_diameter) - fourth(self.inner_diameter()))
    }

    /// Bending stiffness `E I`, N m^2.
    pub fn flexural_rigidity(&self) -> f64 {
        self.material.youngs_modulus() * self.second_moment()
    }

    /// Axial rigidity `E A`, N.
    pub fn axial_rigidity(&self) -> f64 {
        self.material.youngs_modulus() * self.area()
    }

    /// Mass per metre `rho A`, kg/m.
    pub fn linear_density(&self) -> f64 {
        self.material.density() * self.area()
    }

    /// The rod parameters of `length` m of this tube (with
    /// [`TorsionScaling::Uniform`]).
    pub fn rod_parameters(&self, length: f64) -> RodParameters {
        RodParameters {
            mass: self.linear_density() * length,
            stiffness: self.axial_rigidity() / length,
            bending: self.flexural_rigidity() / length,
        }
    }

    /// The Euler load of `length` m pinned at both ends, `pi^2 E I / L^2`, N.
    pub fn euler_load(&self, length: f64) -> f64 {
        PI * PI * self.flexural_rigidity() / (length * length)
    }

    /// The bending moment at which the outer fibre reaches the strength,
    /// `sigma I / (D / 2)`, N m.
    pub fn strength_moment(&self) -> f64 {
        self.material.strength() * self.second_moment() / (0.5 * self.outer_diameter)
    }

    /// The axial force at which the section reaches the strength, `sigma A`, N.
    pub fn strength_force(&self) -> f64 {
        self.material.strength() * self.area()
    }
}

/// The torsion scaling a tube rod uses (see the module docs).
pub const TUBE_TORSION_SCALING: TorsionScaling = TorsionScaling::Uniform;

#[cfg(test)]
mod tests {
    use super::*;

    fn carbon(d: f64, wall: f64) -> Tube {
        Tube {
            material: Material::CarbonFibre,
            outer_diameter: d,
            wall,
        }
    }

    #[test]
    fn section_by_hand() {
        // 10 mm tube with a 1 mm wall: d = 8 mm.
        let t = carbon(0.010, 0.001);
        let area = PI / 4.0 * (1e-4 - 0.64e-4);
        assert!((t.area() - area).abs() < 1e-15);
        let i = PI / 64.0 * (1e-8 - 0.4096e-8);
        assert!((t.second_moment() - i).abs() < 1e-20);
        // 1.2 m of it: mass rho A L, C = E A / L, K = E I / L.
        let p = t.rod_parameters(1.2);
        assert!((p.mass - 1550.0 * area * 1.2).abs() < 1e-12);
        assert!((p.stiffness - 120e9 * area / 1.2).abs() < 1e-6);
        assert!((p.bending - 120e9 * i / 1.2).abs() < 1e-9);
        // Euler load pi^2 EI / L^2 and the moment that breaks it.
        assert!((t.euler_load(1.2) - PI * PI * 120e9 * i / 1.44).abs() < 1e-9);
        assert!((t.strength_moment() - 1.2e9 * i / 0.005).abs() < 1e-9);
    }

    #[test]
    fn a_solid_or_inside_out_tube_and_bad_numbers_are_named() {
        assert_eq!(carbon(0.01, 0.005).check().unwrap_err().0, "wall");
        assert_eq!(carbon(0.01, 0.006).check().unwrap_err().0, "wall");
        assert_eq!(
            carbon(-0.01, 0.001).check().unwrap_err().0,
            "outer_diameter"
        );
        assert_eq!(carbon(0.01, f64::NAN).check().unwrap_err().0, "wall");
        let custom = Tube {
            material: Material::Custom {
                youngs_modulus: 0.0,
                density: 1000.0,
                strength: 1e8,
            },
            outer_diameter: 0.01,
            wall: 0.001,
        };
        assert_eq!(custom.check().unwrap_err().0, "youngs_modulus");
        assert!(carbon(0.01, 0.001).check().is_ok());
    }
}
