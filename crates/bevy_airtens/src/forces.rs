//! `SubstepSet::Actuate` and the force systems of `SubstepSet::Forces`, each
//! a thin loop over the core's force laws on the simulation arrays.

use crate::buffers::SimulationBuffers;
use crate::wind::Wind;
use airtens_physics::Vec3;
use airtens_physics::bending::{BendingLaw, curvature_bending, report_torsion};
use airtens_physics::foil::{foil_aero, split_onto_anchors};
use airtens_physics::spring::{SpringParams, cable_force, damper_force, spring_force};
use bevy::prelude::*;

impl SimulationBuffers {
    /// The built-in substep without the scheduler: actuators, wind, forces,
    /// integration, (if `ground` is given) ground contact and rod contacts
    /// with the default settings, in the order of
    /// [`crate::SubstepSet`]. For benchmarks that measure what the ECS costs;
    /// apps step through the schedule.
    #[doc(hidden)]
    pub fn substep_kernels(
        &mut self,
        wind: &mut Wind,
        ground: Option<&airtens_physics::ground::GroundMaterial>,
    ) {
        self.drive_actuators();
        self.wind = wind.sample(self.dt);
        self.clear_forces();
        self.apply_gravity();
        self.spring_forces();
        self.bending_forces();
        self.aero_forces();
        self.tether_forces();
        self.integrate();
        if let Some(g) = ground {
            self.resolve_ground_contacts(g, |_, _| {});
        }
        let rods = crate::PhysicsSettings::default();
        self.resolve_rod_contacts(
            &airtens_physics::ground::GroundMaterial {
                restitution: rods.rod_restitution,
                friction: rods.rod_friction,
                rest_speed: rods.ground_rest_speed,
            },
            |_, _, _| {},
        );
    }

    fn drive_actuators(&mut self) {
        let dt = self.dt;
        for c in &mut self.cables {
            if let Some((limits, target)) = c.motor {
                c.params.rest_length = limits.step(c.params.rest_length, target, dt);
            }
        }
        for t in &mut self.tethers {
            let rate = t.reel_rate.clamp(-t.limits.max_speed, t.limits.max_speed);
            let goal = t.params.rest_length + rate * dt;
            t.params.rest_length = goal.clamp(t.limits.min_length, t.limits.max_length);
        }
    }

    fn clear_forces(&mut self) {
        self.force.copy_from_slice(&self.external);
    }

    fn apply_gravity(&mut self) {
        let b = self;
        let g = b.gravity;
        for (f, &m) in b.force.iter_mut().zip(&b.mass) {
            *f += g * m;
        }
    }

    fn spring_forces(&mut self) {
        let b = self;
        for r in &b.rods {
            let k = &r.constants;
            let params = SpringParams {
                rest_length: k.segment_length,
                stiffness: k.segment_stiffness,
                damping: k.segment_damping,
            };
            for i in r.first..r.first + r.count - 1 {
                let s = spring_force(
                    &b.position[i],
                    &b.position[i + 1],
                    &b.velocity[i],
                    &b.velocity[i + 1],
                    &params,
                );
                b.force[i] += s.on_a;
                b.force[i + 1] -= s.on_a;
            }
            if k.end_damping > 0.0 {
                let (i, j) = (r.first, r.first + r.count - 1);
                let s = damper_force(
                    &b.position[i],
                    &b.position[j],
                    &b.velocity[i],
                    &b.velocity[j],
                    k.end_damping,
                );
                b.force[i] += s.on_a;
                b.force[j] -= s.on_a;
            }
        }
        for c in &mut b.cables {
            let [pa, pb] = c.ends;
            let (xa, xb) = (pa.sample(&b.position), pb.sample(&b.position));
            let (va, vb) = (pa.sample(&b.velocity), pb.sample(&b.velocity));
            let s = cable_force(&xa, &xb, &va, &vb, &c.params);
            c.tension = s.tension;
            c.length = s.length;
            pa.apply(&mut b.force, s.on_a);
            pb.apply(&mut b.force, -s.on_a);
        }
    }

    fn bending_forces(&mut self) {
        let b = self;
        for r in &b.rods {
            let k = &r.constants;
            for p in r.first + 1..r.first + r.count - 1 {
                let f = match k.law {
                    BendingLaw::ReportTorsion => report_torsion(
                        &b.position[p - 1],
                        &b.position[p],
                        &b.position[p + 1],
                        k.torsion_stiffness,
                    ),
                    BendingLaw::Curvature { .. } => curvature_bending(
                        [&b.position[p - 1], &b.position[p], &b.position[p + 1]],
                        [&b.velocity[p - 1], &b.velocity[p], &b.velocity[p + 1]],
                        k.torsion_stiffness,
                        k.torsion_damping,
                        k.segment_length,
                    ),
                };
                b.force[p - 1] += f[0];
                b.force[p] += f[1];
                b.force[p + 1] += f[2];
            }
        }
    }

    fn aero_forces(&mut self) {
        let b = self;
        let (wind, rho) = (b.wind, b.air_density);
        for f in &mut b.foils {
            let x = f.corners.map(|c| c.sample(&b.position));
            let v = f.corners.map(|c| c.sample(&b.velocity));
            f.aero = foil_aero(&x, &v, &wind, rho);
            let Some(aero) = &f.aero else { continue };
            let masses = f
                .split_masses
                .unwrap_or_else(|| f.corners.map(|c| c.sample_scalar(&b.mass)));
            if let Some(parts) =
                split_onto_anchors(&x, &v, &masses, &aero.force, &aero.centre_of_pressure)
            {
                for (corner, part) in f.corners.iter().zip(parts) {
                    corner.apply(&mut b.force, part);
                }
            }
        }
    }

    fn tether_forces(&mut self) {
        let b = self;
        for t in &mut b.tethers {
            let x = t.end.sample(&b.position);
            let v = t.end.sample(&b.velocity);
            let s = cable_force(&x, &t.anchor, &v, &Vec3::zeros(), &t.params);
            t.tension = s.tension;
            t.length = s.length;
            t.end.apply(&mut b.force, s.on_a);
        }
    }

    fn integrate(&mut self) {
        let b = self;
        let dt = b.dt;
        airtens_physics::integrator::symplectic_euler(
            &mut b.position,
            &mut b.velocity,
            &b.force,
            &b.inv_mass,
            dt,
        );
    }
}

/// Motors move cable rest lengths toward their targets; tethers reel.
pub(crate) fn drive_actuators(mut buffers: ResMut<SimulationBuffers>) {
    buffers.drive_actuators();
}

/// Draws this substep's wind.
pub(crate) fn sample_wind(mut buffers: ResMut<SimulationBuffers>, mut wind: ResMut<Wind>) {
    buffers.wind = wind.sample(buffers.dt);
}

/// Starts each particle's force from the user's external force.
pub(crate) fn clear_forces(mut buffers: ResMut<SimulationBuffers>) {
    buffers.clear_forces();
}

/// Adds `m g`.
pub(crate) fn apply_gravity(mut buffers: ResMut<SimulationBuffers>) {
    buffers.apply_gravity();
}

/// Rod segments (spring-dampers), end-to-end dampers and cables.
pub(crate) fn spring_forces(mut buffers: ResMut<SimulationBuffers>) {
    buffers.spring_forces();
}

/// Bending triples of every rod, by each rod's law.
pub(crate) fn bending_forces(mut buffers: ResMut<SimulationBuffers>) {
    buffers.bending_forces();
}

/// Lift and drag on every foil, split onto its corners.
pub(crate) fn aero_forces(mut buffers: ResMut<SimulationBuffers>) {
    buffers.aero_forces();
}

/// Tethers pull their end toward the fixed anchor when taut.
pub(crate) fn tether_forces(mut buffers: ResMut<SimulationBuffers>) {
    buffers.tether_forces();
}

/// The symplectic Euler step.
pub(crate) fn integrate(mut buffers: ResMut<SimulationBuffers>) {
    buffers.integrate();
}
