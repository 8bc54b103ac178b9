//! `SubstepSet::Actuate` and the force systems of `SubstepSet::Forces`, each
//! a thin loop over the core's force laws on the simulation arrays.

use crate::buffers::RodRuntime;
use crate::buffers::SimulationBuffers;
use crate::wind::Wind;
use airtens_physics::Vec3;
use airtens_physics::attachment::AttachPoint;
use airtens_physics::foil::{foil_aero, split_onto_anchors};
use airtens_physics::implicit::NodeCoupling;
use airtens_physics::rod_forces::{add_bending_forces, add_segment_forces};
use airtens_physics::spring::cable_force;
use bevy::prelude::*;

impl SimulationBuffers {
    /// The built-in substep without the scheduler, as the fused path runs
    /// it (validation apart), with the contacts recorded into `contacts`.
    /// For benchmarks that measure what the ECS costs; apps step through the
    /// schedule.
    #[doc(hidden)]
    pub fn substep_kernels(
        &mut self,
        wind: &mut Wind,
        settings: &crate::PhysicsSettings,
        contacts: &mut (crate::GroundContacts, crate::RodContacts),
    ) {
        let wind = wind.sample(self.dt);
        self.builtin_substep(wind, settings, &mut contacts.0, &mut contacts.1);
    }

    /// Whether every particle's state is finite (one sum per coordinate: a
    /// NaN or an infinity anywhere makes the sum non-finite).
    pub(crate) fn all_finite(&self) -> bool {
        let mut sum = 0.0;
        for (x, v) in self.position.iter().zip(&self.velocity) {
            sum += x.x + x.y + x.z + v.x + v.y + v.z;
        }
        sum.is_finite()
    }

    /// The built-in substep on the arrays, as the [`crate::PhysicsSubstep`]
    /// schedule runs it when nothing else is in it (no scheduler per
    /// substep). Validation runs the real system only if a state went
    /// non-finite.
    pub(crate) fn fused_substep(world: &mut World) {
        world.resource_scope(|world, mut buffers: Mut<SimulationBuffers>| {
            let wind = world.resource_mut::<Wind>().sample(buffers.dt);
            world.resource_scope(|world, settings: Mut<crate::PhysicsSettings>| {
                world.resource_scope(|world, mut ground: Mut<crate::GroundContacts>| {
                    let mut rods = world.resource_mut::<crate::RodContacts>();
                    buffers.builtin_substep(wind, &settings, &mut ground, &mut rods);
                });
            });
        });
        if !world.resource::<SimulationBuffers>().all_finite() {
            let _ = world.run_system_cached(crate::validate::check_finite);
        }
    }

    /// The built-in systems of one substep, in their order, with this
    /// substep's wind (validation apart).
    pub(crate) fn builtin_substep(
        &mut self,
        wind: Vec3,
        settings: &crate::PhysicsSettings,
        ground: &mut crate::GroundContacts,
        rods: &mut crate::RodContacts,
    ) {
        self.drive_actuators();
        self.wind = wind;
        self.clear_forces();
        self.apply_gravity();
        self.spring_forces();
        self.bending_forces();
        self.aero_forces();
        self.tether_forces();
        self.integrate();
        crate::contacts::ground_contacts_step(self, settings, ground);
        crate::rod_contacts::rod_contacts_step(self, settings, rods);
    }

    /// Runs `work` on every rod with its own nodes' slices of the arrays.
    fn each_rod(&mut self, work: impl Fn(&mut RodRuntime, RodParts<'_>)) {
        let SimulationBuffers {
            rods,
            position,
            velocity,
            force,
            inv_mass,
            coupling,
            dv,
            ..
        } = self;
        for r in rods.iter_mut() {
            let range = r.first..r.first + r.count;
            let parts = RodParts {
                x: &mut position[range.clone()],
                v: &mut velocity[range.clone()],
                f: &mut force[range.clone()],
                inv_mass: &inv_mass[range.clone()],
                coupling: &coupling[range.clone()],
                dv: &mut dv[range],
            };
            work(r, parts);
        }
    }

    /// The linearisation of the tethers (stiffness and damping along a taut
    /// tether, on its end) and of the foils' aerodynamic damping (along each
    /// foil's normal, by a central difference of the aero model in the
    /// normal velocity, a third on each corner), lumped onto the particles
    /// the attachments weigh.
    fn refresh_couplings(&mut self) {
        use airtens_physics::implicit::{Mat3, NodeCoupling, axial_stiffness};
        let b = self;
        b.coupling.fill(NodeCoupling::default());
        let add = |coupling: &mut [NodeCoupling], p: &AttachPoint, k: &Mat3, d: &Mat3| {
            for (i, w) in [(p.i, 1.0 - p.w), (p.j, p.w)] {
                if w > 0.0 {
                    coupling[i].stiffness += k * w;
                    coupling[i].damping += d * w;
                }
            }
        };
        for t in &b.tethers {
            let x = t.end.sample(&b.position);
            let d = x - t.anchor;
            let len = d.norm();
            if !len.is_finite() || len <= t.params.rest_length {
                continue;
            }
            let u = d / len;
            let k = axial_stiffness(&u, len, t.params.rest_length, t.params.stiffness);
            add(
                &mut b.coupling,
                &t.end,
                &k,
                &(u * u.transpose() * t.params.damping),
            );
        }
        const EPS: f64 = 1e-2;
        let (wind, rho) = (b.wind, b.air_density);
        for f in &b.foils {
            let Some(aero) = &f.aero else { continue };
            let n = aero.frame.normal;
            let x = f.corners.map(|c| c.sample(&b.position));
            let v = f.corners.map(|c| c.sample(&b.velocity));
            let force_at =
                |dv: f64| foil_aero(&x, &v.map(|v| v + n * dv), &wind, rho).map(|a| a.force);
            let (Some(plus), Some(minus)) = (force_at(EPS), force_at(-EPS)) else {
                continue;
            };
            let gamma = -n.dot(&(plus - minus)) / (2.0 * EPS);
            if !gamma.is_finite() || gamma <= 0.0 {
                continue;
            }
            let d = n * n.transpose() * (gamma / 3.0);
            for c in &f.corners {
                add(&mut b.coupling, c, &Mat3::zeros(), &d);
            }
        }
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
        self.each_rod(|r, p| add_segment_forces(&r.constants, p.x, p.v, p.f));
        let b = self;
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
        self.each_rod(|r, p| add_bending_forces(&r.constants, p.x, p.v, p.f));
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
        match b.integrator {
            crate::Integrator::SymplecticEuler => airtens_physics::integrator::symplectic_euler(
                &mut b.position,
                &mut b.velocity,
                &b.force,
                &b.inv_mass,
                dt,
            ),
            crate::Integrator::ImplicitRods => {
                use airtens_physics::implicit::{
                    REFACTOR_EVERY, apply_velocity_change, free_particle_dv,
                };
                let refresh = b.coupling_age >= REFACTOR_EVERY || b.coupling_dt != dt;
                if refresh {
                    b.refresh_couplings();
                    b.coupling_age = 0;
                    b.coupling_dt = dt;
                    for r in &mut b.rods {
                        r.solver.invalidate();
                    }
                }
                b.coupling_age += 1;
                // Each rod's own step, and each free particle's.
                b.each_rod(|r, p| {
                    let factorised =
                        r.solver
                            .refactor_if_due(&r.constants, p.x, p.inv_mass, p.coupling, dt);
                    if factorised.is_err() {
                        // A non-finite or degenerate state: make it visible to
                        // the validation, which freezes the structure.
                        p.dv.fill(Vec3::repeat(f64::NAN));
                        return;
                    }
                    r.solver
                        .velocity_change(&r.constants, p.v, p.f, p.inv_mass, dt);
                    p.dv.copy_from_slice(r.solver.dv());
                });
                for &i in &b.free {
                    b.dv[i] = free_particle_dv(
                        &b.velocity[i],
                        &b.force[i],
                        b.inv_mass[i],
                        &b.coupling[i],
                        dt,
                    );
                }
                // The cables, across rods.
                if refresh {
                    b.build_cable_links(dt);
                }
                b.apply_cable_links();
                apply_velocity_change(&mut b.position, &mut b.velocity, &b.dv, &b.inv_mass, dt);
            }
        }
    }
}

/// One rod's slices of the particle arrays.
struct RodParts<'a> {
    x: &'a mut [Vec3],
    v: &'a mut [Vec3],
    f: &'a mut [Vec3],
    inv_mass: &'a [f64],
    coupling: &'a [NodeCoupling],
    dv: &'a mut [Vec3],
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
