//! Tensor algebra over blocks of samples: the Kronecker products that build the pair products
//! of the normal equations and the contractions of the backward pass.

use super::blocks::{BLOCK, row, row_mut};

/// Tensor (Kronecker) product of factor blocks, mixed radix with the last factor fastest:
/// `dst[(i_1 .. i_n)] = prod_j factor_j[i_j]`, row by row over `len` samples.
pub(super) fn tensor_product(
    factors: &[(&[f64], usize)],
    len: usize,
    scratch_a: &mut [f64],
    scratch_b: &mut [f64],
    dst: &mut [f64],
) {
    let (f0, m0) = factors[0];
    if factors.len() == 1 {
        for r in 0..m0 {
            row_mut(dst, r, len).copy_from_slice(row(f0, r, len));
        }
        return;
    }
    // `src`: where the left operand is (None: the first factor itself, Some(0): a, Some(1): b).
    let mut src: Option<u8> = None;
    let mut rows = m0;
    let last = factors.len() - 1;
    for (fi, &(f, m)) in factors.iter().enumerate().skip(1) {
        let fin = fi == last;
        let (a, b) = (&mut *scratch_a, &mut *scratch_b);
        src = match (src, fin) {
            (None, true) => {
                kron_level(f0, rows, f, m, dst, len);
                None
            }
            (None, false) => {
                kron_level(f0, rows, f, m, a, len);
                Some(0)
            }
            (Some(0), true) => {
                kron_level(a, rows, f, m, dst, len);
                None
            }
            (Some(0), false) => {
                kron_level(a, rows, f, m, b, len);
                Some(1)
            }
            (Some(_), true) => {
                kron_level(b, rows, f, m, dst, len);
                None
            }
            (Some(_), false) => {
                kron_level(b, rows, f, m, a, len);
                Some(0)
            }
        };
        rows *= m;
    }
}

/// One level of [`tensor_product`]: `out[idx * m + mm] = left[idx] * f[mm]`.
#[inline]
fn kron_level(left: &[f64], rows: usize, f: &[f64], m: usize, out: &mut [f64], len: usize) {
    for idx in 0..rows {
        let s = row(left, idx, len);
        for mm in 0..m {
            let fr = row(f, mm, len);
            let o = row_mut(out, idx * m + mm, len);
            for ((o, s), f) in o.iter_mut().zip(s).zip(fr) {
                *o = s * f;
            }
        }
    }
}

/// Contract the middle index of a tensor of `outer x d x inner` rows with `factor` (`d` rows):
/// `dst[o, i] = sum_m src[o, m, i] factor[m]`.
#[allow(clippy::too_many_arguments)]
fn contract(
    src: &[f64],
    outer: usize,
    d: usize,
    inner: usize,
    factor: &[f64],
    dst: &mut [f64],
    len: usize,
) {
    for o in 0..outer {
        for i in 0..inner {
            let out = row_mut(dst, o * inner + i, len);
            let s0 = row(src, o * d * inner + i, len);
            let f0 = row(factor, 0, len);
            for ((o, s), f) in out.iter_mut().zip(s0).zip(f0) {
                *o = s * f;
            }
            for m in 1..d {
                let s = row(src, (o * d + m) * inner + i, len);
                let f = row(factor, m, len);
                for ((o, s), f) in out.iter_mut().zip(s).zip(f) {
                    *o += s * f;
                }
            }
        }
    }
}

/// Leave-one-out contractions of a tensor over `modes` (dimensions `dims[mode]`, mixed radix
/// with the last mode fastest): for every mode `j`, contract all other modes with their `nu`
/// rows and write the `dims[j]` resulting rows to `out` at rows `offs[j]..`.
///
/// Divide and conquer: contract the right half of the modes away and recurse on the left half,
/// then the other way round; each level uses two scratch buffers of `pool`.
#[allow(clippy::too_many_arguments)]
pub(super) fn loo_contract(
    src: &[f64],
    modes: &[usize],
    dims: &[usize],
    nu: &[f64],
    offs: &[usize],
    len: usize,
    pool: &mut [Vec<f64>],
    out: &mut [f64],
) {
    if modes.len() == 1 {
        let j = modes[0];
        for m in 0..dims[j] {
            row_mut(out, offs[j] + m, len).copy_from_slice(row(src, m, len));
        }
        return;
    }
    let half = modes.len() / 2;
    let (level, deeper) = pool.split_at_mut(2);
    let (buf_a, buf_b) = level.split_at_mut(1);
    let (buf_a, buf_b) = (&mut buf_a[0][..], &mut buf_b[0][..]);
    for (keep, drop) in [
        (&modes[..half], &modes[half..]),
        (&modes[half..], &modes[..half]),
    ] {
        // Contract the dropped modes, last first; `cur` lists the modes still present.
        let mut cur: Vec<usize> = modes.to_vec();
        let mut in_a: Option<bool> = None; // None: still `src`
        for &dm in drop.iter().rev() {
            let pos = cur.iter().position(|&c| c == dm).expect("mode present");
            let outer: usize = cur[..pos].iter().map(|&c| dims[c]).product();
            let inner: usize = cur[pos + 1..].iter().map(|&c| dims[c]).product();
            let d = dims[dm];
            let fac = &nu[offs[dm] * BLOCK..(offs[dm] + d) * BLOCK];
            match in_a {
                None => {
                    contract(src, outer, d, inner, fac, buf_a, len);
                    in_a = Some(true);
                }
                Some(true) => {
                    contract(buf_a, outer, d, inner, fac, buf_b, len);
                    in_a = Some(false);
                }
                Some(false) => {
                    contract(buf_b, outer, d, inner, fac, buf_a, len);
                    in_a = Some(true);
                }
            }
            cur.remove(pos);
        }
        let reduced: &[f64] = match in_a {
            Some(true) => buf_a,
            _ => buf_b,
        };
        loo_contract(reduced, keep, dims, nu, offs, len, deeper, out);
    }
}
