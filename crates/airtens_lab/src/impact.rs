//! The collision study the report only claims (lab command `impact`): the
//! reference kite driven into a wall and into a pole and dropped onto the
//! ground, over a seeded Monte Carlo set of orientations and speeds, and the
//! same cases with a rigid kite of the same mass, shape and sail.
//!
//! The rigid kite is the same structure with every stiffness (the rods'
//! axial and bending, the cables') [`RIGID_FACTOR`] (100) times larger and
//! every damping `sqrt(RIGID_FACTOR)` times larger: at rest it has the same
//! shape (all its forces scale together), under a load it deforms 100 times
//! less, and its modes are 10 times faster with the same damping ratios.
//!
//! Each case starts from the kite relaxed in free fall (no gravity, no
//! wind; 2 s of dynamic relaxation at [`RELAX_STEP`] whatever the impacts'
//! step, so a case is the same case at every step), turned to a random
//! orientation (uniform over rotations),
//! its nearest point 2 cm from the obstacle, every particle at the impact
//! velocity; gravity acts, the air is still, the sails are no collision
//! geometry (rods, rod nodes and free points are). It runs until 0.25 s
//! after the first touch. Measured:
//! - peak contact force: the largest contact impulse received within any
//!   window of [`WINDOW`], over the window (what a load cell of that
//!   bandwidth reads; an impulse-based contact has no force of its own);
//! - peak deceleration of the heaviest particle, over the same window, in g;
//! - energy absorbed: the centre of mass's mechanical energy (kinetic and
//!   gravitational) lost by the end, J, and as a share of the energy that
//!   came in (the impact's kinetic energy and gravity's work since);
//! - peak rod load: the largest bending moment any rod node reaches above
//!   its relaxed one, N m (the torsion spring's `k phi`), as a running mean
//!   over the same window;
//! - peak cable load: the largest tension any cable reaches above its
//!   relaxed one, N, likewise.
//!
//! Every peak is of a running mean over [`WINDOW`]: the kite's fastest
//! modes ring far above that bandwidth, and an unfiltered peak would
//! measure how the step resolves them, not the impact.

use crate::experiments::Lab;
use crate::plot::{Panel, Series, line_charts};
use crate::stats::median;
use airtens_physics::Vector3;
use airtens_physics::contact::obstacle::{Placement, Shape};
use airtens_physics::design::KiteDesign;
use airtens_physics::sim::{
    CableId, Integrator, Obstacle, ParticleId, RodId, Settings, Simulation,
};
use airtens_physics::wind::{WindSpec, WindState};
use nalgebra::UnitQuaternion;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;

/// The window of the peak force and deceleration, s.
pub const WINDOW: f64 = 0.002;
/// Seconds simulated after the first touch.
pub const AFTER_TOUCH: f64 = 0.25;
/// Gap between the kite's nearest point and the obstacle at the start, m.
pub const GAP: f64 = 0.02;
/// The study's step when `--dt` is not given, s: halving it moves every
/// median by at most 1.2% (see the README).
pub const STEP: f64 = 1e-5;
/// How much stiffer the rigid kite is (see the module docs).
pub const RIGID_FACTOR: f64 = 100.0;
/// The step the kite relaxes at, s, whatever the impacts' step: every case
/// at every step starts from the same kite. (Relaxed at the impacts' own
/// step, the kite came out turned and deformed differently at each, and
/// the cases of two steps were not the same cases.)
pub const RELAX_STEP: f64 = 1e-5;
/// How long the kite relaxes, s.
pub const RELAX_SECONDS: f64 = 2.0;
/// How often the relaxation looks at the kinetic energy, s.
pub const RELAX_CHECK: f64 = 1e-4;
/// The fastest a particle of a relaxed kite may still move, m/s.
pub const RELAXED_SPEED: f64 = 1e-3;
/// Radius of the pole, m.
pub const POLE_RADIUS: f64 = 0.05;

/// What the kite hits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// A flat wall across its path.
    Wall,
    /// A vertical pole somewhere across its span.
    Pole,
    /// The ground, falling onto it.
    Ground,
}

impl Target {
    /// How the tables name it.
    pub fn name(self) -> &'static str {
        match self {
            Target::Wall => "wall",
            Target::Pole => "pole",
            Target::Ground => "ground",
        }
    }
}

/// One impact: what, how fast, how the kite is turned, where a pole is.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// Its number.
    pub index: usize,
    /// What it hits.
    pub target: Target,
    /// Impact speed, m/s (for the ground, `sqrt(2 g h)` of the drop height).
    pub speed: f64,
    /// Drop height, m (ground only).
    pub height: f64,
    /// The kite's orientation, `[w, x, y, z]`.
    pub rotation: [f64; 4],
    /// Where across the kite a pole stands, as a fraction of its width
    /// from the centre, in `[-0.4, 0.4]`.
    pub offset: f64,
}

/// `count` cases, seeded: wall, pole and ground in turn; wall and pole at
/// 2 to 12 m/s, drops from 0.5 to 5 m; orientations uniform over rotations.
pub fn cases(count: usize, seed: u64) -> Vec<Case> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|index| {
            let target = [Target::Wall, Target::Pole, Target::Ground][index % 3];
            let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
            let tau = std::f64::consts::TAU;
            // Shoemake's uniform random rotation.
            let rotation = [
                (1.0 - u1).sqrt() * (tau * u2).sin(),
                (1.0 - u1).sqrt() * (tau * u2).cos(),
                u1.sqrt() * (tau * u3).sin(),
                u1.sqrt() * (tau * u3).cos(),
            ];
            let height = 0.5 + 4.5 * rng.random::<f64>();
            let speed = match target {
                Target::Ground => (2.0 * 9.81 * height).sqrt(),
                _ => 2.0 + 10.0 * rng.random::<f64>(),
            };
            let offset = 0.8 * rng.random::<f64>() - 0.4;
            Case {
                index,
                target,
                speed,
                height: if target == Target::Ground {
                    height
                } else {
                    0.0
                },
                rotation,
                offset,
            }
        })
        .collect()
}

/// The rigid version of `design` (see the module docs).
pub fn rigid(design: &KiteDesign) -> KiteDesign {
    let mut d = design.clone();
    let damping = RIGID_FACTOR.sqrt();
    d.name = format!("{} (rigid)", d.name);
    for r in &mut d.rods {
        r.stiffness *= RIGID_FACTOR;
        r.bending *= RIGID_FACTOR;
        r.damping *= damping;
        r.end_damping *= damping;
    }
    for c in &mut d.cables {
        c.stiffness *= RIGID_FACTOR;
        c.damping *= damping;
    }
    d
}

/// A relaxed kite ready to be copied into every case: the simulation, its
/// parts, and its loads at rest.
pub struct RelaxedKite {
    /// Its name in the tables.
    pub name: String,
    sim: Simulation,
    particles: Vec<ParticleId>,
    heaviest: ParticleId,
    rods: Vec<(RodId, Vec<ParticleId>, f64)>,
    cables: Vec<CableId>,
    rest_moments: Vec<Vec<f64>>,
    rest_tensions: Vec<f64>,
}

/// Builds `design` at `nodes` and relaxes it (see [`RELAX_STEP`]) for the
/// impacts to run at steps of `dt`.
pub fn relax(
    design: &KiteDesign,
    nodes: usize,
    dt: f64,
    name: &str,
) -> Result<RelaxedKite, String> {
    let design = design.clone().with_nodes(nodes);
    let (mut sim, id) = crate::experiments::launched(
        &design,
        Settings {
            dt: RELAX_STEP,
            gravity: Vector3::zeros(),
            ground: false,
            ..Default::default()
        },
        WindState::new(
            WindSpec {
                speed: 0.0,
                ..Default::default()
            },
            0,
        ),
    )?;
    let parts = sim.kite(id).ok_or("no kite")?.parts().clone();
    sim.remove_tether(parts.tether);
    let speed = settle(&mut sim, &parts.particles).map_err(|e| format!("{name}: relaxing: {e}"))?;
    if speed > RELAXED_SPEED {
        return Err(format!(
            "{name}: relaxing: still moving at {speed:.2e} m/s after {RELAX_SECONDS} s \
             (more than {RELAXED_SPEED} m/s)"
        ));
    }
    sim.settings_mut().dt = dt;
    let mass = |p: &ParticleId| sim.particle(*p).map_or(0.0, |p| p.mass);
    let heaviest = *parts
        .particles
        .iter()
        .max_by(|a, b| mass(a).total_cmp(&mass(b)))
        .ok_or("a kite without particles")?;
    let rods: Vec<(RodId, Vec<ParticleId>, f64)> = parts
        .rods
        .iter()
        .filter_map(|&r| {
            let rod = sim.rod(r)?;
            Some((
                r,
                rod.nodes().to_vec(),
                rod.spec.constants().torsion_stiffness,
            ))
        })
        .collect();
    let mut relaxed = RelaxedKite {
        name: name.to_owned(),
        particles: parts.particles.clone(),
        heaviest,
        rods,
        cables: parts.cables.clone(),
        rest_moments: Vec::new(),
        rest_tensions: Vec::new(),
        sim,
    };
    relaxed.rest_moments = relaxed.moments(&relaxed.sim);
    relaxed.rest_tensions = relaxed.tensions(&relaxed.sim);
    Ok(relaxed)
}

/// Dynamic relaxation with kinetic damping (the form-finding method for
/// tensegrities): the kite moves under its own forces, and each time its
/// kinetic energy passes a peak every velocity is set to zero, so it comes to
/// rest in its equilibrium, neither turning nor ringing. Returns how fast
/// the fastest particle still moved when the last peak was seen (within
/// [`RELAX_CHECK`] after it) or at the end, whichever is faster; the
/// velocities are zero on return.
fn settle(sim: &mut Simulation, particles: &[ParticleId]) -> Result<f64, String> {
    let every = ((RELAX_CHECK / RELAX_STEP).round() as u64).max(1);
    let checks = (RELAX_SECONDS / RELAX_CHECK).round() as usize;
    // Sets every velocity to zero; returns the fastest speed before.
    let stop = |sim: &mut Simulation| -> Result<f64, String> {
        let mut fastest: f64 = 0.0;
        for &p in particles {
            let particle = sim
                .particle_mut(p)
                .ok_or_else(|| format!("its particle {p:?} is gone"))?;
            fastest = fastest.max(particle.velocity.norm());
            particle.velocity = Vector3::zeros();
        }
        Ok(fastest)
    };
    let (mut last, mut at_peak) = (0.0, 0.0);
    for _ in 0..checks {
        let events = sim.advance(every);
        if let Some(e) = events.errors.first() {
            return Err(e.message.clone());
        }
        let energy: f64 = particles
            .iter()
            .filter_map(|&p| sim.particle(p))
            .map(|p| 0.5 * p.mass * p.velocity.norm_squared())
            .sum();
        if !energy.is_finite() {
            return Err("its kinetic energy is not finite".into());
        }
        if energy < last {
            at_peak = stop(sim)?;
            last = 0.0;
        } else {
            last = energy;
        }
    }
    Ok(at_peak.max(stop(sim)?))
}

impl RelaxedKite {
    /// A copy whose impacts run at steps of `dt` with `integrator` (the
    /// relaxed state is the same: it does not depend on the impacts' step).
    pub fn stepping(&self, dt: f64, integrator: Integrator) -> RelaxedKite {
        let mut sim = self.sim.snapshot();
        sim.settings_mut().dt = dt;
        sim.settings_mut().integrator = integrator;
        RelaxedKite {
            name: self.name.clone(),
            sim,
            particles: self.particles.clone(),
            heaviest: self.heaviest,
            rods: self.rods.clone(),
            cables: self.cables.clone(),
            rest_moments: self.rest_moments.clone(),
            rest_tensions: self.rest_tensions.clone(),
        }
    }

    /// The bending moment at every inner node of every rod at rest, N m.
    pub fn rest_moments(&self) -> &[Vec<f64>] {
        &self.rest_moments
    }

    /// Every cable's tension at rest, N.
    pub fn rest_tensions(&self) -> &[f64] {
        &self.rest_tensions
    }

    /// The bending moment at every inner node of every rod, N m.
    fn moments(&self, sim: &Simulation) -> Vec<Vec<f64>> {
        let at = |p: &ParticleId| sim.particle(*p).map_or(Vector3::zeros(), |p| p.position);
        self.rods
            .iter()
            .map(|(_, nodes, k)| {
                nodes
                    .windows(3)
                    .map(|w| {
                        let (a, p, b) = (at(&w[0]), at(&w[1]), at(&w[2]));
                        let (u, v) = (p - a, b - p);
                        k * u.cross(&v).norm().atan2(u.dot(&v))
                    })
                    .collect()
            })
            .collect()
    }

    /// Every cable's tension, N.
    fn tensions(&self, sim: &Simulation) -> Vec<f64> {
        self.cables
            .iter()
            .map(|&c| sim.cable(c).map_or(0.0, |c| c.tension))
            .collect()
    }
}

/// A measure of an outcome and its name in the tables.
type Measure = (&'static str, fn(&Outcome) -> f64);

/// One case's measures.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The case.
    pub case: Case,
    /// Which kite.
    pub kite: String,
    /// Whether anything touched (a pole can pass through the sails only).
    pub touched: bool,
    /// Peak contact force over [`WINDOW`], N.
    pub peak_force: f64,
    /// Peak deceleration of the heaviest particle over [`WINDOW`], g.
    pub peak_deceleration: f64,
    /// Mechanical energy of the centre of mass lost, J.
    pub absorbed: f64,
    /// The same as a share of the energy that came in (the impact's
    /// kinetic energy and gravity's work during the case).
    pub absorbed_share: f64,
    /// Peak bending moment above the relaxed one, N m.
    pub rod_load: f64,
    /// Peak cable tension above the relaxed one, N.
    pub cable_load: f64,
}

/// Runs `case` on a copy of `kite`.
pub fn run_case(kite: &RelaxedKite, case: &Case, gravity: f64) -> Result<Outcome, String> {
    let mut sim = kite.sim.snapshot();
    let dt = sim.settings().dt;
    let label = format!("{} case {} ({})", kite.name, case.index, case.target.name());
    // Turn the kite about its centre of mass.
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        case.rotation[0],
        case.rotation[1],
        case.rotation[2],
        case.rotation[3],
    ));
    let (mass, centre, _) = centre_of_mass(&sim, &kite.particles);
    for &p in &kite.particles {
        let particle = sim.particle_mut(p).ok_or("a particle is gone")?;
        particle.position = centre + q * (particle.position - centre);
        particle.velocity = Vector3::zeros();
    }
    let points: Vec<(Vector3, f64)> = kite
        .particles
        .iter()
        .filter_map(|&p| sim.particle(p).map(|p| (p.position, p.radius)))
        .collect();
    let (obstacle, velocity) = place_obstacle(&sim, kite, case, &points, &centre)
        .ok_or_else(|| format!("{label}: no part of the kite crosses the pole's line"))?;
    for &p in &kite.particles {
        sim.particle_mut(p).ok_or("a particle is gone")?.velocity = velocity;
    }
    let obstacle = sim.add_obstacle(obstacle);
    sim.settings_mut().gravity = Vector3::new(0.0, -gravity, 0.0);
    // The centre of mass's kinetic and gravitational energy, and its height.
    let energy = |sim: &Simulation| {
        let (m, x, v) = centre_of_mass(sim, &kite.particles);
        (0.5 * m * v.norm_squared() + gravity * m * x.y, x.y)
    };
    let (start_energy, start_height) = energy(&sim);
    let kinetic = 0.5 * mass * velocity.norm_squared();
    let window = ((WINDOW / dt).round() as usize).max(1);
    let (mut impulses, mut velocities) = (Vec::new(), Vec::new());
    let (mut rod_loads, mut cable_loads) = (Vec::new(), Vec::new());
    let mut touched_at = None;
    let most = ((1.0 + AFTER_TOUCH) / dt).round() as usize;
    for step in 0..most {
        let events = sim.advance(1);
        if let Some(e) = events.errors.first() {
            return Err(format!("{label}: {}", e.message));
        }
        let impulse: f64 = events
            .obstacle_contacts
            .iter()
            .filter(|c| c.obstacle == obstacle)
            .map(|c| c.impulse)
            .sum();
        if impulse > 0.0 && touched_at.is_none() {
            touched_at = Some(step);
        }
        impulses.push(impulse);
        velocities.push(
            sim.particle(kite.heaviest)
                .map_or(Vector3::zeros(), |p| p.velocity),
        );
        let mut rod_load: f64 = 0.0;
        for (now, rest) in kite.moments(&sim).iter().zip(&kite.rest_moments) {
            for (m, m0) in now.iter().zip(rest) {
                rod_load = rod_load.max(m - m0);
            }
        }
        rod_loads.push(rod_load);
        let mut cable_load: f64 = 0.0;
        for (t, t0) in kite.tensions(&sim).iter().zip(&kite.rest_tensions) {
            cable_load = cable_load.max(t - t0);
        }
        cable_loads.push(cable_load);
        if let Some(at) = touched_at
            && (step - at) as f64 * dt >= AFTER_TOUCH
        {
            break;
        }
    }
    let running_peak = |series: &[f64]| {
        series
            .windows(window.min(series.len()).max(1))
            .map(|w| w.iter().sum::<f64>() / w.len() as f64)
            .fold(0.0, f64::max)
    };
    let peak_force = running_peak(&impulses) / dt;
    let rod_load = running_peak(&rod_loads);
    let cable_load = running_peak(&cable_loads);
    let peak_deceleration = velocities
        .windows(window + 1)
        .map(|w| (w[window] - w[0]).norm() / (window as f64 * dt) / gravity)
        .fold(0.0, f64::max);
    let (end_energy, end_height) = energy(&sim);
    let absorbed = start_energy - end_energy;
    // The energy that came in: the impact's, and gravity's work since.
    let fallen = gravity * mass * (start_height - end_height);
    let energy_in = kinetic + fallen.max(0.0);
    Ok(Outcome {
        case: *case,
        kite: kite.name.clone(),
        touched: touched_at.is_some(),
        peak_force,
        peak_deceleration,
        absorbed,
        absorbed_share: absorbed / energy_in,
        rod_load,
        cable_load,
    })
}

/// The mass (kg), centre of mass (m) and its velocity (m/s) of `particles`.
fn centre_of_mass(sim: &Simulation, particles: &[ParticleId]) -> (f64, Vector3, Vector3) {
    let (mut m, mut x, mut p) = (0.0, Vector3::zeros(), Vector3::zeros());
    for q in particles.iter().filter_map(|&q| sim.particle(q)) {
        m += q.mass;
        x += q.position * q.mass;
        p += q.velocity * q.mass;
    }
    (m, x / m, p / m)
}

/// The obstacle of `case` in front of the turned kite and the kite's
/// velocity toward it; `None` when no rod crosses a pole's line.
fn place_obstacle(
    sim: &Simulation,
    kite: &RelaxedKite,
    case: &Case,
    points: &[(Vector3, f64)],
    centre: &Vector3,
) -> Option<(Obstacle, Vector3)> {
    let half_space = |position: Vector3, normal: Vector3| {
        Obstacle::new(Shape::HalfSpace { normal }, Placement::at(position))
    };
    match case.target {
        Target::Wall => {
            let front = points.iter().map(|(x, r)| x.x + r).fold(f64::MIN, f64::max);
            let wall = half_space(Vector3::new(front + GAP, 0.0, 0.0), -Vector3::x());
            Some((wall, Vector3::x() * case.speed))
        }
        Target::Ground => {
            let low = points.iter().map(|(x, r)| x.y - r).fold(f64::MAX, f64::min);
            let ground = half_space(Vector3::new(0.0, low - GAP, 0.0), Vector3::y());
            Some((ground, -Vector3::y() * case.speed))
        }
        Target::Pole => {
            // Points along every rod (every centimetre) and the free points.
            let at = |p: &ParticleId| sim.particle(*p).map(|p| (p.position, p.radius));
            let mut samples: Vec<(Vector3, f64)> = points.to_vec();
            for (_, nodes, _) in &kite.rods {
                for w in nodes.windows(2) {
                    let (Some((a, r)), Some((b, _))) = (at(&w[0]), at(&w[1])) else {
                        continue;
                    };
                    let n = ((b - a).norm() / 0.01).ceil() as usize;
                    samples.extend((1..n).map(|k| (a + (b - a) * (k as f64 / n as f64), r)));
                }
            }
            let (lo, hi) = samples
                .iter()
                .fold((f64::MAX, f64::MIN), |(lo, hi), (x, _)| {
                    (lo.min(x.z), hi.max(x.z))
                });
            // The pole must clear every point that lies within its reach of
            // its line; it stands just beyond the nearest. Where no rod
            // crosses its line (a gap between the rods), it moves halfway to
            // the centre, up to three times, then to the centre.
            let clear = |z: f64| {
                samples
                    .iter()
                    .filter_map(|(p, r)| {
                        let reach = POLE_RADIUS + r;
                        let dz = (p.z - z).abs();
                        (dz < reach).then(|| p.x + (reach * reach - dz * dz).sqrt())
                    })
                    .reduce(f64::max)
                    .map(|x| (x, z))
            };
            let (x, z) = [1.0, 0.5, 0.25, 0.125, 0.0]
                .iter()
                .find_map(|f| clear(centre.z + f * case.offset * (hi - lo)))?;
            let pole = Obstacle::new(
                Shape::Cylinder {
                    radius: POLE_RADIUS,
                    half_length: 20.0,
                },
                Placement::at(Vector3::new(x + GAP, centre.y, z)),
            );
            Some((pole, Vector3::x() * case.speed))
        }
    }
}

/// Medians and 95th percentiles by kite and target, and the step
/// convergence; the outcomes of every case as CSV; the distributions as a
/// plot. Returns the markdown and whether the figures converged.
pub fn impact_study(
    lab: &Lab,
    count: usize,
    convergence_cases: usize,
) -> Result<(String, bool), String> {
    let g = 9.81;
    // Its own converged step unless one is given.
    let dt = lab.dt.unwrap_or(STEP);
    let kites = [
        relax(&lab.design, lab.nodes, dt, "tensegrity")?.stepping(dt, lab.integrator),
        relax(&rigid(&lab.design), lab.nodes, dt, "rigid")?.stepping(dt, lab.integrator),
    ];
    let all = cases(count, lab.seed);
    let jobs: Vec<(usize, Case)> = (0..kites.len())
        .flat_map(|k| all.iter().map(move |c| (k, *c)))
        .collect();
    let run = |jobs: &[(usize, Case)], kites: &[RelaxedKite], label: &str| {
        crate::parallel::map(lab.threads, jobs, label, |(k, c)| {
            run_case(&kites[*k], c, g)
        })
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
    };
    let outcomes = run(&jobs, &kites, "impacts")?;
    // The same first cases at half the step.
    let halved = kites
        .each_ref()
        .map(|k| k.stepping(dt / 2.0, lab.integrator));
    let few: Vec<(usize, Case)> = (0..kites.len())
        .flat_map(|k| all.iter().take(convergence_cases).map(move |c| (k, *c)))
        .collect();
    let fine = run(&few, &halved, "impacts at half the step")?;

    std::fs::create_dir_all(&lab.out).map_err(|e| e.to_string())?;
    write_csv(&lab.out.join("impact.csv"), &outcomes)?;
    write_csv(&lab.out.join("impact_half_step.csv"), &fine)?;
    let mut md = format!(
        "{} cases per kite (seed {}), N = {}, {} step {} s; wall and pole at 2-12 m/s, \
         drops from 0.5-5 m; orientations uniform. Peaks over {} ms windows; loads above the \
         relaxed kite's. Rigid kite: every stiffness x{RIGID_FACTOR}, damping x{:.1}.\n\n",
        count,
        lab.seed,
        lab.nodes,
        crate::envelope::integrator_name(lab.integrator),
        dt,
        WINDOW * 1e3,
        RIGID_FACTOR.sqrt()
    );
    let misses = outcomes.iter().filter(|o| !o.touched).count();
    if misses > 0 {
        let cases = if misses == 1 { "case" } else { "cases" };
        let _ = writeln!(md, "{misses} {cases} touched nothing (left out).\n");
    }
    md += "| kite | target | cases | peak force (N) median / p95 | peak deceleration (g) median / p95 | absorbed (J) median / p95 | absorbed share median | rod moment (N m) median / p95 | cable load (N) median / p95 |\n|---|---|---|---|---|---|---|---|---|\n";
    for kite in ["tensegrity", "rigid"] {
        for target in [
            Some(Target::Wall),
            Some(Target::Pole),
            Some(Target::Ground),
            None,
        ] {
            let rows: Vec<&Outcome> = outcomes
                .iter()
                .filter(|o| {
                    o.kite == kite && o.touched && target.is_none_or(|t| o.case.target == t)
                })
                .collect();
            let name = target.map_or("all", Target::name);
            let stat = |f: &dyn Fn(&Outcome) -> f64| {
                let v: Vec<f64> = rows.iter().map(|o| f(o)).collect();
                (median(&v).unwrap_or(f64::NAN), percentile(v, 0.95))
            };
            let pair = |f: &dyn Fn(&Outcome) -> f64, digits: usize| {
                let (m, p) = stat(f);
                format!("{m:.digits$} / {p:.digits$}")
            };
            let _ = writeln!(
                md,
                "| {kite} | {name} | {} | {} | {} | {} | {:.0} % | {} | {} |",
                rows.len(),
                pair(&|o| o.peak_force, 0),
                pair(&|o| o.peak_deceleration, 0),
                pair(&|o| o.absorbed, 2),
                100.0 * stat(&|o| o.absorbed_share).0,
                pair(&|o| o.rod_load, 2),
                pair(&|o| o.cable_load, 1),
            );
        }
    }
    let (table, converged) = convergence(&outcomes, &fine, convergence_cases, dt);
    md += &table;
    plot(lab, &outcomes)?;
    Ok((md, converged))
}

/// The medians of the first `n` cases at `dt` and at `dt / 2`, and whether
/// every one moved by less than 5 %; beside them, the median of each case's
/// own change (an impact's details, which node touches first, can change
/// with the step, so single cases scatter more than the medians do).
fn convergence(coarse: &[Outcome], fine: &[Outcome], n: usize, dt: f64) -> (String, bool) {
    let mut md = format!(
        "\nStep convergence: the first {n} cases of each kite at {dt} s and {} s:\n\n\
         | kite | measure | median at dt | median at dt / 2 | change of the median | median change of a case |\n\
         |---|---|---|---|---|---|\n",
        dt / 2.0
    );
    let mut ok = true;
    let measures: [Measure; 5] = [
        ("peak force (N)", |o| o.peak_force),
        ("peak deceleration (g)", |o| o.peak_deceleration),
        ("absorbed (J)", |o| o.absorbed),
        ("rod moment (N m)", |o| o.rod_load),
        ("cable load (N)", |o| o.cable_load),
    ];
    for kite in ["tensegrity", "rigid"] {
        // The cases that touched at both steps, paired.
        let pairs: Vec<(&Outcome, &Outcome)> = coarse
            .iter()
            .filter(|o| o.kite == kite && o.case.index < n && o.touched)
            .filter_map(|a| {
                fine.iter()
                    .find(|b| b.kite == kite && b.case.index == a.case.index && b.touched)
                    .map(|b| (a, b))
            })
            .collect();
        for (name, f) in measures {
            let middle = |v: Vec<f64>| median(&v).unwrap_or(f64::NAN);
            let ma = middle(pairs.iter().map(|(a, _)| f(a)).collect());
            let mb = middle(pairs.iter().map(|(_, b)| f(b)).collect());
            let each = middle(
                pairs
                    .iter()
                    .filter(|(a, _)| f(a).abs() > 1e-9)
                    .map(|(a, b)| (f(b) - f(a)) / f(a))
                    .collect(),
            );
            let change = (mb - ma) / ma.abs().max(1e-12);
            ok &= change.abs() < 0.05;
            let _ = writeln!(
                md,
                "| {kite} | {name} | {ma:.3} | {mb:.3} | {:+.1} %{} | {:+.1} % |",
                100.0 * change,
                if change.abs() < 0.05 {
                    ""
                } else {
                    " (over 5 %)"
                },
                100.0 * each
            );
        }
    }
    (md, ok)
}

/// The `q` quantile of `v` (nearest rank); NaN when empty.
fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

fn write_csv(path: &std::path::Path, outcomes: &[Outcome]) -> Result<(), String> {
    let mut csv = String::from(
        "case,kite,target,speed_m_s,drop_height_m,qw,qx,qy,qz,pole_offset,touched,peak_force_n,\
         peak_deceleration_g,absorbed_j,absorbed_share,rod_moment_nm,cable_load_n\n",
    );
    for o in outcomes {
        let c = &o.case;
        let _ = writeln!(
            csv,
            "{},{},{},{:.4},{:.4},{:.6},{:.6},{:.6},{:.6},{:.4},{},{:.4},{:.4},{:.5},{:.5},{:.5},{:.4}",
            c.index,
            o.kite,
            c.target.name(),
            c.speed,
            c.height,
            c.rotation[0],
            c.rotation[1],
            c.rotation[2],
            c.rotation[3],
            c.offset,
            o.touched as u8,
            o.peak_force,
            o.peak_deceleration,
            o.absorbed,
            o.absorbed_share,
            o.rod_load,
            o.cable_load
        );
    }
    std::fs::write(path, csv).map_err(|e| format!("{}: {e}", path.display()))
}

/// The distribution of each measure (cumulative share of cases), tensegrity
/// against rigid.
fn plot(lab: &Lab, outcomes: &[Outcome]) -> Result<(), String> {
    let measures: [Measure; 4] = [
        ("peak contact force (N)", |o| o.peak_force),
        ("peak deceleration of the heaviest particle (g)", |o| {
            o.peak_deceleration
        }),
        ("peak rod bending moment above rest (N m)", |o| o.rod_load),
        ("peak cable load above rest (N)", |o| o.cable_load),
    ];
    let panels: Vec<Panel> = measures
        .iter()
        .map(|(name, f)| Panel {
            title: format!("{name}: share of cases at or below"),
            x_label: (*name).into(),
            y_label: "share of cases".into(),
            series: ["tensegrity", "rigid"]
                .iter()
                .map(|kite| {
                    let mut v: Vec<f64> = outcomes
                        .iter()
                        .filter(|o| o.kite == *kite && o.touched)
                        .map(f)
                        .collect();
                    v.sort_by(f64::total_cmp);
                    let n = v.len() as f64;
                    Series {
                        name: (*kite).into(),
                        points: v
                            .iter()
                            .enumerate()
                            .map(|(i, x)| (*x, (i + 1) as f64 / n))
                            .collect(),
                        marks: vec![],
                    }
                })
                .collect(),
        })
        .collect();
    line_charts(&lab.out.join("impact.png"), &panels)
}
