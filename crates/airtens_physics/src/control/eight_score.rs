//! How well a flown track follows a [`FigureEight`], measured so that a
//! kite which sweeps sideways along one edge of the path does not pass for
//! one flying it:
//!
//! - **phase error**: the distance from the kite to the point of the path at
//!   the kite's own phase. The path's azimuth runs monotonically from one
//!   end to the other on each half of a loop (left to right through the
//!   centre going down, then right to left), so the kite's azimuth and the
//!   way it is going name the one point it should be at now. A kite that
//!   sweeps along the top is on the path's top only half of the time.
//! - **nearest-point error**: the distance to the nearest point of the whole
//!   path (which such a sweep keeps small), kept for comparison.
//! - **lobe cover**: on each visit to a side of the eight (beyond an eighth
//!   of the width from the centre), the share of the path's height band its
//!   elevations overlap; the median over visits, per side.
//! - **end turns**: at each visit's outermost azimuth, whether the kite was
//!   climbing (the path turns up at both ends) or diving.
//! - **crosswind speed ratio**: the airspeed over the mean wind speed, median
//!   over the samples in the middle half of the width.
//! - **loops**: one loop is reaching beyond [`END_REACHED`] of the half width
//!   on one side, then on the other and back.

use super::guidance::{FigureEight, WindowPoint};
use std::f64::consts::{PI, TAU};

/// How far out an end counts as reached for a loop, as a share of the half
/// width.
pub const END_REACHED: f64 = 0.75;

/// One sample of a flown track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackPoint {
    /// Time, s.
    pub time: f64,
    /// Where the kite is on the window.
    pub at: WindowPoint,
    /// Its airspeed, m/s.
    pub airspeed: f64,
    /// The mean wind's speed, m/s.
    pub wind_speed: f64,
}

/// Turns at one end of the eight.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EndTurns {
    /// Turns made climbing (the path's way).
    pub up: u32,
    /// Turns made diving.
    pub down: u32,
}

/// A track's measures on a path (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EightScore {
    /// Loops completed.
    pub loops: u32,
    /// RMS distance to the path's point at the kite's phase, degrees.
    pub phase_error: f64,
    /// RMS distance to the nearest point of the path, degrees.
    pub nearest_error: f64,
    /// Median share of the path's height covered per visit: left, right.
    pub lobe_cover: (f64, f64),
    /// Turns at the left end and at the right end.
    pub end_turns: (EndTurns, EndTurns),
    /// Median airspeed over wind speed in the middle half of the width.
    pub speed_ratio: f64,
    /// Smallest and largest azimuth, degrees.
    pub azimuths: (f64, f64),
    /// Smallest and largest elevation, degrees.
    pub elevations: (f64, f64),
}

impl FigureEight {
    /// The parameter of the point at azimuth `azimuth` on the half of the
    /// loop that goes right (`going_right`) or left; azimuths beyond an end
    /// take the end.
    pub fn phase_at(&self, azimuth: f64, going_right: bool) -> f64 {
        let q = (-2.0 * (azimuth - self.centre.azimuth) / self.width).clamp(-1.0, 1.0);
        if going_right {
            PI - q.asin()
        } else {
            TAU + q.asin()
        }
    }
}

/// Loops completed by a kite whose azimuths are `azimuths`: each time it
/// reaches an end past [`END_REACHED`] of the half width after having
/// reached the other, half a loop.
pub fn loops_completed(azimuths: impl IntoIterator<Item = f64>, path: &FigureEight) -> u32 {
    let half = END_REACHED * path.width / 2.0;
    let mut last_end: Option<bool> = None;
    let mut halves = 0;
    for a in azimuths {
        let end = if a < path.centre.azimuth - half {
            Some(false)
        } else if a > path.centre.azimuth + half {
            Some(true)
        } else {
            None
        };
        if let Some(end) = end {
            if last_end.is_some_and(|l| l != end) {
                halves += 1;
            }
            last_end = Some(end);
        }
    }
    halves / 2
}

/// Scores `track` on `path`: loops over the whole track, everything else
/// over the samples from `from` seconds on (NaN where there are none).
pub fn score(track: &[TrackPoint], path: &FigureEight, from: f64) -> EightScore {
    let loops = loops_completed(track.iter().map(|p| p.at.azimuth), path);
    let first = track.partition_point(|p| p.time < from);
    let late = &track[first..];
    let rms = |d: &mut dyn Iterator<Item = f64>| {
        let (sum, n) = d.fold((0.0, 0usize), |(s, n), d| (s + d * d, n + 1));
        if n == 0 {
            f64::NAN
        } else {
            (sum / n as f64).sqrt()
        }
    };
    let phase_error = rms(&mut (0..late.len()).map(|i| {
        let k = first + i;
        let (before, after) = (
            &track[k.saturating_sub(1)],
            &track[(k + 1).min(track.len() - 1)],
        );
        let going_right = after.at.azimuth >= before.at.azimuth;
        let p = &track[k].at;
        path.point(path.phase_at(p.azimuth, going_right))
            .distance(p)
    }));
    let nearest_error = rms(&mut late.iter().map(|p| path.distance(&p.at)));
    let (left, right) = visits(late, path);
    let cover =
        |visits: &[&[TrackPoint]]| median(visits.iter().map(|v| height_cover(v, path)).collect());
    let middle: Vec<f64> = late
        .iter()
        .filter(|p| (p.at.azimuth - path.centre.azimuth).abs() < path.width / 4.0)
        .map(|p| p.airspeed / p.wind_speed)
        .collect();
    EightScore {
        loops,
        phase_error,
        nearest_error,
        lobe_cover: (cover(&left), cover(&right)),
        end_turns: (end_turns(&left, false), end_turns(&right, true)),
        speed_ratio: median(middle),
        azimuths: range(late.iter().map(|p| p.at.azimuth)),
        elevations: range(late.iter().map(|p| p.at.elevation)),
    }
}

/// The track's visits to the left and to the right of the eight: runs of
/// samples beyond an eighth of the width from the centre.
fn visits<'a>(
    track: &'a [TrackPoint],
    path: &FigureEight,
) -> (Vec<&'a [TrackPoint]>, Vec<&'a [TrackPoint]>) {
    let side = |p: &TrackPoint| {
        let d = p.at.azimuth - path.centre.azimuth;
        if d < -path.width / 8.0 {
            Some(false)
        } else if d > path.width / 8.0 {
            Some(true)
        } else {
            None
        }
    };
    let (mut left, mut right) = (Vec::new(), Vec::new());
    let mut start = 0;
    while start < track.len() {
        let s = side(&track[start]);
        let end = start + track[start..].iter().take_while(|p| side(p) == s).count();
        match s {
            Some(false) => left.push(&track[start..end]),
            Some(true) => right.push(&track[start..end]),
            None => {}
        }
        start = end;
    }
    (left, right)
}

/// The share of the path's height band that `visit`'s elevations overlap.
fn height_cover(visit: &[TrackPoint], path: &FigureEight) -> f64 {
    let (lo, hi) = range(visit.iter().map(|p| p.at.elevation));
    let (bottom, top) = (
        path.centre.elevation - path.height / 2.0,
        path.centre.elevation + path.height / 2.0,
    );
    ((hi.min(top) - lo.max(bottom)) / path.height).max(0.0)
}

/// Up and down turns of `visits` at their outermost azimuths (the largest
/// for the right end): the elevation's change across the turn's
/// neighbouring samples.
fn end_turns(visits: &[&[TrackPoint]], right: bool) -> EndTurns {
    let mut turns = EndTurns::default();
    for v in visits {
        let outermost = (0..v.len()).max_by(|&a, &b| {
            let (a, b) = (v[a].at.azimuth, v[b].at.azimuth);
            if right {
                a.total_cmp(&b)
            } else {
                b.total_cmp(&a)
            }
        });
        let Some(k) = outermost else { continue };
        // A visit cut off by the track's ends has no turn to judge.
        if k == 0 || k + 1 == v.len() {
            continue;
        }
        if v[k + 1].at.elevation >= v[k - 1].at.elevation {
            turns.up += 1;
        } else {
            turns.down += 1;
        }
    }
    turns
}

fn median(mut values: Vec<f64>) -> f64 {
    values.retain(|v| !v.is_nan());
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    }
}

/// The smallest and largest of `values`, NaN for none.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |r, v| {
        (r.0.min(v), r.1.max(v))
    });
    if lo > hi {
        (f64::NAN, f64::NAN)
    } else {
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path() -> FigureEight {
        FigureEight {
            centre: WindowPoint {
                azimuth: 0.0,
                elevation: 30.0,
            },
            width: 40.0,
            height: 10.0,
        }
    }

    /// `loops` loops at `period` s, sampled at 10 Hz, with the airspeed 3
    /// times the wind's.
    fn flown(loops: f64, period: f64, at: impl Fn(f64) -> WindowPoint) -> Vec<TrackPoint> {
        let n = (loops * period * 10.0) as usize;
        (0..n)
            .map(|i| {
                let t = i as f64 / 10.0;
                TrackPoint {
                    time: t,
                    at: at(TAU * t / period),
                    airspeed: 18.0,
                    wind_speed: 6.0,
                }
            })
            .collect()
    }

    #[test]
    fn the_phase_of_a_point_names_it() {
        let p = path();
        for i in 0..64 {
            let s = TAU * (i as f64 + 0.5) / 64.0;
            let going_right = (PI / 2.0..3.0 * PI / 2.0).contains(&s);
            let back = p.phase_at(p.point(s).azimuth, going_right);
            assert!(p.point(back).distance(&p.point(s)) < 1e-9, "{s} {back}");
        }
    }

    /// A kite on the path scores perfectly: no error, the whole height
    /// covered on both sides, every turn up, the airspeed ratio it flew.
    #[test]
    fn the_path_itself_scores_perfectly() {
        let p = path();
        let track = flown(5.0, 10.0, |s| p.point(s));
        let m = score(&track, &p, 10.0);
        assert_eq!(m.loops, 4, "{m:?}");
        assert!(m.phase_error < 0.3 && m.nearest_error < 0.05, "{m:?}");
        assert!(m.lobe_cover.0 > 0.95 && m.lobe_cover.1 > 0.95, "{m:?}");
        assert_eq!(m.end_turns.0.down + m.end_turns.1.down, 0, "{m:?}");
        assert!(m.end_turns.0.up >= 3 && m.end_turns.1.up >= 3, "{m:?}");
        assert!((m.speed_ratio - 3.0).abs() < 1e-12);
    }

    /// A kite that sweeps sideways along the top of the path, from end to
    /// end: few degrees from the nearest point, but on the wrong half of
    /// each lobe half of the time, and covering a fifth of the height.
    #[test]
    fn a_sweep_along_the_top_is_found_out() {
        let p = path();
        let top = |s: f64| WindowPoint {
            azimuth: -20.0 * s.sin(),
            elevation: 33.0 + 2.0 * (2.0 * s).cos().abs(),
        };
        let track = flown(5.0, 10.0, top);
        let m = score(&track, &p, 10.0);
        assert_eq!(m.loops, 4, "loops are counted by the ends reached: {m:?}");
        assert!(m.nearest_error < 3.0, "{m:?}");
        assert!(m.phase_error > 2.0 * m.nearest_error, "{m:?}");
        assert!(m.lobe_cover.0 < 0.3 && m.lobe_cover.1 < 0.3, "{m:?}");
    }

    /// The path flown backwards (up through the centre, down at the ends)
    /// turns down at both ends, and is far from where the kite should be.
    #[test]
    fn the_eight_flown_backwards_turns_down() {
        let p = path();
        let track = flown(5.0, 10.0, |s| p.point(-s));
        let m = score(&track, &p, 10.0);
        assert_eq!(m.end_turns.0.up + m.end_turns.1.up, 0, "{m:?}");
        assert!(m.end_turns.0.down >= 3 && m.end_turns.1.down >= 3, "{m:?}");
        assert!(m.nearest_error < 0.05 && m.phase_error > 3.0, "{m:?}");
    }

    #[test]
    fn nothing_after_from_is_no_measure() {
        let p = path();
        let track = flown(1.0, 10.0, |s| p.point(s));
        let m = score(&track, &p, 100.0);
        assert!(m.phase_error.is_nan() && m.nearest_error.is_nan(), "{m:?}");
        assert!(m.lobe_cover.0.is_nan() && m.speed_ratio.is_nan(), "{m:?}");
        assert!(m.elevations.0.is_nan());
    }

    #[test]
    fn loops_count_when_both_ends_are_reached_in_turn() {
        // A sweep of +-20 deg with a 10 s period, 55 s long: the kite
        // passes an end every 5 s, 11 ends, so 10 changes of side and 5 loops.
        let sweep =
            |amplitude: f64| (0..5500).map(move |i| amplitude * (TAU * i as f64 / 1000.0).sin());
        assert_eq!(loops_completed(sweep(20.0), &path()), 5);
        // Short of three quarters of the half width (15 deg) is no loop.
        assert_eq!(loops_completed(sweep(14.0), &path()), 0);
    }
}
