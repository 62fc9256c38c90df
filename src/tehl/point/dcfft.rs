//! Elastic deformation of a point contact by DC-FFT (model §6): the Boussinesq integral
//! h_e(x, y) = 2/(π E′) ∬ p(x′, y′)/√((x − x′)² + (y − y′)²) dx′ dy′ on a uniform grid, as a
//! discrete convolution evaluated with zero-padded FFTs (Liu, Wang & Liu 2000).
//!
//! The pressure is taken constant on the cell of each node (hx × hy, centred on it), so the
//! influence coefficient of a node at offset (m, n) is the exact integral of 1/r over that
//! cell, K(m, n) = Σ± f(x, y) over its four corners with f(x, y) = x ln(y + r) + y ln(x + r)
//! (∂²f/∂x∂y = 1/r). The deformation at node (i, j) is Σ K(i − k, j − l) P(k, l).
//!
//! DC-FFT: the kernel is laid out periodically on a 2(nx − 1) × 2(ny − 1) grid (offsets
//! −(n − 2) … n − 2 in each direction wrap around), the pressure is zero-padded onto the same
//! grid, and the cyclic convolution of the two equals the linear one at every node because
//! the pressure is zero on the boundary nodes (`Level::film` convolves the interior's pressures,
//! the boundary's far field left out of the deformation), so no source is farther than n − 2
//! nodes from a target. Rows go through real-to-complex transforms
//! (`realfft`), columns through complex ones (`rustfft`); only the nx × ny block that holds
//! data is transformed. The row spectra go to and come from the column-major spectrum
//! [`ROW_BLOCK`] rows at a time, so that each column is touched in runs of that many
//! consecutive values, not one value per cache line. All buffers and plans are made in
//! [`DcFft::new`]; a convolution allocates nothing.

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// Rows transformed together before their spectra are moved into the column-major spectrum
/// (and moved out together after the column transforms): 8 rows make runs of 128 bytes per
/// column. Measured with perf on the isothermal validation circle: the convolution's own code
/// (outside the FFTs) was 16 % of a 513² solve against 7 % of a 129² one, the spectrum of
/// 1024 × 513 values not staying in the cache; with these blocks and each column's forward
/// transform, kernel product and inverse done in one pass, the 513² solve went from 2.74 to
/// 2.61 s (best of two, bit-identical).
pub const ROW_BLOCK: usize = 8;

/// f(x, y) = x ln(y + r) + y ln(x + r), r = √(x² + y²): the corner function of ∬ dx dy / r.
/// Each product is zero when its factor x (or y) is; for a negative second argument the
/// logarithm is taken in the cancellation-free form ln(x²/(r − y)).
fn corner(x: f64, y: f64) -> f64 {
    let r = (x * x + y * y).sqrt();
    let half = |a: f64, b: f64| {
        if a == 0.0 {
            0.0
        } else if b >= 0.0 {
            a * (b + r).ln()
        } else {
            a * (a * a / (r - b)).ln()
        }
    };
    half(x, y) + half(y, x)
}

/// ∬ dx′ dy′ / √(x′² + y′²) over the rectangle [x1, x2] × [y1, y2].
pub fn rectangle_integral(x1: f64, x2: f64, y1: f64, y2: f64) -> f64 {
    corner(x2, y2) - corner(x1, y2) - corner(x2, y1) + corner(x1, y1)
}

/// Influence coefficient of a cell hx × hy at offset (m, n) nodes: the integral of 1/r over
/// the cell centred at (m hx, n hy), r measured from the origin.
pub fn cell_coefficient(m: f64, n: f64, hx: f64, hy: f64) -> f64 {
    let (xc, yc) = (m * hx, n * hy);
    rectangle_integral(xc - 0.5 * hx, xc + 0.5 * hx, yc - 0.5 * hy, yc + 0.5 * hy)
}

/// The DC-FFT convolution of one grid: plans, the kernel's spectrum and work space.
pub struct DcFft {
    nx: usize,
    ny: usize,
    /// Padded lengths 2(nx − 1), 2(ny − 1).
    px: usize,
    py: usize,
    /// Frequencies kept by the real transform, px/2 + 1.
    fx: usize,
    forward_rows: Arc<dyn RealToComplex<f64>>,
    inverse_rows: Arc<dyn ComplexToReal<f64>>,
    forward_cols: Arc<dyn Fft<f64>>,
    inverse_cols: Arc<dyn Fft<f64>>,
    /// Kernel spectrum, column-major `[fx][py]`, scaled by 1/(px py).
    kernel: Vec<Complex<f64>>,
    /// Work: the data's spectrum, column-major `[fx][py]`.
    spec: Vec<Complex<f64>>,
    /// Work: [`ROW_BLOCK`] rows of length px, and their spectra (fx each).
    row_real: Vec<f64>,
    row_spec: Vec<Complex<f64>>,
    scratch_rows: Vec<Complex<f64>>,
    scratch_cols: Vec<Complex<f64>>,
}

impl std::fmt::Debug for DcFft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "DcFft({} x {})", self.nx, self.ny)
    }
}

impl Clone for DcFft {
    fn clone(&self) -> Self {
        let mut c = DcFft::new(self.nx, self.ny);
        c.kernel.copy_from_slice(&self.kernel);
        c
    }
}

impl DcFft {
    /// Plans and buffers for an nx × ny grid (each at least 3 nodes).
    pub fn new(nx: usize, ny: usize) -> Self {
        let (nx, ny) = (nx.max(3), ny.max(3));
        let (px, py) = (2 * (nx - 1), 2 * (ny - 1));
        let fx = px / 2 + 1;
        let mut real = RealFftPlanner::<f64>::new();
        let forward_rows = real.plan_fft_forward(px);
        let inverse_rows = real.plan_fft_inverse(px);
        let mut complex = FftPlanner::<f64>::new();
        let forward_cols = complex.plan_fft_forward(py);
        let inverse_cols = complex.plan_fft_inverse(py);
        let scratch_rows = vec![
            Complex::default();
            forward_rows
                .get_scratch_len()
                .max(inverse_rows.get_scratch_len())
        ];
        let scratch_cols = vec![
            Complex::default();
            forward_cols
                .get_inplace_scratch_len()
                .max(inverse_cols.get_inplace_scratch_len())
        ];
        DcFft {
            nx,
            ny,
            px,
            py,
            fx,
            forward_rows,
            inverse_rows,
            forward_cols,
            inverse_cols,
            kernel: vec![Complex::default(); fx * py],
            spec: vec![Complex::default(); fx * py],
            row_real: vec![0.0; ROW_BLOCK * px],
            row_spec: vec![Complex::default(); ROW_BLOCK * fx],
            scratch_rows,
            scratch_cols,
        }
    }

    /// Set the kernel for node spacings `hx`, `hy`, times `scale`: the cell coefficients at
    /// every offset, wrapped onto the padded grid, transformed.
    pub fn set_kernel(&mut self, hx: f64, hy: f64, scale: f64) {
        let (px, py) = (self.px, self.py);
        let wrap = |m: usize, p: usize| if m <= p / 2 { m as f64 } else { (p - m) as f64 };
        for j0 in (0..py).step_by(ROW_BLOCK) {
            let rows = ROW_BLOCK.min(py - j0);
            for b in 0..rows {
                let n = wrap(j0 + b, py);
                for i in 0..px {
                    self.row_real[b * px + i] = cell_coefficient(wrap(i, px), n, hx, hy);
                }
            }
            self.forward_rows_block(j0, rows);
        }
        self.forward_columns();
        let scale = scale / (px * py) as f64;
        for (k, s) in self.kernel.iter_mut().zip(&self.spec) {
            *k = s * scale;
        }
    }

    /// Real transforms of the first `rows` rows of `row_real` into rows j0 … j0 + rows − 1 of
    /// the column-major `spec`.
    fn forward_rows_block(&mut self, j0: usize, rows: usize) {
        let (px, fx, py) = (self.px, self.fx, self.py);
        for b in 0..rows {
            // the lengths are fixed at construction: the transform cannot fail
            let _ = self.forward_rows.process_with_scratch(
                &mut self.row_real[b * px..(b + 1) * px],
                &mut self.row_spec[b * fx..(b + 1) * fx],
                &mut self.scratch_rows,
            );
        }
        for f in 0..fx {
            let column = &mut self.spec[f * py + j0..f * py + j0 + rows];
            for (b, v) in column.iter_mut().enumerate() {
                *v = self.row_spec[b * fx + f];
            }
        }
    }

    /// Rows j0 … j0 + rows − 1 of the column-major `spec` back through the inverse real
    /// transforms, into the first `rows` rows of `row_real`.
    fn inverse_rows_block(&mut self, j0: usize, rows: usize) {
        let (px, fx, py) = (self.px, self.fx, self.py);
        for f in 0..fx {
            let column = &self.spec[f * py + j0..f * py + j0 + rows];
            for (b, v) in column.iter().enumerate() {
                self.row_spec[b * fx + f] = *v;
            }
        }
        for b in 0..rows {
            let spec = &mut self.row_spec[b * fx..(b + 1) * fx];
            // a real signal's transform has real end bins; drop the round-off
            spec[0].im = 0.0;
            spec[fx - 1].im = 0.0;
            let _ = self.inverse_rows.process_with_scratch(
                spec,
                &mut self.row_real[b * px..(b + 1) * px],
                &mut self.scratch_rows,
            );
        }
    }

    /// Forward column transforms of `spec` (all fx columns of length py at once).
    fn forward_columns(&mut self) {
        self.forward_cols
            .process_with_scratch(&mut self.spec, &mut self.scratch_cols);
    }

    /// out(i, j) = Σ K(i − k, j − l) src(k, l) for the nx × ny arrays `src`, `out`
    /// (`[j * nx + i]`), src zero on the boundary nodes.
    pub fn convolve(&mut self, src: &[f64], out: &mut [f64]) {
        let (nx, ny, px, py) = (self.nx, self.ny, self.px, self.py);
        for j0 in (0..ny).step_by(ROW_BLOCK) {
            let rows = ROW_BLOCK.min(ny - j0);
            for b in 0..rows {
                let row = &mut self.row_real[b * px..(b + 1) * px];
                row[..nx].copy_from_slice(&src[(j0 + b) * nx..(j0 + b + 1) * nx]);
                row[nx..].fill(0.0);
            }
            self.forward_rows_block(j0, rows);
        }
        for f in 0..self.fx {
            self.spec[f * py + ny..(f + 1) * py].fill(Complex::default());
        }
        // each column forward, times the kernel's, and back while it is in the cache
        for f in 0..self.fx {
            let column = &mut self.spec[f * py..(f + 1) * py];
            self.forward_cols
                .process_with_scratch(column, &mut self.scratch_cols);
            for (s, k) in column.iter_mut().zip(&self.kernel[f * py..(f + 1) * py]) {
                *s *= k;
            }
            self.inverse_cols
                .process_with_scratch(column, &mut self.scratch_cols);
        }
        for j0 in (0..ny).step_by(ROW_BLOCK) {
            let rows = ROW_BLOCK.min(ny - j0);
            self.inverse_rows_block(j0, rows);
            for b in 0..rows {
                out[(j0 + b) * nx..(j0 + b + 1) * nx]
                    .copy_from_slice(&self.row_real[b * px..b * px + nx]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_cell_self_coefficient_is_closed_form() {
        // ∬ over a square of side h centred on the point: 4 h ln(1 + √2)
        let k = cell_coefficient(0.0, 0.0, 0.3, 0.3);
        let exact = 4.0 * 0.3 * (1.0 + 2f64.sqrt()).ln();
        assert!((k / exact - 1.0).abs() < 1e-13, "{k} {exact}");
    }

    #[test]
    fn far_cells_tend_to_area_over_distance() {
        let (hx, hy) = (0.1, 0.25);
        for (m, n) in [(40.0, 3.0), (-7.0, 30.0), (25.0, -25.0)] {
            let k = cell_coefficient(m, n, hx, hy);
            let r = ((m * hx) * (m * hx) + (n * hy) * (n * hy)).sqrt();
            assert!((k * r / (hx * hy) - 1.0).abs() < 2e-4, "{m} {n}: {}", k * r);
        }
    }

    #[test]
    fn rectangle_integral_matches_quadrature_in_every_quadrant() {
        // midpoint rule on a fine grid over a rectangle away from the singularity
        for (x1, x2, y1, y2) in [(0.5, 1.5, -2.0, -0.3), (-3.0, -1.0, 0.2, 0.9)] {
            let n = 400;
            let (dx, dy) = ((x2 - x1) / n as f64, (y2 - y1) / n as f64);
            let mut s = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let x = x1 + (i as f64 + 0.5) * dx;
                    let y = y1 + (j as f64 + 0.5) * dy;
                    s += dx * dy / (x * x + y * y).sqrt();
                }
            }
            let exact = rectangle_integral(x1, x2, y1, y2);
            assert!((s / exact - 1.0).abs() < 1e-5, "{s} {exact}");
        }
    }

    #[test]
    fn fft_convolution_equals_the_direct_sum() {
        let (nx, ny, hx, hy) = (17, 9, 0.2, 0.35);
        let mut d = DcFft::new(nx, ny);
        d.set_kernel(hx, hy, 1.0);
        let mut p = vec![0.0; nx * ny];
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                p[j * nx + i] = ((i * 7 + j * 3) % 5) as f64 + 0.5;
            }
        }
        let mut out = vec![0.0; nx * ny];
        d.convolve(&p, &mut out);
        for j in 0..ny {
            for i in 0..nx {
                let mut s = 0.0;
                for l in 0..ny {
                    for k in 0..nx {
                        let c = cell_coefficient(i as f64 - k as f64, j as f64 - l as f64, hx, hy);
                        s += c * p[l * nx + k];
                    }
                }
                assert!(
                    (out[j * nx + i] - s).abs() < 1e-12 * s.abs().max(1.0),
                    "{i} {j}"
                );
            }
        }
    }
}
