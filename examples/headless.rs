//! The kite example's flight without a window or renderer: `MinimalPlugins`
//! and the physics plugin only. Flies 60 simulated seconds (or the number
//! given), steering right from 20 s, and prints telemetry every 5 s.
//!
//! ```text
//! cargo run --example headless -- 60
//! ```

mod support;

use airtens::prelude::*;

fn main() {
    let seconds: f64 = std::env::args()
        .nth(1)
        .map(|s| {
            s.parse().unwrap_or_else(|_| {
                eprintln!("usage: headless [SECONDS]");
                std::process::exit(2)
            })
        })
        .unwrap_or(60.0);
    let design = support::reference_design();
    // One fixed tick (Bevy's 64 Hz) per update, as fast as the machine
    // allows, in the plugin's default step (chosen: one step per tick).
    let mut app = airtens_harness::stepped_app(1.0 / 64.0, StepMode::default());
    app.insert_resource(support::wind(&design, false));
    let kite = app
        .world_mut()
        .spawn_kite_design(&design, DVec3::ZERO, DVec3::X)
        .unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(1)
        });
    let start = std::time::Instant::now();
    let mut next_print = 0.0;
    loop {
        app.update();
        let time = app.world().resource::<SimulationClock>().time;
        if time >= 20.0 {
            app.world_mut().get_mut::<KiteSteering>(kite).unwrap().input = 1.0;
        }
        if time >= next_print {
            if let Some(s) = app.world().get::<KiteSample>(kite) {
                println!(
                    "t {:6.1} s  elevation {:5.1} deg  steering angle {:6.2} deg  tether {:6.1} N  {:?}",
                    s.time, s.elevation, s.steering_angle, s.tether_tension, s.state
                );
            }
            next_print += 5.0;
        }
        if time >= seconds {
            break;
        }
    }
    let wall = start.elapsed().as_secs_f64();
    println!(
        "{seconds} simulated seconds in {wall:.1} s of wall time ({:.0}x real time)",
        seconds / wall
    );
}
