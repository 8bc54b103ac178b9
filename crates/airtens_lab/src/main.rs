//! `airtens_lab`: reproduces the report's experiments from the command line.

use airtens_lab::flight::Flight;
use airtens_physics::design::KiteDesign;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let design = KiteDesign::load("assets/kites/reference.kite.ron").unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    let duration: f64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(30.0);
    let n: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(10);
    let dt: f64 = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(2e-4);
    let mut f = Flight::new(design.with_nodes(n), duration);
    f.dt = dt;
    if args.get(4).is_some() {
        f.steering = |t| if t > 20.0 && t < 80.0 { 1.0 } else { 0.0 };
    }
    if let Some(k) = args.get(5).and_then(|a| a.parse().ok()) {
        f.yaw_kick = k;
    }
    f.record_every = 100;
    let r = f.run();
    for s in r.samples.iter().step_by(15) {
        println!(
            "t {:6.2} elev {:6.2} steer {:6.2} osc {:6.2} T {:7.2} com {:6.2} {:6.2} {:6.2} max cable {:6.1} {:?}",
            s.time,
            s.elevation,
            s.steering_angle,
            s.oscillation,
            s.tether_tension,
            s.centre_of_mass.x,
            s.centre_of_mass.y,
            s.centre_of_mass.z,
            s.cable_tensions.iter().cloned().fold(0.0, f64::max),
            s.state
        );
    }
    println!("wall {:.2}s errors {:?}", r.wall_seconds, r.errors.first());
}
