//! Hybrid learning (Jang 1993; MATLAB `anfis` behaviour).
//!
//! One epoch:
//! 1. Forward pass with the current premise parameters; least squares for the consequents on
//!    the normalised regressor `[wbar_1 x, wbar_1, wbar_2 x, wbar_2, ...]`, solved as the batch
//!    ridge normal equations `(A^T A + 1e-6 I) theta = A^T y` (identical to MATLAB's recursive
//!    LSE from `S = 1e6 I`, see [`crate::lse`]).
//! 2. Training error with the new consequents; its RMSE is recorded. At every new strict minimum
//!    a copy of all parameters is kept; the FIS returned is the minimum-error one.
//! 3. Backward pass: gradient `g` of the summed squared error w.r.t. all premise parameters over
//!    all data; `alpha <- alpha - ss * g / ||g||_2` (`ss` is a step *length*).
//! 4. Step size update ([`StepSizeController`]) from the error history including this epoch;
//!    the new step is used from the next epoch on.
//!
//! # Speed
//!
//! Samples are processed in blocks of 256, stored component-major inside a block, so every
//! inner loop runs over contiguous samples and vectorises (plain SSE2; no `unsafe`, no
//! target-feature flags). Per epoch:
//!
//! * MF values and derivatives: once per sample and MF, with branch-free `ln`/`exp`
//!   (`fastmath`), kept for the backward pass.
//! * Normal equations without an explicit `N x 80` regressor. With grid partition and product
//!   AND the normalised strengths factor per input, `wbar_k = prod_j nu_{j,d_j(k)}`, so
//!   `wbar_k wbar_l = prod_j nu_{j,d_j(k)} nu_{j,d_j(l)}` takes only `prod_j m_j (m_j + 1) / 2`
//!   distinct values (81 for 4 inputs x 2 MFs instead of 136 rule pairs) and `xt_i xt_j`
//!   (`xt = [x, 1]`) only `(n+1)(n+2)/2` (15). The `81 x 15` sums are computed as one matrix
//!   product per block, split as (pair products of the first inputs) x (pair products of the
//!   last inputs (x) `xt_i xt_j`), `27 x 45` here, which nalgebra hands to matrixmultiply
//!   (AVX2/AVX-512 kernels chosen at run time). `A^T A` (80 x 80) is then assembled by lookup
//!   and solved by Cholesky.
//! * Backward pass: the rule outputs contracted with `nu` over all inputs but one, for every
//!   input, by a divide-and-conquer leave-one-out contraction; `y` and `dy/dmu` follow from
//!   these (see `Trainer::backward`).
//!
//! 500 epochs on 5919 pairs (4 inputs x 2 MFs) take about 0.85 s on one core here
//! (`cargo bench -p anfis`).

use nalgebra::{DMatrix, DMatrixView};

use crate::data::TrainingData;
use crate::error::AnfisError;
use crate::fastmath;
use crate::fis::Anfis;
use crate::lse::MATLAB_RIDGE;
use crate::mf::BellMf;

/// Hybrid-learning options (MATLAB defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainOptions {
    /// Number of epochs (default 500, the paper's value; MATLAB's default is 10).
    pub epochs: usize,
    /// Initial step size (default 0.01).
    pub initial_step: f64,
    /// Step size decrease rate, in (0, 1) (default 0.9).
    pub step_decrease: f64,
    /// Step size increase rate, > 1 (default 1.1).
    pub step_increase: f64,
    /// Training stops once the RMSE is `<=` this (default 0 = no goal, run all epochs).
    pub error_goal: f64,
}

impl Default for TrainOptions {
    fn default() -> Self {
        Self {
            epochs: 500,
            initial_step: 0.01,
            step_decrease: 0.9,
            step_increase: 1.1,
            error_goal: 0.0,
        }
    }
}

impl TrainOptions {
    fn validate(&self) -> Result<(), AnfisError> {
        let bad = |m: &str| Err(AnfisError::InvalidOptions(m.to_owned()));
        if self.epochs == 0 {
            return bad("epochs must be >= 1");
        }
        if !(self.initial_step.is_finite() && self.initial_step > 0.0) {
            return bad("initial_step must be finite and > 0");
        }
        if !(self.step_decrease > 0.0 && self.step_decrease < 1.0) {
            return bad("step_decrease must be in (0, 1)");
        }
        if !(self.step_increase.is_finite() && self.step_increase > 1.0) {
            return bad("step_increase must be finite and > 1");
        }
        if !(self.error_goal.is_finite() && self.error_goal >= 0.0) {
            return bad("error_goal must be finite and >= 0");
        }
        Ok(())
    }
}

/// MATLAB's step-size rule.
///
/// With `e[i]` the RMSE of epoch `i` (0-based), after epoch `i`:
/// * decrease (`step *= decrease`) if `i - last_decrease >= 4` and the last five errors went
///   up, down, up, down: `e[i] < e[i-1] > e[i-2] < e[i-3] > e[i-4]`;
/// * otherwise increase (`step *= increase`) if `i - last_increase >= 4` and
///   `e[i] < e[i-1] < e[i-2] < e[i-3] < e[i-4]`.
///
/// Both counters start at 0. With a monotone error the first increase happens after epoch 5
/// (1-based; `i = 4`) to 0.011, then every 4 epochs: 0.0121 after epoch 9, 0.01331 after 13.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSizeController {
    step: f64,
    decrease: f64,
    increase: f64,
    last_decrease: usize,
    last_increase: usize,
}

impl StepSizeController {
    /// Start at `initial` with the given rates.
    pub fn new(initial: f64, decrease: f64, increase: f64) -> Self {
        Self {
            step: initial,
            decrease,
            increase,
            last_decrease: 0,
            last_increase: 0,
        }
    }

    /// The current step size.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Update after the epoch whose error is the last element of `errors` (the full history
    /// `e[0..=i]`); returns the new step size.
    pub fn update(&mut self, errors: &[f64]) -> f64 {
        let Some(i) = errors.len().checked_sub(1) else {
            return self.step;
        };
        if i < 4 {
            return self.step;
        }
        let e = |k: usize| errors[i - k];
        let up_down = e(0) < e(1) && e(1) > e(2) && e(2) < e(3) && e(3) > e(4);
        let monotone = e(0) < e(1) && e(1) < e(2) && e(2) < e(3) && e(3) < e(4);
        if up_down && i - self.last_decrease >= 4 {
            self.step *= self.decrease;
            self.last_decrease = i;
        } else if monotone && i - self.last_increase >= 4 {
            self.step *= self.increase;
            self.last_increase = i;
        }
        self.step
    }
}

/// Per-epoch training record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainingHistory {
    /// Training RMSE of each epoch (with that epoch's least-squares consequents).
    pub rmse: Vec<f64>,
    /// Step size used for the premise update of each epoch.
    pub step_size: Vec<f64>,
}

/// Result of [`Anfis::train`].
#[derive(Debug, Clone)]
pub struct TrainResult {
    /// The FIS with the minimum training RMSE over all epochs.
    pub fis: Anfis,
    /// RMSE and step size per epoch.
    pub history: TrainingHistory,
    /// 1-based epoch of the minimum.
    pub best_epoch: usize,
    /// The minimum RMSE (that of `fis` on the training data).
    pub best_rmse: f64,
    /// Whether training stopped early because the error goal was reached.
    pub reached_goal: bool,
}

/// Samples per block. Per-sample data are stored block by block, component-major inside a
/// block (`rows x BLOCK`), so every inner loop runs over contiguous samples and vectorises.
const BLOCK: usize = 256;

/// nalgebra only uses matrixmultiply above this size in every dimension; below it the
/// products are summed directly.
const GEMM_MIN: usize = 5;

/// `sum_i a[i] b[i]` with independent partial sums (vectorisable).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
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
fn multi_dot<const K: usize>(w: &[f64], rows: [&[f64]; K]) -> [f64; K] {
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

/// Row `i` (length `len`) of a `rows x BLOCK` block.
#[inline(always)]
fn row(buf: &[f64], i: usize, len: usize) -> &[f64] {
    &buf[i * BLOCK..i * BLOCK + len]
}

#[inline(always)]
fn row_mut(buf: &mut [f64], i: usize, len: usize) -> &mut [f64] {
    &mut buf[i * BLOCK..i * BLOCK + len]
}

/// Tensor (Kronecker) product of factor blocks, mixed radix with the last factor fastest:
/// `dst[(i_1 .. i_n)] = prod_j factor_j[i_j]`, row by row over `len` samples.
fn tensor_product(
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

/// `out[p] = th[n] + sum_i th[i] xs[i][p]` (one rule's output over a block), four inputs per
/// pass.
#[inline]
fn rule_output_row(th: &[f64], xs: &[f64], out: &mut [f64], len: usize) {
    let n = th.len() - 1;
    let out = &mut out[..len];
    out.fill(th[n]);
    let mut i = 0;
    while i + 4 <= n {
        let (c0, c1, c2, c3) = (th[i], th[i + 1], th[i + 2], th[i + 3]);
        let (x0, x1, x2, x3) = (
            row(xs, i, len),
            row(xs, i + 1, len),
            row(xs, i + 2, len),
            row(xs, i + 3, len),
        );
        for p in 0..len {
            out[p] += (c0 * x0[p] + c1 * x1[p]) + (c2 * x2[p] + c3 * x3[p]);
        }
        i += 4;
    }
    for (ii, &c) in th.iter().enumerate().take(n).skip(i) {
        for (o, x) in out.iter_mut().zip(row(xs, ii, len)) {
            *o += c * x;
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
fn loo_contract(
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

/// Precomputed structure and buffers of one training run.
pub(crate) struct Trainer {
    /// Number of inputs.
    n: usize,
    /// `n + 1`.
    p: usize,
    /// Rules.
    r: usize,
    /// Total MFs.
    t: usize,
    /// The pair-product tensor is split after this many inputs: `G` is `hl x (hr q)`.
    split: usize,
    /// Pair products over the inputs before the split.
    hl: usize,
    /// Pair products over the inputs after the split.
    hr: usize,
    /// Number of distinct `xt_i xt_j`.
    q: usize,
    /// Samples.
    nn: usize,
    /// Blocks.
    nb: usize,
    /// MF counts per input.
    mcount: Vec<usize>,
    /// Flat index of the first MF of each input.
    offs: Vec<usize>,
    /// Input of each flat MF index.
    mf_input: Vec<usize>,
    /// Per input, the (a, b) MF pairs with a <= b.
    pairs: Vec<Vec<(usize, usize)>>,
    /// `r x r` map rule pair -> product index.
    pair_map: Vec<usize>,
    /// `p x p` map -> packed index of `xt_i xt_j`.
    qidx: Vec<usize>,
    // Blocked data (block `k` holds `rows x BLOCK` values):
    /// Inputs, `n` rows.
    xs: Vec<f64>,
    /// `xt_i xt_j`, `q` rows.
    vq: Vec<f64>,
    /// `xt_i * target`, `p` rows.
    xy: Vec<f64>,
    /// Targets, 1 row.
    tg: Vec<f64>,
    // Blocked per-epoch values:
    /// `nu_{j,m}`, `t` rows.
    nu: Vec<f64>,
    /// `dmu/d(a,b,c)`, `3 t` rows.
    dn: Vec<f64>,
    /// `1 / s_j` (0 if no MF of input `j` fires), `n` rows.
    sinv: Vec<f64>,
    /// 1 if some rule fires, else 0; 1 row.
    alive: Vec<f64>,
    // Scratch, one block each:
    /// Two buffers per level of [`loo_contract`].
    pool: Vec<Vec<f64>>,
    /// `F_{j,m}`, `t` rows.
    fj: Vec<f64>,
    z: Vec<f64>,
    w: Vec<f64>,
    pp: Vec<f64>,
    sa: Vec<f64>,
    sb: Vec<f64>,
    tmp: Vec<f64>,
    /// `(hr q) x hl` accumulated sums (transposed `G`).
    g: DMatrix<f64>,
    /// `r x p` (row-major) `A^T y`.
    aty: DMatrix<f64>,
    /// `A^T y` is computed with the strengths split after this many inputs...
    asplit: usize,
    /// ... into `arows_l` products of the first inputs' MFs ...
    arows_l: usize,
    /// ... and `arows_r` of the last ones'.
    arows_r: usize,
    /// Consequents, rule-major.
    pub(crate) theta: Vec<f64>,
    /// Midpoint of the output range (no-firing output).
    fallback: f64,
}

impl Trainer {
    pub(crate) fn new(fis: &Anfis, data: &TrainingData<'_>) -> Result<Self, AnfisError> {
        let n = fis.n_inputs();
        if data.n_inputs() != n {
            return Err(AnfisError::InvalidData(format!(
                "data have {} inputs, the FIS has {n}",
                data.n_inputs()
            )));
        }
        let nn = data.len();
        let nb = nn.div_ceil(BLOCK);
        let p = n + 1;
        let r = fis.n_rules();
        let mcount = fis.mfs_per_input();
        let t = fis.n_mfs();
        let offs: Vec<usize> = mcount
            .iter()
            .scan(0, |o, &m| {
                let v = *o;
                *o += m;
                Some(v)
            })
            .collect();
        let ante: Vec<Vec<usize>> = (0..r).map(|k| fis.rule_antecedent(k)).collect();
        let pairs: Vec<Vec<(usize, usize)>> = mcount
            .iter()
            .map(|&m| (0..m).flat_map(|a| (a..m).map(move |b| (a, b))).collect())
            .collect();
        let hs: Vec<usize> = pairs.iter().map(Vec::len).collect();
        // Mixed radix strides, last input fastest.
        let mut strides = vec![1; n];
        for j in (0..n.saturating_sub(1)).rev() {
            strides[j] = strides[j + 1] * hs[j + 1];
        }
        let mut pair_map = vec![0; r * r];
        for k in 0..r {
            for l in 0..r {
                let mut idx = 0;
                for j in 0..n {
                    let (a, b) = (ante[k][j].min(ante[l][j]), ante[k][j].max(ante[l][j]));
                    let pi = pairs[j].iter().position(|&pr| pr == (a, b)).expect("pair");
                    idx += pi * strides[j];
                }
                pair_map[k * r + l] = idx;
            }
        }
        let q = p * (p + 1) / 2;
        let mut qidx = vec![0; p * p];
        let mut c = 0;
        for i in 0..p {
            for j in i..p {
                qidx[i * p + j] = c;
                qidx[j * p + i] = c;
                c += 1;
            }
        }
        let mut xs = vec![0.0; nb * n * BLOCK];
        let mut vq = vec![0.0; nb * q * BLOCK];
        let mut xy = vec![0.0; nb * p * BLOCK];
        let mut tg = vec![0.0; nb * BLOCK];
        let mut xt = vec![1.0; p];
        for s in 0..nn {
            let (b, o) = (s / BLOCK, s % BLOCK);
            xt[..n].copy_from_slice(data.row(s));
            let target = data.targets()[s];
            tg[b * BLOCK + o] = target;
            for i in 0..n {
                xs[(b * n + i) * BLOCK + o] = xt[i];
            }
            let mut c = 0;
            for i in 0..p {
                for j in i..p {
                    vq[(b * q + c) * BLOCK + o] = xt[i] * xt[j];
                    c += 1;
                }
                xy[(b * p + i) * BLOCK + o] = xt[i] * target;
            }
        }
        // Split the pair products so that the G product is as square as possible (best ratio
        // of multiply-adds to packed operands).
        let mut split = n;
        let mut best = 0.0;
        for sp in 1..=n {
            let hl: usize = hs[..sp].iter().product();
            let hrq: usize = hs[sp..].iter().product::<usize>() * q;
            let score = (hl * hrq) as f64 / (hl + hrq) as f64;
            if score > best {
                best = score;
                split = sp;
            }
        }
        let hl: usize = hs[..split].iter().product();
        let hr: usize = hs[split..].iter().product();
        // Same for A^T y: (MF products of the first inputs) x (the rest (x) xt y).
        let mut asplit = n;
        let mut best = 0.0;
        for sp in 0..=n {
            let l: usize = mcount[..sp].iter().product();
            let rp: usize = mcount[sp..].iter().product::<usize>() * p;
            let score = (l * rp) as f64 / (l + rp) as f64;
            if score > best {
                best = score;
                asplit = sp;
            }
        }
        let arows_l: usize = mcount[..asplit].iter().product();
        let arows_r: usize = mcount[asplit..].iter().product();
        let big = r.max(hl).max(hr * q).max(arows_l).max(arows_r * p).max(1);
        Ok(Self {
            n,
            p,
            r,
            t,
            split,
            hl,
            hr,
            q,
            nn,
            nb,
            pp: vec![0.0; hs.iter().sum::<usize>() * BLOCK],
            mf_input: mcount
                .iter()
                .enumerate()
                .flat_map(|(j, &m)| std::iter::repeat_n(j, m))
                .collect(),
            mcount,
            offs,
            pairs,
            pair_map,
            qidx,
            xs,
            vq,
            xy,
            tg,
            nu: vec![0.0; nb * t * BLOCK],
            dn: vec![0.0; nb * 3 * t * BLOCK],
            sinv: vec![0.0; nb * n * BLOCK],
            alive: vec![0.0; nb * BLOCK],
            pool: {
                let mut levels = 1;
                while (1 << (levels - 1)) < n {
                    levels += 1;
                }
                vec![vec![0.0; r * BLOCK]; 2 * levels]
            },
            fj: vec![0.0; t * BLOCK],
            z: vec![0.0; hl.max(arows_l) * BLOCK],
            w: vec![0.0; (hr * q).max(arows_r * p) * BLOCK],
            sa: vec![0.0; big * BLOCK],
            sb: vec![0.0; big * BLOCK],
            tmp: vec![0.0; 3 * BLOCK],
            g: DMatrix::zeros(hr * q, hl),
            aty: DMatrix::zeros(arows_r * p, arows_l),
            asplit,
            arows_l,
            arows_r,
            theta: vec![0.0; r * p],
            fallback: fis.no_firing_output(),
        })
    }

    fn block_len(&self, b: usize) -> usize {
        BLOCK.min(self.nn - b * BLOCK)
    }

    /// Evaluate all MFs and their derivatives, the normalised strengths and the LSE sums.
    pub(crate) fn forward(&mut self, alpha: &[f64]) {
        let (n, t, q, p) = (self.n, self.t, self.q, self.p);
        self.g.fill(0.0);
        self.aty.fill(0.0);
        for b in 0..self.nb {
            let len = self.block_len(b);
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
            let nu: &[f64] = nu;
            let factors: Vec<(&[f64], usize)> = self
                .mcount
                .iter()
                .zip(&self.offs)
                .map(|(&m, &o)| (&nu[o * BLOCK..(o + m) * BLOCK], m))
                .collect();
            // Distinct products wbar_k wbar_l, per input nu_a nu_b.
            let mut prow = 0;
            for (pr, &o) in self.pairs.iter().zip(&self.offs) {
                for &(a, bb) in pr {
                    let (ra, rb) = (row(nu, o + a, len), row(nu, o + bb, len));
                    for ((d, x), y) in row_mut(&mut self.pp, prow, len).iter_mut().zip(ra).zip(rb) {
                        *d = x * y;
                    }
                    prow += 1;
                }
            }
            let mut start = 0;
            let pfactors: Vec<(&[f64], usize)> = self
                .pairs
                .iter()
                .map(|pr| {
                    let s = &self.pp[start * BLOCK..(start + pr.len()) * BLOCK];
                    start += pr.len();
                    (s, pr.len())
                })
                .collect();
            // Left factor: products over the inputs before the split; right factor: products
            // over the inputs after it, times the xt_i xt_j. G += Left Right^T.
            let vq = &self.vq[b * q * BLOCK..(b + 1) * q * BLOCK];
            let (lf, rf) = pfactors.split_at(self.split);
            tensor_product(lf, len, &mut self.sa, &mut self.sb, &mut self.z);
            let mut rf = rf.to_vec();
            rf.push((vq, q));
            tensor_product(&rf, len, &mut self.sa, &mut self.sb, &mut self.w);
            let (hl, hrq) = (self.hl, self.hr * q);
            if hl > GEMM_MIN && hrq > GEMM_MIN && len > GEMM_MIN {
                // nalgebra hands this to matrixmultiply (run-time AVX2 / AVX-512 kernels).
                // G^T += W Z^T: the operand read across its sample-contiguous rows in
                // packing is the smaller one.
                let wc = DMatrixView::from_slice_with_strides(&self.w, hrq, len, BLOCK, 1);
                let zc = DMatrixView::from_slice_with_strides(&self.z, len, hl, 1, BLOCK);
                self.g.gemm(1.0, &wc, &zc, 1.0);
            } else {
                for i in 0..hl {
                    let zr = row(&self.z, i, len);
                    for j in 0..hrq {
                        self.g[(j, i)] += dot(zr, row(&self.w, j, len));
                    }
                }
            }
            // A^T y: sum_p wbar_k xt_i y with wbar = (nu products of the first inputs) (x)
            // (nu products of the last inputs), as (last (x) xy) first^T.
            let xy = &self.xy[b * p * BLOCK..(b + 1) * p * BLOCK];
            let (lf, rf) = factors.split_at(self.asplit);
            let (al, ar) = (self.arows_l, self.arows_r * p);
            if lf.is_empty() {
                self.z[..len].fill(1.0);
            } else {
                tensor_product(lf, len, &mut self.sa, &mut self.sb, &mut self.z);
            }
            let mut rf = rf.to_vec();
            rf.push((xy, p));
            tensor_product(&rf, len, &mut self.sa, &mut self.sb, &mut self.w);
            if al > GEMM_MIN && ar > GEMM_MIN && len > GEMM_MIN {
                let wc = DMatrixView::from_slice_with_strides(&self.w, ar, len, BLOCK, 1);
                let zc = DMatrixView::from_slice_with_strides(&self.z, len, al, 1, BLOCK);
                self.aty.gemm(1.0, &wc, &zc, 1.0);
            } else {
                for i in 0..al {
                    let zr = row(&self.z, i, len);
                    for j in 0..ar {
                        self.aty[(j, i)] += dot(zr, row(&self.w, j, len));
                    }
                }
            }
        }
    }

    /// The ridge normal matrix `A^T A + 1e-6 I` and `A^T y` from the accumulated sums.
    pub(crate) fn normal_equations(&self) -> (DMatrix<f64>, Vec<f64>) {
        let (r, p) = (self.r, self.p);
        let l = r * p;
        let mut m = DMatrix::zeros(l, l);
        for k in 0..r {
            for ll in 0..r {
                let hidx = self.pair_map[k * r + ll];
                let (gi, gj) = (hidx / self.hr, (hidx % self.hr) * self.q);
                for i in 0..p {
                    for j in 0..p {
                        m[(k * p + i, ll * p + j)] = self.g[(gj + self.qidx[i * p + j], gi)];
                    }
                }
            }
        }
        for i in 0..l {
            m[(i, i)] += MATLAB_RIDGE;
        }
        let mut rhs = vec![0.0; l];
        for k in 0..r {
            let (kl, kr) = (k / self.arows_r, k % self.arows_r);
            for i in 0..p {
                rhs[k * p + i] = self.aty[(kr * p + i, kl)];
            }
        }
        (m, rhs)
    }

    pub(crate) fn solve_consequents(&mut self, epoch: usize) -> Result<(), AnfisError> {
        let (m, rhs) = self.normal_equations();
        let chol = m
            .cholesky()
            .ok_or(AnfisError::LeastSquaresFailed { epoch })?;
        let sol = chol.solve(&nalgebra::DVector::from_vec(rhs));
        if sol.iter().any(|v| !v.is_finite()) {
            return Err(AnfisError::LeastSquaresFailed { epoch });
        }
        self.theta.copy_from_slice(sol.as_slice());
        Ok(())
    }

    /// Sum of squared errors with the current consequents and its premise gradient (`3 t`).
    ///
    /// With `F_{j,m} = sum_{k: d_j(k) = m} f_k prod_{i != j} nu_{i,d_i(k)}` (the rule outputs
    /// contracted with `nu` over every input but `j`): `y = sum_m nu_{j,m} F_{j,m}` for any `j`,
    /// and `dy/dmu_{j,m} = (F_{j,m} - y) / s_j` because `sum_m nu_{j,m} = 1`. The `F` of all
    /// inputs come from one leave-one-out contraction tree ([`loo_contract`]).
    pub(crate) fn backward(&mut self, grad: &mut [f64]) -> f64 {
        let (n, p, r, t) = (self.n, self.p, self.r, self.t);
        grad.fill(0.0);
        let mut sse = 0.0;
        let modes: Vec<usize> = (0..n).collect();
        for b in 0..self.nb {
            let len = self.block_len(b);
            let xs = &self.xs[b * n * BLOCK..(b + 1) * n * BLOCK];
            let nu = &self.nu[b * t * BLOCK..(b + 1) * t * BLOCK];
            let dn = &self.dn[b * 3 * t * BLOCK..(b + 1) * 3 * t * BLOCK];
            let alive = &self.alive[b * BLOCK..b * BLOCK + len];
            let tg = &self.tg[b * BLOCK..b * BLOCK + len];
            // Rule outputs f_k = theta_k . [x, 1] into sa.
            let f = &mut self.sa;
            for k in 0..r {
                let th = &self.theta[k * p..(k + 1) * p];
                rule_output_row(th, xs, row_mut(f, k, len), len);
            }
            // F_{j,m} for every input, into fj (t rows).
            loo_contract(
                &self.sa,
                &modes,
                &self.mcount,
                nu,
                &self.offs,
                len,
                &mut self.pool,
                &mut self.fj,
            );
            let fj: &[f64] = &self.fj;
            let (yv, rest) = self.tmp.split_at_mut(BLOCK);
            let (ev, cev) = rest.split_at_mut(BLOCK);
            let (yv, ev, cev) = (&mut yv[..len], &mut ev[..len], &mut cev[..len]);
            // y from input 0: sum_m nu_{0,m} F_{0,m}.
            yv.fill(0.0);
            for m in 0..self.mcount[0] {
                for ((y, a), c) in yv.iter_mut().zip(row(nu, m, len)).zip(row(fj, m, len)) {
                    *y += a * c;
                }
            }
            for (((y, e), al), tv) in yv.iter_mut().zip(ev.iter_mut()).zip(alive).zip(tg) {
                if *al == 0.0 {
                    *y = self.fallback;
                }
                *e = *y - tv;
            }
            sse += dot(ev, ev);
            let sinv = &self.sinv[b * n * BLOCK..(b + 1) * n * BLOCK];
            for u in 0..t {
                let inv = row(sinv, self.mf_input[u], len);
                for ((((c, e), fv), y), s) in cev
                    .iter_mut()
                    .zip(ev.iter())
                    .zip(row(fj, u, len))
                    .zip(yv.iter())
                    .zip(inv)
                {
                    *c = 2.0 * e * (fv - y) * s;
                }
                let d = multi_dot(
                    cev,
                    [
                        row(dn, 3 * u, len),
                        row(dn, 3 * u + 1, len),
                        row(dn, 3 * u + 2, len),
                    ],
                );
                for (g, v) in grad[3 * u..3 * u + 3].iter_mut().zip(d) {
                    *g += v;
                }
            }
        }
        sse
    }
}

impl Anfis {
    /// Hybrid learning without progress reporting. See [`Anfis::train_with_progress`].
    pub fn train(
        &self,
        data: &TrainingData<'_>,
        options: &TrainOptions,
    ) -> Result<TrainResult, AnfisError> {
        self.train_with_progress(data, options, |_, _, _| {})
    }

    /// Hybrid learning starting from `self` (usually [`Anfis::grid_init`]); `self` is not
    /// changed.
    ///
    /// `progress(epoch, rmse, step)` is called after every epoch (1-based epoch, its RMSE, the
    /// step size used in it), e.g. to draw a progress bar.
    ///
    /// Returns the minimum-RMSE FIS (premise parameters of that epoch with the consequents
    /// fitted in it) and the history. The premise update after the last epoch is never
    /// evaluated, so the returned FIS is always one whose error was measured. Premise
    /// parameters are not constrained (as in MATLAB): in pathological cases a width could
    /// become `<= 0`, which [`Anfis::from_json`] would then reject.
    ///
    /// # Errors
    /// Invalid options, data not matching the FIS, or a numerical failure (non-finite error or
    /// gradient, failed Cholesky — not expected with finite data).
    pub fn train_with_progress<F: FnMut(usize, f64, f64)>(
        &self,
        data: &TrainingData<'_>,
        options: &TrainOptions,
        mut progress: F,
    ) -> Result<TrainResult, AnfisError> {
        options.validate()?;
        let mut tr = Trainer::new(self, data)?;
        let mut alpha = self.premise_params();
        let mut grad = vec![0.0; alpha.len()];
        let mut ctrl = StepSizeController::new(
            options.initial_step,
            options.step_decrease,
            options.step_increase,
        );
        let mut history = TrainingHistory::default();
        let mut best_alpha = alpha.clone();
        let mut best_theta = self.consequents.clone();
        let mut best_rmse = f64::INFINITY;
        let mut best_epoch = 0;
        let mut reached_goal = false;
        let nn = data.len() as f64;
        for epoch in 1..=options.epochs {
            tr.forward(&alpha);
            tr.solve_consequents(epoch)?;
            let sse = tr.backward(&mut grad);
            let rmse = (sse / nn).sqrt();
            if !rmse.is_finite() {
                return Err(AnfisError::NumericalFailure {
                    epoch,
                    what: "training error",
                });
            }
            let step = ctrl.step();
            history.rmse.push(rmse);
            history.step_size.push(step);
            if rmse < best_rmse {
                best_rmse = rmse;
                best_epoch = epoch;
                best_alpha.copy_from_slice(&alpha);
                best_theta.copy_from_slice(&tr.theta);
            }
            progress(epoch, rmse, step);
            if options.error_goal > 0.0 && rmse <= options.error_goal {
                reached_goal = true;
                break;
            }
            let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            if !norm.is_finite() {
                return Err(AnfisError::NumericalFailure {
                    epoch,
                    what: "premise gradient",
                });
            }
            if norm > 0.0 {
                let k = step / norm;
                for (a, g) in alpha.iter_mut().zip(&grad) {
                    *a -= k * g;
                }
            }
            ctrl.update(&history.rmse);
        }
        let mut fis = self.clone();
        fis.set_premise_unchecked(&best_alpha);
        fis.consequents = best_theta;
        Ok(TrainResult {
            fis,
            history,
            best_epoch,
            best_rmse,
            reached_goal,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lse::ridge_least_squares;

    fn toy(n_inputs: usize, rows: usize) -> (Vec<f64>, Vec<f64>) {
        let mut state = 0x1234_5678_9abc_def0_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut x = Vec::new();
        let mut y = Vec::new();
        for _ in 0..rows {
            let row: Vec<f64> = (0..n_inputs).map(|_| 4.0 * next() - 2.0).collect();
            y.push(
                row.iter()
                    .enumerate()
                    .map(|(i, v)| (v * (i + 1) as f64).sin())
                    .sum(),
            );
            x.extend(row);
        }
        (x, y)
    }

    fn perturbed(fis: &Anfis) -> Anfis {
        let mut f = fis.clone();
        let a: Vec<f64> = f
            .premise_params()
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.05 * ((i as f64) * 1.7).sin())
            .collect();
        f.set_premise_params(&a).unwrap();
        f
    }

    #[test]
    fn normal_equations_match_materialised_regressor() {
        for (n, mfs) in [
            (4, vec![2, 2, 2, 2]),
            (2, vec![3, 2]),
            (1, vec![4]),
            (3, vec![2, 3, 2]),
        ] {
            let (x, y) = toy(n, 300);
            let data = TrainingData::new(&x, &y, n).unwrap();
            let fis = perturbed(&Anfis::grid_init_with(&data, &mfs).unwrap());
            let mut tr = Trainer::new(&fis, &data).unwrap();
            tr.forward(&fis.premise_params());
            let (m, rhs) = tr.normal_equations();
            let l = fis.n_consequent_params();
            let a: Vec<f64> = x.chunks(n).flat_map(|r| fis.regressor(r)).collect();
            let am = DMatrix::from_row_slice(y.len(), l, &a);
            let mut ata = am.tr_mul(&am);
            for i in 0..l {
                ata[(i, i)] += MATLAB_RIDGE;
            }
            let aty = am.tr_mul(&nalgebra::DVector::from_column_slice(&y));
            let scale = ata.amax();
            assert!(
                (&m - &ata).amax() <= 1e-12 * scale,
                "normal matrix, n = {n}"
            );
            for (u, v) in rhs.iter().zip(aty.iter()) {
                assert!((u - v).abs() <= 1e-12 * (1.0 + v.abs()));
            }
            tr.solve_consequents(1).unwrap();
            let direct = ridge_least_squares(&a, &y, l, MATLAB_RIDGE).unwrap();
            for (u, v) in tr.theta.iter().zip(&direct) {
                assert!((u - v).abs() <= 1e-7 * (1.0 + v.abs()), "{u} vs {v}");
            }
        }
    }

    #[test]
    fn batch_gradient_matches_reference() {
        for (n, mfs) in [
            (4, vec![2, 2, 2, 2]),
            (2, vec![3, 2]),
            (3, vec![2, 3, 2]),
            (1, vec![3]),
            (5, vec![2, 2, 2, 2, 2]),
        ] {
            let (x, y) = toy(n, 200);
            let data = TrainingData::new(&x, &y, n).unwrap();
            let mut fis = perturbed(&Anfis::grid_init_with(&data, &mfs).unwrap());
            let theta: Vec<f64> = (0..fis.n_consequent_params())
                .map(|i| ((i as f64) * 0.37).cos())
                .collect();
            fis.set_consequents(&theta).unwrap();
            let mut tr = Trainer::new(&fis, &data).unwrap();
            tr.forward(&fis.premise_params());
            tr.theta.copy_from_slice(&theta);
            let mut g = vec![0.0; fis.n_premise_params()];
            let sse = tr.backward(&mut g);
            let mut g_ref = vec![0.0; g.len()];
            let mut sse_ref = 0.0;
            for (row, t) in x.chunks(n).zip(&y) {
                let (out, dy) = fis.eval_with_premise_gradient(row);
                let e = out - t;
                sse_ref += e * e;
                for (gr, d) in g_ref.iter_mut().zip(&dy) {
                    *gr += 2.0 * e * d;
                }
            }
            assert!((sse - sse_ref).abs() <= 1e-10 * sse_ref);
            let gmax = g_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in g.iter().zip(&g_ref) {
                assert!((a - b).abs() <= 1e-10 * gmax, "{a} vs {b}");
            }
        }
    }
}
