//! The Nomoto model of the wave filter, identified from a 10/10 zig-zag of the Mariner.
//!
//! The zig-zag runs the plain Mariner model at its design speed (15 kn) with MSS's rudder servo
//! (5 deg/s), sampled every 0.05 s over six overshoots; `T r' + r = K delta + b` is fitted by
//! least squares on the actual rudder angle and yaw rate, `r'` by central differences. The
//! fit gives K = 0.0542 1/s, T = 23.95 s (5/5: 0.070 and 28.8 s; 20/20: 0.034 and 18.5 s,
//! the hull being nonlinear), and `-b/K` = -1.09 deg, the trim rudder.

use mariner::RudderMode;
use mariner::manoeuvres::{TrialConfig, zigzag};
use rcs::WaveFilterParams;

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
            let pivot_row = a[col];
            for (x, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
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
fn the_shipped_nomoto_model_is_the_10_10_zigzag_fit() {
    let (k, t, b) = fit_nomoto(10.0);
    println!(
        "10/10 zig-zag: K = {k:.5} 1/s, T = {t:.3} s, b = {:.4} deg/s",
        b.to_degrees()
    );
    // The project's sign: a positive rudder gives a positive yaw rate.
    assert!(k > 0.0 && t > 0.0);
    let shipped = WaveFilterParams::default();
    assert!(
        (shipped.nomoto_gain / k - 1.0).abs() < 0.05,
        "K: shipped {}, fit {k}",
        shipped.nomoto_gain
    );
    assert!(
        (shipped.nomoto_time_constant / t - 1.0).abs() < 0.05,
        "T: shipped {}, fit {t}",
        shipped.nomoto_time_constant
    );
    // The bias is the hull's: the rudder that holds a straight course, about -1.1 deg.
    let trim = -b / k;
    assert!(
        (trim.to_degrees() + 1.1).abs() < 0.1,
        "{}",
        trim.to_degrees()
    );
}

#[test]
fn a_positive_rudder_turns_the_mariner_to_starboard() {
    let config = TrialConfig::default();
    let result = zigzag(10f64.to_radians(), 10f64.to_radians(), &config).unwrap();
    let first_turn = result
        .track
        .iter()
        .find(|p| p.t > 20.0)
        .expect("the zig-zag lasts longer");
    assert!(first_turn.rudder > 0.0 && first_turn.yaw_rate > 0.0 && first_turn.heading > 0.0);
}
