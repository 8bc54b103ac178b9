//! The envelope as a user runs it: the onset the eigenvalues give is where
//! flights stop holding the middle (within 0.25 m/s), the all-round kite
//! holds the middle at 3 and 12 m/s in steady wind and gusts, and a wind
//! with no trim is refused with the reason and a non-zero exit.

use std::path::PathBuf;
use std::process::Command;

fn lab(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_airtens_lab"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .output()
        .expect("the lab runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("airtens_envelope_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `(wind, wind model, verdict)` of every flight in `envelope_flights.csv`.
fn verdicts(dir: &std::path::Path) -> Vec<(f64, String, String)> {
    let text = std::fs::read_to_string(dir.join("envelope_flights.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[1].parse().unwrap(), c[2].to_owned(), c[5].to_owned())
        })
        .collect()
}

#[test]
fn the_eigenvalue_onset_is_where_flights_stop_holding_the_middle() {
    let dir = scratch("onset");
    let out = dir.to_str().unwrap();
    let (code, stdout, stderr) = lab(&[
        "--out",
        out,
        "envelope",
        "--speeds",
        "6.5,8,0.25",
        "--no-flights",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let onset: f64 = stdout
        .split("onset at ")
        .nth(1)
        .and_then(|s| s.split(" m/s").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no onset in:\n{stdout}"));
    // Steady wind, implicit rods at 1 ms (near the onset the least-damped
    // mode grows or decays by a few thousandths per second, which the chosen
    // 15.6 ms step moves by about as much), 2 minutes each, below and above.
    let below = [onset - 0.25, onset - 0.1];
    let above: Vec<f64> = (1..=5).map(|k| onset + 0.05 * k as f64).collect();
    let speeds: Vec<String> = below
        .iter()
        .chain(&above)
        .map(|s| format!("{s:.3}"))
        .collect();
    let (code, _, stderr) = lab(&[
        "--out",
        out,
        "envelope",
        "--speeds",
        "6.5,8,0.5",
        "--flight-speeds",
        &speeds.join(","),
        "--integrators",
        "implicit",
        "--implicit-dt",
        "1e-3",
        "--seeds",
        "0",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let flights = verdicts(&dir);
    for (speed, _, verdict) in &flights {
        if *speed < onset {
            assert_eq!(verdict, "holds the middle", "{speed} m/s, onset {onset}");
        }
    }
    let first_off = flights
        .iter()
        .filter(|(s, _, v)| *s > onset && v != "holds the middle")
        .map(|(s, _, _)| *s)
        .fold(f64::INFINITY, f64::min);
    assert!(
        first_off - onset <= 0.25 + 1e-9,
        "flights above the onset {onset} m/s: {flights:?}"
    );
}

#[test]
fn the_all_round_kite_holds_the_middle_at_3_and_12_metres_per_second() {
    let dir = scratch("allround");
    let out = dir.to_str().unwrap();
    let (code, stdout, stderr) = lab(&[
        "--design",
        "assets/kites/allround.kite.ron",
        "--out",
        out,
        "envelope",
        "--speeds",
        "3,12,1",
        "--flight-speeds",
        "3,12",
        "--integrators",
        "implicit",
        "--seeds",
        "1",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("no onset"), "{stdout}");
    let table = std::fs::read_to_string(dir.join("envelope.csv")).unwrap();
    for row in table.lines().skip(1) {
        let c: Vec<&str> = row.split(',').collect();
        let growth: f64 = c[7].parse().unwrap_or(f64::NAN);
        assert!(
            c[2] == "1" && growth < 0.0,
            "every flight mode decays: {row}"
        );
    }
    let flights = verdicts(&dir);
    assert_eq!(flights.len(), 4, "{flights:?}");
    for (speed, wind, verdict) in &flights {
        assert_eq!(verdict, "holds the middle", "{speed} m/s in {wind}");
    }
}

#[test]
fn a_wind_with_no_trim_is_refused_with_the_reason() {
    let dir = scratch("notrim");
    let (code, _, stderr) = lab(&["--out", dir.to_str().unwrap(), "--wind", "0.5", "trim"]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("too little wind") && stderr.contains("below the weight"),
        "{stderr}"
    );
    assert!(!stderr.contains("NaN"), "{stderr}");
}
