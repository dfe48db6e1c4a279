//! Smoothing kernels for two-dimensional SPH.
//!
//! Every kernel implements [`Kernel`]: the value `W(r, h)`, its radial derivative, and the
//! gradient factor `F(r)` with `∇_i W_ij = F(r_ij) · r_ij` (so the hot loop never divides by
//! `r`). The solver is generic over the kernel type, so the chosen kernel is monomorphised into
//! the pair loop with no dynamic dispatch; [`KernelKind`] is the case-file choice matched once.
//!
//! Kernels (model.md §1, eq. 20–21):
//! - [`WendlandC2`] (default; Wendland 1995), support 2h;
//! - [`WendlandC4`] (Wendland 1995; normalisation of Dehnen & Aly 2012), support 2h;
//! - [`CubicSpline`] (Monaghan & Lattanzio 1985), support 2h;
//! - [`QuinticSpline`] (Morris, Fox & Zhu 1997), support 3h.

#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod cubic_spline;
mod quintic_spline;
mod wendland;

#[cfg(test)]
mod tests;

pub use cubic_spline::CubicSpline;
pub use quintic_spline::QuinticSpline;
pub use wendland::{WendlandC2, WendlandC4};

use serde::{Deserialize, Serialize};

/// A radially symmetric 2D smoothing kernel with compact support.
pub trait Kernel: Copy + Send + Sync + 'static {
    /// Human-readable name, as used in case files.
    const NAME: &'static str;
    /// Support radius in units of the smoothing length h (W = 0 for r ≥ SUPPORT·h).
    const SUPPORT: f64;

    /// The kernel for smoothing length `h` (m).
    fn new(h: f64) -> Self;

    /// Smoothing length h (m).
    fn h(&self) -> f64;

    /// Support radius SUPPORT·h (m).
    #[inline]
    fn support_radius(&self) -> f64 {
        Self::SUPPORT * self.h()
    }

    /// Kernel value W(r) (1/m²).
    fn w(&self, r: f64) -> f64;

    /// Radial derivative dW/dr (1/m³).
    fn dw_dr(&self, r: f64) -> f64;

    /// Gradient factor F(r) = (dW/dr)/r (1/m⁴), finite as r → 0, so that
    /// ∇_i W(r_i − r_j) = F(|r_ij|) · r_ij.
    fn grad_factor(&self, r: f64) -> f64;

    /// [`Kernel::grad_factor`] for a caller that has already checked r < support radius (the
    /// pair loop's distance test), skipping the support test.
    #[inline(always)]
    fn grad_factor_within(&self, r: f64) -> f64 {
        self.grad_factor(r)
    }
}

/// The kernel chosen in a case file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum KernelKind {
    /// Wendland C2 (the paper's kernel, eq. 20–21).
    #[default]
    WendlandC2,
    /// Wendland C4.
    WendlandC4,
    /// Cubic B-spline of Monaghan & Lattanzio (1985).
    CubicSpline,
    /// Quintic spline of Morris, Fox & Zhu (1997), support 3h.
    QuinticSpline,
}

impl KernelKind {
    /// Support radius in units of h.
    pub fn support(self) -> f64 {
        match self {
            KernelKind::WendlandC2 => WendlandC2::SUPPORT,
            KernelKind::WendlandC4 => WendlandC4::SUPPORT,
            KernelKind::CubicSpline => CubicSpline::SUPPORT,
            KernelKind::QuinticSpline => QuinticSpline::SUPPORT,
        }
    }

    /// Name as written in case files.
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::WendlandC2 => WendlandC2::NAME,
            KernelKind::WendlandC4 => WendlandC4::NAME,
            KernelKind::CubicSpline => CubicSpline::NAME,
            KernelKind::QuinticSpline => QuinticSpline::NAME,
        }
    }
}

/// Calls `$body` with the type alias `$K` bound to the concrete kernel type of `$kind`, so a
/// generic function is monomorphised once per kernel and chosen at run time by one `match`.
#[macro_export]
macro_rules! with_kernel {
    ($kind:expr, $K:ident => $body:expr) => {
        match $kind {
            $crate::KernelKind::WendlandC2 => {
                type $K = $crate::WendlandC2;
                $body
            }
            $crate::KernelKind::WendlandC4 => {
                type $K = $crate::WendlandC4;
                $body
            }
            $crate::KernelKind::CubicSpline => {
                type $K = $crate::CubicSpline;
                $body
            }
            $crate::KernelKind::QuinticSpline => {
                type $K = $crate::QuinticSpline;
                $body
            }
        }
    };
}
