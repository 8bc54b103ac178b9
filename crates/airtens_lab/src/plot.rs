//! Line charts as PNG files, with text from an embedded font (no system
//! fonts needed).

use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

/// The font every chart uses, embedded in the binary.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_err() {
            panic!("the embedded font is a valid TrueType font");
        }
    });
}

/// One line of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Points to mark with a cross (crashes).
    pub marks: Vec<(f64, f64)>,
}

/// One panel: a titled set of lines.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Draws `panels` stacked vertically into a PNG at `path`.
pub fn line_charts(path: &Path, panels: &[Panel]) -> Result<(), String> {
    register_font();
    let height = 420 * panels.len() as u32;
    let root = BitMapBackend::new(path, (1100, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((panels.len(), 1));
    for (panel, area) in panels.iter().zip(&areas) {
        draw_panel(area, panel).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    root.present()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Decimals of the value axis' labels for a data range of `span`: one for
/// ranges of 1 or more, enough for ticks to differ below (at most 12; one
/// for a flat series, whose range is 0).
fn label_decimals(span: f64) -> usize {
    if span >= 1.0 || span <= 0.0 || !span.is_finite() {
        1
    } else {
        ((-span.log10()).ceil() as usize + 1).min(12)
    }
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<(), Box<dyn std::error::Error>> {
    let all = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().chain(&s.marks));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in all {
        if x.is_finite() && y.is_finite() {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    let pad = ((y1 - y0) * 0.08).max(1e-6);
    let decimals = label_decimals(y1 - y0);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 15))
        .y_label_formatter(&|y| format!("{y:.decimals$}"))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .draw()?;
    for (i, s) in panel.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                colour.stroke_width(2),
            ))?
            .label(s.name.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
            });
        chart.draw_series(
            s.marks
                .iter()
                .map(|&p| Cross::new(p, 9, colour.stroke_width(3))),
        )?;
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    Ok(())
}

/// Draws `panel` into a PNG at `path` with both axes logarithmic (points
/// that are not positive are left out).
pub fn log_log_chart(path: &Path, panel: &Panel) -> Result<(), String> {
    register_font();
    let root = BitMapBackend::new(path, (1100, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    draw_log_log(&root, panel).map_err(|e| format!("{}: {e}", path.display()))?;
    root.present()
        .map_err(|e| format!("{}: {e}", path.display()))
}

fn draw_log_log(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<(), Box<dyn std::error::Error>> {
    let positive = |&&(x, y): &&(f64, f64)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in panel.series.iter().flat_map(|s| &s.points).filter(positive) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (1.0, 10.0, 1.0, 10.0);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d((x0..x1).log_scale(), (y0 * 0.8..y1 * 1.25).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 15))
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    for (i, s) in panel.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(
                s.points.iter().filter(positive).copied(),
                colour.stroke_width(2),
            ))?
            .label(s.name.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
            });
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerLeft)
        .draw()?;
    Ok(())
}

/// A map of values on a grid: `rows[r][c]` drawn as cell `c` along x and
/// `r` along y over `x` and `y` (m), on a blue-white-red scale centred on 0.
#[derive(Clone, Debug)]
pub struct HeatMap {
    /// Title above the map.
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// X range covered, m.
    pub x: (f64, f64),
    /// Y range covered, m.
    pub y: (f64, f64),
    /// The values, row by row from the lowest y.
    pub rows: Vec<Vec<f64>>,
}

/// Draws `maps` stacked vertically into a PNG at `path`.
pub fn heat_maps(path: &Path, maps: &[HeatMap]) -> Result<(), String> {
    register_font();
    let root = BitMapBackend::new(path, (1100, 330 * maps.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    for (map, area) in maps.iter().zip(&root.split_evenly((maps.len(), 1))) {
        draw_heat_map(area, map).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    root.present()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Blue (-limit) through white (0) to red (+limit).
fn diverging(v: f64, limit: f64) -> RGBColor {
    let t = (v / limit).clamp(-1.0, 1.0);
    let fade = |full: u8, t: f64| (255.0 - (255.0 - f64::from(full)) * t) as u8;
    if t >= 0.0 {
        RGBColor(fade(178, t), fade(24, t), fade(43, t))
    } else {
        RGBColor(fade(33, -t), fade(102, -t), fade(172, -t))
    }
}

fn draw_heat_map(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    map: &HeatMap,
) -> Result<(), Box<dyn std::error::Error>> {
    let limit = map
        .rows
        .iter()
        .flatten()
        .fold(
            0.0f64,
            |m, v| if v.is_finite() { m.max(v.abs()) } else { m },
        )
        .max(1e-12);
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!(
                "{} (colour: -{limit:.2} blue to +{limit:.2} red)",
                map.title
            ),
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(map.x.0..map.x.1, map.y.0..map.y.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label.as_str())
        .y_desc(map.y_label.as_str())
        .label_style(("sans-serif", 15))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.0}"))
        .draw()?;
    let ny = map.rows.len().max(1);
    let dy = (map.y.1 - map.y.0) / ny as f64;
    for (r, row) in map.rows.iter().enumerate() {
        let dx = (map.x.1 - map.x.0) / row.len().max(1) as f64;
        chart.draw_series(row.iter().enumerate().map(|(c, &v)| {
            let (x, y) = (map.x.0 + c as f64 * dx, map.y.0 + r as f64 * dy);
            Rectangle::new([(x, y), (x + dx, y + dy)], diverging(v, limit).filled())
        }))?;
    }
    Ok(())
}

/// One heat-map cell's run: its two parameter values, its value (if it
/// gave one) and whether it crashed.
pub type HeatCell = (f64, f64, Option<f64>, bool);

/// A heat map of `cells` `(a, b, value, crashed)` on the grid of their `a`
/// and `b` values: each cell coloured by the mean value of the runs there
/// (blue low, red high), crossed where any run crashed, grey where none
/// gave a value.
pub fn heat_map(
    path: &Path,
    a_label: &str,
    b_label: &str,
    value_label: &str,
    cells: &[HeatCell],
) -> Result<(), String> {
    register_font();
    let sorted = |pick: fn(&HeatCell) -> f64| {
        let mut v: Vec<f64> = cells.iter().map(pick).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (xs, ys) = (sorted(|c| c.0), sorted(|c| c.1));
    let index = |v: &[f64], x: f64| v.iter().position(|&u| u == x).unwrap_or(0);
    let mut grid = vec![vec![(0.0, 0usize, false); ys.len()]; xs.len()];
    for &(a, b, value, crashed) in cells {
        let cell = &mut grid[index(&xs, a)][index(&ys, b)];
        if let Some(v) = value.filter(|v| v.is_finite()) {
            cell.0 += v;
            cell.1 += 1;
        }
        cell.2 |= crashed;
    }
    let means: Vec<f64> = grid
        .iter()
        .flatten()
        .filter(|c| c.1 > 0)
        .map(|c| c.0 / c.1 as f64)
        .collect();
    let (lo, hi) = means
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = BitMapBackend::new(path, (900, 720)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{value_label}: {lo:.2} (blue) to {hi:.2} (red); x: a crash"),
                ("sans-serif", 20),
            )
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(0..xs.len(), 0..ys.len())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(a_label)
            .y_desc(b_label)
            .x_labels(xs.len())
            .y_labels(ys.len())
            .x_label_formatter(&|i| xs.get(*i).map_or(String::new(), |v| format!("{v:.4}")))
            .y_label_formatter(&|i| ys.get(*i).map_or(String::new(), |v| format!("{v:.4}")))
            .label_style(("sans-serif", 14))
            .draw()?;
        for (i, column) in grid.iter().enumerate() {
            for (j, &(sum, n, crashed)) in column.iter().enumerate() {
                let colour = if n == 0 {
                    RGBColor(190, 190, 190)
                } else {
                    let t = if hi > lo {
                        (sum / n as f64 - lo) / (hi - lo)
                    } else {
                        0.5
                    };
                    RGBColor((255.0 * t) as u8, 60, (255.0 * (1.0 - t)) as u8)
                };
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(i, j), (i + 1, j + 1)],
                    colour.filled(),
                )))?;
                if crashed {
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(i, j), (i + 1, j + 1)],
                        BLACK.stroke_width(3),
                    )))?;
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(i, j + 1), (i + 1, j)],
                        BLACK.stroke_width(3),
                    )))?;
                }
            }
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_series_gets_labels_not_an_overflow() {
        assert_eq!(label_decimals(0.0), 1);
        assert_eq!(label_decimals(5.0), 1);
        assert_eq!(label_decimals(0.05), 3);
        assert_eq!(label_decimals(1e-300), 12);
        assert_eq!(label_decimals(f64::NAN), 1);
    }

    #[test]
    fn a_flat_series_is_plotted() {
        let path = std::env::temp_dir().join(format!("airtens_flat_{}.png", std::process::id()));
        let panel = Panel {
            title: "flat".into(),
            x_label: "t".into(),
            y_label: "y".into(),
            series: vec![Series {
                name: "zero".into(),
                points: vec![(0.0, 0.0), (1.0, 0.0)],
                marks: vec![],
            }],
        };
        line_charts(&path, &[panel]).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 0);
        std::fs::remove_file(&path).ok();
    }
}
