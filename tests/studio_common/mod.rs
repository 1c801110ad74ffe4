//! The helpers of the studio's server tests: a studio on an ephemeral loopback port, raw
//! HTTP requests (so that paths reach the server as written, `..` and all), and WebSocket
//! clients with the page's origin.
#![allow(dead_code)]

use futures_util::{SinkExt, StreamExt};
use serde_json::Value as Json;
use ship_cosim::studio::{Options, Studio};
use std::net::SocketAddr;
use std::time::Duration;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

pub type Socket =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

/// A studio serving `root` until dropped.
pub struct Running {
    pub address: SocketAddr,
    _stop: tokio::sync::oneshot::Sender<()>,
}

pub async fn start(options: Options) -> Running {
    let studio = Studio::bind(Options { port: 0, ..options })
        .await
        .expect("the studio starts");
    let address: SocketAddr = studio
        .url()
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .parse()
        .unwrap();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    tokio::spawn(studio.serve(async move {
        let _ = stopped.await;
    }));
    Running {
        address,
        _stop: stop,
    }
}

pub async fn start_experiments() -> Running {
    assert!(
        std::path::Path::new(ROOT)
            .join("target/fmu/RcsController.fmu")
            .exists(),
        "run `cargo xtask package` first"
    );
    start(Options::new(format!("{ROOT}/experiments"))).await
}

pub struct Reply {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Reply {
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }

    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
}

/// A GET of `target` exactly as written, with this `Host`.
pub async fn get_as(address: SocketAddr, target: &str, host: &str) -> Reply {
    let mut stream = tokio::net::TcpStream::connect(address).await.unwrap();
    let request = format!("GET {target} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n");
    stream.write_all(request.as_bytes()).await.unwrap();
    let mut raw = Vec::new();
    tokio::time::timeout(Duration::from_secs(30), stream.read_to_end(&mut raw))
        .await
        .expect("the server answers")
        .unwrap();
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a header");
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let mut lines = head.lines();
    let status = lines
        .next()
        .unwrap()
        .split(' ')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let headers = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_string(), v.trim().to_string()))
        .collect::<Vec<_>>();
    let mut body = raw[split + 4..].to_vec();
    if headers
        .iter()
        .any(|(n, v)| n.eq_ignore_ascii_case("transfer-encoding") && v == "chunked")
    {
        body = unchunk(&body);
    }
    Reply {
        status,
        headers,
        body,
    }
}

fn unchunk(mut data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let end = data.windows(2).position(|w| w == b"\r\n").unwrap();
        let size =
            usize::from_str_radix(std::str::from_utf8(&data[..end]).unwrap().trim(), 16).unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&data[end + 2..end + 2 + size]);
        data = &data[end + 2 + size + 2..];
    }
}

pub async fn get(address: SocketAddr, target: &str) -> Reply {
    get_as(address, target, &address.to_string()).await
}

/// A WebSocket with this `Origin` (the page's own by default).
pub async fn connect_from(
    address: SocketAddr,
    origin: &str,
) -> Result<Socket, tokio_tungstenite::tungstenite::Error> {
    let mut request = format!("ws://{address}/ws").into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Origin", origin.parse().unwrap());
    tokio_tungstenite::connect_async(request)
        .await
        .map(|(socket, _)| socket)
}

pub async fn connect(address: SocketAddr) -> Socket {
    connect_from(address, &format!("http://{address}"))
        .await
        .expect("the WebSocket opens")
}

pub async fn send(socket: &mut Socket, message: Json) {
    socket
        .send(Message::Text(message.to_string().into()))
        .await
        .unwrap();
}

pub async fn send_text(socket: &mut Socket, text: String) {
    socket.send(Message::Text(text.into())).await.unwrap();
}

/// The next message of this type (others skipped), within `seconds`.
pub async fn next_of(socket: &mut Socket, kind: &str, seconds: u64) -> Json {
    tokio::time::timeout(Duration::from_secs(seconds), async {
        loop {
            match socket.next().await {
                Some(Ok(Message::Text(text))) => {
                    let message: Json = serde_json::from_str(text.as_str()).unwrap();
                    if message["type"] == kind {
                        return message;
                    }
                }
                Some(Ok(_)) => {}
                other => panic!("the socket ended waiting for {kind}: {other:?}"),
            }
        }
    })
    .await
    .unwrap_or_else(|_| panic!("no {kind} message within {seconds} s"))
}

/// Frames until one satisfies `done`, within `seconds`.
pub async fn frame_until(socket: &mut Socket, seconds: u64, done: impl Fn(&Json) -> bool) -> Json {
    tokio::time::timeout(Duration::from_secs(seconds), async {
        loop {
            let frame = next_of(socket, "frame", seconds).await;
            if done(&frame) {
                return frame;
            }
        }
    })
    .await
    .unwrap_or_else(|_| panic!("no such frame within {seconds} s"))
}

/// Opens a session and loads a system; returns the session's token.
pub async fn session_with(socket: &mut Socket, system: &str, stop: Option<f64>) -> String {
    let hello = next_of(socket, "hello", 10).await;
    let mut load = serde_json::json!({"type": "load", "system": system});
    if let Some(stop) = stop {
        load["stop"] = stop.into();
    }
    send(socket, load).await;
    next_of(socket, "system", 30).await;
    hello["session"].as_str().unwrap().to_string()
}
