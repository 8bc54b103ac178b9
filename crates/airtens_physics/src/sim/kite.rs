//! Kites: a structure with its parts by role, a steering input that drives
//! the actuated cables, and after every advance the report's flight measures
//! ([`KiteSample`]) and whether it is flying, touching the ground or has
//! crashed ([`FlightState`]).

use super::elements::{CableId, FoilId, ParticleId, Point, RodId, TetherId};
use super::events::{GroundContact, KiteCrash, ObstacleContact};
use super::ids::Id;
use super::layout::Elements;
use super::margins::{Margin, MarginKind, MemberLimits, rod_loads};
use crate::Vector3;
use crate::telemetry::{elevation, oscillation, steering_angle};

/// A handle to a [`Kite`].
pub type KiteId = Id<Kite>;

/// Seconds on the ground after which a kite that is not flipped counts as crashed.
pub const CRASH_HOLD: f64 = 1.0;

/// Whether a kite is flying, touching the ground, caught on an obstacle, or
/// has crashed.
///
/// A kite that touches the ground (any of its particles in contact) and
/// either lies flipped (its windward normal pointing up) or stays on the
/// ground for [`CRASH_HOLD`] seconds has crashed: its flight is over (the
/// report's Figure 3 ends such flights). A touch that it flies away from is
/// only a touch. A kite that touches an obstacle (and not the ground) is
/// snagged; held there for [`CRASH_HOLD`] seconds it is caught (in a tree,
/// on a roof): not flying, but not crashed either, since the wind or the
/// line may still free it. A kite whose every particle is held still (the
/// engine froze it when its state went non-finite, or you pinned it) is
/// frozen, whatever it touches.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum FlightState {
    /// Nothing touches the ground.
    #[default]
    Flying,
    /// Touching the ground since this simulated time, s.
    Touching {
        /// When the touch began, s.
        since: f64,
    },
    /// Touching an obstacle, off the ground, since this simulated time, s.
    Snagged {
        /// When the touch began, s.
        since: f64,
    },
    /// Held off the ground by an obstacle for [`CRASH_HOLD`] seconds or
    /// more, since the touch that began at this simulated time, s.
    Caught {
        /// When the touch began, s.
        since: f64,
    },
    /// Crashed at this simulated time, s (final).
    Crashed {
        /// When it crashed, s.
        at: f64,
    },
    /// Every particle held still since this simulated time, s: frozen by
    /// the engine (its state went non-finite; a
    /// [`super::SimulationError`] said so) or pinned by you.
    Frozen {
        /// When it was first found frozen, s.
        at: f64,
    },
}

/// What a kite touched during an advance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Touch {
    /// Nothing.
    Nothing,
    /// An obstacle, not the ground.
    Obstacle,
    /// The ground (with or without an obstacle).
    Ground,
}

impl FlightState {
    /// Whether the kite has crashed.
    pub fn crashed(&self) -> bool {
        matches!(self, FlightState::Crashed { .. })
    }

    /// Whether an obstacle holds it (see [`FlightState::Caught`]).
    pub fn caught(&self) -> bool {
        matches!(self, FlightState::Caught { .. })
    }

    /// Whether it is held still (see [`FlightState::Frozen`]).
    pub fn frozen(&self) -> bool {
        matches!(self, FlightState::Frozen { .. })
    }

    /// The state after an advance to `time` in which every particle of the
    /// kite was held still (`frozen`), or else [`FlightState::next`].
    pub fn next_or_frozen(
        self,
        time: f64,
        frozen: bool,
        touch: Touch,
        normal: Vector3,
    ) -> FlightState {
        match (self, frozen) {
            (FlightState::Frozen { .. }, true) => self,
            (_, true) => FlightState::Frozen { at: time },
            (FlightState::Frozen { .. }, false) => FlightState::Flying.next(time, touch, normal),
            (_, false) => self.next(time, touch, normal),
        }
    }

    /// The next state after an advance to `time` in which the kite touched
    /// `touch`, with its windward normal `normal`.
    pub fn next(self, time: f64, touch: Touch, normal: Vector3) -> FlightState {
        use FlightState::*;
        match (self, touch) {
            (Crashed { .. }, _) => self,
            (_, Touch::Nothing) => Flying,
            (Touching { since }, Touch::Ground) => {
                if normal.y > 0.0 || time - since >= CRASH_HOLD {
                    Crashed { at: time }
                } else {
                    self
                }
            }
            (_, Touch::Ground) if normal.y > 0.0 => Crashed { at: time },
            (_, Touch::Ground) => Touching { since: time },
            (Snagged { since } | Caught { since }, Touch::Obstacle) => {
                if time - since >= CRASH_HOLD {
                    Caught { since }
                } else {
                    Snagged { since }
                }
            }
            (_, Touch::Obstacle) => Snagged { since: time },
        }
    }
}

/// A cable the steering actuator drives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteeredCable {
    /// The cable.
    pub cable: CableId,
    /// Its gain (rest-length change per unit input, in strokes).
    pub gain: f64,
    /// Its rest length at zero input, m.
    pub rest_length: f64,
}

/// A kite's parts by role.
#[derive(Clone, Debug, PartialEq)]
pub struct KiteParts {
    /// The design's name.
    pub name: String,
    /// Size (spine length), m.
    pub size: f64,
    /// The lengthwise rod (node 0 at the nose).
    pub spine: RodId,
    /// The crosswise rod (node 0 at the right tip).
    pub spar: RodId,
    /// Every rod.
    pub rods: Vec<RodId>,
    /// Every particle (free particles, then the rods' nodes).
    pub particles: Vec<ParticleId>,
    /// Every cable, in design order.
    pub cables: Vec<CableId>,
    /// Their names.
    pub cable_names: Vec<String>,
    /// Every foil.
    pub foils: Vec<FoilId>,
    /// The tether.
    pub tether: TetherId,
    /// The cables the steering actuator drives.
    pub steering: Vec<SteeredCable>,
    /// Change of rest length at full input and gain 1, m.
    pub stroke: f64,
    /// The cables the depower actuator drives (none without one).
    pub depower: Vec<SteeredCable>,
    /// Change of rest length at full depower and gain 1, m.
    pub depower_stroke: f64,
    /// What its members can take, in the order of `rods` and `cables`.
    pub limits: MemberLimits,
}

/// One kite's state after an advance.
#[derive(Debug, Default, PartialEq)]
pub struct KiteSample {
    /// Simulated time, s.
    pub time: f64,
    /// Centre of mass, m.
    pub centre_of_mass: Vector3,
    /// Velocity of the centre of mass, m/s.
    pub velocity: Vector3,
    /// The apparent wind: the wind at the centre of mass in the last step
    /// (after a trim, the mean wind) minus the centre of mass's velocity,
    /// m/s. Its length is the kite's airspeed.
    pub apparent_wind: Vector3,
    /// From the anchor to the tether's end, m.
    pub tether: Vector3,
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
    /// Depower input in force, in `[0, 1]`.
    pub depower_input: f64,
    /// Every cable's tension, N, in the order of [`KiteParts::cable_names`].
    pub cable_tensions: Vec<f64>,
    /// The kite's windward normal (unit, or zero if its rods are degenerate).
    pub normal: Vector3,
    /// Each member with a stated limit: its load against it (see
    /// [`super::margins`]).
    pub margins: Vec<Margin>,
    /// Flight state.
    pub state: FlightState,
}

impl Clone for KiteSample {
    fn clone(&self) -> Self {
        let mut copy = KiteSample::default();
        copy.clone_from(self);
        copy
    }

    /// Field by field: the lists keep their allocations. (Every field is
    /// named, so a field added to the sample is a compile error here until
    /// it is copied.)
    fn clone_from(&mut self, s: &Self) {
        let KiteSample {
            time,
            centre_of_mass,
            velocity,
            apparent_wind,
            tether,
            tether_tension,
            elevation,
            steering_angle,
            oscillation,
            steering_input,
            depower_input,
            cable_tensions,
            normal,
            margins,
            state,
        } = s;
        self.time = *time;
        self.centre_of_mass = *centre_of_mass;
        self.velocity = *velocity;
        self.apparent_wind = *apparent_wind;
        self.tether = *tether;
        self.tether_tension = *tether_tension;
        self.elevation = *elevation;
        self.steering_angle = *steering_angle;
        self.oscillation = *oscillation;
        self.steering_input = *steering_input;
        self.depower_input = *depower_input;
        self.cable_tensions.clone_from(cable_tensions);
        self.normal = *normal;
        self.margins.clone_from(margins);
        self.state = *state;
    }
}

impl KiteSample {
    /// The kite's airspeed: the apparent wind's length, m/s.
    pub fn airspeed(&self) -> f64 {
        self.apparent_wind.norm()
    }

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

    /// The values of [`KiteSample::csv_header`]'s columns (write them with
    /// [`crate::telemetry::CsvWriter`]).
    pub fn csv_values(&self) -> Vec<f64> {
        let c = &self.centre_of_mass;
        let mut v = vec![
            self.time,
            c.x,
            c.y,
            c.z,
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

/// A kite: its parts, its steering input and what it measured last.
#[derive(Clone, Debug, PartialEq)]
pub struct Kite {
    parts: KiteParts,
    /// Steering input in `[-1, 1]` (clamped; a non-finite input counts as 0).
    /// Positive moves the kite to the right, seen from the anchor facing
    /// downwind. The motor ramps the cables at its limited speed.
    pub input: f64,
    /// Depower input in `[0, 1]` (clamped; a non-finite input counts as 0):
    /// 0 flies the kite at its design's trim, 1 lets its depower cables out
    /// by their whole stroke. Nothing for a kite without a depower actuator.
    pub depower: f64,
    /// Flight state (updated by every advance).
    pub state: FlightState,
    sample: Option<KiteSample>,
    /// Free for the user.
    pub user_data: u64,
}

/// The particles that touched the ground or an obstacle in an advance, for
/// every kite to look its own up in (one set for all kites, not a scan of
/// every contact per kite).
#[derive(Default)]
pub(crate) struct Touching {
    ground: std::collections::HashSet<ParticleId>,
    obstacles: std::collections::HashSet<ParticleId>,
}

impl Touching {
    /// The particles of these contacts.
    pub fn new(ground: &[GroundContact], obstacles: &[ObstacleContact]) -> Self {
        Touching {
            ground: ground.iter().map(|c| c.particle).collect(),
            obstacles: obstacles.iter().map(|c| c.particle).collect(),
        }
    }

    /// What `particles` touched: the ground before an obstacle.
    pub fn of(&self, particles: &[ParticleId]) -> Touch {
        let any = |set: &std::collections::HashSet<ParticleId>| {
            !set.is_empty() && particles.iter().any(|p| set.contains(p))
        };
        if any(&self.ground) {
            Touch::Ground
        } else if any(&self.obstacles) {
            Touch::Obstacle
        } else {
            Touch::Nothing
        }
    }
}

impl Kite {
    pub(crate) fn new(parts: KiteParts) -> Self {
        Kite {
            parts,
            input: 0.0,
            depower: 0.0,
            state: FlightState::Flying,
            sample: None,
            user_data: 0,
        }
    }

    /// Its parts.
    pub fn parts(&self) -> &KiteParts {
        &self.parts
    }

    /// What the last advance measured (`None` before the first, or if the
    /// kite has no mass).
    pub fn sample(&self) -> Option<&KiteSample> {
        self.sample.as_ref()
    }

    /// Sets the driven cables' motor targets from the steering and depower
    /// inputs.
    pub(crate) fn steer(&self, e: &mut Elements) {
        let (u, d) = (self.steering_input(), self.depower_input());
        let parts = &self.parts;
        for (cables, input, stroke) in [
            (&parts.steering, u, parts.stroke),
            (&parts.depower, d, parts.depower_stroke),
        ] {
            for c in cables {
                if let Some(motor) = e.cables.get_mut(c.cable).and_then(|c| c.motor.as_mut()) {
                    motor.target_length = c.rest_length + c.gain * input * stroke;
                }
            }
        }
    }

    /// The steering input in force: clamped to `[-1, 1]`, 0 if not finite.
    pub fn steering_input(&self) -> f64 {
        if self.input.is_finite() {
            self.input.clamp(-1.0, 1.0)
        } else {
            0.0
        }
    }

    /// The depower input in force: clamped to `[0, 1]`, 0 if not finite.
    pub fn depower_input(&self) -> f64 {
        if self.depower.is_finite() {
            self.depower.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Measures the kite after an advance to `time` and moves its flight
    /// state on; returns the crash if it crashed now.
    pub(crate) fn measure(
        &mut self,
        id: KiteId,
        e: &Elements,
        time: f64,
        mean_wind: &Vector3,
        wind_at: &(dyn Fn(&Vector3) -> Vector3 + Sync),
        touching: &Touching,
    ) -> Option<KiteCrash> {
        let parts = &self.parts;
        let (mut mass, mut moment, mut momentum) = (0.0, Vector3::zeros(), Vector3::zeros());
        for p in parts.particles.iter().filter_map(|&p| e.particles.get(p)) {
            mass += p.mass;
            moment += p.position * p.mass;
            momentum += p.velocity * p.mass;
        }
        if mass <= 0.0 {
            return None;
        }
        let com = moment / mass;
        let position = |p: ParticleId| e.particles.get(p).map(|p| p.position);
        let tether = e.tethers.get(parts.tether);
        let anchor = tether.map_or(Vector3::zeros(), |t| t.anchor);
        let (tether_vec, tension) = match tether {
            Some(t) => {
                let end = match t.end() {
                    Point::Particle(p) => position(p),
                    Point::OnRod { rod, fraction } => e.rods.get(rod).and_then(|r| {
                        let (i, j, w) = r.spec.point_at(fraction);
                        let a = position(*r.nodes().get(i)?)?;
                        let b = position(*r.nodes().get(j)?)?;
                        Some(a * (1.0 - w) + b * w)
                    }),
                };
                (end.unwrap_or(com) - anchor, t.tension)
            }
            None => (com - anchor, 0.0),
        };
        let ends = |rod: RodId| -> Vector3 {
            let nodes = e.rods.get(rod).map_or(&[][..], |r| r.nodes());
            let at = |k: Option<&ParticleId>| k.and_then(|&p| position(p)).unwrap_or_default();
            at(nodes.first()) - at(nodes.last())
        };
        let normal = ends(parts.spar).cross(&ends(parts.spine));
        let inverse = 1.0 / normal.norm();
        let normal = if inverse.is_finite() && inverse > 0.0 {
            normal * inverse
        } else {
            Vector3::zeros()
        };
        let touch = touching.of(&parts.particles);
        let frozen = parts
            .particles
            .iter()
            .all(|&p| e.particles.get(p).is_some_and(|p| p.frozen));
        let before = self.state;
        self.state = before.next_or_frozen(time, frozen, touch, normal);
        self.sample = Some(KiteSample {
            time,
            centre_of_mass: com,
            velocity: momentum / mass,
            apparent_wind: wind_at(&com) - momentum / mass,
            tether: tether_vec,
            tether_tension: tension,
            elevation: elevation(&tether_vec),
            steering_angle: steering_angle(&tether_vec, mean_wind),
            oscillation: oscillation(&com, &anchor, mean_wind),
            steering_input: self.steering_input(),
            depower_input: self.depower_input(),
            cable_tensions: parts
                .cables
                .iter()
                .filter_map(|&c| e.cables.get(c))
                .map(|c| c.tension)
                .collect(),
            normal,
            margins: margins(e, parts),
            state: self.state,
        });
        (self.state.crashed() && !before.crashed()).then_some(KiteCrash {
            kite: id,
            time,
            position: com,
            flipped: normal.y > 0.0,
        })
    }
}

/// The margins of a kite's members with stated limits, in its state now.
fn margins(e: &Elements, parts: &KiteParts) -> Vec<Margin> {
    let mut out = Vec::new();
    for (limits, &id) in parts.limits.rods.iter().zip(&parts.rods) {
        let (Some(limits), Some(rod)) = (limits, e.rods.get(id)) else {
            continue;
        };
        let x: Vec<Vector3> = rod
            .nodes()
            .iter()
            .filter_map(|&p| e.particles.get(p).map(|p| p.position))
            .collect();
        let (compression, moment) = rod_loads(&rod.spec, &x);
        if let Some(buckling_load) = limits.buckling_load {
            out.push(Margin {
                member: limits.name.clone(),
                kind: MarginKind::Buckling,
                load: compression,
                limit: buckling_load,
            });
        }
        out.push(Margin {
            member: limits.name.clone(),
            kind: MarginKind::Bending,
            load: moment,
            limit: limits.strength_moment,
        });
    }
    for ((strength, &id), name) in parts
        .limits
        .cables
        .iter()
        .zip(&parts.cables)
        .zip(&parts.cable_names)
    {
        if let (Some(strength), Some(cable)) = (strength, e.cables.get(id)) {
            out.push(Margin {
                member: name.clone(),
                kind: MarginKind::Breaking,
                load: cable.tension,
                limit: *strength,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample copied into one that held other values (longer lists
    /// included) equals it, field for field.
    #[test]
    fn a_sample_copied_in_place_equals_its_source() {
        let source = KiteSample {
            time: 1.5,
            centre_of_mass: Vector3::new(1.0, 2.0, 3.0),
            velocity: Vector3::new(-1.0, 0.5, 0.0),
            apparent_wind: Vector3::new(7.0, -0.5, 0.2),
            tether: Vector3::new(20.0, 25.0, 1.0),
            tether_tension: 230.0,
            elevation: 51.0,
            steering_angle: -3.0,
            oscillation: 0.4,
            steering_input: 0.25,
            depower_input: 0.5,
            cable_tensions: vec![1.0, 2.0],
            normal: Vector3::new(0.0, 0.6, 0.8),
            margins: vec![super::super::margins::Margin {
                member: "spine".into(),
                kind: super::super::margins::MarginKind::Bending,
                load: 3.0,
                limit: 10.0,
            }],
            state: FlightState::Touching { since: 1.0 },
        };
        let mut held = KiteSample {
            cable_tensions: vec![9.0; 5],
            ..KiteSample::default()
        };
        held.clone_from(&source);
        assert_eq!(held, source);
        assert_eq!(source.clone(), source);
    }

    #[test]
    fn a_kite_held_still_is_frozen_until_it_moves_again() {
        let down = Vector3::new(0.0, -1.0, 0.0);
        let caught = FlightState::Caught { since: 2.0 };
        let frozen = caught.next_or_frozen(5.0, true, Touch::Obstacle, down);
        assert_eq!(frozen, FlightState::Frozen { at: 5.0 });
        assert!(frozen.frozen() && !frozen.crashed() && !frozen.caught());
        // It keeps the time it was first found frozen, whatever it touches.
        assert_eq!(
            frozen.next_or_frozen(6.0, true, Touch::Nothing, down),
            frozen
        );
        let crashed = FlightState::Crashed { at: 1.0 };
        assert_eq!(
            crashed.next_or_frozen(7.0, true, Touch::Ground, down),
            FlightState::Frozen { at: 7.0 }
        );
        // Released, it is judged afresh.
        assert_eq!(
            frozen.next_or_frozen(8.0, false, Touch::Nothing, down),
            FlightState::Flying
        );
        assert_eq!(
            frozen.next_or_frozen(8.0, false, Touch::Obstacle, down),
            FlightState::Snagged { since: 8.0 }
        );
    }

    #[test]
    fn a_touch_is_not_a_crash_but_flipped_or_staying_down_is() {
        let down = Vector3::new(-0.2, -1.0, 0.0);
        let up = Vector3::new(0.0, 1.0, 0.0);
        let s = FlightState::Flying.next(1.0, Touch::Ground, down);
        assert_eq!(s, FlightState::Touching { since: 1.0 });
        assert_eq!(s.next(1.5, Touch::Nothing, down), FlightState::Flying);
        assert_eq!(s.next(1.5, Touch::Ground, down), s);
        assert_eq!(
            s.next(1.0 + CRASH_HOLD, Touch::Ground, down),
            FlightState::Crashed {
                at: 1.0 + CRASH_HOLD
            }
        );
        assert_eq!(
            s.next(1.2, Touch::Ground, up),
            FlightState::Crashed { at: 1.2 }
        );
        let crashed = FlightState::Flying.next(3.0, Touch::Ground, up);
        assert!(crashed.crashed());
        assert_eq!(crashed.next(9.0, Touch::Nothing, down), crashed);
    }

    #[test]
    fn held_by_an_obstacle_is_snagged_then_caught_and_the_ground_still_crashes() {
        let down = Vector3::new(-0.2, -1.0, 0.0);
        let up = Vector3::new(0.0, 1.0, 0.0);
        // Flipped against a branch is not a crash: only the ground ends a flight.
        let s = FlightState::Flying.next(2.0, Touch::Obstacle, up);
        assert_eq!(s, FlightState::Snagged { since: 2.0 });
        assert_eq!(s.next(2.5, Touch::Obstacle, down), s);
        let caught = s.next(2.0 + CRASH_HOLD, Touch::Obstacle, down);
        assert_eq!(caught, FlightState::Caught { since: 2.0 });
        assert!(caught.caught() && !caught.crashed());
        assert_eq!(caught.next(9.0, Touch::Obstacle, down), caught);
        // Freed by the wind, it flies; dropped from the tree, it touches down.
        assert_eq!(caught.next(9.0, Touch::Nothing, down), FlightState::Flying);
        assert_eq!(
            caught.next(9.0, Touch::Ground, down),
            FlightState::Touching { since: 9.0 }
        );
        // Caught on a fence while lying on the ground is the ground's case.
        let lying = FlightState::Touching { since: 1.0 };
        assert!(lying.next(1.0 + CRASH_HOLD, Touch::Ground, down).crashed());
    }
}
