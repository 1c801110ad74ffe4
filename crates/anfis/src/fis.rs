//! The first-order Sugeno FIS with grid-partitioned generalised bell MFs.

use std::fmt;

use crate::data::TrainingData;
use crate::error::AnfisError;
use crate::mf::BellMf;

/// One input variable: a name, a range (informational, written to `.fis`) and its MFs.
#[derive(Debug, Clone, PartialEq)]
pub struct InputVar {
    /// Variable name (default `in1`, `in2`, ...).
    pub name: String,
    /// `[min, max]`; `genfis1`-style initialisation sets it to the data range.
    pub range: [f64; 2],
    /// The membership functions, in order (MF 1 first).
    pub mfs: Vec<BellMf>,
}

/// The output variable: a name and a range.
///
/// The range is written to `.fis` and its midpoint is the output when no rule fires at all
/// (see [`Anfis::eval`]), as MATLAB's `evalfis` does.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputVar {
    /// Variable name (default `out1`).
    pub name: String,
    /// `[min, max]`; `genfis1`-style initialisation sets it to the target range.
    pub range: [f64; 2],
}

/// A first-order Sugeno fuzzy inference system in ANFIS form.
///
/// * `n` inputs, input `j` has `m_j` generalised bell MFs ([`BellMf`]).
/// * Grid partition: one rule per combination of MFs, `R = m_1 * ... * m_n` rules, ordered
///   mixed-radix with the **last input varying fastest** (rule 1 = MFs `[1 1 ... 1]`, rule 2 =
///   `[1 1 ... 2]`, ...). See [`Anfis::rule_antecedent`].
/// * AND = product: `w_k = prod_j mu_{j, d_j(k)}(x_j)`.
/// * Rule `k` output `f_k = p_k . x + r_k`; consequent parameters stored rule by rule as
///   `[p_k1, ..., p_kn, r_k]` (the MATLAB `linear` MF order).
/// * Output `y = sum_k w_k f_k / sum_k w_k` (weighted average).
///
/// Premise parameters are ordered input by input, MF by MF, `[a, b, c]` each
/// ([`Anfis::premise_params`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Anfis {
    pub(crate) inputs: Vec<InputVar>,
    pub(crate) output: OutputVar,
    /// `n_rules * (n_inputs + 1)` values, rule-major.
    pub(crate) consequents: Vec<f64>,
}

/// The network counts MATLAB's `anfis` prints ("ANFIS info").
///
/// The node count is `n_inputs + 2 * n_mfs + 2 * n_rules + 3` (`n_mfs` = total number of input
/// MFs). This is the formula that reproduces MATLAB's printed counts for the known cases:
/// 1 input x 3 MFs -> 16, 1 input x 5 MFs -> 24, 2 inputs x 2 MFs -> 21, 2 inputs x 3 MFs -> 35,
/// 4 inputs x 2 MFs -> 55 (it is the unique integer-coefficient affine formula in inputs, MFs
/// and rules through these points).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Summary {
    /// Number of nodes of the adaptive network.
    pub nodes: usize,
    /// Number of linear (consequent) parameters, `n_rules * (n_inputs + 1)`.
    pub linear_params: usize,
    /// Number of nonlinear (premise) parameters, `3 * n_mfs`.
    pub nonlinear_params: usize,
    /// `linear_params + nonlinear_params`.
    pub total_params: usize,
    /// Number of training data pairs.
    pub training_pairs: usize,
    /// Number of checking data pairs (always 0: this crate trains without checking data).
    pub checking_pairs: usize,
    /// Number of fuzzy rules.
    pub rules: usize,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "ANFIS info:")?;
        writeln!(f, "\tNumber of nodes: {}", self.nodes)?;
        writeln!(f, "\tNumber of linear parameters: {}", self.linear_params)?;
        writeln!(
            f,
            "\tNumber of nonlinear parameters: {}",
            self.nonlinear_params
        )?;
        writeln!(f, "\tTotal number of parameters: {}", self.total_params)?;
        writeln!(
            f,
            "\tNumber of training data pairs: {}",
            self.training_pairs
        )?;
        writeln!(
            f,
            "\tNumber of checking data pairs: {}",
            self.checking_pairs
        )?;
        write!(f, "\tNumber of fuzzy rules: {}", self.rules)
    }
}

/// Normalised firing strengths of one input vector, or `None` when no rule fires.
pub(crate) struct Firing {
    /// Per input, `s_j = sum_m mu_{j,m}` (the product of these is `sum_k w_k`).
    pub(crate) sums: Vec<f64>,
    /// Per input and MF (flat, input-major), `nu_{j,m} = mu_{j,m} / s_j`.
    pub(crate) nu: Vec<f64>,
    /// Per rule, `wbar_k = w_k / sum w = prod_j nu_{j,d_j(k)}`.
    pub(crate) wbar: Vec<f64>,
}

pub(crate) fn check_name(name: &str) -> Result<(), AnfisError> {
    if name.is_empty() || name.contains(['\'', '\n', '\r']) {
        Err(AnfisError::InvalidName(name.to_owned()))
    } else {
        Ok(())
    }
}

fn check_range(what: &str, r: [f64; 2]) -> Result<(), AnfisError> {
    if !r[0].is_finite() || !r[1].is_finite() {
        return Err(AnfisError::NonFiniteParameter(format!("range of {what}")));
    }
    if r[0] > r[1] {
        return Err(AnfisError::InvalidRange {
            what: what.to_owned(),
            min: r[0],
            max: r[1],
        });
    }
    Ok(())
}

fn check_mf(input: usize, mf: usize, m: &BellMf) -> Result<(), AnfisError> {
    if !m.a.is_finite() || !m.b.is_finite() || !m.c.is_finite() {
        return Err(AnfisError::NonFiniteParameter(format!(
            "MF {} of input {}",
            mf + 1,
            input + 1
        )));
    }
    if m.a <= 0.0 {
        return Err(AnfisError::NonPositiveWidth { input, mf, a: m.a });
    }
    Ok(())
}

/// Up to this many membership functions and rules, [`Anfis::eval`] works on the stack.
const EVAL_ON_STACK: usize = 64;

/// Multiply a tensor (mixed radix, last index fastest) by a new trailing factor.
#[inline]
pub(crate) fn kron_extend(out: &mut Vec<f64>, prev: &[f64], factor: &[f64]) {
    out.clear();
    for &p in prev {
        for &f in factor {
            out.push(p * f);
        }
    }
}

impl Anfis {
    /// Build a FIS from its parts, validating them: at least one input, every input with at
    /// least one MF, finite parameters, `a > 0`, `min <= max` ranges, valid names and exactly
    /// `n_rules * (n_inputs + 1)` consequent parameters (rule-major, `[p_1..p_n, r]`).
    pub fn new(
        inputs: Vec<InputVar>,
        output: OutputVar,
        consequents: Vec<f64>,
    ) -> Result<Self, AnfisError> {
        if inputs.is_empty() {
            return Err(AnfisError::InvalidStructure("no inputs".into()));
        }
        let mut rules: usize = 1;
        for (j, inp) in inputs.iter().enumerate() {
            check_name(&inp.name)?;
            check_range(&inp.name, inp.range)?;
            if inp.mfs.is_empty() {
                return Err(AnfisError::InvalidStructure(format!(
                    "input {} has no MFs",
                    j + 1
                )));
            }
            for (m, mf) in inp.mfs.iter().enumerate() {
                check_mf(j, m, mf)?;
            }
            rules = rules
                .checked_mul(inp.mfs.len())
                .ok_or_else(|| AnfisError::InvalidStructure("number of rules overflows".into()))?;
        }
        check_name(&output.name)?;
        check_range(&output.name, output.range)?;
        let expected = rules * (inputs.len() + 1);
        if consequents.len() != expected {
            return Err(AnfisError::ParameterCount {
                what: "consequents".into(),
                expected,
                found: consequents.len(),
            });
        }
        if let Some(i) = consequents.iter().position(|v| !v.is_finite()) {
            return Err(AnfisError::NonFiniteParameter(format!(
                "consequent parameter {} of rule {}",
                i % (inputs.len() + 1) + 1,
                i / (inputs.len() + 1) + 1
            )));
        }
        Ok(Self {
            inputs,
            output,
            consequents,
        })
    }

    /// `genfis1`-like grid initialisation with `mfs_per_input` bell MFs on every input.
    ///
    /// See [`Anfis::grid_init_with`].
    pub fn grid_init(data: &TrainingData<'_>, mfs_per_input: usize) -> Result<Self, AnfisError> {
        Self::grid_init_with(data, &vec![mfs_per_input; data.n_inputs()])
    }

    /// `genfis1`-like grid initialisation with `mfs[j]` bell MFs on input `j` (each >= 2).
    ///
    /// Over the data range `[min, max]` of an input with `n` MFs: `a = (max - min) / (2 (n - 1))`,
    /// `b = 2`, centres `c = linspace(min, max, n)`; neighbouring MFs cross at 0.5. Consequents
    /// are all zero. Input ranges are the data ranges and the output range is the target range;
    /// names are `in1, in2, ...` and `out1`.
    pub fn grid_init_with(data: &TrainingData<'_>, mfs: &[usize]) -> Result<Self, AnfisError> {
        let n = data.n_inputs();
        if mfs.len() != n {
            return Err(AnfisError::InvalidStructure(format!(
                "{} MF counts given for {} inputs",
                mfs.len(),
                n
            )));
        }
        let ranges = data.input_ranges();
        let mut inputs = Vec::with_capacity(n);
        for (j, (&m, r)) in mfs.iter().zip(&ranges).enumerate() {
            if m < 2 {
                return Err(AnfisError::InvalidStructure(format!(
                    "grid partition needs at least 2 MFs per input (input {} has {m})",
                    j + 1
                )));
            }
            let (lo, hi) = (r[0], r[1]);
            if hi <= lo {
                return Err(AnfisError::DegenerateInputRange {
                    input: j,
                    value: lo,
                });
            }
            let a = (hi - lo) / (2.0 * (m - 1) as f64);
            let step = (hi - lo) / (m - 1) as f64;
            let mfs = (0..m)
                .map(|i| {
                    // linspace: exact end points.
                    let c = if i == m - 1 { hi } else { lo + step * i as f64 };
                    BellMf::new(a, 2.0, c)
                })
                .collect();
            inputs.push(InputVar {
                name: format!("in{}", j + 1),
                range: [lo, hi],
                mfs,
            });
        }
        let output = OutputVar {
            name: "out1".into(),
            range: data.target_range(),
        };
        let rules: usize = mfs.iter().product();
        Self::new(inputs, output, vec![0.0; rules * (n + 1)])
    }

    /// Number of inputs `n`.
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }

    /// Number of MFs of each input.
    pub fn mfs_per_input(&self) -> Vec<usize> {
        self.inputs.iter().map(|i| i.mfs.len()).collect()
    }

    /// Total number of input MFs.
    pub fn n_mfs(&self) -> usize {
        self.inputs.iter().map(|i| i.mfs.len()).sum()
    }

    /// Number of rules (product of the MF counts).
    pub fn n_rules(&self) -> usize {
        self.inputs.iter().map(|i| i.mfs.len()).product()
    }

    /// Number of premise (nonlinear) parameters, `3 * n_mfs`.
    pub fn n_premise_params(&self) -> usize {
        3 * self.n_mfs()
    }

    /// Number of consequent (linear) parameters, `n_rules * (n_inputs + 1)`.
    pub fn n_consequent_params(&self) -> usize {
        self.consequents.len()
    }

    /// The input variables.
    pub fn inputs(&self) -> &[InputVar] {
        &self.inputs
    }

    /// The output variable.
    pub fn output(&self) -> &OutputVar {
        &self.output
    }

    /// Rename input `j` (0-based). Names must be non-empty without quotes or line breaks.
    pub fn set_input_name(&mut self, j: usize, name: &str) -> Result<(), AnfisError> {
        check_name(name)?;
        let n = self.n_inputs();
        let inp = self.inputs.get_mut(j).ok_or_else(|| {
            AnfisError::InvalidStructure(format!("input index {j} out of range ({n} inputs)"))
        })?;
        inp.name = name.to_owned();
        Ok(())
    }

    /// Rename all inputs at once.
    pub fn set_input_names<S: AsRef<str>>(&mut self, names: &[S]) -> Result<(), AnfisError> {
        if names.len() != self.n_inputs() {
            return Err(AnfisError::ParameterCount {
                what: "input names".into(),
                expected: self.n_inputs(),
                found: names.len(),
            });
        }
        for n in names {
            check_name(n.as_ref())?;
        }
        for (inp, n) in self.inputs.iter_mut().zip(names) {
            inp.name = n.as_ref().to_owned();
        }
        Ok(())
    }

    /// Rename the output.
    pub fn set_output_name(&mut self, name: &str) -> Result<(), AnfisError> {
        check_name(name)?;
        self.output.name = name.to_owned();
        Ok(())
    }

    /// All consequent parameters, rule by rule `[p_k1, ..., p_kn, r_k]`.
    pub fn consequents(&self) -> &[f64] {
        &self.consequents
    }

    /// The consequent `[p_1, ..., p_n, r]` of rule `k` (0-based).
    pub fn rule_consequent(&self, k: usize) -> &[f64] {
        let p = self.n_inputs() + 1;
        &self.consequents[k * p..(k + 1) * p]
    }

    /// Replace all consequent parameters (must be finite, `n_consequent_params` of them).
    pub fn set_consequents(&mut self, theta: &[f64]) -> Result<(), AnfisError> {
        if theta.len() != self.consequents.len() {
            return Err(AnfisError::ParameterCount {
                what: "consequents".into(),
                expected: self.consequents.len(),
                found: theta.len(),
            });
        }
        if theta.iter().any(|v| !v.is_finite()) {
            return Err(AnfisError::NonFiniteParameter("consequents".into()));
        }
        self.consequents.copy_from_slice(theta);
        Ok(())
    }

    /// The 0-based MF index of every input in rule `k` (0-based): mixed radix, last input
    /// fastest. E.g. with 4 inputs x 2 MFs, rule 0 -> `[0,0,0,0]`, rule 1 -> `[0,0,0,1]`,
    /// rule 2 -> `[0,0,1,0]`.
    pub fn rule_antecedent(&self, k: usize) -> Vec<usize> {
        let mut d = vec![0; self.n_inputs()];
        let mut rest = k;
        for (j, inp) in self.inputs.iter().enumerate().rev() {
            let m = inp.mfs.len();
            d[j] = rest % m;
            rest /= m;
        }
        d
    }

    /// All premise parameters, input by input, MF by MF, `[a, b, c]` each.
    pub fn premise_params(&self) -> Vec<f64> {
        self.inputs
            .iter()
            .flat_map(|i| i.mfs.iter().flat_map(|m| m.params()))
            .collect()
    }

    /// Replace all premise parameters (same order as [`Anfis::premise_params`]); they must be
    /// finite with `a > 0`.
    pub fn set_premise_params(&mut self, alpha: &[f64]) -> Result<(), AnfisError> {
        if alpha.len() != self.n_premise_params() {
            return Err(AnfisError::ParameterCount {
                what: "premise parameters".into(),
                expected: self.n_premise_params(),
                found: alpha.len(),
            });
        }
        let mut it = alpha.chunks_exact(3);
        let mut new = Vec::with_capacity(self.n_mfs());
        for (j, inp) in self.inputs.iter().enumerate() {
            for m in 0..inp.mfs.len() {
                let p = it.next().expect("length checked");
                let mf = BellMf::new(p[0], p[1], p[2]);
                check_mf(j, m, &mf)?;
                new.push(mf);
            }
        }
        let mut new = new.into_iter();
        for inp in &mut self.inputs {
            for mf in &mut inp.mfs {
                *mf = new.next().expect("same count");
            }
        }
        Ok(())
    }

    /// Set the premise parameters without validation (training may move them anywhere).
    pub(crate) fn set_premise_unchecked(&mut self, alpha: &[f64]) {
        let mut it = alpha.chunks_exact(3);
        for inp in &mut self.inputs {
            for mf in &mut inp.mfs {
                let p = it.next().expect("length");
                *mf = BellMf::new(p[0], p[1], p[2]);
            }
        }
    }

    /// MATLAB's "ANFIS info" counts for `training_pairs` training pairs (see [`Summary`]).
    pub fn summary(&self, training_pairs: usize) -> Summary {
        let n_mfs = self.n_mfs();
        let rules = self.n_rules();
        let linear = self.n_consequent_params();
        let nonlinear = self.n_premise_params();
        Summary {
            nodes: self.n_inputs() + 2 * n_mfs + 2 * rules + 3,
            linear_params: linear,
            nonlinear_params: nonlinear,
            total_params: linear + nonlinear,
            training_pairs,
            checking_pairs: 0,
            rules,
        }
    }

    fn check_len(&self, x: &[f64]) {
        assert_eq!(
            x.len(),
            self.n_inputs(),
            "input vector has {} values, the FIS has {} inputs",
            x.len(),
            self.n_inputs()
        );
    }

    /// Normalised firing strengths, or `None` if for some input every MF is exactly 0 (then no
    /// rule fires; this only happens for inputs at infinity or absurdly many widths away from
    /// every centre).
    pub(crate) fn firing(&self, x: &[f64]) -> Option<Firing> {
        let mut sums = Vec::with_capacity(self.n_inputs());
        let mut nu = Vec::with_capacity(self.n_mfs());
        for (inp, &xj) in self.inputs.iter().zip(x) {
            let start = nu.len();
            let mut s = 0.0;
            for mf in &inp.mfs {
                let mu = mf.eval(xj);
                s += mu;
                nu.push(mu);
            }
            // s = 0: every MF of this input is 0 (x = +-inf or absurdly far away). A NaN input
            // gives NaN and propagates.
            if s == 0.0 {
                return None;
            }
            for v in &mut nu[start..] {
                *v /= s;
            }
            sums.push(s);
        }
        let mut wbar = vec![1.0];
        let mut tmp = Vec::with_capacity(self.n_rules());
        let mut off = 0;
        for inp in &self.inputs {
            let m = inp.mfs.len();
            kron_extend(&mut tmp, &wbar, &nu[off..off + m]);
            std::mem::swap(&mut wbar, &mut tmp);
            off += m;
        }
        Some(Firing { sums, nu, wbar })
    }

    /// Normalised firing strengths `w_k / sum w` of all rules, or `None` if no rule fires.
    pub fn normalized_firing_strengths(&self, x: &[f64]) -> Option<Vec<f64>> {
        self.check_len(x);
        self.firing(x).map(|f| f.wbar)
    }

    /// Output of the FIS for the input vector `x` (length `n_inputs`).
    ///
    /// `y = sum_k w_k f_k / sum_k w_k`. Because of the grid partition with product AND,
    /// `sum_k w_k = prod_j (sum_m mu_{j,m}(x_j))`, so the normalisation is done input by input
    /// and a tiny `sum w` loses no accuracy. If no rule fires (`sum w = 0`, which needs every MF
    /// of some input to be exactly 0, e.g. `x_j = +-inf`), the output is the midpoint of the
    /// output range, as in MATLAB's `evalfis`. NaN inputs give NaN.
    ///
    /// # Panics
    /// If `x.len() != self.n_inputs()`.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.check_len(x);
        if self.n_mfs() <= EVAL_ON_STACK && self.n_rules() <= EVAL_ON_STACK {
            return self.eval_on_stack(x);
        }
        match self.firing(x) {
            Some(f) => self.weighted_output(x, &f.wbar),
            None => self.no_firing_output(),
        }
    }

    /// [`Anfis::eval`] for small FIS without a heap allocation (it runs every controller
    /// sample inside the FMU): the same operations in the same order as [`Anfis::firing`],
    /// so the same bits.
    fn eval_on_stack(&self, x: &[f64]) -> f64 {
        let mut nu = [0.0; EVAL_ON_STACK];
        let mut filled = 0;
        for (inp, &xj) in self.inputs.iter().zip(x) {
            let start = filled;
            let mut s = 0.0;
            for mf in &inp.mfs {
                let mu = mf.eval(xj);
                s += mu;
                nu[filled] = mu;
                filled += 1;
            }
            if s == 0.0 {
                return self.no_firing_output();
            }
            for v in &mut nu[start..filled] {
                *v /= s;
            }
        }
        let (mut wbar, mut next) = ([0.0; EVAL_ON_STACK], [0.0; EVAL_ON_STACK]);
        wbar[0] = 1.0;
        let (mut rules, mut off) = (1, 0);
        for inp in &self.inputs {
            let m = inp.mfs.len();
            let factor = &nu[off..off + m];
            for (i, &p) in wbar[..rules].iter().enumerate() {
                for (l, &f) in factor.iter().enumerate() {
                    next[i * m + l] = p * f;
                }
            }
            std::mem::swap(&mut wbar, &mut next);
            rules *= m;
            off += m;
        }
        self.weighted_output(x, &wbar[..rules])
    }

    /// Evaluate many row-major input vectors (`n_inputs` values per row).
    ///
    /// # Panics
    /// If `inputs.len()` is not a multiple of `n_inputs`.
    pub fn eval_batch(&self, inputs: &[f64]) -> Vec<f64> {
        let n = self.n_inputs();
        assert_eq!(
            inputs.len() % n,
            0,
            "input length not a multiple of n_inputs"
        );
        inputs.chunks_exact(n).map(|x| self.eval(x)).collect()
    }

    /// The output used when no rule fires: the midpoint of the output range.
    pub fn no_firing_output(&self) -> f64 {
        0.5 * (self.output.range[0] + self.output.range[1])
    }

    /// `f_k(x) = p_k . x + r_k`.
    #[inline]
    fn rule_output(&self, k: usize, x: &[f64]) -> f64 {
        let th = self.rule_consequent(k);
        let (p, r) = th.split_at(th.len() - 1);
        p.iter().zip(x).fold(r[0], |acc, (a, b)| acc + a * b)
    }

    fn weighted_output(&self, x: &[f64], wbar: &[f64]) -> f64 {
        wbar.iter()
            .enumerate()
            .map(|(k, w)| w * self.rule_output(k, x))
            .sum()
    }

    /// The least-squares regressor row of `x`: `[wbar_1 x, wbar_1, wbar_2 x, wbar_2, ...]`
    /// (length `n_consequent_params`), so that `eval(x) = regressor(x) . consequents()`.
    /// All zeros if no rule fires.
    pub fn regressor(&self, x: &[f64]) -> Vec<f64> {
        self.check_len(x);
        let p = self.n_inputs() + 1;
        let mut row = vec![0.0; self.n_consequent_params()];
        if let Some(f) = self.firing(x) {
            for (k, w) in f.wbar.iter().enumerate() {
                let r = &mut row[k * p..(k + 1) * p];
                for (ri, xi) in r.iter_mut().zip(x) {
                    *ri = w * xi;
                }
                r[p - 1] = *w;
            }
        }
        row
    }

    /// Output and its analytic gradient w.r.t. all premise parameters (order of
    /// [`Anfis::premise_params`]) at `x`.
    ///
    /// `dy/dmu_{j,m} = sum_{k: d_j(k) = m} (f_k - y) prod_{i != j} nu_{i,d_i(k)} / s_j` with
    /// `s_j = sum_m mu_{j,m}` and `nu = mu / s_j`, times the bell derivatives
    /// ([`BellMf::eval_with_derivatives`]). If no rule fires the gradient is all zeros.
    ///
    /// # Panics
    /// If `x.len() != self.n_inputs()`.
    pub fn eval_with_premise_gradient(&self, x: &[f64]) -> (f64, Vec<f64>) {
        self.check_len(x);
        let mut grad = vec![0.0; self.n_premise_params()];
        let Some(fire) = self.firing(x) else {
            return (self.no_firing_output(), grad);
        };
        let n = self.n_inputs();
        let f: Vec<f64> = (0..self.n_rules())
            .map(|k| self.rule_output(k, x))
            .collect();
        let y: f64 = f.iter().zip(&fire.wbar).map(|(f, w)| f * w).sum();
        let offs: Vec<usize> = self
            .inputs
            .iter()
            .scan(0, |o, i| {
                let r = *o;
                *o += i.mfs.len();
                Some(r)
            })
            .collect();
        let mut dy_dnu_sum = vec![0.0; self.n_mfs()];
        let mut pre = vec![1.0; n + 1];
        let mut suf = vec![1.0; n + 1];
        for (k, fk) in f.iter().enumerate() {
            let d = self.rule_antecedent(k);
            for j in 0..n {
                pre[j + 1] = pre[j] * fire.nu[offs[j] + d[j]];
            }
            for j in (0..n).rev() {
                suf[j] = suf[j + 1] * fire.nu[offs[j] + d[j]];
            }
            let e = fk - y;
            for j in 0..n {
                dy_dnu_sum[offs[j] + d[j]] += e * pre[j] * suf[j + 1];
            }
        }
        for (j, inp) in self.inputs.iter().enumerate() {
            for (m, mf) in inp.mfs.iter().enumerate() {
                let idx = offs[j] + m;
                let dy_dmu = dy_dnu_sum[idx] / fire.sums[j];
                let be = mf.eval_with_derivatives(x[j]);
                grad[3 * idx] = dy_dmu * be.da;
                grad[3 * idx + 1] = dy_dmu * be.db;
                grad[3 * idx + 2] = dy_dmu * be.dc;
            }
        }
        (y, grad)
    }
}

#[cfg(test)]
mod eval_tests {
    use super::*;

    /// The stack path of `eval` must give the bits of the allocating path it replaces.
    #[test]
    fn eval_on_the_stack_gives_the_bits_of_the_firing_path() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../identification/steering_gear_anfis.json"
        );
        let text = std::fs::read_to_string(path).expect("the trained identifier");
        let fis = Anfis::from_json(&text).expect("a valid FIS");
        assert!(fis.n_rules() <= EVAL_ON_STACK);
        let mut state = 0x2002_u64;
        let mut uniform = |lo: f64, hi: f64| {
            // xorshift64*: deterministic inputs without a dependency.
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let unit =
                (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
            lo + (hi - lo) * unit
        };
        for _ in 0..20_000 {
            let x: Vec<f64> = fis
                .inputs()
                .iter()
                .map(|i| {
                    let span = i.range[1] - i.range[0];
                    uniform(i.range[0] - 0.2 * span, i.range[1] + 0.2 * span)
                })
                .collect();
            let reference = match fis.firing(&x) {
                Some(f) => fis.weighted_output(&x, &f.wbar),
                None => fis.no_firing_output(),
            };
            assert_eq!(fis.eval(&x).to_bits(), reference.to_bits(), "x = {x:?}");
        }
        let far = vec![f64::INFINITY; fis.n_inputs()];
        assert_eq!(fis.eval(&far).to_bits(), fis.no_firing_output().to_bits());
        assert!(fis.eval(&vec![f64::NAN; fis.n_inputs()]).is_nan());
    }
}
