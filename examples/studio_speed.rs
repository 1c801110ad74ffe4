//! The studio's "as fast as possible" mode against a plain run, side by side in one process:
//! a 10 h run of B6-2 through `Simulation::run` (what `ship-cosim run` does), then the same
//! through the studio's WebSocket at speed "max", with a page that reads every frame.
//! Prints the real-time factors and the frames per second the page received.
//!
//!     cargo run --release --example studio_speed [-- --repeat 3]

use futures_util::{SinkExt, StreamExt};
use serde_json::{Value as Json, json};
use ship_cosim::studio::{Options, Studio};
use std::time::Instant;
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const STOP: f64 = 36_000.0;

fn plain_run() -> f64 {
    let mut simulation = cosim::Simulation::load(format!("{ROOT}/experiments/b6-2"))
        .and_then(|s| s.scenario(format!("{ROOT}/experiments/b6-2/scenario.json")))
        .and_then(|s| s.stop(STOP).record_outputs())
        .expect("B6-2 loads");
    let started = Instant::now();
    let run = simulation.run(&mut []).expect("B6-2 runs");
    assert!(run.failure.is_none());
    started.elapsed().as_secs_f64()
}

async fn studio_run(address: &str) -> (f64, u64, usize) {
    let mut request = format!("ws://{address}/ws").into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Origin", format!("http://{address}").parse().unwrap());
    let (mut socket, _) = tokio_tungstenite::connect_async(request).await.unwrap();
    let send = |message: Json| Message::Text(message.to_string().into());
    socket
        .send(send(
            json!({"type": "load", "system": "b6-2", "stop": STOP}),
        ))
        .await
        .unwrap();
    socket
        .send(send(json!({"type": "speed", "value": "max"})))
        .await
        .unwrap();
    let mut started = None;
    let mut frames = 0u64;
    let mut largest = 0usize;
    while let Some(Ok(message)) = socket.next().await {
        let Message::Text(text) = message else {
            continue;
        };
        let message: Json = serde_json::from_str(text.as_str()).unwrap();
        match message["type"].as_str() {
            Some("system") => {
                socket.send(send(json!({"type": "play"}))).await.unwrap();
                started = Some(Instant::now());
            }
            Some("frame") if started.is_some() => {
                frames += 1;
                largest = largest.max(text.len());
                if message["state"] == "done" {
                    break;
                }
            }
            Some("error") => panic!("{message}"),
            _ => {}
        }
    }
    let seconds = started.expect("played").elapsed().as_secs_f64();
    (seconds, frames, largest)
}

fn main() {
    let repeat: usize = std::env::args()
        .skip_while(|a| a != "--repeat")
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or(3);
    let runtime = tokio::runtime::Runtime::new().unwrap();
    let studio = runtime
        .block_on(Studio::bind(Options {
            port: 0,
            ..Options::new(format!("{ROOT}/experiments"))
        }))
        .unwrap();
    let address = studio
        .url()
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .to_string();
    runtime.spawn(studio.serve(std::future::pending()));
    println!(
        "| run of 10 h of B6-2 | wall time (s) | real-time factor | frames/s to the page | largest frame (bytes) |"
    );
    println!("|---|---|---|---|---|");
    for _ in 0..repeat {
        let plain = plain_run();
        println!(
            "| `Simulation::run` (as `ship-cosim run`) | {plain:.3} | {:.0} | | |",
            STOP / plain
        );
        let (seconds, frames, largest) = runtime.block_on(studio_run(&address));
        println!(
            "| studio, speed max, a page reading every frame | {seconds:.3} | {:.0} | {:.1} | {largest} |",
            STOP / seconds,
            frames as f64 / seconds
        );
    }
}
