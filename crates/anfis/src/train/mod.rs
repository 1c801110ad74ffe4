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
//!   these (see `Trainer::backward`, in `gradient.rs`).
//!
//! 500 epochs on 5919 pairs (4 inputs x 2 MFs) take about 0.85 s on one core here
//! (`cargo bench -p anfis`).
//!
//! # Layout
//!
//! * `options`, `step_size`, `result`: the public options, MATLAB's step-size rule and what
//!   training returns.
//! * `hybrid`: the epoch loop ([`Anfis::train_with_progress`](crate::Anfis::train_with_progress)).
//! * `trainer`: the precomputed structure and blocked data of one training run.
//! * `memberships`, `least_squares`: the forward pass, step 1 of an epoch.
//! * `gradient`: the backward pass, step 3.
//! * `blocks`, `tensor`: the block layout and the vectorisable kernels the passes share.

mod blocks;
mod gradient;
mod hybrid;
mod least_squares;
mod memberships;
mod options;
mod result;
mod step_size;
mod tensor;
mod trainer;

#[cfg(test)]
mod tests;

pub use options::TrainOptions;
pub use result::{TrainResult, TrainingHistory};
pub use step_size::StepSizeController;
