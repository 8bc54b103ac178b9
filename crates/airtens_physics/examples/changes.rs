//! What adding and removing a kite costs the engine (no Bevy): twin worlds
//! of `COUNT` reference kites (N = 20, 20 m apart, one 64 Hz step per
//! advance, one thread) fly side by side; in one, a kite is added and later
//! removed, and the extra time of the advance each change lands in is the
//! changed world's advance less its twin's (medians of `REPEATS`). With a
//! third argument the world is laid out whole at every change, as before the
//! engine followed changes.
//!
//! `cargo run --release -p airtens_physics --example changes -- 400 24 [whole]`

use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use airtens_physics::sim::{Settings, Simulation};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let count: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(400);
    let reps: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(20);
    let whole = args.get(3).is_some();
    let design = KiteDesign::load("assets/kites/reference.kite.ron")
        .unwrap()
        .with_nodes(20);
    let build = |i: usize| {
        let anchor = Vector3::new(0.0, 0.0, 20.0 * i as f64);
        let pose = KitePose::launch(&design, anchor, Vector3::x());
        design.build(&pose, anchor).unwrap()
    };
    let world = || {
        let mut sim = Simulation::new(Settings {
            dt: 1.0 / 64.0,
            islands: false,
            ..Settings::default()
        });
        sim.lay_out_whole_on_change(whole);
        for i in 0..count {
            sim.add_kite(&build(i));
        }
        sim.advance(64);
        sim
    };
    let (mut a, mut b) = (world(), world());
    let extra = build(count + 1);
    let time = |sim: &mut Simulation| {
        let t = Instant::now();
        sim.advance(1);
        t.elapsed().as_secs_f64() * 1e3
    };
    let (mut add, mut remove, mut plain) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..reps {
        for _ in 0..(r % 4) + 1 {
            a.advance(1);
            b.advance(1);
        }
        let t = Instant::now();
        let id = a.add_kite(&extra);
        a.advance(1);
        let ta = t.elapsed().as_secs_f64() * 1e3;
        let tb = time(&mut b);
        add.push(ta - tb);
        plain.push(tb);
        for _ in 0..3 {
            a.advance(1);
            b.advance(1);
        }
        let t = Instant::now();
        a.remove_kite(id);
        a.advance(1);
        let ta = t.elapsed().as_secs_f64() * 1e3;
        let tb = time(&mut b);
        remove.push(ta - tb);
        plain.push(tb);
    }
    let med = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mean = plain.iter().sum::<f64>() / plain.len() as f64;
    println!(
        "{count} kites{}: twin tick mean {mean:.3} ms; extra of the add tick {:.3} ms, of the remove tick {:.3} ms (medians)",
        if whole { " (whole layout)" } else { "" },
        med(add),
        med(remove)
    );
}
