//! One substep on the arrays: motors, forces (gravity, rods, cables, foils,
//! tethers, then the user's force laws), the integration, and the contacts.

use super::buffers::{Buffers, RodRuntime};
use super::events::Events;
use super::force_law::{ForceContext, ForceLaw};
use super::settings::{Integrator, Settings};
use crate::Vector3;
use crate::forces::foil::{foil_aero_with, split_onto_anchors};
use crate::forces::line::{segment_drag, segment_drag_damping};
use crate::forces::rod_forces::{add_bending_forces, add_segment_forces};
use crate::forces::spring::cable_force;
use crate::sim::solvers::chain::segment_step;
use crate::sim::solvers::implicit::NodeCoupling;
use crate::structure::attachment::AttachPoint;
use crate::wind::Air;

/// One rod's slices of the particle arrays.
struct RodParts<'a> {
    x: &'a mut [Vector3],
    v: &'a mut [Vector3],
    f: &'a mut [Vector3],
    inv_mass: &'a [f64],
    coupling: &'a [NodeCoupling],
    dv: &'a mut [Vector3],
}

/// A segmented line's segments in a step: each segment's spring and drag
/// onto its ends (the anchor's share into the tether's pull), the line's
/// tension at its end and its length; `stale` is set when a segment no
/// longer matches the chain's matrix (see [`crate::sim::solvers::chain::ChainSolver::still_holds`]).
#[allow(clippy::too_many_arguments)]
fn chain_forces(
    t: &mut super::buffers::TetherRuntime,
    position: &[Vector3],
    velocity: &[Vector3],
    force: &mut [Vector3],
    air: &Air<'_>,
    rho: f64,
    dt: f64,
    stale: &mut bool,
) {
    let params = t.segment_params();
    let (mut from_x, mut from_v) = (t.anchor, t.anchor_velocity);
    let mut length = 0.0;
    let segments = t.segments();
    for k in 0..segments {
        let p = if k + 1 < segments { t.via[k] } else { t.end };
        let x = p.sample(position);
        let v = p.sample(velocity);
        let wind = if t.drag.is_none() {
            Vector3::zeros()
        } else {
            let wind = air.at(&((x + from_x) * 0.5));
            t.segment_winds[k] = wind;
            wind
        };
        let s = segment_step(
            (&x, &v),
            (&from_x, &from_v),
            &params,
            &t.drag,
            &wind,
            rho,
            dt,
        );
        p.apply(force, s.on_a);
        match k.checked_sub(1) {
            None => t.pull = s.on_b,
            Some(j) => t.via[j].apply(force, s.on_b),
        }
        // A segment of a chain that went taut or slack since the chain's
        // matrix was built, or turned or stretched too far (see
        // `chain::ChainSolver::still_holds`): build it again in this substep.
        if let Some(chain) = &t.chain
            && !chain.still_holds(k, s.active, &(-s.direction), s.length, params.rest_length)
        {
            *stale = true;
        }
        length += s.length;
        t.tension = s.tension;
        (from_x, from_v) = (x, v);
    }
    t.length = length;
}

impl Buffers {
    /// One substep in this step's `air` (the wind and the time at its
    /// start); contacts go into `events`. Validation is the caller's.
    pub(crate) fn substep(
        &mut self,
        air: &Air<'_>,
        settings: &Settings,
        laws: &[Box<dyn ForceLaw>],
        events: &mut Events,
    ) {
        self.drive_actuators();
        self.wind = air.velocity();
        self.force.copy_from_slice(&self.external);
        self.apply_gravity();
        self.spring_forces();
        self.rod_bending_forces();
        self.aero_forces(air);
        self.tether_forces(air);
        self.force_law_forces(air, laws);
        self.integrate();
        if settings.ground {
            self.resolve_ground_contacts(settings, events);
        }
        if settings.rod_collisions {
            self.resolve_rod_contacts(&settings.rod_material(), events);
        }
        if !self.obstacles.is_empty() {
            self.resolve_obstacle_contacts(events);
        }
    }

    /// Runs `work` on every rod with its own nodes' slices of the arrays.
    fn each_rod(&mut self, work: impl Fn(&mut RodRuntime, RodParts<'_>)) {
        let Buffers {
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
        use crate::sim::solvers::implicit::{Mat3, axial_stiffness};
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
        let rho = b.air_density;
        for t in &b.tethers {
            // The drag's share on the end of its segment (the line's last,
            // or its only one); a chain's own points are in its step.
            if !t.drag.is_none() {
                let from = t.via.last().map_or((t.anchor, t.anchor_velocity), |p| {
                    (p.sample(&b.position), p.sample(&b.velocity))
                });
                let (x, v) = (t.end.sample(&b.position), t.end.sample(&b.velocity));
                let wind = t.segment_winds.last().copied().unwrap_or_default();
                let damping = segment_drag_damping(&from.0, &x, &from.1, &v, &wind, rho, &t.drag);
                add(&mut b.coupling, &t.end, &Mat3::zeros(), &(damping * 0.25));
            }
            // A one-segment tether's spring, from the anchor (a chain's is in
            // its step, the one to the end with the cables).
            if t.chain.is_some() {
                continue;
            }
            let params = t.segment_params();
            let d = t.end.sample(&b.position) - t.anchor;
            let len = d.norm();
            if !len.is_finite() || len <= params.rest_length {
                continue;
            }
            let u = d / len;
            let k = axial_stiffness(&u, len, params.rest_length, params.stiffness);
            add(
                &mut b.coupling,
                &t.end,
                &k,
                &(u * u.transpose() * params.damping),
            );
        }
        const EPS: f64 = 1e-2;
        for f in &b.foils {
            let Some(aero) = &f.aero else { continue };
            let wind = f.wind;
            let n = aero.frame.normal;
            let x = f.corners.map(|c| c.sample(&b.position));
            let v = f.corners.map(|c| c.sample(&b.velocity));
            let force_at = |dv: f64| {
                foil_aero_with(&x, &v.map(|v| v + n * dv), &wind, rho, f.model).map(|a| a.force)
            };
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

    /// Each segmented line's points by its chain's implicit step (its
    /// matrix factorised when it is due), into `dv`; a chain whose matrix
    /// cannot be factorised (a non-finite state) gets NaN, for the
    /// validation to freeze its structure.
    fn step_chains(&mut self, dt: f64) {
        use crate::sim::solvers::chain::{ChainArrays, ChainLine};
        let Buffers {
            tethers,
            position,
            velocity,
            inv_mass,
            coupling,
            force,
            dv,
            air_density,
            ..
        } = self;
        let arrays = ChainArrays {
            position,
            velocity,
            inv_mass,
            coupling,
        };
        for t in tethers.iter_mut() {
            let segment = t.segment_params();
            let Some(chain) = &mut t.chain else { continue };
            if !chain.is_factorised() {
                let line = ChainLine {
                    anchor: (t.anchor, t.anchor_velocity),
                    end: (t.end.sample(position), t.end.sample(velocity)),
                    segment,
                    drag: t.drag,
                    air_density: *air_density,
                    winds: &t.segment_winds,
                };
                if chain.factorise(&t.chain_nodes, &arrays, &line, dt).is_err() {
                    for &i in &t.chain_nodes {
                        dv[i] = Vector3::repeat(f64::NAN);
                    }
                    continue;
                }
            }
            chain.velocity_change(&t.chain_nodes, &arrays, force, &t.anchor_velocity, dt);
            for (&i, d) in t.chain_nodes.iter().zip(chain.dv()) {
                dv[i] = *d;
            }
        }
    }

    /// Motors move cable rest lengths toward their targets; tethers reel
    /// (at their rate, or as their winch's drum turns under the line's
    /// tension of the last substep; at a length limit the drum stops; a
    /// tether to a frozen structure neither reels nor turns its drum).
    fn drive_actuators(&mut self) {
        let dt = self.dt;
        for c in &mut self.cables {
            if let Some((limits, target)) = c.motor {
                c.params.rest_length = limits.step(c.params.rest_length, target, dt);
            }
        }
        for t in &mut self.tethers {
            // A line to a frozen structure holds still: its tension is that
            // of a state that went wrong, and its drum stops.
            if self.group_frozen[self.group[t.end.i]] {
                if let Some(w) = &mut t.winch {
                    w.speed = 0.0;
                }
                continue;
            }
            let rate = match &mut t.winch {
                Some(w) => w.step(t.tension, dt),
                None => t.reel_rate.clamp(-t.limits.max_speed, t.limits.max_speed),
            };
            let goal = t.params.rest_length + rate * dt;
            t.params.rest_length = goal.clamp(t.limits.min_length, t.limits.max_length);
            if let Some(w) = &mut t.winch
                && goal != t.params.rest_length
            {
                w.speed = 0.0;
            }
        }
    }

    pub(super) fn apply_gravity(&mut self) {
        let g = self.gravity;
        for (f, &m) in self.force.iter_mut().zip(&self.mass) {
            *f += g * m;
        }
    }

    /// Rod segments (spring-dampers), end-to-end dampers and cables.
    fn spring_forces(&mut self) {
        self.rod_stretch_forces();
        self.cable_forces();
    }

    /// Rod segments (spring-dampers) and end-to-end dampers.
    pub(super) fn rod_stretch_forces(&mut self) {
        self.each_rod(|r, p| add_segment_forces(&r.constants, p.x, p.v, p.f));
    }

    /// The rods' torsion (bending) springs.
    pub(super) fn rod_bending_forces(&mut self) {
        self.each_rod(|r, p| add_bending_forces(&r.constants, p.x, p.v, p.f));
    }

    /// The user's force laws, in order, on every particle.
    pub(super) fn force_law_forces(&mut self, air: &Air<'_>, laws: &[Box<dyn ForceLaw>]) {
        for law in laws {
            law.add_forces(&mut ForceContext {
                time: air.time,
                dt: self.dt,
                air: *air,
                ids: &self.ids,
                user_data: &self.user_data,
                position: &self.position,
                velocity: &self.velocity,
                mass: &self.mass,
                force: &mut self.force,
            });
        }
    }

    /// Cables (tension-only spring-dampers between attachment points).
    pub(super) fn cable_forces(&mut self) {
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

    /// Lift and drag on every foil, in the wind at its centroid (where the
    /// centre of pressure is for a uniform load; the centre of pressure
    /// itself depends on the wind being sampled), split onto its corners. A
    /// foil that feels a non-finite wind gets a non-finite force, so that its
    /// structure is frozen, and is noted.
    pub(super) fn aero_forces(&mut self, air: &Air<'_>) {
        let b = self;
        let rho = b.air_density;
        for f in &mut b.foils {
            let x = f.corners.map(|c| c.sample(&b.position));
            let v = f.corners.map(|c| c.sample(&b.velocity));
            let wind = if air.is_uniform() {
                air.velocity()
            } else {
                air.at(&((x[0] + x[1] + x[2]) / 3.0))
            };
            f.wind = wind;
            if !(wind.x + wind.y + wind.z).is_finite() {
                b.wind_failures
                    .push((f.id, (x[0] + x[1] + x[2]) / 3.0, wind, air.time));
                f.aero = None;
                for corner in &f.corners {
                    corner.apply(&mut b.force, Vector3::repeat(f64::NAN));
                }
                continue;
            }
            f.aero = foil_aero_with(&x, &v, &wind, rho, f.model);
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

    /// Tethers pull their end toward the anchor when taut (their damping on
    /// the end's speed relative to the anchor's), and the anchor back. A
    /// segmented tether does so segment by segment, each also dragged by the
    /// wind at its middle (half onto each of its ends; the anchor's half is
    /// in its pull).
    pub(super) fn tether_forces(&mut self, air: &Air<'_>) {
        let b = self;
        let rho = b.air_density;
        for t in &mut b.tethers {
            if t.chain.is_some() {
                chain_forces(
                    t,
                    &b.position,
                    &b.velocity,
                    &mut b.force,
                    air,
                    rho,
                    b.dt,
                    &mut b.links_stale,
                );
                continue;
            }
            // A one-segment line, from the anchor to its end.
            let params = t.segment_params();
            let p = t.end;
            let x = p.sample(&b.position);
            let v = p.sample(&b.velocity);
            let (from_x, from_v) = (t.anchor, t.anchor_velocity);
            let s = cable_force(&x, &from_x, &v, &from_v, &params);
            let mut on_p = s.on_a;
            let mut on_from = -s.on_a;
            if !t.drag.is_none() {
                let wind = air.at(&((x + from_x) * 0.5));
                t.segment_winds[0] = wind;
                let drag = segment_drag(&from_x, &x, &from_v, &v, &wind, rho, &t.drag);
                on_p += drag * 0.5;
                on_from += drag * 0.5;
            }
            p.apply(&mut b.force, on_p);
            t.pull = on_from;
            t.tension = s.tension;
            t.length = s.length;
        }
    }

    /// The implicit step's first terms for newly laid-out structures (these
    /// arrays, before they join the others'): the tethers' and foils'
    /// couplings at the current state, each rod factorised with them, and
    /// the cables' terms, as the step's own refresh would make them.
    pub(crate) fn prepare_implicit(&mut self) {
        if self.integrator != Integrator::ImplicitRods {
            return;
        }
        let dt = self.dt;
        self.refresh_couplings();
        self.each_rod(|r, p| {
            // (A failure shows in the step, which refactorises a rod that
            // is not factorised and freezes its structure.)
            let _ = r
                .solver
                .refactor_if_due(&r.constants, p.x, p.inv_mass, p.coupling, dt);
        });
        self.build_cable_links(dt);
    }

    fn integrate(&mut self) {
        let b = self;
        let dt = b.dt;
        match b.integrator {
            Integrator::SymplecticEuler => crate::sim::solvers::integrator::symplectic_euler(
                &mut b.position,
                &mut b.velocity,
                &b.force,
                &b.inv_mass,
                dt,
            ),
            Integrator::ImplicitRods => {
                use crate::sim::solvers::implicit::{
                    apply_velocity_change, free_particle_dv, refactor_steps,
                };
                let refresh =
                    b.coupling_age >= refactor_steps(dt) || b.coupling_dt != dt || b.links_stale;
                if refresh {
                    b.refresh_couplings();
                    b.coupling_age = 0;
                    b.coupling_dt = dt;
                    for r in &mut b.rods {
                        r.solver.invalidate();
                    }
                    for chain in b.tethers.iter_mut().filter_map(|t| t.chain.as_mut()) {
                        chain.invalidate();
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
                        p.dv.fill(Vector3::repeat(f64::NAN));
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
                b.step_chains(dt);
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
