//! Flat triangular foil aerodynamics (report Appendix B, restated in NOTES.md).
//!
//! [`foil_aero`] gives the lift and drag of a triangle in a relative wind and
//! where they act (the centre of pressure, [`centre_of_pressure`]);
//! [`split_onto_anchors`] turns that force into three anchor forces by treating
//! the anchors as one virtual rigid body.

use crate::Vector3;
use nalgebra::Matrix3;
use std::f64::consts::PI;

/// Fraction of each chordwise section from its leading edge at which its
/// force acts (quarter chord).
pub const QUARTER_CHORD: f64 = 0.25;

/// The orthonormal frame of a foil in the wind: binormal (spanwise), tangent
/// (the wind projected into the foil plane) and the normal on the wind's side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoilFrame {
    /// Spanwise unit vector `B = normalize(W x N)`.
    pub binormal: Vector3,
    /// In-plane unit vector along the wind `T = normalize(N x B)`.
    pub tangent: Vector3,
    /// Unit normal on the side the wind blows toward (`N . W > 0`).
    pub normal: Vector3,
}

/// Everything [`foil_aero`] computes for one foil.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoilAero {
    /// Total aerodynamic force `L + D`, N.
    pub force: Vector3,
    /// Lift, N.
    pub lift: Vector3,
    /// Drag, N.
    pub drag: Vector3,
    /// Centre of pressure, m.
    pub centre_of_pressure: Vector3,
    /// Angle of attack, rad, in `[0, pi/2]`.
    pub alpha: f64,
    /// Lift coefficient.
    pub c_l: f64,
    /// Drag coefficient.
    pub c_d: f64,
    /// Area, m^2.
    pub area: f64,
    /// Aspect ratio `span^2 / area`.
    pub aspect: f64,
    /// The foil's frame in the wind.
    pub frame: FoilFrame,
}

/// Area of the triangle `x`, m^2.
pub fn triangle_area(x: &[Vector3; 3]) -> f64 {
    (x[1] - x[0]).cross(&(x[0] - x[2])).norm() / 2.0
}

/// Which lift and drag coefficients a foil uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FoilModel {
    /// The report's (Appendix B): [`coefficients`]. Its lift keeps growing
    /// up to 90 degrees; it does not stall.
    #[default]
    Report,
    /// A low-aspect-ratio flat plate that stalls: [`flat_plate_coefficients`].
    FlatPlate,
}

impl FoilModel {
    /// Lift and drag coefficients at angle of attack `alpha` (rad, in
    /// `[0, pi/2]`) for aspect ratio `aspect`.
    pub fn coefficients(self, alpha: f64, aspect: f64) -> (f64, f64) {
        match self {
            FoilModel::Report => coefficients(alpha, aspect),
            FoilModel::FlatPlate => flat_plate_coefficients(alpha, aspect),
        }
    }
}

/// The flat plate's zero-lift drag (skin friction).
pub const FLAT_PLATE_CD0: f64 = 0.02;

/// The angle (degrees) at which a flat plate of aspect ratio `aspect`
/// stalls: through (0.5, 45), (1, 40), (2, 20), (3, 15), linear between them
/// and constant outside; after the maximum-lift angles of thin rectangular
/// plates measured by Torres and Mueller (AIAA Journal 42(5), 2004, at
/// Re = 1e5), which stall later the lower the aspect ratio.
pub fn flat_plate_stall_angle(aspect: f64) -> f64 {
    const POINTS: [(f64, f64); 4] = [(0.5, 45.0), (1.0, 40.0), (2.0, 20.0), (3.0, 15.0)];
    // NaN and anything at or below the first point take its angle.
    if aspect.partial_cmp(&POINTS[0].0) != Some(std::cmp::Ordering::Greater) {
        return POINTS[0].1;
    }
    for w in POINTS.windows(2) {
        let ((a0, s0), (a1, s1)) = (w[0], w[1]);
        if aspect <= a1 {
            return s0 + (s1 - s0) * (aspect - a0) / (a1 - a0);
        }
    }
    POINTS[3].1
}

/// A low-aspect-ratio flat plate over 0 to 90 degrees, in its normal force
/// (a sharp flat plate has no leading-edge suction):
/// - attached, Polhamus's decomposition: `C_N = K_p sin a cos a + K_v sin^2 a`,
///   with Helmbold's low-aspect-ratio lift slope `K_p = 2 pi A / (2 + sqrt(A^2 + 4))`
///   and the vortex-lift constant `K_v = pi`;
/// - stalled, Viterna and Corrigan's flat plate: `C_N = C_D,max sin a`,
///   `C_D,max = 1.11 + 0.018 A`;
/// - blended by `w = 1 / (1 + exp((a - a_s) / 4 deg))` about the stall angle
///   [`flat_plate_stall_angle`], so the curves are smooth;
/// - `C_L = C_N cos a`, `C_D = C_D0 cos^2 a + C_N sin a`.
///
/// At aspect ratio 1 the lift peaks at about 1.2 near 34 degrees, at 2 at
/// about 0.76 near 19 degrees; at 90 degrees the lift is 0 and the drag
/// `C_D,max`.
pub fn flat_plate_coefficients(alpha: f64, aspect: f64) -> (f64, f64) {
    let a = aspect.max(1e-3);
    let k_p = 2.0 * PI * a / (2.0 + (a * a + 4.0).sqrt());
    let k_v = PI;
    let (s, c) = alpha.sin_cos();
    let attached = k_p * s * c + k_v * s * s;
    let stalled = (1.11 + 0.018 * a) * s;
    let w = 1.0 / (1.0 + ((alpha.to_degrees() - flat_plate_stall_angle(a)) / 4.0).exp());
    let c_n = w * attached + (1.0 - w) * stalled;
    (c_n * c, FLAT_PLATE_CD0 * c * c + c_n * s)
}

/// Lift and drag coefficients at angle of attack `alpha` for aspect ratio `aspect`:
/// `c_l0 = 2 pi alpha`, `c_d0 = 1.28 sin alpha`, `c_l = c_l0 / (1 + c_l0 / (pi a))`,
/// `c_d = c_d0 + c_l^2 / (0.7 pi a)`.
pub fn coefficients(alpha: f64, aspect: f64) -> (f64, f64) {
    let c_l0 = 2.0 * PI * alpha;
    let c_d0 = 1.28 * alpha.sin();
    let c_l = c_l0 / (1.0 + c_l0 / (PI * aspect));
    let c_d = c_d0 + c_l * c_l / (0.7 * PI * aspect);
    (c_l, c_d)
}

/// Aerodynamic force on the triangle with corners `x` moving at `v` in wind
/// `wind` (m/s), air density `rho` (kg/m^3), with the report's coefficients.
/// `None` when the triangle is degenerate, there is no relative wind, or the
/// wind lies in its plane.
pub fn foil_aero(x: &[Vector3; 3], v: &[Vector3; 3], wind: &Vector3, rho: f64) -> Option<FoilAero> {
    foil_aero_with(x, v, wind, rho, FoilModel::Report)
}

/// [`foil_aero`] with the coefficients of `model`.
pub fn foil_aero_with(
    x: &[Vector3; 3],
    v: &[Vector3; 3],
    wind: &Vector3,
    rho: f64,
    model: FoilModel,
) -> Option<FoilAero> {
    let w = wind - (v[0] + v[1] + v[2]) / 3.0;
    let speed = w.norm();
    let n = (x[1] - x[0]).cross(&(x[0] - x[2]));
    let twice_area = n.norm();
    if speed <= f64::MIN_POSITIVE || twice_area <= f64::MIN_POSITIVE {
        return None;
    }
    let side = n.dot(&w);
    if side == 0.0 || !side.is_finite() {
        return None;
    }
    let normal = n * side.signum() / twice_area;
    let w_hat = w / speed;
    let frame = frame_in_wind(x, &normal, &w_hat);
    let alpha = normal.dot(&w_hat).clamp(0.0, 1.0).asin();
    let lift_dir = normal - w_hat * normal.dot(&w_hat);
    let lift_norm = lift_dir.norm();
    let lift_hat = if lift_norm > 1e-12 {
        lift_dir / lift_norm
    } else {
        Vector3::zeros()
    };
    let area = twice_area / 2.0;
    let span = [x[1] - x[0], x[2] - x[1], x[0] - x[2]]
        .iter()
        .map(|e| e.dot(&frame.binormal).abs())
        .fold(0.0, f64::max);
    let aspect = span * span / area;
    let (c_l, c_d) = model.coefficients(alpha, aspect);
    let q_area = 0.5 * rho * speed * speed * area;
    let lift = lift_hat * (c_l * q_area);
    let drag = w_hat * (c_d * q_area);
    Some(FoilAero {
        force: lift + drag,
        lift,
        drag,
        centre_of_pressure: centre_of_pressure(x, &frame, QUARTER_CHORD),
        alpha,
        c_l,
        c_d,
        area,
        aspect,
        frame,
    })
}

/// The frame `B = W x N`, `T = N x B`; when the wind is along the normal
/// (`B` vanishes) any in-plane pair will do, taken from the first edge.
fn frame_in_wind(x: &[Vector3; 3], normal: &Vector3, w_hat: &Vector3) -> FoilFrame {
    let b = w_hat.cross(normal);
    let binormal = if b.norm() > 1e-9 {
        b.normalize()
    } else {
        let e = x[1] - x[0];
        (e - normal * e.dot(normal)).normalize()
    };
    FoilFrame {
        binormal,
        tangent: normal.cross(&binormal).normalize(),
        normal: *normal,
    }
}

/// Centre of pressure of the triangle `x` in `frame`: each spanwise section
/// carries force in proportion to its chord, acting `quarter` of the chord
/// behind its leading edge (smaller tangent coordinate). Exact: the integrands
/// are quadratic on each side of the middle vertex, where Simpson's rule is exact.
pub fn centre_of_pressure(x: &[Vector3; 3], frame: &FoilFrame, quarter: f64) -> Vector3 {
    let bt = |q: &Vector3| (q.dot(&frame.binormal), q.dot(&frame.tangent));
    let mut pts = [bt(&x[0]), bt(&x[1]), bt(&x[2])];
    pts.sort_by(|p, q| p.0.total_cmp(&q.0));
    let (k_b, k_t) = pts[1];
    let (j_b, j_t) = (pts[0].0 - k_b, pts[0].1 - k_t);
    let (l_b, l_t) = (pts[2].0 - k_b, pts[2].1 - k_t);
    let lerp = |b: f64, b0: f64, t0: f64, b1: f64, t1: f64| {
        if b1 == b0 {
            t0
        } else {
            t0 + (t1 - t0) * (b - b0) / (b1 - b0)
        }
    };
    // Section at b: (chord, leading edge), on the J-side or the L-side piece.
    let section = |b: f64, l_side: bool| {
        let t_long = lerp(b, j_b, j_t, l_b, l_t);
        let t_short = if l_side {
            lerp(b, 0.0, 0.0, l_b, l_t)
        } else {
            lerp(b, j_b, j_t, 0.0, 0.0)
        };
        ((t_long - t_short).abs(), t_long.min(t_short))
    };
    let (mut area, mut moment_b, mut moment_t) = (0.0, 0.0, 0.0);
    for (lo, hi, l_side) in [(j_b, 0.0, false), (0.0, l_b, true)] {
        let h = hi - lo;
        if h <= 0.0 {
            continue;
        }
        for (b, weight) in [(lo, 1.0), ((lo + hi) / 2.0, 4.0), (hi, 1.0)] {
            let (chord, lead) = section(b, l_side);
            let w = weight * h / 6.0;
            area += w * chord;
            moment_b += w * b * chord;
            moment_t += w * chord * (lead + quarter * chord);
        }
    }
    let (p_b, p_t) = (k_b + moment_b / area, k_t + moment_t / area);
    // The normal coordinate is that of the plane through the corners.
    let p_n = x[0].dot(&frame.normal);
    frame.binormal * p_b + frame.tangent * p_t + frame.normal * p_n
}

/// Splits a force `force` acting at `point` onto three anchors at `x` with
/// velocities `v` and masses `m`, as if they were one rigid body: each gets
/// `m_i (a_G + alpha x r_i)` with `a_G = F / M` and `I alpha = p x F - omega x I omega`.
/// `None` when the inertia is singular (collinear anchors or a zero mass).
pub fn split_onto_anchors(
    x: &[Vector3; 3],
    v: &[Vector3; 3],
    m: &[f64; 3],
    force: &Vector3,
    point: &Vector3,
) -> Option<[Vector3; 3]> {
    let total = m[0] + m[1] + m[2];
    let g = (x[0] * m[0] + x[1] * m[1] + x[2] * m[2]) / total;
    let v_g = (v[0] * m[0] + v[1] * m[1] + v[2] * m[2]) / total;
    let r = [x[0] - g, x[1] - g, x[2] - g];
    let mut inertia = Matrix3::zeros();
    let mut momentum = Vector3::zeros();
    for i in 0..3 {
        inertia += (Matrix3::identity() * r[i].norm_squared() - r[i] * r[i].transpose()) * m[i];
        momentum += r[i].cross(&(v[i] - v_g)) * m[i];
    }
    let chol = inertia.cholesky()?;
    let omega = chol.solve(&momentum);
    let torque = (point - g).cross(force) - omega.cross(&(inertia * omega));
    let alpha = chol.solve(&torque);
    let a_g = force / total;
    let out = [
        (a_g + alpha.cross(&r[0])) * m[0],
        (a_g + alpha.cross(&r[1])) * m[1],
        (a_g + alpha.cross(&r[2])) * m[2],
    ];
    out.iter()
        .all(|f| f.iter().all(|c| c.is_finite()))
        .then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lift coefficient's peak over 0-90 degrees: (degrees, c_l).
    fn peak(model: FoilModel, aspect: f64) -> (f64, f64) {
        (0..=900)
            .map(|d| {
                let deg = f64::from(d) / 10.0;
                (deg, model.coefficients(deg.to_radians(), aspect).0)
            })
            .fold((0.0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a })
    }

    #[test]
    fn the_flat_plate_stalls_where_low_aspect_ratio_plates_do() {
        // Aspect ratio 1: the peak near 34 degrees at about 1.2 (the blend
        // puts it a few degrees before the 40-degree stall angle).
        let (at, c_l) = peak(FoilModel::FlatPlate, 1.0);
        assert!(
            (30.0..=40.0).contains(&at) && (1.1..=1.3).contains(&c_l),
            "{at} {c_l}"
        );
        // Aspect ratio 2 stalls earlier and lower.
        let (at2, c_l2) = peak(FoilModel::FlatPlate, 2.0);
        assert!(
            (15.0..=22.0).contains(&at2) && (0.7..=0.85).contains(&c_l2),
            "{at2} {c_l2}"
        );
        // By hand at 10 degrees, A = 2 (w = 0.92414):
        // K_p = 4 pi / (2 + sqrt 8) = 2.60258, C_N,a = 0.35953 (+ pi sin^2) ,
        // stalled 1.146 sin 10 = 0.19900.
        let (c_l, c_d) = flat_plate_coefficients(10f64.to_radians(), 2.0);
        let (s, c) = 10f64.to_radians().sin_cos();
        let attached = 2.602_582 * s * c + PI * s * s;
        let w = 1.0 / (1.0 + (-10.0f64 / 4.0).exp());
        let c_n = w * attached + (1.0 - w) * 1.146 * s;
        assert!((c_l - c_n * c).abs() < 1e-5, "{c_l}");
        assert!((c_d - (0.02 * c * c + c_n * s)).abs() < 1e-5, "{c_d}");
        // No lift and skin friction at 0; no lift and full normal drag at 90.
        assert_eq!(flat_plate_coefficients(0.0, 2.0), (0.0, FLAT_PLATE_CD0));
        let (l90, d90) = flat_plate_coefficients(PI / 2.0, 1.5);
        assert!(l90.abs() < 1e-12 && (d90 - (1.11 + 0.018 * 1.5)).abs() < 1e-5);
        // Smooth: no jump between neighbouring tenths of a degree.
        for a in [0.5, 1.0, 2.0, 3.0] {
            for d in 0..900 {
                let x = |d: i32| flat_plate_coefficients(f64::from(d).to_radians() / 10.0, a);
                let (l0, d0) = x(d);
                let (l1, d1) = x(d + 1);
                assert!(
                    (l1 - l0).abs() < 0.01 && (d1 - d0).abs() < 0.01,
                    "A {a} at {d}"
                );
            }
        }
        // The report's model, for contrast, has no stall: it rises to 90.
        assert!(peak(FoilModel::Report, 2.0).0 > 89.0);
    }

    #[test]
    fn stall_angle_follows_the_aspect_ratio() {
        assert_eq!(flat_plate_stall_angle(0.2), 45.0);
        assert_eq!(flat_plate_stall_angle(1.0), 40.0);
        assert_eq!(flat_plate_stall_angle(1.5), 30.0);
        assert_eq!(flat_plate_stall_angle(2.5), 17.5);
        assert_eq!(flat_plate_stall_angle(10.0), 15.0);
        assert_eq!(flat_plate_stall_angle(f64::NAN), 45.0);
    }

    const RHO: f64 = 1.225;

    fn flat_triangle() -> [Vector3; 3] {
        // In the y-z plane, apex upwind.
        [
            Vector3::new(0.0, 0.0, -1.0),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(0.0, 2.0, 0.0),
        ]
    }

    /// Rotates the points about the z axis by `angle`.
    fn rotate_z(x: &[Vector3; 3], angle: f64) -> [Vector3; 3] {
        let r = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), angle);
        [r * x[0], r * x[1], r * x[2]]
    }

    #[test]
    fn angle_coefficients_and_directions_at_several_angles() {
        let z = [Vector3::zeros(); 3];
        let wind = Vector3::new(6.0, 0.0, 0.0);
        // A plate in the x-z plane (normal along y), tilted nose-up by alpha about z
        // (the wind blows along +x, so nose-up lowers the +x end).
        let plate = [
            Vector3::new(-1.0, 0.0, -1.0),
            Vector3::new(-1.0, 0.0, 1.0),
            Vector3::new(1.0, 0.0, 0.0),
        ];
        for deg in [5.0f64, 15.0, 30.0, 60.0, 85.0] {
            let a = deg.to_radians();
            let x = rotate_z(&plate, -a);
            let aero = foil_aero(&x, &z, &wind, RHO).unwrap();
            assert!((aero.alpha - a).abs() < 1e-12, "alpha at {deg}");
            // Area 2 m^2; span along z is 2 m, aspect 2.
            assert!((aero.area - 2.0).abs() < 1e-12);
            assert!((aero.aspect - 2.0).abs() < 1e-12);
            let c_l0 = 2.0 * PI * a;
            let c_l = c_l0 / (1.0 + c_l0 / (2.0 * PI));
            let c_d = 1.28 * a.sin() + c_l * c_l / (0.7 * PI * 2.0);
            assert!((aero.c_l - c_l).abs() < 1e-12 && (aero.c_d - c_d).abs() < 1e-12);
            let q = 0.5 * RHO * 36.0 * 2.0;
            // Drag along the wind; lift perpendicular to it, upward for a nose-up plate.
            assert!((aero.drag - Vector3::new(c_d * q, 0.0, 0.0)).norm() < 1e-9);
            assert!(
                (aero.lift - Vector3::new(0.0, c_l * q, 0.0)).norm() < 1e-9,
                "{deg}: {:?}",
                aero.lift
            );
        }
    }

    #[test]
    fn no_force_edge_on_or_without_wind() {
        let z = [Vector3::zeros(); 3];
        let plate = [
            Vector3::new(-1.0, 0.0, -1.0),
            Vector3::new(-1.0, 0.0, 1.0),
            Vector3::new(1.0, 0.0, 0.0),
        ];
        assert!(foil_aero(&plate, &z, &Vector3::new(6.0, 0.0, 0.0), RHO).is_none());
        assert!(foil_aero(&plate, &z, &Vector3::zeros(), RHO).is_none());
        let line = [Vector3::zeros(), Vector3::x(), Vector3::x() * 2.0];
        assert!(foil_aero(&line, &z, &Vector3::y(), RHO).is_none());
    }

    #[test]
    fn flat_plate_across_the_wind_has_pure_drag() {
        let z = [Vector3::zeros(); 3];
        let aero = foil_aero(&flat_triangle(), &z, &Vector3::new(5.0, 0.0, 0.0), RHO).unwrap();
        assert!((aero.alpha - PI / 2.0).abs() < 1e-9);
        assert!(aero.lift.norm() < 1e-6);
        assert!(aero.drag.x > 0.0);
    }

    #[test]
    fn relative_wind_uses_the_mean_corner_velocity() {
        let plate = rotate_z(
            &[
                Vector3::new(-1.0, 0.0, -1.0),
                Vector3::new(-1.0, 0.0, 1.0),
                Vector3::new(1.0, 0.0, 0.0),
            ],
            0.2,
        );
        let v = [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(0.0, 0.0, 0.0),
        ];
        let moving = foil_aero(&plate, &v, &Vector3::new(7.0, 0.0, 0.0), RHO).unwrap();
        let still = foil_aero(
            &plate,
            &[Vector3::zeros(); 3],
            &Vector3::new(6.0, 0.0, 0.0),
            RHO,
        )
        .unwrap();
        assert!((moving.force - still.force).norm() < 1e-9);
    }

    /// Centre of pressure by dense midpoint quadrature over spanwise slices,
    /// intersecting each slice with the three edges directly.
    fn cop_by_quadrature(x: &[Vector3; 3], frame: &FoilFrame) -> Vector3 {
        let pts: Vec<(f64, f64)> = x
            .iter()
            .map(|q| (q.dot(&frame.binormal), q.dot(&frame.tangent)))
            .collect();
        let b_min = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let b_max = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let slices = 200_000;
        let h = (b_max - b_min) / slices as f64;
        let (mut area, mut mb, mut mt) = (0.0, 0.0, 0.0);
        for s in 0..slices {
            let b = b_min + (s as f64 + 0.5) * h;
            let mut ts = vec![];
            for e in 0..3 {
                let (p, q) = (pts[e], pts[(e + 1) % 3]);
                let (lo, hi) = if p.0 < q.0 { (p, q) } else { (q, p) };
                if b >= lo.0 && b <= hi.0 && hi.0 > lo.0 {
                    ts.push(lo.1 + (hi.1 - lo.1) * (b - lo.0) / (hi.0 - lo.0));
                }
            }
            let u = ts.iter().cloned().fold(f64::INFINITY, f64::min);
            let v = ts.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let c = v - u;
            area += c * h;
            mb += b * c * h;
            mt += c * (u + QUARTER_CHORD * c) * h;
        }
        frame.binormal * (mb / area)
            + frame.tangent * (mt / area)
            + frame.normal * x[0].dot(&frame.normal)
    }

    #[test]
    fn centre_of_pressure_matches_dense_quadrature() {
        let z = [Vector3::zeros(); 3];
        let triangles = [
            [
                Vector3::new(0.3, 0.1, -1.2),
                Vector3::new(-0.2, 0.4, 1.7),
                Vector3::new(2.1, -0.3, 0.2),
            ],
            [
                Vector3::new(0.0, 0.0, 0.0),
                Vector3::new(1.0, 0.2, 3.0),
                Vector3::new(-0.5, 0.1, 2.9),
            ],
            [
                Vector3::new(1.0, 2.0, 3.0),
                Vector3::new(1.5, 2.8, 3.1),
                Vector3::new(0.2, 2.2, 4.5),
            ],
        ];
        for (i, x) in triangles.iter().enumerate() {
            for wind in [
                Vector3::new(6.0, 0.0, 0.0),
                Vector3::new(4.0, 2.0, -1.0),
                Vector3::new(-1.0, 0.5, 3.0),
            ] {
                let Some(aero) = foil_aero(x, &z, &wind, RHO) else {
                    continue;
                };
                let exact = aero.centre_of_pressure;
                let dense = cop_by_quadrature(x, &aero.frame);
                assert!(
                    (exact - dense).norm() < 1e-8,
                    "triangle {i}, wind {wind:?}: {exact:?} vs {dense:?}"
                );
                // The spanwise coordinate is the centroid's.
                let centroid = (x[0] + x[1] + x[2]) / 3.0;
                assert!((exact - centroid).dot(&aero.frame.binormal).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn centre_of_pressure_of_a_simple_triangle_by_hand() {
        // Apex upwind at t = 0, base at t = 2 spanning b in [-1, 1]: the section at
        // b runs from u = 2|b| to 2, chord c = 2 - 2|b|. On [0, 1]:
        // int c u db = 2/3, int c^2/4 db = 1/3, int c db = 1, so P_t = 1, P_b = 0.
        let x = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(-1.0, 0.0, 2.0),
            Vector3::new(1.0, 0.0, 2.0),
        ];
        let frame = FoilFrame {
            binormal: Vector3::x(),
            tangent: Vector3::z(),
            normal: Vector3::y(),
        };
        let p = centre_of_pressure(&x, &frame, 0.25);
        assert!((p - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-12, "{p:?}");
    }

    #[test]
    fn split_reproduces_force_and_moment() {
        let x = [
            Vector3::new(0.3, 0.1, -1.2),
            Vector3::new(-0.2, 0.4, 1.7),
            Vector3::new(2.1, -0.3, 0.2),
        ];
        let m = [0.1, 0.25, 0.05];
        let f = Vector3::new(3.0, 10.0, -2.0);
        let p = Vector3::new(0.5, 0.1, 0.4);
        let still = [Vector3::zeros(); 3];
        let parts = split_onto_anchors(&x, &still, &m, &f, &p).unwrap();
        let sum: Vector3 = parts.iter().sum();
        assert!((sum - f).norm() < 1e-12);
        let g = (x[0] * m[0] + x[1] * m[1] + x[2] * m[2]) / (m[0] + m[1] + m[2]);
        let moment: Vector3 = (0..3).map(|i| (x[i] - g).cross(&parts[i])).sum();
        assert!((moment - (p - g).cross(&f)).norm() < 1e-12);
        // Spinning: the total force is still exact.
        let v = [
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(0.0, -1.0, 0.5),
            Vector3::new(1.0, 0.0, 0.0),
        ];
        let spun = split_onto_anchors(&x, &v, &m, &f, &p).unwrap();
        let sum: Vector3 = spun.iter().sum();
        assert!((sum - f).norm() < 1e-12);
    }

    #[test]
    fn split_refuses_collinear_anchors() {
        let x = [Vector3::zeros(), Vector3::x(), Vector3::x() * 2.0];
        assert!(
            split_onto_anchors(
                &x,
                &[Vector3::zeros(); 3],
                &[1.0; 3],
                &Vector3::y(),
                &Vector3::x()
            )
            .is_none()
        );
    }
}
