//! Numeric options checked where they are parsed: a value that is not a
//! finite number in its range is refused by clap, which names the flag and
//! its range and exits with code 2 (`--wind NaN`, `--wind 1e308`,
//! `--nodes 2`) before anything runs.

use std::fmt::Display;
use std::str::FromStr;

/// A parser (for clap's `value_parser`) of a finite number in `[lo, hi]`,
/// in `unit` (said in the error).
pub fn within(
    lo: f64,
    hi: f64,
    unit: &'static str,
) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    move |s| number(s, lo, hi, false, unit)
}

/// A parser of a finite number in `(lo, hi]` (above `lo`), in `unit`.
pub fn above(
    lo: f64,
    hi: f64,
    unit: &'static str,
) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    move |s| number(s, lo, hi, true, unit)
}

/// A parser of a whole number in `[lo, hi]`.
pub fn count<T>(lo: T, hi: T) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static
where
    T: FromStr + PartialOrd + Display + Copy + Send + Sync + 'static,
{
    move |s| {
        let n: T = s
            .trim()
            .parse()
            .map_err(|_| format!("must be a whole number in [{lo}, {hi}]"))?;
        if n < lo || n > hi {
            return Err(format!(
                "must be a whole number in [{lo}, {hi}], got {}",
                s.trim()
            ));
        }
        Ok(n)
    }
}

/// `s` as a finite number in `[lo, hi]` (`(lo, hi]` when `open`).
fn number(s: &str, lo: f64, hi: f64, open: bool, unit: &str) -> Result<f64, String> {
    let range = format!(
        "{}{lo}, {hi}]{}{unit}",
        if open { "(" } else { "[" },
        if unit.is_empty() { "" } else { " " }
    );
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("must be a finite number in {range}"))?;
    let inside = v.is_finite() && if open { v > lo } else { v >= lo } && v <= hi;
    if inside {
        Ok(v)
    } else {
        Err(format!(
            "must be a finite number in {range}, got {}",
            s.trim()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_outside_their_range_or_not_finite_are_refused_with_the_range() {
        let speed = within(0.0, 60.0, "m/s");
        assert_eq!(speed("6.5"), Ok(6.5));
        assert_eq!(speed("0"), Ok(0.0));
        assert_eq!(speed("60"), Ok(60.0));
        for bad in ["NaN", "inf", "-inf", "1e308", "-0.1", "60.01", "six", ""] {
            let e = speed(bad).expect_err(bad);
            assert!(e.contains("in [0, 60] m/s"), "{bad}: {e}");
        }
        let step = above(0.0, 0.05, "s");
        assert_eq!(step("0.004"), Ok(0.004));
        assert!(step("0").unwrap_err().contains("in (0, 0.05] s, got 0"));
        assert!(step("0.06").is_err());
        let fraction = within(0.0, 1.0, "");
        assert!(fraction("2").unwrap_err().ends_with("in [0, 1], got 2"));
    }

    #[test]
    fn counts_outside_their_range_are_refused_with_the_range() {
        let nodes = count(3usize, 200);
        assert_eq!(nodes("20"), Ok(20));
        for bad in ["2", "201", "-1", "2.5", "x"] {
            let e = nodes(bad).expect_err(bad);
            assert!(e.contains("a whole number in [3, 200]"), "{bad}: {e}");
        }
        assert_eq!(count(1u64, 10)("10"), Ok(10));
    }
}
