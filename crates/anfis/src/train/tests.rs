//! The trainer's least squares and gradient against direct evaluations over a materialised
//! regressor and the FIS's own analytic gradient.

use nalgebra::DMatrix;

use super::trainer::Trainer;
use crate::data::TrainingData;
use crate::fis::Anfis;
use crate::lse::{MATLAB_RIDGE, ridge_least_squares};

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
