//! The ranges every number of a design must lie in: finite, and within what
//! the engine can compute (a 1e308 m rod or a 1e308 N/m spring overflows the
//! first step). Each error names the element, the field and the range.

use super::{DesignError, KiteDesign, Rest};
use crate::forces::bending::BendingLaw;

/// Longest length or farthest coordinate, m.
pub const MAX_LENGTH: f64 = 1e4;
/// Shortest rod, tether or cable rest length, m.
pub const MIN_LENGTH: f64 = 1e-3;
/// Heaviest part, kg.
pub const MAX_MASS: f64 = 1e4;
/// Lightest rod or point, kg.
pub const MIN_MASS: f64 = 1e-9;
/// Largest stiffness (N/m or N m/rad) or damping (N s/m).
pub const MAX_STIFFNESS: f64 = 1e9;
/// Smallest stiffness, N/m.
pub const MIN_STIFFNESS: f64 = 1e-6;
/// Most nodes per rod.
pub const MAX_NODES: usize = 1000;
/// Fastest motor or reel, m/s.
pub const MAX_SPEED: f64 = 1e3;
/// Largest launch angle, degrees (either sign).
pub const MAX_ANGLE: f64 = 360.0;
/// Longest wind ramp, s.
pub const MAX_RAMP: f64 = 3600.0;
/// Largest factor (steering gain, split share, fraction of a built length).
pub const MAX_FACTOR: f64 = 1e3;

/// `v` in `[lo, hi]` and finite, or an error naming `el` and `field`.
pub(crate) fn within(
    el: &str,
    field: &str,
    v: f64,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<(), DesignError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        return Ok(());
    }
    let sign = if lo > 0.0 {
        "positive and finite"
    } else if lo == 0.0 {
        "zero or positive and finite"
    } else {
        "finite"
    };
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(DesignError::in_field(
        el,
        field,
        format!(
            "must be {sign}, between {} and {}{unit}, got {v}",
            show(lo),
            show(hi)
        ),
    ))
}

/// A limit as people write it: `1e-9`, not `0.000000001`.
fn show(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Every coordinate of a point or direction within the length limit.
fn coordinates(el: &str, field: &str, v: &[f64; 3]) -> Result<(), DesignError> {
    for c in v {
        within(el, field, *c, (-MAX_LENGTH, MAX_LENGTH), "m")?;
    }
    Ok(())
}

fn nodes(el: &str, field: &str, n: usize) -> Result<(), DesignError> {
    if (3..=MAX_NODES).contains(&n) {
        return Ok(());
    }
    Err(DesignError::in_field(
        el,
        field,
        format!(
            "a rod needs between 3 and {MAX_NODES} nodes (it bends at its inner nodes), got {n}"
        ),
    ))
}

impl KiteDesign {
    /// Checks that every number of the design is finite and in its range.
    pub(crate) fn check_numbers(&self) -> Result<(), DesignError> {
        const LENGTH: (f64, f64) = (MIN_LENGTH, MAX_LENGTH);
        const MASS: (f64, f64) = (MIN_MASS, MAX_MASS);
        const STIFF: (f64, f64) = (MIN_STIFFNESS, MAX_STIFFNESS);
        const DAMP: (f64, f64) = (0.0, MAX_STIFFNESS);
        let design = format!("design '{}'", self.name);
        within(&design, "size", self.size, LENGTH, "m")?;
        if self.rods.iter().any(|r| r.nodes.is_none()) {
            nodes(&design, "nodes_per_rod", self.nodes_per_rod)?;
        }
        within(&design, "sail_mass", self.sail_mass, (0.0, MAX_MASS), "kg")?;
        within(
            &design,
            "split_rod_share",
            self.split_rod_share,
            (0.0, MAX_FACTOR),
            "",
        )?;
        for r in &self.rods {
            let el = format!("rod '{}'", r.name);
            if let Some(n) = r.nodes {
                nodes(&el, "nodes", n)?;
            }
            within(&el, "mass", r.mass, MASS, "kg")?;
            within(&el, "length", r.length, LENGTH, "m")?;
            within(&el, "stiffness", r.stiffness, STIFF, "N/m")?;
            within(&el, "damping", r.damping, DAMP, "N s/m")?;
            within(&el, "bending", r.bending, (0.0, MAX_STIFFNESS), "N m/rad")?;
            within(&el, "end_damping", r.end_damping, DAMP, "N s/m")?;
            within(
                &el,
                "node_radius",
                r.node_radius,
                (0.0, 0.5 * r.length),
                "m",
            )?;
            within(&el, "sagitta", r.sagitta, (0.0, 0.45 * r.length), "m")?;
            if let BendingLaw::Curvature { damping } = r.bending_law {
                within(&el, "bending_law", damping, DAMP, "N m s/rad")?;
            }
            coordinates(&el, "centre", &r.centre)?;
            coordinates(&el, "axis", &r.axis)?;
            coordinates(&el, "bow", &r.bow)?;
        }
        for p in &self.points {
            let el = format!("point '{}'", p.name);
            coordinates(&el, "position", &p.position)?;
            within(&el, "mass", p.mass, MASS, "kg")?;
            within(&el, "radius", p.radius, (0.0, MAX_LENGTH), "m")?;
        }
        for c in &self.cables {
            let el = format!("cable '{}'", c.name);
            within(&el, "stiffness", c.stiffness, STIFF, "N/m")?;
            within(&el, "damping", c.damping, DAMP, "N s/m")?;
            match c.rest {
                Rest::Metres(m) => within(&el, "rest", m, LENGTH, "m")?,
                Rest::OfBuilt(f) => within(&el, "rest", f, (1e-3, 10.0), "of the built length")?,
            }
            if let Some(b) = c.breaking_strength {
                within(
                    &el,
                    "breaking_strength",
                    b,
                    (MIN_STIFFNESS, MAX_STIFFNESS),
                    "N",
                )?;
            }
        }
        let t = &self.tether;
        for (field, v) in [
            ("length", t.length),
            ("min_length", t.min_length),
            ("max_length", t.max_length),
        ] {
            within("tether", field, v, LENGTH, "m")?;
        }
        within("tether", "stiffness", t.stiffness, STIFF, "N/m")?;
        within("tether", "damping", t.damping, DAMP, "N s/m")?;
        within(
            "tether",
            "segments",
            t.segments as f64,
            (1.0, crate::structure::blueprint::MAX_LINE_SEGMENTS as f64),
            "",
        )?;
        within(
            "tether",
            "line_density",
            t.line_density,
            (0.0, 10.0),
            "kg/m",
        )?;
        within("tether", "diameter", t.diameter, (0.0, 1.0), "m")?;
        within(
            "tether",
            "drag_coefficient",
            t.drag_coefficient,
            (0.0, 10.0),
            "",
        )?;
        if t.segments > 1 && t.line_density <= 0.0 {
            return Err(DesignError::in_field(
                "tether",
                "line_density",
                format!(
                    "must be positive when the line has {} segments (its points carry its mass), got {}",
                    t.segments, t.line_density
                ),
            ));
        }
        within(
            "tether",
            "reel_speed",
            t.reel_speed,
            (0.0, MAX_SPEED),
            "m/s",
        )?;
        let s = &self.steering;
        let depower = self
            .depower
            .as_ref()
            .map(|d| (d.stroke, d.max_speed, &d.cables));
        for (section, (stroke, max_speed, cables)) in
            std::iter::once(("steering", (s.stroke, s.max_speed, &s.cables)))
                .chain(depower.map(|d| ("depower", d)))
        {
            within(section, "stroke", stroke, (0.0, MAX_LENGTH), "m")?;
            within(section, "max_speed", max_speed, (0.0, MAX_SPEED), "m/s")?;
            for (name, gain) in cables {
                within(
                    section,
                    "cables",
                    *gain,
                    (-MAX_FACTOR, MAX_FACTOR),
                    &format!("(gain of '{name}')"),
                )?;
            }
        }
        let l = &self.launch;
        for (field, v) in [
            ("pitch_deg", l.pitch_deg),
            ("elevation_deg", l.elevation_deg),
            ("yaw_deg", l.yaw_deg),
        ] {
            within("launch", field, v, (-MAX_ANGLE, MAX_ANGLE), "degrees")?;
        }
        within("launch", "wind_ramp", l.wind_ramp, (0.0, MAX_RAMP), "s")
    }
}
