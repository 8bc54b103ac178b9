//! `envelope`: trim, least-damped mode and flights against wind speed (and
//! size).

use super::options::*;
use airtens_lab::checked::{above, count, within};
use clap::Args;

/// The flight envelope.
#[derive(Args, Clone)]
pub struct Envelope {
    #[command(flatten)]
    pub args: EnvelopeArgs,
    #[command(flatten)]
    pub groups: KiteGroups,
    #[command(flatten)]
    pub foil: FoilOption,
    #[command(flatten)]
    pub wind: WindOptions,
    #[command(flatten)]
    pub gusts: GustOptions,
}

impl Envelope {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, e) = (
            &self
                .groups
                .lab(Some(&self.foil), None, Some(&self.wind), Some(&self.gusts))?,
            &self.args,
        );
        use airtens_lab::envelope::*;
        let [from, to, step] = <[f64; 3]>::try_from(e.speeds.as_slice()).map_err(|_| {
            format!(
                "--speeds takes from,to,step, got {} numbers",
                e.speeds.len()
            )
        })?;
        if !(from > 0.0 && to >= from && step > 0.0 && (to - from) / step <= 1000.0) {
            return Err(format!(
                "--speeds {from},{to},{step}: need 0 < from <= to and a step giving at most 1000 speeds"
            ));
        }
        let mut speeds: Vec<f64> = (0..=((to - from) / step + 1e-9).floor() as usize)
            .map(|k| from + k as f64 * step)
            .collect();
        // Every speed flown is analysed too.
        if !e.no_flights {
            speeds.extend(e.flight_speeds.iter().copied());
        }
        speeds.sort_by(f64::total_cmp);
        speeds.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let plan = EnvelopePlan {
            sizes: e.sizes.clone().unwrap_or_else(|| vec![lab.design.size]),
            speeds,
            flight_speeds: if e.no_flights {
                Vec::new()
            } else {
                e.flight_speeds.clone()
            },
            flight_duration: e.flight_duration,
            seeds: e.seeds,
            integrators: e
                .integrators
                .iter()
                .map(|i| match i {
                    IntegratorArg::Implicit => (
                        airtens_physics::sim::Integrator::ImplicitRods,
                        e.implicit_dt,
                    ),
                    IntegratorArg::Explicit => (
                        airtens_physics::sim::Integrator::SymplecticEuler,
                        e.explicit_dt,
                    ),
                })
                .collect(),
            yaw_kick: e.yaw_kick,
        };
        let mut points = Vec::new();
        let mut onsets = Vec::new();
        for &size in &plan.sizes {
            eprintln!(
                "analysing the {size} m kite at {} speeds",
                plan.speeds.len()
            );
            let (p, onset) = sweep(lab, size, &plan.speeds)?;
            for q in &p {
                if let Err(why) = &q.result {
                    eprintln!("{size} m at {} m/s: {why}", q.speed);
                }
            }
            points.extend(p);
            onsets.extend(onset);
        }
        if points.iter().all(|p| p.result.is_err()) {
            return Err("no trim at any speed swept".into());
        }
        let flights = fly(lab, &plan);
        let md = write_envelope(lab, &plan, &points, &onsets, &flights)?;
        print!("{md}");
        for n in [
            "envelope.csv",
            "envelope_modes.csv",
            "envelope_flights.csv",
            "envelope.png",
            "envelope.md",
        ] {
            println!("wrote {}", lab.path(n).display());
        }
        let failed: Vec<String> = flights
            .iter()
            .filter(|f| f.verdict == "failed")
            .map(|f| {
                format!(
                    "{} m at {} m/s in {} ({}): the flight went non-finite",
                    f.size,
                    f.speed,
                    f.wind.name(),
                    f.integrator_name()
                )
            })
            .collect();
        super::check_flights(failed, flights.len())
    }
}

#[derive(Args, Clone)]
pub struct EnvelopeArgs {
    /// Kite sizes (spine length), m (default: the design's own).
    #[arg(long, value_delimiter = ',', value_parser = above(0.0, 100.0, "m"))]
    pub sizes: Option<Vec<f64>>,
    /// The analysis' wind speeds: from,to,step in m/s.
    #[arg(long, value_delimiter = ',', default_value = "2,14,0.25", value_parser = within(0.0, 60.0, "m/s"))]
    pub speeds: Vec<f64>,
    /// Wind speeds to fly, m/s.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "2,3,4,5,6,7,8,9,10,11,12,13,14",
        value_parser = within(0.0, 60.0, "m/s")
    )]
    pub flight_speeds: Vec<f64>,
    /// Seconds per flight.
    #[arg(long, default_value_t = 120.0, value_parser = above(0.0, 1e7, "s"))]
    pub flight_duration: f64,
    /// Gust seeds per speed and integrator (0: the steady flights only).
    #[arg(long, default_value_t = 2, value_parser = count(0usize, 1_000_000))]
    pub seeds: usize,
    /// Integrators to fly.
    #[arg(long, value_delimiter = ',', default_value = "implicit,explicit")]
    pub integrators: Vec<IntegratorArg>,
    /// The implicit flights' step, s (default: chosen, as the plugin does).
    #[arg(long, value_parser = above(0.0, 0.05, "s"))]
    pub implicit_dt: Option<f64>,
    /// The explicit flights' step, s (default: chosen, as the plugin does:
    /// half its stability bound).
    #[arg(long, value_parser = above(0.0, 0.05, "s"))]
    pub explicit_dt: Option<f64>,
    /// Sideways launch offset, degrees (seeds the asymmetric modes).
    #[arg(long, default_value_t = 2.0, value_parser = within(-90.0, 90.0, "degrees"))]
    pub yaw_kick: f64,
    /// Only the analysis, no flights.
    #[arg(long)]
    pub no_flights: bool,
}
