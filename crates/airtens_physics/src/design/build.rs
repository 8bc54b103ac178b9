//! A design placed in the world: the [`Blueprint`] the plugin spawns, plus
//! what makes it a kite (its steering and the roles of its parts).

use super::{At, DesignError, KiteDesign, KitePose, Rest};
use crate::Vector3;
use crate::forces::foil::triangle_area;
use crate::forces::line::LineDrag;
use crate::forces::spring::SpringParams;
use crate::sim::margins::{MemberLimits, RodLimits};
use crate::structure::blueprint::{
    Blueprint, BuildError, CableEntry, FoilEntry, LineSpec, PointRef, RestLength, StructureBuilder,
    TetherEntry,
};
use crate::structure::motor::MotorLimits;
use crate::structure::rod::{RodPlacement, RodSpec};

/// How an actuator's input (the steering's or the depower's) drives its
/// cables.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SteeringPlan {
    /// Driven cables: index into the blueprint's cables, gain, and rest length at zero input.
    pub cables: Vec<(usize, f64, f64)>,
    /// Change of rest length at full input and gain 1, m.
    pub stroke: f64,
}

impl SteeringPlan {
    /// Target rest length of driven cable `k` (an index into [`SteeringPlan::cables`])
    /// for a steering input `u`, clamped to `[-1, 1]`.
    pub fn target(&self, k: usize, u: f64) -> f64 {
        let (_, gain, rest) = self.cables[k];
        rest + gain * u.clamp(-1.0, 1.0) * self.stroke
    }
}

/// A design built at a pose: the structure and the kite's parts by role.
#[derive(Clone, Debug, PartialEq)]
pub struct KiteBlueprint {
    /// The structure to spawn.
    pub blueprint: Blueprint,
    /// The steering actuator.
    pub steering: SteeringPlan,
    /// The depower actuator (no cables when the design has none; its
    /// input is in `[0, 1]`).
    pub depower: SteeringPlan,
    /// Index of the spine among the blueprint's rods.
    pub spine: usize,
    /// Index of the spar among the blueprint's rods.
    pub spar: usize,
    /// The kite's size (spine length), m.
    pub size: f64,
    /// Seconds over which the wind should rise at launch.
    pub wind_ramp: f64,
    /// What the rods (from their tubes) and cables (their breaking
    /// strengths) can take, in the blueprint's rod and cable order.
    pub limits: MemberLimits,
}

fn point_ref(at: &At) -> PointRef {
    match at {
        At::Point(name) => PointRef::particle(name),
        At::Rod(rod, f) => PointRef::on_rod(rod, *f),
    }
}

impl KiteDesign {
    /// Where the tether end is in the kite frame (before any rod bends).
    pub fn tether_end_in_kite_frame(&self) -> [f64; 3] {
        match &self.tether.end {
            At::Point(name) => self
                .points
                .iter()
                .find(|p| &p.name == name)
                .map_or([0.0; 3], |p| p.position),
            At::Rod(rod, f) => {
                let Some(r) = self.rods.iter().find(|r| &r.name == rod) else {
                    return [0.0; 3];
                };
                // The chord point (the bow is small next to the tether length).
                let axis = Vector3::from(r.axis).normalize();
                let c = Vector3::from(r.centre) + axis * (f - 0.5) * r.length;
                [c.x, c.y, c.z]
            }
        }
    }

    /// Nodes of rod `r` (its own count or the design's).
    pub fn nodes_of(&self, r: &super::RodDesign) -> usize {
        r.nodes.unwrap_or(self.nodes_per_rod)
    }

    /// The design with every rod at `nodes` nodes.
    pub fn with_nodes(&self, nodes: usize) -> KiteDesign {
        let mut d = self.clone();
        d.nodes_per_rod = nodes;
        for r in &mut d.rods {
            r.nodes = None;
        }
        d
    }

    /// Builds the kite at `pose`, its tether anchored at `anchor`. Errors name
    /// the element and field; they carry no file position (see
    /// [`KiteDesign::from_ron`] for that).
    pub fn build(&self, pose: &KitePose, anchor: Vector3) -> Result<KiteBlueprint, DesignError> {
        self.check()?;
        let mut blueprint = self
            .structure(pose, anchor)
            .build()
            .map_err(|e| build_error(self, e))?;
        self.spread_sail_mass(&mut blueprint)?;
        let s = &self.steering;
        let steering = actuator_plan("steering", s.stroke, s.max_speed, &s.cables, &mut blueprint)?;
        let depower = match &self.depower {
            Some(d) => actuator_plan("depower", d.stroke, d.max_speed, &d.cables, &mut blueprint)?,
            None => SteeringPlan::default(),
        };
        let limits = self.member_limits(&blueprint);
        let rod_index = |name: &str| {
            blueprint
                .rods
                .iter()
                .position(|(r, _)| r.name == name)
                .expect("checked")
        };
        Ok(KiteBlueprint {
            spine: rod_index(&self.spine),
            spar: rod_index(&self.spar),
            steering,
            depower,
            size: self.size,
            wind_ramp: self.launch.wind_ramp,
            limits,
            blueprint,
        })
    }

    /// The structure of points, rods, cables, sails and tether at `pose`,
    /// its tether anchored at `anchor` (checked when it is built).
    fn structure(&self, pose: &KitePose, anchor: Vector3) -> StructureBuilder {
        let mut b = StructureBuilder::new(&self.name);
        for p in &self.points {
            b = b.particle(&p.name, pose.to_world(p.position), p.mass, p.radius);
        }
        for r in &self.rods {
            let mut spec = RodSpec::new(
                self.nodes_of(r),
                r.mass,
                r.length,
                r.stiffness,
                r.damping,
                r.bending,
            );
            spec.end_damping = r.end_damping;
            spec.node_radius = r.node_radius;
            spec.torsion_scaling = r.torsion_scaling;
            spec.bending_law = r.bending_law;
            let chord = (r.sagitta > 0.0).then(|| chord_for_sagitta(r.length, r.sagitta));
            b = b.rod(
                &r.name,
                spec,
                RodPlacement {
                    centre: pose.to_world(r.centre),
                    axis: pose.direction(r.axis),
                    bow: pose.direction(r.bow),
                    chord,
                },
            );
        }
        for c in &self.cables {
            let steer = self
                .steering
                .cables
                .iter()
                .find(|(n, _)| *n == c.name)
                .map(|(_, g)| *g);
            let rest = match c.rest {
                Rest::Metres(m) => RestLength::Metres(m),
                Rest::OfBuilt(f) => RestLength::OfBuiltLength(f),
            };
            b = b.cable(CableEntry {
                name: c.name.clone(),
                a: point_ref(&c.a),
                b: point_ref(&c.b),
                rest,
                stiffness: c.stiffness,
                damping: c.damping,
                // Limits are filled in once the rest length in metres is known.
                actuator: steer.map(|_| MotorLimits {
                    max_speed: self.steering.max_speed,
                    min_length: f64::MIN_POSITIVE,
                    max_length: f64::MAX,
                }),
            });
        }
        // Sail masses and split masses are set once the rods are placed (they
        // follow the sails' areas as built).
        for f in &self.foils {
            b = b.foil(FoilEntry {
                name: f.name.clone(),
                corners: f.corners.clone().map(|c| point_ref(&c)),
                split_masses: None,
                mass: 0.0,
                model: f.model.unwrap_or(self.foil_model),
            });
        }
        let t = &self.tether;
        b = b.tether(TetherEntry {
            name: "tether".into(),
            anchor,
            end: point_ref(&t.end),
            spring: SpringParams {
                rest_length: t.length,
                stiffness: t.stiffness,
                damping: t.damping,
            },
            reel: MotorLimits {
                max_speed: t.reel_speed,
                min_length: t.min_length,
                max_length: t.max_length,
            },
            line: LineSpec {
                segments: t.segments,
                density: t.line_density,
                drag: LineDrag {
                    diameter: t.diameter,
                    drag_coefficient: t.drag_coefficient,
                },
            },
        });
        b
    }

    /// What each rod (a tube) and cable (with a breaking strength) can take.
    fn member_limits(&self, blueprint: &Blueprint) -> MemberLimits {
        MemberLimits {
            rods: blueprint
                .rods
                .iter()
                .map(|(r, _)| {
                    let design = self.rods.iter().find(|d| d.name == r.name)?;
                    let tube = design.tube?;
                    Some(RodLimits {
                        name: r.name.clone(),
                        buckling_load: (design.sagitta == 0.0)
                            .then(|| tube.euler_load(design.length)),
                        strength_moment: tube.strength_moment(),
                    })
                })
                .collect(),
            cables: blueprint
                .cables
                .iter()
                .map(|(c, _, _)| {
                    self.cables
                        .iter()
                        .find(|d| d.name == c.name)
                        .and_then(|d| d.breaking_strength)
                })
                .collect(),
        }
    }
}

impl KiteDesign {
    /// Spreads `sail_mass` over the blueprint's foils by their area as built
    /// (a third at each corner) and sets each foil's split masses: the
    /// corner's sail mass plus `split_rod_share` of the mass of the rod (or
    /// point) it sits on.
    fn spread_sail_mass(&self, blueprint: &mut Blueprint) -> Result<(), DesignError> {
        let areas: Vec<f64> = blueprint
            .foils
            .iter()
            .map(|(_, corners)| triangle_area(&corners.map(|c| blueprint.position(&c))))
            .collect();
        let total_area: f64 = areas.iter().sum();
        let rod_mass = |at: &At| match at {
            At::Rod(name, _) => self
                .rods
                .iter()
                .find(|r| &r.name == name)
                .map_or(0.0, |r| r.mass),
            At::Point(name) => self
                .points
                .iter()
                .find(|p| &p.name == name)
                .map_or(0.0, |p| p.mass),
        };
        for ((entry, _), (f, area)) in blueprint
            .foils
            .iter_mut()
            .zip(self.foils.iter().zip(&areas))
        {
            let mass = if total_area > 0.0 {
                self.sail_mass * area / total_area
            } else {
                0.0
            };
            let split = f
                .corners
                .clone()
                .map(|c| mass / 3.0 + self.split_rod_share * rod_mass(&c));
            if let Some(&bad) = split.iter().find(|m| !(**m > 0.0 && m.is_finite())) {
                return Err(build_error(
                    self,
                    BuildError::Invalid {
                        element: format!("foil '{}'", f.name),
                        field: "split masses",
                        must_be: "positive",
                        value: bad,
                    },
                ));
            }
            entry.mass = mass;
            entry.split_masses = Some(split);
        }
        Ok(())
    }
}

/// Chords already solved for on this thread (a crowd builds the same rods
/// thousands of times): `(length, sagitta)` as bits, and the chord.
const REMEMBERED_CHORDS: usize = 16;
thread_local! {
    static CHORDS: std::cell::RefCell<Vec<((u64, u64), f64)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// The chord that gives a rod of `length` the bow depth `sagitta` (solved
/// once per thread for each pair, then remembered: the same bits).
pub(crate) fn chord_for_sagitta(length: f64, sagitta: f64) -> f64 {
    let key = (length.to_bits(), sagitta.to_bits());
    if let Some(chord) = CHORDS.with_borrow(|c| c.iter().find(|(k, _)| *k == key).map(|e| e.1)) {
        return chord;
    }
    let chord = solve_chord_for_sagitta(length, sagitta);
    CHORDS.with_borrow_mut(|c| {
        if c.len() == REMEMBERED_CHORDS {
            c.remove(0);
        }
        c.push((key, chord));
    });
    chord
}

/// [`chord_for_sagitta`], solved.
fn solve_chord_for_sagitta(length: f64, sagitta: f64) -> f64 {
    use crate::structure::parabola::Parabola;
    // The depth falls monotonically as the chord grows to L: bisect, until
    // the midpoint is one of the ends (no later halving could move them).
    let (mut lo, mut hi) = (1e-6 * length, length);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if Parabola::bowed(length, mid).is_some_and(|p| p.b > sagitta) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A structure-builder error, named for the design.
fn build_error(design: &KiteDesign, e: BuildError) -> DesignError {
    DesignError {
        file: String::new(),
        position: None,
        element: Some(format!("design '{}'", design.name)),
        field: None,
        message: e.to_string(),
    }
}

/// An actuator's (`section`'s) cables with their gains and rest lengths,
/// each one's motor limited to the stroke (an error when the stroke would
/// shorten a cable to nothing).
fn actuator_plan(
    section: &str,
    stroke: f64,
    max_speed: f64,
    cables: &[(String, f64)],
    blueprint: &mut Blueprint,
) -> Result<SteeringPlan, DesignError> {
    let mut plan = SteeringPlan {
        cables: vec![],
        stroke,
    };
    for (name, gain) in cables {
        let index = blueprint
            .cables
            .iter()
            .position(|(c, _, _)| &c.name == name)
            .expect("checked");
        let (entry, _, params) = &mut blueprint.cables[index];
        let reach = gain.abs() * stroke;
        if reach >= params.rest_length {
            return Err(DesignError::in_field(
                section,
                "stroke",
                format!(
                    "a stroke of {reach} m would shorten cable '{name}' (rest {:.4} m) to nothing",
                    params.rest_length
                ),
            ));
        }
        entry.actuator = Some(MotorLimits {
            max_speed,
            min_length: params.rest_length - reach,
            max_length: params.rest_length + reach,
        });
        plan.cables.push((index, *gain, params.rest_length));
    }
    Ok(plan)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::parabola::Parabola;

    /// The bisection as it was: 200 halvings whatever happens.
    fn two_hundred_halvings(length: f64, sagitta: f64) -> f64 {
        let (mut lo, mut hi) = (1e-6 * length, length);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if Parabola::bowed(length, mid).is_some_and(|p| p.b > sagitta) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn the_chord_stops_halving_where_more_halvings_change_no_bit() {
        for (length, sagitta) in [
            (1.0, 0.05),
            (2.3, 0.2),
            (0.7, 0.3),
            (5.0, 1e-4),
            (1.0, 0.45),
        ] {
            let chord = solve_chord_for_sagitta(length, sagitta);
            assert_eq!(
                chord.to_bits(),
                two_hundred_halvings(length, sagitta).to_bits()
            );
            let bow = Parabola::bowed(length, chord).unwrap();
            assert!(
                (bow.b - sagitta).abs() < 1e-12 * length,
                "{length} {sagitta}"
            );
        }
    }

    #[test]
    fn a_remembered_chord_is_the_solved_one() {
        // More pairs than are remembered: the first ones are solved again.
        let pairs: Vec<(f64, f64)> = (0..2 * REMEMBERED_CHORDS)
            .map(|k| (1.0 + 0.1 * k as f64, 0.01 * (1 + k) as f64))
            .collect();
        for _ in 0..2 {
            for &(length, sagitta) in &pairs {
                assert_eq!(
                    chord_for_sagitta(length, sagitta).to_bits(),
                    solve_chord_for_sagitta(length, sagitta).to_bits()
                );
            }
        }
    }
}
