//! The block layout of per-sample data and the dot products over it.

/// Samples per block. Per-sample data are stored block by block, component-major inside a
/// block (`rows x BLOCK`), so every inner loop runs over contiguous samples and vectorises.
pub(super) const BLOCK: usize = 256;

/// nalgebra only uses matrixmultiply above this size in every dimension; below it the
/// products are summed directly.
pub(super) const GEMM_MIN: usize = 5;

/// Row `i` (length `len`) of a `rows x BLOCK` block.
#[inline(always)]
pub(super) fn row(buf: &[f64], i: usize, len: usize) -> &[f64] {
    &buf[i * BLOCK..i * BLOCK + len]
}

#[inline(always)]
pub(super) fn row_mut(buf: &mut [f64], i: usize, len: usize) -> &mut [f64] {
    &mut buf[i * BLOCK..i * BLOCK + len]
}

/// `sum_i a[i] b[i]` with independent partial sums (vectorisable).
#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 8];
    let ca = a.chunks_exact(8);
    let cb = b.chunks_exact(8);
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for i in 0..8 {
            acc[i] += x[i] * y[i];
        }
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// `K` dot products of `w` with `rows[k]` in one pass over `w` (vectorisable).
#[inline]
pub(super) fn multi_dot<const K: usize>(w: &[f64], rows: [&[f64]; K]) -> [f64; K] {
    let n = w.len();
    let full = n / 4 * 4;
    let rows: [&[f64]; K] = rows.map(|r| &r[..n]);
    let mut acc = [[0.0; 4]; K];
    for (c, wc) in w[..full].chunks_exact(4).enumerate() {
        for k in 0..K {
            let rc: &[f64] = &rows[k][4 * c..4 * c + 4];
            for l in 0..4 {
                acc[k][l] += wc[l] * rc[l];
            }
        }
    }
    let mut out = [0.0; K];
    for k in 0..K {
        let mut t = (acc[k][0] + acc[k][2]) + (acc[k][1] + acc[k][3]);
        for (a, b) in w[full..].iter().zip(&rows[k][full..]) {
            t += a * b;
        }
        out[k] = t;
    }
    out
}
