//! Design sweeps (lab commands `sweep` and `merge`): every combination of
//! parameter ranges (`--param rods.spar.bending=40:160:7`) and wind seeds
//! is flown, one CSV row per run with its measures. A sweep can be split
//! into N disjoint shards (run `k` belongs to shard `k mod N`) that a
//! cluster runs at once; `merge` joins the shard files into exactly the
//! unsharded run's `sweep.csv` and `sweep.png`, byte for byte.

use crate::experiments::{Lab, WindCase};
use crate::plot::heat_map;
use airtens_harness::turn;
use airtens_physics::Vector3;
use airtens_physics::design::{KiteDesign, KitePose};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Seconds before the held steering input starts.
pub const STEER_AT: f64 = 10.0;
/// Seconds after launch before the lowest elevation counts.
pub const SETTLE: f64 = 10.0;
/// The last seconds over which the held steering angle is averaged.
pub const HOLD_SECONDS: f64 = 10.0;

/// A problem with the command line (exit code 2), as opposed to a run
/// that failed.
pub const USAGE: &str = "usage: ";

fn usage(message: String) -> String {
    format!("{USAGE}{message}")
}

/// One swept parameter: its path and values.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Where it goes (`rods.spar.bending`, `steering.stroke`, `wind.speed`, ...).
    pub path: String,
    /// Its values, in order.
    pub values: Vec<f64>,
}

impl Param {
    /// Reads `PATH=LO:HI:N` (N values from LO to HI; `PATH=V` for one),
    /// checking that the path names a field of `design`.
    pub fn parse(text: &str, design: &KiteDesign) -> Result<Param, String> {
        let bad = |why: &str| usage(format!("--param {text}: {why}"));
        let (path, range) = text
            .split_once('=')
            .ok_or_else(|| bad("expected PATH=LO:HI:N"))?;
        let numbers: Vec<&str> = range.split(':').collect();
        let num = |s: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("'{s}' is not a finite number")))
        };
        let values = match numbers.as_slice() {
            [v] => vec![num(v)?],
            [lo, hi, n] => {
                let n: i64 = n
                    .parse()
                    .map_err(|_| bad(&format!("the count '{n}' is not an integer")))?;
                if n <= 0 {
                    return Err(bad(&format!("the count must be positive, got {n}")));
                }
                if n as usize > MAX_RUNS {
                    return Err(bad(&format!("the count {n} is more than {MAX_RUNS}")));
                }
                let (lo, hi) = (num(lo)?, num(hi)?);
                let n = n as usize;
                (0..n)
                    .map(|i| {
                        if n == 1 {
                            lo
                        } else {
                            lo + (hi - lo) * i as f64 / (n - 1) as f64
                        }
                    })
                    .collect()
            }
            _ => return Err(bad("expected PATH=LO:HI:N")),
        };
        // Check the path names a field now, not after hours of runs.
        let mut probe = design.clone();
        let mut wind = 0.0;
        set(&mut probe, &mut wind, path, values[0]).map_err(|e| usage(format!("--param {e}")))?;
        Ok(Param {
            path: path.to_owned(),
            values,
        })
    }
}

/// The fields a path can name.
pub const PATHS: &str = "size, wind.speed, steering.stroke, steering.max_speed, tether.length, \
     tether.stiffness, launch.elevation_deg, rods.NAME.{mass,length,stiffness,damping,bending,\
     end_damping,sagitta}, cables.NAME.{stiffness,damping}";

/// Sets the field `path` names to `value` (`wind.speed` into `wind`).
pub fn set(design: &mut KiteDesign, wind: &mut f64, path: &str, value: f64) -> Result<(), String> {
    let parts: Vec<&str> = path.split('.').collect();
    let none = || format!("{path}: names no field (fields: {PATHS})");
    match parts.as_slice() {
        ["size"] => *design = design.scaled_to(value),
        ["wind", "speed"] => *wind = value,
        ["steering", "stroke"] => design.steering.stroke = value,
        ["steering", "max_speed"] => design.steering.max_speed = value,
        ["tether", "length"] => design.tether.length = value,
        ["tether", "stiffness"] => design.tether.stiffness = value,
        ["launch", "elevation_deg"] => design.launch.elevation_deg = value,
        ["rods", name, field] => {
            let rod = design
                .rods
                .iter_mut()
                .find(|r| r.name == *name)
                .ok_or_else(|| format!("{path}: no rod named '{name}'"))?;
            let slot = match *field {
                "mass" => &mut rod.mass,
                "length" => &mut rod.length,
                "stiffness" => &mut rod.stiffness,
                "damping" => &mut rod.damping,
                "bending" => &mut rod.bending,
                "end_damping" => &mut rod.end_damping,
                "sagitta" => &mut rod.sagitta,
                _ => return Err(none()),
            };
            *slot = value;
            match *field {
                // Its numbers are no longer its tube's.
                "mass" | "stiffness" | "bending" => rod.tube = None,
                // The same tube, longer or shorter.
                "length" if rod.tube.is_some() => {
                    design
                        .derive_tube_rods()
                        .map_err(|e| format!("{path}: {e}"))?;
                }
                _ => {}
            }
        }
        ["cables", name, field] => {
            let cable = design
                .cables
                .iter_mut()
                .find(|c| c.name == *name)
                .ok_or_else(|| format!("{path}: no cable named '{name}'"))?;
            match *field {
                "stiffness" => cable.stiffness = value,
                "damping" => cable.damping = value,
                _ => return Err(none()),
            }
        }
        _ => return Err(none()),
    }
    Ok(())
}

/// What a sweep flies.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The swept parameters (the first varies slowest).
    pub params: Vec<Param>,
    /// Wind seeds per combination (the lab's seed, the next, ...).
    pub seeds: u64,
    /// Seconds flown.
    pub duration: f64,
    /// Steering input held from `STEER_AT`.
    pub input: f64,
    /// The wind.
    pub wind: WindCase,
}

impl Sweep {
    /// Every run: its parameter values and seed, in run order.
    pub fn runs(&self, lab: &Lab) -> Vec<(Vec<f64>, u64)> {
        let mut combos: Vec<Vec<f64>> = vec![vec![]];
        for p in &self.params {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    p.values.iter().map(move |&v| {
                        let mut c = c.clone();
                        c.push(v);
                        c
                    })
                })
                .collect();
        }
        combos
            .into_iter()
            .flat_map(|c| (0..self.seeds).map(move |s| (c.clone(), lab.seed + s)))
            .collect()
    }

    /// The CSV header.
    pub fn header(&self) -> String {
        let mut h = String::from("run");
        for p in &self.params {
            let _ = write!(h, ",{}", p.path);
        }
        h.push_str(
            ",seed,crashed,crash_time_s,failed,held_angle_deg,lowest_elevation_deg,\
             smallest_margin,margin_member",
        );
        h
    }

    /// A text that is the same exactly for the same sweep (it names the
    /// shard files' sweep): a hash of the whole design, every setting of the
    /// lab that changes a flight, and the sweep's own.
    pub fn identity(&self, lab: &Lab) -> String {
        let settings = Lab {
            out: PathBuf::new(),
            threads: 0,
            ..lab.clone()
        };
        let mut id = format!(
            "{settings:?} wind {} seeds {} duration {} input {}",
            self.wind.column(),
            self.seeds,
            self.duration,
            self.input
        );
        for p in &self.params {
            let _ = write!(id, " {}={:?}", p.path, p.values);
        }
        format!("{:016x}", fnv(id.as_bytes()))
    }

    /// Checks that every run's design builds before any is flown; a bad one
    /// is a usage error naming the run and its values.
    pub fn check(&self, lab: &Lab) -> Result<(), String> {
        let runs = self.runs(lab);
        if runs.len() > MAX_RUNS {
            return Err(usage(format!(
                "the sweep has {} runs, more than {MAX_RUNS}",
                runs.len()
            )));
        }
        for (k, (values, _)) in runs.iter().enumerate().step_by(self.seeds.max(1) as usize) {
            let (design, _) = self.design_for(lab, values)?;
            let pose = KitePose::launch(&design, Vector3::zeros(), Vector3::x());
            design.build(&pose, Vector3::zeros()).map_err(|e| {
                let named: Vec<String> = self
                    .params
                    .iter()
                    .zip(values)
                    .map(|(p, v)| format!("{}={v}", p.path))
                    .collect();
                usage(format!("run {k} ({}): {e}", named.join(", ")))
            })?;
        }
        Ok(())
    }

    /// The design and wind speed of a run with these values.
    fn design_for(&self, lab: &Lab, values: &[f64]) -> Result<(KiteDesign, f64), String> {
        let mut design = lab.design.clone();
        let mut wind = lab.wind_speed;
        for (p, &v) in self.params.iter().zip(values) {
            set(&mut design, &mut wind, &p.path, v).map_err(usage)?;
        }
        if !(wind.is_finite() && wind >= 0.0) {
            return Err(usage(format!(
                "wind.speed must be finite and not negative, got {wind}"
            )));
        }
        Ok((design, wind))
    }
}

/// The most runs a sweep may have.
pub const MAX_RUNS: usize = 10_000_000;

fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    })
}

/// Flies run `k` and gives its CSV row.
fn fly(lab: &Lab, sweep: &Sweep, k: usize, values: &[f64], seed: u64) -> Result<String, String> {
    let (design, wind) = sweep.design_for(lab, values)?;
    let lab = Lab {
        design,
        wind_speed: wind,
        seed,
        ..lab.clone()
    };
    let mut flight = lab.flight(lab.design.size, sweep.wind, sweep.duration);
    flight.steering = turn(STEER_AT, f64::INFINITY, sweep.input);
    flight.record_every = 5;
    let r = flight.run();
    let end = r.crashed_at.unwrap_or(f64::INFINITY);
    let held: Vec<f64> = r
        .samples
        .iter()
        .filter(|s| s.time >= sweep.duration - HOLD_SECONDS && s.time <= end)
        .map(|s| s.steering_angle)
        .collect();
    let held = if held.is_empty() {
        String::new()
    } else {
        format!("{}", held.iter().sum::<f64>() / held.len() as f64)
    };
    let lowest = r
        .samples
        .iter()
        .filter(|s| s.time >= SETTLE && s.time <= end)
        .map(|s| s.elevation)
        .fold(f64::INFINITY, f64::min);
    let mut row = format!("{k}");
    for v in values {
        let _ = write!(row, ",{v}");
    }
    let _ = write!(
        row,
        ",{seed},{},{},{},{held},{},{},{}",
        u8::from(r.crashed_at.is_some()),
        r.crashed_at.map_or(String::new(), |t| format!("{t}")),
        u8::from(!r.errors.is_empty()),
        if lowest.is_finite() {
            format!("{lowest}")
        } else {
            String::new()
        },
        r.smallest_margin
            .as_ref()
            .map_or(String::new(), |m| format!("{}", m.margin())),
        r.smallest_margin
            .as_ref()
            .map_or(String::new(), |m| m.member.clone()),
    );
    Ok(row)
}

/// Which slice of the runs this process flies: `--shard I/N`, else a Slurm
/// job array's `SLURM_ARRAY_TASK_ID` / `SLURM_ARRAY_TASK_COUNT`, else a
/// Kubernetes indexed Job's `JOB_COMPLETION_INDEX` with `--shards N`.
pub fn shard_from(
    arg: Option<&str>,
    shards: Option<usize>,
) -> Result<Option<(usize, usize)>, String> {
    let var = |name: &str| std::env::var(name).ok();
    let number = |what: &str, s: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|_| usage(format!("{what}: '{s}' is not a whole number")))
    };
    let (index, count, from) = if let Some(text) = arg {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| usage(format!("--shard {text}: expected I/N")))?;
        (number("--shard", i)?, number("--shard", n)?, "--shard")
    } else if let (Some(i), Some(n)) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
        // Task ids run from the array's first id in its steps
        // (`--array=1-64`, `--array=0-126:2`).
        let first =
            var("SLURM_ARRAY_TASK_MIN").map_or(Ok(0), |m| number("SLURM_ARRAY_TASK_MIN", &m))?;
        let step =
            var("SLURM_ARRAY_TASK_STEP").map_or(Ok(1), |s| number("SLURM_ARRAY_TASK_STEP", &s))?;
        let id = number("SLURM_ARRAY_TASK_ID", &i)?;
        if id < first || step == 0 || (id - first) % step != 0 {
            return Err(usage(format!(
                "SLURM_ARRAY_TASK_ID {id} is not in an array from {first} in steps of {step}"
            )));
        }
        (
            (id - first) / step,
            number("SLURM_ARRAY_TASK_COUNT", &n)?,
            "SLURM_ARRAY_TASK_ID",
        )
    } else if let Some(i) = var("JOB_COMPLETION_INDEX") {
        let n = shards.ok_or_else(|| {
            usage("JOB_COMPLETION_INDEX is set: give the number of shards with --shards N".into())
        })?;
        (
            number("JOB_COMPLETION_INDEX", &i)?,
            n,
            "JOB_COMPLETION_INDEX",
        )
    } else {
        return Ok(None);
    };
    if count == 0 || index >= count {
        return Err(usage(format!(
            "{from}: shard {index} of {count} is out of range (0 to count - 1)"
        )));
    }
    Ok(Some((index, count)))
}

fn shard_file(out: &Path, index: usize, count: usize) -> PathBuf {
    out.join(format!("sweep.shard-{index}-of-{count}.csv"))
}

/// Flies the sweep (or its shard), writes `sweep.csv` and `sweep.png` (or
/// the shard file), and gives what it wrote.
pub fn run_sweep(
    lab: &Lab,
    sweep: &Sweep,
    shard: Option<(usize, usize)>,
) -> Result<Vec<PathBuf>, String> {
    sweep.check(lab)?;
    let all = sweep.runs(lab);
    let mine: Vec<usize> = (0..all.len())
        .filter(|k| shard.is_none_or(|(i, n)| k % n == i))
        .collect();
    let rows = crate::parallel::map(lab.threads, &mine, "sweep", |&k| {
        fly(lab, sweep, k, &all[k].0, all[k].1)
    });
    let rows: Vec<String> = rows.into_iter().collect::<Result<_, _>>()?;
    match shard {
        Some((i, n)) => {
            let mut text = format!(
                "# airtens sweep {} shard {i} of {n}, {} runs in all\n{}\n",
                sweep.identity(lab),
                all.len(),
                sweep.header()
            );
            for r in &rows {
                text.push_str(r);
                text.push('\n');
            }
            let path = shard_file(&lab.out, i, n);
            write_whole(&path, &text)?;
            Ok(vec![path])
        }
        None => write_outputs(&lab.out, &sweep.header(), &rows),
    }
}

/// Writes `text` to `path` through a temporary file, so a file that is
/// there is complete.
fn write_whole(path: &Path, text: &str) -> Result<(), String> {
    let partial = path.with_extension("partial");
    std::fs::write(&partial, text).map_err(|e| format!("{}: {e}", partial.display()))?;
    std::fs::rename(&partial, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// `sweep.csv` (rows in run order) and, for two or more parameters, the
/// heat map of the first two.
fn write_outputs(out: &Path, header: &str, rows: &[String]) -> Result<Vec<PathBuf>, String> {
    let mut text = format!("{header}\n");
    for r in rows {
        text.push_str(r);
        text.push('\n');
    }
    let csv = out.join("sweep.csv");
    write_whole(&csv, &text)?;
    let mut wrote = vec![csv];
    let columns: Vec<&str> = header.split(',').collect();
    let seed_column = columns.iter().position(|c| *c == "seed").unwrap_or(0);
    if seed_column >= 3 {
        let (a, b) = (columns[1], columns[2]);
        let held = columns
            .iter()
            .position(|c| *c == "held_angle_deg")
            .unwrap_or(0);
        let crashed = columns.iter().position(|c| *c == "crashed").unwrap_or(0);
        let cells: Vec<crate::plot::HeatCell> = rows
            .iter()
            .map(|r| {
                let f: Vec<&str> = r.split(',').collect();
                let num = |i: usize| f.get(i).and_then(|s| s.parse::<f64>().ok());
                (
                    num(1).unwrap_or(0.0),
                    num(2).unwrap_or(0.0),
                    num(held),
                    f.get(crashed) == Some(&"1"),
                )
            })
            .collect();
        let png = out.join("sweep.png");
        let partial = out.join("sweep.partial.png");
        heat_map(&partial, a, b, "held steering angle (deg)", &cells)?;
        std::fs::rename(&partial, &png).map_err(|e| format!("{}: {e}", png.display()))?;
        wrote.push(png);
    }
    Ok(wrote)
}

/// The shard files among `paths`: a file as it is, a folder as the
/// `sweep.shard-I-of-N.csv` files in it (sorted by name); a folder with none
/// is an error naming it.
pub fn shard_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for path in paths {
        if !path.is_dir() {
            files.push(path.clone());
            continue;
        }
        let entries =
            std::fs::read_dir(path).map_err(|e| usage(format!("{}: {e}", path.display())))?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("sweep.shard-") && n.ends_with(".csv"))
            })
            .collect();
        if found.is_empty() {
            return Err(usage(format!(
                "{}: a folder with no sweep.shard-I-of-N.csv in it",
                path.display()
            )));
        }
        found.sort();
        files.extend(found);
    }
    Ok(files)
}

/// Joins shard files (or the shard files in folders, see [`shard_files`])
/// into `sweep.csv` and `sweep.png` in `out`: every shard of one sweep, each
/// once; anything else is an error naming the file and nothing is written.
pub fn merge(out: &Path, paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let files = &shard_files(paths)?;
    if files.is_empty() {
        return Err(usage("merge needs the shard files".into()));
    }
    let mut sweep: Option<(String, usize, usize, String)> = None;
    let mut seen: Vec<Option<PathBuf>> = Vec::new();
    let mut rows: Vec<(usize, String)> = Vec::new();
    for file in files {
        let text =
            std::fs::read_to_string(file).map_err(|e| usage(format!("{}: {e}", file.display())))?;
        let mut lines = text.lines();
        let bad = |why: &str| usage(format!("{}: {why}", file.display()));
        let first = lines.next().ok_or_else(|| bad("empty"))?;
        let words: Vec<&str> = first.split_whitespace().collect();
        let (id, index, count, total) = match words.as_slice() {
            [
                "#",
                "airtens",
                "sweep",
                id,
                "shard",
                i,
                "of",
                n,
                total,
                "runs",
                "in",
                "all",
            ] => (
                id.to_string(),
                i.parse::<usize>().map_err(|_| bad("bad shard index"))?,
                n.trim_end_matches(',')
                    .parse::<usize>()
                    .map_err(|_| bad("bad shard count"))?,
                total.parse::<usize>().map_err(|_| bad("bad run count"))?,
            ),
            _ => return Err(bad("not a sweep shard file")),
        };
        let header = lines.next().ok_or_else(|| bad("no header"))?.to_owned();
        if count > files.len() {
            return Err(usage(format!(
                "merge: {} is shard {index} of {count}, but only {} files are given: shards \
                 are missing",
                file.display(),
                files.len()
            )));
        }
        match &sweep {
            None => {
                sweep = Some((id.clone(), count, total, header.clone()));
                seen = vec![None; count];
            }
            Some((i, n, t, h)) => {
                if *i != id || *n != count || *t != total || *h != header {
                    return Err(bad("belongs to another sweep than the first file"));
                }
            }
        }
        if index >= count {
            return Err(bad(&format!("shard {index} of {count} is out of range")));
        }
        if let Some(other) = &seen[index] {
            return Err(bad(&format!(
                "shard {index} is given twice (also {})",
                other.display()
            )));
        }
        seen[index] = Some(file.clone());
        for line in lines.filter(|l| !l.is_empty()) {
            let k = line
                .split(',')
                .next()
                .and_then(|k| k.parse::<usize>().ok())
                .ok_or_else(|| bad("a row without its run number"))?;
            if k % count != index || k >= total {
                return Err(bad(&format!("run {k} does not belong to shard {index}")));
            }
            rows.push((k, line.to_owned()));
        }
    }
    let (_, count, total, header) = sweep.expect("at least one file");
    let missing: Vec<usize> = (0..count).filter(|&i| seen[i].is_none()).collect();
    if !missing.is_empty() {
        return Err(usage(format!(
            "merge: shards {missing:?} of {count} are missing"
        )));
    }
    rows.sort_by_key(|r| r.0);
    if rows.len() != total || rows.iter().enumerate().any(|(i, r)| r.0 != i) {
        return Err(usage(format!(
            "merge: the shards hold {} of the sweep's {total} runs",
            rows.len()
        )));
    }
    let rows: Vec<String> = rows.into_iter().map(|r| r.1).collect();
    write_outputs(out, &header, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference() -> KiteDesign {
        KiteDesign::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/kites/reference.kite.ron"
        ))
        .unwrap()
    }

    #[test]
    fn ranges_and_bad_arguments() {
        let d = reference();
        let p = Param::parse("rods.spar.bending=40:160:7", &d).unwrap();
        assert_eq!(p.values, vec![40.0, 60.0, 80.0, 100.0, 120.0, 140.0, 160.0]);
        assert_eq!(Param::parse("wind.speed=5", &d).unwrap().values, vec![5.0]);
        for (bad, says) in [
            ("rods.spar.bendng=1:2:3", "names no field"),
            ("rods.sprar.bending=1:2:3", "no rod named 'sprar'"),
            ("steering.stroke=1:2:0", "count must be positive"),
            ("steering.stroke=1:2:-3", "count must be positive"),
            ("steering.stroke=1:x:3", "not a finite number"),
            ("steering.stroke", "expected PATH=LO:HI:N"),
        ] {
            let e = Param::parse(bad, &d).unwrap_err();
            assert!(e.starts_with(USAGE) && e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn a_shard_out_of_range_is_refused() {
        assert_eq!(shard_from(Some("1/4"), None).unwrap(), Some((1, 4)));
        for bad in ["4/4", "0/0", "x/2", "3"] {
            let e = shard_from(Some(bad), None).unwrap_err();
            assert!(e.starts_with(USAGE), "{bad}: {e}");
        }
    }
}
