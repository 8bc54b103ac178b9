//! Kite designs as data: what a `.kite.ron` file says, read and checked.
//!
//! A [`KiteDesign`] describes a kite in its own frame and independently of
//! the rods' resolution: every point that attaches to a rod is a fraction of
//! that rod's length ([`At::Rod`]), so the same file means the same kite at
//! any number of nodes. The kite frame has axes `(s, p, n)`: `s` from tail to
//! nose along the spine, `p` toward the right wing tip (as seen from the
//! anchor facing downwind), `n` the windward normal of the sail.
//!
//! - [`parse`](KiteDesign::from_ron): RON text to a checked design, or a
//!   [`DesignError`] naming the file, line, element and field;
//! - [`build`](KiteDesign::build): a design placed in the world at a
//!   [`KitePose`] becomes a [`KiteBlueprint`] (a [`crate::structure::blueprint::Blueprint`]
//!   plus the kite's steering and the roles of its parts);
//! - [`scaled_to`](KiteDesign::scaled_to): the report's size scaling (section 3.2.1).

mod build;
mod error;
pub mod limits;
mod locate;
mod parse;
mod pose;
mod scale;

pub use build::{KiteBlueprint, SteeringPlan};
pub use error::DesignError;
pub use pose::KitePose;

use crate::forces::bending::{BendingLaw, TorsionScaling};
use serde::{Deserialize, Serialize};

/// A point of the kite: a free point by name, or a fraction of a rod's
/// length from its node 0 (the spine's nose, the spar's right tip).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum At {
    /// The free point with this name.
    Point(String),
    /// The point at this fraction of the named rod's length.
    Rod(String, f64),
}

/// How a cable's rest length is given.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Rest {
    /// In metres.
    Metres(f64),
    /// As a fraction of the distance between its ends as built.
    OfBuilt(f64),
}

/// A whole kite: rods, free points, cables, sails, bridle, tether, steering
/// and the launch attitude.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KiteDesign {
    /// The design's name.
    pub name: String,
    /// The kite's size: the length of its spine rod, m (what the size study varies).
    pub size: f64,
    /// Nodes per rod unless a rod says otherwise.
    pub nodes_per_rod: usize,
    /// The lengthwise rod (node 0 at the nose); its length is `size`.
    pub spine: String,
    /// The crosswise rod (node 0 at the right wing tip).
    pub spar: String,
    /// The rods.
    pub rods: Vec<RodDesign>,
    /// Free point masses (the bridle point).
    #[serde(default)]
    pub points: Vec<PointDesign>,
    /// Tension-only cables, bridle legs included.
    pub cables: Vec<CableDesign>,
    /// Triangular sails.
    pub foils: Vec<FoilDesign>,
    /// The sails' lift and drag coefficients: `Report` (the report's, the
    /// default) or `FlatPlate` (a low-aspect-ratio plate that stalls); a
    /// sail may name its own.
    #[serde(default)]
    pub foil_model: crate::forces::foil::FoilModel,
    /// Sail mass, kg, spread over the foils by area (a third of each foil's at each corner).
    #[serde(default)]
    pub sail_mass: f64,
    /// Share of a rod's mass that a foil corner on that rod adds to the
    /// foil's split masses (with the corner's sail mass). Fixed by the design,
    /// so the aerodynamic split does not change with N.
    #[serde(default = "default_rod_share")]
    pub split_rod_share: f64,
    /// The tether from the ground anchor.
    pub tether: TetherDesign,
    /// Which cables the steering actuator drives.
    pub steering: SteeringDesign,
    /// Which cables the depower actuator drives, if the kite has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depower: Option<DepowerDesign>,
    /// The attitude the kite is launched in.
    pub launch: LaunchDesign,
}

fn default_rod_share() -> f64 {
    0.1
}

/// A bending rod, placed in the kite frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RodDesign {
    /// Unique name.
    pub name: String,
    /// Nodes, overriding the design's `nodes_per_rod`.
    #[serde(default)]
    pub nodes: Option<usize>,
    /// Total mass `M`, kg (derived when `tube` is given).
    #[serde(default)]
    pub mass: f64,
    /// Rest length `L`, m.
    pub length: f64,
    /// Axial stiffness `C`, N/m (derived when `tube` is given).
    #[serde(default)]
    pub stiffness: f64,
    /// Axial damping `D`, N s/m.
    pub damping: f64,
    /// Bending stiffness `K`, N m/rad (derived when `tube` is given).
    #[serde(default)]
    pub bending: f64,
    /// The rod as a tube of a material, instead of `mass`, `stiffness` and
    /// `bending`: loading the design derives them (`M = rho A L`,
    /// `C = E A / L`, `K = E I / L`; see [`crate::structure::material`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tube: Option<crate::structure::material::Tube>,
    /// The report's end-to-end damper, N s/m.
    #[serde(default)]
    pub end_damping: f64,
    /// Radius of the node spheres, m.
    pub node_radius: f64,
    /// Midpoint of the chord between its end nodes, kite frame `(s, p, n)`, m.
    pub centre: [f64; 3],
    /// Direction from node 0 to the last node, kite frame.
    pub axis: [f64; 3],
    /// Direction the middle bows toward, kite frame.
    pub bow: [f64; 3],
    /// Depth of the bow as built, m (0 for straight).
    #[serde(default)]
    pub sagitta: f64,
    /// How the per-triple torsion stiffness follows from `K`.
    #[serde(default)]
    pub torsion_scaling: TorsionScaling,
    /// The bending law.
    #[serde(default)]
    pub bending_law: BendingLaw,
}

/// A free point mass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointDesign {
    /// Unique name.
    pub name: String,
    /// Position, kite frame, m.
    pub position: [f64; 3],
    /// Mass, kg.
    pub mass: f64,
    /// Sphere radius, m.
    #[serde(default)]
    pub radius: f64,
}

/// A tension-only cable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableDesign {
    /// Unique name.
    pub name: String,
    /// First end.
    pub a: At,
    /// Second end.
    pub b: At,
    /// Rest length.
    pub rest: Rest,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
    /// The tension that breaks it, N (the telemetry's margins then carry
    /// its tension against it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breaking_strength: Option<f64>,
}

/// A triangular sail.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FoilDesign {
    /// Unique name.
    pub name: String,
    /// Its three corners.
    pub corners: [At; 3],
    /// Its own lift and drag coefficients, overriding the design's
    /// `foil_model` (a draggier tail sail on a kite of flat plates, say).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<crate::forces::foil::FoilModel>,
}

/// The tether from a ground anchor to the kite.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TetherDesign {
    /// The point of the kite it holds (the bridle point).
    pub end: At,
    /// Paid-out length at launch, m.
    pub length: f64,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
    /// Fastest reel speed, m/s.
    #[serde(default)]
    pub reel_speed: f64,
    /// Shortest length the reel allows, m.
    pub min_length: f64,
    /// Longest length the reel allows, m.
    pub max_length: f64,
    /// Straight segments of the line (1: a massless spring; more: a chain
    /// whose points carry the line's mass, sag, drag and collide).
    #[serde(default = "one_segment")]
    pub segments: usize,
    /// Mass per metre of line, kg/m (needed with more than one segment).
    #[serde(default)]
    pub line_density: f64,
    /// Line diameter for its drag, m (0: no drag).
    #[serde(default)]
    pub diameter: f64,
    /// Cross-flow drag coefficient of the line.
    #[serde(default = "line_drag_coefficient")]
    pub drag_coefficient: f64,
}

fn one_segment() -> usize {
    1
}

fn line_drag_coefficient() -> f64 {
    crate::forces::line::LineDrag::NONE.drag_coefficient
}

/// The steering actuator: a steering input `u` in `[-1, 1]` sets each driven
/// cable's target rest length to `rest + gain * u * stroke`, reached at
/// `max_speed`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringDesign {
    /// Change of rest length at full input and gain 1, m.
    pub stroke: f64,
    /// Motor speed, m/s.
    pub max_speed: f64,
    /// Driven cables and their gains (sign: which way each cable moves for `u > 0`).
    pub cables: Vec<(String, f64)>,
}

/// The depower actuator: a depower input `d` in `[0, 1]` sets each driven
/// cable's target rest length to `rest + gain * d * stroke`, reached at
/// `max_speed` (a bridle leg let out, say, so the sails meet the wind at a
/// smaller angle). A cable is driven by the steering or by the depower,
/// not by both.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepowerDesign {
    /// Change of rest length at full depower and gain 1, m.
    pub stroke: f64,
    /// Motor speed, m/s.
    pub max_speed: f64,
    /// Driven cables and their gains (sign: which way each cable moves as
    /// `d` grows).
    pub cables: Vec<(String, f64)>,
}

/// The attitude a kite is launched in (wind along the kite's downwind direction).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaunchDesign {
    /// Angle of the spine above the horizontal, nose up, degrees.
    pub pitch_deg: f64,
    /// Elevation of the tether end seen from the anchor, degrees.
    pub elevation_deg: f64,
    /// Turn of the whole kite about the vertical through the anchor, degrees
    /// (positive to the right as seen from the anchor facing downwind).
    #[serde(default)]
    pub yaw_deg: f64,
    /// Seconds over which the wind should rise from zero at launch.
    #[serde(default)]
    pub wind_ramp: f64,
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::Vector3;

    pub(crate) const REFERENCE: &str = include_str!("../../../../assets/kites/reference.kite.ron");

    pub(crate) fn reference() -> KiteDesign {
        KiteDesign::from_ron(REFERENCE, "reference.kite.ron")
            .expect("the reference design is valid")
    }

    /// The reference design, for tests that change one thing in it.
    pub(crate) fn small_design() -> KiteDesign {
        reference()
    }

    fn launched(d: &KiteDesign) -> KiteBlueprint {
        let pose = KitePose::launch(d, Vector3::zeros(), Vector3::x());
        d.build(&pose, Vector3::zeros()).expect("builds")
    }

    #[test]
    fn reference_kite_weighs_1_2_kg_at_any_n() {
        for n in [3, 10, 20, 40] {
            let kite = launched(&reference().with_nodes(n));
            assert!((kite.blueprint.total_mass() - 1.2).abs() < 1e-12, "N = {n}");
            assert_eq!(kite.blueprint.rods[kite.spine].0.spec.length, 5.8);
            assert_eq!(kite.steering.cables.len(), 4);
        }
    }

    #[test]
    fn attachments_by_fraction_mean_the_same_point_at_any_n() {
        // Straight rods, so every N puts a fraction at the same place.
        let mut d = reference();
        for r in &mut d.rods {
            r.sagitta = 0.0;
        }
        let at = |n: usize| {
            let k = launched(&d.with_nodes(n));
            let bp = &k.blueprint;
            bp.cables
                .iter()
                .flat_map(|(_, ends, _)| ends.iter().map(|e| bp.position(e)))
                .collect::<Vec<_>>()
        };
        let coarse = at(10);
        for n in [4, 13, 40] {
            for (a, b) in coarse.iter().zip(at(n)) {
                assert!((a - b).norm() < 1e-12, "N = {n}");
            }
        }
    }

    #[test]
    fn sagitta_gives_that_bow_depth() {
        let d = reference();
        let k = launched(&d.with_nodes(41));
        let (_, nodes) = &k.blueprint.rods[k.spar];
        let chord_mid = (nodes[0] + nodes[40]) / 2.0;
        let depth = (nodes[20] - chord_mid).norm();
        assert!((depth - 0.35).abs() < 1e-9, "depth {depth}");
    }

    #[test]
    fn size_scaling_follows_section_3_2_1() {
        let d = reference();
        let half = d.scaled_to(2.9);
        assert_eq!(half.size, 2.9);
        let f = 0.5;
        for (a, b) in d.rods.iter().zip(&half.rods) {
            assert!((b.length - a.length * f).abs() < 1e-12);
            assert!((b.stiffness - a.stiffness / f).abs() < 1e-9);
            assert!((b.damping - a.damping / f).abs() < 1e-12);
            assert!((b.end_damping - a.end_damping / f).abs() < 1e-12);
            assert!((b.bending - a.bending * f).abs() < 1e-12);
            assert_eq!(b.mass, a.mass);
        }
        for (a, b) in d.cables.iter().zip(&half.cables) {
            assert!((b.stiffness - a.stiffness / f).abs() < 1e-9);
            assert!((b.damping - a.damping / f).abs() < 1e-12);
            match (a.rest, b.rest) {
                (Rest::Metres(x), Rest::Metres(y)) => assert!((y - x * f).abs() < 1e-12),
                _ => panic!("reference cables are in metres"),
            }
        }
        // Same geometry: every built point at half the distance from the origin.
        let pose = KitePose {
            origin: Vector3::zeros(),
            s: Vector3::x(),
            p: Vector3::z(),
            n: -Vector3::y(),
        };
        let full = d.build(&pose, Vector3::zeros()).unwrap();
        let small = half.build(&pose, Vector3::zeros()).unwrap();
        for ((_, a), (_, b)) in full.blueprint.rods.iter().zip(&small.blueprint.rods) {
            for (x, y) in a.iter().zip(b) {
                assert!((x * f - y).norm() < 1e-9);
            }
        }
        assert!((small.blueprint.total_mass() - 1.2).abs() < 1e-12);
        // Scaling back gives the original.
        let back = half.scaled_to(5.8);
        assert!((back.rods[0].stiffness - d.rods[0].stiffness).abs() < 1e-9);
    }

    #[test]
    fn the_design_round_trips_through_ron() {
        let d = reference();
        let again = KiteDesign::from_ron(&d.to_ron(), "written").unwrap();
        assert_eq!(d, again);
    }

    /// A sail that names its own model gets it; the others keep the
    /// design's, and the file round-trips.
    #[test]
    fn a_sail_may_name_its_own_model() {
        use crate::forces::foil::FoilModel;
        let text = edited(
            r#"Rod("spine", 0.4444444444444444))),
    ],"#,
            r#"Rod("spine", 0.4444444444444444)), model: Some(FlatPlate)),
    ],"#,
        );
        let d = KiteDesign::from_ron(&text, "tail.kite.ron").unwrap();
        let models: Vec<(String, FoilModel)> = launched(&d)
            .blueprint
            .foils
            .iter()
            .map(|(f, _)| (f.name.clone(), f.model))
            .collect();
        for (name, model) in &models {
            let own = if name == "rear-left" {
                FoilModel::FlatPlate
            } else {
                FoilModel::Report
            };
            assert_eq!(*model, own, "{models:?}");
        }
        assert_eq!(KiteDesign::from_ron(&d.to_ron(), "written").unwrap(), d);
    }

    /// The reference text with `from` replaced by `to` (which must occur once).
    fn edited(from: &str, to: &str) -> String {
        assert_eq!(REFERENCE.matches(from).count(), 1, "{from}");
        REFERENCE.replace(from, to)
    }

    fn error_of(text: &str) -> DesignError {
        KiteDesign::from_ron(text, "bad.kite.ron").expect_err("must be refused")
    }

    fn line_of(text: &str, needle: &str) -> usize {
        text[..text.find(needle).unwrap()].matches('\n').count() + 1
    }

    #[test]
    fn bad_designs_get_errors_naming_file_line_and_field() {
        // Syntax error: the parser's own position.
        let text = edited("sail_mass: 0.4,", "sail_mass: 0.4,,");
        let e = error_of(&text);
        assert_eq!(e.file, "bad.kite.ron", "{e}");
        assert_eq!(
            e.position.map(|p| p.0),
            Some(line_of(&text, "sail_mass")),
            "{e}"
        );

        // Unknown node.
        let text = edited(
            "b: Rod(\"spine\", 0.5555555555555556)",
            "b: Rod(\"keel\", 0.5)",
        );
        let e = error_of(&text);
        assert_eq!(e.element.as_deref(), Some("cable 'bridle-rear'"));
        assert_eq!(e.field.as_deref(), Some("b"));
        assert!(e.message.contains("keel"), "{e}");
        assert_eq!(
            e.position.map(|p| p.0),
            Some(line_of(&text, "\"bridle-rear\""))
        );

        // Rod with N < 3.
        let text = edited(
            "name: \"spar\",",
            "name: \"spar\",\n            nodes: Some(2),",
        );
        let e = error_of(&text);
        assert_eq!(e.element.as_deref(), Some("rod 'spar'"));
        assert_eq!(e.field.as_deref(), Some("nodes"));
        assert_eq!(
            e.position.map(|p| p.0),
            Some(line_of(&text, "nodes: Some(2)"))
        );
        let e = error_of(&edited("nodes_per_rod: 10", "nodes_per_rod: 1"));
        assert_eq!(e.field.as_deref(), Some("nodes_per_rod"));

        // Zero or negative mass or length.
        let text = edited(
            "mass: 0.35,\n            length: 5.0",
            "mass: -0.35,\n            length: 5.0",
        );
        let e = error_of(&text);
        assert_eq!(e.element.as_deref(), Some("rod 'spar'"));
        assert_eq!(e.field.as_deref(), Some("mass"));
        assert_eq!(e.position.map(|p| p.0), Some(line_of(&text, "mass: -0.35")));
        let text = edited("length: 5.8,", "length: 0.0,");
        let e = error_of(&text);
        assert_eq!(
            (e.element.as_deref(), e.field.as_deref()),
            (Some("rod 'spine'"), Some("length"))
        );
        assert_eq!(e.position.map(|p| p.0), Some(line_of(&text, "length: 0.0")));

        // Foil with a repeated node.
        let text = edited(
            "corners: (Rod(\"spine\", 0.0), Rod(\"spar\", 0.0),",
            "corners: (Rod(\"spine\", 0.0), Rod(\"spine\", 0.0),",
        );
        let e = error_of(&text);
        assert_eq!(e.element.as_deref(), Some("foil 'front-right'"));
        assert_eq!(e.field.as_deref(), Some("corners"));
        assert_eq!(
            e.position.map(|p| p.0),
            Some(line_of(&text, "\"front-right\""))
        );

        // Actuator on a missing cable.
        let text = edited("(\"left-tail\", 1.0)", "(\"left-trail\", 1.0)");
        let e = error_of(&text);
        assert_eq!(e.element.as_deref(), Some("steering"));
        assert!(e.message.contains("left-trail"), "{e}");
        assert_eq!(
            e.position.map(|p| p.0),
            Some(line_of(&text, "cables: [\n            (\"tail-right\""))
        );

        // Zero mass: named by its rod and field, as NaN is.
        for bad in ["0.0", "NaN"] {
            let e = error_of(&REFERENCE.replace("mass: 0.35,", &format!("mass: {bad},")));
            assert_eq!(e.element.as_deref(), Some("rod 'spine'"), "{e}");
            assert_eq!(e.field.as_deref(), Some("mass"), "{e}");
            assert!(e.message.contains("positive and finite"), "{e}");
            let value: f64 = bad.parse().unwrap();
            assert!(e.message.contains(&format!("got {value}")), "{e}");
        }

        // The message says all of it.
        let shown = error_of(&edited("length: 5.8,", "length: -1.0,")).to_string();
        assert!(shown.starts_with("bad.kite.ron:"), "{shown}");
        assert!(
            shown.contains("rod 'spine'") && shown.contains("`length`"),
            "{shown}"
        );

        // Unknown field (a typo) is a parse error with a position.
        let e = error_of(&edited("sail_mass: 0.4,", "sail_mas: 0.4,"));
        assert!(e.message.contains("sail_mas"), "{e}");
        assert!(e.position.is_some());
    }
}
