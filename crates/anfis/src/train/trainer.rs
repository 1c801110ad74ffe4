//! The trainer's construction: everything about one training run that does not change from
//! epoch to epoch (the index maps of the distinct products, the data in blocks, how the two
//! matrix products are split) and the buffers the passes reuse.

use std::ops::RangeInclusive;

use nalgebra::DMatrix;

use super::blocks::BLOCK;
use crate::data::TrainingData;
use crate::error::AnfisError;
use crate::fis::Anfis;

/// Precomputed structure and buffers of one training run.
pub(super) struct Trainer {
    /// Number of inputs.
    pub(super) n: usize,
    /// `n + 1`.
    pub(super) p: usize,
    /// Rules.
    pub(super) r: usize,
    /// Total MFs.
    pub(super) t: usize,
    /// The pair-product tensor is split after this many inputs: `G` is `hl x (hr q)`.
    pub(super) split: usize,
    /// Pair products over the inputs before the split.
    pub(super) hl: usize,
    /// Pair products over the inputs after the split.
    pub(super) hr: usize,
    /// Number of distinct `xt_i xt_j`.
    pub(super) q: usize,
    /// Samples.
    pub(super) nn: usize,
    /// Blocks.
    pub(super) nb: usize,
    /// MF counts per input.
    pub(super) mcount: Vec<usize>,
    /// Flat index of the first MF of each input.
    pub(super) offs: Vec<usize>,
    /// Input of each flat MF index.
    pub(super) mf_input: Vec<usize>,
    /// Per input, the (a, b) MF pairs with a <= b.
    pub(super) pairs: Vec<Vec<(usize, usize)>>,
    /// `r x r` map rule pair -> product index.
    pub(super) pair_map: Vec<usize>,
    /// `p x p` map -> packed index of `xt_i xt_j`.
    pub(super) qidx: Vec<usize>,
    // Blocked data (block `k` holds `rows x BLOCK` values):
    /// Inputs, `n` rows.
    pub(super) xs: Vec<f64>,
    /// `xt_i xt_j`, `q` rows.
    pub(super) vq: Vec<f64>,
    /// `xt_i * target`, `p` rows.
    pub(super) xy: Vec<f64>,
    /// Targets, 1 row.
    pub(super) tg: Vec<f64>,
    // Blocked per-epoch values:
    /// `nu_{j,m}`, `t` rows.
    pub(super) nu: Vec<f64>,
    /// `dmu/d(a,b,c)`, `3 t` rows.
    pub(super) dn: Vec<f64>,
    /// `1 / s_j` (0 if no MF of input `j` fires), `n` rows.
    pub(super) sinv: Vec<f64>,
    /// 1 if some rule fires, else 0; 1 row.
    pub(super) alive: Vec<f64>,
    // Scratch, one block each:
    /// Two buffers per level of [`loo_contract`](super::tensor::loo_contract).
    pub(super) pool: Vec<Vec<f64>>,
    /// `F_{j,m}`, `t` rows.
    pub(super) fj: Vec<f64>,
    pub(super) z: Vec<f64>,
    pub(super) w: Vec<f64>,
    pub(super) pp: Vec<f64>,
    pub(super) sa: Vec<f64>,
    pub(super) sb: Vec<f64>,
    pub(super) tmp: Vec<f64>,
    /// `(hr q) x hl` accumulated sums (transposed `G`).
    pub(super) g: DMatrix<f64>,
    /// `r x p` (row-major) `A^T y`.
    pub(super) aty: DMatrix<f64>,
    /// `A^T y` is computed with the strengths split after this many inputs...
    pub(super) asplit: usize,
    /// ... into `arows_l` products of the first inputs' MFs ...
    pub(super) arows_l: usize,
    /// ... and `arows_r` of the last ones'.
    pub(super) arows_r: usize,
    /// Consequents, rule-major.
    pub(super) theta: Vec<f64>,
    /// Midpoint of the output range (no-firing output).
    pub(super) fallback: f64,
}

impl Trainer {
    /// Refuses data with another number of inputs than the FIS; otherwise precomputes what
    /// every epoch reuses and allocates the buffers once.
    pub(super) fn new(fis: &Anfis, data: &TrainingData<'_>) -> Result<Self, AnfisError> {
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
        let offs = first_mf_offsets(&mcount);
        let pairs = mf_pairs(&mcount);
        let hs: Vec<usize> = pairs.iter().map(Vec::len).collect();
        let pair_map = rule_pair_map(fis, &pairs, &hs);
        let q = p * (p + 1) / 2;
        let qidx = packed_pair_index(p);
        let BlockedSamples { xs, vq, xy, tg } = BlockedSamples::new(data, q);
        // Split the pair products so that the G product is as square as possible (best ratio
        // of multiply-adds to packed operands).
        let split = squarest_split(&hs, q, 1..=n);
        let hl: usize = hs[..split].iter().product();
        let hr: usize = hs[split..].iter().product();
        // Same for A^T y: (MF products of the first inputs) x (the rest (x) xt y).
        let asplit = squarest_split(&mcount, p, 0..=n);
        let arows_l: usize = mcount[..asplit].iter().product();
        let arows_r: usize = mcount[asplit..].iter().product();
        let big = r.max(hl).max(hr * q).max(arows_l).max(arows_r * p).max(1);
        let mf_input = mf_inputs(&mcount);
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
            mf_input,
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
            pool: contraction_pool(n, r),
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

    /// Samples in block `b` (only the last block is partial).
    pub(super) fn block_len(&self, b: usize) -> usize {
        BLOCK.min(self.nn - b * BLOCK)
    }
}

/// The flat index of the first MF of each input (premise parameters and `nu` rows are stored
/// input by input).
fn first_mf_offsets(mcount: &[usize]) -> Vec<usize> {
    mcount
        .iter()
        .scan(0, |o, &m| {
            let v = *o;
            *o += m;
            Some(v)
        })
        .collect()
}

/// The input of each flat MF index.
fn mf_inputs(mcount: &[usize]) -> Vec<usize> {
    mcount
        .iter()
        .enumerate()
        .flat_map(|(j, &m)| std::iter::repeat_n(j, m))
        .collect()
}

/// Per input, the MF pairs `(a, b)` with `a <= b`: `nu_a nu_b` is symmetric, so these are all
/// the distinct products one input contributes to `wbar_k wbar_l`.
fn mf_pairs(mcount: &[usize]) -> Vec<Vec<(usize, usize)>> {
    mcount
        .iter()
        .map(|&m| (0..m).flat_map(|a| (a..m).map(move |b| (a, b))).collect())
        .collect()
}

/// The `r x r` map from a rule pair `(k, l)` to the index of its product `wbar_k wbar_l`
/// among the distinct pair products (mixed radix over the inputs' pairs, last input fastest;
/// `pair_counts[j]` is the number of pairs of input `j`).
fn rule_pair_map(fis: &Anfis, pairs: &[Vec<(usize, usize)>], pair_counts: &[usize]) -> Vec<usize> {
    let n = pairs.len();
    let r = fis.n_rules();
    let ante: Vec<Vec<usize>> = (0..r).map(|k| fis.rule_antecedent(k)).collect();
    // Mixed radix strides, last input fastest.
    let mut strides = vec![1; n];
    for j in (0..n.saturating_sub(1)).rev() {
        strides[j] = strides[j + 1] * pair_counts[j + 1];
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
    pair_map
}

/// The `p x p` map from `(i, j)` to the packed index of `xt_i xt_j` (upper triangle, row by
/// row; symmetric).
fn packed_pair_index(p: usize) -> Vec<usize> {
    let mut qidx = vec![0; p * p];
    let mut c = 0;
    for i in 0..p {
        for j in i..p {
            qidx[i * p + j] = c;
            qidx[j * p + i] = c;
            c += 1;
        }
    }
    qidx
}

/// The training data in blocks (`rows x BLOCK` per block, zero-padded in the last one), with
/// the per-sample products the least squares need every epoch computed once.
struct BlockedSamples {
    /// Inputs, `n` rows.
    xs: Vec<f64>,
    /// `xt_i xt_j` in packed order, `q` rows.
    vq: Vec<f64>,
    /// `xt_i * target`, `p` rows.
    xy: Vec<f64>,
    /// Targets, 1 row.
    tg: Vec<f64>,
}

impl BlockedSamples {
    /// `q`: the number of distinct `xt_i xt_j`.
    fn new(data: &TrainingData<'_>, q: usize) -> Self {
        let n = data.n_inputs();
        let p = n + 1;
        let nn = data.len();
        let nb = nn.div_ceil(BLOCK);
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
        Self { xs, vq, xy, tg }
    }
}

/// Where to split a product of factors of sizes `dims` (times `trailing` on the right) into
/// a left and a right operand so that their matrix product is as square as possible: the
/// best ratio of multiply-adds to packed operands. The first best candidate wins; `dims.len()`
/// if none scores above 0.
fn squarest_split(dims: &[usize], trailing: usize, candidates: RangeInclusive<usize>) -> usize {
    let mut split = dims.len();
    let mut best = 0.0;
    for sp in candidates {
        let left: usize = dims[..sp].iter().product();
        let right: usize = dims[sp..].iter().product::<usize>() * trailing;
        let score = (left * right) as f64 / (left + right) as f64;
        if score > best {
            best = score;
            split = sp;
        }
    }
    split
}

/// Two scratch buffers (of `r` rows) for each level of the leave-one-out contraction tree
/// over `n` inputs.
fn contraction_pool(n: usize, r: usize) -> Vec<Vec<f64>> {
    let mut levels = 1;
    while (1 << (levels - 1)) < n {
        levels += 1;
    }
    vec![vec![0.0; r * BLOCK]; 2 * levels]
}
