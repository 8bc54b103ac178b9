//! The initial shape of a rod bowed by a taut chord (report Appendix A.0.3).
//!
//! A rod of length `L` whose ends are held a chord `w <= L` apart is placed on
//! the parabola `y = A x^2 - B` through `(+-w/2, 0)`. With `V = A w` the arc
//! length gives `L / w = U(V) = (V sqrt(V^2 + 1) + asinh V) / (2 V)`, solved for
//! `V` by Newton's method; then `B = A w^2 / 4`. Node `i` sits at arc length
//! `i L / (N - 1)` from the first end, found by Newton's method on `S(x)`.

/// Relative tolerance of the Newton iterations.
const TOLERANCE: f64 = 1e-14;
/// Newton iterations before giving up (they converge in a handful).
const MAX_ITERATIONS: usize = 100;

/// `U(V)`: the ratio of arc length to chord of the parabola with `V = A w`.
pub fn length_ratio(v: f64) -> f64 {
    if v.abs() < 1e-6 {
        return 1.0 + v * v / 6.0;
    }
    (v * (v * v + 1.0).sqrt() + v.asinh()) / (2.0 * v)
}

/// `U'(V)`.
pub fn length_ratio_slope(v: f64) -> f64 {
    if v.abs() < 1e-4 {
        // Series: U = 1 + V^2/6 - V^4/40 + ...
        return v / 3.0 - v * v * v / 10.0;
    }
    (v * (v * v + 1.0).sqrt() - v.asinh()) / (2.0 * v * v)
}

/// The parabola `y = a x^2 - b` of a rod of length `length` bowed to a chord `chord`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parabola {
    /// Curvature coefficient `A >= 0`, 1/m.
    pub a: f64,
    /// Depth of the vertex below the chord `B >= 0`, m (the sagitta).
    pub b: f64,
    /// Chord `w`, m.
    pub chord: f64,
}

impl Parabola {
    /// Solves for the parabola of a rod of `length` bowed to `chord`;
    /// `chord == length` gives a straight rod. `None` unless both are finite
    /// and `chord` lies in `(0, length]`.
    pub fn bowed(length: f64, chord: f64) -> Option<Parabola> {
        if !(length.is_finite() && chord > 0.0 && chord <= length) {
            return None;
        }
        let ratio = length / chord;
        if ratio - 1.0 <= 1e-15 {
            return Some(Parabola {
                a: 0.0,
                b: 0.0,
                chord,
            });
        }
        // Start from the small-bow series U ~ 1 + V^2/6, which overestimates V
        // for deep bows; Newton on the convex U converges from above.
        let mut v = (6.0 * (ratio - 1.0)).sqrt();
        for _ in 0..MAX_ITERATIONS {
            let step = (length_ratio(v) - ratio) / length_ratio_slope(v);
            v -= step;
            if v <= 0.0 {
                v = 1e-8;
            }
            if step.abs() <= TOLERANCE * v.abs() {
                break;
            }
        }
        let a = v / chord;
        Some(Parabola {
            a,
            b: a * chord * chord / 4.0,
            chord,
        })
    }

    /// Height of the curve at `x`.
    pub fn y(&self, x: f64) -> f64 {
        self.a * x * x - self.b
    }

    /// Arc length `S(x)` from `(-w/2, 0)` to `(x, y(x))`.
    pub fn arc_length(&self, x: f64) -> f64 {
        let a = self.a;
        if a == 0.0 {
            return x + self.chord / 2.0;
        }
        let aw = a * self.chord;
        let ax2 = 2.0 * a * x;
        (aw * (aw * aw + 1.0).sqrt() + ax2 * (ax2 * ax2 + 1.0).sqrt() + aw.asinh() + ax2.asinh())
            / (4.0 * a)
    }

    /// The `x` at which the arc length from the first end equals `s`.
    pub fn x_at_arc_length(&self, s: f64) -> f64 {
        let total = self.arc_length(self.chord / 2.0);
        let mut x = -self.chord / 2.0 + self.chord * (s / total);
        for _ in 0..MAX_ITERATIONS {
            let slope = (1.0 + 4.0 * self.a * self.a * x * x).sqrt();
            let step = (self.arc_length(x) - s) / slope;
            x -= step;
            if step.abs() <= TOLERANCE * self.chord {
                break;
            }
        }
        x
    }

    /// `(x, y)` of `nodes` points equally spaced along the curve, first at `x = -w/2`.
    pub fn nodes(&self, length: f64, nodes: usize) -> Vec<(f64, f64)> {
        (0..nodes)
            .map(|i| {
                let s = length * i as f64 / (nodes as f64 - 1.0);
                let x = self.x_at_arc_length(s);
                (x, self.y(x))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Arc length of the parabola between two x by composite Gauss-Legendre
    /// quadrature: independent of the closed form.
    fn quadrature_arc(p: &Parabola, x0: f64, x1: f64) -> f64 {
        let g = [
            (-0.906_179_845_938_664, 0.236_926_885_056_189),
            (-0.538_469_310_105_683, 0.478_628_670_499_366),
            (0.0, 0.568_888_888_888_889),
            (0.538_469_310_105_683, 0.478_628_670_499_366),
            (0.906_179_845_938_664, 0.236_926_885_056_189),
        ];
        let pieces = 200;
        let h = (x1 - x0) / pieces as f64;
        let mut total = 0.0;
        for k in 0..pieces {
            let mid = x0 + (k as f64 + 0.5) * h;
            for (t, w) in g {
                let x = mid + t * h / 2.0;
                total += w * h / 2.0 * (1.0 + 4.0 * p.a * p.a * x * x).sqrt();
            }
        }
        total
    }

    #[test]
    fn bowed_rod_nodes_are_equidistant_with_the_right_chord_and_length() {
        for &(length, chord, n) in &[
            (5.0, 4.65, 10),
            (5.8, 5.5, 20),
            (2.0, 1.2, 7),
            (1.0, 0.999, 40),
        ] {
            let p = Parabola::bowed(length, chord).unwrap();
            let nodes = p.nodes(length, n);
            // Ends on the chord.
            let (x0, y0) = nodes[0];
            let (x1, y1) = nodes[n - 1];
            assert!((x1 - x0 - chord).abs() < 1e-9, "chord {}", x1 - x0);
            assert!(y0.abs() < 1e-9 && y1.abs() < 1e-9);
            // Total arc length by independent quadrature.
            assert!((quadrature_arc(&p, x0, x1) - length).abs() < 1e-9);
            // Equal arc length between neighbours.
            let seg = length / (n as f64 - 1.0);
            for w in nodes.windows(2) {
                assert!((quadrature_arc(&p, w[0].0, w[1].0) - seg).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn straight_rod_is_a_line() {
        let p = Parabola::bowed(3.0, 3.0).unwrap();
        assert_eq!(Parabola::bowed(3.0, 3.5), None);
        assert_eq!(Parabola::bowed(f64::NAN, 1.0), None);
        assert_eq!(Parabola::bowed(3.0, 0.0), None);
        assert_eq!(p.a, 0.0);
        let nodes = p.nodes(3.0, 4);
        for (i, (x, y)) in nodes.iter().enumerate() {
            assert!((x - (-1.5 + i as f64)).abs() < 1e-12);
            assert_eq!(*y, 0.0);
        }
    }

    #[test]
    fn slope_matches_finite_difference() {
        for v in [1e-5, 0.01, 0.3, 1.0, 4.0] {
            let h = 1e-6 * f64::max(v, 1e-3);
            let fd = (length_ratio(v + h) - length_ratio(v - h)) / (2.0 * h);
            assert!((fd - length_ratio_slope(v)).abs() < 1e-6, "{v}");
        }
    }
}
