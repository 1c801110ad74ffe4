//! Real-time pacing over ten minutes: at real time x 1 the studio's simulated clock stays
//! within 50 ms of the wall clock at every communication point. It takes ten minutes of wall
//! time, so `cargo test` skips it and the test command runs it last, alone on the machine, in
//! release: `cargo test --release --test studio_pacing -- --ignored --nocapture`.

mod studio_common;

use serde_json::json;
use std::time::{Duration, Instant};
use studio_common::*;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "ten minutes of wall time; the test command runs it last, alone"]
async fn at_real_time_the_simulated_clock_stays_within_50_ms_of_the_wall_clock_for_10_minutes() {
    let minutes: f64 = std::env::var("STUDIO_PACING_MINUTES")
        .ok()
        .and_then(|m| m.parse().ok())
        .unwrap_or(10.0);
    let studio = start_experiments().await;
    let mut socket = connect(studio.address).await;
    let token = session_with(&mut socket, "b6-1", Some(minutes * 60.0 + 60.0)).await;
    send(&mut socket, json!({"type": "speed", "value": 1})).await;
    send(&mut socket, json!({"type": "play"})).await;
    let started = Instant::now();
    // The page reads its frames all along, as a browser does.
    let reader = tokio::spawn(async move {
        let mut frames = 0u64;
        loop {
            next_of(&mut socket, "frame", 5).await;
            frames += 1;
            if frames % 1800 == 0 {
                println!("{frames} frames");
            }
        }
    });
    let mut worst = 0.0f64;
    while started.elapsed() < Duration::from_secs_f64(minutes * 60.0) {
        tokio::time::sleep(Duration::from_secs(30)).await;
        let reply = get(studio.address, &format!("/api/sessions/{token}/status")).await;
        let status: serde_json::Value = serde_json::from_slice(&reply.body).unwrap();
        let wall = started.elapsed().as_secs_f64();
        let simulated = status["time"].as_f64().unwrap();
        worst = status["drift_max"].as_f64().unwrap();
        println!(
            "wall {wall:8.3} s  simulated {simulated:8.1} s  drift now {:+.4} s  worst {worst:.4} s (at {} s)  points {}  frames skipped {}  histories {}",
            status["drift_last"].as_f64().unwrap(),
            status["drift_max_at"],
            status["paced_points"],
            status["frames_dropped"],
            status["histories_sent"]
        );
        // Between points the simulated clock waits for the next one (0.1 s).
        assert!(
            (wall - simulated).abs() < 0.15,
            "wall {wall} s, simulated {simulated} s"
        );
    }
    reader.abort();
    println!(
        "over {minutes} minutes: the largest drift at a point {:.1} ms",
        worst * 1000.0
    );
    assert!(worst < 0.05, "drift {worst} s");
}
