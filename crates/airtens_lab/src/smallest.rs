//! The smallest kite that flies (lab command `smallest-stable`): the design
//! scaled by bisection over its size, each size flown with several wind
//! seeds; a size flies when every seed flies the whole run without
//! crashing. The answer is the bracket the bisection ends in, and the
//! chance that the size found still crashes in a seed not tried: with all
//! of `n` seeds flying, below `1 - 0.05^(1/n)` at 95% confidence.

use crate::experiments::{Lab, WindCase};
use std::fmt::Write as _;

/// One size tried: how many of its seeds crashed or failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tried {
    /// Size (spine length), m.
    pub size: f64,
    /// Seeds that crashed or went non-finite.
    pub crashed: u64,
    /// Seeds flown.
    pub seeds: u64,
}

impl Tried {
    /// Whether every seed flew.
    pub fn flies(&self) -> bool {
        self.crashed == 0
    }
}

/// What the search found.
#[derive(Clone, Debug, PartialEq)]
pub struct Smallest {
    /// Every size tried, in order.
    pub tried: Vec<Tried>,
    /// The largest size that did not fly and the smallest that did (`None`
    /// where the range's end already did or did not).
    pub bracket: (Option<f64>, Option<f64>),
}

fn try_size(lab: &Lab, wind: WindCase, size: f64, seeds: u64, duration: f64) -> Tried {
    let list: Vec<u64> = (0..seeds).map(|k| lab.seed + k).collect();
    let crashed = crate::parallel::map(lab.threads, &list, "seeds", |&seed| {
        let lab = Lab {
            seed,
            ..lab.clone()
        };
        let r = lab.flight(size, wind, duration).run();
        r.crashed_at.is_some() || !r.errors.is_empty()
    });
    Tried {
        size,
        crashed: crashed.iter().filter(|&&c| c).count() as u64,
        seeds,
    }
}

/// Bisects sizes in `[from, to]` until the bracket is narrower than
/// `tolerance` m.
pub fn smallest_stable(
    lab: &Lab,
    wind: WindCase,
    (from, to): (f64, f64),
    seeds: u64,
    duration: f64,
    tolerance: f64,
) -> Smallest {
    let mut tried = Vec::new();
    let flies = |size: f64, tried: &mut Vec<Tried>| {
        let t = try_size(lab, wind, size, seeds, duration);
        tried.push(t);
        t.flies()
    };
    let bracket = if !flies(to, &mut tried) {
        (Some(to), None)
    } else if flies(from, &mut tried) {
        (None, Some(from))
    } else {
        let (mut lo, mut hi) = (from, to);
        while hi - lo > tolerance {
            let mid = 0.5 * (lo + hi);
            // No size between them left (a tolerance below the rounding).
            if mid <= lo || mid >= hi {
                break;
            }
            if flies(mid, &mut tried) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        (Some(lo), Some(hi))
    };
    Smallest { tried, bracket }
}

/// The largest crash chance per seed consistent, at 95% confidence, with
/// `n` seeds all flying: `1 - 0.05^(1/n)`.
pub fn crash_chance_bound(n: u64) -> f64 {
    1.0 - 0.05f64.powf(1.0 / n.max(1) as f64)
}

/// Markdown: the sizes tried and the answer.
pub fn report(s: &Smallest, wind: WindCase, seeds: u64, duration: f64) -> String {
    let mut md = format!(
        "Smallest stable size in {}, {seeds} seeds of {duration} s each (a size flies when \
         none crashes):\n\n| size (m) | crashed |\n|---|---|\n",
        wind.name()
    );
    for t in &s.tried {
        let _ = writeln!(md, "| {:.3} | {} of {} |", t.size, t.crashed, t.seeds);
    }
    md.push('\n');
    let _ = match s.bracket {
        (Some(lo), Some(hi)) => writeln!(
            md,
            "Smallest stable size: {:.3} m +- {:.3} m (it flies at {hi:.3} m, not at {lo:.3} m). \
             With all {seeds} seeds flying at {hi:.3} m, its chance to crash in another seed is \
             below {:.0}% (95% confidence).",
            0.5 * (lo + hi),
            0.5 * (hi - lo),
            100.0 * crash_chance_bound(seeds)
        ),
        (None, Some(from)) => writeln!(
            md,
            "It flies at the smallest size of the range, {from:.3} m: the smallest stable size is \
             below it."
        ),
        (Some(to), None) => writeln!(
            md,
            "It does not fly at the largest size of the range, {to:.3} m."
        ),
        (None, None) => Ok(()),
    };
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_of_three() {
        // All of n trials succeeding bounds the failure chance by about 3 / n.
        assert!((crash_chance_bound(1) - 0.95).abs() < 1e-12);
        assert!((crash_chance_bound(30) - 3.0 / 30.0).abs() < 0.005);
    }
}
