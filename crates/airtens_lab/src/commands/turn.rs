//! `steer` and `tensions`: the turn (section 3.2.2, Figures 4 and 5), and
//! what each writes of it.

use super::options::*;
use airtens_lab::checked::{above, within};
use airtens_lab::experiments::{write_steer, write_tensions};
use clap::Args;

/// The turn: full right input, then released.
#[derive(Args, Clone)]
pub struct Turn {
    #[command(flatten)]
    pub turn: TurnArgs,
    #[command(flatten)]
    pub groups: FlightGroups,
    #[command(flatten)]
    pub winds: WindsOption,
}

impl Turn {
    /// Runs the command: `steer` writes the steering angle, `tensions`
    /// (`tensions` true) the cable tensions.
    pub fn run(&self, tensions: bool) -> Result<(), String> {
        let (lab, t) = (&self.groups.lab()?, &self.turn);
        let runs = super::turn_of(
            lab,
            t,
            &self.winds.winds(self.groups.step.dt, &super::TURN_WINDS)?,
        );
        let files = if tensions {
            write_tensions(lab, &runs)?;
            ["tensions.csv", "tensions.png"]
        } else {
            write_steer(lab, &runs)?;
            ["steer.csv", "steer.png"]
        };
        super::steps_of(runs.runs.iter().map(|(_, r)| r).collect());
        super::wrote(lab, &files);
        super::check_flights(super::turn_failures(&runs), runs.runs.len())?;
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct TurnArgs {
    /// When full right input starts, s.
    #[arg(long, default_value_t = 20.0, value_parser = within(0.0, 1e7, "s"))]
    pub turn_start: f64,
    /// When it is released, s.
    #[arg(long, default_value_t = 100.0, value_parser = within(0.0, 1e7, "s"))]
    pub turn_end: f64,
    /// Simulated seconds.
    #[arg(long, default_value_t = 160.0, value_parser = above(0.0, 1e7, "s"))]
    pub turn_duration: f64,
}
