//! A bending rod as a chain of point masses (report Appendix A.0.3).
//!
//! The six parameters `N, M, L, C, D, K` give per-node constants:
//! mass `m = M / N`, segment rest length `l = L / (N - 1)`, segment stiffness
//! `c = C (N - 1)`, segment damping `d = D (N - 1)` and torsion stiffness
//! `k = K (N - 1)` (or the report's `K (N - 2)`, see [`TorsionScaling`]).
//! The report's end-to-end damper (zero stiffness, high damping between the
//! two end nodes) is an optional seventh parameter.

use crate::Vector3;
use crate::forces::bending::{BendingLaw, TorsionScaling};
use crate::structure::parabola::Parabola;
use std::fmt;

/// The parameters of a rod, as a design states them.
#[derive(Clone, Debug, PartialEq)]
pub struct RodSpec {
    /// Number of nodes `N >= 3`.
    pub nodes: usize,
    /// Total mass `M`, kg.
    pub mass: f64,
    /// Rest length along the rod `L`, m.
    pub length: f64,
    /// Axial stiffness `C`, N/m (of the whole rod).
    pub stiffness: f64,
    /// Axial damping `D`, N s/m (of the whole rod).
    pub damping: f64,
    /// Bending stiffness `K`, N m / rad.
    pub bending: f64,
    /// How the per-triple torsion stiffness follows from `K`.
    pub torsion_scaling: TorsionScaling,
    /// Which bending law the triples use.
    pub bending_law: BendingLaw,
    /// Damping of the report's end-to-end damper, N s/m (0 for none).
    pub end_damping: f64,
    /// Radius of the node spheres, m (for contacts).
    pub node_radius: f64,
}

impl RodSpec {
    /// A rod with the six report parameters and defaults for the rest.
    pub fn new(
        nodes: usize,
        mass: f64,
        length: f64,
        stiffness: f64,
        damping: f64,
        bending: f64,
    ) -> Self {
        RodSpec {
            nodes,
            mass,
            length,
            stiffness,
            damping,
            bending,
            torsion_scaling: TorsionScaling::default(),
            bending_law: BendingLaw::default(),
            end_damping: 0.0,
            node_radius: 0.01,
        }
    }

    /// Checks the parameters; `name` is used in the error.
    pub fn validate(&self, name: &str) -> Result<(), RodError> {
        if self.nodes < 3 {
            return Err(RodError::TooFewNodes {
                rod: name.to_owned(),
                nodes: self.nodes,
            });
        }
        let positive = [
            ("mass M", self.mass),
            ("length L", self.length),
            ("stiffness C", self.stiffness),
        ];
        for (field, value) in positive {
            if !(value > 0.0 && value.is_finite()) {
                return Err(RodError::NotPositive {
                    rod: name.to_owned(),
                    field,
                    value,
                });
            }
        }
        let bending_damping = match self.bending_law {
            BendingLaw::Curvature { damping } => damping,
            BendingLaw::ReportTorsion => 0.0,
        };
        let non_negative = [
            ("damping D", self.damping),
            ("bending stiffness K", self.bending),
            ("bending damping", bending_damping),
            ("end damping", self.end_damping),
            ("node radius", self.node_radius),
        ];
        for (field, value) in non_negative {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(RodError::Negative {
                    rod: name.to_owned(),
                    field,
                    value,
                });
            }
        }
        Ok(())
    }

    /// The per-node constants of this rod.
    pub fn constants(&self) -> RodConstants {
        let n = self.nodes as f64;
        let (law, bending_damping) = match self.bending_law {
            BendingLaw::ReportTorsion => (BendingLaw::ReportTorsion, 0.0),
            BendingLaw::Curvature { damping } => (self.bending_law, damping * (n - 1.0)),
        };
        RodConstants {
            node_mass: self.mass / n,
            segment_length: self.length / (n - 1.0),
            segment_stiffness: self.stiffness * (n - 1.0),
            segment_damping: self.damping * (n - 1.0),
            torsion_stiffness: self.torsion_scaling.per_triple(self.bending, self.nodes),
            torsion_damping: bending_damping,
            law,
            end_damping: self.end_damping,
        }
    }

    /// Node positions for this rod placed as `placement` says; `None` if the
    /// chord is not in `(0, L]` or the length is not finite.
    pub fn node_positions(&self, placement: &RodPlacement) -> Option<Vec<Vector3>> {
        let chord = placement.chord.unwrap_or(self.length).min(self.length);
        let parabola = Parabola::bowed(self.length, chord)?;
        Some(
            parabola
                .nodes(self.length, self.nodes)
                .into_iter()
                .map(|(x, y)| placement.centre + placement.axis * x - placement.bow * y)
                .collect(),
        )
    }

    /// Index pair and weight of the point at `fraction` (0 at node 0, 1 at the
    /// last node) of the rest length: the point is `(1 - w) x_i + w x_{i+1}`.
    pub fn point_at(&self, fraction: f64) -> (usize, usize, f64) {
        let s = fraction.clamp(0.0, 1.0) * (self.nodes.max(2) as f64 - 1.0);
        let i = (s.floor() as usize).min(self.nodes.max(2) - 2);
        let w = s - i as f64;
        (i, i + 1, w)
    }
}

/// Where a rod goes: the midpoint of its chord, the chord's direction from
/// node 0 to the last node, the direction the middle bulges toward, and the
/// chord length (`None` for a straight rod).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodPlacement {
    /// Midpoint of the chord between the end nodes, m.
    pub centre: Vector3,
    /// Unit vector from node 0 toward the last node.
    pub axis: Vector3,
    /// Unit vector, perpendicular to `axis`, toward which the middle bows.
    pub bow: Vector3,
    /// Distance between the end nodes, m; `None` for straight.
    pub chord: Option<f64>,
}

/// The per-node constants a rod of given parameters uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodConstants {
    /// Mass of each node `m = M / N`, kg.
    pub node_mass: f64,
    /// Rest length of each segment `l = L / (N - 1)`, m.
    pub segment_length: f64,
    /// Stiffness of each segment `c = C (N - 1)`, N/m.
    pub segment_stiffness: f64,
    /// Damping of each segment `d = D (N - 1)`, N s/m.
    pub segment_damping: f64,
    /// Torsion stiffness of each triple, N m / rad.
    pub torsion_stiffness: f64,
    /// Bending damping of each triple `g = G (N - 1)`, N m s / rad (curvature law).
    pub torsion_damping: f64,
    /// The bending law.
    pub law: BendingLaw,
    /// End-to-end damper, N s/m.
    pub end_damping: f64,
}

/// What is wrong with a rod's parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum RodError {
    /// Fewer than three nodes: no triple, so no bending.
    TooFewNodes {
        /// The rod's name.
        rod: String,
        /// The node count given.
        nodes: usize,
    },
    /// A parameter that must be positive and finite is not.
    NotPositive {
        /// The rod's name.
        rod: String,
        /// Which parameter.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A parameter that must be zero or positive and finite is not.
    Negative {
        /// The rod's name.
        rod: String,
        /// Which parameter.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

impl RodError {
    /// What is wrong, without the rod's name.
    pub fn detail(&self) -> String {
        match self {
            RodError::TooFewNodes { nodes, .. } => {
                format!("N = {nodes} nodes, but a rod needs N >= 3 to bend")
            }
            RodError::NotPositive { field, value, .. } => {
                format!("{field} must be positive and finite, got {value}")
            }
            RodError::Negative { field, value, .. } => {
                format!("{field} must be zero or positive and finite, got {value}")
            }
        }
    }
}

impl fmt::Display for RodError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (RodError::TooFewNodes { rod, .. }
        | RodError::NotPositive { rod, .. }
        | RodError::Negative { rod, .. }) = self;
        write!(f, "rod '{rod}': {}", self.detail())
    }
}

impl std::error::Error for RodError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_node_constants_follow_the_report() {
        let mut spec = RodSpec::new(10, 0.35, 5.8, 20000.0, 2.0, 600.0);
        let c = spec.constants();
        assert!((c.node_mass - 0.035).abs() < 1e-15);
        assert!((c.segment_length - 5.8 / 9.0).abs() < 1e-15);
        assert_eq!(c.segment_stiffness, 180000.0);
        assert_eq!(c.segment_damping, 18.0);
        assert_eq!(c.torsion_stiffness, 5400.0);
        spec.torsion_scaling = TorsionScaling::Report;
        assert_eq!(spec.constants().torsion_stiffness, 4800.0);
    }

    #[test]
    fn validation_names_the_rod_and_field() {
        let spec = RodSpec::new(2, 0.35, 5.8, 20000.0, 2.0, 600.0);
        let e = spec.validate("spine").unwrap_err();
        assert_eq!(
            e,
            RodError::TooFewNodes {
                rod: "spine".into(),
                nodes: 2
            }
        );
        assert!(e.to_string().contains("spine") && e.to_string().contains("N >= 3"));
        for (spec, field) in [
            (RodSpec::new(5, 0.0, 1.0, 1.0, 0.0, 0.0), "mass M"),
            (RodSpec::new(5, 1.0, -1.0, 1.0, 0.0, 0.0), "length L"),
            (RodSpec::new(5, 1.0, 1.0, f64::NAN, 0.0, 0.0), "stiffness C"),
        ] {
            match spec.validate("spar") {
                Err(RodError::NotPositive { rod, field: f, .. }) => {
                    assert_eq!(rod, "spar");
                    assert_eq!(f, field);
                }
                other => panic!("expected NotPositive for {field}, got {other:?}"),
            }
        }
        let negative_bend = RodSpec::new(5, 1.0, 1.0, 1.0, 0.0, -3.0);
        assert!(matches!(
            negative_bend.validate("x"),
            Err(RodError::Negative {
                field: "bending stiffness K",
                ..
            })
        ));
        assert!(
            RodSpec::new(3, 1.0, 1.0, 1.0, 0.0, 0.0)
                .validate("ok")
                .is_ok()
        );
    }

    #[test]
    fn placement_puts_the_chord_and_bow_where_asked() {
        let spec = RodSpec::new(11, 1.0, 5.0, 1.0, 0.0, 0.0);
        let placement = RodPlacement {
            centre: Vector3::new(1.0, 2.0, 3.0),
            axis: Vector3::z(),
            bow: Vector3::x(),
            chord: Some(4.6),
        };
        let x = spec.node_positions(&placement).unwrap();
        assert!(((x[10] - x[0]).norm() - 4.6).abs() < 1e-9);
        assert!(((x[10] + x[0]) / 2.0 - placement.centre).norm() < 1e-9);
        // The middle node bulges toward +x, by the sagitta.
        let sagitta = Parabola::bowed(5.0, 4.6).unwrap().b;
        assert!((x[5] - placement.centre - Vector3::x() * sagitta).norm() < 1e-9);
    }

    #[test]
    fn points_along_the_rod_by_fraction() {
        let spec = RodSpec::new(5, 1.0, 4.0, 1.0, 0.0, 0.0);
        assert_eq!(spec.point_at(0.0), (0, 1, 0.0));
        assert_eq!(spec.point_at(1.0), (3, 4, 1.0));
        let (i, j, w) = spec.point_at(0.6);
        assert_eq!((i, j), (2, 3));
        assert!((w - 0.4).abs() < 1e-12);
    }
}
