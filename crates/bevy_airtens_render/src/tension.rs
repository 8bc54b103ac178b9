//! The colour scale for cable and tether tension.

use bevy::color::{Color, LinearRgba, Mix};

/// Colours of the tension scale, from slack to the scale's top: a slack cable
/// is grey-blue, a loaded one goes green, yellow and red.
pub const TENSION_STOPS: [(f32, LinearRgba); 4] = [
    (0.0, LinearRgba::rgb(0.25, 0.45, 0.9)),
    (0.33, LinearRgba::rgb(0.15, 0.8, 0.3)),
    (0.66, LinearRgba::rgb(1.0, 0.85, 0.1)),
    (1.0, LinearRgba::rgb(0.95, 0.1, 0.05)),
];

/// Colour of a member carrying `tension` (N) on a scale whose top is `full`
/// (N): piecewise linear through [`TENSION_STOPS`], clamped at both ends. A
/// non-finite tension or scale gives magenta, so a bad value shows.
pub fn tension_colour(tension: f64, full: f64) -> Color {
    if !tension.is_finite() || !full.is_finite() || full <= 0.0 {
        return Color::srgb(1.0, 0.0, 1.0);
    }
    let x = (tension / full).clamp(0.0, 1.0) as f32;
    let mut colour = TENSION_STOPS[TENSION_STOPS.len() - 1].1;
    for pair in TENSION_STOPS.windows(2) {
        let ((x0, c0), (x1, c1)) = (pair[0], pair[1]);
        if x <= x1 {
            colour = c0.mix(&c1, (x - x0) / (x1 - x0));
            break;
        }
    }
    Color::LinearRgba(colour)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn linear(c: Color) -> LinearRgba {
        c.to_linear()
    }

    #[test]
    fn ends_and_midpoints_of_the_scale() {
        assert_eq!(linear(tension_colour(0.0, 200.0)), TENSION_STOPS[0].1);
        assert_eq!(linear(tension_colour(200.0, 200.0)), TENSION_STOPS[3].1);
        // Beyond the scale clamps; compression (negative) counts as slack.
        assert_eq!(linear(tension_colour(900.0, 200.0)), TENSION_STOPS[3].1);
        assert_eq!(linear(tension_colour(-5.0, 200.0)), TENSION_STOPS[0].1);
        // Half way between the second and third stops: the mean of the two.
        let x = (0.33 + 0.66) / 2.0;
        let c = linear(tension_colour(x * 200.0, 200.0));
        let (a, b) = (TENSION_STOPS[1].1, TENSION_STOPS[2].1);
        assert!((c.red - (a.red + b.red) / 2.0).abs() < 1e-5);
        assert!((c.green - (a.green + b.green) / 2.0).abs() < 1e-5);
        assert!((c.blue - (a.blue + b.blue) / 2.0).abs() < 1e-5);
    }

    #[test]
    fn bad_values_show_magenta() {
        let magenta = Color::srgb(1.0, 0.0, 1.0);
        assert_eq!(tension_colour(f64::NAN, 200.0), magenta);
        assert_eq!(tension_colour(10.0, 0.0), magenta);
    }
}
