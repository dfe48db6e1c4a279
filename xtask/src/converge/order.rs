//! The arithmetic of a convergence study: a metric's error at each resolution, the observed
//! order of convergence between successive resolutions, and the least-squares order over all.

use std::fmt;

/// What a metric's error is measured against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Basis {
    /// |value − reference| at every level.
    Reference,
    /// |value − value at the next finer level|, at every level but the finest (the metric has
    /// no reference).
    NextFiner,
}

/// A metric's errors over the levels of a study, coarse to fine.
#[derive(Clone, Debug, PartialEq)]
pub struct Errors {
    /// How they were measured.
    pub basis: Basis,
    /// The spacing each error belongs to (for [`Basis::NextFiner`], the coarser of the pair).
    pub dx: Vec<f64>,
    /// The errors (NaN where a value or the reference is not finite).
    pub error: Vec<f64>,
    /// The errors with their sign: value − reference, or value − value at the next finer level.
    pub signed: Vec<f64>,
}

impl Errors {
    /// Whether the signed error changes sign between levels (zeros and NaNs aside): the values
    /// oscillate about the reference (or the limit), so the orders are not those of a monotone,
    /// asymptotic convergence.
    pub fn changes_sign(&self) -> bool {
        let signs: Vec<bool> = self
            .signed
            .iter()
            .filter(|v| v.is_finite() && **v != 0.0)
            .map(|v| *v > 0.0)
            .collect();
        signs.windows(2).any(|w| w[0] != w[1])
    }
}

/// The errors of a metric with `values` at spacings `dx` (coarse to fine) and, at each level,
/// its reference: against the references if every level has one, else the differences of
/// successive levels.
pub fn errors(dx: &[f64], values: &[f64], references: &[Option<f64>]) -> Errors {
    let n = dx.len().min(values.len());
    let all_referenced =
        n > 0 && references.len() >= n && references[..n].iter().all(Option::is_some);
    let (basis, signed): (Basis, Vec<f64>) = if all_referenced {
        let signed = (0..n)
            .map(|k| values[k] - references[k].unwrap_or(f64::NAN))
            .collect();
        (Basis::Reference, signed)
    } else {
        let m = n.saturating_sub(1);
        let signed = (0..m).map(|k| values[k] - values[k + 1]).collect();
        (Basis::NextFiner, signed)
    };
    Errors {
        basis,
        dx: dx[..signed.len()].to_vec(),
        error: signed.iter().map(|v: &f64| v.abs()).collect(),
        signed,
    }
}

/// An order of convergence, or why there is none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Order {
    /// The order p (e ∝ dx^p; negative when the error grows with refinement).
    Observed(f64),
    /// An error is exactly zero: the metric is exact (or identical between levels) there.
    ZeroError,
    /// An error or a spacing is not finite (NaN, infinite), or the spacings are equal.
    Undefined,
    /// Fewer than two levels with a finite, non-zero error.
    TooFew,
}

impl fmt::Display for Order {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Order::Observed(p) => write!(f, "{p:.2}"),
            Order::ZeroError => write!(f, "— (zero error)"),
            Order::Undefined => write!(f, "— (not finite)"),
            Order::TooFew => write!(f, "— (fewer than 2 usable errors)"),
        }
    }
}

/// The observed order between errors `e0` at spacing `dx0` and `e1` at the finer `dx1`:
/// p = ln(e0/e1) / ln(dx0/dx1), which is ln(e0/e1) / ln R at a constant ratio R.
pub fn observed_order(e0: f64, e1: f64, dx0: f64, dx1: f64) -> Order {
    if !(e0.is_finite() && e1.is_finite() && dx0.is_finite() && dx1.is_finite()) {
        return Order::Undefined;
    }
    if e0 == 0.0 || e1 == 0.0 {
        return Order::ZeroError;
    }
    if dx0 <= 0.0 || dx1 <= 0.0 || dx0 == dx1 {
        return Order::Undefined;
    }
    Order::Observed((e0 / e1).ln() / (dx0 / dx1).ln())
}

/// The observed orders between successive levels: element k between levels k and k + 1.
pub fn successive_orders(e: &Errors) -> Vec<Order> {
    (1..e.error.len())
        .map(|k| observed_order(e.error[k - 1], e.error[k], e.dx[k - 1], e.dx[k]))
        .collect()
}

/// The least-squares order over all levels: the slope of ln e against ln dx, over the levels
/// with a finite, non-zero error and a finite, positive spacing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// The slope, or why there is none.
    pub order: Order,
    /// Levels used.
    pub used: usize,
    /// Levels left out (zero or not finite).
    pub skipped: usize,
}

/// See [`Fit`].
pub fn fitted_order(e: &Errors) -> Fit {
    let points: Vec<(f64, f64)> =
        e.dx.iter()
            .zip(&e.error)
            .filter(|(d, v)| d.is_finite() && **d > 0.0 && v.is_finite() && **v > 0.0)
            .map(|(d, v)| (d.ln(), v.ln()))
            .collect();
    let used = points.len();
    let skipped = e.error.len() - used;
    let order = if used < 2 {
        if used == 0 && e.error.contains(&0.0) {
            Order::ZeroError
        } else {
            Order::TooFew
        }
    } else {
        match crate::fit::slope(&points) {
            Some(p) => Order::Observed(p),
            None => Order::Undefined,
        }
    };
    Fit {
        order,
        used,
        skipped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DX: [f64; 3] = [0.4, 0.2, 0.1];

    fn p(o: Order) -> f64 {
        match o {
            Order::Observed(p) => p,
            _ => panic!("no order: {o:?}"),
        }
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn errors_4_1_quarter_are_second_order() {
        let e = Errors {
            basis: Basis::Reference,
            dx: DX.to_vec(),
            error: vec![4.0, 1.0, 0.25],
            signed: vec![4.0, 1.0, 0.25],
        };
        assert!(!e.changes_sign());
        let orders = successive_orders(&e);
        assert_eq!(orders.len(), 2);
        assert!(orders.iter().all(|o| close(p(*o), 2.0)), "{orders:?}");
        let fit = fitted_order(&e);
        assert!(close(p(fit.order), 2.0), "{fit:?}");
        assert_eq!((fit.used, fit.skipped), (3, 0));
        assert_eq!(format!("{}", orders[0]), "2.00");
    }

    #[test]
    fn errors_against_the_reference() {
        // v = 1 + 4 (dx/0.4)²: errors 4, 1, 0.25 against 1
        let v = [5.0, 2.0, 1.25];
        let e = errors(&DX, &v, &[Some(1.0); 3]);
        assert_eq!(e.basis, Basis::Reference);
        assert_eq!(e.error, vec![4.0, 1.0, 0.25]);
        assert_eq!(e.dx, DX.to_vec());
        assert!(!e.changes_sign());
        // a value below the reference counts by its distance
        let e = errors(&DX, &[-3.0, 0.0, 0.75], &[Some(1.0); 3]);
        assert_eq!(e.error, vec![4.0, 1.0, 0.25]);
        assert_eq!(e.signed, vec![-4.0, -1.0, -0.25]);
        assert!(!e.changes_sign());
        // values about the reference: the same errors, but oscillating
        let e = errors(&DX, &[5.0, 0.0, 1.25], &[Some(1.0); 3]);
        assert_eq!(e.error, vec![4.0, 1.0, 0.25]);
        assert!(e.changes_sign());
        // a zero or NaN error is no change of sign
        let e = errors(&DX, &[5.0, 1.0, f64::NAN], &[Some(1.0); 3]);
        assert!(!e.changes_sign());
    }

    #[test]
    fn no_reference_uses_successive_differences() {
        // v = 1 + dx²: differences 0.12, 0.03 at dx 0.4, 0.2 → p = 2
        let v: Vec<f64> = DX.iter().map(|d| 1.0 + d * d).collect();
        let e = errors(&DX, &v, &[None; 3]);
        assert_eq!(e.basis, Basis::NextFiner);
        assert_eq!(e.dx, vec![0.4, 0.2]);
        assert!(close(e.error[0], 0.12) && close(e.error[1], 0.03), "{e:?}");
        let orders = successive_orders(&e);
        assert_eq!(orders.len(), 1);
        assert!(close(p(orders[0]), 2.0));
        assert!(close(p(fitted_order(&e).order), 2.0));
        // one level without a reference is enough to fall back on the differences
        let e = errors(&DX, &v, &[Some(1.0), None, Some(1.0)]);
        assert_eq!(e.basis, Basis::NextFiner);
    }

    #[test]
    fn ratio_root_two_and_first_order() {
        let r = std::f64::consts::SQRT_2;
        let dx: Vec<f64> = (0..4).map(|k| 0.1 / r.powi(k)).collect();
        let error: Vec<f64> = dx.iter().map(|d| 3.0 * d).collect();
        let e = Errors {
            basis: Basis::Reference,
            signed: error.iter().map(|v| -v).collect(),
            error,
            dx,
        };
        assert!(!e.changes_sign());
        for o in successive_orders(&e) {
            assert!(close(p(o), 1.0), "{o:?}");
        }
        assert!(close(p(fitted_order(&e).order), 1.0));
    }

    #[test]
    fn least_squares_through_noisy_errors() {
        // ln e = 2 ln dx ± 0.1 alternating: the slope of the fit is that of the points
        let error: Vec<f64> = [0.4f64, 0.2, 0.1, 0.05]
            .iter()
            .zip([0.1, -0.1, 0.1, -0.1])
            .map(|(d, n)| (2.0 * d.ln() + n).exp())
            .collect();
        let e = Errors {
            basis: Basis::Reference,
            dx: vec![0.4, 0.2, 0.1, 0.05],
            signed: error.clone(),
            error,
        };
        // x − x̄ = (1.5, 0.5, −0.5, −1.5) ln 2, so the slope is
        // 2 + Σ(x − x̄) n / Σ(x − x̄)² = 2 + 0.2 ln 2 / (5 ln² 2)
        let expected = 2.0 + 0.04 / 2f64.ln();
        assert!(close(p(fitted_order(&e).order), expected), "{expected}");
        assert!(p(fitted_order(&e).order) != 2.0);
    }

    #[test]
    fn zero_and_nan_errors_are_reported_not_panicked_on() {
        assert_eq!(observed_order(0.0, 1.0, 0.2, 0.1), Order::ZeroError);
        assert_eq!(observed_order(1.0, 0.0, 0.2, 0.1), Order::ZeroError);
        assert_eq!(observed_order(f64::NAN, 1.0, 0.2, 0.1), Order::Undefined);
        assert_eq!(
            observed_order(1.0, f64::INFINITY, 0.2, 0.1),
            Order::Undefined
        );
        assert_eq!(observed_order(1.0, 0.5, 0.1, 0.1), Order::Undefined);
        assert_eq!(format!("{}", Order::ZeroError), "— (zero error)");
        // an exact metric: all errors zero
        let e = errors(&DX, &[0.0; 3], &[Some(0.0); 3]);
        assert_eq!(successive_orders(&e), vec![Order::ZeroError; 2]);
        let fit = fitted_order(&e);
        assert_eq!((fit.order, fit.used, fit.skipped), (Order::ZeroError, 0, 3));
        // a NaN level is left out of the fit, the rest still fitted
        let e = errors(&DX, &[5.0, f64::NAN, 1.25], &[Some(1.0); 3]);
        assert!(e.error[1].is_nan());
        assert_eq!(
            successive_orders(&e),
            vec![Order::Undefined, Order::Undefined]
        );
        let fit = fitted_order(&e);
        assert!(close(p(fit.order), 2.0), "{fit:?}");
        assert_eq!((fit.used, fit.skipped), (2, 1));
        // a NaN reference
        let e = errors(&DX, &[1.0; 3], &[Some(f64::NAN); 3]);
        assert!(e.error.iter().all(|v| v.is_nan()));
        assert_eq!(fitted_order(&e).order, Order::TooFew);
        // identical values without a reference: zero differences
        let e = errors(&DX, &[2.0; 3], &[None; 3]);
        assert_eq!(e.error, vec![0.0, 0.0]);
        assert_eq!(successive_orders(&e), vec![Order::ZeroError]);
        assert_eq!(fitted_order(&e).order, Order::ZeroError);
    }

    #[test]
    fn too_few_levels() {
        let e = errors(&[0.1], &[1.0], &[None]);
        assert!(e.error.is_empty() && e.dx.is_empty());
        assert!(successive_orders(&e).is_empty());
        assert_eq!(fitted_order(&e).order, Order::TooFew);
        let e = errors(&[], &[], &[]);
        assert_eq!(e.basis, Basis::NextFiner);
        assert_eq!(fitted_order(&e).order, Order::TooFew);
        let e = errors(&[0.2, 0.1], &[1.0, 2.0], &[Some(0.0); 2]);
        assert_eq!(successive_orders(&e), vec![Order::Observed(-1.0)]);
        let e = errors(&[0.2, 0.1], &[1.0, 2.0], &[None; 2]);
        assert_eq!(fitted_order(&e).order, Order::TooFew);
    }
}
