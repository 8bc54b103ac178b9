//! Frozen turbulence: a periodic 3-D field of velocity fluctuations with the
//! IEC 61400-1 Kaimal spectra and exponential coherence, generated once by
//! FFT from a seed and carried along with the mean wind (Taylor's frozen
//! turbulence).
//!
//! Each component `k` (along the wind, across it, vertical) is a Gaussian
//! field whose spectral density on the grid's wavenumbers is
//! `F_k(k1) G(k_perp; a(k1)) / Z(k1)`:
//! - `F_k(k1) = sigma_k^2 (L_k / pi) (1 + 3 L_k |k1| / pi)^(-5/3)` is the
//!   two-sided Kaimal spectrum in wavenumber (`k1 = 2 pi f / V`), so the
//!   spectrum along the wind at any point is Kaimal's, with the IEC length
//!   scales `L_k = 8.1, 2.7, 0.66 Lambda_1` and `sigma = 1 : 0.8 : 0.5`;
//! - `G(k_perp; a) = a / (2 pi (a^2 + |k_perp|^2)^(3/2))` is the 2-D Fourier
//!   transform of `exp(-a r)`: two points a distance `r` apart across the wind
//!   are coherent as `exp(-a(k1) r)` with the IEC's
//!   `a = 12 sqrt((k1 / 2 pi)^2 + (0.12 / L_c)^2)`, `L_c = 8.1 Lambda_1`
//!   (the standard gives it for the longitudinal component; the same form is
//!   used for all three);
//! - `Z(k1)` normalises `G` over the grid's cross-wind wavenumbers, so each
//!   along-wind wavenumber keeps exactly its Kaimal power even where the box
//!   is too narrow to resolve the coherence (the lowest wavenumbers are then
//!   coherent across the whole box).
//!
//! The three components are independent, as in the IEC's Kaimal model (the
//! field is not divergence-free, unlike the Mann model). The resolved spectrum
//! is scaled so that each component's expected variance is its target (the
//! box and the grid cut the lowest and highest wavenumbers; for the
//! vertical component at 2 m cells that is about a fifth of its variance).
//! The field is stored in units of `sigma_1` and scaled by the normal
//! turbulence model's `sigma_1` of the current mean speed when sampled.

use super::WindError;
use super::iec::{KAIMAL_SIGMA_RATIOS, TurbulenceClass, kaimal_lengths, scale_parameter};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlannerScalar};
use std::f64::consts::PI;
use std::sync::Arc;

/// How strong the turbulence is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Intensity {
    /// The IEC normal turbulence model of a turbulence category:
    /// `sigma_1 = I_ref (0.75 V + 5.6)`.
    Class(TurbulenceClass),
    /// A given turbulence intensity: `sigma_1 = I V`.
    Given(f64),
}

impl Intensity {
    /// The longitudinal standard deviation at mean speed `v`, m/s.
    pub fn sigma_1(&self, v: f64) -> f64 {
        match *self {
            Intensity::Class(c) => c.sigma_1(v),
            Intensity::Given(i) => i * v,
        }
    }
}

/// The periodic grid the field lives on: cells and their size along the
/// wind, across it and up, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurbulenceGrid {
    /// Cells along, across, up.
    pub cells: [usize; 3],
    /// Cell size along, across, up, m.
    pub spacing: [f64; 3],
}

impl Default for TurbulenceGrid {
    /// 4096 m along the wind (the field repeats after 4096 m of wind: 11
    /// minutes at 6 m/s), 64 m across and 64 m up, in 2 m cells: 2 M cells, 24 MB.
    fn default() -> Self {
        TurbulenceGrid {
            cells: [2048, 32, 32],
            spacing: [2.0, 2.0, 2.0],
        }
    }
}

impl TurbulenceGrid {
    /// The field's extent along, across and up, m.
    pub fn extent(&self) -> [f64; 3] {
        [0, 1, 2].map(|k| self.cells[k] as f64 * self.spacing[k])
    }
}

/// What turbulence to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurbulenceSpec {
    /// Its strength.
    pub intensity: Intensity,
    /// The height the kite flies at ("hub height"), which sets the length
    /// scales through `Lambda_1`, m.
    pub height: f64,
    /// The grid.
    pub grid: TurbulenceGrid,
    /// Seed of the random phases.
    pub seed: u64,
}

impl Default for TurbulenceSpec {
    fn default() -> Self {
        TurbulenceSpec {
            intensity: Intensity::Class(TurbulenceClass::A),
            height: 25.0,
            grid: TurbulenceGrid::default(),
            seed: 0,
        }
    }
}

impl TurbulenceSpec {
    /// The Kaimal length scales along, across and up, m.
    pub fn lengths(&self) -> [f64; 3] {
        kaimal_lengths(scale_parameter(self.height))
    }

    /// The coherence scale `L_c = 8.1 Lambda_1`, m.
    pub fn coherence_length(&self) -> f64 {
        8.1 * scale_parameter(self.height)
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), WindError> {
        let bad = |field: &'static str, must_be: &'static str, value: f64| {
            Err(WindError::Invalid {
                what: "turbulence",
                field,
                must_be,
                value,
            })
        };
        if let Intensity::Given(i) = self.intensity
            && !(i.is_finite() && (0.0..=1.0).contains(&i))
        {
            return bad("intensity", "finite and in [0, 1]", i);
        }
        if !(self.height.is_finite() && self.height > 0.0 && self.height <= 1e4) {
            return bad("height", "positive, finite and at most 10 km", self.height);
        }
        for k in 0..3 {
            let n = self.grid.cells[k];
            if !(4..=1 << 16).contains(&n) {
                return bad("cells", "between 4 and 65536 per axis", n as f64);
            }
            let d = self.grid.spacing[k];
            if !(d.is_finite() && d > 0.0 && d <= 1e3) {
                return bad("spacing", "positive, finite and at most 1 km", d);
            }
        }
        let total: usize = self.grid.cells.iter().product();
        if total > 1 << 25 {
            return bad("cells", "at most 2^25 in all (1.2 GB)", total as f64);
        }
        Ok(())
    }
}

/// A generated field, in units of `sigma_1`.
#[derive(Clone, Debug)]
pub struct TurbulenceField {
    spec: TurbulenceSpec,
    data: Vec<[f32; 3]>,
    /// Wall seconds it took to generate.
    pub generation_seconds: f64,
}

/// The grid's wavenumbers along one axis, in FFT order, rad/m.
fn wavenumbers(n: usize, spacing: f64) -> Vec<f64> {
    let length = n as f64 * spacing;
    (0..n)
        .map(|i| {
            let m = if i <= n / 2 {
                i as f64
            } else {
                i as f64 - n as f64
            };
            2.0 * PI * m / length
        })
        .collect()
}

/// FFTs of every line of a 3-D array (`x` slowest, `z` fastest) along `axis`.
fn fft_axis(data: &mut [Complex<f64>], cells: [usize; 3], axis: usize, fft: &dyn Fft<f64>) {
    let [nx, ny, nz] = cells;
    let stride = match axis {
        0 => ny * nz,
        1 => nz,
        _ => 1,
    };
    let n = cells[axis];
    let mut line = vec![Complex::new(0.0, 0.0); n];
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    let starts: Vec<usize> = match axis {
        0 => (0..ny * nz).collect(),
        1 => (0..nx)
            .flat_map(|ix| (0..nz).map(move |iz| ix * ny * nz + iz))
            .collect(),
        _ => (0..nx * ny).map(|i| i * nz).collect(),
    };
    for start in starts {
        for (k, v) in line.iter_mut().enumerate() {
            *v = data[start + k * stride];
        }
        fft.process_with_scratch(&mut line, &mut scratch);
        for (k, v) in line.iter().enumerate() {
            data[start + k * stride] = *v;
        }
    }
}

impl TurbulenceField {
    /// Generates the field of `spec` (deterministic: the same spec and seed
    /// give the same field, bit for bit, on every machine).
    pub fn generate(spec: &TurbulenceSpec) -> Result<TurbulenceField, WindError> {
        spec.validate()?;
        let start = std::time::Instant::now();
        let cells = spec.grid.cells;
        let total: usize = cells.iter().product();
        let k: Vec<Vec<f64>> = (0..3)
            .map(|a| wavenumbers(cells[a], spec.grid.spacing[a]))
            .collect();
        let dk: f64 = (0..3)
            .map(|a| 2.0 * PI / (cells[a] as f64 * spec.grid.spacing[a]))
            .product();
        let dk_perp = dk / (2.0 * PI / (cells[0] as f64 * spec.grid.spacing[0]));
        let lengths = spec.lengths();
        let lc = spec.coherence_length();
        // The scalar planner: the same arithmetic on every CPU.
        let mut planner = FftPlannerScalar::new();
        let forward: Vec<Arc<dyn Fft<f64>>> =
            (0..3).map(|a| planner.plan_fft_forward(cells[a])).collect();
        let inverse: Vec<Arc<dyn Fft<f64>>> =
            (0..3).map(|a| planner.plan_fft_inverse(cells[a])).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let mut normal = || {
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
        };
        let mut data = vec![[0f32; 3]; total];
        let mut buffer = vec![Complex::new(0.0, 0.0); total];
        for c in 0..3 {
            let (sigma, l) = (KAIMAL_SIGMA_RATIOS[c], lengths[c]);
            let kaimal = |k1: f64| (l / PI) * (1.0 + 3.0 * l * k1.abs() / PI).powf(-5.0 / 3.0);
            // The cross-wind distribution of each along-wind wavenumber's
            // power, normalised on the grid.
            let shape: Vec<Vec<f64>> = k[0]
                .iter()
                .map(|&k1| {
                    let a = 12.0 * ((k1 / (2.0 * PI)).powi(2) + (0.12 / lc).powi(2)).sqrt();
                    let g: Vec<f64> = k[1]
                        .iter()
                        .flat_map(|&ky| {
                            k[2].iter().map(move |&kz| {
                                a / (2.0 * PI * (a * a + ky * ky + kz * kz).powf(1.5))
                            })
                        })
                        .collect();
                    let z: f64 = g.iter().sum::<f64>() * dk_perp;
                    g.into_iter().map(|g| g / z).collect()
                })
                .collect();
            // Expected variance of the resolved modes (no mean mode), for the
            // scaling to `sigma`.
            let dk1 = dk / dk_perp;
            let mut resolved = 0.0;
            for (i, &k1) in k[0].iter().enumerate() {
                let line: f64 = shape[i].iter().sum::<f64>() * dk_perp;
                resolved += kaimal(k1) * dk1 * line;
            }
            resolved -= kaimal(0.0) * dk1 * shape[0][0] * dk_perp;
            let scale = sigma * sigma / resolved;
            for v in buffer.iter_mut() {
                *v = Complex::new(normal(), 0.0);
            }
            for (a, fft) in forward.iter().enumerate() {
                fft_axis(&mut buffer, cells, a, fft.as_ref());
            }
            let per_x = cells[1] * cells[2];
            for (index, v) in buffer.iter_mut().enumerate() {
                let (i, j) = (index / per_x, index % per_x);
                let power = if index == 0 {
                    0.0
                } else {
                    kaimal(k[0][i]) * shape[i][j] * scale
                };
                // White noise has E|W|^2 = N per mode and the inverse FFT
                // is unnormalised: the variance is N sum H^2, so H^2 = P dk / N.
                *v *= (power * dk / total as f64).sqrt();
            }
            for (a, fft) in inverse.iter().enumerate() {
                fft_axis(&mut buffer, cells, a, fft.as_ref());
            }
            for (d, v) in data.iter_mut().zip(&buffer) {
                d[c] = v.re as f32;
            }
        }
        Ok(TurbulenceField {
            spec: *spec,
            data,
            generation_seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// The field of `spec`, generated once per process while anyone holds
    /// it: flights with the same grid, height and seed share one field (the
    /// intensity only scales it, so it is not part of the key).
    pub fn shared(spec: &TurbulenceSpec) -> Result<Arc<TurbulenceField>, WindError> {
        use std::sync::{Mutex, OnceLock, Weak};
        type Cache = Mutex<Vec<(TurbulenceSpec, Weak<TurbulenceField>)>>;
        static CACHE: OnceLock<Cache> = OnceLock::new();
        let same = |a: &TurbulenceSpec, b: &TurbulenceSpec| {
            (a.height, a.grid, a.seed) == (b.height, b.grid, b.seed)
        };
        spec.validate()?;
        let cache = CACHE.get_or_init(Default::default);
        if let Some(field) = cache
            .lock()
            .expect("no holder panicked")
            .iter()
            .find(|(s, _)| same(s, spec))
            .and_then(|(_, w)| w.upgrade())
        {
            return Ok(field);
        }
        let field = Arc::new(TurbulenceField::generate(spec)?);
        let mut cache = cache.lock().expect("no holder panicked");
        cache.retain(|(_, w)| w.strong_count() > 0);
        cache.push((*spec, Arc::downgrade(&field)));
        Ok(field)
    }

    /// The spec it was generated from.
    pub fn spec(&self) -> &TurbulenceSpec {
        &self.spec
    }

    /// Its memory, bytes.
    pub fn size_bytes(&self) -> usize {
        self.data.len() * std::mem::size_of::<[f32; 3]>()
    }

    /// The value at grid cell `(i, j, l)` (periodic), in units of `sigma_1`.
    pub fn cell(&self, i: isize, j: isize, l: isize) -> [f64; 3] {
        let [nx, ny, nz] = self.spec.grid.cells;
        let wrap = |v: isize, n: usize| v.rem_euclid(n as isize) as usize;
        let index = (wrap(i, nx) * ny + wrap(j, ny)) * nz + wrap(l, nz);
        self.data[index].map(f64::from)
    }

    /// The fluctuation at `along`, `across`, `up` (m, periodic), in units of
    /// `sigma_1`: trilinear between the eight surrounding cells (continuous
    /// in space, and in time as the field is carried along).
    pub fn sample(&self, along: f64, across: f64, up: f64) -> [f64; 3] {
        let g = &self.spec.grid;
        let cells = g.cells;
        let coords = [along, across, up];
        // Each axis's two cells (wrapped once, not at every corner) and
        // weights.
        let mut index = [[0usize; 2]; 3];
        let mut weight = [[0.0; 2]; 3];
        for k in 0..3 {
            let x = coords[k] / g.spacing[k];
            let f = fast_floor(x);
            let low = wrap(f as isize, cells[k] as isize);
            let high = if low + 1 == cells[k] { 0 } else { low + 1 };
            index[k] = [low, high];
            let frac = x - f;
            weight[k] = [1.0 - frac, frac];
        }
        let mut out = [0.0; 3];
        for corner in 0..8 {
            let o = [corner & 1, (corner >> 1) & 1, (corner >> 2) & 1];
            let w = weight[0][o[0]] * weight[1][o[1]] * weight[2][o[2]];
            if w == 0.0 {
                continue;
            }
            let at = (index[0][o[0]] * cells[1] + index[1][o[1]]) * cells[2] + index[2][o[2]];
            let v = self.data[at];
            for c in 0..3 {
                out[c] += w * f64::from(v[c]);
            }
        }
        out
    }

    /// The standard deviation of each component over the whole grid, in
    /// units of `sigma_1`.
    pub fn standard_deviations(&self) -> [f64; 3] {
        let n = self.data.len() as f64;
        [0, 1, 2].map(|c| {
            let mean = self.data.iter().map(|d| f64::from(d[c])).sum::<f64>() / n;
            let var = self
                .data
                .iter()
                .map(|d| (f64::from(d[c]) - mean).powi(2))
                .sum::<f64>()
                / n;
            var.sqrt()
        })
    }

    /// The one-sided spectrum of component `c` along the wind, averaged over
    /// every line of the grid: `(k, S(k))` for `k > 0`, rad/m and
    /// (units of `sigma_1`)^2 m/rad (`sum S dk` is the line variance).
    pub fn along_wind_spectrum(&self, c: usize) -> Vec<(f64, f64)> {
        let [nx, ny, nz] = self.spec.grid.cells;
        let dx = self.spec.grid.spacing[0];
        let fft = FftPlannerScalar::new().plan_fft_forward(nx);
        let mut sum = vec![0.0; nx / 2 + 1];
        let mut line = vec![Complex::new(0.0, 0.0); nx];
        for j in 0..ny * nz {
            for (i, v) in line.iter_mut().enumerate() {
                *v = Complex::new(f64::from(self.data[i * ny * nz + j][c]), 0.0);
            }
            fft.process(&mut line);
            for (m, s) in sum.iter_mut().enumerate() {
                *s += line[m].norm_sqr();
            }
        }
        let dk = 2.0 * PI / (nx as f64 * dx);
        let lines = (ny * nz) as f64;
        (1..=nx / 2)
            .map(|m| {
                // |X|^2 dx / (2 pi N) is the two-sided density; twice it one-sided.
                let two_sided = sum[m] / lines * dx / (2.0 * PI * nx as f64);
                (
                    m as f64 * dk,
                    if m == nx / 2 {
                        two_sided
                    } else {
                        2.0 * two_sided
                    },
                )
            })
            .collect()
    }

    /// The correlation coefficient of component `c` between points `lag`
    /// cells apart along `axis` (0 along the wind, 1 across, 2 up), over the
    /// whole grid.
    pub fn correlation(&self, c: usize, axis: usize, lag: usize) -> f64 {
        let [nx, ny, nz] = self.spec.grid.cells;
        let (mut xy, mut xx) = (0.0, 0.0);
        for i in 0..nx {
            for j in 0..ny {
                for l in 0..nz {
                    let a = self.cell(i as isize, j as isize, l as isize)[c];
                    let mut o = [i as isize, j as isize, l as isize];
                    o[axis] += lag as isize;
                    let b = self.cell(o[0], o[1], o[2])[c];
                    xy += a * b;
                    xx += a * a;
                }
            }
        }
        xy / xx
    }
}

impl TurbulenceSpec {
    /// The correlation of the along-wind component between two points `r`
    /// apart across the wind that this grid's spectrum gives (what a
    /// generated field has on average): as [`model_cross_wind_correlation`],
    /// with the coherence of the wavenumbers the box cannot resolve (below
    /// about `2 pi / extent`) held near 1.
    pub fn grid_cross_wind_correlation(&self, r: f64) -> f64 {
        let cells = self.grid.cells;
        let k: Vec<Vec<f64>> = (0..3)
            .map(|a| wavenumbers(cells[a], self.grid.spacing[a]))
            .collect();
        let l = self.lengths()[0];
        let lc = self.coherence_length();
        let (mut num, mut den) = (0.0, 0.0);
        for (i, &k1) in k[0].iter().enumerate() {
            let a = 12.0 * ((k1 / (2.0 * PI)).powi(2) + (0.12 / lc).powi(2)).sqrt();
            let f = (1.0 + 3.0 * l * k1.abs() / PI).powf(-5.0 / 3.0);
            let (mut g_sum, mut g_cos) = (0.0, 0.0);
            for (j, &ky) in k[1].iter().enumerate() {
                for (m, &kz) in k[2].iter().enumerate() {
                    if i == 0 && j == 0 && m == 0 {
                        continue;
                    }
                    let g = a / (2.0 * PI * (a * a + ky * ky + kz * kz).powf(1.5));
                    g_sum += g;
                    g_cos += g * (ky * r).cos();
                }
            }
            if g_sum > 0.0 {
                num += f * g_cos / g_sum;
                den += f;
            }
        }
        num / den
    }
}

/// The model's correlation of the along-wind component between two points
/// `r` apart across the wind: `sum F(k1) exp(-a(k1) r) dk1 / sum F(k1) dk1`
/// over `k1` up to `k_max` (the continuum form of the coherence above).
pub fn model_cross_wind_correlation(spec: &TurbulenceSpec, r: f64, k_max: f64) -> f64 {
    let l = spec.lengths()[0];
    let lc = spec.coherence_length();
    let n = 200_000;
    let dk = k_max / n as f64;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..n {
        let k1 = (i as f64 + 0.5) * dk;
        let f = (1.0 + 3.0 * l * k1 / PI).powf(-5.0 / 3.0);
        let a = 12.0 * ((k1 / (2.0 * PI)).powi(2) + (0.12 / lc).powi(2)).sqrt();
        num += f * (-a * r).exp();
        den += f;
    }
    num / den
}

/// `i.rem_euclid(n)` (the cell `i` wraps to on an axis of `n > 0` cells)
/// without an integer division where it can: `i` itself when it is on the
/// grid, a mask when `n` is a power of two (a division costs as much as the
/// rest of a lookup).
#[inline]
fn wrap(i: isize, n: isize) -> usize {
    if (0..n).contains(&i) {
        i as usize
    } else if n & (n - 1) == 0 {
        (i & (n - 1)) as usize
    } else {
        i.rem_euclid(n) as usize
    }
}

/// `x.floor()` without the library call (these targets have no rounding
/// instruction by default): the same value for every `x` within 2^52 of
/// zero, `floor` itself beyond.
fn fast_floor(x: f64) -> f64 {
    if x.abs() < 4.5e15 {
        let t = x as i64 as f64;
        if t > x {
            t - 1.0
        } else if t == x {
            // (Whole, or -0: itself, as `floor` gives.)
            x
        } else {
            t
        }
    } else {
        x.floor()
    }
}

#[cfg(test)]
mod tests {
    use super::{fast_floor, wrap};

    #[test]
    fn a_cell_wraps_as_the_euclidean_remainder_does() {
        for n in [1, 2, 3, 7, 32, 100, 128, 2048] {
            let far = 5 * n + 3;
            for i in (-far..=far).chain([isize::MIN, isize::MIN + 1, isize::MAX]) {
                assert_eq!(wrap(i, n), i.rem_euclid(n) as usize, "cell {i} of {n}");
            }
        }
    }

    #[test]
    fn the_fast_floor_is_the_floor() {
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2_047.999_999_999,
            -2_048.000_000_001,
            4.4e15,
            -4.4e15,
            1e300,
            -1e300,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ];
        values.extend((-2000..2000).map(|k| k as f64 * 0.37 + 1e-9));
        for x in values {
            assert_eq!(fast_floor(x).to_bits(), x.floor().to_bits(), "{x}");
        }
        assert!(fast_floor(f64::NAN).is_nan() || f64::NAN.floor().is_nan());
    }
}
