//! Obstacles the kites can touch: a half-space (sloped ground), a box, a
//! sphere, a capsule and a cylinder (poles and trunks, along their local Y
//! axis), and a height field (terrain from a grid of heights), each placed
//! by a position and rotation and optionally moving.
//!
//! Each shape has a signed distance (negative inside) and an outward normal
//! at any point in its own frame. A particle (a sphere of its radius) that
//! overlaps is pushed out along the normal and its velocity relative to the
//! obstacle's surface is treated as on the ground ([`crate::contact::ground`]):
//! restitution above the rest speed, Coulomb friction. A rod segment whose
//! middle touches a convex shape (a pole between two nodes) is pushed out
//! through its two nodes by their interpolation weights
//! ([`crate::contact::collide::resolve_segment_contact`]). Contacts are looked for
//! along the path of the last step, not only at its end, so a node or a
//! segment moving faster than its own radius per step cannot pass through a
//! thin pole.

use crate::Vector3;
use crate::contact::ground::GroundMaterial;
use nalgebra::UnitQuaternion;

/// An obstacle's shape, in its own frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Everything below the plane through the origin with this outward
    /// (upward) unit normal.
    HalfSpace {
        /// Outward normal (normalised when used).
        normal: Vector3,
    },
    /// A box centred on the origin.
    Cuboid {
        /// Half its size along each axis, m.
        half_extents: Vector3,
    },
    /// A ball centred on the origin.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A capsule along Y: the segment from `-half_length` to `half_length`,
    /// thickened by `radius`.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half the length of its axis, m.
        half_length: f64,
    },
    /// A cylinder along Y with flat ends at `±half_length`.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half its height, m.
        half_length: f64,
    },
    /// Terrain: heights (along Y) on a grid in X and Z centred on the origin,
    /// `rows` along Z by `columns` along X, `spacing` apart; bilinear
    /// between samples, nothing outside the grid. Below the surface is
    /// inside.
    HeightField {
        /// Heights, row by row (`rows * columns`), m.
        heights: Vec<f64>,
        /// Samples along Z.
        rows: usize,
        /// Samples along X.
        columns: usize,
        /// Distance between samples, m.
        spacing: f64,
    },
}

/// Why a shape cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeError {
    /// The field that is wrong.
    pub field: &'static str,
    /// What it must be.
    pub must_be: &'static str,
    /// Its value.
    pub value: f64,
}

impl std::fmt::Display for ShapeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "field `{}`: must be {}, got {}",
            self.field, self.must_be, self.value
        )
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), ShapeError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ShapeError {
            field,
            must_be: "positive and finite",
            value,
        })
    }
}

impl Shape {
    /// Checks every size: positive and finite; a height field has at least
    /// 2 x 2 finite samples.
    pub fn validate(&self) -> Result<(), ShapeError> {
        match self {
            Shape::HalfSpace { normal } => {
                let n = normal.norm();
                if n.is_finite() && n > 0.0 {
                    Ok(())
                } else {
                    Err(ShapeError {
                        field: "normal",
                        must_be: "a finite, non-zero vector",
                        value: n,
                    })
                }
            }
            Shape::Cuboid { half_extents: h } => {
                positive("half_extents.x", h.x)?;
                positive("half_extents.y", h.y)?;
                positive("half_extents.z", h.z)
            }
            Shape::Sphere { radius } => positive("radius", *radius),
            Shape::Capsule {
                radius,
                half_length,
            }
            | Shape::Cylinder {
                radius,
                half_length,
            } => {
                positive("radius", *radius)?;
                positive("half_length", *half_length)
            }
            Shape::HeightField {
                heights,
                rows,
                columns,
                spacing,
            } => {
                positive("spacing", *spacing)?;
                if *rows < 2 || *columns < 2 {
                    return Err(ShapeError {
                        field: "rows/columns",
                        must_be: "at least 2 each",
                        value: (*rows).min(*columns) as f64,
                    });
                }
                if heights.len() != rows * columns {
                    return Err(ShapeError {
                        field: "heights",
                        must_be: "rows * columns samples",
                        value: heights.len() as f64,
                    });
                }
                match heights.iter().find(|h| !h.is_finite()) {
                    Some(&h) => Err(ShapeError {
                        field: "heights",
                        must_be: "finite",
                        value: h,
                    }),
                    None => Ok(()),
                }
            }
        }
    }

    /// Whether its distance is convex (every shape but the height field
    /// and the half-space, which a segment's nodes already cover).
    pub fn is_convex_solid(&self) -> bool {
        matches!(
            self,
            Shape::Cuboid { .. }
                | Shape::Sphere { .. }
                | Shape::Capsule { .. }
                | Shape::Cylinder { .. }
        )
    }

    /// The signed distance (m, negative inside) from the surface to `p`
    /// and the outward unit normal there, both in the shape's frame.
    pub fn distance(&self, p: &Vector3) -> (f64, Vector3) {
        match self {
            Shape::HalfSpace { normal } => {
                let n = normal.try_normalize(1e-12).unwrap_or_else(Vector3::y);
                (n.dot(p), n)
            }
            Shape::Sphere { radius } => {
                let d = p.norm();
                let n = p.try_normalize(1e-12).unwrap_or_else(Vector3::y);
                (d - radius, n)
            }
            Shape::Capsule {
                radius,
                half_length,
            } => {
                let c = Vector3::new(0.0, p.y.clamp(-half_length, *half_length), 0.0);
                let d = p - c;
                let n = d.try_normalize(1e-12).unwrap_or_else(Vector3::x);
                (d.norm() - radius, n)
            }
            Shape::Cuboid { half_extents: h } => {
                let q = p.abs() - h;
                let sign = p.map(|v| if v < 0.0 { -1.0 } else { 1.0 });
                let outside = q.map(|v| v.max(0.0));
                let out = outside.norm();
                if out > 0.0 {
                    (out, outside.component_mul(&sign) / out)
                } else {
                    let k = q.imax();
                    let mut n = Vector3::zeros();
                    n[k] = sign[k];
                    (q[k], n)
                }
            }
            Shape::Cylinder {
                radius,
                half_length,
            } => {
                let rho = (p.x * p.x + p.z * p.z).sqrt();
                let radial = if rho > 1e-12 {
                    Vector3::new(p.x / rho, 0.0, p.z / rho)
                } else {
                    Vector3::x()
                };
                let axial = Vector3::new(0.0, if p.y < 0.0 { -1.0 } else { 1.0 }, 0.0);
                let (qr, qa) = (rho - radius, p.y.abs() - half_length);
                if qr > 0.0 || qa > 0.0 {
                    let (a, b) = (qr.max(0.0), qa.max(0.0));
                    let d = (a * a + b * b).sqrt();
                    (d, (radial * a + axial * b) / d)
                } else if qr > qa {
                    (qr, radial)
                } else {
                    (qa, axial)
                }
            }
            Shape::HeightField {
                heights,
                rows,
                columns,
                spacing,
            } => {
                let Some(surface) = height_field_at(heights, *rows, *columns, *spacing, p.x, p.z)
                else {
                    return (f64::INFINITY, Vector3::y());
                };
                let n = Vector3::new(-surface.slope_x, 1.0, -surface.slope_z).normalize();
                ((p.y - surface.height) * n.y, n)
            }
        }
    }

    /// A box around the shape in its own frame (`None` for a half-space).
    pub fn bounds(&self) -> Option<(Vector3, Vector3)> {
        let b = |h: Vector3| Some((-h, h));
        match self {
            Shape::HalfSpace { .. } => None,
            Shape::Cuboid { half_extents } => b(*half_extents),
            Shape::Sphere { radius } => b(Vector3::repeat(*radius)),
            Shape::Capsule {
                radius,
                half_length,
            } => b(Vector3::new(*radius, radius + half_length, *radius)),
            Shape::Cylinder {
                radius,
                half_length,
            } => b(Vector3::new(*radius, *half_length, *radius)),
            Shape::HeightField {
                heights,
                rows,
                columns,
                spacing,
            } => {
                let (lo, hi) = heights
                    .iter()
                    .fold((f64::MAX, f64::MIN), |(lo, hi), &h| (lo.min(h), hi.max(h)));
                let (w, l) = (
                    0.5 * (*columns - 1) as f64 * spacing,
                    0.5 * (*rows - 1) as f64 * spacing,
                );
                Some((Vector3::new(-w, lo - 1e3, -l), Vector3::new(w, hi, l)))
            }
        }
    }
}

/// A height field's surface at one point: its height and slopes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightFieldSurface {
    /// Height, m.
    pub height: f64,
    /// `dh/dx`.
    pub slope_x: f64,
    /// `dh/dz`.
    pub slope_z: f64,
}

/// The surface of a [`Shape::HeightField`] (its fields as given) above
/// `(x, z)` in its own frame: bilinear between the samples; `None` off the
/// grid, or when the grid is smaller than 2 x 2 or has fewer than
/// `rows * columns` heights (a shape that [`Shape::validate`] refuses).
pub fn height_field_at(
    heights: &[f64],
    rows: usize,
    columns: usize,
    spacing: f64,
    x: f64,
    z: f64,
) -> Option<HeightFieldSurface> {
    if rows < 2 || columns < 2 || heights.len() < rows * columns {
        return None;
    }
    let (last_column, last_row) = ((columns - 1) as f64, (rows - 1) as f64);
    let (w, l) = (last_column * spacing, last_row * spacing);
    let (u, v) = ((x + 0.5 * w) / spacing, (z + 0.5 * l) / spacing);
    if !(u >= 0.0 && v >= 0.0 && u <= last_column && v <= last_row) {
        return None;
    }
    let (i, j) = (
        (u.floor() as usize).min(columns - 2),
        (v.floor() as usize).min(rows - 2),
    );
    let (fu, fv) = (u - i as f64, v - j as f64);
    let h = |r: usize, c: usize| heights[r * columns + c];
    let (h00, h01, h10, h11) = (h(j, i), h(j, i + 1), h(j + 1, i), h(j + 1, i + 1));
    Some(HeightFieldSurface {
        height: h00 * (1.0 - fu) * (1.0 - fv)
            + h01 * fu * (1.0 - fv)
            + h10 * (1.0 - fu) * fv
            + h11 * fu * fv,
        slope_x: ((h01 - h00) * (1.0 - fv) + (h11 - h10) * fv) / spacing,
        slope_z: ((h10 - h00) * (1.0 - fu) + (h11 - h01) * fu) / spacing,
    })
}

/// Where an obstacle is and how it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// Its origin, m.
    pub position: Vector3,
    /// Its orientation.
    pub rotation: UnitQuaternion<f64>,
    /// Its origin's velocity, m/s.
    pub velocity: Vector3,
    /// Its angular velocity, rad/s.
    pub angular_velocity: Vector3,
}

impl Default for Placement {
    fn default() -> Self {
        Placement {
            position: Vector3::zeros(),
            rotation: UnitQuaternion::identity(),
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
        }
    }
}

impl Placement {
    /// Still, at `position`.
    pub fn at(position: Vector3) -> Self {
        Placement {
            position,
            ..Default::default()
        }
    }

    /// A placement from a rotation given as a quaternion's `[w, x, y, z]`
    /// (normalised here; a zero quaternion is no rotation).
    pub fn from_quaternion(
        position: Vector3,
        wxyz: [f64; 4],
        velocity: Vector3,
        angular_velocity: Vector3,
    ) -> Self {
        let q = nalgebra::Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
        let rotation = if q.norm() > 0.0 {
            UnitQuaternion::from_quaternion(q)
        } else {
            UnitQuaternion::identity()
        };
        Placement {
            position,
            rotation,
            velocity,
            angular_velocity,
        }
    }

    /// The signed distance and the outward normal of `shape` at the world
    /// point `x`, in world axes.
    pub fn distance(&self, shape: &Shape, x: &Vector3) -> (f64, Vector3) {
        let local = self.rotation.inverse_transform_vector(&(x - self.position));
        let (d, n) = shape.distance(&local);
        (d, self.rotation.transform_vector(&n))
    }

    /// The velocity of the obstacle's material at the world point `x`, m/s.
    pub fn velocity_at(&self, x: &Vector3) -> Vector3 {
        self.velocity + self.angular_velocity.cross(&(x - self.position))
    }

    /// A world box around `shape` placed here, grown by `margin` (`None`:
    /// unbounded).
    pub fn world_bounds(&self, shape: &Shape, margin: f64) -> Option<(Vector3, Vector3)> {
        let (lo, hi) = shape.bounds()?;
        let (mut wlo, mut whi) = (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN));
        for k in 0..8 {
            let corner = Vector3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let w = self.position + self.rotation.transform_vector(&corner);
            wlo = wlo.inf(&w);
            whi = whi.sup(&w);
        }
        Some((wlo.add_scalar(-margin), whi.add_scalar(margin)))
    }
}

/// The most a contact pushes a particle out in one step of 1 ms or less, m:
/// a deep overlap (a kite launched inside a tree) is resolved over several
/// steps instead of in one jump that would tear the structure.
pub const MAX_PUSH_PER_STEP: f64 = 0.02;

/// Above 1 ms the push grows with the step, m/s: in a long step a line
/// pulled over a branch sinks further into it than 2 cm, and must come out
/// of it in that step.
pub const MAX_PUSH_SPEED: f64 = 20.0;

/// The most a contact pushes a particle out in a step of `dt`, m: the
/// larger of [`MAX_PUSH_PER_STEP`] and [`MAX_PUSH_SPEED`] `dt`.
pub fn max_push(dt: f64) -> f64 {
    MAX_PUSH_PER_STEP.max(MAX_PUSH_SPEED * dt)
}

/// What one contact did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleHit {
    /// Where, m.
    pub point: Vector3,
    /// The obstacle's outward normal there.
    pub normal: Vector3,
    /// How far the sphere was inside, m.
    pub depth: f64,
    /// The normal velocity change of the particle (or the segment's point),
    /// m/s.
    pub normal_speed_change: f64,
}

/// Keeps a sphere of `radius` at `x` (velocity `v`) out of `shape` placed at
/// `at`, like the ground: pushed out along the normal (by at most
/// `max_push`, see [`max_push`]), its velocity relative to the obstacle's
/// surface bounced and rubbed.
pub fn resolve_particle(
    x: &mut Vector3,
    v: &mut Vector3,
    radius: f64,
    shape: &Shape,
    at: &Placement,
    material: &GroundMaterial,
    max_push: f64,
) -> Option<ObstacleHit> {
    let (d, n) = at.distance(shape, x);
    let depth = radius - d;
    // Not touching, or a NaN distance: no contact.
    if depth.is_nan() || depth <= 0.0 {
        return None;
    }
    *x += n * depth.min(max_push);
    let surface = at.velocity_at(x);
    let rel = *v - surface;
    let approach = -rel.dot(&n);
    let mut dvn = 0.0;
    let mut out = rel;
    if approach > 0.0 {
        let e = if approach > material.rest_speed {
            material.restitution
        } else {
            0.0
        };
        dvn = approach * (1.0 + e);
        out += n * dvn;
    }
    let tangential = out - n * out.dot(&n);
    let speed = tangential.norm();
    if speed > 0.0 {
        let slowed = (speed - material.friction * dvn).max(0.0);
        out += tangential * (slowed / speed - 1.0);
    }
    *v = surface + out;
    Some(ObstacleHit {
        point: *x - n * radius,
        normal: n,
        depth,
        normal_speed_change: dvn,
    })
}

/// The point of the segment `a`-`b` deepest in (or nearest to) a convex
/// shape placed at `at`: its fraction along the segment, signed distance
/// and the normal there (golden-section search on the convex distance).
pub fn deepest_on_segment(
    a: &Vector3,
    b: &Vector3,
    shape: &Shape,
    at: &Placement,
) -> (f64, f64, Vector3) {
    let f = |t: f64| at.distance(shape, &(a + (b - a) * t)).0;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..40 {
        if f1 < f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    let t = 0.5 * (lo + hi);
    let (d, n) = at.distance(shape, &(a + (b - a) * t));
    (t, d, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn distances_of_each_shape_by_hand() {
        let s = Shape::Sphere { radius: 2.0 };
        assert!(close(s.distance(&Vector3::new(3.0, 4.0, 0.0)).0, 3.0));
        let c = Shape::Capsule {
            radius: 0.5,
            half_length: 1.0,
        };
        // Beside the axis, and past its end.
        assert!(close(c.distance(&Vector3::new(2.0, 0.3, 0.0)).0, 1.5));
        assert!(close(c.distance(&Vector3::new(0.0, 4.0, 0.0)).0, 2.5));
        let b = Shape::Cuboid {
            half_extents: Vector3::new(1.0, 2.0, 3.0),
        };
        // Outside a corner: the distance to it; inside: to the nearest face.
        let (d, n) = b.distance(&Vector3::new(4.0, 6.0, 3.0));
        assert!(close(d, 5.0) && (n - Vector3::new(0.6, 0.8, 0.0)).norm() < 1e-12);
        let (d, n) = b.distance(&Vector3::new(0.8, 0.0, 0.0));
        assert!(close(d, -0.2) && n == Vector3::x());
        let y = Shape::Cylinder {
            radius: 1.0,
            half_length: 2.0,
        };
        assert!(close(y.distance(&Vector3::new(0.0, 5.0, 0.0)).0, 3.0));
        assert!(close(y.distance(&Vector3::new(3.0, 0.0, 4.0)).0, 4.0));
        // Past the rim: the distance to the circle's edge.
        assert!(close(y.distance(&Vector3::new(4.0, 6.0, 0.0)).0, 5.0));
        let h = Shape::HalfSpace {
            normal: Vector3::new(0.0, 2.0, 0.0),
        };
        assert!(close(h.distance(&Vector3::new(7.0, -0.5, 1.0)).0, -0.5));
        // A plane tilted 45 degrees as a height field: h = x (slope 1).
        let heights: Vec<f64> = (0..9).map(|k| (k % 3) as f64 - 1.0).collect();
        let f = Shape::HeightField {
            heights,
            rows: 3,
            columns: 3,
            spacing: 1.0,
        };
        let (d, n) = f.distance(&Vector3::new(0.5, 1.5, 0.2));
        assert!(close(d, 1.0 / 2f64.sqrt()), "{d}");
        assert!((n - Vector3::new(-1.0, 1.0, 0.0).normalize()).norm() < 1e-12);
        assert_eq!(f.distance(&Vector3::new(5.0, 0.0, 0.0)).0, f64::INFINITY);
    }

    #[test]
    fn a_height_field_is_bilinear_between_its_samples_and_absent_off_its_grid() {
        // 3 columns (x = -2, 0, 2) by 2 rows (z = -1, 1), spacing 2.
        let heights = [0.0, 1.0, 3.0, 2.0, 5.0, 7.0];
        let at = |x, z| height_field_at(&heights, 2, 3, 2.0, x, z);
        // On the samples: the samples.
        assert!(close(at(-2.0, -1.0).unwrap().height, 0.0));
        assert!(close(at(2.0, 1.0).unwrap().height, 7.0));
        // The middle of the first cell: the mean of its corners (0, 1, 2,
        // 5), and its slopes the mean differences over the spacing.
        let middle = at(-1.0, 0.0).unwrap();
        assert!(close(middle.height, 2.0), "{middle:?}");
        assert!(close(
            middle.slope_x,
            ((1.0 - 0.0) + (5.0 - 2.0)) / 2.0 / 2.0
        ));
        assert!(close(
            middle.slope_z,
            ((2.0 - 0.0) + (5.0 - 1.0)) / 2.0 / 2.0
        ));
        // A quarter into the second cell along x on its near edge.
        assert!(close(at(0.5, -1.0).unwrap().height, 1.0 + 0.25 * 2.0));
        assert_eq!(at(2.1, 0.0), None);
        assert_eq!(at(0.0, -1.5), None);
        // The shape's distance agrees: 1 m above the middle of the cell,
        // along its normal.
        let shape = Shape::HeightField {
            heights: heights.to_vec(),
            rows: 2,
            columns: 3,
            spacing: 2.0,
        };
        let (d, n) = Placement::default().distance(&shape, &Vector3::new(-1.0, 3.0, 0.0));
        let normal = Vector3::new(-middle.slope_x, 1.0, -middle.slope_z).normalize();
        assert!(
            close(d, normal.y) && (n - normal).norm() < 1e-12,
            "{d} {n:?}"
        );
    }

    #[test]
    fn the_normals_are_the_distances_gradients() {
        let shapes = [
            Shape::Sphere { radius: 0.7 },
            Shape::Capsule {
                radius: 0.3,
                half_length: 1.0,
            },
            Shape::Cuboid {
                half_extents: Vector3::new(0.5, 0.8, 0.3),
            },
            Shape::Cylinder {
                radius: 0.4,
                half_length: 0.6,
            },
        ];
        let points = [
            Vector3::new(1.3, 0.2, -0.4),
            Vector3::new(-0.2, 1.7, 0.9),
            Vector3::new(0.9, -1.1, 0.1),
        ];
        let h = 1e-6;
        for s in &shapes {
            for p in &points {
                let (_, n) = s.distance(p);
                let grad = Vector3::from_fn(|k, _| {
                    let mut e = Vector3::zeros();
                    e[k] = h;
                    (s.distance(&(p + e)).0 - s.distance(&(p - e)).0) / (2.0 * h)
                });
                assert!(
                    (grad - n).norm() < 1e-5,
                    "{s:?} at {p:?}: {grad:?} vs {n:?}"
                );
            }
        }
    }

    #[test]
    fn bad_sizes_are_named() {
        let e = Shape::Sphere { radius: -1.0 }.validate().unwrap_err();
        assert_eq!(e.field, "radius");
        let e = Shape::HeightField {
            heights: vec![0.0, f64::NAN, 0.0, 0.0],
            rows: 2,
            columns: 2,
            spacing: 1.0,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("heights") && e.to_string().contains("finite"));
        let e = Shape::HeightField {
            heights: vec![0.0; 3],
            rows: 1,
            columns: 3,
            spacing: 1.0,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("at least 2"));
    }

    #[test]
    fn a_particle_bounces_off_a_moving_wall_in_its_frame() {
        // A wall (a box face at x = 0) moving at +2 m/s meets a particle at
        // rest: relative to the wall it approaches at 2 m/s and leaves at
        // e * 2, so from the ground it leaves at 2 + e * 2.
        let wall = Shape::Cuboid {
            half_extents: Vector3::new(1.0, 5.0, 5.0),
        };
        let at = Placement {
            position: Vector3::new(-1.0, 0.0, 0.0),
            velocity: Vector3::new(2.0, 0.0, 0.0),
            ..Default::default()
        };
        let m = GroundMaterial {
            restitution: 0.5,
            friction: 0.0,
            rest_speed: 0.1,
        };
        let (mut x, mut v) = (Vector3::new(0.085, 0.0, 0.0), Vector3::zeros());
        let hit = resolve_particle(&mut x, &mut v, 0.1, &wall, &at, &m, max_push(1e-3)).unwrap();
        assert!(close(x.x, 0.1) && close(hit.depth, 0.015));
        assert!(close(v.x, 2.0 + 0.5 * 2.0), "{v:?}");
        assert!(close(hit.normal_speed_change, 3.0));
        // A deep overlap comes out by at most MAX_PUSH_PER_STEP a step of
        // 1 ms, and by 20 m/s times a longer step.
        let (mut x, mut v) = (Vector3::new(-0.3, 0.0, 0.0), Vector3::zeros());
        resolve_particle(&mut x, &mut v, 0.1, &wall, &at, &m, max_push(1e-3)).unwrap();
        assert!(close(x.x, -0.3 + MAX_PUSH_PER_STEP), "{x:?}");
        let (mut x, mut v) = (Vector3::new(-0.3, 0.0, 0.0), Vector3::zeros());
        resolve_particle(&mut x, &mut v, 0.1, &wall, &at, &m, max_push(0.004)).unwrap();
        assert!(close(x.x, -0.3 + 0.08), "{x:?}");
        assert_eq!(max_push(1e-5), MAX_PUSH_PER_STEP);
    }

    #[test]
    fn the_deepest_point_of_a_segment_across_a_pole() {
        let pole = Shape::Cylinder {
            radius: 0.025,
            half_length: 5.0,
        };
        let at = Placement::at(Vector3::new(0.0, 5.0, 0.0));
        // A segment from (-1, 2, 0.01) to (2, 2, 0.01) passes 1 cm from the axis.
        let (t, d, n) = deepest_on_segment(
            &Vector3::new(-1.0, 2.0, 0.01),
            &Vector3::new(2.0, 2.0, 0.01),
            &pole,
            &at,
        );
        assert!((t - 1.0 / 3.0).abs() < 1e-6, "{t}");
        assert!((d + 0.015).abs() < 1e-6, "{d}");
        assert!((n - Vector3::z()).norm() < 1e-6);
    }
}
