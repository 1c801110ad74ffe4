//! One step of the plain hull model, and one hour of simulated time through the FMU's C
//! interface (fmi2SetReal, fmi2DoStep, fmi2GetReal every 0.1 s, as an importer calls them).
//!
//! Run with `cargo build --release -p mariner-fmu && cargo bench -p mariner-fmu`: the C-interface
//! benchmark loads `target/release/libmariner_fmu.so`.

use criterion::{Criterion, criterion_group, criterion_main};
use fmi2_harness::{Fmu, OK};
use mariner::{HullParams, InitialConditions, Mariner, RudderMode};
use mariner_fmu::vr;
use std::hint::black_box;

fn model_step(c: &mut Criterion) {
    let mut ship = Mariner::new(
        HullParams::default(),
        RudderMode::Direct,
        InitialConditions::default(),
        mariner::DEFAULT_INTEGRATOR_STEP,
        0.0,
    )
    .expect("valid defaults");
    c.bench_function("mariner model step 0.1 s (2 RK4 sub-steps)", |b| {
        b.iter(|| ship.step(black_box(0.1), black_box(0.1)))
    });
}

fn one_hour_through_the_c_interface(c: &mut Criterion) {
    let fmu = Fmu::load("mariner_fmu", &mariner_fmu::MODEL_INFO);
    let outputs = [vr::psi, vr::r, vr::U, vr::north, vr::east];
    let mut group = c.benchmark_group("mariner FMU");
    group.sample_size(10);
    group.bench_function("1 h simulated, h = 0.1 s, through the C ABI", |b| {
        b.iter(|| {
            let instance = fmu.instantiate("bench");
            instance.initialize(0.0, None);
            let mut psi = 0.0;
            for n in 0..36_000 {
                let t = n as f64 * 0.1;
                // A course-keeping-like rudder so the hull is not trivially at rest.
                let rudder = if (n / 600) % 2 == 0 { 0.1 } else { -0.1 };
                assert_eq!(instance.set_real(&[vr::delta], &[rudder]), OK);
                assert_eq!(instance.do_step(t, 0.1), OK);
                psi = instance.get_real(&outputs).expect("outputs")[0];
            }
            black_box(psi)
        })
    });
    group.finish();
}

criterion_group!(benches, model_step, one_hour_through_the_c_interface);
criterion_main!(benches);
