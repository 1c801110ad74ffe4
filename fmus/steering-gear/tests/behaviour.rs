//! Behaviour of the steering gear through its public API.

use approx::assert_abs_diff_eq;
use steering_gear::{
    Faults, ParamError, ParameterError, RelayConvention, SteeringGear, SteeringGearParams, deg,
    to_deg,
};

fn gear_with(params: SteeringGearParams, faults: Faults) -> SteeringGear {
    SteeringGear::new(params, faults, 0.0, 0.0, 0.0).unwrap()
}

fn healthy() -> SteeringGear {
    gear_with(SteeringGearParams::default(), Faults::NONE)
}

fn both_conventions() -> [SteeringGearParams; 2] {
    [
        SteeringGearParams::default(),
        SteeringGearParams {
            relay_convention: RelayConvention::DeadBandEdge,
            ..SteeringGearParams::default()
        },
    ]
}

/// Runs `duration` in steps of `dt` and returns the largest |rudder rate| seen, both as
/// reported by the model and as a finite difference of the rudder angle.
fn run_max_rate(gear: &mut SteeringGear, command: f64, duration: f64, dt: f64) -> (f64, f64) {
    let n = (duration / dt).round() as usize;
    let (mut reported, mut differenced) = (0.0_f64, 0.0_f64);
    for _ in 0..n {
        let before = gear.rudder_angle();
        gear.step(command, dt);
        reported = reported.max(gear.rudder_rate().abs());
        differenced = differenced.max(((gear.rudder_angle() - before) / dt).abs());
    }
    (reported, differenced)
}

#[test]
fn command_step_below_switch_on_threshold_moves_nothing() {
    for params in both_conventions() {
        let a_on = params.switch_on_threshold();
        for command in [0.8 * a_on, 0.999 * a_on, -0.999 * a_on] {
            let mut gear = gear_with(params, Faults::NONE);
            for _ in 0..2000 {
                gear.step(command, 0.01);
            }
            assert_eq!(gear.rudder_angle(), 0.0);
            assert_eq!(gear.telemotor_position(), 0.0);
            assert_eq!(gear.relay_state(), 0);
            assert_eq!(gear.rudder_rate(), 0.0);
        }
    }
    // The brief's example: 0.8 deg with the default thresholds (a_on = 0.9 deg).
    let mut gear = healthy();
    gear.step(deg(0.8), 30.0);
    assert_eq!(gear.rudder_angle(), 0.0);
    // ... while a step just above a_on does move.
    let mut gear = healthy();
    gear.step(deg(0.95), 30.0);
    assert!(gear.rudder_angle() > 0.0);
}

/// First time the rudder reaches `level` after a step command, by fine stepping.
fn first_crossing(params: SteeringGearParams, command: f64, level: f64, dt: f64) -> f64 {
    let mut gear = gear_with(params, Faults::NONE);
    let mut prev = (0.0, gear.rudder_angle());
    for _ in 0..(20.0 / dt) as usize {
        gear.step(command, dt);
        let now = (gear.time(), gear.rudder_angle());
        if now.1 >= level {
            // Linear interpolation inside the last fine step.
            return prev.0 + (level - prev.1) / (now.1 - prev.1) * (now.0 - prev.0);
        }
        prev = now;
    }
    panic!("rudder never reached {level}");
}

#[test]
fn ten_degree_step_reaches_nine_degrees_in_about_five_seconds() {
    // Measured: 4.7723 s (CentredHysteresis), 4.9070 s (DeadBandEdge).
    for params in both_conventions() {
        let t9 = first_crossing(params, deg(10.0), deg(9.0), 1e-4);
        assert!((4.0..=6.0).contains(&t9), "t9 = {t9}");

        // Closed form: the telemotor ramps at K1 until e1 = a_off (the lag e2 stays inside the
        // band since K1/K2 = 5.6 deg < PB), then the lag decays with time constant 1/K2.
        let (k1, k2) = (params.k1(), params.k2());
        let stop = deg(10.0) - params.switch_off_threshold();
        let t_stop = stop / k1;
        let lag_at_stop = k1 / k2 * (1.0 - (-k2 * t_stop).exp());
        let expected = t_stop + (lag_at_stop / (stop - deg(9.0))).ln() / k2;
        assert_abs_diff_eq!(t9, expected, epsilon = 1e-6);
    }
}

#[test]
fn healthy_slew_rate_is_limited_by_the_telemotor() {
    let mut gear = healthy();
    let (reported, differenced) = run_max_rate(&mut gear, deg(30.0), 15.0, 1e-3);
    let limit = deg(4.0);
    assert!(reported <= limit * (1.0 + 1e-12), "{}", to_deg(reported));
    assert!(
        differenced <= limit * (1.0 + 1e-12),
        "{}",
        to_deg(differenced)
    );
    // It approaches min(K1, N) = 4 deg/s during the 7.5 s slew.
    assert!(reported > deg(3.9), "{}", to_deg(reported));
}

#[test]
fn k1_fault_slows_the_slew() {
    let faults = Faults {
        f1: 0.3,
        t1: 0.0,
        ..Faults::NONE
    };
    let mut gear = gear_with(SteeringGearParams::default(), faults);
    let (reported, differenced) = run_max_rate(&mut gear, deg(30.0), 40.0, 1e-3);
    let limit = 0.3 * deg(4.0);
    assert!(reported <= limit * (1.0 + 1e-12), "{}", to_deg(reported));
    assert!(
        differenced <= limit * (1.0 + 1e-12),
        "{}",
        to_deg(differenced)
    );
    assert!(reported > 0.95 * limit, "{}", to_deg(reported));
}

#[test]
fn k2_fault_lowers_the_maximum_rudder_rate() {
    // With f2 = 0.3 the rudder saturates at f2 * N = 1.5 deg/s, below the telemotor's 4 deg/s.
    let faults = Faults {
        f2: 0.3,
        t2: 0.0,
        ..Faults::NONE
    };
    let mut gear = gear_with(SteeringGearParams::default(), faults);
    let (reported, differenced) = run_max_rate(&mut gear, deg(30.0), 10.0, 1e-3);
    let limit = 0.3 * deg(5.0);
    assert!(reported <= limit * (1.0 + 1e-12), "{}", to_deg(reported));
    assert!(
        differenced <= limit * (1.0 + 1e-9),
        "{}",
        to_deg(differenced)
    );
    assert_abs_diff_eq!(reported, limit, epsilon = 1e-12);
}

#[test]
fn static_error_stays_within_switch_off_threshold() {
    for params in both_conventions() {
        let a_off = params.switch_off_threshold();
        let mut gear = gear_with(params, Faults::NONE);
        for command in [
            deg(10.0),
            deg(-7.0),
            deg(3.0),
            deg(25.0),
            deg(23.0),
            deg(-1.2),
        ] {
            gear.step(command, 40.0);
            let error = (gear.rudder_angle() - command).abs();
            assert!(error <= a_off + 1e-9, "command {command}: error {error}");
            // The telemotor stops exactly on the switch-off threshold of the relay.
            assert_abs_diff_eq!(
                (gear.telemotor_position() - command).abs(),
                a_off,
                epsilon = 1e-15
            );
            assert_eq!(gear.relay_state(), 0);
        }
    }
}

#[test]
fn hysteresis_keeps_the_relay_off_for_small_corrections() {
    let mut gear = healthy();
    gear.step(deg(10.0), 30.0);
    let parked = gear.telemotor_position();
    // Error after parking is a_off = 0.1 deg; nudging the command by 0.7 deg keeps |e1| < a_on.
    gear.step(deg(10.7), 30.0);
    assert_eq!(gear.telemotor_position(), parked);
    gear.step(deg(9.3), 30.0);
    assert_eq!(gear.telemotor_position(), parked);
    // A nudge to |e1| >= a_on moves it again, and it parks a_off short of the new command.
    gear.step(deg(10.9), 30.0);
    assert_abs_diff_eq!(
        gear.telemotor_position(),
        deg(10.9) - deg(0.1),
        epsilon = 1e-14
    );
}

#[test]
fn hard_over_limits_the_rudder() {
    let hard_over = deg(35.0);
    for params in both_conventions() {
        let a_off = params.switch_off_threshold();
        for sign in [1.0, -1.0] {
            let mut gear = gear_with(params, Faults::NONE);
            let mut extreme = 0.0_f64;
            for _ in 0..400 {
                gear.step(sign * deg(50.0), 0.1);
                extreme = extreme.max(gear.rudder_angle().abs());
                assert!(gear.telemotor_position().abs() <= hard_over);
            }
            assert!(extreme <= hard_over);
            assert!(
                (gear.rudder_angle() - sign * hard_over).abs() <= a_off + 1e-9,
                "{}",
                to_deg(gear.rudder_angle())
            );
            assert_eq!(gear.commanded_rudder(), sign * hard_over);
        }
    }
}

#[test]
fn response_is_odd_in_the_command() {
    let mut up = healthy();
    let mut down = healthy();
    for (command, duration) in [(deg(12.0), 3.3), (deg(-4.0), 2.1), (deg(1.5), 5.0)] {
        up.step(command, duration);
        down.step(-command, duration);
        assert_eq!(up.rudder_angle(), -down.rudder_angle());
        assert_eq!(up.relay_state(), -down.relay_state());
    }
}

/// Piecewise-constant command of the mixed scenario, with the segment ends.
const SCENARIO: [(f64, f64); 5] = [
    (20.0, 4.0),
    (-15.0, 11.0),
    (5.0, 15.0),
    (5.5, 17.0),
    (-30.0, 20.0),
];

/// Starts saturated (lag 12 deg > PB) and has a K2 fault that makes the telemotor outrun the
/// rudder (band exit) and a K1 fault that lets the rudder catch up again (band entry); both
/// onsets fall inside command segments.
fn scenario_gear() -> SteeringGear {
    let faults = Faults {
        f1: 0.5,
        t1: 8.5123,
        f2: 0.5,
        t2: 4.5432,
    };
    SteeringGear::new(
        SteeringGearParams::default(),
        faults,
        0.0,
        deg(10.0),
        deg(-2.0),
    )
    .unwrap()
}

fn command_at(t: f64) -> f64 {
    let (command, _) = SCENARIO
        .iter()
        .find(|(_, end)| t < *end - 1e-9)
        .copied()
        .unwrap_or(SCENARIO[SCENARIO.len() - 1]);
    deg(command)
}

fn assert_same(a: &SteeringGear, b: &SteeringGear, what: &str) {
    assert_abs_diff_eq!(a.time(), b.time(), epsilon = 1e-12);
    assert_abs_diff_eq!(a.rudder_angle(), b.rudder_angle(), epsilon = 1e-12);
    assert_abs_diff_eq!(
        a.telemotor_position(),
        b.telemotor_position(),
        epsilon = 1e-12
    );
    assert_eq!(a.relay_state(), b.relay_state(), "{what}");
}

#[test]
fn result_does_not_depend_on_the_step_size() {
    let mut coarse = scenario_gear();
    let mut fine = scenario_gear();
    let mut irregular = scenario_gear();
    let pattern: [f64; 5] = [0.37, 0.0011, 0.05, 0.2, 0.013];
    let mut k = 0;
    let (mut max_lag, mut relay_offs, mut entries, mut exits) = (0.0_f64, 0, 0, 0);
    let pb = SteeringGearParams::default().proportional_band;
    let mut start = 0.0;
    for (command, end) in SCENARIO {
        let command = deg(command);
        coarse.step(command, end - start);
        for _ in 0..((end - start) / 1e-3).round() as usize {
            let (relay, lag) = (
                fine.relay_state(),
                fine.telemotor_position() - fine.rudder_angle(),
            );
            fine.step(command, 1e-3);
            let new_lag = fine.telemotor_position() - fine.rudder_angle();
            max_lag = max_lag.max(new_lag.abs());
            relay_offs += usize::from(relay != 0 && fine.relay_state() == 0);
            entries += usize::from(lag.abs() >= pb && new_lag.abs() < pb);
            exits += usize::from(lag.abs() < pb && new_lag.abs() >= pb);
        }
        while irregular.time() < end - 1e-12 {
            let dt = pattern[k % pattern.len()].min(end - irregular.time());
            irregular.step(command, dt);
            k += 1;
        }
        assert_same(&coarse, &fine, "coarse vs fine");
        assert_same(&coarse, &irregular, "coarse vs irregular");
        start = end;
    }
    // The scenario really exercised the events it is meant to test.
    assert!(max_lag > pb, "never saturated: {max_lag} vs {pb}");
    assert!(entries >= 2, "band entries: {entries}");
    assert!(exits >= 1, "band exits: {exits}");
    assert!(relay_offs >= 2, "relay switch-offs: {relay_offs}");
}

#[test]
fn one_step_equals_hundred_steps_in_every_window() {
    // Windows of 0.1 s along the whole scenario: some contain a relay switch, a band crossing
    // or a fault onset, and each must give the same result as 100 steps of 1 ms.
    let mut gear = scenario_gear();
    for _ in 0..160 {
        let command = command_at(gear.time());
        let mut split = gear.clone();
        gear.step(command, 0.1);
        for _ in 0..100 {
            split.step(command, 0.001);
        }
        assert_same(&gear, &split, "window");
        gear = split;
    }
}

/// Independent reference: explicit Euler with a tiny step, relay evaluated every step.
fn brute_force(faults: Faults, t_end: f64) -> (f64, f64) {
    let p = SteeringGearParams::default();
    let (a_on, a_off, pb, hard_over) = (
        p.switch_on_threshold(),
        p.switch_off_threshold(),
        p.proportional_band,
        p.hard_over,
    );
    let (mut telemotor, mut rudder, mut relay) = (deg(10.0), deg(-2.0), 0_i32);
    let h = 1e-5;
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        let t = i as f64 * h;
        let e1 = command_at(t).clamp(-hard_over, hard_over) - telemotor;
        relay = match relay {
            1 if e1 <= -a_on => -1,
            1 if e1 <= a_off => 0,
            -1 if e1 >= a_on => 1,
            -1 if e1 >= -a_off => 0,
            0 if e1 >= a_on => 1,
            0 if e1 <= -a_on => -1,
            s => s,
        };
        let k1 = p.k1() * if t >= faults.t1 { faults.f1 } else { 1.0 };
        let k2 = p.k2() * if t >= faults.t2 { faults.f2 } else { 1.0 };
        let rudder_rate = k2 * (telemotor - rudder).clamp(-pb, pb);
        telemotor += h * k1 * f64::from(relay);
        rudder += h * rudder_rate;
    }
    (telemotor, rudder)
}

#[test]
fn agrees_with_brute_force_integration() {
    let t_end = 14.0;
    let mut gear = scenario_gear();
    while gear.time() < t_end - 1e-9 {
        let command = command_at(gear.time());
        gear.step(command, 0.25);
    }
    let (telemotor, rudder) = brute_force(*gear.faults(), t_end);
    assert_abs_diff_eq!(gear.telemotor_position(), telemotor, epsilon = 1e-5);
    assert_abs_diff_eq!(gear.rudder_angle(), rudder, epsilon = 1e-5);
}

#[test]
fn rudder_rate_is_the_derivative_of_the_rudder_angle() {
    let mut gear = scenario_gear();
    let h = 1e-7;
    for _ in 0..60 {
        let command = command_at(gear.time());
        gear.step(command, 0.2);
        let mut probe = gear.clone();
        probe.step(command, h);
        let slope = (probe.rudder_angle() - gear.rudder_angle()) / h;
        assert_abs_diff_eq!(gear.rudder_rate(), slope, epsilon = 1e-7);
        let slope = (probe.telemotor_position() - gear.telemotor_position()) / h;
        // The relay may switch off inside the probe step, so only check when it did not.
        if probe.relay_state() == gear.relay_state() {
            assert_abs_diff_eq!(gear.telemotor_speed(), slope, epsilon = 1e-9);
        }
    }
}

#[test]
fn faults_set_at_run_time_act_at_their_onset() {
    // Healthy until t = 5 at rest; then a 35 deg command, and a K1 fault with onset 7.25 s set
    // during the run. One 5 s step spans the onset.
    let mut gear = healthy();
    gear.step(0.0, 5.0);
    gear.set_faults(Faults {
        f1: 0.5,
        t1: 7.25,
        ..Faults::NONE
    })
    .unwrap();
    assert_eq!(gear.k1_effective(), deg(4.0));
    let mut probe = gear.clone();
    gear.step(deg(35.0), 5.0);
    // 4 deg/s for 2.25 s, then 2 deg/s for 2.75 s.
    assert_abs_diff_eq!(gear.telemotor_position(), deg(9.0 + 5.5), epsilon = 1e-14);
    assert_abs_diff_eq!(gear.telemotor_speed(), deg(2.0), epsilon = 1e-15);

    // The same with fine steps, watching the speed switch.
    while probe.time() < 10.0 - 1e-9 {
        probe.step(deg(35.0), 0.01);
        let expected = if probe.time() < 7.25 { 4.0 } else { 2.0 };
        assert_abs_diff_eq!(probe.telemotor_speed(), deg(expected), epsilon = 1e-15);
    }
    assert_same(&gear, &probe, "fault run");

    // A rudder-gain fault whose onset already passed acts immediately.
    gear.set_faults(Faults {
        f2: 0.0,
        t2: 1.0,
        ..*gear.faults()
    })
    .unwrap();
    assert_eq!(gear.rudder_rate(), 0.0);
    let frozen = gear.rudder_angle();
    gear.step(deg(35.0), 3.0);
    // The telemotor still moves; the rudder does not (up to rounding of delta_t - e2).
    assert_abs_diff_eq!(gear.rudder_angle(), frozen, epsilon = 1e-15);
    assert!(gear.telemotor_position() > deg(20.0));
}

#[test]
fn dead_loops_do_not_hang() {
    let faults = Faults {
        f1: 0.0,
        t1: 0.5,
        f2: 0.0,
        t2: 1.0,
    };
    let mut gear = gear_with(SteeringGearParams::default(), faults);
    gear.step(deg(30.0), 0.75);
    let telemotor = gear.telemotor_position();
    assert_abs_diff_eq!(telemotor, deg(2.0), epsilon = 1e-15);
    gear.step(deg(30.0), 0.5);
    let rudder = gear.rudder_angle();
    gear.step(deg(-30.0), 100.0);
    assert_eq!(gear.telemotor_position(), telemotor);
    assert_eq!(gear.rudder_angle(), rudder);
}

#[test]
fn start_time_and_start_values_are_honoured() {
    let mut gear = SteeringGear::new(
        SteeringGearParams::default(),
        Faults::NONE,
        100.0,
        deg(5.0),
        deg(5.0),
    )
    .unwrap();
    assert_eq!(gear.time(), 100.0);
    assert_eq!(gear.rudder_angle(), deg(5.0));
    // Held command equals the start position: nothing moves.
    gear.step(gear.commanded_rudder(), 10.0);
    assert_eq!(gear.time(), 110.0);
    assert_eq!(gear.rudder_angle(), deg(5.0));

    gear.set_time(3.0).unwrap();
    gear.set_state(deg(1.0), deg(-1.0), 1).unwrap();
    assert_eq!(gear.time(), 3.0);
    assert_eq!(gear.relay_state(), 1);
    assert_eq!(gear.telemotor_speed(), deg(4.0));
    assert!(gear.set_state(0.0, 0.0, 2).is_err());
    assert!(gear.set_time(f64::NAN).is_err());
}

#[test]
fn invalid_parameters_are_named() {
    let p = SteeringGearParams::default();
    let cases: [(SteeringGearParams, &str); 9] = [
        (
            SteeringGearParams {
                dead_band: f64::NAN,
                ..p
            },
            "dead_band",
        ),
        (
            SteeringGearParams {
                hysteresis: 0.0,
                ..p
            },
            "hysteresis",
        ),
        (
            SteeringGearParams {
                hysteresis: deg(1.5),
                ..p
            },
            "dead_band/hysteresis",
        ),
        (
            SteeringGearParams {
                telemotor_speed_k1: -1.0,
                ..p
            },
            "telemotor_speed_k1",
        ),
        (
            SteeringGearParams {
                proportional_band: 0.0,
                ..p
            },
            "proportional_band",
        ),
        (
            SteeringGearParams {
                max_rudder_rate: f64::INFINITY,
                ..p
            },
            "max_rudder_rate",
        ),
        (
            SteeringGearParams {
                hard_over: -0.1,
                ..p
            },
            "hard_over",
        ),
        (
            SteeringGearParams {
                max_rudder_rate: 1e-300,
                proportional_band: 1e300,
                ..p
            },
            "max_rudder_rate / proportional_band",
        ),
        (
            SteeringGearParams {
                hysteresis: deg(1.5),
                relay_convention: RelayConvention::DeadBandEdge,
                ..p
            },
            "dead_band/hysteresis",
        ),
    ];
    for (params, name) in cases {
        let err = params.validate().unwrap_err();
        assert_eq!(err.parameter(), name, "{err}");
        assert!(SteeringGear::new(params, Faults::NONE, 0.0, 0.0, 0.0).is_err());
    }
    // Hysteresis equal to the dead band is the edge case a_off = 0, still valid.
    SteeringGearParams {
        hysteresis: p.dead_band,
        ..p
    }
    .validate()
    .unwrap();

    let bad_faults = [
        (
            Faults {
                f1: -0.1,
                ..Faults::NONE
            },
            "f1",
        ),
        (
            Faults {
                t1: f64::NAN,
                ..Faults::NONE
            },
            "t1",
        ),
        (
            Faults {
                f2: f64::INFINITY,
                ..Faults::NONE
            },
            "f2",
        ),
        (
            Faults {
                t2: f64::NEG_INFINITY,
                ..Faults::NONE
            },
            "t2",
        ),
    ];
    let mut gear = healthy();
    for (faults, name) in bad_faults {
        assert_eq!(faults.validate().unwrap_err().parameter(), name);
        assert_eq!(gear.set_faults(faults).unwrap_err().parameter(), name);
        assert_eq!(
            *gear.faults(),
            Faults::NONE,
            "rejected faults must not stick"
        );
    }
    let err = SteeringGear::new(p, Faults::NONE, f64::NAN, 0.0, 0.0).unwrap_err();
    assert_eq!(err.parameter(), "start_time");
    assert!(matches!(
        SteeringGear::new(p, Faults::NONE, 0.0, 0.0, f64::INFINITY),
        Err(ParamError::Parameter(ParameterError::NotFinite {
            name: "rudder0",
            ..
        }))
    ));
    assert!(err.to_string().contains("start_time"));
}

#[test]
fn serde_round_trip_continues_bit_identically() {
    let mut gear = scenario_gear();
    while gear.time() < 4.4 {
        let command = command_at(gear.time());
        gear.step(command, 0.07);
    }
    let json = serde_json::to_string(&gear).unwrap();
    let mut restored: SteeringGear = serde_json::from_str(&json).unwrap();
    assert_eq!(restored, gear);
    for _ in 0..150 {
        let command = command_at(gear.time());
        gear.step(command, 0.07);
        restored.step(command, 0.07);
        assert_eq!(
            restored.rudder_angle().to_bits(),
            gear.rudder_angle().to_bits()
        );
    }
    assert_eq!(restored, gear);

    let params: SteeringGearParams =
        serde_json::from_str(&serde_json::to_string(gear.params()).unwrap()).unwrap();
    assert_eq!(&params, gear.params());
}

#[test]
fn degenerate_inputs_are_harmless() {
    let mut gear = healthy();
    gear.step(deg(10.0), 1.0);
    let snapshot = gear.clone();
    gear.step(deg(10.0), 0.0);
    gear.step(deg(10.0), -1.0);
    gear.step(deg(10.0), f64::NAN);
    assert_eq!(gear, snapshot);
    // A NaN command holds the previous one.
    let mut held = snapshot.clone();
    gear.step(f64::NAN, 2.0);
    held.step(deg(10.0), 2.0);
    assert_eq!(gear, held);
}

#[test]
fn a_rudder_offset_moves_the_rudder_from_its_onset_and_not_the_gear() {
    use steering_gear::RudderOffset;
    let run = |offset: RudderOffset| {
        let mut gear =
            SteeringGear::new(SteeringGearParams::default(), Faults::NONE, 0.0, 0.0, 0.0).unwrap();
        gear.set_rudder_offset(offset).unwrap();
        (0..600)
            .map(|n| {
                let command = deg(10.0) * (0.05 * f64::from(n)).sin();
                gear.step(command, 0.1);
                (gear.time(), gear.rudder_angle(), gear.telemotor_position())
            })
            .collect::<Vec<_>>()
    };
    let healthy = run(RudderOffset::NONE);
    let slipped = run(RudderOffset {
        size: deg(3.0),
        onset: 20.0,
    });
    for ((t, rudder, telemotor), (_, rudder_slipped, telemotor_slipped)) in
        healthy.iter().zip(&slipped)
    {
        // The loops do not see it: the telemotor is the same bit for bit.
        assert_eq!(telemotor.to_bits(), telemotor_slipped.to_bits(), "t = {t}");
        if *t < 20.0 - 1e-9 {
            assert_eq!(rudder.to_bits(), rudder_slipped.to_bits(), "t = {t}");
        } else {
            assert_eq!(*rudder_slipped, rudder + deg(3.0), "t = {t}");
        }
    }
    // A zero offset of either sign is no fault: the same rudder, bit for bit.
    for zero in [0.0, -0.0] {
        let unchanged = run(RudderOffset {
            size: zero,
            onset: 0.0,
        });
        assert_eq!(unchanged, healthy);
    }
    let mut gear =
        SteeringGear::new(SteeringGearParams::default(), Faults::NONE, 0.0, 0.0, 0.0).unwrap();
    // Non-finite values are refused by name and change nothing.
    let error = gear
        .set_rudder_offset(RudderOffset {
            size: f64::NAN,
            onset: 0.0,
        })
        .unwrap_err();
    assert!(error.to_string().contains("rudder_offset"), "{error}");
    assert_eq!(gear.rudder_offset(), &RudderOffset::NONE);
}
