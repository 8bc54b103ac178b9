//! A design's rod given as a tube of a material: loading derives its mass,
//! axial and bending stiffness from the tube; bad tubes and rods given twice
//! are errors naming the rod and field.

use airtens_physics::design::KiteDesign;
use airtens_physics::structure::material::{Material, Tube};

const REFERENCE: &str = include_str!("../../../assets/kites/reference.kite.ron");

/// The reference design with its spar's mass, stiffness and bending
/// replaced by `tube` (RON text).
fn with_spar_tube(tube: &str) -> String {
    let spar = REFERENCE.find("name: \"spar\"").expect("the spar");
    let (head, tail) = REFERENCE.split_at(spar);
    let tail = tail
        .replacen("mass: 0.35,", "", 1)
        .replacen("stiffness: 20000.0,", "", 1)
        .replacen("bending: 80.0,", &format!("tube: Some({tube}),"), 1);
    format!("{head}{tail}")
}

#[test]
fn a_tube_spar_gets_the_tubes_mass_and_stiffness() {
    let text = with_spar_tube("(material: CarbonFibre, outer_diameter: 0.02, wall: 0.0012)");
    let design = KiteDesign::from_ron(&text, "tube.kite.ron").expect("a carbon spar");
    let spar = design.rods.iter().find(|r| r.name == "spar").unwrap();
    let tube = Tube {
        material: Material::CarbonFibre,
        outer_diameter: 0.02,
        wall: 0.0012,
    };
    assert_eq!(spar.tube, Some(tube));
    let p = tube.rod_parameters(spar.length);
    assert_eq!(
        (spar.mass, spar.stiffness, spar.bending),
        (p.mass, p.stiffness, p.bending)
    );
    // E I = K L: 120 GPa times pi/64 (20^4 - 17.6^4) mm^4, 377 N m^2.
    assert!(
        (spar.bending * spar.length - 377.3).abs() < 0.5,
        "{}",
        spar.bending
    );
    // Written out and read back, it is the same design.
    let again = KiteDesign::from_ron(&design.to_ron(), "again").unwrap();
    assert_eq!(again, design);
    // Scaled, it is no longer that tube (the report's scaling keeps the
    // mass and scales K), but keeps its numbers.
    let scaled = design.scaled_to(design.size * 1.5);
    let spar = scaled.rods.iter().find(|r| r.name == "spar").unwrap();
    assert_eq!(spar.tube, None);
    assert!((spar.bending - 1.5 * p.bending).abs() < 1e-9);
}

#[test]
fn bad_tubes_and_rods_given_twice_are_named() {
    let error = |tube: &str| {
        KiteDesign::from_ron(&with_spar_tube(tube), "bad.kite.ron")
            .expect_err("refused")
            .to_string()
    };
    let named = |e: &str, field: &str| {
        assert!(e.contains("rod 'spar'") && e.contains(field), "{e}");
    };
    named(
        &error("(material: CarbonFibre, outer_diameter: 0.02, wall: 0.01)"),
        "tube.wall",
    );
    named(
        &error("(material: GlassFibre, outer_diameter: -0.02, wall: 0.001)"),
        "tube.outer_diameter",
    );
    named(
        &error(
            "(material: Custom(youngs_modulus: 0.0, density: 700.0, strength: 1e8), \
             outer_diameter: 0.02, wall: 0.001)",
        ),
        "tube.youngs_modulus",
    );
    // Both a tube and a bending stiffness.
    let twice = with_spar_tube("(material: Bamboo, outer_diameter: 0.02, wall: 0.002)").replacen(
        "tube:",
        "bending: 80.0, tube:",
        1,
    );
    let e = KiteDesign::from_ron(&twice, "twice.kite.ron")
        .expect_err("refused")
        .to_string();
    named(&e, "bending");
    assert!(e.contains("not both"), "{e}");
    // The report's torsion scaling would need a K that depends on N.
    let report = with_spar_tube("(material: Bamboo, outer_diameter: 0.02, wall: 0.002)").replacen(
        "tube:",
        "torsion_scaling: Report, tube:",
        1,
    );
    let e = KiteDesign::from_ron(&report, "report.kite.ron")
        .expect_err("refused")
        .to_string();
    named(&e, "torsion_scaling");
}

#[test]
fn the_carbon_design_has_the_tubes_it_names() {
    let design = KiteDesign::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/kites/carbon.kite.ron"
    ))
    .expect("carbon.kite.ron loads");
    let rod = |name: &str| design.rods.iter().find(|r| r.name == name).unwrap();
    let (spine, spar) = (rod("spine"), rod("spar"));
    // As its comments say: a 40 mm spine of 1.10 kg and K = 482, a 24 mm
    // spar of 0.34 kg and K = 72.5.
    assert!((spine.mass - 1.101).abs() < 1e-3 && (spine.bending - 482.3).abs() < 0.1);
    assert!((spar.mass - 0.342).abs() < 1e-3 && (spar.bending - 72.5).abs() < 0.1);
    assert!(spine.stiffness > 2.5e6 && spar.stiffness > 1.0e6);
}
