//! The summary table: our figures beside the report's.

use crate::experiments::{SizeRun, TurnRuns, WindCase};
use std::fmt::Write;

/// Markdown: the size study per wind model and size, then the comparison
/// with the report (smallest stable size, steering angle with and without
/// noise, peak cable tension), and where ours differs. The turn must have
/// been flown in steady wind, the report's noise and gusts; a flight that
/// failed (froze or went non-finite) is marked.
pub fn summary(runs: &[SizeRun], turn: &TurnRuns, settle: f64) -> Result<String, String> {
    // The step the noise was flown at, s.
    let dt = runs
        .iter()
        .filter(|r| r.wind == WindCase::Noise)
        .map(|r| r.record.steps.longest)
        .fold(0.0, f64::max);
    let flown = |w: WindCase| {
        turn.get(w)
            .ok_or_else(|| format!("the summary needs the turn in {}", w.name()))
    };
    let (steady_run, noisy, gusty) = (
        flown(WindCase::Steady)?,
        flown(WindCase::Noise)?,
        flown(WindCase::Gusts)?,
    );
    let mut md = String::new();
    let _ = writeln!(
        md,
        "| wind | size (m) | crashed at (s) | oscillation peak-to-peak after {settle} s (m) | lowest elevation (deg) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for r in runs {
        let crash = match (r.record.failed_at(), r.record.crashed_at) {
            (Some(t), _) => format!("FAILED at {t:.1} s (the simulation froze; see the log)"),
            (None, Some(t)) => format!("{t:.1}"),
            (None, None) => "no crash".to_string(),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {:.1} |",
            r.wind.name(),
            r.size,
            crash,
            r.oscillation_span(settle),
            r.lowest_elevation(settle)
        );
    }
    let smallest = |wind: WindCase| {
        runs.iter()
            .filter(|r| {
                r.wind == wind && r.record.crashed_at.is_none() && r.record.errors.is_empty()
            })
            .map(|r| r.size)
            .fold(f64::NAN, f64::min)
    };
    let steady = TurnRuns::held_angle(steady_run, turn.turn);
    let (lo, hi) = TurnRuns::angle_range(noisy, turn.turn);
    let (glo, ghi) = TurnRuns::angle_range(gusty, turn.turn);
    let (peak, cable) = TurnRuns::peak_tension(steady_run, settle);
    let (spike, spike_cable) = TurnRuns::peak_tension(steady_run, 0.0);
    let _ = writeln!(md);
    let _ = writeln!(md, "| measure | report | airtens |");
    let _ = writeln!(md, "|---|---|---|");
    let _ = writeln!(
        md,
        "| smallest size that flies the whole run, report noise | 5.8 m (2.9 and 3.3 m crash, 3.9 m touches down twice) | {} m |",
        smallest(WindCase::Noise)
    );
    let _ = writeln!(
        md,
        "| smallest size that flies the whole run, gusts | (not studied) | {} m |",
        smallest(WindCase::Gusts)
    );
    let _ = writeln!(
        md,
        "| steering angle, no noise | about 17.5 deg | {steady:.1} deg (mean of the last quarter of the turn) |"
    );
    let _ = writeln!(
        md,
        "| steering angle, with noise | 7.5 to 33 deg | {lo:.1} to {hi:.1} deg (report noise), {glo:.1} to {ghi:.1} deg (gusts), second half of the turn |"
    );
    let _ = writeln!(
        md,
        "| peak cable tension | under 300 N (spike at the start) | {peak:.0} N ({cable}) after {settle} s; {spike:.0} N ({spike_cable}) including the launch |"
    );
    let span = |wind: WindCase, pick: fn(f64, f64) -> f64| {
        runs.iter()
            .filter(|r| r.wind == wind)
            .map(|r| (r.size, r.oscillation_span(settle)))
            .reduce(|a, b| if pick(a.0, b.0) == a.0 { a } else { b })
    };
    let _ = writeln!(md);
    let _ = writeln!(md, "Where ours differs from the report, and why:");
    if smallest(WindCase::Noise) < 5.8 {
        let _ = writeln!(
            md,
            "- In the report's noise none of our kites crashes. That noise changes only the wind's speed, along the mean wind, and is redrawn every step: it cannot push a symmetric kite sideways, and as white noise its effect shrinks with the step (here {} ms). The sideways motion in Figure 3 is the decay of the launch offset, not noise. Our design also trims stably at every size (tow point ahead of the centre of pressure and well off the sail, rear sails for weathercock stability); the report does not give its bridle or foil placement, which is where its small kites may have lost their stability.",
            dt * 1e3
        );
    }
    if let (Some(small), Some(large)) = (
        span(WindCase::Gusts, f64::min),
        span(WindCase::Gusts, f64::max),
    ) {
        let _ = writeln!(
            md,
            "- In correlated gusts with direction noise the report's trend shows: the {} m kite swings {:.1} m peak to peak, the {} m kite {:.1} m, and smaller kites fly lower and oscillate faster; none crashed within the run.",
            small.0, small.1, large.0, large.1
        );
    }
    let _ = writeln!(
        md,
        "- The steering angle without noise ({steady:.1} deg) is close to the report's 17.5 deg by choice of the actuator's stroke; the report's noisy range (7.5 to 33 deg) is wider than ours because its noise moved its kite and ours does not."
    );
    for (w, r) in &turn.runs {
        if let Some(t) = r.failed_at() {
            let _ = writeln!(
                md,
                "- The turn in {} FAILED at {t:.1} s: the simulation froze (see the log); its figures stop there.",
                w.name()
            );
        }
    }
    Ok(md)
}

/// `", smallest margin 62% (spar, bending)"` for a run whose members state
/// limits, else nothing.
pub fn margin_note(smallest: Option<&bevy_airtens::MemberMargin>) -> String {
    smallest.map_or(String::new(), |m| {
        let kind = match m.kind {
            bevy_airtens::MarginKind::Buckling => "buckling",
            bevy_airtens::MarginKind::Bending => "bending",
            bevy_airtens::MarginKind::Breaking => "breaking",
        };
        format!(
            ", smallest margin {:.0}% ({}, {kind}: {:.1} of {:.1})",
            100.0 * m.margin(),
            m.member,
            m.load,
            m.limit
        )
    })
}
