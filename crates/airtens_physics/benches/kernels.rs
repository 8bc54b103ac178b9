//! Criterion benches of the physics kernels: the implicit rod step (with and
//! without refactorising), the block band factorisation and solve, a foil's
//! aerodynamics, the explicit rod forces, the figure-eight guidance's
//! tick, and a turbulence lookup. `cargo bench -p airtens_physics --features
//! internals`.

use airtens_physics::Vector3;
use airtens_physics::control::guidance::{FigureEight, FigureEightGuidance, WindowPoint};
use airtens_physics::forces::bending::{BendingLaw, TorsionScaling};
use airtens_physics::forces::foil::foil_aero;
use airtens_physics::forces::rod_forces::{add_bending_forces, add_segment_forces};
use airtens_physics::sim::solvers::implicit::RodSolver;
use airtens_physics::structure::rod::{RodConstants, RodSpec};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn rod(
    nodes: usize,
) -> (
    RodConstants,
    Vec<Vector3>,
    Vec<Vector3>,
    Vec<Vector3>,
    Vec<f64>,
) {
    let spec = RodSpec {
        bending_law: BendingLaw::Curvature { damping: 0.3 },
        end_damping: 20.0,
        torsion_scaling: TorsionScaling::Uniform,
        ..RodSpec::new(nodes, 0.35, 5.8, 20_000.0, 2.0, 600.0)
    };
    let k = spec.constants();
    let x: Vec<Vector3> = (0..nodes)
        .map(|i| {
            let s = i as f64 * k.segment_length;
            Vector3::new(s, 0.01 * (s * 1.3).sin(), 0.02 * s)
        })
        .collect();
    let v = vec![Vector3::new(0.1, 0.0, -0.2); nodes];
    let f = vec![Vector3::new(0.0, -3.0, 1.0); nodes];
    let inv_mass = vec![1.0 / k.node_mass; nodes];
    (k, x, v, f, inv_mass)
}

fn implicit_rod_step(c: &mut Criterion) {
    for nodes in [10, 20, 40] {
        let (k, x0, v0, f, inv_mass) = rod(nodes);
        for (label, every) in [("refactor every step", 1), ("refactor every 4 steps", 4)] {
            let mut solver = RodSolver::new(nodes);
            solver.refactor_every = every;
            let (mut x, mut v) = (x0.clone(), v0.clone());
            c.bench_function(&format!("implicit rod step N={nodes}, {label}"), |b| {
                b.iter(|| {
                    solver
                        .step(&k, &mut x, &mut v, black_box(&f), &inv_mass, &[], 1e-2)
                        .unwrap();
                    // Keep the rod where it was, so every iteration is alike.
                    x.copy_from_slice(&x0);
                    v.copy_from_slice(&v0);
                })
            });
        }
    }
}

fn explicit_rod_forces(c: &mut Criterion) {
    for nodes in [10, 20, 40] {
        let (k, x, v, _, _) = rod(nodes);
        let mut f = vec![Vector3::zeros(); nodes];
        c.bench_function(&format!("rod springs and bending N={nodes}"), |b| {
            b.iter(|| {
                f.fill(Vector3::zeros());
                add_segment_forces(&k, &x, &v, &mut f);
                add_bending_forces(&k, &x, &v, &mut f);
                black_box(&f);
            })
        });
    }
}

fn foil(c: &mut Criterion) {
    let x = [
        Vector3::new(0.0, 2.9, 0.0),
        Vector3::new(0.0, 0.0, 2.5),
        Vector3::new(0.3, 0.0, 0.0),
    ];
    let v = [Vector3::new(0.1, 0.0, 0.0); 3];
    let wind = Vector3::new(6.0, 0.0, 0.0);
    c.bench_function("foil aerodynamics", |b| {
        b.iter(|| black_box(foil_aero(black_box(&x), &v, &wind, 1.225)))
    });
}

/// One tick of the course-following guidance for a kite flying round a
/// 50-by-16-degree eight at 30 degrees on a 300 m line, 64 ticks a second
/// (the power kite's reel-out).
fn figure_eight_guidance(c: &mut Criterion) {
    let path = FigureEight {
        centre: WindowPoint {
            azimuth: 0.0,
            elevation: 30.0,
        },
        width: 50.0,
        height: 16.0,
    };
    let (wind, dt) = (Vector3::x(), 1.0 / 64.0);
    // The kite's tether and velocity at the path's parameter s, going
    // round once in 40 s.
    let at = |s: f64| {
        let (p, q) = (path.point(s), path.point(s + 1e-3));
        let tether = |w: WindowPoint| 300.0 * w.unit();
        let v = (tether(q) - tether(p)) / 1e-3 * (std::f64::consts::TAU / 40.0);
        (tether(p), v)
    };
    let mut guidance = FigureEightGuidance::turning(path);
    let mut s = 0.0;
    c.bench_function("figure-eight guidance tick", |b| {
        b.iter(|| {
            s += std::f64::consts::TAU / 40.0 * dt;
            let (tether, v) = at(s);
            black_box(guidance.input(black_box(&tether), &v, &wind, dt))
        })
    });
}

/// 64 lookups in a frozen turbulence field (a small grid of 128 by 32 by 32
/// cells, 4 m apart), at points scattered along a line through it as a
/// tether's would be.
fn turbulence_lookup(c: &mut Criterion) {
    use airtens_physics::wind::{TurbulenceField, TurbulenceGrid, TurbulenceSpec};
    let spec = TurbulenceSpec {
        grid: TurbulenceGrid {
            cells: [128, 32, 32],
            spacing: [4.0; 3],
        },
        ..TurbulenceSpec::default()
    };
    let field = TurbulenceField::generate(&spec).expect("a valid grid");
    let points: Vec<[f64; 3]> = (0..64)
        .map(|k| {
            let s = f64::from(k) * 0.47;
            [17.3 + 9.1 * s, -3.2 + 1.3 * s, 0.4 + 5.7 * s]
        })
        .collect();
    let mut shift = 0.0;
    c.bench_function("turbulence lookup x64", |b| {
        b.iter(|| {
            shift += 0.09;
            let mut sum = 0.0;
            for p in &points {
                sum += field.sample(black_box(p[0] - shift), p[1], p[2])[0];
            }
            black_box(sum)
        })
    });
}

criterion_group!(
    benches,
    implicit_rod_step,
    explicit_rod_forces,
    foil,
    figure_eight_guidance,
    turbulence_lookup
);
criterion_main!(benches);
