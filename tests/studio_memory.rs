//! A 24 h run in the studio holds its memory flat: the plots' history is bounded (older
//! samples decimated) and the results go to disk as they are made. A test binary of its own,
//! so that the process's resident memory is the studio's alone.

mod studio_common;

use serde_json::json;
use std::time::{Duration, Instant};
use studio_common::*;

/// The resident memory of this process, bytes.
fn resident() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_24_hour_run_holds_memory_flat() {
    let studio = start_experiments().await;
    let mut socket = connect(studio.address).await;
    let token = session_with(&mut socket, "b6-1", Some(86_400.0)).await;
    let watched: Vec<&str> = vec!["ship.r", "ship.u", "gear.delta_rate"];
    send(&mut socket, json!({"type": "watch", "variables": watched})).await;
    send(&mut socket, json!({"type": "speed", "value": "max"})).await;
    send(&mut socket, json!({"type": "play"})).await;
    // The page reads every frame, as a browser does.
    let reader = tokio::spawn(async move {
        loop {
            let frame = next_of(&mut socket, "frame", 60).await;
            if frame["state"] == "done" {
                // The socket is kept, and with it the session the status is read from.
                return (frame, socket);
            }
        }
    });
    let status_of = |target: String| async move {
        let reply = get(studio.address, &target).await;
        serde_json::from_slice::<serde_json::Value>(&reply.body).unwrap()
    };
    let target = format!("/api/sessions/{token}/status");
    let deadline = Instant::now() + Duration::from_secs(600);
    let mut warm = None;
    loop {
        let status = status_of(target.clone()).await;
        let time = status["time"].as_f64().unwrap();
        if warm.is_none() && time >= 7200.0 {
            warm = Some((time, resident()));
        }
        if status["state"] == "done" || reader.is_finished() {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "the 24 h run did not finish: {status}"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let (last, _socket) = reader.await.unwrap();
    assert_eq!(last["time"], 86_400.0);
    let (at, warm) = warm.expect("a reading after 2 h");
    let end = resident();
    let growth = end as f64 - warm as f64;
    println!(
        "resident memory at t = {at:.0} s: {:.1} MB; at 24 h: {:.1} MB ({:+.1} MB)",
        warm as f64 / 1e6,
        end as f64 / 1e6,
        growth / 1e6
    );
    // The CSV alone would be some 400 MB in memory; the history is a few MB.
    assert!(growth < 16e6, "the memory grew by {:.1} MB", growth / 1e6);
}
