//! `stability`: the size study (section 3.2.1, Figure 3).

use super::options::*;
use airtens_lab::checked::{above, count, within};
use airtens_lab::experiments::stability;
use clap::Args;

/// The size study (section 3.2.1, Figure 3).
#[derive(Args, Clone)]
pub struct Stability {
    #[command(flatten)]
    pub study: StabilityArgs,
    #[command(flatten)]
    pub groups: FlightGroups,
    #[command(flatten)]
    pub winds: WindsOption,
}

impl Stability {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, s) = (&self.groups.lab()?, &self.study);
        let winds = self.winds.winds(self.groups.step.dt, &super::SIZE_WINDS)?;
        let runs = stability(
            &lab.with_yaw_kick(s.yaw_kick),
            &winds,
            &s.sizes,
            s.duration,
            s.seeds,
        )?;
        for r in &runs {
            println!(
                "{:>12} {:>4} m seed {}: {}, oscillation span {:.2} m{}",
                r.wind.name(),
                r.size,
                r.seed,
                r.record
                    .crashed_at
                    .map_or("no crash".into(), |t| format!("crashed at {t:.1} s")),
                r.oscillation_span(super::SETTLE),
                airtens_lab::summary::margin_note(r.record.smallest_margin.as_ref())
            );
        }
        super::steps_of(runs.iter().map(|r| &r.record).collect());
        super::wrote(lab, &["stability.csv", "stability.png"]);
        if s.seeds > 1 {
            print!(
                "{}",
                airtens_lab::experiments::seed_summary(
                    &runs,
                    airtens_lab::experiments::SEED_SUMMARY_SETTLE
                )
            );
            super::wrote(lab, &["stability_summary.md"]);
        }
        super::check_flights(super::size_failures(&runs), runs.len())?;
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct StabilityArgs {
    /// Kite sizes (spine length), m.
    #[arg(long, value_delimiter = ',', default_value = "2.9,3.3,3.9,5.8", value_parser = above(0.0, 100.0, "m"))]
    pub sizes: Vec<f64>,
    /// Simulated seconds per size.
    #[arg(long, default_value_t = 120.0, value_parser = above(0.0, 1e7, "s"))]
    pub duration: f64,
    /// Sideways launch offset of the size study, degrees (excites the
    /// sideways modes that speed-only noise cannot).
    #[arg(long, default_value_t = 10.0, value_parser = within(-90.0, 90.0, "degrees"))]
    pub yaw_kick: f64,
    /// Wind seeds per size (from --seed on); with more than one,
    /// `stability_summary.md` gives crashes and spans over the seeds.
    #[arg(long, default_value_t = 1, value_parser = count(1usize, 1_000_000))]
    pub seeds: usize,
}
