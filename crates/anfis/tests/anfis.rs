//! Behaviour tests of the public API.

use approx::assert_relative_eq;

use anfis::lse::{MATLAB_RIDGE, MATLAB_S0, RecursiveLse, ridge_least_squares};
use anfis::recurrent::{FreeRun, identifier_data, one_step_ahead, simulate_free_run};
use anfis::{
    Anfis, AnfisError, BellMf, InputVar, OutputVar, StepSizeController, TrainOptions, TrainingData,
};

/// Small deterministic generator (xorshift64).
struct Rng(u64);

impl Rng {
    fn f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f64()
    }
}

/// A FIS with random (valid) premise and consequent parameters.
fn random_fis(rng: &mut Rng, mfs: &[usize]) -> Anfis {
    let n = mfs.len();
    let inputs = mfs
        .iter()
        .enumerate()
        .map(|(j, &m)| InputVar {
            name: format!("in{}", j + 1),
            range: [-1.0, 1.0],
            mfs: (0..m)
                .map(|_| {
                    BellMf::new(
                        rng.range(0.3, 1.2),
                        rng.range(0.8, 3.0),
                        rng.range(-1.0, 1.0),
                    )
                })
                .collect(),
        })
        .collect();
    let rules: usize = mfs.iter().product();
    let theta = (0..rules * (n + 1)).map(|_| rng.range(-2.0, 2.0)).collect();
    Anfis::new(
        inputs,
        OutputVar {
            name: "out1".into(),
            range: [-1.0, 1.0],
        },
        theta,
    )
    .unwrap()
}

// ---------------------------------------------------------------- step size

#[test]
fn step_size_monotone_error_increases_after_epochs_5_9_13() {
    let mut c = StepSizeController::new(0.01, 0.9, 1.1);
    let mut errors = Vec::new();
    let mut after = Vec::new();
    for i in 0..16 {
        errors.push(1.0 / (1.0 + i as f64));
        after.push(c.update(&errors));
    }
    // after[i] is the step after epoch i + 1 (1-based).
    let expect = |epoch: usize| after[epoch - 1];
    for e in 1..=4 {
        assert_eq!(expect(e), 0.01, "epoch {e}");
    }
    assert_relative_eq!(expect(5), 0.011, max_relative = 1e-14);
    for e in 6..=8 {
        assert!((expect(e) - 0.011).abs() < 1e-15, "epoch {e}");
    }
    assert_relative_eq!(expect(9), 0.0121, max_relative = 1e-14);
    assert!((expect(12) - 0.0121).abs() < 1e-15);
    assert_relative_eq!(expect(13), 0.01331, max_relative = 1e-14);
}

#[test]
fn step_size_up_down_pattern_decreases() {
    let mut c = StepSizeController::new(0.01, 0.9, 1.1);
    // e0 < e1 > e2 < e3 > e4 ...: oscillating errors.
    let errors = [1.0, 2.0, 1.5, 2.5, 1.2, 2.2, 1.1, 2.1, 1.0, 1.9];
    let mut steps = Vec::new();
    for i in 0..errors.len() {
        steps.push(c.update(&errors[..=i]));
    }
    // First five errors (i = 4): 1.2 < 2.5 > 1.5 < 2.0 > 1.0 -> decrease at i = 4.
    assert_eq!(&steps[..4], &[0.01; 4]);
    assert!((steps[4] - 0.009).abs() < 1e-15);
    // Pattern holds at every even i, but the counter allows the next decrease at i = 8 only.
    assert!((steps[5] - 0.009).abs() < 1e-15);
    assert!((steps[6] - 0.009).abs() < 1e-15);
    assert!((steps[7] - 0.009).abs() < 1e-15);
    assert!((steps[8] - 0.0081).abs() < 1e-15);
    assert!((steps[9] - 0.0081).abs() < 1e-15);
}

#[test]
fn step_size_no_change_without_pattern() {
    let mut c = StepSizeController::new(0.01, 0.9, 1.1);
    let errors = [1.0, 0.9, 0.95, 0.8, 0.85, 0.86, 0.7, 0.71, 0.72];
    for i in 0..errors.len() {
        assert_eq!(c.update(&errors[..=i]), 0.01, "i = {i}");
    }
}

// ---------------------------------------------------------------- gradients

#[test]
fn premise_gradient_matches_central_differences() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    for mfs in [vec![2, 2, 2, 2], vec![3, 3], vec![2, 3, 2], vec![4]] {
        for _ in 0..6 {
            let fis = random_fis(&mut rng, &mfs);
            let x: Vec<f64> = (0..mfs.len()).map(|_| rng.range(-1.3, 1.3)).collect();
            let (y, g) = fis.eval_with_premise_gradient(&x);
            assert!((y - fis.eval(&x)).abs() < 1e-12);
            let alpha = fis.premise_params();
            let gmax = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..alpha.len() {
                let h = 1e-6 * alpha[i].abs().max(1e-2);
                let mut plus = fis.clone();
                let mut a = alpha.clone();
                a[i] += h;
                plus.set_premise_params(&a).unwrap();
                let mut minus = fis.clone();
                a[i] -= 2.0 * h;
                minus.set_premise_params(&a).unwrap();
                let fd = (plus.eval(&x) - minus.eval(&x)) / (2.0 * h);
                let tol = 1e-6 * g[i].abs().max(fd.abs()).max(1e-3 * gmax).max(1e-9);
                assert!(
                    (g[i] - fd).abs() <= tol,
                    "mfs {mfs:?} param {i}: analytic {} vs fd {fd}",
                    g[i]
                );
            }
        }
    }
}

#[test]
fn gradient_at_mf_centre_is_finite_and_consistent() {
    let mut rng = Rng(77);
    let fis = random_fis(&mut rng, &[2, 2]);
    // x exactly at the centre of MF 1 of input 1.
    let c = fis.inputs()[0].mfs[0].c;
    let x = [c, 0.1];
    let (_, g) = fis.eval_with_premise_gradient(&x);
    assert!(g.iter().all(|v| v.is_finite()));
    // d/db and d/dc of the MF centred at x are 0 there, d/da too (mu = 1 is flat in a).
    assert_eq!(g[0], 0.0);
    assert_eq!(g[1], 0.0);
    assert_eq!(g[2], 0.0);
}

#[test]
fn no_firing_gives_fallback_not_nan() {
    let mut rng = Rng(99);
    let mut fis = random_fis(&mut rng, &[2, 2]);
    let inputs = fis.inputs().to_vec();
    let output = OutputVar {
        name: "y".into(),
        range: [2.0, 4.0],
    };
    fis = Anfis::new(inputs, output, fis.consequents().to_vec()).unwrap();
    for x in [[f64::INFINITY, 0.0], [0.0, f64::NEG_INFINITY]] {
        assert_eq!(fis.eval(&x), 3.0);
        let (y, g) = fis.eval_with_premise_gradient(&x);
        assert_eq!(y, 3.0);
        assert!(g.iter().all(|&v| v == 0.0));
        assert!(fis.regressor(&x).iter().all(|&v| v == 0.0));
        assert!(fis.normalized_firing_strengths(&x).is_none());
    }
    // NaN in, NaN out.
    assert!(fis.eval(&[f64::NAN, 0.0]).is_nan());
    // Far away but finite: the rules still fire (per-input normalisation), no NaN.
    let y = fis.eval(&[1e60, -1e60]);
    assert!(y.is_finite());
    let (_, g) = fis.eval_with_premise_gradient(&[1e60, -1e60]);
    assert!(g.iter().all(|v| v.is_finite()));
    // Tiny sum of firing strengths: still the correct weighted average.
    let w = fis.normalized_firing_strengths(&[1e30, 1e30]).unwrap();
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
}

// ---------------------------------------------------------------- least squares

#[test]
fn batch_ridge_lse_equals_recursive_lse() {
    let mut rng = Rng(0xfeed);
    let (rows, params) = (40, 6);
    let a: Vec<f64> = (0..rows * params).map(|_| rng.range(-1.0, 1.0)).collect();
    let y: Vec<f64> = (0..rows).map(|_| rng.range(-3.0, 3.0)).collect();
    let batch = ridge_least_squares(&a, &y, params, MATLAB_RIDGE).unwrap();
    let mut rls = RecursiveLse::new(params, MATLAB_S0);
    for (row, t) in a.chunks(params).zip(&y) {
        rls.update(row, *t);
    }
    for (u, v) in batch.iter().zip(rls.theta()) {
        assert_relative_eq!(*u, *v, epsilon = 1e-10, max_relative = 1e-10);
    }
    // And with an under-determined system (fewer rows than parameters) the ridge matters.
    let batch = ridge_least_squares(&a[..3 * params], &y[..3], params, MATLAB_RIDGE).unwrap();
    let mut rls = RecursiveLse::new(params, MATLAB_S0);
    for (row, t) in a[..3 * params].chunks(params).zip(&y[..3]) {
        rls.update(row, *t);
    }
    for (u, v) in batch.iter().zip(rls.theta()) {
        assert!((u - v).abs() <= 1e-8 * (1.0 + u.abs()), "{u} vs {v}");
    }
}

// ---------------------------------------------------------------- training

fn grid_data(f: impl Fn(f64, f64) -> f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = Vec::new();
    let mut y = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let a = -1.0 + 2.0 * i as f64 / (n - 1) as f64;
            let b = -1.0 + 2.0 * j as f64 / (n - 1) as f64;
            x.extend([a, b]);
            y.push(f(a, b));
        }
    }
    (x, y)
}

#[test]
fn training_learns_a_smooth_function() {
    let target = |a: f64, b: f64| (1.5 * a).sin() * (1.0 + 0.5 * b * b) + 0.3 * b;
    let (x, y) = grid_data(target, 21);
    let data = TrainingData::new(&x, &y, 2).unwrap();
    let fis = Anfis::grid_init(&data, 3).unwrap();
    let opts = TrainOptions {
        epochs: 150,
        ..TrainOptions::default()
    };
    let mut calls = Vec::new();
    let res = fis
        .train_with_progress(&data, &opts, |e, r, s| calls.push((e, r, s)))
        .unwrap();
    let h = &res.history;
    assert_eq!(h.rmse.len(), 150);
    assert_eq!(h.step_size.len(), 150);
    assert_eq!(calls.len(), 150);
    assert_eq!(calls[0].0, 1);
    assert_eq!(calls[149].0, 150);
    // The best-so-far error never increases and ends at the reported minimum.
    let mut best = f64::INFINITY;
    for &e in &h.rmse {
        best = best.min(e);
    }
    assert_eq!(best, res.best_rmse);
    assert_eq!(h.rmse[res.best_epoch - 1], res.best_rmse);
    assert!(res.best_rmse < 0.005, "rmse {}", res.best_rmse);
    assert!(res.best_rmse < 0.5 * h.rmse[0]);
    // The returned FIS is the minimum-error one.
    let pred = res.fis.eval_batch(&x);
    let rmse = (pred
        .iter()
        .zip(&y)
        .map(|(p, t)| (p - t).powi(2))
        .sum::<f64>()
        / y.len() as f64)
        .sqrt();
    assert!((rmse - res.best_rmse).abs() < 1e-9 * res.best_rmse.max(1e-12));
    // Held-out points.
    for (a, b) in [(0.33, -0.71), (-0.12, 0.45), (0.8, 0.8)] {
        assert!((res.fis.eval(&[a, b]) - target(a, b)).abs() < 0.01);
    }
    // The step size starts at 0.01 and follows the controller.
    assert_eq!(h.step_size[0], 0.01);
}

/// The fast trainer reproduces a plain re-implementation of the hybrid epoch built from the
/// public single-sample API (regressor, ridge LSE, analytic gradient, step-size controller).
#[test]
fn fast_trainer_matches_reference_epochs() {
    let (x, y) = grid_data(|a, b| (a * b).tanh() + 0.2 * a, 9);
    let data = TrainingData::new(&x, &y, 2).unwrap();
    let init = Anfis::grid_init_with(&data, &[3, 2]).unwrap();
    let epochs = 25;
    let opts = TrainOptions {
        epochs,
        ..TrainOptions::default()
    };
    let fast = init.train(&data, &opts).unwrap();

    let mut fis = init.clone();
    let mut ctrl = StepSizeController::new(0.01, 0.9, 1.1);
    let mut errs = Vec::new();
    let mut best = (f64::INFINITY, init.clone(), 0);
    let l = fis.n_consequent_params();
    for epoch in 1..=epochs {
        let a: Vec<f64> = x.chunks(2).flat_map(|r| fis.regressor(r)).collect();
        let theta = ridge_least_squares(&a, &y, l, MATLAB_RIDGE).unwrap();
        fis.set_consequents(&theta).unwrap();
        let mut sse = 0.0;
        let mut g = vec![0.0; fis.n_premise_params()];
        for (r, t) in x.chunks(2).zip(&y) {
            let (out, dy) = fis.eval_with_premise_gradient(r);
            let e = out - t;
            sse += e * e;
            for (gi, d) in g.iter_mut().zip(dy) {
                *gi += 2.0 * e * d;
            }
        }
        let rmse = (sse / y.len() as f64).sqrt();
        assert!(
            (rmse - fast.history.rmse[epoch - 1]).abs() <= 1e-9 * rmse,
            "epoch {epoch}: {rmse} vs {}",
            fast.history.rmse[epoch - 1]
        );
        assert_eq!(ctrl.step(), fast.history.step_size[epoch - 1]);
        errs.push(rmse);
        if rmse < best.0 {
            best = (rmse, fis.clone(), epoch);
        }
        let norm = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        let alpha: Vec<f64> = fis
            .premise_params()
            .iter()
            .zip(&g)
            .map(|(a, gi)| a - ctrl.step() * gi / norm)
            .collect();
        fis.set_premise_params(&alpha).unwrap();
        ctrl.update(&errs);
    }
    assert_eq!(fast.best_epoch, best.2);
    for (u, v) in fast
        .fis
        .premise_params()
        .iter()
        .zip(best.1.premise_params())
    {
        assert!((u - v).abs() < 1e-9);
    }
    for (u, v) in fast.fis.consequents().iter().zip(best.1.consequents()) {
        assert!((u - v).abs() < 1e-6 * (1.0 + v.abs()));
    }
}

#[test]
fn error_goal_stops_early() {
    let (x, y) = grid_data(|a, b| 0.5 * a - b + 0.25, 6); // linear: exact after one LSE
    let data = TrainingData::new(&x, &y, 2).unwrap();
    let fis = Anfis::grid_init(&data, 2).unwrap();
    let opts = TrainOptions {
        epochs: 50,
        error_goal: 1e-4,
        ..TrainOptions::default()
    };
    let res = fis.train(&data, &opts).unwrap();
    assert!(res.reached_goal);
    assert_eq!(res.history.rmse.len(), 1);
    assert!(res.best_rmse <= 1e-4);
}

#[test]
fn options_and_data_are_validated() {
    let (x, y) = grid_data(|a, b| a + b, 4);
    let data = TrainingData::new(&x, &y, 2).unwrap();
    let fis = Anfis::grid_init(&data, 2).unwrap();
    for bad in [
        TrainOptions {
            epochs: 0,
            ..TrainOptions::default()
        },
        TrainOptions {
            initial_step: -1.0,
            ..TrainOptions::default()
        },
        TrainOptions {
            step_decrease: 1.0,
            ..TrainOptions::default()
        },
        TrainOptions {
            step_increase: 0.9,
            ..TrainOptions::default()
        },
        TrainOptions {
            error_goal: f64::NAN,
            ..TrainOptions::default()
        },
    ] {
        assert!(matches!(
            fis.train(&data, &bad),
            Err(AnfisError::InvalidOptions(_))
        ));
    }
    assert!(matches!(
        TrainingData::new(&x[..5], &y, 2),
        Err(AnfisError::InvalidData(_))
    ));
    let mut xn = x.clone();
    xn[7] = f64::NAN;
    assert!(matches!(
        TrainingData::new(&xn, &y, 2),
        Err(AnfisError::NonFiniteData { row: 3, column: 1 })
    ));
    let const_x = vec![1.0; 8];
    let t = vec![0.0; 4];
    let d = TrainingData::new(&const_x, &t, 2).unwrap();
    assert!(matches!(
        Anfis::grid_init(&d, 2),
        Err(AnfisError::DegenerateInputRange { input: 0, .. })
    ));
    assert!(matches!(
        Anfis::grid_init(&data, 1),
        Err(AnfisError::InvalidStructure(_))
    ));
    // Data with another number of inputs than the FIS.
    let x3 = vec![0.0, 1.0, 2.0, 1.0, 2.0, 0.0];
    let d3 = TrainingData::new(&x3, &[0.0, 1.0], 3).unwrap();
    assert!(matches!(
        fis.train(&d3, &TrainOptions::default()),
        Err(AnfisError::InvalidData(_))
    ));
}

#[test]
fn grid_init_is_genfis1_like() {
    let x = vec![0.0, -2.0, 10.0, 4.0, 5.0, 1.0];
    let y = vec![1.0, 3.0, 2.0];
    let data = TrainingData::new(&x, &y, 2).unwrap();
    let fis = Anfis::grid_init_with(&data, &[2, 3]).unwrap();
    let i1 = &fis.inputs()[0];
    assert_eq!(i1.range, [0.0, 10.0]);
    assert_eq!(
        i1.mfs,
        vec![BellMf::new(5.0, 2.0, 0.0), BellMf::new(5.0, 2.0, 10.0)]
    );
    let i2 = &fis.inputs()[1];
    assert_eq!(i2.range, [-2.0, 4.0]);
    assert_eq!(
        i2.mfs,
        vec![
            BellMf::new(1.5, 2.0, -2.0),
            BellMf::new(1.5, 2.0, 1.0),
            BellMf::new(1.5, 2.0, 4.0)
        ]
    );
    assert_eq!(fis.output().range, [1.0, 3.0]);
    assert_eq!(fis.n_rules(), 6);
    assert!(fis.consequents().iter().all(|&v| v == 0.0));
    // MFs cross at 0.5 at mid-range.
    assert!((i1.mfs[0].eval(5.0) - 0.5).abs() < 1e-15);
    assert!((i1.mfs[1].eval(5.0) - 0.5).abs() < 1e-15);
    // Rule order: last input fastest.
    assert_eq!(fis.rule_antecedent(0), vec![0, 0]);
    assert_eq!(fis.rule_antecedent(1), vec![0, 1]);
    assert_eq!(fis.rule_antecedent(2), vec![0, 2]);
    assert_eq!(fis.rule_antecedent(3), vec![1, 0]);
}

#[test]
fn eval_is_weighted_average_of_rules() {
    let mut rng = Rng(5);
    let fis = random_fis(&mut rng, &[2, 3]);
    let x = [0.2, -0.4];
    let mut num = 0.0;
    let mut den = 0.0;
    for k in 0..fis.n_rules() {
        let d = fis.rule_antecedent(k);
        let w: f64 = d
            .iter()
            .enumerate()
            .map(|(j, &m)| fis.inputs()[j].mfs[m].eval(x[j]))
            .product();
        let c = fis.rule_consequent(k);
        num += w * (c[0] * x[0] + c[1] * x[1] + c[2]);
        den += w;
    }
    assert!((fis.eval(&x) - num / den).abs() < 1e-13);
    let reg = fis.regressor(&x);
    let dotp: f64 = reg.iter().zip(fis.consequents()).map(|(a, b)| a * b).sum();
    assert!((dotp - num / den).abs() < 1e-13);
}

// ---------------------------------------------------------------- summary

#[test]
fn summary_matches_matlab_counts() {
    let count = |mfs: &[usize]| {
        let mut rng = Rng(1);
        random_fis(&mut rng, mfs).summary(5919)
    };
    let s = count(&[2, 2, 2, 2]);
    assert_eq!(s.nodes, 55);
    assert_eq!(s.linear_params, 80);
    assert_eq!(s.nonlinear_params, 24);
    assert_eq!(s.total_params, 104);
    assert_eq!(s.training_pairs, 5919);
    assert_eq!(s.rules, 16);
    assert_eq!(count(&[2, 2]).nodes, 21);
    assert_eq!(count(&[3, 3]).nodes, 35);
    assert_eq!(count(&[3]).nodes, 16);
    assert_eq!(count(&[5]).nodes, 24);
    let text = s.to_string();
    assert!(text.contains("Number of nodes: 55"));
    assert!(text.contains("Number of fuzzy rules: 16"));
}

// ---------------------------------------------------------------- persistence

fn small_fis() -> Anfis {
    Anfis::new(
        vec![
            InputVar {
                name: "y1".into(),
                range: [-0.5, 1.0],
                mfs: vec![BellMf::new(0.75, 2.0, -0.5), BellMf::new(0.75, 2.5, 1.0)],
            },
            InputVar {
                name: "u1".into(),
                range: [0.0, 2.0],
                mfs: vec![BellMf::new(1.0, 2.0, 0.0), BellMf::new(1.0, 1.5, 2.0)],
            },
        ],
        OutputVar {
            name: "y".into(),
            range: [-1.0, 3.0],
        },
        vec![
            0.5, -1.0, 0.25, //
            1.0, 0.0, -2.0, //
            0.125, 3.0, 1.0, //
            -0.5, 1e-7, 0.0,
        ],
    )
    .unwrap()
}

#[test]
fn fis_text_export_exact() {
    let text = small_fis().to_fis_text("gear").unwrap();
    let expected = "\
[System]
Name='gear'
Type='sugeno'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=4
AndMethod='prod'
OrMethod='max'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'

[Input1]
Name='y1'
Range=[-0.5 1]
NumMFs=2
MF1='in1mf1':'gbellmf',[0.75 2 -0.5]
MF2='in1mf2':'gbellmf',[0.75 2.5 1]

[Input2]
Name='u1'
Range=[0 2]
NumMFs=2
MF1='in2mf1':'gbellmf',[1 2 0]
MF2='in2mf2':'gbellmf',[1 1.5 2]

[Output1]
Name='y'
Range=[-1 3]
NumMFs=4
MF1='out1mf1':'linear',[0.5 -1 0.25]
MF2='out1mf2':'linear',[1 0 -2]
MF3='out1mf3':'linear',[0.125 3 1]
MF4='out1mf4':'linear',[-0.5 1e-7 0]

[Rules]
1 1, 1 (1) : 1
1 2, 2 (1) : 1
2 1, 3 (1) : 1
2 2, 4 (1) : 1
";
    assert_eq!(text, expected);
    assert!(matches!(
        small_fis().to_fis_text("it's"),
        Err(AnfisError::InvalidName(_))
    ));
}

#[test]
fn fis_text_default_names_and_grid_rules() {
    let x = vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 1.0];
    let y = vec![0.0, 1.0, 2.0];
    let data = TrainingData::new(&x, &y, 3).unwrap();
    let fis = Anfis::grid_init(&data, 2).unwrap();
    let text = fis.to_fis_text("t").unwrap();
    assert!(text.contains("[Input3]\nName='in3'\nRange=[0 1]\nNumMFs=2\n"));
    assert!(text.contains("MF1='in3mf1':'gbellmf',[0.5 2 0]\n"));
    assert!(text.contains("[Output1]\nName='out1'\nRange=[0 2]\nNumMFs=8\n"));
    assert!(text.contains("MF8='out1mf8':'linear',[0 0 0 0]\n"));
    assert!(text.ends_with("1 1 1, 1 (1) : 1\n1 1 2, 2 (1) : 1\n1 2 1, 3 (1) : 1\n1 2 2, 4 (1) : 1\n2 1 1, 5 (1) : 1\n2 1 2, 6 (1) : 1\n2 2 1, 7 (1) : 1\n2 2 2, 8 (1) : 1\n"));
}

#[test]
fn json_round_trip() {
    let fis = small_fis();
    let text = fis.to_json();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], "anfis-fis");
    assert_eq!(v["version"], 1);
    assert_eq!(v["consequents"].as_array().unwrap().len(), 4);
    let back = Anfis::from_json(&text).unwrap();
    assert_eq!(back, fis);
    // A trained FIS round-trips bit for bit.
    let (x, y) = grid_data(|a, b| a.sin() + b, 7);
    let data = TrainingData::new(&x, &y, 2).unwrap();
    let trained = Anfis::grid_init(&data, 2)
        .unwrap()
        .train(
            &data,
            &TrainOptions {
                epochs: 5,
                ..TrainOptions::default()
            },
        )
        .unwrap()
        .fis;
    let back = Anfis::from_json(&trained.to_json()).unwrap();
    assert_eq!(back, trained);
    assert_eq!(back.eval(&[0.3, 0.2]), trained.eval(&[0.3, 0.2]));
}

fn edited(f: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v: serde_json::Value = serde_json::from_str(&small_fis().to_json()).unwrap();
    f(&mut v);
    v.to_string()
}

#[test]
fn json_load_errors_are_typed() {
    let e = Anfis::from_json(&edited(|v| v["format"] = "matlab-fis".into())).unwrap_err();
    assert!(matches!(e, AnfisError::UnsupportedFormat { ref found } if found == "matlab-fis"));
    let e = Anfis::from_json(&edited(|v| v["version"] = 2.into())).unwrap_err();
    assert!(matches!(e, AnfisError::UnsupportedVersion { found: 2 }));
    let e = Anfis::from_json(&edited(|v| {
        v["consequents"].as_array_mut().unwrap().pop();
    }))
    .unwrap_err();
    assert!(matches!(
        e,
        AnfisError::ParameterCount {
            expected: 4,
            found: 3,
            ..
        }
    ));
    let e = Anfis::from_json(&edited(|v| {
        v["consequents"][2].as_array_mut().unwrap().push(1.0.into());
    }))
    .unwrap_err();
    assert!(matches!(
        e,
        AnfisError::ParameterCount {
            expected: 3,
            found: 4,
            ..
        }
    ));
    let e = Anfis::from_json(&edited(|v| v["inputs"][1]["mfs"][0]["a"] = 0.0.into())).unwrap_err();
    assert!(matches!(
        e,
        AnfisError::NonPositiveWidth {
            input: 1,
            mf: 0,
            ..
        }
    ));
    let e =
        Anfis::from_json(&edited(|v| v["inputs"][0]["mfs"][1]["a"] = (-1.0).into())).unwrap_err();
    assert!(matches!(
        e,
        AnfisError::NonPositiveWidth {
            input: 0,
            mf: 1,
            ..
        }
    ));
    // An extra MF changes the rule count.
    let e = Anfis::from_json(&edited(|v| {
        let mf = v["inputs"][0]["mfs"][0].clone();
        v["inputs"][0]["mfs"].as_array_mut().unwrap().push(mf);
    }))
    .unwrap_err();
    assert!(matches!(
        e,
        AnfisError::ParameterCount {
            expected: 6,
            found: 4,
            ..
        }
    ));
    // Non-finite values cannot be written as JSON numbers; null / overflow fail to parse.
    let e = Anfis::from_json(&edited(|v| {
        v["inputs"][0]["mfs"][0]["c"] = serde_json::Value::Null
    }))
    .unwrap_err();
    assert!(matches!(e, AnfisError::Json(_)));
    let text = small_fis().to_json().replacen("0.125", "1e999", 1);
    assert!(matches!(Anfis::from_json(&text), Err(AnfisError::Json(_))));
    let e = Anfis::from_json(&edited(|v| v["inputs"][0]["range"][1] = (-9.0).into())).unwrap_err();
    assert!(matches!(e, AnfisError::InvalidRange { .. }));
    let e = Anfis::from_json(&edited(|v| v["extra"] = 1.into())).unwrap_err();
    assert!(matches!(e, AnfisError::Json(_)));
    let e = Anfis::from_json(&edited(|v| v["inputs"] = serde_json::json!([]))).unwrap_err();
    assert!(matches!(e, AnfisError::InvalidStructure(_)));
    assert!(matches!(
        Anfis::from_json("not json"),
        Err(AnfisError::Json(_))
    ));
    assert!(matches!(Anfis::from_json("{}"), Err(AnfisError::Json(_))));
}

#[test]
fn constructor_rejects_non_finite_and_bad_widths() {
    let good = small_fis();
    let mut theta = good.consequents().to_vec();
    theta[5] = f64::NAN;
    assert!(matches!(
        Anfis::new(good.inputs().to_vec(), good.output().clone(), theta),
        Err(AnfisError::NonFiniteParameter(_))
    ));
    let mut inputs = good.inputs().to_vec();
    inputs[0].mfs[1].b = f64::INFINITY;
    assert!(matches!(
        Anfis::new(inputs, good.output().clone(), good.consequents().to_vec()),
        Err(AnfisError::NonFiniteParameter(_))
    ));
    let mut fis = good.clone();
    let mut alpha = fis.premise_params();
    alpha[3] = -0.1; // a of MF 2, input 1
    assert!(matches!(
        fis.set_premise_params(&alpha),
        Err(AnfisError::NonPositiveWidth {
            input: 0,
            mf: 1,
            ..
        })
    ));
    assert_eq!(fis, good);
    assert!(fis.set_input_names(&["a", "b"]).is_ok());
    assert!(fis.set_input_names(&["a"]).is_err());
    assert!(fis.set_output_name("").is_err());
    assert_eq!(fis.inputs()[1].name, "b");
}

// ---------------------------------------------------------------- recurrent use

/// A FIS whose rules all share one linear consequent is that linear model exactly.
fn linear_identifier(c: [f64; 5]) -> Anfis {
    let inputs = (0..4)
        .map(|j| InputVar {
            name: format!("in{}", j + 1),
            range: [-1.0, 1.0],
            mfs: vec![BellMf::new(1.0, 2.0, -1.0), BellMf::new(1.0, 2.0, 1.0)],
        })
        .collect();
    let theta = (0..16).flat_map(|_| c).collect();
    Anfis::new(
        inputs,
        OutputVar {
            name: "out1".into(),
            range: [-1.0, 1.0],
        },
        theta,
    )
    .unwrap()
}

#[test]
fn free_run_and_one_step_ahead() {
    // y(t) = 1.2 y(t-1) - 0.4 y(t-2) + 0.15 u(t-1) + 0.05 u(t-2)
    let c = [1.2, -0.4, 0.15, 0.05, 0.0];
    let fis = linear_identifier(c);
    let u: Vec<f64> = (0..60)
        .map(|t| if (t / 10) % 2 == 0 { 1.0 } else { -0.5 })
        .collect();
    let mut y = vec![0.1, 0.2];
    for t in 2..u.len() {
        y.push(c[0] * y[t - 1] + c[1] * y[t - 2] + c[2] * u[t - 1] + c[3] * u[t - 2]);
    }
    let free = simulate_free_run(&fis, &u, [y[0], y[1]]).unwrap();
    assert_eq!(free.len(), u.len());
    for (a, b) in free.iter().zip(&y) {
        assert!((a - b).abs() < 1e-12);
    }
    // One step ahead on measured data with a disturbance: follows the measurements.
    let mut ym = y.clone();
    ym[30] += 0.5;
    let osa = one_step_ahead(&fis, &u, &ym).unwrap();
    assert_eq!(osa.len(), u.len());
    assert_eq!(&osa[..2], &ym[..2]);
    assert!(
        (osa[31] - (c[0] * ym[30] + c[1] * ym[29] + c[2] * u[30] + c[3] * u[29])).abs() < 1e-12
    );
    // Stepwise free run equals the batch one.
    let mut run = FreeRun::new(&fis, [y[1], y[0]], [u[1], u[0]]).unwrap();
    for t in 2..u.len() {
        assert!((run.step(u[t]) - free[t]).abs() < 1e-15);
    }
    // Training pairs layout.
    let (inputs, targets) = identifier_data(&u, &y).unwrap();
    assert_eq!(targets.len(), u.len() - 2);
    assert_eq!(&inputs[..4], &[y[1], y[0], u[1], u[0]]);
    assert_eq!(targets[0], y[2]);
    // Wrong structure or lengths.
    let two = random_fis(&mut Rng(3), &[2, 2]);
    assert!(simulate_free_run(&two, &u, [0.0, 0.0]).is_err());
    assert!(one_step_ahead(&fis, &u, &y[..10]).is_err());
}

#[test]
fn identifier_learns_a_second_order_system() {
    // Nonlinear second-order plant with saturation, trained on a staircase, checked free-running.
    let mut rng = Rng(0xabc);
    let n = 800;
    let mut u = Vec::with_capacity(n);
    let mut level = 0.0;
    for t in 0..n {
        if t % 25 == 0 {
            level = rng.range(-1.0, 1.0);
        }
        u.push(level);
    }
    let plant = |y1: f64, y2: f64, u1: f64, u2: f64| {
        1.3 * y1 - 0.45 * y2 + 0.15 * (1.5 * u1).tanh() + 0.05 * u2
    };
    let mut y = vec![0.0, 0.0];
    for t in 2..n {
        y.push(plant(y[t - 1], y[t - 2], u[t - 1], u[t - 2]));
    }
    let (inputs, targets) = identifier_data(&u, &y).unwrap();
    let data = TrainingData::new(&inputs, &targets, 4).unwrap();
    let fis = Anfis::grid_init(&data, 2).unwrap();
    let res = fis
        .train(
            &data,
            &TrainOptions {
                epochs: 30,
                ..TrainOptions::default()
            },
        )
        .unwrap();
    assert!(res.best_rmse < 2e-4, "rmse {}", res.best_rmse);
    let osa = one_step_ahead(&res.fis, &u, &y).unwrap();
    let osa_rmse = (osa
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / n as f64)
        .sqrt();
    assert!((osa_rmse - res.best_rmse * ((n - 2) as f64 / n as f64).sqrt()).abs() < 1e-9);
    let free = simulate_free_run(&res.fis, &u, [y[0], y[1]]).unwrap();
    let free_err = free
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let y_span = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        free_err < 0.01 * y_span,
        "free-run error {free_err} of {y_span}"
    );
}
