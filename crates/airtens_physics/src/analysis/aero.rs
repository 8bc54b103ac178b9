//! A kite's aerodynamics where it is now: every sail's angle of attack,
//! coefficients, lift and drag in the wind it feels, and the whole kite's
//! lift, drag and lift-to-drag ratio in the apparent wind at its centre of
//! mass. After [`Simulation::trim`] this is the trim's aerodynamics (the
//! particles at rest, so the apparent wind is the mean wind).

use crate::Vector3;
use crate::forces::foil::{FoilAero, foil_aero_with};
use crate::sim::{KiteId, Point, Simulation};

/// One sail's aerodynamics.
#[derive(Clone, Debug)]
pub struct SailAero {
    /// The foil's label.
    pub label: String,
    /// Its aerodynamics (`None` edge-on to the wind or degenerate).
    pub aero: Option<FoilAero>,
}

/// A kite's aerodynamics at its current state.
#[derive(Clone, Debug)]
pub struct KiteAero {
    /// Sum of the sails' forces, N.
    pub force: Vector3,
    /// The apparent wind at the centre of mass (wind there minus the
    /// centre of mass's velocity), m/s.
    pub apparent_wind: Vector3,
    /// The force across the apparent wind, N.
    pub lift: f64,
    /// The force along the apparent wind, N.
    pub drag: f64,
    /// The sails' areas summed, m^2.
    pub area: f64,
    /// Every sail, in the kite's order.
    pub sails: Vec<SailAero>,
}

impl KiteAero {
    /// Lift over drag (infinite with no drag, NaN with neither).
    pub fn lift_to_drag(&self) -> f64 {
        self.lift / self.drag
    }

    /// The kite's lift coefficient on its sail area in the apparent wind.
    pub fn lift_coefficient(&self, air_density: f64) -> f64 {
        self.lift / self.dynamic_pressure_area(air_density)
    }

    /// The kite's drag coefficient on its sail area in the apparent wind.
    pub fn drag_coefficient(&self, air_density: f64) -> f64 {
        self.drag / self.dynamic_pressure_area(air_density)
    }

    /// `rho |W|^2 / 2` times the sail area, N.
    fn dynamic_pressure_area(&self, air_density: f64) -> f64 {
        0.5 * air_density * self.apparent_wind.norm_squared() * self.area
    }

    /// The sails' angles of attack weighted by their areas, degrees.
    pub fn mean_angle_of_attack(&self) -> f64 {
        let (mut sum, mut area) = (0.0, 0.0);
        for a in self.sails.iter().filter_map(|s| s.aero.as_ref()) {
            sum += a.alpha * a.area;
            area += a.area;
        }
        (sum / area).to_degrees()
    }
}

impl Simulation {
    /// Position and velocity of `point` now (`None` if what it names is gone).
    pub fn point_state(&self, point: Point) -> Option<(Vector3, Vector3)> {
        let state = |p| self.particle(p).map(|p| (p.position, p.velocity));
        match point {
            Point::Particle(p) => state(p),
            Point::OnRod { rod, fraction } => {
                let r = self.rod(rod)?;
                let (i, j, w) = r.spec.point_at(fraction);
                let (xa, va) = state(*r.nodes().get(i)?)?;
                let (xb, vb) = state(*r.nodes().get(j)?)?;
                Some((xa * (1.0 - w) + xb * w, va * (1.0 - w) + vb * w))
            }
        }
    }

    /// `kite`'s sails in the wind at their centroids in the last step (see
    /// [`Simulation::wind_at`]), with the engine's air density and each
    /// foil's own model (`None` if there is no such kite or it has no mass).
    pub fn kite_aero(&self, kite: KiteId) -> Option<KiteAero> {
        self.kite_aero_in(kite, |p| self.wind_at(p))
    }

    /// [`Simulation::kite_aero`] in the mean wind at full strength (shear
    /// and a field of your own kept; no noise, gusts or turbulence): the
    /// wind [`Simulation::trim`] balances the kite in.
    pub fn kite_aero_in_mean_wind(&self, kite: KiteId) -> Option<KiteAero> {
        let mean = self.wind().mean_part();
        let sample = mean.mean_sample();
        self.kite_aero_in(kite, |p| mean.at(&sample, p, self.time()))
    }

    fn kite_aero_in(
        &self,
        kite: KiteId,
        wind_at: impl Fn(&Vector3) -> Vector3,
    ) -> Option<KiteAero> {
        let parts = self.kite(kite)?.parts();
        let rho = self.settings().air_density;
        let mut sails = Vec::with_capacity(parts.foils.len());
        let (mut force, mut area) = (Vector3::zeros(), 0.0);
        for &id in &parts.foils {
            let Some(foil) = self.foil(id) else { continue };
            let mut x = [Vector3::zeros(); 3];
            let mut v = [Vector3::zeros(); 3];
            for (k, corner) in foil.corners().into_iter().enumerate() {
                (x[k], v[k]) = self.point_state(corner)?;
            }
            let wind = wind_at(&((x[0] + x[1] + x[2]) / 3.0));
            let aero = foil_aero_with(&x, &v, &wind, rho, foil.model);
            if let Some(a) = &aero {
                force += a.force;
                area += a.area;
            }
            sails.push(SailAero {
                label: foil.label.clone(),
                aero,
            });
        }
        let (mut mass, mut moment, mut momentum) = (0.0, Vector3::zeros(), Vector3::zeros());
        for p in self.kite_particles(kite) {
            mass += p.mass;
            moment += p.position * p.mass;
            momentum += p.velocity * p.mass;
        }
        if mass <= 0.0 {
            return None;
        }
        let apparent_wind = wind_at(&(moment / mass)) - momentum / mass;
        let along = apparent_wind
            .try_normalize(1e-12)
            .unwrap_or_else(Vector3::x);
        let drag = force.dot(&along);
        let lift = (force - along * drag).norm();
        Some(KiteAero {
            force,
            apparent_wind,
            lift,
            drag,
            area,
            sails,
        })
    }

    /// Every particle of `kite` (its rods' nodes among them).
    fn kite_particles(&self, kite: KiteId) -> impl Iterator<Item = &crate::sim::Particle> {
        let parts = self.kite(kite).map(|k| k.parts());
        parts
            .into_iter()
            .flat_map(|p| p.particles.iter())
            .filter_map(|&p| self.particle(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::KitePose;
    use crate::forces::foil::coefficients;
    use crate::sim::Settings;
    use crate::wind::{WindSpec, WindState};

    fn reference() -> (Simulation, KiteId) {
        let design = crate::design::tests::reference();
        let kite = design
            .build(
                &KitePose::launch(&design, Vector3::zeros(), Vector3::x()),
                Vector3::zeros(),
            )
            .unwrap();
        let mut sim = Simulation::new(Settings::default());
        sim.set_wind(WindState::new(WindSpec::default(), 1));
        let id = sim.add_kite(&kite);
        (sim, id)
    }

    /// At rest in steady wind every sail's coefficients are the model's at
    /// its angle of attack, and the kite's lift and drag split the summed
    /// force across and along the wind.
    #[test]
    fn sails_add_up_to_the_kite() {
        let (sim, id) = reference();
        let aero = sim.kite_aero_in_mean_wind(id).unwrap();
        assert_eq!(aero.sails.len(), 4);
        let mut sum = Vector3::zeros();
        for s in &aero.sails {
            let a = s.aero.as_ref().unwrap();
            let (c_l, c_d) = coefficients(a.alpha, a.aspect);
            assert!((a.c_l - c_l).abs() < 1e-12 && (a.c_d - c_d).abs() < 1e-12);
            sum += a.force;
        }
        assert!((sum - aero.force).norm() < 1e-9);
        let w = sim.wind().spec.speed;
        assert!((aero.apparent_wind - Vector3::x() * w).norm() < 1e-9);
        assert!((aero.drag - sum.x).abs() < 1e-9);
        assert!((aero.lift - (sum.y * sum.y + sum.z * sum.z).sqrt()).abs() < 1e-9);
        let q = 0.5 * sim.settings().air_density * w * w * aero.area;
        assert!((aero.lift_coefficient(sim.settings().air_density) * q - aero.lift).abs() < 1e-9);
    }

    /// The kite's lift-to-drag ratio at the trim is the tangent of the
    /// line's angle above the wind, less what the kite's and line's weight
    /// take: with the trim's force balance, lift exceeds the tension's
    /// vertical part by the weight.
    #[test]
    fn trim_balances_the_sails_against_line_and_weight() {
        let (mut sim, id) = reference();
        sim.trim(&Default::default()).unwrap();
        let aero = sim.kite_aero_in_mean_wind(id).unwrap();
        let sample = sim.kite(id).unwrap().sample().unwrap().clone();
        let pull = sample.tether.normalize() * sample.tether_tension;
        let weight: f64 =
            sim.kite_particles(id).map(|p| p.mass).sum::<f64>() * sim.settings().gravity.norm();
        // The sails carry the kite's weight and the line's pull.
        assert!((aero.force.x - pull.x).abs() < 0.01 * pull.norm());
        assert!(
            (aero.force.y - pull.y - weight).abs() < 0.01 * pull.norm(),
            "{} {} {weight} {:?}",
            aero.force.y,
            pull.y,
            sim.tether(sim.kite(id).unwrap().parts().tether)
                .map(|t| t.pull)
        );
        let ratio = aero.lift_to_drag();
        assert!(ratio > 1.0 && ratio < 3.0, "{ratio}");
    }
}
