//! The MF values and derivatives of the forward pass.

use crate::fastmath;
use crate::mf::BellMf;

/// Bell MF values and derivatives for a run of samples, as [`BellMf::eval_with_derivatives`]
/// (same formulas and conventions: everything 0 but `mu = 1` at `x = c`, derivatives 0 where
/// `t2` overflows), written as simple loops that vectorise. `s` and `lg` are scratch rows.
///
/// `t1^2` is clamped to `[MIN_POSITIVE, MAX]` before the logarithm, so `t2 = (t1^2)^b` is never
/// exactly 0 for `x != c` (at worst ~1e-308 instead of a subnormal), which changes nothing
/// measurable.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn bell_kernel(
    x: &[f64],
    mf: BellMf,
    mu: &mut [f64],
    da: &mut [f64],
    db: &mut [f64],
    dc: &mut [f64],
    s: &mut [f64],
    lg: &mut [f64],
) {
    let n = x.len();
    let (mu, da, db, dc) = (&mut mu[..n], &mut da[..n], &mut db[..n], &mut dc[..n]);
    let (s, lg) = (&mut s[..n], &mut lg[..n]);
    let BellMf { a, b, c } = mf;
    let inv_a = 1.0 / a;
    let two_b = 2.0 * b;
    let two_b_over_a = two_b / a;
    for i in 0..n {
        let t1 = (x[i] - c) * inv_a;
        s[i] = (t1 * t1).clamp(f64::MIN_POSITIVE, f64::MAX);
    }
    for i in 0..n {
        lg[i] = fastmath::ln_normal(s[i]);
    }
    for i in 0..n {
        s[i] = fastmath::exp_clamped(b * lg[i]);
    }
    for i in 0..n {
        let d = x[i] - c;
        let t2 = s[i];
        let m = 1.0 / (1.0 + t2);
        let q = if t2 < f64::INFINITY { t2 * m * m } else { 0.0 };
        let rd = 1.0 / d;
        let zero = d == 0.0;
        mu[i] = if zero { 1.0 } else { m };
        da[i] = if zero { 0.0 } else { q * two_b_over_a };
        db[i] = if zero { 0.0 } else { -lg[i] * q };
        dc[i] = if zero { 0.0 } else { two_b * q * rd };
    }
}
