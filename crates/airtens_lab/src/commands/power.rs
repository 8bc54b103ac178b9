//! `power`: pumping cycles at several wind speeds, in steady wind and in
//! IEC turbulence, against Loyd's crosswind limit.

use super::options::*;
use airtens_lab::checked::{above, count};
use airtens_lab::experiments::WindCase;
use clap::Args;

/// Pumping cycles and their power.
#[derive(Args, Clone)]
pub struct Power {
    #[command(flatten)]
    pub args: PowerArgs,
    #[command(flatten)]
    pub groups: KiteGroups,
    #[command(flatten)]
    pub foil: FoilOption,
    #[command(flatten)]
    pub step: StepOptions,
    #[command(flatten)]
    pub winds: WindsOption,
    #[command(flatten)]
    pub turbulence: TurbulenceOptions,
    #[command(flatten)]
    pub grid: TurbulenceGridOptions,
}

impl Power {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let lab = &self.groups.turbulent_lab(
            &self.foil,
            &self.step,
            None,
            None,
            (&self.turbulence, &self.grid),
        )?;
        let plan = airtens_lab::power::PowerPlan {
            speeds: self.args.speeds.clone(),
            winds: self
                .winds
                .winds(self.step.dt, &[WindCase::Steady, WindCase::Turbulence])?,
            seeds: self.args.seeds,
            seconds: 60.0 * self.args.minutes,
        };
        let md = airtens_lab::power::power_study(lab, &plan)?;
        print!("{md}");
        super::wrote(
            lab,
            &[
                "power.csv",
                "power_cycle.csv",
                "power.md",
                "power.png",
                "power_cycle.png",
            ],
        );
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct PowerArgs {
    /// Wind speeds, m/s.
    #[arg(long, value_delimiter = ',', default_value = "4,6,8,10,12,14", value_parser = above(0.0, 100.0, "m/s"))]
    pub speeds: Vec<f64>,
    /// Wind seeds from --seed on, in every wind but the steady one.
    #[arg(long, default_value_t = 1, value_parser = count(1u64, 10_000))]
    pub seeds: u64,
    /// Minutes of cycles after the 20 s climb.
    #[arg(long, default_value_t = 12.0, value_parser = above(0.0, 1e5, "minutes"))]
    pub minutes: f64,
}
