//! 500 hybrid-learning epochs on 5919 synthetic identifier pairs (the paper's problem size:
//! 4 inputs x 2 MFs, 16 rules, 104 parameters).
//!
//! The data come from a deterministic simulation of a saturated, rate-limited actuator with a
//! dead zone (a stand-in for the steering gear) driven by a pseudo-random staircase command
//! from a seeded xorshift generator: 5921 samples -> 5919 pairs
//! `[y(t-1), y(t-2), u(t-1), u(t-2)] -> y(t)`.

use std::hint::black_box;
use std::time::Duration;

use anfis::recurrent::identifier_data;
use anfis::{Anfis, TrainOptions, TrainingData};
use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};

struct XorShift(u64);

impl XorShift {
    fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Command staircase (deg) and actuator response (deg), `n` samples at 0.1 s.
fn actuator_signals(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let dt = 0.1;
    let (hard_over, rate, gain, dead_zone) = (35.0, 2.33, 0.9, 0.5);
    let mut u = Vec::with_capacity(n);
    let mut y = Vec::with_capacity(n);
    let (mut level, mut hold) = (0.0, 0usize);
    let (mut yv, mut vel) = (0.0f64, 0.0f64);
    for _ in 0..n {
        if hold == 0 {
            level = (rng.next_f64() * 2.0 - 1.0) * 40.0;
            hold = 20 + (rng.next_f64() * 130.0) as usize;
        }
        hold -= 1;
        let cmd = level;
        u.push(cmd);
        y.push(yv);
        // Second-order-ish: dead zone + saturation on the error, rate limit, first-order lag
        // of the rate.
        let e = cmd.clamp(-hard_over, hard_over) - yv;
        let e = if e.abs() <= dead_zone {
            0.0
        } else {
            e - dead_zone * e.signum()
        };
        let demand = (gain * e).clamp(-rate, rate);
        vel += dt / 0.3 * (demand - vel);
        yv += dt * vel;
    }
    (u, y)
}

fn bench_train(c: &mut Criterion) {
    let (u, y) = actuator_signals(5921);
    let (inputs, targets) = identifier_data(&u, &y).unwrap();
    let data = TrainingData::new(&inputs, &targets, 4).unwrap();
    assert_eq!(data.len(), 5919);
    let fis = Anfis::grid_init(&data, 2).unwrap();
    let opts = TrainOptions::default();
    assert_eq!(opts.epochs, 500);
    let mut group = c.benchmark_group("anfis");
    // One training run per sample (~1 s each): flat sampling, 10 samples.
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("train_500_epochs_5919_pairs_4x2mf", |b| {
        b.iter(|| {
            let r = fis.train(black_box(&data), black_box(&opts)).unwrap();
            black_box(r.best_rmse)
        })
    });
    group.finish();
}

criterion_group!(benches, bench_train);
criterion_main!(benches);
