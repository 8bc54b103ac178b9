//! The report's size scaling (section 3.2.1): the same geometry at another size.

use super::{KiteDesign, Rest};

impl KiteDesign {
    /// The design scaled to spine length `size`, with factor `f = size / self.size`,
    /// exactly as section 3.2.1 says: every linear stiffness and damping
    /// constant divided by `f`, every rest length and torsion stiffness
    /// multiplied by `f`, masses kept. Positions, node radii, the steering
    /// stroke and motor speed scale with the geometry (so a turn takes the same
    /// time). The tether (length, stiffness, damping, reel) and the launch
    /// attitude are the flying site, not the kite, and are kept.
    pub fn scaled_to(&self, size: f64) -> KiteDesign {
        let f = size / self.size;
        let mut d = self.clone();
        d.size = size;
        for r in &mut d.rods {
            // The report's scaling keeps the mass and multiplies K by the
            // factor: no longer the same tube.
            if f != 1.0 {
                r.tube = None;
            }
            r.length *= f;
            r.stiffness /= f;
            r.damping /= f;
            r.end_damping /= f;
            r.bending *= f;
            r.node_radius *= f;
            r.sagitta *= f;
            r.centre = r.centre.map(|x| x * f);
        }
        for p in &mut d.points {
            p.position = p.position.map(|x| x * f);
            p.radius *= f;
        }
        for c in &mut d.cables {
            c.stiffness /= f;
            c.damping /= f;
            if let Rest::Metres(m) = &mut c.rest {
                *m *= f;
            }
        }
        d.steering.stroke *= f;
        d.steering.max_speed *= f;
        if let Some(depower) = &mut d.depower {
            depower.stroke *= f;
            depower.max_speed *= f;
        }
        d
    }
}
