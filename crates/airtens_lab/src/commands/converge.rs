//! `converge`: the held steering angle and tether tension at several N
//! (convergence in N), in steady wind.

use super::options::*;
use airtens_lab::checked::{above, count};
use airtens_lab::experiments::convergence;
use clap::Args;

/// The held angle and tension at several N.
#[derive(Args, Clone)]
pub struct Converge {
    #[command(flatten)]
    pub args: ConvergeArgs,
    #[command(flatten)]
    pub groups: KiteGroups,
    #[command(flatten)]
    pub foil: FoilOption,
    #[command(flatten)]
    pub step: StepOptions,
    #[command(flatten)]
    pub wind: WindOptions,
}

impl Converge {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, a) = (
            &self
                .groups
                .lab(Some(&self.foil), Some(&self.step), Some(&self.wind), None)?,
            &self.args,
        );
        let ConvergeArgs {
            resolutions,
            duration,
        } = a;
        let runs = convergence(lab, resolutions, *duration);
        println!("| N | dt (ms) | steering angle (deg) | tether tension (N) | wall (s) |");
        println!("|---|---|---|---|---|");
        for r in &runs {
            println!(
                "| {} | {:.4} | {:.3} | {:.2} | {:.1} |{}",
                r.nodes,
                r.dt * 1e3,
                r.angle,
                r.tension,
                r.wall,
                if r.failure.is_some() { " FAILED" } else { "" }
            );
        }
        let failed: Vec<String> = runs.iter().filter_map(|r| r.failure.clone()).collect();
        super::check_flights(failed, runs.len())?;
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct ConvergeArgs {
    /// Nodes per rod to compare.
    #[arg(long, value_delimiter = ',', default_value = "10,20,40", value_parser = count(3usize, 200))]
    pub resolutions: Vec<usize>,
    /// Seconds of full input from launch.
    #[arg(long, default_value_t = 60.0, value_parser = above(0.0, 1e7, "s"))]
    pub duration: f64,
}
