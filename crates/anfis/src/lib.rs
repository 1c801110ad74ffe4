//! ANFIS: adaptive-network-based fuzzy inference system (Jang 1993), with the hybrid learning
//! rule of MATLAB's Fuzzy Logic Toolbox `anfis`.
//!
//! * [`Anfis`]: first-order Sugeno FIS, `n` inputs with generalised bell MFs ([`BellMf`]),
//!   grid partition (rules in mixed-radix order, last input fastest), product AND,
//!   weighted-average output; [`Anfis::eval`], analytic premise gradients
//!   ([`Anfis::eval_with_premise_gradient`]).
//! * [`Anfis::grid_init`]: `genfis1`-like initialisation from the data ranges.
//! * [`Anfis::train`] / [`Anfis::train_with_progress`]: hybrid learning (least squares for the
//!   consequents, normalised gradient descent for the premises, MATLAB's step-size rule
//!   [`StepSizeController`]), returning the minimum-error FIS and a [`TrainingHistory`].
//! * [`lse`]: batch ridge and recursive least squares (their equivalence is what the trainer
//!   relies on).
//! * Persistence: versioned JSON ([`Anfis::to_json`], [`Anfis::from_json`]) and MATLAB `.fis`
//!   export ([`Anfis::to_fis_text`]).
//! * [`recurrent`]: the 4-input identifier `[y(t-1), y(t-2), u(t-1), u(t-2)] -> y(t)` as a
//!   dynamic model (one-step-ahead and free run).
//!
//! # Conventions
//!
//! * Training data: row-major inputs (`n_inputs` values per pair) and one target per pair
//!   ([`TrainingData`]).
//! * Premise parameters: input by input, MF by MF, `[a, b, c]`; consequents rule by rule,
//!   `[p_1, ..., p_n, r]`.
//! * Hybrid epoch, step-size rule and the returned minimum-error FIS follow MATLAB's `anfis`
//!   (see [`Anfis::train_with_progress`] and [`StepSizeController`]); the history records,
//!   per epoch, the RMSE with that epoch's least-squares consequents and the step size used.
//! * No rule firing: only possible when every MF of some input is exactly 0 (input at
//!   infinity); [`Anfis::eval`] then returns the midpoint of the output range (MATLAB's
//!   `evalfis` convention) and the gradients are 0. Normalisation is done per input
//!   (`sum_k w_k = prod_j sum_m mu_{j,m}`), so a tiny `sum w` loses no accuracy. Bell
//!   derivatives are defined as 0 at `x = c`. Finite inputs and parameters give no NaN
//!   (short of overflowing the rule outputs themselves); a NaN input gives a NaN output.
//! * [`Summary`] gives MATLAB's "ANFIS info" counts; nodes = `n_inputs + 2 n_mfs +
//!   2 n_rules + 3` (55 for 4 inputs x 2 MFs).
//!
//! # Performance
//!
//! Training is single-threaded. The trainer works on blocks of samples with vectorisable
//! loops and reduces the least-squares normal equations to a small matrix product (see the
//! notes in the `train` module source); 500 epochs on 5919 pairs with 4 inputs x 2 MFs take
//! about 0.85 s on one core of the development machine (`cargo bench -p anfis`).
//!
//! ```
//! use anfis::{Anfis, TrainOptions, TrainingData};
//!
//! // y = x1 * x2 on a 12 x 12 grid
//! let (mut x, mut y) = (Vec::new(), Vec::new());
//! for i in 0..12 {
//!     for j in 0..12 {
//!         let (a, b) = (i as f64 / 11.0, j as f64 / 11.0);
//!         x.extend([a, b]);
//!         y.push(a * b);
//!     }
//! }
//! let data = TrainingData::new(&x, &y, 2).unwrap();
//! let fis = Anfis::grid_init(&data, 2).unwrap();
//! assert_eq!(fis.summary(data.len()).nodes, 21);
//! let opts = TrainOptions { epochs: 20, ..TrainOptions::default() };
//! let result = fis.train(&data, &opts).unwrap();
//! assert!(result.best_rmse < 2e-3 && result.best_rmse < result.history.rmse[0]);
//! assert!((result.fis.eval(&[0.5, 0.5]) - 0.25).abs() < 1e-3);
//! println!("{}", result.fis.summary(data.len())); // MATLAB-style "ANFIS info"
//! let json = result.fis.to_json();
//! assert_eq!(Anfis::from_json(&json).unwrap(), result.fis);
//! let fis_text = result.fis.to_fis_text("product").unwrap();
//! assert!(fis_text.starts_with("[System]\nName='product'\nType='sugeno'"));
//! ```

mod data;
mod error;
mod fastmath;
mod fis;
mod io;
pub mod lse;
mod mf;
pub mod recurrent;
mod train;

pub use data::TrainingData;
pub use error::AnfisError;
pub use fis::{Anfis, InputVar, OutputVar, Summary};
pub use io::{JSON_FORMAT, JSON_VERSION};
pub use mf::{BellEval, BellMf};
pub use recurrent::{FreeRun, one_step_ahead, simulate_free_run};
pub use train::{StepSizeController, TrainOptions, TrainResult, TrainingHistory};
