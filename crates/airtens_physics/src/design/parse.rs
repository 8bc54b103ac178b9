//! Reading a design from RON text or a file, and the checks that give each
//! mistake a clear error.

use super::locate::{locate, locate_in_section};
use super::{At, DesignError, KiteDesign, KitePose};
use crate::Vector3;
use std::path::Path;

impl KiteDesign {
    /// Parses and checks a design; `file` names the text in errors.
    pub fn from_ron(text: &str, file: &str) -> Result<KiteDesign, DesignError> {
        let design: KiteDesign = ron::from_str(text).map_err(|e| DesignError {
            file: file.to_owned(),
            position: Some((e.span.start.line, e.span.start.col)),
            element: None,
            field: None,
            message: e.code.to_string(),
        })?;
        let mut design = design;
        design
            .rods_given_twice()
            .and_then(|()| design.derive_tube_rods())
            .and_then(|()| {
                // A trial build catches what only shows once placed
                // (collinear sails).
                let pose = KitePose::launch(&design, Vector3::zeros(), Vector3::x());
                design.build(&pose, Vector3::zeros())
            })
            .map(|_| design.clone())
            .map_err(|mut e| {
                e.file = file.to_owned();
                let name = e
                    .element
                    .as_deref()
                    .and_then(|el| el.split('\'').nth(1))
                    .map(str::to_owned);
                e.position = match (&name, e.element.as_deref()) {
                    (Some(name), _) => locate(text, Some(name), e.field.as_deref()),
                    (None, Some(section)) => locate_in_section(text, section, e.field.as_deref()),
                    (None, None) => None,
                }
                .or_else(|| locate(text, None, e.field.as_deref()));
                e
            })
    }

    /// A rod given both as a tube and by a `mass`, `stiffness` or `bending`
    /// other than the tube's is an error naming the rod and field (a design
    /// written out by [`KiteDesign::to_ron`] has both, equal).
    fn rods_given_twice(&self) -> Result<(), DesignError> {
        for r in &self.rods {
            let Some(tube) = r.tube else { continue };
            if tube.check().is_err() || !(r.length.is_finite() && r.length > 0.0) {
                continue;
            }
            let p = tube.rod_parameters(r.length);
            let given = [
                ("mass", r.mass, p.mass),
                ("stiffness", r.stiffness, p.stiffness),
                ("bending", r.bending, p.bending),
            ];
            if let Some((field, value, derived)) =
                given.iter().find(|(_, v, d)| *v != 0.0 && v != d)
            {
                return Err(DesignError::in_field(
                    format!("rod '{}'", r.name),
                    field,
                    format!(
                        "the tube gives {derived}, not {value}: give the rod either as a tube \
                         or by mass, stiffness and bending, not both"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Derives (overwrites) `mass`, `stiffness` and `bending` of every rod
    /// given as a tube (loading a design does this; call it after setting a
    /// tube in code). A tube with a bad number, or a tube rod with the report's
    /// torsion scaling, is an error naming the rod and field.
    pub fn derive_tube_rods(&mut self) -> Result<(), DesignError> {
        for r in &mut self.rods {
            let Some(tube) = r.tube else { continue };
            let el = format!("rod '{}'", r.name);
            // The length first: the tube's numbers follow from it.
            super::limits::within(
                &el,
                "length",
                r.length,
                (super::limits::MIN_LENGTH, super::limits::MAX_LENGTH),
                "m",
            )?;
            tube.check().map_err(|(field, message)| {
                DesignError::in_field(el.clone(), &format!("tube.{field}"), message)
            })?;
            if r.torsion_scaling != crate::structure::material::TUBE_TORSION_SCALING {
                return Err(DesignError::in_field(
                    el,
                    "torsion_scaling",
                    "a rod given as a tube uses the uniform torsion scaling (its E I = K L \
                     at every N)"
                        .into(),
                ));
            }
            let p = tube.rod_parameters(r.length);
            (r.mass, r.stiffness, r.bending) = (p.mass, p.stiffness, p.bending);
        }
        Ok(())
    }

    /// Reads and checks the design file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<KiteDesign, DesignError> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| DesignError::unreadable(&label, e))?;
        KiteDesign::from_ron(&text, &label)
    }

    /// Writes the design as RON text.
    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a design always serialises")
    }

    /// Checks names, references and ranges; every error names the element and field.
    pub(crate) fn check(&self) -> Result<(), DesignError> {
        self.check_numbers()?;
        let design = format!("design '{}'", self.name);
        let total = self.rods.iter().map(|r| r.mass).sum::<f64>()
            + self.points.iter().map(|p| p.mass).sum::<f64>()
            + self.sail_mass;
        if total <= 0.0 {
            return Err(DesignError::in_field(
                design.clone(),
                "",
                "the total mass is zero".into(),
            ));
        }
        let rod = |name: &str| self.rods.iter().find(|r| r.name == name);
        for (field, name) in [("spine", &self.spine), ("spar", &self.spar)] {
            if rod(name).is_none() {
                return Err(DesignError::in_field(
                    design.clone(),
                    field,
                    format!("no rod named '{name}'"),
                ));
            }
        }
        if self.spine == self.spar {
            return Err(DesignError::in_field(
                design,
                "spar",
                "the spine and the spar must be different rods".into(),
            ));
        }
        let check_at = |el: &str, field: &str, at: &At| -> Result<(), DesignError> {
            match at {
                At::Point(name) if !self.points.iter().any(|p| &p.name == name) => Err(
                    DesignError::in_field(el, field, format!("no point named '{name}'")),
                ),
                At::Rod(name, _) if rod(name).is_none() => Err(DesignError::in_field(
                    el,
                    field,
                    format!("no rod named '{name}'"),
                )),
                At::Rod(_, f) if !(0.0..=1.0).contains(f) => Err(DesignError::in_field(
                    el,
                    field,
                    format!("a fraction along a rod must be finite and lie in [0, 1], got {f}"),
                )),
                _ => Ok(()),
            }
        };
        for c in &self.cables {
            let el = format!("cable '{}'", c.name);
            check_at(&el, "a", &c.a)?;
            check_at(&el, "b", &c.b)?;
            if c.a == c.b {
                return Err(DesignError::in_field(
                    el,
                    "b",
                    "both ends are the same point".into(),
                ));
            }
        }
        for f in &self.foils {
            let el = format!("foil '{}'", f.name);
            for c in &f.corners {
                check_at(&el, "corners", c)?;
            }
            for i in 0..3 {
                for j in i + 1..3 {
                    if f.corners[i] == f.corners[j] {
                        return Err(DesignError::in_field(
                            el,
                            "corners",
                            format!(
                                "corners {} and {} are the same point ({:?})",
                                i + 1,
                                j + 1,
                                f.corners[i]
                            ),
                        ));
                    }
                }
            }
        }
        let t = &self.tether;
        check_at("tether", "end", &t.end)?;
        if !(t.min_length > 0.0 && t.min_length <= t.length && t.length <= t.max_length) {
            return Err(DesignError::in_field(
                "tether",
                "min_length",
                format!(
                    "need 0 < min_length <= length <= max_length, got {} / {} / {}",
                    t.min_length, t.length, t.max_length
                ),
            ));
        }
        let depower = self.depower.as_ref().map_or(&[][..], |d| &d.cables[..]);
        for (section, cables) in [
            ("steering", &self.steering.cables[..]),
            ("depower", depower),
        ] {
            for (name, _) in cables {
                if !self.cables.iter().any(|c| &c.name == name) {
                    return Err(DesignError::in_field(
                        section,
                        "cables",
                        format!(
                            "the actuator drives a cable '{name}' that the design does not have"
                        ),
                    ));
                }
            }
        }
        if let Some((name, _)) = depower
            .iter()
            .find(|(n, _)| self.steering.cables.iter().any(|(s, _)| s == n))
        {
            return Err(DesignError::in_field(
                "depower",
                "cables",
                format!("cable '{name}' is driven by the steering already; one actuator per cable"),
            ));
        }
        Ok(())
    }
}
