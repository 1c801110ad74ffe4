//! The studio's server: its HTTP routes and headers, the WebSocket protocol and every bad
//! message, path traversal, the session cap, a page that stops reading, the real-time
//! pacing, and a run made by hand that `ship-cosim run` replays bit for bit.

mod studio_common;

use futures_util::StreamExt;
use serde_json::json;
use ship_cosim::studio::{Options, systems};
use std::time::{Duration, Instant};
use studio_common::*;
use tokio_tungstenite::tungstenite::Message;

#[tokio::test]
async fn the_routes_serve_the_page_and_the_systems_with_security_headers() {
    let studio = start_experiments().await;
    let page = get(studio.address, "/").await;
    assert_eq!(page.status, 200);
    assert_eq!(
        page.header("content-type"),
        Some("text/html; charset=utf-8")
    );
    let csp = page.header("content-security-policy").unwrap();
    assert!(
        csp.contains("script-src 'self'") && !csp.contains("unsafe"),
        "{csp}"
    );
    assert_eq!(page.header("x-content-type-options"), Some("nosniff"));
    assert!(page.text().contains("app.js"));
    for (asset, kind) in [("/app.js", "text/javascript"), ("/app.css", "text/css")] {
        let reply = get(studio.address, asset).await;
        assert_eq!(reply.status, 200, "{asset}");
        assert!(reply.header("content-type").unwrap().starts_with(kind));
    }
    let list = get(studio.address, "/api/systems").await;
    let list: serde_json::Value = serde_json::from_slice(&list.body).unwrap();
    let names: Vec<&str> = list["systems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"b6-1") && names.contains(&"sea-ss5"),
        "{names:?}"
    );
    let b6_1 = get(studio.address, "/api/systems/b6-1").await;
    assert_eq!(b6_1.status, 200);
    let b6_1: serde_json::Value = serde_json::from_slice(&b6_1.body).unwrap();
    let components: Vec<&str> = b6_1["components"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(components, ["rcs", "gear", "ship"]);
    assert_eq!(b6_1["length"], 160.93);
    let psi = b6_1["components"][2]["variables"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["name"] == "psi")
        .unwrap();
    assert_eq!(psi["unit"], "rad");
    assert_eq!(psi["display_unit"]["name"], "deg");
    assert!(b6_1["connections"].as_array().unwrap().len() >= 5);
    assert_eq!(get(studio.address, "/nothing-here").await.status, 404);
    assert_eq!(
        get(studio.address, "/api/sessions/0123/status")
            .await
            .status,
        404
    );
    // Another Host (a DNS-rebinding page) is not answered.
    let foreign = get_as(studio.address, "/", "attacker.example:80").await;
    assert_eq!(foreign.status, 421);
    assert_eq!(foreign.header("x-content-type-options"), Some("nosniff"));
}

#[tokio::test]
async fn path_traversal_is_refused_over_http_and_over_the_socket() {
    let studio = start_experiments().await;
    for target in [
        "/../Cargo.toml",
        "/%2e%2e/Cargo.toml",
        "/..%2fCargo.toml",
        "/%2e%2e%2f%2e%2e%2fetc%2fpasswd",
        "/app.js/../../Cargo.toml",
        "/api/systems/../../Cargo.toml",
        "/api/systems/..%2f..%2fCargo.toml",
        "/api/systems/%2e%2e%2fb6-1",
        "/api/systems//etc/passwd",
        "/api/systems/%2fetc%2fpasswd",
        "/api/systems/b6-1/../../../Cargo.toml",
        "/api/systems/b6-1%00",
        "/%5c..%5cCargo.toml",
    ] {
        let reply = get(studio.address, target).await;
        assert!(
            reply.status == 404 || reply.status == 400,
            "{target}: {}",
            reply.status
        );
        let text = reply.text();
        assert!(
            !text.contains("[workspace]") && !text.contains("root:"),
            "{target} served a file: {text}"
        );
    }
    let mut socket = connect(studio.address).await;
    next_of(&mut socket, "hello", 10).await;
    for name in [
        "../b6-1",
        "/etc/passwd",
        "b6-1/../b6-2",
        "%2e%2e/b6-1",
        "b6-1/SystemStructure.ssd",
    ] {
        send(&mut socket, json!({"type": "load", "system": name})).await;
        let error = next_of(&mut socket, "error", 10).await;
        assert!(
            error["message"]
                .as_str()
                .unwrap()
                .contains("no system named"),
            "{name}: {error}"
        );
    }
}

#[test]
fn symbolic_links_out_of_the_folder_are_not_offered() {
    let root = tempfile::tempdir().unwrap();
    let inside = root.path().join("inside");
    std::fs::create_dir(&inside).unwrap();
    std::fs::write(inside.join("SystemStructure.ssd"), "<x/>").unwrap();
    std::os::unix::fs::symlink(
        format!("{ROOT}/experiments/b6-1"),
        root.path().join("out-dir"),
    )
    .unwrap();
    std::os::unix::fs::symlink(
        format!("{ROOT}/experiments/b6-1/SystemStructure.ssd"),
        root.path().join("out.ssd"),
    )
    .unwrap();
    std::os::unix::fs::symlink(&inside, root.path().join("alias")).unwrap();
    // A folder of its own whose SystemStructure.ssd is a link out of the folder.
    let sneaky = root.path().join("sneaky");
    std::fs::create_dir(&sneaky).unwrap();
    std::os::unix::fs::symlink(
        format!("{ROOT}/experiments/b6-1/SystemStructure.ssd"),
        sneaky.join("SystemStructure.ssd"),
    )
    .unwrap();
    let names: Vec<String> = systems::discover(root.path())
        .unwrap()
        .into_iter()
        .map(|s| s.name)
        .collect();
    assert_eq!(names, ["alias", "inside"]);
}

#[tokio::test]
async fn every_bad_message_gets_an_error_and_the_run_goes_on() {
    let studio = start_experiments().await;
    let mut socket = connect(studio.address).await;
    session_with(&mut socket, "b6-1", None).await;
    send(&mut socket, json!({"type": "speed", "value": 10})).await;
    send(&mut socket, json!({"type": "play"})).await;
    let before = frame_until(&mut socket, 20, |f| f["time"].as_f64().unwrap() > 1.0).await;
    let bad: Vec<(String, &str)> = vec![
        (
            json!({"type":"set","variable":"gear.f9","value":0.3}).to_string(),
            "no such variable",
        ),
        (
            json!({"type":"set","variable":"nobody.f1","value":0.3}).to_string(),
            "no such variable",
        ),
        (
            json!({"type":"set","variable":"gear.f1","value":"0.3"}).to_string(),
            "must be a number",
        ),
        (
            json!({"type":"set","variable":"gear.f1","value":"NaN"}).to_string(),
            "must be a number",
        ),
        (
            r#"{"type":"set","variable":"gear.f1","value":NaN}"#.to_string(),
            "malformed",
        ),
        (
            r#"{"type":"set","variable":"gear.f1","value":1e999}"#.to_string(),
            "malformed",
        ),
        (
            json!({"type":"set","variable":"gear.f1","value":-0.5}).to_string(),
            "below its min 0",
        ),
        (
            json!({"type":"set","variable":"rcs.compensator","value":3}).to_string(),
            "above its max 2",
        ),
        (
            json!({"type":"set","variable":"rcs.compensator_on","value":1}).to_string(),
            "true or false",
        ),
        (
            json!({"type":"set","variable":"ship.L","value":100}).to_string(),
            "fixed parameter",
        ),
        (
            json!({"type":"set","variable":"ship.psi","value":0}).to_string(),
            "only inputs and tunable",
        ),
        (
            json!({"type":"set","variable":"f1","value":0}).to_string(),
            "component.variable",
        ),
        (
            json!({"type":"speed","value":3}).to_string(),
            "the speeds are",
        ),
        (
            json!({"type":"watch","variables":["ship.nothing"]}).to_string(),
            "no such recorded",
        ),
        (json!({"type":"jump"}).to_string(), "unknown variant"),
        ("{\"type\": \"play\"".to_string(), "malformed"),
        ("not json at all".to_string(), "malformed"),
        (
            format!(r#"{{"type":"load","system":"{}"}}"#, "b".repeat(20_000)),
            "at most 16384",
        ),
    ];
    for (message, why) in &bad {
        send_text(&mut socket, message.clone()).await;
        let error = next_of(&mut socket, "error", 10).await;
        let text = error["message"].as_str().unwrap();
        assert!(text.contains(why), "{message:.80}: {text}");
    }
    let after = frame_until(&mut socket, 20, |f| f["state"] == "playing").await;
    let after = frame_until(&mut socket, 20, |f| {
        f["time"].as_f64().unwrap() > after["time"].as_f64().unwrap() + 1.0
    })
    .await;
    assert!(after["time"].as_f64().unwrap() > before["time"].as_f64().unwrap());
    assert_eq!(after["state"], "playing");

    // Past the message rate, messages are dropped with an error, and the session goes on.
    for _ in 0..80 {
        send(&mut socket, json!({"type": "speed", "value": 10})).await;
    }
    let error = next_of(&mut socket, "error", 10).await;
    assert!(
        error["message"]
            .as_str()
            .unwrap()
            .contains("too many messages"),
        "{error}"
    );
    tokio::time::sleep(Duration::from_millis(2500)).await;
    send(&mut socket, json!({"type": "pause"})).await;
    frame_until(&mut socket, 10, |f| f["state"] == "paused").await;

    // A frame above the hard limit closes the connection; the server goes on.
    send_text(&mut socket, "x".repeat(100_000)).await;
    let ended = tokio::time::timeout(Duration::from_secs(10), async {
        use futures_util::StreamExt;
        loop {
            match socket.next().await {
                None
                | Some(Err(_))
                | Some(Ok(tokio_tungstenite::tungstenite::Message::Close(_))) => {
                    return;
                }
                _ => {}
            }
        }
    })
    .await;
    assert!(ended.is_ok(), "an oversized frame closes the socket");
    let mut again = connect(studio.address).await;
    next_of(&mut again, "hello", 10).await;
}

#[tokio::test]
async fn the_protocol_steps_sets_and_resets() {
    let studio = start_experiments().await;
    let mut socket = connect(studio.address).await;
    let hello = next_of(&mut socket, "hello", 10).await;
    assert!(
        hello["systems"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["name"] == "b6-1")
    );
    send(&mut socket, json!({"type": "load", "system": "b6-1"})).await;
    let system = next_of(&mut socket, "system", 30).await;
    assert_eq!(system["stop"], 300.0);
    assert_eq!(system["step"], 0.1);
    let recorded: Vec<&str> = system["recorded"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(recorded.contains(&"ship.north") && recorded.contains(&"rcs.psi_d"));
    let history = next_of(&mut socket, "history", 10).await;
    assert_eq!(history["samples"]["time"], json!([0.0]));
    for _ in 0..3 {
        send(&mut socket, json!({"type": "step"})).await;
    }
    let frame = frame_until(&mut socket, 10, |f| f["time"].as_f64().unwrap() >= 0.29).await;
    assert!((frame["time"].as_f64().unwrap() - 0.3).abs() < 1e-12);
    assert_eq!(frame["state"], "paused");
    assert!(frame["samples"]["ship.psi"].is_array());
    send(
        &mut socket,
        json!({"type": "set", "variable": "gear.f1", "value": 0.3}),
    )
    .await;
    let events = next_of(&mut socket, "events", 10).await;
    assert_eq!(events["events"][0]["variable"], "f1");
    assert_eq!(events["events"][0]["time"], frame["time"]);
    send(
        &mut socket,
        json!({"type": "watch", "variables": ["ship.r", "gear.delta_rate"]}),
    )
    .await;
    let history = next_of(&mut socket, "history", 10).await;
    assert_eq!(history["samples"]["ship.r"].as_array().unwrap().len(), 4);
    send(&mut socket, json!({"type": "reset"})).await;
    let events = next_of(&mut socket, "events", 10).await;
    assert_eq!(events["events"], json!([]));
    let frame = next_of(&mut socket, "frame", 10).await;
    assert_eq!(frame["time"], 0.0);
}

#[tokio::test]
async fn a_run_made_by_hand_is_replayed_bit_for_bit_by_ship_cosim_run() {
    let studio = start_experiments().await;
    let mut socket = connect(studio.address).await;
    let token = session_with(&mut socket, "b6-1", None).await;
    send(&mut socket, json!({"type": "speed", "value": 100})).await;
    send(&mut socket, json!({"type": "play"})).await;
    for (at, variable, value) in [
        (20.0, "gear.f1", json!(0.3)),
        (80.0, "gear.f2", json!(0.3)),
        (120.0, "rcs.compensator_on", json!(true)),
        (120.0, "rcs.compensator", json!(1)),
    ] {
        frame_until(&mut socket, 30, |f| f["time"].as_f64().unwrap() >= at).await;
        send(
            &mut socket,
            json!({"type": "set", "variable": variable, "value": value}),
        )
        .await;
    }
    send(&mut socket, json!({"type": "speed", "value": "max"})).await;
    frame_until(&mut socket, 60, |f| f["state"] == "done").await;
    let scenario = get(
        studio.address,
        &format!("/api/sessions/{token}/scenario.json"),
    )
    .await;
    assert_eq!(scenario.status, 200);
    let parsed: serde_json::Value = serde_json::from_slice(&scenario.body).unwrap();
    assert_eq!(parsed["events"].as_array().unwrap().len(), 4, "{parsed}");
    let csv = get(
        studio.address,
        &format!("/api/sessions/{token}/results.csv"),
    )
    .await;
    assert_eq!(csv.status, 200);
    assert!(
        csv.header("content-disposition")
            .unwrap()
            .contains("attachment")
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("saved.json"), &scenario.body).unwrap();
    let replay = dir.path().join("replay.csv");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["run", &format!("{ROOT}/experiments/b6-1"), "--scenario"])
        .arg(dir.path().join("saved.json"))
        .arg("--output")
        .arg(&replay)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let replayed = std::fs::read(&replay).unwrap();
    assert_eq!(replayed.len(), csv.body.len());
    assert!(
        replayed == csv.body,
        "the replay differs from the studio's CSV"
    );
    // And the events did something: the healthy run is another.
    let healthy = dir.path().join("healthy.csv");
    std::process::Command::new(env!("CARGO_BIN_EXE_ship-cosim"))
        .args(["run", &format!("{ROOT}/experiments/b6-1"), "--output"])
        .arg(&healthy)
        .output()
        .unwrap();
    assert_ne!(std::fs::read(&healthy).unwrap(), csv.body);
}

#[tokio::test]
async fn past_the_session_cap_a_page_is_told_so() {
    let studio = start(Options {
        max_sessions: 2,
        ..Options::new(format!("{ROOT}/experiments"))
    })
    .await;
    let mut first = connect(studio.address).await;
    let mut second = connect(studio.address).await;
    next_of(&mut first, "hello", 10).await;
    next_of(&mut second, "hello", 10).await;
    let mut third = connect(studio.address).await;
    let error = next_of(&mut third, "error", 10).await;
    assert!(
        error["message"]
            .as_str()
            .unwrap()
            .contains("2 sessions open, its limit"),
        "{error}"
    );
    drop(first);
    // The place is freed when a tab goes.
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let mut fourth = connect(studio.address).await;
        use futures_util::StreamExt;
        let first = tokio::time::timeout(Duration::from_secs(10), fourth.next())
            .await
            .unwrap();
        let text = match first {
            Some(Ok(message)) => message.into_text().unwrap().to_string(),
            other => panic!("{other:?}"),
        };
        if text.contains("\"hello\"") {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "the closed tab's place was not freed"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

#[tokio::test]
async fn a_socket_from_another_origin_is_refused() {
    let studio = start_experiments().await;
    for origin in ["http://attacker.example", "null", "https://127.0.0.1:1"] {
        assert!(
            connect_from(studio.address, origin).await.is_err(),
            "{origin}"
        );
    }
}

/// Watches six more variables, so that frames are large and a page that does not read soon
/// fills the socket's buffers, and plays as fast as possible.
async fn play_large_frames_as_fast_as_possible(socket: &mut Socket) {
    let many = [
        "ship.r",
        "ship.u",
        "ship.v",
        "gear.delta_rate",
        "gear.delta_t",
        "rcs.u",
    ];
    send(socket, json!({"type": "watch", "variables": many})).await;
    send(socket, json!({"type": "speed", "value": "max"})).await;
    send(socket, json!({"type": "play"})).await;
}

/// A session's status, from its route.
async fn status_of(address: std::net::SocketAddr, token: &str) -> serde_json::Value {
    let reply = get(address, &format!("/api/sessions/{token}/status")).await;
    serde_json::from_slice(&reply.body).unwrap()
}

#[tokio::test]
async fn a_page_that_stops_reading_holds_up_neither_its_run_nor_another_page() {
    let studio = start_experiments().await;
    let mut stalled = connect(studio.address).await;
    let token = session_with(&mut stalled, "b6-1", Some(100_000.0)).await;
    play_large_frames_as_fast_as_possible(&mut stalled).await;
    // `stalled` is never read again.
    let mut other = connect(studio.address).await;
    session_with(&mut other, "b6-1", None).await;
    send(&mut other, json!({"type": "speed", "value": 10})).await;
    send(&mut other, json!({"type": "play"})).await;
    let started = Instant::now();
    let mut frames = 0;
    while started.elapsed() < Duration::from_secs(3) {
        next_of(&mut other, "frame", 5).await;
        frames += 1;
    }
    assert!(frames >= 30, "the other page got {frames} frames in 3 s");
    // Its frames pile up until they are dropped, and its run goes on meanwhile.
    let deadline = Instant::now() + Duration::from_secs(60);
    let status = loop {
        let status = status_of(studio.address, &token).await;
        if status["frames_dropped"].as_u64().unwrap() > 0 {
            break status;
        }
        assert!(
            Instant::now() < deadline,
            "no frame was ever dropped: {status}"
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    };
    tokio::time::sleep(Duration::from_secs(1)).await;
    let later = status_of(studio.address, &token).await;
    let (before, after) = (
        status["time"].as_f64().unwrap(),
        later["time"].as_f64().unwrap(),
    );
    println!("the stalled page's run: {before} s, then {after} s a second later; {later}");
    assert!(after > before + 1000.0, "{status} then {later}");
    assert_eq!(later["state"], "playing");

    // Once its run is done, the stalled page's session sleeps: it neither reads on nor polls.
    send(&mut other, json!({"type": "pause"})).await;
    let deadline = Instant::now() + Duration::from_secs(120);
    while status_of(studio.address, &token).await["state"] != "done" {
        assert!(
            Instant::now() < deadline,
            "the stalled page's run did not finish"
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    let before = status_of(studio.address, &token).await["wakeups"]
        .as_u64()
        .unwrap();
    tokio::time::sleep(Duration::from_secs(2)).await;
    let after = status_of(studio.address, &token).await["wakeups"]
        .as_u64()
        .unwrap();
    println!(
        "the stalled, finished session woke {} times in 2 s",
        after - before
    );
    assert!(after - before < 200, "{} wakeups in 2 s", after - before);
    drop(stalled);
}

/// The times a frame carries.
fn frame_times(frame: &serde_json::Value) -> Vec<f64> {
    frame["samples"]["time"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect()
}

#[tokio::test]
async fn a_page_that_pauses_reading_gets_the_points_it_missed_in_its_next_frame_and_no_history() {
    let studio = start_experiments().await;
    let mut socket = connect(studio.address).await;
    let token = session_with(&mut socket, "b6-1", Some(200_000.0)).await;
    play_large_frames_as_fast_as_possible(&mut socket).await;
    let mut times = Vec::new();
    for _ in 0..20 {
        times.extend(frame_times(&next_of(&mut socket, "frame", 10).await));
    }
    // The page stops reading until frames have been skipped, and half a second more.
    let paused_at = *times.last().unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while status_of(studio.address, &token).await["frames_dropped"]
        .as_u64()
        .unwrap()
        == 0
    {
        assert!(Instant::now() < deadline, "no frame was ever skipped");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    tokio::time::sleep(Duration::from_millis(500)).await;
    let resumed_at = status_of(studio.address, &token).await["time"]
        .as_f64()
        .unwrap();
    // It reads again: every frame queued, then the one that carries what was skipped.
    while times.last().unwrap() < &resumed_at {
        let message = tokio::time::timeout(Duration::from_secs(10), socket.next())
            .await
            .expect("no message within 10 s")
            .expect("the socket ended")
            .unwrap();
        let Message::Text(text) = message else {
            continue;
        };
        let message: serde_json::Value = serde_json::from_str(text.as_str()).unwrap();
        assert_ne!(
            message["type"], "history",
            "the page was sent the history again"
        );
        if message["type"] == "frame" {
            times.extend(frame_times(&message));
        }
    }
    let after = status_of(studio.address, &token).await;
    let skipped = resumed_at - paused_at;
    let widest = times
        .windows(2)
        .map(|pair| pair[1] - pair[0])
        .fold(0.0f64, f64::max);
    println!(
        "{} frames skipped over {skipped:.0} s simulated; the widest gap between points the page got: {widest:.1} s",
        after["frames_dropped"]
    );
    assert!(
        times.windows(2).all(|pair| pair[1] > pair[0]),
        "times out of order"
    );
    assert!(skipped > 1000.0, "the pause covered only {skipped} s");
    // Thinned, but no stretch lost: without the points carried over, the gap is `skipped`.
    assert!(
        widest < skipped / 20.0,
        "a gap of {widest} s in {skipped} s"
    );
    assert_eq!(after["histories_sent"], 2, "{after}"); // the load's and the watch's
}

#[tokio::test]
async fn real_time_speeds_keep_the_simulated_clock_on_the_wall_clock() {
    let studio = start_experiments().await;
    for speed in [1.0, 10.0] {
        let mut socket = connect(studio.address).await;
        let token = session_with(&mut socket, "b6-1", None).await;
        send(&mut socket, json!({"type": "speed", "value": speed})).await;
        send(&mut socket, json!({"type": "play"})).await;
        let started = Instant::now();
        let seconds = 3.0;
        tokio::time::sleep(Duration::from_secs_f64(seconds)).await;
        let reply = get(studio.address, &format!("/api/sessions/{token}/status")).await;
        let status: serde_json::Value = serde_json::from_slice(&reply.body).unwrap();
        let wall = started.elapsed().as_secs_f64();
        let simulated = status["time"].as_f64().unwrap();
        let drift_max = status["drift_max"].as_f64().unwrap();
        println!("x{speed}: {simulated} s simulated in {wall:.3} s, drift max {drift_max:.4} s");
        // The ten-minute test (studio_pacing.rs), alone on the machine, holds the 50 ms; here
        // the other tests of this file share the cores, with runs at full speed.
        assert!(drift_max < 0.25, "x{speed}: drift {drift_max} s");
        let expected = wall * speed;
        assert!(
            (simulated - expected).abs() < 0.1 * speed + 0.2,
            "x{speed}: {simulated} s simulated in {wall} s"
        );
    }
}

#[tokio::test]
async fn bound_to_every_address_any_host_is_answered_but_the_origin_must_match_it() {
    let studio = start(Options {
        bind: std::net::IpAddr::from([0, 0, 0, 0]),
        ..Options::new(format!("{ROOT}/experiments"))
    })
    .await;
    let port = studio.address.port();
    let reply = get_as(studio.address, "/", &format!("192.0.2.7:{port}")).await;
    assert_eq!(reply.status, 200);
    assert!(
        connect_from(studio.address, "http://attacker.example")
            .await
            .is_err()
    );
    let mut socket = connect_from(studio.address, &format!("http://{}", studio.address))
        .await
        .expect("the page of the host it was sent to");
    next_of(&mut socket, "hello", 10).await;
}
