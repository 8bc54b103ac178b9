//! A named description of a structure (particles, rods, cables, foils,
//! tethers) that is checked as a whole before anything is simulated.
//!
//! [`StructureBuilder`] collects elements by name; [`StructureBuilder::build`]
//! validates them and resolves every name into indices, giving a
//! [`Blueprint`] that the Bevy plugin spawns. Every error names the element
//! and what is wrong with it.

use crate::Vector3;
use crate::forces::foil::triangle_area;
use crate::forces::spring::SpringParams;
use crate::structure::motor::MotorLimits;
use crate::structure::rod::{RodError, RodPlacement, RodSpec};
use std::collections::HashMap;
use std::fmt;

/// A point of a structure, by name: a free particle, or a position along a
/// rod as a fraction of its length from node 0 (0 and 1 are its end nodes).
#[derive(Clone, Debug, PartialEq)]
pub enum PointRef {
    /// The free particle with this name.
    Particle(String),
    /// The point at `fraction` of the named rod's length.
    OnRod {
        /// Rod name.
        rod: String,
        /// Fraction of its length from node 0, in `[0, 1]`.
        fraction: f64,
    },
}

impl PointRef {
    /// The free particle `name`.
    pub fn particle(name: &str) -> Self {
        PointRef::Particle(name.to_owned())
    }
    /// The point at `fraction` along rod `rod`.
    pub fn on_rod(rod: &str, fraction: f64) -> Self {
        PointRef::OnRod {
            rod: rod.to_owned(),
            fraction,
        }
    }
}

impl fmt::Display for PointRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PointRef::Particle(n) => write!(f, "'{n}'"),
            PointRef::OnRod { rod, fraction } => write!(f, "'{rod}' at {fraction}"),
        }
    }
}

/// How a cable's rest length is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RestLength {
    /// In metres.
    Metres(f64),
    /// As a fraction of the distance between its ends as built (below 1 for a pretensioned cable).
    OfBuiltLength(f64),
}

/// A free point mass.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleEntry {
    /// Unique name.
    pub name: String,
    /// Position, m.
    pub position: Vector3,
    /// Mass, kg.
    pub mass: f64,
    /// Sphere radius for contacts, m.
    pub radius: f64,
}

/// A rod and where it is built.
#[derive(Clone, Debug, PartialEq)]
pub struct RodEntry {
    /// Unique name.
    pub name: String,
    /// Its parameters.
    pub spec: RodSpec,
    /// Its placement.
    pub placement: RodPlacement,
}

/// A tension-only cable, optionally driven by a length motor.
#[derive(Clone, Debug, PartialEq)]
pub struct CableEntry {
    /// Unique name.
    pub name: String,
    /// First end.
    pub a: PointRef,
    /// Second end.
    pub b: PointRef,
    /// Rest length.
    pub rest: RestLength,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
    /// A motor that may change its rest length.
    pub actuator: Option<MotorLimits>,
}

/// A triangular foil on three points.
#[derive(Clone, Debug, PartialEq)]
pub struct FoilEntry {
    /// Unique name.
    pub name: String,
    /// Its three corners.
    pub corners: [PointRef; 3],
    /// Masses used to split its force onto the corners, kg; `None` uses the
    /// interpolated particle masses (which change with a rod's N).
    pub split_masses: Option<[f64; 3]>,
    /// Mass of the sail itself, kg, added a third to each corner (shared
    /// between the two nodes of a corner that sits between rod nodes).
    pub mass: f64,
    /// Its lift and drag coefficients.
    pub model: crate::forces::foil::FoilModel,
}

/// A tension-only tether from a fixed ground anchor to a point of the structure.
#[derive(Clone, Debug, PartialEq)]
pub struct TetherEntry {
    /// Unique name.
    pub name: String,
    /// The fixed anchor, m.
    pub anchor: Vector3,
    /// The point it holds.
    pub end: PointRef,
    /// Spring of the tether (its rest length is the paid-out length).
    pub spring: SpringParams,
    /// Reel speed and length limits.
    pub reel: MotorLimits,
    /// The line itself: segments, mass and drag.
    pub line: LineSpec,
}

/// A tether's line: one massless straight segment (the default), or a chain
/// of `segments` whose `segments - 1` inner points carry the line's mass
/// (so it sags), with cross-flow drag on every segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineSpec {
    /// Straight segments, at least 1.
    pub segments: usize,
    /// Mass per metre of line, kg/m (needed when `segments > 1`).
    pub density: f64,
    /// Diameter and drag coefficient (the inner points' contact radius is
    /// half the diameter).
    pub drag: crate::forces::line::LineDrag,
}

impl LineSpec {
    /// One massless, dragless segment: the line as a spring.
    pub const STRAIGHT: LineSpec = LineSpec {
        segments: 1,
        density: 0.0,
        drag: crate::forces::line::LineDrag::NONE,
    };
}

impl Default for LineSpec {
    fn default() -> Self {
        LineSpec::STRAIGHT
    }
}

/// A tether of a blueprint: its entry, its resolved end and the particles
/// its line runs through (indices into [`Blueprint::particles`], from the
/// anchor's side).
#[derive(Clone, Debug, PartialEq)]
pub struct BlueprintTether {
    /// As given.
    pub entry: TetherEntry,
    /// The point it holds.
    pub end: BlueprintPoint,
    /// The inner points of its line (empty for a single segment).
    pub via: Vec<usize>,
}

/// A resolved point: a particle index, or a rod index and fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BlueprintPoint {
    /// Index into [`Blueprint::particles`].
    Particle(usize),
    /// Index into [`Blueprint::rods`] and a fraction of its length.
    OnRod {
        /// Rod index.
        rod: usize,
        /// Fraction of its length.
        fraction: f64,
    },
}

/// A validated structure: free particles, rods (each with node positions),
/// and elements whose ends are indices.
#[derive(Clone, Debug, PartialEq)]
pub struct Blueprint {
    /// Structure name.
    pub name: String,
    /// Free particles.
    pub particles: Vec<ParticleEntry>,
    /// Rods and their initial node positions.
    pub rods: Vec<(RodEntry, Vec<Vector3>)>,
    /// Cables with resolved ends and rest length in metres.
    pub cables: Vec<(CableEntry, [BlueprintPoint; 2], SpringParams)>,
    /// Foils with resolved corners.
    pub foils: Vec<(FoilEntry, [BlueprintPoint; 3])>,
    /// Tethers with resolved ends.
    pub tethers: Vec<BlueprintTether>,
}

impl Blueprint {
    /// Position of a resolved point as built.
    pub fn position(&self, p: &BlueprintPoint) -> Vector3 {
        match *p {
            BlueprintPoint::Particle(i) => self.particles[i].position,
            BlueprintPoint::OnRod { rod, fraction } => {
                let (entry, nodes) = &self.rods[rod];
                let (i, j, w) = entry.spec.point_at(fraction);
                nodes[i] * (1.0 - w) + nodes[j] * w
            }
        }
    }

    /// The sail mass each free particle and each rod node carries: a third of
    /// each foil's mass at each corner, shared between the two nodes of a
    /// corner that sits between rod nodes by the same weights as its
    /// position. Returns the free particles' and each rod's nodes' shares, kg.
    pub fn corner_masses(&self) -> (Vec<f64>, Vec<Vec<f64>>) {
        let mut particles = vec![0.0; self.particles.len()];
        let mut nodes: Vec<Vec<f64>> = self.rods.iter().map(|(_, n)| vec![0.0; n.len()]).collect();
        for (foil, corners) in &self.foils {
            let share = foil.mass / 3.0;
            for c in corners {
                match *c {
                    BlueprintPoint::Particle(i) => particles[i] += share,
                    BlueprintPoint::OnRod { rod, fraction } => {
                        let (i, j, w) = self.rods[rod].0.spec.point_at(fraction);
                        nodes[rod][i] += share * (1.0 - w);
                        nodes[rod][j] += share * w;
                    }
                }
            }
        }
        (particles, nodes)
    }

    /// Total mass of particles and rods, kg.
    pub fn total_mass(&self) -> f64 {
        self.particles.iter().map(|p| p.mass).sum::<f64>()
            + self.rods.iter().map(|(r, _)| r.spec.mass).sum::<f64>()
            + self.foils.iter().map(|(f, _)| f.mass).sum::<f64>()
    }
}

/// The most segments a tether's line may have.
pub const MAX_LINE_SEGMENTS: usize = 1000;

/// Checks a tether's line and adds its inner points to `bp`, evenly on the
/// straight line from the anchor to the end, named `<tether>.1`, `<tether>.2`...
fn add_line_points(
    bp: &mut Blueprint,
    label: &str,
    t: &TetherEntry,
    end: &BlueprintPoint,
) -> Result<Vec<usize>, BuildError> {
    let line = &t.line;
    if !(1..=MAX_LINE_SEGMENTS).contains(&line.segments) {
        return Err(BuildError::invalid(
            label.to_owned(),
            "segments",
            "between 1 and 1000",
            line.segments as f64,
        ));
    }
    let checks = [
        ("line density", line.density),
        ("diameter", line.drag.diameter),
        ("drag coefficient", line.drag.drag_coefficient),
    ];
    for (field, value) in checks {
        if !(value >= 0.0 && value.is_finite()) {
            return Err(BuildError::invalid(
                label.to_owned(),
                field,
                "zero or positive",
                value,
            ));
        }
    }
    if line.segments == 1 {
        return Ok(Vec::new());
    }
    let n = line.segments as f64;
    let mass = line.density * t.spring.rest_length / n;
    if !(mass > 0.0 && mass.is_finite()) {
        return Err(BuildError::invalid(
            label.to_owned(),
            "line density",
            "positive when the line has more than one segment (its points carry its mass)",
            line.density,
        ));
    }
    let to = bp.position(end);
    let mut via = Vec::with_capacity(line.segments - 1);
    for k in 1..line.segments {
        let name = format!("{}.{k}", t.name);
        if bp.particles.iter().any(|p| p.name == name) {
            return Err(BuildError::DuplicateName {
                name,
                first: "particle",
                second: "tether point",
            });
        }
        via.push(bp.particles.len());
        bp.particles.push(ParticleEntry {
            name,
            position: t.anchor + (to - t.anchor) * (k as f64 / n),
            mass,
            radius: line.drag.diameter / 2.0,
        });
    }
    Ok(via)
}

/// Collects the elements of a structure by name.
#[derive(Clone, Debug, Default)]
pub struct StructureBuilder {
    name: String,
    particles: Vec<ParticleEntry>,
    rods: Vec<RodEntry>,
    cables: Vec<CableEntry>,
    foils: Vec<FoilEntry>,
    tethers: Vec<TetherEntry>,
}

impl StructureBuilder {
    /// An empty structure called `name`.
    pub fn new(name: &str) -> Self {
        StructureBuilder {
            name: name.to_owned(),
            ..Default::default()
        }
    }

    /// Adds a free particle.
    pub fn particle(mut self, name: &str, position: Vector3, mass: f64, radius: f64) -> Self {
        self.particles.push(ParticleEntry {
            name: name.to_owned(),
            position,
            mass,
            radius,
        });
        self
    }

    /// Adds a rod.
    pub fn rod(mut self, name: &str, spec: RodSpec, placement: RodPlacement) -> Self {
        self.rods.push(RodEntry {
            name: name.to_owned(),
            spec,
            placement,
        });
        self
    }

    /// Adds a cable.
    pub fn cable(mut self, entry: CableEntry) -> Self {
        self.cables.push(entry);
        self
    }

    /// Adds a foil.
    pub fn foil(mut self, entry: FoilEntry) -> Self {
        self.foils.push(entry);
        self
    }

    /// Adds a tether.
    pub fn tether(mut self, entry: TetherEntry) -> Self {
        self.tethers.push(entry);
        self
    }

    /// Validates everything and resolves names.
    pub fn build(self) -> Result<Blueprint, BuildError> {
        self.check_names()?;
        for p in &self.particles {
            check_particle(p)?;
        }
        let mut bp = Blueprint {
            name: self.name.clone(),
            particles: self.particles.clone(),
            rods: self.placed_rods()?,
            cables: vec![],
            foils: vec![],
            tethers: vec![],
        };
        for c in &self.cables {
            let cable = cable_of(&bp, c)?;
            bp.cables.push(cable);
        }
        for f in &self.foils {
            let foil = foil_of(&bp, f)?;
            bp.foils.push(foil);
        }
        for t in &self.tethers {
            add_tether(&mut bp, t)?;
        }
        if bp.total_mass() <= 0.0 {
            return Err(BuildError::NoMass {
                structure: self.name.clone(),
            });
        }
        Ok(bp)
    }

    /// Every element named, each name once.
    fn check_names(&self) -> Result<(), BuildError> {
        let all = self
            .particles
            .iter()
            .map(|p| (&p.name, "particle"))
            .chain(self.rods.iter().map(|r| (&r.name, "rod")))
            .chain(self.cables.iter().map(|c| (&c.name, "cable")))
            .chain(self.foils.iter().map(|f| (&f.name, "foil")))
            .chain(self.tethers.iter().map(|t| (&t.name, "tether")));
        let mut names: HashMap<&str, &'static str> = HashMap::new();
        for (name, kind) in all {
            if name.is_empty() {
                return Err(BuildError::EmptyName { kind });
            }
            if let Some(first) = names.insert(name, kind) {
                return Err(BuildError::DuplicateName {
                    name: name.clone(),
                    first,
                    second: kind,
                });
            }
        }
        Ok(())
    }

    /// The rods checked and placed, each with its nodes' positions.
    fn placed_rods(&self) -> Result<Vec<(RodEntry, Vec<Vector3>)>, BuildError> {
        let mut rods = Vec::with_capacity(self.rods.len());
        for r in &self.rods {
            r.spec.validate(&r.name)?;
            let pl = &r.placement;
            let finite = pl
                .centre
                .iter()
                .chain(pl.axis.iter())
                .chain(pl.bow.iter())
                .all(|c| c.is_finite());
            if !finite || pl.axis.norm() < 1e-12 || pl.bow.norm() < 1e-12 {
                return Err(BuildError::BadPlacement {
                    rod: r.name.clone(),
                });
            }
            if let Some(chord) = pl.chord
                && !(chord > 0.0 && chord <= r.spec.length)
            {
                return Err(BuildError::invalid(
                    format!("rod '{}'", r.name),
                    "chord",
                    "in (0, L]",
                    chord,
                ));
            }
            let placement = RodPlacement {
                axis: pl.axis.normalize(),
                bow: (pl.bow - pl.axis.normalize() * pl.bow.dot(&pl.axis.normalize())).normalize(),
                ..*pl
            };
            let nodes = r.spec.node_positions(&placement).ok_or_else(|| {
                BuildError::invalid(
                    format!("rod '{}'", r.name),
                    "length",
                    "a length the parabola can be solved for",
                    r.spec.length,
                )
            })?;
            rods.push((
                RodEntry {
                    placement,
                    ..r.clone()
                },
                nodes,
            ));
        }
        Ok(rods)
    }
}

/// A particle's mass, radius and position checked.
fn check_particle(p: &ParticleEntry) -> Result<(), BuildError> {
    if !(p.mass > 0.0 && p.mass.is_finite()) {
        return Err(BuildError::invalid(
            format!("particle '{}'", p.name),
            "mass",
            "positive",
            p.mass,
        ));
    }
    if !(p.radius >= 0.0 && p.radius.is_finite()) {
        return Err(BuildError::invalid(
            format!("particle '{}'", p.name),
            "radius",
            "zero or positive",
            p.radius,
        ));
    }
    if !p.position.iter().all(|c| c.is_finite()) {
        return Err(BuildError::NonFinitePosition {
            element: format!("particle '{}'", p.name),
        });
    }
    Ok(())
}

/// Where a point of an element is in the blueprint, or why it is nowhere.
/// `element` names the element for an error (made only when there is one).
fn resolve(
    bp: &Blueprint,
    element: impl Fn() -> String,
    p: &PointRef,
) -> Result<BlueprintPoint, BuildError> {
    match p {
        PointRef::Particle(name) => bp
            .particles
            .iter()
            .position(|q| &q.name == name)
            .map(BlueprintPoint::Particle)
            .ok_or_else(|| BuildError::UnknownPoint {
                element: element(),
                point: p.clone(),
            }),
        PointRef::OnRod { rod, fraction } => {
            let index = bp
                .rods
                .iter()
                .position(|(r, _)| &r.name == rod)
                .ok_or_else(|| BuildError::UnknownPoint {
                    element: element(),
                    point: p.clone(),
                })?;
            if !(0.0..=1.0).contains(fraction) {
                return Err(BuildError::invalid(
                    element(),
                    "rod fraction",
                    "in [0, 1]",
                    *fraction,
                ));
            }
            Ok(BlueprintPoint::OnRod {
                rod: index,
                fraction: *fraction,
            })
        }
    }
}

/// A cable checked, its ends resolved and its spring made.
fn cable_of(
    bp: &Blueprint,
    c: &CableEntry,
) -> Result<(CableEntry, [BlueprintPoint; 2], SpringParams), BuildError> {
    let label = || format!("cable '{}'", c.name);
    let ends = [
        resolve(bp, || format!("{} end a", label()), &c.a)?,
        resolve(bp, || format!("{} end b", label()), &c.b)?,
    ];
    if ends[0] == ends[1] {
        return Err(BuildError::RepeatedPoint {
            element: label(),
            point: c.a.clone(),
        });
    }
    if !(c.stiffness > 0.0 && c.stiffness.is_finite()) {
        return Err(BuildError::invalid(
            label(),
            "stiffness",
            "positive",
            c.stiffness,
        ));
    }
    if !(c.damping >= 0.0 && c.damping.is_finite()) {
        return Err(BuildError::invalid(
            label(),
            "damping",
            "zero or positive",
            c.damping,
        ));
    }
    let built = (bp.position(&ends[0]) - bp.position(&ends[1])).norm();
    let rest = match c.rest {
        RestLength::Metres(m) => m,
        RestLength::OfBuiltLength(f) => f * built,
    };
    if !(rest > 0.0 && rest.is_finite()) {
        return Err(BuildError::invalid(
            label(),
            "rest length",
            "positive",
            rest,
        ));
    }
    if let Some(m) = &c.actuator
        && !(m.max_speed >= 0.0
            && m.min_length > 0.0
            && m.min_length <= m.max_length
            && m.max_length.is_finite())
    {
        return Err(BuildError::BadMotor { element: label() });
    }
    let params = SpringParams {
        rest_length: rest,
        stiffness: c.stiffness,
        damping: c.damping,
    };
    Ok((c.clone(), ends, params))
}

/// A foil checked and its corners resolved.
fn foil_of(bp: &Blueprint, f: &FoilEntry) -> Result<(FoilEntry, [BlueprintPoint; 3]), BuildError> {
    let label = || format!("foil '{}'", f.name);
    let mut corners = [BlueprintPoint::Particle(0); 3];
    for (k, p) in f.corners.iter().enumerate() {
        corners[k] = resolve(bp, || format!("{} corner {}", label(), k + 1), p)?;
        if corners[..k].contains(&corners[k]) {
            return Err(BuildError::RepeatedPoint {
                element: label(),
                point: p.clone(),
            });
        }
    }
    let x = corners.map(|c| bp.position(&c));
    let area = triangle_area(&x);
    let scale = (x[1] - x[0])
        .norm()
        .max((x[2] - x[0]).norm())
        .max((x[2] - x[1]).norm());
    if area.is_nan() || area <= 1e-9 * scale * scale {
        return Err(BuildError::DegenerateFoil {
            foil: f.name.clone(),
            area,
        });
    }
    if let Some(m) = f.split_masses
        && !m.iter().all(|&m| m > 0.0 && m.is_finite())
    {
        return Err(BuildError::invalid(
            label(),
            "split masses",
            "positive",
            m.iter().cloned().fold(f64::INFINITY, f64::min),
        ));
    }
    if !(f.mass >= 0.0 && f.mass.is_finite()) {
        return Err(BuildError::invalid(
            label(),
            "mass",
            "zero or positive",
            f.mass,
        ));
    }
    Ok((f.clone(), corners))
}

/// A tether checked, its end resolved and its line's points added.
fn add_tether(bp: &mut Blueprint, t: &TetherEntry) -> Result<(), BuildError> {
    let label = format!("tether '{}'", t.name);
    let end = resolve(bp, || format!("{label} end"), &t.end)?;
    if !(t.spring.stiffness > 0.0 && t.spring.stiffness.is_finite()) {
        return Err(BuildError::invalid(
            label,
            "stiffness",
            "positive",
            t.spring.stiffness,
        ));
    }
    if !(t.spring.rest_length > 0.0 && t.spring.rest_length.is_finite()) {
        return Err(BuildError::invalid(
            label,
            "length",
            "positive",
            t.spring.rest_length,
        ));
    }
    if !(t.spring.damping >= 0.0 && t.spring.damping.is_finite()) {
        return Err(BuildError::invalid(
            label,
            "damping",
            "zero or positive",
            t.spring.damping,
        ));
    }
    if !t.anchor.iter().all(|c| c.is_finite()) {
        return Err(BuildError::NonFinitePosition { element: label });
    }
    let via = add_line_points(bp, &label, t, &end)?;
    bp.tethers.push(BlueprintTether {
        entry: t.clone(),
        end,
        via,
    });
    Ok(())
}

/// What is wrong with a structure, naming the element.
#[derive(Clone, Debug, PartialEq)]
pub enum BuildError {
    /// A rod's parameters are invalid.
    Rod(RodError),
    /// An element has no name.
    EmptyName {
        /// The kind of element.
        kind: &'static str,
    },
    /// Two elements share a name.
    DuplicateName {
        /// The name.
        name: String,
        /// Kind of the first element with it.
        first: &'static str,
        /// Kind of the second.
        second: &'static str,
    },
    /// A number is out of its range.
    Invalid {
        /// Which element, e.g. `cable 'diamond1'`.
        element: String,
        /// Which field.
        field: &'static str,
        /// What it must be.
        must_be: &'static str,
        /// What it is.
        value: f64,
    },
    /// A position is NaN or infinite.
    NonFinitePosition {
        /// Which element.
        element: String,
    },
    /// A rod's placement has a zero or non-finite direction.
    BadPlacement {
        /// The rod.
        rod: String,
    },
    /// An element refers to a point that does not exist.
    UnknownPoint {
        /// Which element and end.
        element: String,
        /// The missing point.
        point: PointRef,
    },
    /// An element names the same point twice.
    RepeatedPoint {
        /// Which element.
        element: String,
        /// The repeated point.
        point: PointRef,
    },
    /// A foil whose corners are (nearly) collinear.
    DegenerateFoil {
        /// The foil.
        foil: String,
        /// Its area as built, m^2.
        area: f64,
    },
    /// A motor's limits are inconsistent.
    BadMotor {
        /// Which element.
        element: String,
    },
    /// The structure has no mass at all.
    NoMass {
        /// The structure.
        structure: String,
    },
}

impl BuildError {
    fn invalid(element: String, field: &'static str, must_be: &'static str, value: f64) -> Self {
        BuildError::Invalid {
            element,
            field,
            must_be,
            value,
        }
    }
}

impl From<RodError> for BuildError {
    fn from(e: RodError) -> Self {
        BuildError::Rod(e)
    }
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Rod(e) => e.fmt(f),
            BuildError::EmptyName { kind } => write!(f, "a {kind} has an empty name"),
            BuildError::DuplicateName {
                name,
                first,
                second,
            } => {
                write!(
                    f,
                    "the name '{name}' is used twice (a {first} and a {second})"
                )
            }
            BuildError::Invalid {
                element,
                field,
                must_be,
                value,
            } => {
                write!(
                    f,
                    "{element}: {field} must be {must_be} and finite, got {value}"
                )
            }
            BuildError::NonFinitePosition { element } => {
                write!(f, "{element}: position is not finite")
            }
            BuildError::BadPlacement { rod } => {
                write!(
                    f,
                    "rod '{rod}': placement needs a finite centre and non-zero axis and bow directions"
                )
            }
            BuildError::UnknownPoint { element, point } => {
                write!(f, "{element}: no particle or rod named {point}")
            }
            BuildError::RepeatedPoint { element, point } => {
                write!(f, "{element}: names the point {point} twice")
            }
            BuildError::DegenerateFoil { foil, area } => {
                write!(
                    f,
                    "foil '{foil}': its corners are collinear (area {area:.3e} m^2)"
                )
            }
            BuildError::BadMotor { element } => {
                write!(
                    f,
                    "{element}: motor needs max_speed >= 0 and 0 < min_length <= max_length"
                )
            }
            BuildError::NoMass { structure } => {
                write!(f, "structure '{structure}' has zero total mass")
            }
        }
    }
}

impl std::error::Error for BuildError {}

#[cfg(test)]
mod tests {
    use super::*;

    fn rod(n: usize) -> RodSpec {
        RodSpec::new(n, 0.35, 2.0, 1000.0, 1.0, 10.0)
    }

    fn placement() -> RodPlacement {
        RodPlacement {
            centre: Vector3::zeros(),
            axis: Vector3::x(),
            bow: Vector3::y(),
            chord: None,
        }
    }

    fn cable(name: &str, a: PointRef, b: PointRef) -> CableEntry {
        CableEntry {
            name: name.into(),
            a,
            b,
            rest: RestLength::OfBuiltLength(1.0),
            stiffness: 100.0,
            damping: 1.0,
            actuator: None,
        }
    }

    fn base() -> StructureBuilder {
        StructureBuilder::new("test")
            .rod("spine", rod(5), placement())
            .particle("bridle", Vector3::new(0.0, -1.0, 0.0), 0.1, 0.01)
    }

    #[test]
    fn resolves_points_and_rest_lengths() {
        let bp = base()
            .cable(cable(
                "leg",
                PointRef::particle("bridle"),
                PointRef::on_rod("spine", 0.5),
            ))
            .foil(FoilEntry {
                name: "sail".into(),
                corners: [
                    PointRef::on_rod("spine", 0.0),
                    PointRef::on_rod("spine", 1.0),
                    PointRef::particle("bridle"),
                ],
                split_masses: None,
                mass: 0.0,
                model: Default::default(),
            })
            .build()
            .unwrap();
        let (_, ends, params) = &bp.cables[0];
        assert_eq!(ends[0], BlueprintPoint::Particle(0));
        assert!((params.rest_length - 1.0).abs() < 1e-12);
        assert!((bp.total_mass() - 0.45).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_element() {
        let cases: Vec<(StructureBuilder, &str)> = vec![
            (
                StructureBuilder::new("s").rod("spine", rod(2), placement()),
                "rod 'spine': N = 2",
            ),
            (
                base().cable(cable(
                    "c1",
                    PointRef::particle("nope"),
                    PointRef::particle("bridle"),
                )),
                "cable 'c1' end a: no particle or rod named 'nope'",
            ),
            (
                base().cable(cable(
                    "c2",
                    PointRef::particle("bridle"),
                    PointRef::particle("bridle"),
                )),
                "cable 'c2': names the point 'bridle' twice",
            ),
            (
                base().foil(FoilEntry {
                    name: "f".into(),
                    corners: [
                        PointRef::on_rod("spine", 0.0),
                        PointRef::on_rod("spine", 0.0),
                        PointRef::particle("bridle"),
                    ],
                    split_masses: None,
                    mass: 0.0,
                    model: Default::default(),
                }),
                "foil 'f': names the point 'spine' at 0 twice",
            ),
            (
                base().foil(FoilEntry {
                    name: "flat".into(),
                    corners: [
                        PointRef::on_rod("spine", 0.0),
                        PointRef::on_rod("spine", 0.5),
                        PointRef::on_rod("spine", 1.0),
                    ],
                    split_masses: None,
                    mass: 0.0,
                    model: Default::default(),
                }),
                "foil 'flat': its corners are collinear",
            ),
            (
                base().particle("heavy", Vector3::zeros(), -1.0, 0.0),
                "particle 'heavy': mass must be positive",
            ),
            (
                base().particle("spine", Vector3::zeros(), 1.0, 0.0),
                "the name 'spine' is used twice",
            ),
            (
                StructureBuilder::new("s").rod(
                    "r",
                    RodSpec::new(5, 1.0, 0.0, 1.0, 0.0, 0.0),
                    placement(),
                ),
                "rod 'r': length L must be positive",
            ),
            (
                StructureBuilder::new("s").rod(
                    "r",
                    RodSpec::new(5, 1.0, 1.0, -5.0, 0.0, 0.0),
                    placement(),
                ),
                "rod 'r': stiffness C must be positive",
            ),
            (
                base().cable(cable(
                    "c3",
                    PointRef::on_rod("spine", 1.5),
                    PointRef::particle("bridle"),
                )),
                "rod fraction must be in [0, 1]",
            ),
        ];
        for (builder, expected) in cases {
            let e = builder.build().unwrap_err().to_string();
            assert!(e.contains(expected), "'{e}' should contain '{expected}'");
        }
    }

    #[test]
    fn empty_structure_has_no_mass() {
        let e = StructureBuilder::new("void").build().unwrap_err();
        assert_eq!(
            e,
            BuildError::NoMass {
                structure: "void".into()
            }
        );
    }
}
