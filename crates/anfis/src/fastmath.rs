//! Branch-free `ln` and `exp` for the trainer's inner loops.
//!
//! libm's `log`/`exp` are accurate but opaque calls, which keeps the compiler from vectorising
//! the per-sample MF loop. These are plain arithmetic and bit operations without branches or
//! special-value handling (the caller clamps), so loops over samples vectorise. Both are the
//! textbook reductions, written here:
//!
//! * `ln(x)`: `x = 2^k m`, `m` in `[sqrt(1/2), sqrt(2))` (found by offsetting the high word so
//!   that mantissas above `sqrt(2)` carry into the exponent), `f = m - 1`, `s = f / (2 + f)`,
//!   `ln(1 + f) = f - f^2/2 + s (f^2/2 + R(s^2))`, `R(z) = sum_{i>=1} 2 z^i / (2i + 1)`
//!   (Taylor coefficients, 10 terms since `s^2 <= 0.0295`, Estrin evaluation);
//! * `exp(x)`: `x = k ln2 + r`, `|r| <= ln2 / 2`, `exp(r)` by its Taylor series to degree 13
//!   (Estrin), times `2^(k-1)` built from bits, times 2.

/// `ln 2` with the low 32 mantissa bits cleared, so `k * LN2_HI` is exact for `|k| < 2^20`.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_0000_0000);
/// `ln 2 - LN2_HI`, rounded from the exact value (not from `LN_2 - LN2_HI`, which would carry
/// the rounding error of `LN_2`).
const LN2_LO: f64 = 4.749_325_039_031_672_6e-7;
/// `1.5 * 2^52`: adding it rounds to an integer held in the low mantissa bits.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
/// `2^52`, whose bit pattern ORed with a small integer `E` reads as `2^52 + E`.
const TWO52: f64 = 4_503_599_627_370_496.0;

/// Natural logarithm of a positive, normal, finite `x` (no special-value handling: callers
/// clamp to `[f64::MIN_POSITIVE, f64::MAX]`). About 1 ulp.
#[inline(always)]
pub(crate) fn ln_normal(x: f64) -> f64 {
    const SQRT_HALF_HI: u64 = 0x3fe6_a09e;
    const ONE_HI: u64 = 0x3ff0_0000;
    let ib = x.to_bits().wrapping_add((ONE_HI - SQRT_HALF_HI) << 32);
    let k = f64::from_bits(TWO52.to_bits() | (ib >> 52)) - (TWO52 + 1023.0);
    let m = f64::from_bits((ib & 0x000f_ffff_ffff_ffff).wrapping_add(SQRT_HALF_HI << 32));
    let f = m - 1.0;
    let hfsq = 0.5 * f * f;
    let s = f / (2.0 + f);
    let z = s * s;
    let z2 = z * z;
    let z4 = z2 * z2;
    const C: [f64; 10] = [
        2.0 / 3.0,
        2.0 / 5.0,
        2.0 / 7.0,
        2.0 / 9.0,
        2.0 / 11.0,
        2.0 / 13.0,
        2.0 / 15.0,
        2.0 / 17.0,
        2.0 / 19.0,
        2.0 / 21.0,
    ];
    let p01 = C[0] + C[1] * z;
    let p23 = C[2] + C[3] * z;
    let p45 = C[4] + C[5] * z;
    let p67 = C[6] + C[7] * z;
    let p89 = C[8] + C[9] * z;
    let p = (p01 + p23 * z2) + (p45 + p67 * z2) * z4 + p89 * (z4 * z4);
    let r = z * p;
    k * LN2_HI + ((f - (hfsq - s * (hfsq + r))) + k * LN2_LO)
}

/// Exponential with the argument clamped to `[-708, 709.79]`: `inf` above ~709.78 (through
/// overflow of the final scaling), `exp(-708)` (normal, ~3.3e-308) for anything below -708, NaN
/// is not handled. About 1 ulp inside the range.
#[inline(always)]
pub(crate) fn exp_clamped(x: f64) -> f64 {
    let xc = x.clamp(-708.0, 709.79);
    let t = xc * std::f64::consts::LOG2_E + ROUND_MAGIC;
    let k = t - ROUND_MAGIC;
    let r = (xc - k * LN2_HI) - k * LN2_LO;
    let r2 = r * r;
    let r4 = r2 * r2;
    const C: [f64; 14] = [
        1.0,
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
        1.0 / 362880.0,
        1.0 / 3628800.0,
        1.0 / 39916800.0,
        1.0 / 479001600.0,
        1.0 / 6227020800.0,
    ];
    let q0 = C[0] + C[1] * r;
    let q1 = C[2] + C[3] * r;
    let q2 = C[4] + C[5] * r;
    let q3 = C[6] + C[7] * r;
    let q4 = C[8] + C[9] * r;
    let q5 = C[10] + C[11] * r;
    let q6 = C[12] + C[13] * r;
    let p = ((q0 + q1 * r2) + (q2 + q3 * r2) * r4) + ((q4 + q5 * r2) + q6 * r4) * (r4 * r4);
    let scale = f64::from_bits(
        t.to_bits()
            .wrapping_sub(ROUND_MAGIC.to_bits())
            .wrapping_add(1022)
            << 52,
    );
    (p * 2.0) * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        if a == b { 0.0 } else { ((a - b) / b).abs() }
    }

    #[test]
    fn ln_matches_std() {
        let mut worst: f64 = 0.0;
        let mut x: f64 = f64::MIN_POSITIVE;
        while x < 1e300 {
            for m in [
                1.0,
                1.0 + 1e-12,
                1.1,
                1.414,
                1.4143,
                1.9,
                0.707,
                0.7072,
                0.999_999,
            ] {
                let v = x * m;
                if v < f64::MIN_POSITIVE {
                    continue;
                }
                let e = if v.ln().abs() < 1e-3 {
                    (ln_normal(v) - v.ln()).abs()
                } else {
                    rel(ln_normal(v), v.ln())
                };
                worst = worst.max(e);
            }
            x *= 1.37;
        }
        assert!(worst < 1e-15, "worst {worst}");
        assert_eq!(ln_normal(1.0), 0.0);
        assert!(rel(ln_normal(f64::MAX), f64::MAX.ln()) < 1e-15);
        assert!(rel(ln_normal(f64::MIN_POSITIVE), f64::MIN_POSITIVE.ln()) < 1e-15);
    }

    #[test]
    fn exp_matches_std() {
        let mut worst: f64 = 0.0;
        let mut x = -707.9;
        while x < 709.7 {
            worst = worst.max(rel(exp_clamped(x), x.exp()));
            x += 0.0137;
        }
        for x in [0.0, 1e-300, -1e-20, 0.5, -0.5, 1.0, 0.346, 0.347, 709.78] {
            worst = worst.max(rel(exp_clamped(x), x.exp()));
        }
        assert!(worst < 1e-15, "worst {worst}");
        assert_eq!(exp_clamped(0.0), 1.0);
        assert_eq!(exp_clamped(709.8), f64::INFINITY);
        assert_eq!(exp_clamped(1e300), f64::INFINITY);
        assert_eq!(exp_clamped(f64::INFINITY), f64::INFINITY);
        assert!(rel(exp_clamped(-1e300), (-708.0f64).exp()) < 1e-15);
        assert!(rel(exp_clamped(f64::NEG_INFINITY), (-708.0f64).exp()) < 1e-15);
    }
}
