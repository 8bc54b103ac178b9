//! `impact`: the collision study (the reference kite and a rigid one into
//! a wall, a pole and the ground, over seeded orientations and speeds).

use super::options::*;
use airtens_lab::checked::count;
use clap::Args;

/// The collision study.
#[derive(Args, Clone)]
pub struct Impact {
    #[command(flatten)]
    pub args: ImpactArgs,
    #[command(flatten)]
    pub groups: KiteGroups,
    #[command(flatten)]
    pub step: StepOptions,
}

impl Impact {
    /// Runs the command.
    pub fn run(&self) -> Result<(), String> {
        let (lab, a) = (
            &self.groups.lab(None, Some(&self.step), None, None)?,
            &self.args,
        );
        let ImpactArgs {
            cases,
            convergence_cases,
        } = a;
        if *cases < 3 || convergence_cases > cases {
            return Err(format!(
                "--cases must be at least 3 and --convergence-cases at most --cases, got \
                 {cases} and {convergence_cases}"
            ));
        }
        let again = if *convergence_cases == 0 {
            *cases
        } else {
            *convergence_cases
        };
        let (md, converged) = airtens_lab::impact::impact_study(lab, *cases, again)?;
        print!("{md}");
        std::fs::write(lab.out.join("impact.md"), &md).map_err(|e| e.to_string())?;
        super::wrote(lab, &["impact.csv", "impact.md", "impact.png"]);
        if !converged {
            return Err(
                "a median moved by 5 % or more when the step was halved: the figures have not \
                 converged; try a smaller --dt"
                    .into(),
            );
        }
        Ok(())
    }
}

#[derive(Args, Clone)]
pub struct ImpactArgs {
    /// Cases per kite (wall, pole and ground in turn).
    #[arg(long, default_value_t = 210, value_parser = count(1usize, 1_000_000))]
    pub cases: usize,
    /// Cases flown again at half the step to show the figures converged
    /// (the first ones; 0: all).
    #[arg(long, default_value_t = 0, value_parser = count(0usize, 1_000_000))]
    pub convergence_cases: usize,
}
