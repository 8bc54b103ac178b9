//! `line`: the tether's weight and drag (a massless line, a sagging chain
//! and a chain in the wind, at each length).

use super::options::*;
use airtens_lab::checked::{above, count};
use clap::Args;

/// The line study.
#[derive(Args, Clone)]
pub struct Line {
    #[command(flatten)]
    pub args: LineArgs,
    #[command(flatten)]
    pub groups: KiteGroups,
    #[command(flatten)]
    pub foil: FoilOption,
    #[command(flatten)]
    pub step: StepOptions,
    #[command(flatten)]
    pub wind: WindOptions,
}

impl Line {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, a) = (
            &self
                .groups
                .lab(Some(&self.foil), Some(&self.step), Some(&self.wind), None)?,
            &self.args,
        );
        let LineArgs { lengths, segments } = a;
        if *segments < 2 {
            return Err(format!(
                "--segments must be at least 2 (a chain), got {segments}"
            ));
        }
        print!(
            "{}",
            airtens_lab::line::line_study(lab, lengths, *segments)?
        );
        super::wrote(lab, &["line.csv", "line.md", "line.png"]);
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct LineArgs {
    /// Line lengths, m.
    #[arg(long, value_delimiter = ',', default_values_t = [30.0, 100.0], value_parser = above(0.0, 1e4, "m"))]
    pub lengths: Vec<f64>,
    /// Segments of the chain.
    #[arg(long, default_value_t = 30, value_parser = count(1usize, 1000))]
    pub segments: usize,
}
