//! Step 3 of an epoch: the backward pass, the summed squared error and its gradient with
//! respect to every premise parameter.

use super::blocks::{BLOCK, dot, multi_dot, row, row_mut};
use super::tensor::loo_contract;
use super::trainer::Trainer;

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

impl Trainer {
    /// Sum of squared errors with the current consequents and its premise gradient (`3 t`).
    ///
    /// With `F_{j,m} = sum_{k: d_j(k) = m} f_k prod_{i != j} nu_{i,d_i(k)}` (the rule outputs
    /// contracted with `nu` over every input but `j`): `y = sum_m nu_{j,m} F_{j,m}` for any `j`,
    /// and `dy/dmu_{j,m} = (F_{j,m} - y) / s_j` because `sum_m nu_{j,m} = 1`. The `F` of all
    /// inputs come from one leave-one-out contraction tree ([`loo_contract`]).
    pub(super) fn backward(&mut self, grad: &mut [f64]) -> f64 {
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
