//! The Nomoto model of the wave filter, identified from zig-zag manoeuvres of the Mariner.

use mariner::RudderMode;
use mariner::manoeuvres::{TrialConfig, zigzag};

/// Least squares of `T r' + r = K delta + b` over a zig-zag track: `r = K delta + b - T r'`,
/// with `r'` by central differences of the sampled yaw rate. Returns `(K, T, b)`.
fn fit_nomoto(rudder_deg: f64) -> (f64, f64, f64) {
    let config = TrialConfig {
        mode: RudderMode::InternalServo,
        zigzag_overshoots: 6,
        ..TrialConfig::default()
    };
    let result = zigzag(rudder_deg.to_radians(), rudder_deg.to_radians(), &config).unwrap();
    let track = &result.track;
    let mut normal = [[0.0_f64; 3]; 3];
    let mut rhs = [0.0_f64; 3];
    for w in track.windows(3) {
        let r_dot = (w[2].yaw_rate - w[0].yaw_rate) / (w[2].t - w[0].t);
        let row = [w[1].rudder, 1.0, -r_dot];
        for i in 0..3 {
            for j in 0..3 {
                normal[i][j] += row[i] * row[j];
            }
            rhs[i] += row[i] * w[1].yaw_rate;
        }
    }
    let x = solve3(normal, rhs);
    (x[0], x[2], x[1])
}

fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> [f64; 3] {
    for col in 0..3 {
        let pivot = (col..3)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..3 {
            let f = a[row][col] / a[col][col];
            for k in col..3 {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let s: f64 = (row + 1..3).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    x
}

#[test]
fn print_fit() {
    for a in [5.0, 10.0, 20.0] {
        let (k, t, b) = fit_nomoto(a);
        println!(
            "{a}/{a}: K = {k} 1/s, T = {t} s, b = {} deg/s",
            b.to_degrees()
        );
    }
}
