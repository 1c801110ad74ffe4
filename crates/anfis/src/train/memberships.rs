//! The first half of the forward pass: MF values and derivatives and the normalised strengths,
//! kept per block for the least squares and the backward pass.

use super::blocks::{BLOCK, row, row_mut};
use super::trainer::Trainer;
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
fn bell_kernel(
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
impl Trainer {
    /// Block `b` (`len` samples) with premise parameters `alpha`: `mu` normalised per input
    /// into `nu`, the unscaled derivatives into `dn`, `1 / s_j` into `sinv`, and `alive`.
    pub(super) fn evaluate_memberships(&mut self, b: usize, len: usize, alpha: &[f64]) {
        let (n, t) = (self.n, self.t);
        let xs = &self.xs[b * n * BLOCK..(b + 1) * n * BLOCK];
        let nu = &mut self.nu[b * t * BLOCK..(b + 1) * t * BLOCK];
        let dn = &mut self.dn[b * 3 * t * BLOCK..(b + 1) * 3 * t * BLOCK];
        let alive = &mut self.alive[b * BLOCK..(b + 1) * BLOCK];
        alive.fill(0.0);
        alive[..len].fill(1.0);
        for (j, (&m, &o)) in self.mcount.iter().zip(&self.offs).enumerate() {
            let x = row(xs, j, len);
            for k in o..o + m {
                let mf = BellMf::new(alpha[3 * k], alpha[3 * k + 1], alpha[3 * k + 2]);
                let (da, rest) = dn[3 * k * BLOCK..(3 * k + 3) * BLOCK].split_at_mut(BLOCK);
                let (db, dc) = rest.split_at_mut(BLOCK);
                let (s, rest) = self.tmp.split_at_mut(BLOCK);
                let lg = &mut rest[..BLOCK];
                bell_kernel(x, mf, row_mut(nu, k, len), da, db, dc, s, lg);
            }
            // Normalise input j: nu = mu / s_j; 1 / s_j is kept for the backward pass
            // (dn holds dmu unscaled).
            let inv = &mut self.sinv[(b * n + j) * BLOCK..(b * n + j) * BLOCK + len];
            inv.copy_from_slice(row(nu, o, len));
            for k in o + 1..o + m {
                for (s, v) in inv.iter_mut().zip(row(nu, k, len)) {
                    *s += v;
                }
            }
            for (s, al) in inv.iter_mut().zip(alive.iter_mut()) {
                let pos = *s > 0.0;
                *s = if pos { 1.0 / *s } else { 0.0 };
                *al = if pos { *al } else { 0.0 };
            }
            for k in o..o + m {
                for (v, s) in row_mut(nu, k, len).iter_mut().zip(inv.iter()) {
                    *v *= s;
                }
            }
        }
    }
}
