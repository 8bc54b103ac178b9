//! `sweep`: every combination of parameter ranges and seeds, one CSV row
//! per run, or one shard of it.

use super::options::*;
use airtens_lab::checked::{above, count, within};
use airtens_lab::experiments::WindCase;
use clap::Args;

/// A design sweep, or one shard of it.
#[derive(Args, Clone)]
pub struct Sweep {
    #[command(flatten)]
    pub args: SweepArgs,
    #[command(flatten)]
    pub groups: FlightGroups,
    #[command(flatten)]
    pub winds: WindsOption,
}

impl Sweep {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, a) = (&self.groups.lab()?, &self.args);
        use airtens_lab::sweep::{Param, Sweep, USAGE, run_sweep, shard_from};
        let SweepArgs {
            params,
            seeds,
            duration,
            input,
            shard,
            shards,
        } = a;
        let params = params
            .iter()
            .map(|p| Param::parse(p, &lab.design))
            .collect::<Result<Vec<_>, _>>()?;
        if !(duration.is_finite() && *duration > airtens_lab::sweep::STEER_AT) {
            return Err(format!(
                "{USAGE}--duration must be longer than {} s, got {duration}",
                airtens_lab::sweep::STEER_AT
            ));
        }
        let wind = self.winds.one(self.groups.step.dt, WindCase::Steady)?;
        let shard = shard_from(shard.as_deref(), *shards)?;
        let sweep = Sweep {
            params,
            seeds: *seeds,
            duration: *duration,
            input: *input,
            wind,
        };
        for path in run_sweep(lab, &sweep, shard)? {
            println!("wrote {}", path.display());
        }
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct SweepArgs {
    /// PATH=LO:HI:N (N values from LO to HI), repeated.
    #[arg(long = "param", required = true)]
    pub params: Vec<String>,
    /// Wind seeds per combination.
    #[arg(long, default_value_t = 1, value_parser = count(1u64, 1_000_000))]
    pub seeds: u64,
    /// Seconds flown.
    #[arg(long, default_value_t = 60.0, value_parser = above(0.0, 1e7, "s"))]
    pub duration: f64,
    /// Steering input held from 10 s.
    #[arg(long, default_value_t = 1.0, value_parser = within(-1.0, 1.0, ""))]
    pub input: f64,
    /// This process's shard, I/N (else SLURM_ARRAY_TASK_ID and _COUNT,
    /// or JOB_COMPLETION_INDEX with --shards).
    #[arg(long)]
    pub shard: Option<String>,
    /// The number of shards, with JOB_COMPLETION_INDEX.
    #[arg(long, value_parser = count(1usize, 1_000_000))]
    pub shards: Option<usize>,
}
