//! `ship-cosim studio`: a web server (axum on tokio) on which a page runs a system live, one
//! simulation per browser tab, over a WebSocket (the protocol is in docs/studio.md).
//!
//! It is a server, and behaves as one: it binds to loopback unless told otherwise; it
//! serves its own embedded assets and, by name, the systems it found under its folder, and
//! nothing else; it checks the `Host` of every request and the `Origin` of every WebSocket;
//! it checks every message before a simulation sees it; it caps the sessions, the message
//! rate and size, and what each session holds; and no page, slow or gone, can hold up a
//! simulation or another page.

mod history;
pub mod protocol;
mod session;
pub mod systems;

use axum::Router;
use axum::body::Body;
use axum::extract::ws::{CloseFrame, Message, WebSocket, WebSocketUpgrade};
use axum::extract::{Path as RoutePath, Request, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use futures_util::{SinkExt, StreamExt};
use serde_json::json;
use session::{Request as SessionRequest, SessionConfig, SessionHandle};
use std::collections::HashMap;
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

pub use session::HISTORY_POINTS;

/// A WebSocket message larger than this closes the connection (1009); those between
/// [`protocol::MAX_MESSAGE_BYTES`] and this are refused with an error and the session goes on.
const HARD_MESSAGE_LIMIT: usize = 64 * 1024;
/// Messages a page may send in a burst, and per second after it.
const MESSAGE_BURST: f64 = 40.0;
const MESSAGES_PER_SECOND: f64 = 20.0;
/// How often the server pings a page, and how long a page may stay silent (no message, no
/// pong) before its session ends.
const PING_INTERVAL: Duration = Duration::from_secs(20);
const IDLE_TIMEOUT: Duration = Duration::from_secs(60);
/// Frames waiting for a slow page; past them, frames are dropped (and the history resent).
const FRAMES_WAITING: usize = 4;
/// Replies (errors, events, the system) waiting for a slow page; past them, they are dropped.
const REPLIES_WAITING: usize = 64;

const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; script-src 'self'; style-src 'self'; \
     img-src 'self' data: blob:; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; \
     form-action 'none'";

/// How the studio is started.
#[derive(Debug, Clone)]
pub struct Options {
    /// A system, or the folder whose systems are offered.
    pub root: PathBuf,
    pub bind: IpAddr,
    /// 0 for any free port.
    pub port: u16,
    pub max_sessions: usize,
    /// The largest CSV a session writes, bytes.
    pub csv_limit: u64,
    /// Serve the page from this folder instead of the embedded one (for work on the page).
    pub assets: Option<PathBuf>,
}

impl Options {
    pub fn new(root: impl Into<PathBuf>) -> Options {
        Options {
            root: root.into(),
            bind: IpAddr::from([127, 0, 0, 1]),
            port: 8080,
            max_sessions: 8,
            csv_limit: 1 << 30,
            assets: None,
        }
    }
}

/// Why the studio could not start.
#[derive(Debug, thiserror::Error)]
pub enum StudioError {
    #[error("{}: {source}", .path.display())]
    Folder {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: no system (an .ssd, an .ssp or a folder with a SystemStructure.ssd) under it", .0.display())]
    NoSystems(PathBuf),
    #[error("cannot listen on {address}: {source}")]
    Bind {
        address: SocketAddr,
        source: std::io::Error,
    },
    #[error("cannot make the sessions' folder: {0}")]
    Scratch(std::io::Error),
}

/// The page's files, built from src/studio/web (see its package.json) and embedded.
const ASSETS: &[(&str, &str, &[u8])] = &[
    (
        "index.html",
        "text/html; charset=utf-8",
        include_bytes!("web/dist/index.html"),
    ),
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_bytes!("web/dist/app.js"),
    ),
    (
        "app.css",
        "text/css; charset=utf-8",
        include_bytes!("web/dist/app.css"),
    ),
];

struct App {
    systems: Arc<Vec<systems::Offered>>,
    sessions: Mutex<HashMap<String, Arc<SessionHandle>>>,
    /// Sessions whose threads are running (a thread frees its place when it ends).
    open: Arc<AtomicUsize>,
    max_sessions: usize,
    /// `host:port` forms a request may name in its `Host`; `None` when the studio listens on
    /// every address (`--bind 0.0.0.0`), where any name may reach it. A WebSocket's `Origin`
    /// must in any case be the page of the `Host` it was sent to.
    hosts: Option<Vec<String>>,
    config: SessionConfig,
    assets: Option<PathBuf>,
    /// Holds the sessions' folder while the server runs.
    _scratch: tempfile::TempDir,
}

/// A server bound and ready: [`Studio::url`] tells where, [`Studio::serve`] serves.
pub struct Studio {
    listener: tokio::net::TcpListener,
    app: Arc<App>,
    url: String,
}

impl Studio {
    /// Finds the systems and binds the socket (inside a tokio runtime).
    pub async fn bind(options: Options) -> Result<Studio, StudioError> {
        let found = systems::discover(&options.root).map_err(|source| StudioError::Folder {
            path: options.root.clone(),
            source,
        })?;
        if found.is_empty() {
            return Err(StudioError::NoSystems(options.root.clone()));
        }
        let address = SocketAddr::new(options.bind, options.port);
        let listener = tokio::net::TcpListener::bind(address)
            .await
            .map_err(|source| StudioError::Bind { address, source })?;
        let local = listener
            .local_addr()
            .map_err(|source| StudioError::Bind { address, source })?;
        let port = local.port();
        let mut hosts = vec![
            format!("127.0.0.1:{port}"),
            format!("localhost:{port}"),
            format!("[::1]:{port}"),
        ];
        let shown = match options.bind {
            IpAddr::V4(v4) => format!("{v4}:{port}"),
            IpAddr::V6(v6) => format!("[{v6}]:{port}"),
        };
        if !hosts.contains(&shown) {
            hosts.push(shown.clone());
        }
        if port == 80 {
            // A browser names the default port in no Host.
            let bare: Vec<String> = hosts
                .iter()
                .map(|h| h.trim_end_matches(":80").to_string())
                .collect();
            hosts.extend(bare);
        }
        let hosts = (!options.bind.is_unspecified()).then_some(hosts);
        let scratch = tempfile::Builder::new()
            .prefix("ship-cosim-studio-")
            .tempdir()
            .map_err(StudioError::Scratch)?;
        let systems = Arc::new(found);
        let app = Arc::new(App {
            config: SessionConfig {
                systems: Arc::clone(&systems),
                scratch: scratch.path().to_path_buf(),
                csv_limit: options.csv_limit,
            },
            systems,
            sessions: Mutex::new(HashMap::new()),
            open: Arc::new(AtomicUsize::new(0)),
            max_sessions: options.max_sessions,
            hosts,
            assets: options.assets.clone(),
            _scratch: scratch,
        });
        Ok(Studio {
            listener,
            app,
            url: format!("http://{shown}/"),
        })
    }

    pub fn url(&self) -> &str {
        &self.url
    }

    /// The systems on offer, by name.
    pub fn systems(&self) -> Vec<String> {
        self.app.systems.iter().map(|s| s.name.clone()).collect()
    }

    /// Serves until the task is dropped or `shutdown` completes.
    pub async fn serve(
        self,
        shutdown: impl std::future::Future<Output = ()> + Send + 'static,
    ) -> std::io::Result<()> {
        let router = router(Arc::clone(&self.app));
        let served = axum::serve(self.listener, router)
            .with_graceful_shutdown(shutdown)
            .await;
        // The sockets do not outlive the server: end their sessions, so that their FMUs (and
        // the files unpacked for them) are released before the process exits.
        let sessions: Vec<_> = self
            .app
            .sessions
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .drain()
            .map(|(_, handle)| handle)
            .collect();
        tokio::task::spawn_blocking(move || {
            for handle in sessions {
                handle.close(Duration::from_secs(3));
            }
        })
        .await
        .ok();
        served
    }
}

fn router(app: Arc<App>) -> Router {
    Router::new()
        .route("/", get(index))
        .route("/ws", get(websocket))
        .route("/api/systems", get(list_systems))
        .route("/api/systems/{*name}", get(describe_system))
        .route("/api/sessions/{token}/results.csv", get(results_csv))
        .route("/api/sessions/{token}/scenario.json", get(scenario_json))
        .route("/api/sessions/{token}/status", get(status))
        .route("/{file}", get(asset))
        .fallback(not_found)
        .layer(middleware::from_fn_with_state(Arc::clone(&app), guard))
        .with_state(app)
}

/// Every response: a request must name this server in its `Host` (no DNS rebinding), and
/// gets the security headers.
async fn guard(State(app): State<Arc<App>>, request: Request, next: Next) -> Response {
    let host = request
        .headers()
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .unwrap_or("");
    let known = match &app.hosts {
        Some(hosts) => hosts.iter().any(|h| h == host),
        None => !host.is_empty(),
    };
    let mut response = if known {
        next.run(request).await
    } else {
        (
            StatusCode::MISDIRECTED_REQUEST,
            format!("this server does not answer for the host {host:?}\n"),
        )
            .into_response()
    };
    let headers = response.headers_mut();
    headers.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CONTENT_SECURITY_POLICY),
    );
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    headers.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
    headers.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    headers
        .entry(header::CACHE_CONTROL)
        .or_insert(HeaderValue::from_static("no-store"));
    response
}

async fn not_found() -> Response {
    (StatusCode::NOT_FOUND, "not found\n").into_response()
}

async fn index(State(app): State<Arc<App>>) -> Response {
    serve_asset(&app, "index.html").await
}

async fn asset(State(app): State<Arc<App>>, RoutePath(file): RoutePath<String>) -> Response {
    serve_asset(&app, &file).await
}

/// One of the page's files, by its exact name: no other name reaches the file system.
async fn serve_asset(app: &App, name: &str) -> Response {
    let Some((name, content_type, embedded)) = ASSETS.iter().find(|(n, _, _)| *n == name) else {
        return not_found().await;
    };
    let bytes = match &app.assets {
        Some(folder) => match tokio::fs::read(folder.join(name)).await {
            Ok(bytes) => bytes,
            Err(error) => {
                return (
                    StatusCode::INTERNAL_SERVER_ERROR,
                    format!("{name}: {error}\n"),
                )
                    .into_response();
            }
        },
        None => embedded.to_vec(),
    };
    ([(header::CONTENT_TYPE, *content_type)], bytes).into_response()
}

async fn list_systems(State(app): State<Arc<App>>) -> Response {
    let names: Vec<_> = app
        .systems
        .iter()
        .map(|s| json!({"name": s.name}))
        .collect();
    axum::Json(json!({ "systems": names })).into_response()
}

async fn describe_system(
    State(app): State<Arc<App>>,
    RoutePath(name): RoutePath<String>,
) -> Response {
    let Some(offered) = app.systems.iter().find(|s| s.name == name).cloned() else {
        return (
            StatusCode::NOT_FOUND,
            format!("no system named {name:?} is on offer\n"),
        )
            .into_response();
    };
    match tokio::task::spawn_blocking(move || systems::describe(&offered.name, &offered.path)).await
    {
        Ok(Ok(description)) => axum::Json(description).into_response(),
        Ok(Err(message)) => (StatusCode::UNPROCESSABLE_ENTITY, message).into_response(),
        Err(_) => (
            StatusCode::INTERNAL_SERVER_ERROR,
            "the description failed\n",
        )
            .into_response(),
    }
}

fn session_of(app: &App, token: &str) -> Option<Arc<SessionHandle>> {
    app.sessions
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .get(token)
        .cloned()
}

async fn snapshot(app: &App, token: &str) -> Result<session::Snapshot, Response> {
    let no_session = || (StatusCode::NOT_FOUND, "no such session\n").into_response();
    let handle = session_of(app, token).ok_or_else(no_session)?;
    let (reply, answer) = tokio::sync::oneshot::channel();
    handle
        .request(SessionRequest::Snapshot(reply))
        .map_err(|m| (StatusCode::SERVICE_UNAVAILABLE, m).into_response())?;
    tokio::time::timeout(Duration::from_secs(10), answer)
        .await
        .map_err(|_| {
            (
                StatusCode::SERVICE_UNAVAILABLE,
                "the session did not answer\n",
            )
                .into_response()
        })?
        .map_err(|_| no_session())
}

fn download_name(system: Option<&str>, suffix: &str) -> String {
    let stem: String = system
        .unwrap_or("studio")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("attachment; filename=\"{stem}-{suffix}\"")
}

async fn results_csv(State(app): State<Arc<App>>, RoutePath(token): RoutePath<String>) -> Response {
    let snapshot = match snapshot(&app, &token).await {
        Ok(s) => s,
        Err(response) => return response,
    };
    let Some((path, length)) = snapshot.csv else {
        return (
            StatusCode::CONFLICT,
            "no system is loaded in this session\n",
        )
            .into_response();
    };
    let file = match tokio::fs::File::open(&path).await {
        Ok(file) => file,
        Err(error) => {
            return (StatusCode::INTERNAL_SERVER_ERROR, format!("{error}\n")).into_response();
        }
    };
    // The complete rows only (the session may write on while this streams).
    let body = Body::from_stream(tokio_util::io::ReaderStream::new(
        tokio::io::AsyncReadExt::take(file, length),
    ));
    (
        [
            (header::CONTENT_TYPE, "text/csv; charset=utf-8".to_string()),
            (header::CONTENT_LENGTH, length.to_string()),
            (
                header::CONTENT_DISPOSITION,
                download_name(snapshot.system.as_deref(), "results.csv"),
            ),
        ],
        body,
    )
        .into_response()
}

async fn scenario_json(
    State(app): State<Arc<App>>,
    RoutePath(token): RoutePath<String>,
) -> Response {
    match snapshot(&app, &token).await {
        Ok(snapshot) => {
            let text = serde_json::to_string_pretty(&snapshot.scenario).unwrap_or_default() + "\n";
            (
                [
                    (header::CONTENT_TYPE, "application/json".to_string()),
                    (
                        header::CONTENT_DISPOSITION,
                        download_name(snapshot.system.as_deref(), "scenario.json"),
                    ),
                ],
                text,
            )
                .into_response()
        }
        Err(response) => response,
    }
}

async fn status(State(app): State<Arc<App>>, RoutePath(token): RoutePath<String>) -> Response {
    match session_of(&app, &token) {
        Some(handle) => {
            let status = handle
                .status
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .clone();
            axum::Json(status).into_response()
        }
        None => (StatusCode::NOT_FOUND, "no such session\n").into_response(),
    }
}

/// The WebSocket of one tab. Its `Origin` must be this server's own page.
async fn websocket(
    State(app): State<Arc<App>>,
    headers: HeaderMap,
    upgrade: WebSocketUpgrade,
) -> Response {
    let origin = headers
        .get(header::ORIGIN)
        .and_then(|o| o.to_str().ok())
        .unwrap_or("");
    // The page this server sent, from the host the request names (checked by `guard`).
    let host = headers
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .unwrap_or("");
    let allowed = !host.is_empty() && origin == format!("http://{host}");
    if !allowed {
        return (
            StatusCode::FORBIDDEN,
            format!("a WebSocket from the origin {origin:?} is refused\n"),
        )
            .into_response();
    }
    upgrade
        .max_message_size(HARD_MESSAGE_LIMIT)
        .max_frame_size(HARD_MESSAGE_LIMIT)
        .on_upgrade(move |socket| run_socket(socket, app))
}

/// Takes a session off the download routes when its socket ends, however it ends.
struct Listed {
    app: Arc<App>,
    token: String,
}

impl Drop for Listed {
    fn drop(&mut self) {
        self.app
            .sessions
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .remove(&self.token);
    }
}

/// A place under the session cap, held by the session's thread until it ends.
struct Place(Arc<AtomicUsize>);

impl Drop for Place {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

fn token() -> String {
    let mut bytes = [0u8; 16];
    // Without randomness, the clock (the token only keeps tabs' downloads apart).
    if getrandom::fill(&mut bytes).is_err() {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        bytes.copy_from_slice(&nanos.to_le_bytes());
    }
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn error_text(message: &str) -> String {
    json!({"type": "error", "message": message}).to_string()
}

async fn run_socket(mut socket: WebSocket, app: Arc<App>) {
    let open = app.open.fetch_add(1, Ordering::SeqCst);
    if open >= app.max_sessions {
        app.open.fetch_sub(1, Ordering::SeqCst);
        let message = format!(
            "the studio has {} sessions open, its limit: close another tab and reload",
            app.max_sessions
        );
        let _ = socket
            .send(Message::Text(error_text(&message).into()))
            .await;
        let _ = socket
            .send(Message::Close(Some(CloseFrame {
                code: 1013,
                reason: "too many sessions".into(),
            })))
            .await;
        return;
    }
    let token = token();
    let place = Place(Arc::clone(&app.open));
    let (replies, mut replies_waiting) = mpsc::channel::<String>(REPLIES_WAITING);
    let (frames, mut frames_waiting) = mpsc::channel::<String>(FRAMES_WAITING);
    let out = session::Outbox {
        replies: replies.clone(),
        frames,
    };
    let handle = match session::spawn(token.clone(), app.config.clone(), out, place) {
        Ok(handle) => Arc::new(handle),
        Err(error) => {
            let text = error_text(&format!("cannot start a session: {error}"));
            let _ = socket.send(Message::Text(text.into())).await;
            return;
        }
    };
    app.sessions
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .insert(token.clone(), Arc::clone(&handle));
    let listed = Listed {
        app: Arc::clone(&app),
        token: token.clone(),
    };
    let systems: Vec<_> = app
        .systems
        .iter()
        .map(|s| json!({"name": s.name}))
        .collect();
    let hello = json!({
        "type": "hello",
        "session": token,
        "systems": systems,
        "limits": {
            "message_bytes": protocol::MAX_MESSAGE_BYTES,
            "messages_per_second": MESSAGES_PER_SECOND,
            "watched": protocol::MAX_WATCHED,
            "history_points": HISTORY_POINTS,
        },
    });
    let (mut sink, mut stream) = socket.split();
    if sink
        .send(Message::Text(hello.to_string().into()))
        .await
        .is_err()
    {
        return;
    }
    // The writer: the only task that waits on a slow page.
    let writer = tokio::spawn(async move {
        // Pings let a page that vanished without closing be noticed (the reader's timeout).
        let mut ping = tokio::time::interval(PING_INTERVAL);
        ping.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        loop {
            let message = tokio::select! {
                biased;
                Some(text) = replies_waiting.recv() => Message::Text(text.into()),
                Some(text) = frames_waiting.recv() => Message::Text(text.into()),
                _ = ping.tick() => Message::Ping(Vec::new().into()),
                else => break,
            };
            if sink.send(message).await.is_err() {
                break;
            }
        }
        let _ = sink.close().await;
    });
    let mut tokens = MESSAGE_BURST;
    let mut refilled = Instant::now();
    let reply = |text: String| {
        // A page that does not read misses its errors too, rather than holding anything up.
        let _ = replies.try_send(text);
    };
    loop {
        // A page that has sent nothing, not even a pong, for this long has gone.
        let Ok(Some(message)) = tokio::time::timeout(IDLE_TIMEOUT, stream.next()).await else {
            break;
        };
        let text = match message {
            Ok(Message::Text(text)) => text,
            Ok(Message::Binary(_)) => {
                reply(error_text("binary messages are refused: send JSON text"));
                continue;
            }
            Ok(Message::Close(_)) => break,
            Ok(_) => continue,
            Err(error) => {
                // Oversized or broken frames end the connection (the session with it).
                log_line(&format!("studio: a WebSocket ended: {error}"));
                break;
            }
        };
        let now = Instant::now();
        tokens = (tokens + now.duration_since(refilled).as_secs_f64() * MESSAGES_PER_SECOND)
            .min(MESSAGE_BURST);
        refilled = now;
        if tokens < 1.0 {
            reply(error_text(&format!(
                "too many messages: at most {MESSAGES_PER_SECOND} a second; this one was dropped"
            )));
            continue;
        }
        tokens -= 1.0;
        match protocol::parse(text.as_str()) {
            Ok(command) => {
                if let Err(message) = handle.request(SessionRequest::Command(command)) {
                    reply(error_text(&message));
                }
            }
            Err(message) => reply(error_text(&message)),
        }
    }
    drop(listed);
    drop(handle);
    writer.abort();
}

/// A line on stderr for the operator (the server has no log framework).
fn log_line(line: &str) {
    eprintln!("{line}");
}

/// Runs the studio until Ctrl-C: prints its URL (and a warning when it is reachable beyond
/// this machine).
pub fn run(options: Options) -> anyhow::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let loopback = options.bind.is_loopback();
        let unspecified = options.bind.is_unspecified();
        let root = options.root.clone();
        let studio = Studio::bind(options).await?;
        if !loopback {
            eprintln!(
                "warning: the studio listens on {}, reachable from other machines: anyone who can reach it can run simulations here",
                studio.url()
            );
        }
        if unspecified {
            eprintln!(
                "warning: bound to every address, the studio answers any Host name (no protection against DNS rebinding); bind to one address to have it checked"
            );
        }
        println!(
            "studio: {} systems from {} at {}",
            studio.systems().len(),
            root.display(),
            studio.url()
        );
        use std::io::Write as _;
        let _ = std::io::stdout().flush();
        studio
            .serve(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await?;
        Ok(())
    })
}
