//! Step 1 of an epoch: the forward pass and the least-squares consequents.
//!
//! The normal equations are never built from an explicit regressor: per block, the distinct
//! products `wbar_k wbar_l xt_i xt_j` are summed into `G` and `wbar_k xt_i y` into `A^T y`
//! (each as one matrix product of two tensor-product factors), and `A^T A` is assembled from
//! `G` by lookup.

use nalgebra::{DMatrix, DMatrixView};

use super::blocks::{BLOCK, GEMM_MIN, dot, row, row_mut};
use super::tensor::tensor_product;
use super::trainer::Trainer;
use crate::error::AnfisError;
use crate::lse::MATLAB_RIDGE;

impl Trainer {
    /// Evaluate all MFs and their derivatives, the normalised strengths and the LSE sums.
    pub(super) fn forward(&mut self, alpha: &[f64]) {
        self.g.fill(0.0);
        self.aty.fill(0.0);
        for b in 0..self.nb {
            let len = self.block_len(b);
            self.evaluate_memberships(b, len, alpha);
            self.accumulate_pair_products(b, len);
            self.accumulate_target_products(b, len);
        }
    }

    /// `G += (pair products of the first inputs) (pair products of the last inputs (x)
    /// xt_i xt_j)^T` over block `b`: the distinct values of `A^T A`.
    fn accumulate_pair_products(&mut self, b: usize, len: usize) {
        let (t, q) = (self.t, self.q);
        let nu = &self.nu[b * t * BLOCK..(b + 1) * t * BLOCK];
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
    }

    /// `A^T y` over block `b`.
    fn accumulate_target_products(&mut self, b: usize, len: usize) {
        let (t, p) = (self.t, self.p);
        let nu = &self.nu[b * t * BLOCK..(b + 1) * t * BLOCK];
        let factors: Vec<(&[f64], usize)> = self
            .mcount
            .iter()
            .zip(&self.offs)
            .map(|(&m, &o)| (&nu[o * BLOCK..(o + m) * BLOCK], m))
            .collect();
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

    /// The ridge normal matrix `A^T A + 1e-6 I` and `A^T y` from the accumulated sums.
    pub(super) fn normal_equations(&self) -> (DMatrix<f64>, Vec<f64>) {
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

    /// Solve the normal equations (Cholesky) into `theta`.
    pub(super) fn solve_consequents(&mut self, epoch: usize) -> Result<(), AnfisError> {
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
}
