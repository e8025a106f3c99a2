//! The states the integrator advances and the two Runge-Kutta kernels on them.

use nalgebra::{DVector, SVector};

/// A state the integrator can advance: `SVector<f64, N>` and `DVector<f64>`.
///
/// The integrator works on the components as one contiguous slice, so the same arithmetic
/// (and the same rounding) runs for both storage kinds. The two Runge-Kutta kernels have
/// slice-based default implementations; `SVector` overrides them with fixed-size loops the
/// compiler unrolls and vectorises (same operations in the same order, so the results are
/// identical bit for bit).
pub trait OdeState: Clone + std::fmt::Debug {
    /// Number of components.
    fn dim(&self) -> usize;
    /// A state of the same dimension with all components zero.
    fn zeros_like(&self) -> Self;
    /// The components, contiguous.
    fn components(&self) -> &[f64];
    /// The components, contiguous and writable.
    fn components_mut(&mut self) -> &mut [f64];

    /// One Runge-Kutta stage argument: `self_i = base_i + h * sum_m (c_m * x_m,i)`, the sum
    /// taken in the order of `terms`. All states have the dimension of `self`.
    fn set_stage<const M: usize>(&mut self, base: &Self, h: f64, terms: [(f64, &Self); M]) {
        stage_slices(
            self.components_mut(),
            base.components(),
            h,
            terms.map(|(c, x)| (c, x.components())),
        );
    }

    /// A scaled combination: `self_i = scale * sum_m (c_m * x_m,i)`.
    fn set_combination<const M: usize>(&mut self, scale: f64, terms: [(f64, &Self); M]) {
        combination_slices(self.components_mut(), scale, terms.map(|(c, x)| (c, x.components())));
    }
}

impl<const N: usize> OdeState for SVector<f64, N> {
    fn dim(&self) -> usize {
        N
    }
    fn zeros_like(&self) -> Self {
        Self::zeros()
    }
    fn components(&self) -> &[f64] {
        self.as_slice()
    }
    fn components_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
    #[inline(always)]
    fn set_stage<const M: usize>(&mut self, base: &Self, h: f64, terms: [(f64, &Self); M]) {
        // Term by term into a fixed-size accumulator: each pass is a bounds-check-free axpy
        // that vectorises, with the per-component operations of the slice kernel in the same
        // order (0 + c_0 x_0 + c_1 x_1 + ..., then base + h acc).
        let acc = accumulate(terms);
        let b = &base.data.0[0];
        for ((o, &bi), &ai) in self.data.0[0].iter_mut().zip(b).zip(&acc) {
            *o = bi + h * ai;
        }
    }
    #[inline(always)]
    fn set_combination<const M: usize>(&mut self, scale: f64, terms: [(f64, &Self); M]) {
        let acc = accumulate(terms);
        for (o, &ai) in self.data.0[0].iter_mut().zip(&acc) {
            *o = scale * ai;
        }
    }
}

/// sum_m c_m x_m for fixed-size vectors, summed in the order of `terms`.
#[inline(always)]
fn accumulate<const N: usize, const M: usize>(terms: [(f64, &SVector<f64, N>); M]) -> [f64; N] {
    let mut acc = [0.0; N];
    for (c, x) in terms {
        for (a, &xi) in acc.iter_mut().zip(&x.data.0[0]) {
            *a += c * xi;
        }
    }
    acc
}

impl OdeState for DVector<f64> {
    fn dim(&self) -> usize {
        self.len()
    }
    fn zeros_like(&self) -> Self {
        DVector::zeros(self.len())
    }
    fn components(&self) -> &[f64] {
        self.as_slice()
    }
    fn components_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
}

/// out_i = base_i + h * sum_m coef_m * term_m,i : one Runge-Kutta stage argument in one pass.
/// A slice shorter than `out` (a right-hand side that changed the dimension of a `DVector`)
/// reads as NaN instead of panicking; the driver reports the dimension error.
fn stage_slices<const M: usize>(out: &mut [f64], base: &[f64], h: f64, terms: [(f64, &[f64]); M]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0;
        for (c, x) in &terms {
            acc += c * x.get(i).copied().unwrap_or(f64::NAN);
        }
        *o = base.get(i).copied().unwrap_or(f64::NAN) + h * acc;
    }
}

/// out_i = scale * sum_m coef_m * term_m,i (short slices read as NaN, see [`stage_slices`]).
fn combination_slices<const M: usize>(out: &mut [f64], scale: f64, terms: [(f64, &[f64]); M]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0;
        for (c, x) in &terms {
            acc += c * x.get(i).copied().unwrap_or(f64::NAN);
        }
        *o = scale * acc;
    }
}
