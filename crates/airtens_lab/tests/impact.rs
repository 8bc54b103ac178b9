//! The collision study's pieces: seeded cases, the rigid kite, and one wall
//! impact of each kite measured (the study itself is `airtens_lab impact`).

use airtens_lab::impact::{Case, RIGID_FACTOR, Target, cases, relax, rigid, run_case};
use airtens_physics::design::KiteDesign;

fn reference() -> KiteDesign {
    KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/reference.kite.ron"
    ))
    .expect("the reference design loads")
}

#[test]
fn cases_are_seeded_turned_uniformly_and_in_range() {
    let a = cases(300, 7);
    let b = cases(300, 7);
    assert_eq!(
        a.iter().map(|c| c.rotation).collect::<Vec<_>>(),
        b.iter().map(|c| c.rotation).collect::<Vec<_>>()
    );
    assert_ne!(cases(3, 8)[0].rotation, a[0].rotation);
    for (i, c) in a.iter().enumerate() {
        let norm: f64 = c.rotation.iter().map(|x| x * x).sum();
        assert!((norm - 1.0).abs() < 1e-12);
        assert_eq!(
            c.target,
            [Target::Wall, Target::Pole, Target::Ground][i % 3]
        );
        assert!((2.0..=12.0).contains(&c.speed) || c.target == Target::Ground);
        assert!((-0.4..=0.4).contains(&c.offset));
    }
    // Uniform over rotations: the rotated X axis points up as often as down
    // (its mean Y component is near zero, its mean square near a third).
    let ys: Vec<f64> = a
        .iter()
        .map(|c| {
            let [w, x, y, z] = c.rotation;
            2.0 * (x * y + w * z)
        })
        .collect();
    let mean = ys.iter().sum::<f64>() / ys.len() as f64;
    let square = ys.iter().map(|y| y * y).sum::<f64>() / ys.len() as f64;
    assert!(mean.abs() < 0.1, "{mean}");
    assert!((square - 1.0 / 3.0).abs() < 0.06, "{square}");
}

#[test]
fn the_rigid_kite_is_stiffer_by_the_factor_and_otherwise_the_same() {
    let d = reference();
    let r = rigid(&d);
    for (a, b) in d.rods.iter().zip(&r.rods) {
        assert_eq!(b.stiffness, a.stiffness * RIGID_FACTOR);
        assert_eq!(b.bending, a.bending * RIGID_FACTOR);
        assert_eq!((b.mass, b.length), (a.mass, a.length));
    }
    for (a, b) in d.cables.iter().zip(&r.cables) {
        assert_eq!(b.stiffness, a.stiffness * RIGID_FACTOR);
    }
    assert_eq!(d.foils, r.foils);
}

#[test]
fn into_a_wall_the_rigid_kite_pulls_harder_and_both_lose_most_energy() {
    let d = reference();
    let dt = 5e-5;
    let case = Case {
        index: 0,
        target: Target::Wall,
        speed: 6.0,
        height: 0.0,
        // Turned a quarter about Y.
        rotation: [0.5f64.sqrt(), 0.0, 0.5f64.sqrt(), 0.0],
        offset: 0.0,
    };
    let soft = relax(&d, 10, dt, "tensegrity").unwrap();
    let hard = relax(&rigid(&d), 10, dt, "rigid").unwrap();
    let a = run_case(&soft, &case, 9.81).unwrap();
    let b = run_case(&hard, &case, 9.81).unwrap();
    assert!(a.touched && b.touched);
    assert!(
        b.peak_force > 1.5 * a.peak_force,
        "rigid {} N against tensegrity {} N",
        b.peak_force,
        a.peak_force
    );
    assert!(b.peak_deceleration > a.peak_deceleration);
    for o in [&a, &b] {
        assert!(o.peak_force.is_finite() && o.peak_force > 0.0);
        assert!(
            o.absorbed_share > 0.3 && o.absorbed_share < 1.05,
            "{}: {}",
            o.kite,
            o.absorbed_share
        );
    }
}

#[test]
fn a_case_is_the_same_case_at_every_step() {
    // The kite relaxes at one step whatever the impacts' step, so halving
    // the step changes only how finely the impact is resolved. (Relaxed at
    // the impacts' own step it came out turned and ringing differently, and
    // a case's rod moment moved by a factor of 2 between steps.)
    let d = rigid(&reference());
    let (coarse, fine) = (
        relax(&d, 10, 2e-5, "rigid").unwrap(),
        relax(&d, 10, 1e-5, "rigid").unwrap(),
    );
    assert_eq!(coarse.rest_moments(), fine.rest_moments());
    assert_eq!(coarse.rest_tensions(), fine.rest_tensions());
    // Prestressed: at rest its cables pull (a slack one reads 0).
    let tensions = coarse.rest_tensions();
    assert!(tensions.iter().all(|t| t.is_finite() && *t >= 0.0));
    assert!(tensions.iter().filter(|t| **t > 0.0).count() >= tensions.len() / 2);
    let case = Case {
        index: 0,
        target: Target::Pole,
        speed: 8.0,
        height: 0.0,
        rotation: [0.8f64.sqrt(), 0.2f64.sqrt(), 0.0, 0.0],
        offset: 0.1,
    };
    let a = run_case(&coarse, &case, 9.81).unwrap();
    let b = run_case(&fine, &case, 9.81).unwrap();
    assert!(a.touched && b.touched);
    // This case converges slowly (its rod moment is 520, 472, 443 and
    // 434 N m at 20, 10, 5 and 2.5 us, 9 % apart at these two): within
    // 15 %, where the old relaxation differed by factors of 2.
    for (name, x, y) in [
        ("peak force", a.peak_force, b.peak_force),
        ("rod moment", a.rod_load, b.rod_load),
        ("cable load", a.cable_load, b.cable_load),
        ("absorbed", a.absorbed, b.absorbed),
    ] {
        assert!(
            (x - y).abs() < 0.15 * x.abs().max(y.abs()),
            "{name}: {x} at 20 us, {y} at 10 us"
        );
    }
}
