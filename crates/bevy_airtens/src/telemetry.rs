//! Per-tick flight telemetry of every kite: as a resource ([`KiteTelemetry`]),
//! as messages ([`KiteSample`]) and as CSV rows.

use crate::cable::Cable;
use crate::clock::SimulationClock;
use crate::contacts::GroundContacts;
use crate::flight::{FlightState, KiteCrashed};
use crate::kite::{Kite, KiteSteering};
use crate::particle::Particle;
use crate::tether::{GroundAnchor, Tether};
use crate::wind::Wind;
use airtens_physics::Vec3;
use airtens_physics::telemetry::{elevation, oscillation, steering_angle};
use bevy::math::DVec3;
use bevy::prelude::*;

/// One kite's state after a fixed tick.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct KiteSample {
    /// The kite's root entity.
    pub kite: Entity,
    /// Simulated time, s.
    pub time: f64,
    /// Centre of mass, m.
    pub centre_of_mass: DVec3,
    /// Velocity of the centre of mass, m/s.
    pub velocity: DVec3,
    /// From the anchor to the tether's end, m.
    pub tether: DVec3,
    /// Tether tension, N.
    pub tether_tension: f64,
    /// Tether elevation, degrees.
    pub elevation: f64,
    /// Steering angle (tether against mean wind on the ground; positive to
    /// the right seen from the anchor facing downwind), degrees.
    pub steering_angle: f64,
    /// The report's oscillation measure: horizontal distance of the centre of
    /// mass from the line through the anchor along the mean wind (positive to
    /// the right), m.
    pub oscillation: f64,
    /// Steering input in force, in `[-1, 1]`.
    pub steering_input: f64,
    /// Every cable's tension, N, in the order of [`Kite::cable_names`].
    pub cable_tensions: Vec<f64>,
    /// The kite's windward normal (unit).
    pub normal: DVec3,
    /// Flight state.
    pub state: FlightState,
}

impl KiteSample {
    /// CSV column names for a kite with these cable names.
    pub fn csv_header(cable_names: &[String]) -> Vec<String> {
        let mut h: Vec<String> = [
            "time",
            "com_x",
            "com_y",
            "com_z",
            "tether_tension",
            "elevation_deg",
            "steering_angle_deg",
            "oscillation_m",
            "steering_input",
            "crashed",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        h.extend(cable_names.iter().map(|n| format!("tension_{n}")));
        h
    }

    /// The values of [`KiteSample::csv_header`]'s columns.
    pub fn csv_values(&self) -> Vec<f64> {
        let mut v = vec![
            self.time,
            self.centre_of_mass.x,
            self.centre_of_mass.y,
            self.centre_of_mass.z,
            self.tether_tension,
            self.elevation,
            self.steering_angle,
            self.oscillation,
            self.steering_input,
            if self.state.crashed() { 1.0 } else { 0.0 },
        ];
        v.extend(&self.cable_tensions);
        v
    }
}

/// The latest sample of every kite.
#[derive(Resource, Clone, Debug, Default)]
pub struct KiteTelemetry {
    /// One sample per kite.
    pub samples: Vec<KiteSample>,
}

impl KiteTelemetry {
    /// The latest sample of `kite`.
    pub fn get(&self, kite: Entity) -> Option<&KiteSample> {
        self.samples.iter().find(|s| s.kite == kite)
    }
}

fn na(v: DVec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// Computes every kite's sample after the tick, updates its flight state and
/// sends the samples (and crashes) as messages.
#[allow(clippy::too_many_arguments)]
pub(crate) fn record_telemetry(
    mut kites: Query<(Entity, &Kite, &KiteSteering, &mut FlightState)>,
    particles: Query<&Particle>,
    cables: Query<&Cable>,
    tethers: Query<&Tether>,
    anchors: Query<&GroundAnchor>,
    rods: Query<&crate::Rod>,
    wind: Res<Wind>,
    clock: Res<SimulationClock>,
    contacts: Res<GroundContacts>,
    mut telemetry: ResMut<KiteTelemetry>,
    mut samples: MessageWriter<KiteSample>,
    mut crashes: MessageWriter<KiteCrashed>,
) {
    telemetry.samples.clear();
    let mean_wind = wind.spec.mean();
    for (entity, kite, steering, mut state) in &mut kites {
        let (mut mass, mut moment, mut momentum) = (0.0, DVec3::ZERO, DVec3::ZERO);
        for p in particles.iter_many(&kite.particles) {
            mass += p.mass;
            moment += p.position * p.mass;
            momentum += p.velocity * p.mass;
        }
        if mass <= 0.0 {
            continue;
        }
        let com = moment / mass;
        let anchor = anchors.get(kite.anchor).map_or(DVec3::ZERO, |a| a.position);
        let (tether_vec, tension) = match tethers.get(kite.tether) {
            Ok(t) => {
                let end = match t.end {
                    crate::Attachment::Particle(e) => particles.get(e).map(|p| p.position).ok(),
                    crate::Attachment::OnRod { rod, fraction } => {
                        rods.get(rod).ok().and_then(|r| {
                            let (i, j, w) = r.spec.point_at(fraction);
                            let a = particles.get(*r.nodes.get(i)?).ok()?.position;
                            let b = particles.get(*r.nodes.get(j)?).ok()?.position;
                            Some(a * (1.0 - w) + b * w)
                        })
                    }
                };
                (end.unwrap_or(com) - anchor, t.tension)
            }
            Err(_) => (com - anchor, 0.0),
        };
        let at = |list: &[Entity], i: usize| {
            list.get(i)
                .and_then(|e| particles.get(*e).ok())
                .map_or(DVec3::ZERO, |p| p.position)
        };
        let s = at(&kite.spine_nodes, 0) - at(&kite.spine_nodes, kite.spine_nodes.len() - 1);
        let p = at(&kite.spar_nodes, 0) - at(&kite.spar_nodes, kite.spar_nodes.len() - 1);
        let normal = p.cross(s).normalize_or_zero();
        let touching = contacts
            .contacts
            .iter()
            .any(|c| kite.particles.contains(&c.entity));
        let before = *state;
        let after = before.next(clock.time, touching, normal);
        if after != before {
            *state = after;
        }
        if after.crashed() && !before.crashed() {
            crashes.write(KiteCrashed {
                kite: entity,
                time: clock.time,
                position: com,
                flipped: normal.y > 0.0,
            });
        }
        let t = na(tether_vec);
        let sample = KiteSample {
            kite: entity,
            time: clock.time,
            centre_of_mass: com,
            velocity: momentum / mass,
            tether: tether_vec,
            tether_tension: tension,
            elevation: elevation(&t),
            steering_angle: steering_angle(&t, &mean_wind),
            oscillation: oscillation(&na(com), &na(anchor), &mean_wind),
            steering_input: steering.input.clamp(-1.0, 1.0),
            cable_tensions: cables.iter_many(&kite.cables).map(|c| c.tension).collect(),
            normal,
            state: after,
        };
        samples.write(sample.clone());
        telemetry.samples.push(sample);
    }
}
