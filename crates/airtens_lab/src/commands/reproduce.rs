//! `reproduce`: the size study, the turn and their tensions, and
//! summary.md beside the report's figures.

use super::options::*;
use super::stability::StabilityArgs;
use super::turn::TurnArgs;
use airtens_lab::experiments::{stability, write_steer, write_tensions};
use airtens_lab::summary::summary;
use clap::Args;

/// The report's three experiments and the summary.
#[derive(Args, Clone)]
pub struct Reproduce {
    #[command(flatten)]
    pub stability: StabilityArgs,
    #[command(flatten)]
    pub turn: TurnArgs,
    #[command(flatten)]
    pub groups: FlightGroups,
}

impl Reproduce {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, s, turn) = (&self.groups.lab()?, &self.stability, &self.turn);
        // The report's winds, each figure its own.
        let report = WindsOption { winds: None };
        let runs = stability(
            &lab.with_yaw_kick(s.yaw_kick),
            &report.winds(self.groups.step.dt, &super::SIZE_WINDS)?,
            &s.sizes,
            s.duration,
            s.seeds,
        )?;
        let turn = super::turn_of(
            lab,
            turn,
            &report.winds(self.groups.step.dt, &super::TURN_WINDS)?,
        );
        write_steer(lab, &turn)?;
        write_tensions(lab, &turn)?;
        let md = summary(&runs, &turn, super::SETTLE)?;
        std::fs::write(lab.out.join("summary.md"), &md).map_err(|e| e.to_string())?;
        print!("{md}");
        super::steps_of(
            runs.iter()
                .map(|r| &r.record)
                .chain(turn.runs.iter().map(|(_, r)| r))
                .collect(),
        );
        super::wrote(
            lab,
            &[
                "stability.csv",
                "stability.png",
                "steer.csv",
                "steer.png",
                "tensions.csv",
                "tensions.png",
                "summary.md",
            ],
        );
        let mut failed = super::size_failures(&runs);
        failed.extend(super::turn_failures(&turn));
        super::check_flights(failed, runs.len() + turn.runs.len())?;
        Ok(())
    }
}
