//! The `wind` command: one generated turbulence field measured against the
//! model it was built from (the Kaimal standard deviation ratios, spectra
//! and inertial slope, the IEC cross-wind coherence), with its cost.

use crate::experiments::{Lab, csv_file};
use crate::plot::{HeatMap, Panel, Series, heat_maps, line_charts, log_log_chart};
use airtens_physics::wind::TurbulenceField;
use airtens_physics::wind::iec::KAIMAL_SIGMA_RATIOS;
use airtens_physics::wind::turbulence::model_cross_wind_correlation;
use std::f64::consts::PI;
use std::fmt::Write;

/// Component names, along the wind, across it and up.
const COMPONENTS: [&str; 3] = ["u", "v", "w"];

/// The Kaimal one-sided wavenumber spectrum of a component with standard
/// deviation `sigma` and length `l`: `sigma^2 (2 l / pi) / (1 + 3 k l / pi)^(5/3)`.
pub fn kaimal_wavenumber_spectrum(k: f64, sigma: f64, l: f64) -> f64 {
    sigma * sigma * (2.0 * l / PI) * (1.0 + 3.0 * k * l / PI).powf(-5.0 / 3.0)
}

/// The least-squares slope of `ln S` against `ln k` over `k` in `range`.
pub fn log_slope(spectrum: &[(f64, f64)], range: (f64, f64)) -> f64 {
    let points: Vec<(f64, f64)> = spectrum
        .iter()
        .filter(|(k, s)| *k >= range.0 && *k <= range.1 && *s > 0.0)
        .map(|(k, s)| (k.ln(), s.ln()))
        .collect();
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / points.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>()
}

/// Averages a spectrum into `bins` logarithmic bins (for a legible plot).
fn log_binned(spectrum: &[(f64, f64)], bins: usize) -> Vec<(f64, f64)> {
    let (lo, hi) = match (spectrum.first(), spectrum.last()) {
        (Some(a), Some(b)) if a.0 > 0.0 && b.0 > a.0 => (a.0.ln(), b.0.ln()),
        _ => return spectrum.to_vec(),
    };
    let width = (hi - lo) / bins as f64;
    let mut sums = vec![(0.0, 0.0, 0usize); bins];
    for &(k, s) in spectrum {
        let b = (((k.ln() - lo) / width) as usize).min(bins - 1);
        sums[b].0 += k;
        sums[b].1 += s;
        sums[b].2 += 1;
    }
    sums.into_iter()
        .filter(|b| b.2 > 0)
        .map(|(k, s, n)| (k / n as f64, s / n as f64))
        .collect()
}

/// Generates the lab's turbulence, measures it and writes
/// `turbulence_spectra.csv`/`.png`, `turbulence_correlation.csv`/`.png`,
/// `turbulence_slices.png` and `turbulence.md`; returns the markdown.
pub fn turbulence_report(lab: &Lab) -> Result<String, String> {
    let spec = lab.turbulence;
    let field = TurbulenceField::generate(&spec).map_err(|e| e.to_string())?;
    let grid = spec.grid;
    let lengths = spec.lengths();
    let sigma = field.standard_deviations();
    let sigma_1 = spec.intensity.sigma_1(lab.wind_speed);
    let mut md = String::new();
    let _ = writeln!(
        md,
        "Turbulence field: {} x {} x {} cells of {} x {} x {} m ({:.0} x {:.0} x {:.0} m), \
         seed {}, height {} m; generated in {:.2} s, {:.1} MB.\n",
        grid.cells[0],
        grid.cells[1],
        grid.cells[2],
        grid.spacing[0],
        grid.spacing[1],
        grid.spacing[2],
        grid.extent()[0],
        grid.extent()[1],
        grid.extent()[2],
        spec.seed,
        spec.height,
        field.generation_seconds,
        field.size_bytes() as f64 / 1e6
    );
    let _ = writeln!(
        md,
        "At {} m/s mean wind, sigma_1 = {sigma_1:.3} m/s (turbulence intensity {:.1} %).\n",
        lab.wind_speed,
        100.0 * sigma_1 / lab.wind_speed
    );
    let nyquist = PI / grid.spacing[0];
    let spectra: Vec<Vec<(f64, f64)>> = (0..3).map(|c| field.along_wind_spectrum(c)).collect();
    slopes_table(&mut md, &spectra, &lengths, &sigma, nyquist);
    write_spectra(lab, &spectra, &lengths)?;
    correlation_table(&mut md, lab, &field, nyquist)?;
    write_slices(lab, &field, sigma_1)?;
    lookup_cost(&mut md, &field);
    std::fs::write(lab.path("turbulence.md"), &md).map_err(|e| e.to_string())?;
    Ok(md)
}

/// The standard deviations and spectral slopes against Kaimal's.
fn slopes_table(
    md: &mut String,
    spectra: &[Vec<(f64, f64)>],
    lengths: &[f64; 3],
    sigma: &[f64; 3],
    nyquist: f64,
) {
    let md = &mut *md;
    let _ = writeln!(
        md,
        "| component | Kaimal length (m) | sigma / sigma_1: target | measured | spectral slope over (rad/m) | measured | Kaimal's (-5/3 far in the inertial range) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for c in 0..3 {
        // From where the Kaimal form is near its inertial slope (3 k L / pi
        // about 20) or a tenth of Nyquist, to 0.4 Nyquist (below where the
        // grid's cells smooth the field).
        let range = ((20.0 / lengths[c]).min(0.1 * nyquist), 0.4 * nyquist);
        let model: Vec<(f64, f64)> = spectra[c]
            .iter()
            .map(|&(k, _)| {
                (
                    k,
                    kaimal_wavenumber_spectrum(k, KAIMAL_SIGMA_RATIOS[c], lengths[c]),
                )
            })
            .collect();
        let _ = writeln!(
            md,
            "| {} | {:.1} | {:.2} | {:.3} | {:.2} to {:.2} | {:.3} | {:.3} |",
            COMPONENTS[c],
            lengths[c],
            KAIMAL_SIGMA_RATIOS[c],
            sigma[c],
            range.0,
            range.1,
            log_slope(&spectra[c], range),
            log_slope(&model, range)
        );
    }
}

/// The along-wind spectra against Kaimal's (`turbulence_spectra.csv`,
/// `.png`).
fn write_spectra(lab: &Lab, spectra: &[Vec<(f64, f64)>], lengths: &[f64; 3]) -> Result<(), String> {
    let spec = lab.turbulence;
    let mut csv = csv_file(
        &lab.path("turbulence_spectra.csv"),
        &[
            "k_rad_per_m",
            "S_u",
            "S_v",
            "S_w",
            "kaimal_u",
            "kaimal_v",
            "kaimal_w",
        ],
    )?;
    for (m, &(k, _)) in spectra[0].iter().enumerate() {
        let model = |c: usize| kaimal_wavenumber_spectrum(k, KAIMAL_SIGMA_RATIOS[c], lengths[c]);
        csv.row(&[
            k,
            spectra[0][m].1,
            spectra[1][m].1,
            spectra[2][m].1,
            model(0),
            model(1),
            model(2),
        ])
        .map_err(|e| e.to_string())?;
    }
    csv.finish().map_err(|e| e.to_string())?;
    let mut series = Vec::new();
    for c in 0..3 {
        let binned = log_binned(&spectra[c], 60);
        series.push(Series {
            name: format!("{} measured", COMPONENTS[c]),
            points: binned.clone(),
            marks: vec![],
        });
        series.push(Series {
            name: format!("{} Kaimal", COMPONENTS[c]),
            points: binned
                .iter()
                .map(|&(k, _)| {
                    (
                        k,
                        kaimal_wavenumber_spectrum(k, KAIMAL_SIGMA_RATIOS[c], lengths[c]),
                    )
                })
                .collect(),
            marks: vec![],
        });
    }
    log_log_chart(
        &lab.path("turbulence_spectra.png"),
        &Panel {
            title: format!(
                "Along-wind spectra of the generated field against Kaimal (seed {})",
                spec.seed
            ),
            x_label: "wavenumber k (rad/m)".into(),
            y_label: "S(k) (sigma_1^2 m/rad)".into(),
            series,
        },
    )?;
    Ok(())
}

/// The cross-wind correlation of u against the grid's and the continuum's
/// models (a table, `turbulence_correlation.csv`, `.png`).
fn correlation_table(
    md: &mut String,
    lab: &Lab,
    field: &TurbulenceField,
    nyquist: f64,
) -> Result<(), String> {
    let (spec, grid) = (lab.turbulence, lab.turbulence.grid);
    let md = &mut *md;
    let _ = writeln!(
        md,
        "\n| separation across the wind (m) | correlation of u, measured | this grid's model | continuum model (IEC coherence) |"
    );
    let _ = writeln!(md, "|---|---|---|---|");
    let mut csv = csv_file(
        &lab.path("turbulence_correlation.csv"),
        &["separation_m", "measured", "grid_model", "continuum_model"],
    )?;
    let (mut measured, mut on_grid, mut continuum) = (vec![], vec![], vec![]);
    let lags = (grid.cells[1] / 4).max(1);
    for lag in 0..=lags {
        let r = lag as f64 * grid.spacing[1];
        let m = field.correlation(0, 1, lag);
        let g = spec.grid_cross_wind_correlation(r);
        let c = model_cross_wind_correlation(&spec, r, nyquist);
        csv.row(&[r, m, g, c]).map_err(|e| e.to_string())?;
        let _ = writeln!(md, "| {r:.0} | {m:.3} | {g:.3} | {c:.3} |");
        measured.push((r, m));
        on_grid.push((r, g));
        continuum.push((r, c));
    }
    csv.finish().map_err(|e| e.to_string())?;
    line_charts(
        &lab.path("turbulence_correlation.png"),
        &[Panel {
            title: "Correlation of the along-wind component across the wind".into(),
            x_label: "separation (m)".into(),
            y_label: "correlation".into(),
            series: vec![
                Series {
                    name: "measured".into(),
                    points: measured,
                    marks: vec![],
                },
                Series {
                    name: "model on this grid".into(),
                    points: on_grid,
                    marks: vec![],
                },
                Series {
                    name: "continuum model".into(),
                    points: continuum,
                    marks: vec![],
                },
            ],
        }],
    )?;
    Ok(())
}

/// Slices of u in m/s: along x across at mid height, and across x up
/// (`turbulence_slices.png`).
fn write_slices(lab: &Lab, field: &TurbulenceField, sigma_1: f64) -> Result<(), String> {
    let grid = lab.turbulence.grid;
    let along = grid.cells[0].min(256);
    let mid = grid.cells[2] as isize / 2;
    let plan: Vec<Vec<f64>> = (0..grid.cells[1])
        .map(|j| {
            (0..along)
                .map(|i| sigma_1 * field.cell(i as isize, j as isize, mid)[0])
                .collect()
        })
        .collect();
    let section: Vec<Vec<f64>> = (0..grid.cells[2])
        .map(|l| {
            (0..grid.cells[1])
                .map(|j| sigma_1 * field.cell(0, j as isize, l as isize)[0])
                .collect()
        })
        .collect();
    let extent = grid.extent();
    heat_maps(
        &lab.path("turbulence_slices.png"),
        &[
            HeatMap {
                title: format!(
                    "u (m/s) at mid height, first {:.0} m along the wind",
                    along as f64 * grid.spacing[0]
                ),
                x_label: "along the wind (m)".into(),
                y_label: "across (m)".into(),
                x: (0.0, along as f64 * grid.spacing[0]),
                y: (0.0, extent[1]),
                rows: plan,
            },
            HeatMap {
                title: "u (m/s) in the plane across the wind".into(),
                x_label: "across (m)".into(),
                y_label: "up (m)".into(),
                x: (0.0, extent[1]),
                y: (0.0, extent[2]),
                rows: section,
            },
        ],
    )?;
    Ok(())
}

/// What a lookup costs, timed.
fn lookup_cost(md: &mut String, field: &TurbulenceField) {
    let md = &mut *md;
    let samples = 1_000_000;
    let start = std::time::Instant::now();
    let mut sum = 0.0;
    for n in 0..samples {
        let s = n as f64;
        let v = field.sample(s * 0.37, s * 0.011, s * 0.007);
        sum += v[0];
    }
    let ns = start.elapsed().as_secs_f64() / samples as f64 * 1e9;
    std::hint::black_box(sum);
    let _ = writeln!(
        md,
        "\nOne lookup (trilinear, three components): {ns:.0} ns (the mean of {samples} lookups scattered over the grid, so mostly cache misses)."
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kaimal_wavenumber_spectrum_integrates_to_the_variance() {
        // Midpoint rule on a substituted variable out to k = 1e6 rad/m.
        let (sigma, l) = (1.3, 142.0);
        let n = 2_000_000;
        let (a, b) = (-8.0f64, 6.0f64);
        let h = (b - a) / n as f64;
        let mut total = 0.0;
        for i in 0..n {
            let t = a + (i as f64 + 0.5) * h;
            let k = 10f64.powf(t);
            total += kaimal_wavenumber_spectrum(k, sigma, l) * k * 10f64.ln() * h;
        }
        // The tail above 1e6 rad/m is below 1e-4 of the variance.
        assert!((total / (sigma * sigma) - 1.0).abs() < 2e-3, "{total}");
    }

    #[test]
    fn the_slope_of_a_power_law_is_its_exponent() {
        let s: Vec<(f64, f64)> = (1..200)
            .map(|i| {
                let k = i as f64 * 0.01;
                (k, 3.0 * k.powf(-5.0 / 3.0))
            })
            .collect();
        assert!((log_slope(&s, (0.1, 1.0)) + 5.0 / 3.0).abs() < 1e-9);
    }
}
