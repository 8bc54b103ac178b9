//! `trim`: the trim at --wind (a Newton solve on the whole structure) and
//! the modes there, least stable first.

use super::options::*;
use airtens_lab::checked::{above, count, within};
use airtens_lab::experiments::Lab;
use clap::Args;

/// The trim and its modes.
#[derive(Args, Clone)]
pub struct Trim {
    #[command(flatten)]
    pub args: TrimArgs,
    #[command(flatten)]
    pub kite: KiteOptions,
    #[command(flatten)]
    pub foil: FoilOption,
    #[command(flatten)]
    pub wind: WindOptions,
    #[command(flatten)]
    pub output: Output,
}

impl Trim {
    /// The lab these options describe.
    fn lab(&self) -> Result<Lab, String> {
        LabOptions {
            kite: Some(&self.kite),
            foil: Some(&self.foil),
            wind: Some(&self.wind),
            output: Some(&self.output),
            ..LabOptions::default()
        }
        .lab()
    }

    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let lab = &self.lab()?;
        let TrimArgs {
            modes,
            below_hz,
            input,
            depower,
        } = self.args.clone();
        if depower != 0.0 && lab.design.depower.is_none() {
            return Err(format!(
                "{}--depower: design '{}' has no depower actuator",
                airtens_lab::sweep::USAGE,
                lab.design.name
            ));
        }
        let (mut sim, id) = airtens_lab::envelope::kite_sim(lab, lab.design.size, lab.wind_speed)?;
        if let Some(k) = sim.kite_mut(id) {
            k.input = input;
            k.depower = depower;
        }
        let start = std::time::Instant::now();
        let s = sim
            .kite_stability(id, &airtens_physics::analysis::TrimOptions::default())
            .map_err(|e| e.to_string())?;
        println!(
            "{} at {} m/s, input {input}: trim in {} Newton steps (largest force left {:.1e} N), \
         elevation {:.2} deg, steering angle {:.2} deg, tether tension {:.2} N; {} modes ({}); \
         analysis {:.0} ms",
            lab.design.name,
            lab.wind_speed,
            s.trim.iterations,
            s.trim.residual,
            s.elevation,
            sim.kite(id)
                .and_then(|k| k.sample())
                .map_or(f64::NAN, |k| k.steering_angle),
            s.tether_tension,
            s.modes.len(),
            if s.is_stable() {
                "all decay"
            } else {
                "some grow"
            },
            start.elapsed().as_secs_f64() * 1e3
        );
        print_aero(&sim, id, depower);
        if lab.design.depower.is_some() {
            // The other end of the depower's range, trimmed on its own.
            let other = if depower < 1.0 { 1.0 } else { 0.0 };
            let (mut sim, id) =
                airtens_lab::envelope::kite_sim(lab, lab.design.size, lab.wind_speed)?;
            if let Some(k) = sim.kite_mut(id) {
                k.input = input;
                k.depower = other;
            }
            match sim.trim(&airtens_physics::analysis::TrimOptions::default()) {
                Ok(_) => {
                    let s = sim.kite(id).and_then(|k| k.sample());
                    println!(
                        "at depower {other}: elevation {:.2} deg, tether tension {:.2} N",
                        s.map_or(f64::NAN, |s| s.elevation),
                        s.map_or(f64::NAN, |s| s.tether_tension)
                    );
                    print_aero(&sim, id, other);
                }
                Err(e) => println!("at depower {other}: no trim ({e})"),
            }
        }
        println!(
            "| mode | frequency (Hz) | damping ratio | growth (1/s) | lateral | elevation | radial | roll | pitch | yaw | deformation |"
        );
        println!("|---|---|---|---|---|---|---|---|---|---|---|");
        for m in s
            .modes
            .iter()
            .filter(|m| m.mode.frequency() < below_hz)
            .take(modes)
        {
            let h = m.shares;
            println!(
                "| {} | {:.3} | {:+.4} | {:+.4} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                m.kind,
                m.mode.frequency(),
                m.mode.damping_ratio(),
                m.mode.growth_rate(),
                h.lateral,
                h.elevation,
                h.radial,
                h.roll,
                h.pitch,
                h.yaw,
                h.deformation
            );
        }
        Ok(())
    }
}

/// The kite's lift, drag and lift-to-drag ratio at the trim, and each sail's
/// angle of attack and coefficients.
fn print_aero(
    sim: &airtens_physics::sim::Simulation,
    id: airtens_physics::sim::KiteId,
    depower: f64,
) {
    let Some(aero) = sim.kite_aero_in_mean_wind(id) else {
        return;
    };
    let rho = sim.settings().air_density;
    println!(
        "sails at the trim, depower {depower}: lift {:.2} N, drag {:.2} N, lift-to-drag ratio {:.2} \
         (C_L {:.3}, C_D {:.3} on {:.2} m^2), mean angle of attack {:.2} deg",
        aero.lift,
        aero.drag,
        aero.lift_to_drag(),
        aero.lift_coefficient(rho),
        aero.drag_coefficient(rho),
        aero.area,
        aero.mean_angle_of_attack()
    );
    println!("| sail | angle of attack (deg) | aspect ratio | C_L | C_D | C_L / C_D |");
    println!("|---|---|---|---|---|---|");
    for sail in &aero.sails {
        match &sail.aero {
            Some(a) => println!(
                "| {} | {:.2} | {:.2} | {:.3} | {:.3} | {:.2} |",
                sail.label,
                a.alpha.to_degrees(),
                a.aspect,
                a.c_l,
                a.c_d,
                a.c_l / a.c_d
            ),
            None => println!("| {} | edge-on | | | | |", sail.label),
        }
    }
}

#[derive(Args, Clone)]
pub struct TrimArgs {
    /// Modes to list.
    #[arg(long, default_value_t = 12, value_parser = count(1usize, 100_000))]
    pub modes: usize,
    /// List only the modes under this frequency, Hz.
    #[arg(long, default_value_t = airtens_lab::envelope::FLIGHT_MODE_MAX_HZ, value_parser = above(0.0, 1e4, "Hz"))]
    pub below_hz: f64,
    /// Steering input held, in [-1, 1] (the turned trim: the steering
    /// angle the kite holds).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = within(-1.0, 1.0, ""))]
    pub input: f64,
    /// Depower input held, in [0, 1], for a design with a depower actuator
    /// (the other end of its range is trimmed too, for its sails).
    #[arg(long, default_value_t = 0.0, value_parser = within(0.0, 1.0, ""))]
    pub depower: f64,
}
