//! `smallest-stable`: the smallest size that flies the whole run in every
//! seed, by bisection.

use super::options::*;
use airtens_lab::checked::{above, count};
use airtens_lab::experiments::WindCase;
use clap::Args;

/// The smallest stable size.
#[derive(Args, Clone)]
pub struct SmallestStable {
    #[command(flatten)]
    pub args: SmallestStableArgs,
    #[command(flatten)]
    pub groups: FlightGroups,
    #[command(flatten)]
    pub winds: WindsOption,
}

impl SmallestStable {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, a) = (&self.groups.lab()?, &self.args);
        use airtens_lab::sweep::USAGE;
        let SmallestStableArgs {
            from,
            to,
            seeds,
            duration,
            tolerance,
        } = a;
        if from >= to {
            return Err(format!(
                "{USAGE}--from and --to must be sizes with from < to, got {from} and {to}"
            ));
        }
        let wind = self.winds.one(self.groups.step.dt, WindCase::Gusts)?;
        let found = airtens_lab::smallest::smallest_stable(
            lab,
            wind,
            (*from, *to),
            *seeds,
            *duration,
            *tolerance,
        );
        let md = airtens_lab::smallest::report(&found, wind, *seeds, *duration);
        std::fs::write(lab.out.join("smallest_stable.md"), &md).map_err(|e| e.to_string())?;
        print!("{md}");
        super::wrote(lab, &["smallest_stable.md"]);
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct SmallestStableArgs {
    /// Smallest size tried, m.
    #[arg(long, default_value_t = 1.5, value_parser = above(0.0, 100.0, "m"))]
    pub from: f64,
    /// Largest size tried, m.
    #[arg(long, default_value_t = 5.8, value_parser = above(0.0, 100.0, "m"))]
    pub to: f64,
    /// Wind seeds per size.
    #[arg(long, default_value_t = 4, value_parser = count(1u64, 1_000_000))]
    pub seeds: u64,
    /// Seconds flown.
    #[arg(long, default_value_t = 60.0, value_parser = above(0.0, 1e7, "s"))]
    pub duration: f64,
    /// Stop when the bracket is this narrow, m.
    #[arg(long, default_value_t = 0.05, value_parser = above(0.0, 100.0, "m"))]
    pub tolerance: f64,
}
