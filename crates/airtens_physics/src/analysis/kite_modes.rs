//! A kite's modes named by what they do. Each mode's shape (mass-weighted)
//! is split into the best-fitting rigid motion of the kite and what is left
//! (deformation). The rigid part is split into translations across the
//! wind window (lateral), up and down it (elevation) and along the tether
//! (radial), and rotations about the spine (roll), the spar (pitch) and the
//! sail's normal (yaw). A mode that is mostly deformation is named by where
//! it stores its strain energy: a rod's bending (by the rod's name), the
//! rods' stretch, the cables or the tether.

use super::linear::{Linearisation, Mode};
use super::trim::{Trim, TrimError, TrimOptions};
use crate::Vector3;
use crate::sim::{ForceTerm, KiteId, Simulation};
use nalgebra::{Complex, Matrix3, Vector3 as V3};
use std::fmt;

/// What a mode does.
#[derive(Clone, Debug, PartialEq)]
pub enum ModeKind {
    /// The kite swings across the wind window.
    LateralSwing,
    /// The kite swings up and down the window.
    ElevationSwing,
    /// The kite bounces along the tether.
    TetherStretch,
    /// Rotation about the spine.
    Roll,
    /// Rotation about the spar.
    Pitch,
    /// Rotation about the sail's normal.
    Yaw,
    /// A rod bends (the rod's name).
    RodBending(String),
    /// The rods stretch along their length.
    RodStretch,
    /// The cables stretch.
    CableStretch,
}

impl fmt::Display for ModeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModeKind::LateralSwing => write!(f, "lateral swing"),
            ModeKind::ElevationSwing => write!(f, "elevation swing"),
            ModeKind::TetherStretch => write!(f, "tether stretch"),
            ModeKind::Roll => write!(f, "roll"),
            ModeKind::Pitch => write!(f, "pitch"),
            ModeKind::Yaw => write!(f, "yaw"),
            ModeKind::RodBending(rod) => write!(f, "{rod} bending"),
            ModeKind::RodStretch => write!(f, "rod stretch"),
            ModeKind::CableStretch => write!(f, "cable stretch"),
        }
    }
}

/// How a mode's motion divides (fractions of `sum m |shape|^2`, summing to 1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotionShares {
    /// Translation across the wind window.
    pub lateral: f64,
    /// Translation up and down the window.
    pub elevation: f64,
    /// Translation along the tether.
    pub radial: f64,
    /// Rotation about the spine.
    pub roll: f64,
    /// Rotation about the spar.
    pub pitch: f64,
    /// Rotation about the normal.
    pub yaw: f64,
    /// Whatever no rigid motion explains.
    pub deformation: f64,
}

/// A kite's mode with its name.
#[derive(Clone, Debug)]
pub struct KiteMode {
    /// The mode.
    pub mode: Mode,
    /// What it does.
    pub kind: ModeKind,
    /// How its motion divides.
    pub shares: MotionShares,
}

impl KiteMode {
    /// One line: name, frequency, damping ratio, growth rate.
    pub fn describe(&self) -> String {
        format!(
            "{} ({:.3} Hz, damping ratio {:+.3}, growth rate {:+.4}/s)",
            self.kind,
            self.mode.frequency(),
            self.mode.damping_ratio(),
            self.mode.growth_rate()
        )
    }
}

/// A kite's trim and its named modes, least stable first.
#[derive(Clone, Debug)]
pub struct KiteStability {
    /// The trim.
    pub trim: Trim,
    /// Tether elevation at the trim, degrees.
    pub elevation: f64,
    /// Tether tension at the trim, N.
    pub tether_tension: f64,
    /// The linearisation about the trim.
    pub linearisation: Linearisation,
    /// The modes, the largest real part first.
    pub modes: Vec<KiteMode>,
}

/// Modes above this frequency are the rods' and cables' own vibrations,
/// not the kite's flight, Hz.
pub const FLIGHT_MODE_MAX_HZ: f64 = 20.0;

impl KiteStability {
    /// The least-damped mode (the largest real part).
    pub fn least_damped(&self) -> Option<&KiteMode> {
        self.modes.first()
    }

    /// The least-damped mode below [`FLIGHT_MODE_MAX_HZ`]: the kite's own
    /// least stable motion.
    pub fn least_damped_flight_mode(&self) -> Option<&KiteMode> {
        self.modes
            .iter()
            .find(|m| m.mode.frequency() < FLIGHT_MODE_MAX_HZ)
    }

    /// Whether every mode decays.
    pub fn is_stable(&self) -> bool {
        self.modes.iter().all(|m| m.mode.growth_rate() < 0.0)
    }
}

/// Why a kite's stability could not be analysed.
#[derive(Clone, Debug, PartialEq)]
pub enum StabilityError {
    /// No such kite.
    NoKite,
    /// No trim.
    Trim(TrimError),
    /// No linearisation or eigen-solve.
    Linear(super::linear::LinearError),
}

impl fmt::Display for StabilityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StabilityError::NoKite => write!(f, "no such kite"),
            StabilityError::Trim(e) => e.fmt(f),
            StabilityError::Linear(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for StabilityError {}

impl Simulation {
    /// Trims the simulation (see [`Simulation::trim`]), linearises it there
    /// and names the modes of `kite`: the stability analysis of a kite.
    pub fn kite_stability(
        &mut self,
        kite: KiteId,
        options: &TrimOptions,
    ) -> Result<KiteStability, StabilityError> {
        if self.kite(kite).is_none() {
            return Err(StabilityError::NoKite);
        }
        let trim = self.trim(options).map_err(StabilityError::Trim)?;
        let linearisation = self.linearise().map_err(StabilityError::Linear)?;
        let modes = linearisation.modes().map_err(StabilityError::Linear)?;
        let frame = KiteFrame::of(self, kite).ok_or(StabilityError::NoKite)?;
        let sample = self.kite(kite).and_then(|k| k.sample().cloned());
        let modes = modes
            .into_iter()
            .map(|m| frame.name(self, &linearisation, m))
            .collect();
        Ok(KiteStability {
            trim,
            elevation: sample.as_ref().map_or(f64::NAN, |s| s.elevation),
            tether_tension: sample.as_ref().map_or(f64::NAN, |s| s.tether_tension),
            linearisation,
            modes,
        })
    }
}

/// The kite's axes at its trim.
struct KiteFrame {
    lateral: Vector3,
    up_window: Vector3,
    radial: Vector3,
    spine: Vector3,
    spar: Vector3,
    normal: Vector3,
    particles: Vec<crate::sim::ParticleId>,
}

impl KiteFrame {
    fn of(sim: &Simulation, kite: KiteId) -> Option<KiteFrame> {
        let parts = sim.kite(kite)?.parts().clone();
        let ends = |rod| {
            let r = sim.rod(rod)?;
            let (a, b) = (r.nodes().first()?, r.nodes().last()?);
            Some(sim.particle(*a)?.position - sim.particle(*b)?.position)
        };
        let spine = ends(parts.spine)?.try_normalize(1e-12)?;
        let spar = ends(parts.spar)?;
        let normal = spar.cross(&spine).try_normalize(1e-12)?;
        let spar = normal.cross(&spine);
        let tether = sim.kite(kite)?.sample()?.tether;
        let radial = tether.try_normalize(1e-12)?;
        let lateral = radial
            .cross(&Vector3::y())
            .try_normalize(1e-12)
            .unwrap_or_else(Vector3::z);
        let up_window = lateral.cross(&radial);
        let mut particles = parts.particles.clone();
        for rod in &parts.rods {
            if let Some(r) = sim.rod(*rod) {
                particles.extend_from_slice(r.nodes());
            }
        }
        Some(KiteFrame {
            lateral,
            up_window,
            radial,
            spine,
            spar,
            normal,
            particles,
        })
    }

    fn name(&self, sim: &Simulation, lin: &Linearisation, mode: Mode) -> KiteMode {
        let shares = self.shares(lin, &mode);
        let rigid = [
            (shares.lateral, ModeKind::LateralSwing),
            (shares.elevation, ModeKind::ElevationSwing),
            (shares.radial, ModeKind::TetherStretch),
            (shares.roll, ModeKind::Roll),
            (shares.pitch, ModeKind::Pitch),
            (shares.yaw, ModeKind::Yaw),
        ];
        let kind = if shares.deformation < 0.5 {
            rigid
                .into_iter()
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, k)| k)
                .unwrap_or(ModeKind::LateralSwing)
        } else {
            strain_kind(sim, lin, &mode)
        };
        KiteMode { mode, kind, shares }
    }

    fn shares(&self, lin: &Linearisation, mode: &Mode) -> MotionShares {
        let zero = Complex::new(0.0, 0.0);
        let mut total = 0.0;
        let (mut mass, mut centre) = (0.0, Vector3::zeros());
        let mut points = Vec::new();
        for (k, id) in lin.particles.iter().enumerate() {
            let m = lin.masses[3 * k];
            let s = &mode.shape;
            let p = V3::new(s[3 * k], s[3 * k + 1], s[3 * k + 2]);
            total += m * (p[0].norm_sqr() + p[1].norm_sqr() + p[2].norm_sqr());
            if self.particles.contains(id) {
                let x = Vector3::new(
                    lin.positions[3 * k],
                    lin.positions[3 * k + 1],
                    lin.positions[3 * k + 2],
                );
                mass += m;
                centre += x * m;
                points.push((m, x, p));
            }
        }
        if mass <= 0.0 || total <= 0.0 {
            return MotionShares {
                deformation: 1.0,
                ..Default::default()
            };
        }
        centre /= mass;
        let mut t = V3::new(zero, zero, zero);
        let mut moment = V3::new(zero, zero, zero);
        let mut inertia = Matrix3::<f64>::zeros();
        for (m, x, p) in &points {
            let r = x - centre;
            t += p * Complex::new(*m, 0.0);
            let rc = r.map(|v| Complex::new(v, 0.0));
            moment += rc.cross(p) * Complex::new(*m, 0.0);
            inertia += (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * *m;
        }
        t /= Complex::new(mass, 0.0);
        let omega = match inertia.try_inverse() {
            Some(inv) => inv.map(|v| Complex::new(v, 0.0)) * moment,
            None => V3::new(zero, zero, zero),
        };
        let along =
            |e: &Vector3, v: &V3<Complex<f64>>| (v[0] * e.x + v[1] * e.y + v[2] * e.z).norm_sqr();
        let rotation = |e: &Vector3| along(e, &omega) * (e.transpose() * inertia * e)[0];
        let translations = [
            along(&self.lateral, &t) * mass,
            along(&self.up_window, &t) * mass,
            along(&self.radial, &t) * mass,
        ];
        let rotations = [
            rotation(&self.spine),
            rotation(&self.spar),
            rotation(&self.normal),
        ];
        // The rigid part's own measure (cross terms of the rotation left out
        // of the split, so scale the split to it).
        let rot_total = {
            let i = inertia.map(|v| Complex::new(v, 0.0));
            let io = i * omega;
            (omega[0].conj() * io[0] + omega[1].conj() * io[1] + omega[2].conj() * io[2]).re
        };
        let split: f64 = rotations.iter().sum();
        let scale = if split > 0.0 { rot_total / split } else { 0.0 };
        let rigid = translations.iter().sum::<f64>() + rot_total;
        MotionShares {
            lateral: translations[0] / total,
            elevation: translations[1] / total,
            radial: translations[2] / total,
            roll: rotations[0] * scale / total,
            pitch: rotations[1] * scale / total,
            yaw: rotations[2] * scale / total,
            deformation: ((total - rigid) / total).clamp(0.0, 1.0),
        }
    }
}

/// The strain energy `|s^H K s| / 2` of a shape in a stiffness.
fn energy(k: &nalgebra::DMatrix<f64>, s: &nalgebra::DVector<Complex<f64>>, only: &[usize]) -> f64 {
    let mut e = Complex::new(0.0, 0.0);
    for &i in only {
        for &j in only {
            e += s[i].conj() * s[j] * k[(i, j)];
        }
    }
    0.5 * e.re.abs()
}

fn strain_kind(sim: &Simulation, lin: &Linearisation, mode: &Mode) -> ModeKind {
    let everything: Vec<usize> = (0..lin.dofs()).collect();
    let stiffness = |term| {
        lin.term_stiffness
            .iter()
            .find(|(t, _)| *t == term)
            .map(|(_, k)| k)
    };
    let mut candidates = Vec::new();
    if let Some(k) = stiffness(ForceTerm::RodBending) {
        for (rod, nodes) in &lin.rods {
            let only: Vec<usize> = nodes
                .iter()
                .flatten()
                .flat_map(|&i| [i, i + 1, i + 2])
                .collect();
            let name = sim
                .rod(*rod)
                .map_or_else(|| format!("{rod:?}"), |r| r.label.clone());
            candidates.push((energy(k, &mode.shape, &only), ModeKind::RodBending(name)));
        }
    }
    for (term, kind) in [
        (ForceTerm::RodStretch, ModeKind::RodStretch),
        (ForceTerm::Cables, ModeKind::CableStretch),
        (ForceTerm::Tethers, ModeKind::TetherStretch),
    ] {
        if let Some(k) = stiffness(term) {
            candidates.push((energy(k, &mode.shape, &everything), kind));
        }
    }
    candidates
        .into_iter()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map_or(ModeKind::RodStretch, |(_, k)| k)
}
