//! Trim a kite design at a wind speed and list its modes there, least
//! stable first: the linear stability analysis without Bevy.
//!
//! ```text
//! cargo run --release -p airtens_physics --example stability [WIND_M_S] [DESIGN.kite.ron] [NODES]
//! ```

use airtens_physics::Vector3;
use airtens_physics::analysis::TrimOptions;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{Settings, Simulation};
use airtens_physics::wind::{WindSpec, WindState};
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let speed: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(6.0);
    let path = args.next().unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/kites/reference.kite.ron"
        )
        .to_owned()
    });
    let mut design = match KiteDesign::load(&path) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    if let Some(n) = args.next().and_then(|a| a.parse().ok()) {
        design = design.with_nodes(n);
    }
    let anchor = Vector3::zeros();
    let kite = design
        .build(&KitePose::launch(&design, anchor, Vector3::x()), anchor)
        .expect("a loaded design builds");
    let mut sim = Simulation::new(Settings::default());
    sim.set_wind(WindState::new(
        WindSpec {
            speed,
            ..Default::default()
        },
        1,
    ));
    let id = sim.add_kite(&kite);
    let start = std::time::Instant::now();
    let stability = match sim.kite_stability(id, &TrimOptions::default()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    println!(
        "{}: trim at {speed} m/s in {} Newton steps (residual {:.1e} N): elevation {:.2} deg, \
         tether tension {:.2} N; {} modes; {:.0} ms",
        design.name,
        stability.trim.iterations,
        stability.trim.residual,
        stability.elevation,
        stability.tether_tension,
        stability.modes.len(),
        start.elapsed().as_secs_f64() * 1e3
    );
    for m in stability.modes.iter().take(16) {
        let s = m.shares;
        println!(
            "  {:<40} lat {:.2} elev {:.2} rad {:.2} roll {:.2} pitch {:.2} yaw {:.2} def {:.2}",
            m.describe(),
            s.lateral,
            s.elevation,
            s.radial,
            s.roll,
            s.pitch,
            s.yaw,
            s.deformation
        );
    }
    ExitCode::SUCCESS
}
