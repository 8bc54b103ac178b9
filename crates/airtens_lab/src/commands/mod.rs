//! One module per command of the lab, each with the options it takes
//! (the shared groups of [`options`] flattened where they apply) and its
//! `run`; and what several commands share: which flights failed, what was
//! written, the steps taken.

pub mod bench;
pub mod converge;
pub mod envelope;
pub mod foils;
pub mod impact;
pub mod line;
pub mod merge;
pub mod options;
pub mod power;
pub mod reproduce;
pub mod smallest;
pub mod stability;
pub mod sweep;
pub mod track;
pub mod trim;
pub mod turn;
pub mod wind;

use airtens_lab::experiments::{Lab, WindCase, failure, fly_turn};

/// Seconds at the start left out of the summary's measures (launch transient).
pub const SETTLE: f64 = 20.0;

/// The winds of the size study, unless --winds says.
pub const SIZE_WINDS: [WindCase; 2] = [WindCase::Noise, WindCase::Gusts];

/// The winds of the turn, unless --winds says.
pub const TURN_WINDS: [WindCase; 3] = [WindCase::Steady, WindCase::Noise, WindCase::Gusts];

/// Says on stderr which flights failed (froze or went non-finite) and
/// errs, after their outputs were written with the failure marked.
pub fn check_flights(failures: Vec<String>, total: usize) -> Result<(), String> {
    if failures.is_empty() {
        return Ok(());
    }
    for f in &failures {
        eprintln!("error: {f}");
    }
    Err(format!(
        "{} of {total} flights failed; their CSV rows are marked `failed` and the figures stop \
         where they froze",
        failures.len()
    ))
}

/// The turn of `t` in `winds`.
pub fn turn_of(
    lab: &Lab,
    t: &turn::TurnArgs,
    winds: &[WindCase],
) -> airtens_lab::experiments::TurnRuns {
    fly_turn(lab, winds, (t.turn_start, t.turn_end), t.turn_duration)
}

/// The size study's failed flights, named.
pub fn size_failures(runs: &[airtens_lab::experiments::SizeRun]) -> Vec<String> {
    runs.iter()
        .filter_map(|r| {
            failure(
                &format!("{} m kite in {}", r.size, r.wind.name()),
                &r.record,
            )
        })
        .collect()
}

/// The turn's failed flights, named.
pub fn turn_failures(t: &airtens_lab::experiments::TurnRuns) -> Vec<String> {
    t.runs
        .iter()
        .filter_map(|(w, r)| failure(&format!("the turn in {}", w.name()), r))
        .collect()
}

/// Prints the steps the flights took.
pub fn steps_of(records: Vec<&airtens_harness::FlightRecord>) {
    println!(
        "steps: {}",
        airtens_harness::StepsTaken::of_all(records).describe()
    );
}

/// Prints the files written into the lab's output folder.
pub fn wrote(lab: &Lab, names: &[&str]) {
    for n in names {
        println!("wrote {}", lab.out.join(n).display());
    }
}
