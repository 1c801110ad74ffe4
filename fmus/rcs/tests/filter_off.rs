//! With the wave filter off, the controller is bit for bit the controller before the filter
//! existed: a closed run's whole output is compared with a digest recorded from the code
//! without any filter (the commit before the filter was added).

mod common;

use mariner::{DEFAULT_INTEGRATOR_STEP, HullParams, InitialConditions, Mariner, RudderMode};
use rcs::{CompensatorKind, RcsConfig, RcsController, RcsInputs};

/// FNV-1a over the bits of every output of every sample.
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn add(&mut self, value: f64) {
        for byte in value.to_bits().to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}

/// 300 s of course keeping and a 20 deg course change on the Mariner (the rudder set to the
/// command, no gear), with a stand-in wave yaw of 1 deg at 0.9 rad/s on the measured heading
/// and C1 on: every output of every sample goes into the digest.
fn closed_run_digest(config: RcsConfig) -> u64 {
    let mut controller = RcsController::new(config, common::identifier()).unwrap();
    let mut ship = Mariner::new(
        HullParams::default(),
        RudderMode::Direct,
        InitialConditions::default(),
        DEFAULT_INTEGRATOR_STEP,
        0.0,
    )
    .unwrap();
    let mut digest = Digest::new();
    let mut rudder = 0.0;
    for k in 0..3000 {
        let t = k as f64 * 0.1;
        let wave = 1f64.to_radians() * (0.9 * t).sin();
        let psi_d = if t < 100.0 { 0.0 } else { 20f64.to_radians() };
        let out = controller.sample(RcsInputs {
            psi: ship.heading() + wave,
            r: ship.yaw_rate(),
            delta_measured: rudder,
            psi_d,
        });
        for value in [out.delta_c, out.u, out.c, out.d, out.delta_hat, out.psi_ref] {
            digest.add(value);
        }
        rudder = out.delta_c;
        ship.step(rudder, 0.1);
    }
    digest.0
}

fn config() -> RcsConfig {
    let mut config = RcsConfig::default();
    config.compensator.on = true;
    config.compensator.selector = CompensatorKind::C1;
    config
}

#[test]
fn with_the_filter_off_a_closed_run_is_bit_identical_to_the_controller_without_one() {
    let digest = closed_run_digest(config());
    println!("digest {digest:#018x}");
    assert_eq!(digest, RECORDED);
}

/// Printed by the test above on the commit before the wave filter.
const RECORDED: u64 = 0x7018_6cfb_b562_b82c;
