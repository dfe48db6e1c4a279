//! Complete elliptic integrals K(m), E(m) and the Jacobi elliptic function cn(u | m), by the
//! arithmetic–geometric mean (Abramowitz & Stegun 1964, §17.6 and §16.4), for the cnoidal
//! wave of [`super::goring1978`]. The functions take the complementary parameter
//! m₁ = 1 − m (m = k²), which a long cnoidal wave needs to full precision (m₁ ≪ 1).

use std::f64::consts::FRAC_PI_2;

const MAX_ITER: usize = 60;

/// K(m) and E(m), the complete elliptic integrals of the first and second kind (A&S 17.6),
/// for m = 1 − `m1`.
pub fn complete_ke(m1: f64) -> (f64, f64) {
    let mut a = 1.0f64;
    let mut b = m1.sqrt();
    let mut c = (1.0 - m1).sqrt();
    // E = K (1 − Σ_{n≥0} 2^{n−1} c_n²)
    let mut sum = 0.5 * c * c;
    let mut pow = 0.5;
    for _ in 0..MAX_ITER {
        if c.abs() < 1e-16 * a {
            break;
        }
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        c = 0.5 * (a - b);
        a = an;
        b = bn;
        pow *= 2.0;
        sum += pow * c * c;
    }
    let k = FRAC_PI_2 / a;
    (k, k * (1.0 - sum))
}

/// cn(u | m), m = 1 − `m1`, by the descending Landen (AGM) scheme of A&S 16.4.
pub fn cn(u: f64, m1: f64) -> f64 {
    if 1.0 - m1 < 1e-14 {
        return u.cos();
    }
    let mut a = [0.0f64; MAX_ITER + 1];
    let mut c = [0.0f64; MAX_ITER + 1];
    a[0] = 1.0;
    let mut b = m1.sqrt();
    c[0] = (1.0 - m1).sqrt();
    let mut n = 0;
    while n < MAX_ITER && c[n].abs() > 1e-16 {
        a[n + 1] = 0.5 * (a[n] + b);
        c[n + 1] = 0.5 * (a[n] - b);
        b = (a[n] * b).sqrt();
        n += 1;
    }
    let mut phi = (1u64 << n) as f64 * a[n] * u;
    for k in (1..=n).rev() {
        phi = 0.5 * (phi + (c[k] / a[k] * phi.sin()).asin());
    }
    phi.cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn known_values() {
        // K(0) = E(0) = π/2; K(0.5) = 1.854074677, E(0.5) = 1.350643881 (A&S table 17.1)
        let (k, e) = complete_ke(1.0);
        assert_relative_eq!(k, FRAC_PI_2, epsilon = 1e-14);
        assert_relative_eq!(e, FRAC_PI_2, epsilon = 1e-14);
        let (k, e) = complete_ke(0.5);
        assert_relative_eq!(k, 1.854_074_677_301_372, epsilon = 1e-12);
        assert_relative_eq!(e, 1.350_643_881_047_675, epsilon = 1e-12);
        // near m = 1: K = ln(4/√m₁) + (m₁/4)(ln(4/√m₁) − 1) + O(m₁²) (A&S 17.3.26)
        let m1 = 1e-10;
        let (k, e) = complete_ke(m1);
        let l = (4.0 / m1.sqrt()).ln();
        assert_relative_eq!(k, l + 0.25 * m1 * (l - 1.0), max_relative = 1e-13);
        assert_relative_eq!(e, 1.0, epsilon = 1e-8);
    }

    #[test]
    fn cn_limits_and_period() {
        assert_relative_eq!(cn(0.7, 1.0), 0.7f64.cos(), epsilon = 1e-14);
        // m → 1: cn → sech
        assert_relative_eq!(cn(0.7, 1e-15), 1.0 / 0.7f64.cosh(), epsilon = 1e-7);
        // cn(K) = 0, cn(2K) = −1, period 4K
        for m1 in [0.7, 0.1, 1e-6] {
            let (k, _) = complete_ke(m1);
            assert!(cn(k, m1).abs() < 1e-10, "m1 = {m1}");
            assert_relative_eq!(cn(2.0 * k, m1), -1.0, epsilon = 1e-10);
            assert_relative_eq!(cn(4.0 * k + 0.3, m1), cn(0.3, m1), epsilon = 1e-9);
        }
        // cn(0.5 | 0.5) = cos φ with F(φ | 0.5) = 0.5, by quadrature: 0.88226639489044
        assert_relative_eq!(cn(0.5, 0.5), 0.882_266_394_890_44, epsilon = 1e-12);
    }
}
