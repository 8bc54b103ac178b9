//! A seeded, bounded fuzz of the design files: every design in
//! `assets/kites`, edited at random a few places at once (numbers replaced
//! by bad or odd values, a line deleted or repeated, the text cut short, a
//! name swapped for another): parsing never panics; a refused text gets an
//! error that names the file; an accepted one builds and flies a quarter
//! second without a panic, and a particle that is not finite after it is
//! frozen with an error saying so (never a silent NaN).

mod support;

use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{Settings, Simulation};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use support::numbers;

const DESIGNS: [(&str, &str); 5] = [
    (
        "reference",
        include_str!("../../../assets/kites/reference.kite.ron"),
    ),
    (
        "allround",
        include_str!("../../../assets/kites/allround.kite.ron"),
    ),
    (
        "carbon",
        include_str!("../../../assets/kites/carbon.kite.ron"),
    ),
    (
        "eights",
        include_str!("../../../assets/kites/eights.kite.ron"),
    ),
    (
        "power",
        include_str!("../../../assets/kites/power.kite.ron"),
    ),
];

/// Cases per design.
const CASES: usize = 1000;

/// Values a number may become.
const ODD: [&str; 14] = [
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-308",
    "0",
    "-0.0",
    "-1",
    "1",
    "3",
    "1e6",
    "0.5",
    "18446744073709551616",
];

/// `text` with one random edit.
fn edit(text: &str, rng: &mut ChaCha8Rng) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let (literals, names) = (numbers(text), quoted(text));
    // (A text already cut short may have nothing left of a kind.)
    let kind = rng.random_range(0..10);
    let nothing = match kind {
        0..6 => literals.is_empty(),
        6..9 => lines.is_empty(),
        _ => names.is_empty(),
    };
    if nothing {
        return text.to_owned();
    }
    match kind {
        0..6 => {
            let (start, end) = literals[rng.random_range(0..literals.len())];
            let value = if rng.random_bool(0.5) {
                ODD[rng.random_range(0..ODD.len())].to_owned()
            } else {
                // The number scaled by up to a thousand either way.
                let v: f64 = text[start..end].parse().unwrap_or(1.0);
                format!("{:e}", v * 10f64.powf(rng.random_range(-3.0..3.0)))
            };
            format!("{}{value}{}", &text[..start], &text[end..])
        }
        6 => {
            let k = rng.random_range(0..lines.len());
            let mut l = lines.clone();
            l.remove(k);
            l.join("\n")
        }
        7 => {
            let k = rng.random_range(0..lines.len());
            let mut l = lines.clone();
            l.insert(k, lines[k]);
            l.join("\n")
        }
        8 => {
            let mut cut = rng.random_range(0..text.len());
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_owned()
        }
        _ => {
            // One quoted name for another (a cable to a node that is not
            // there, or to the wrong one).
            let (a, b) = (
                names[rng.random_range(0..names.len())],
                names[rng.random_range(0..names.len())],
            );
            text.replacen(&format!("\"{a}\""), &format!("\"{b}x\""), 1)
        }
    }
}

/// The quoted names of a RON text.
fn quoted(text: &str) -> Vec<&str> {
    text.split('"').skip(1).step_by(2).collect()
}

/// Builds and flies an accepted design for a quarter second: whether every
/// particle is finite, or frozen with an error reported.
fn flies_or_says_why(design: &KiteDesign) -> bool {
    let anchor = Vector3::zeros();
    let pose = KitePose::launch(design, anchor, Vector3::x());
    let Ok(kite) = design.build(&pose, anchor) else {
        // (A checked design builds: `from_ron` makes a trial build.)
        return false;
    };
    let mut sim = Simulation::new(Settings {
        dt: 1.0 / 64.0,
        islands: false,
        ..Default::default()
    });
    sim.add_kite(&kite);
    let mut errors = 0;
    for _ in 0..16 {
        errors += sim.advance(1).errors.len();
    }
    sim.particles().all(|(_, p)| {
        let finite = p
            .position
            .iter()
            .chain(p.velocity.iter())
            .all(|c| c.is_finite());
        finite || (p.frozen && errors > 0)
    })
}

#[test]
fn random_edits_of_every_design_never_panic_and_never_go_silently_nan() {
    let mut rng = ChaCha8Rng::seed_from_u64(20261221);
    let (mut refused, mut flown) = (0, 0);
    for (name, original) in DESIGNS {
        for case in 0..CASES {
            let mut text = original.to_owned();
            for _ in 0..rng.random_range(1..=3) {
                text = edit(&text, &mut rng);
            }
            let what = format!("{name} case {case}");
            let file = format!("{name}-fuzz-{case}.kite.ron");
            let parsed = std::panic::catch_unwind(|| KiteDesign::from_ron(&text, &file))
                .unwrap_or_else(|_| panic!("{what}: parsing panicked on\n{text}"));
            match parsed {
                Err(e) => {
                    let shown = e.to_string();
                    assert!(shown.contains(&file), "{what}: {shown}");
                    assert!(!e.message.trim().is_empty(), "{what}: {shown}");
                    refused += 1;
                }
                Ok(design) => {
                    let ok = std::panic::catch_unwind(|| flies_or_says_why(&design))
                        .unwrap_or_else(|_| {
                            panic!("{what}: building or flying panicked on\n{text}")
                        });
                    assert!(ok, "{what}: a silent non-finite state from\n{text}");
                    flown += 1;
                }
            }
        }
    }
    // Both sides were exercised.
    eprintln!("{refused} refused, {flown} flown");
    assert!(
        refused > 500 && flown > 500,
        "{refused} refused, {flown} flown"
    );
}
