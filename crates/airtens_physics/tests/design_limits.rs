//! Every number of a design file, replaced by NaN, an infinity, a huge, a
//! tiny, a negative or a zero value: nothing panics; NaN and infinities are
//! refused with an error naming the field; whatever is accepted builds and
//! steps without a panic and without a NaN in the state.

use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{Settings, Simulation};

const REFERENCE: &str = include_str!("../../../assets/kites/reference.kite.ron");

mod support;
use support::numbers;

#[test]
fn no_number_of_a_design_can_make_it_panic_or_go_nan() {
    let literals = numbers(REFERENCE);
    assert!(literals.len() > 80, "found {} numbers", literals.len());
    let mut accepted = 0;
    for &(start, end) in &literals {
        for bad in ["NaN", "inf", "-inf", "1e308", "1e-308", "-1.0", "0"] {
            let text = format!("{}{bad}{}", &REFERENCE[..start], &REFERENCE[end..]);
            let what = format!("{} -> {bad} at byte {start}", &REFERENCE[start..end]);
            let parsed = std::panic::catch_unwind(|| KiteDesign::from_ron(&text, "mutated"))
                .unwrap_or_else(|_| panic!("{what}: parsing panicked"));
            let design = match parsed {
                Err(e) => {
                    if ["NaN", "inf", "-inf"].contains(&bad) && e.field.is_some() {
                        assert!(e.message.contains("finite"), "{what}: {e}");
                    }
                    continue;
                }
                Ok(d) => d,
            };
            assert!(
                !["NaN", "inf", "-inf"].contains(&bad),
                "{what}: a non-finite value was accepted"
            );
            accepted += 1;
            let flew = std::panic::catch_unwind(|| {
                let anchor = Vector3::zeros();
                let pose = KitePose::launch(&design, anchor, Vector3::x());
                let kite = design
                    .build(&pose, anchor)
                    .expect("a checked design builds");
                let mut sim = Simulation::new(Settings {
                    dt: 4e-3,
                    ..Default::default()
                });
                sim.add_kite(&kite);
                for _ in 0..4 {
                    sim.advance(4);
                }
                sim.particles().all(|(_, p)| {
                    p.position
                        .iter()
                        .chain(p.velocity.iter())
                        .all(|c| c.is_finite())
                })
            });
            assert!(
                flew.unwrap_or_else(|_| panic!("{what}: building or stepping panicked")),
                "{what}: a non-finite state reached the particles"
            );
        }
    }
    assert!(accepted > 50, "only {accepted} mutations were accepted");
}

#[test]
fn a_nan_mass_is_named_by_its_rod_and_field() {
    let text = REFERENCE.replacen("mass: 0.35,", "mass: NaN,", 1);
    let e = KiteDesign::from_ron(&text, "nan.kite.ron").unwrap_err();
    let shown = e.to_string();
    assert!(
        shown.contains("rod 'spine'") && shown.contains("`mass`"),
        "{shown}"
    );
    assert!(shown.contains("must be positive and finite"), "{shown}");
    assert!(shown.contains("got NaN"), "{shown}");
    assert!(e.position.is_some(), "{shown}");
}

#[test]
fn huge_lengths_and_stiffnesses_are_refused_with_the_limit() {
    for (from, to, field) in [
        ("length: 5.8,", "length: 1e308,", "length"),
        ("stiffness: 20000.0,", "stiffness: 1e308,", "stiffness"),
    ] {
        let e = KiteDesign::from_ron(&REFERENCE.replacen(from, to, 1), "huge").unwrap_err();
        assert_eq!(e.field.as_deref(), Some(field), "{e}");
        assert!(e.message.contains("between"), "{e}");
    }
}
