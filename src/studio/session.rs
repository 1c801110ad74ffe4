//! One browser tab's simulation, on a thread of its own: it owns the loaded system (whose
//! FMUs stay on one thread), paces the run against the wall clock, turns the page's changes
//! into scenario events, and sends frames. It never waits on the page: frames go through a
//! bounded channel with `try_send`. While the page does not read, no frame is built: the
//! points wait in the sampler (bounded, thinned as they pile up) and go out with the next
//! frame, so that a reading page sees no gap and the paced thread never does work that grows
//! with the run (a resent history took 41 ms in a debug build, which once made a point late
//! by 52 ms).

use super::history::History;
use super::protocol::{Command, Speed, check_value};
use super::systems::{self, Offered};
use cosim::execution::{CsvRecorder, Execution, ExecutionError, Observer, ProbeReader};
use cosim::scenario::{Format, Scenario};
use cosim::{Simulation, simulation::LiveRun};
use serde_json::{Value as Json, json};
use std::collections::{HashMap, VecDeque};
use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::{mpsc, oneshot};

/// Frames go out at this interval while a run plays (40 a second: above 30 with room).
const FRAME_INTERVAL: Duration = Duration::from_millis(25);
/// The longest a thread steps without looking at its messages.
const STEP_BUDGET: Duration = Duration::from_millis(20);
/// A frame carries at most this many points (decimated evenly, the last one kept).
const MAX_FRAME_POINTS: usize = 240;
/// Points kept per variable in the history for the plots.
pub const HISTORY_POINTS: usize = 4096;
/// Requests waiting for a session thread; past them the page is told the studio is busy.
const REQUEST_QUEUE: usize = 64;

/// What a session needs from the server.
#[derive(Clone)]
pub struct SessionConfig {
    pub systems: Arc<Vec<Offered>>,
    /// Where the sessions' CSV files are written.
    pub scratch: PathBuf,
    /// The largest CSV a session writes, bytes.
    pub csv_limit: u64,
}

/// What the server asks of a session thread.
pub enum Request {
    Command(Command),
    /// The CSV written so far (flushed) and the scenario of the events so far.
    Snapshot(oneshot::Sender<Snapshot>),
    /// The page has gone.
    Close,
}

pub struct Snapshot {
    /// The CSV file and how many of its bytes are complete.
    pub csv: Option<(PathBuf, u64)>,
    pub scenario: Json,
    pub system: Option<String>,
}

/// What the routes read of a session without asking its thread.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Status {
    pub system: Option<String>,
    pub time: f64,
    pub stop: f64,
    pub state: &'static str,
    /// Of the points reached at real-time speeds: the largest and the last distance between
    /// the wall clock and the simulated clock, s (positive: the simulation is late).
    pub drift_max: f64,
    pub drift_last: f64,
    pub paced_points: u64,
    /// Frames not sent because the page was not reading (their points went with a later one).
    pub frames_dropped: u64,
    /// History messages sent: one a load, a reset or a change of the watched variables.
    pub histories_sent: u64,
    /// The simulated time of the point with the largest drift, s.
    pub drift_max_at: f64,
    /// How often the thread has woken (a thread that polls would show it).
    pub wakeups: u64,
}

/// The server's end of a session. Dropping it ends the session: its thread stops before the
/// next request it would have handled.
pub struct SessionHandle {
    requests: SyncSender<Request>,
    pub status: Arc<Mutex<Status>>,
    closed: Arc<AtomicBool>,
    thread: Mutex<Option<std::thread::JoinHandle<()>>>,
}

impl SessionHandle {
    /// Ends the session and waits up to `patience` for its thread (which frees the FMUs and
    /// their unpacked files).
    pub fn close(&self, patience: Duration) {
        self.closed.store(true, Ordering::SeqCst);
        let _ = self.requests.try_send(Request::Close);
        let thread = self.thread.lock().unwrap_or_else(|p| p.into_inner()).take();
        if let Some(thread) = thread {
            let deadline = Instant::now() + patience;
            while !thread.is_finished() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(10));
            }
            if thread.is_finished() {
                let _ = thread.join();
            }
        }
    }
}

impl Drop for SessionHandle {
    fn drop(&mut self) {
        self.closed.store(true, Ordering::SeqCst);
        let _ = self.requests.try_send(Request::Close);
    }
}

impl SessionHandle {
    /// Hands a request to the thread without waiting; refuses it when the thread is behind.
    pub fn request(&self, request: Request) -> Result<(), String> {
        match self.requests.try_send(request) {
            Ok(()) => Ok(()),
            Err(TrySendError::Full(_)) => {
                Err("the simulation is busy: too many requests waiting".to_string())
            }
            Err(TrySendError::Disconnected(_)) => Err("the session has ended".to_string()),
        }
    }
}

/// Where a session's messages go: the page's replies (errors, events, the system) apart from
/// the frames, so that a backlog of frames never pushes a reply out.
#[derive(Clone)]
pub struct Outbox {
    pub replies: mpsc::Sender<String>,
    pub frames: mpsc::Sender<String>,
}

/// Starts a session thread that sends its messages to `out`. `place` is held by the thread
/// until it ends: a session's place under the cap is freed only then.
pub fn spawn(
    token: String,
    config: SessionConfig,
    out: Outbox,
    place: impl Send + 'static,
) -> std::io::Result<SessionHandle> {
    let (requests, inbox) = sync_channel(REQUEST_QUEUE);
    let status = Arc::new(Mutex::new(Status {
        state: "empty",
        ..Status::default()
    }));
    let closed = Arc::new(AtomicBool::new(false));
    let (shared, ended) = (Arc::clone(&status), Arc::clone(&closed));
    let thread = std::thread::Builder::new()
        .name(format!("studio-{}", &token[..8.min(token.len())]))
        .spawn(move || {
            let _place = place;
            let mut session = Session::new(token, config, out, shared, ended);
            session.serve(inbox);
        })?;
    Ok(SessionHandle {
        requests,
        status,
        closed,
        thread: Mutex::new(Some(thread)),
    })
}

/// The variables the page's ship view and main plots show, by the role of their component.
const VIEW: &[(&str, &str)] = &[
    ("ship", "north"),
    ("ship", "east"),
    ("ship", "psi"),
    ("ship", "delta_actual"),
    ("gear", "delta"),
    ("controller", "psi_ref"),
    ("controller", "psi_d"),
    ("controller", "delta_c"),
    ("controller", "delta_hat"),
    ("controller", "c"),
    ("controller", "d"),
];

/// Reads the plotted variables at every point into the history and the next frame.
struct Sampler {
    reader: ProbeReader,
    /// `time`, then the probes' labels.
    names: Vec<String>,
    row: Vec<f64>,
    history: History,
    pending: Vec<Vec<f64>>,
}

impl Sampler {
    fn new(simulation: &Simulation, paths: &[String]) -> Result<Sampler, ExecutionError> {
        let probes = paths
            .iter()
            .map(|p| simulation.probe(p))
            .collect::<Result<Vec<_>, _>>()?;
        let mut names = vec!["time".to_string()];
        names.extend(paths.iter().cloned());
        Ok(Sampler {
            row: vec![f64::NAN; names.len()],
            history: History::new(names.len(), HISTORY_POINTS),
            pending: Vec::new(),
            reader: ProbeReader::new(probes),
            names,
        })
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The pending points of these columns, at most [`MAX_FRAME_POINTS`], and forgets them.
    fn take_pending(&mut self, columns: &[usize]) -> serde_json::Map<String, Json> {
        let count = self.pending.len();
        let picked: Vec<usize> = if count <= MAX_FRAME_POINTS {
            (0..count).collect()
        } else {
            // Evenly spaced, the last point kept.
            (0..MAX_FRAME_POINTS)
                .map(|k| (k * (count - 1)) / (MAX_FRAME_POINTS - 1))
                .collect()
        };
        let mut samples = serde_json::Map::new();
        for &column in columns {
            let values: Vec<Json> = picked
                .iter()
                .map(|&row| number(self.pending[row][column]))
                .collect();
            samples.insert(self.names[column].clone(), Json::from(values));
        }
        self.pending.clear();
        samples
    }

    fn history_of(&self, columns: &[usize]) -> serde_json::Map<String, Json> {
        let mut samples = serde_json::Map::new();
        for &column in columns {
            let values: Vec<Json> = self
                .history
                .column(column)
                .iter()
                .map(|&v| number(v))
                .collect();
            samples.insert(self.names[column].clone(), Json::from(values));
        }
        samples
    }
}

/// A number for JSON; NaN and infinities (not JSON) as null.
fn number(value: f64) -> Json {
    serde_json::Number::from_f64(value).map_or(Json::Null, Json::Number)
}

impl Observer for Sampler {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        self.row[0] = time;
        self.reader.read(execution, &mut self.row[1..])?;
        if self.history.push(&self.row) {
            self.pending.push(self.row.clone());
            if self.pending.len() > 4 * MAX_FRAME_POINTS {
                let mut index = 0;
                self.pending.retain(|_| {
                    index += 1;
                    (index - 1) % 2 == 0
                });
            }
        }
        Ok(())
    }
}

/// A loaded system and its live run.
struct Loaded {
    name: String,
    /// The stop time the page asked for, if it did.
    stop: Option<f64>,
    description: Json,
    /// `component.variable` → its description (for checking values).
    variables: HashMap<String, Json>,
    simulation: Simulation,
    live: LiveRun,
    csv: CsvRecorder<BufWriter<File>>,
    csv_path: PathBuf,
    sampler: Sampler,
    /// The plotted variables the system has, sent in every frame.
    view: Vec<String>,
    events: Vec<Json>,
    finished: bool,
    failed: Option<String>,
}

struct Session {
    token: String,
    config: SessionConfig,
    out: Outbox,
    status: Arc<Mutex<Status>>,
    loaded: Option<Loaded>,
    speed: Speed,
    playing: bool,
    /// Wall clock and simulated time when the current paced stretch began.
    anchor: Option<(Instant, f64)>,
    watched: Vec<String>,
    last_frame: Instant,
    /// (wall, simulated) at recent frames, for the real-time factor.
    recent: VecDeque<(Instant, f64)>,
    /// The history could not be queued (the page was not reading): send it when it reads.
    history_owed: bool,
    /// Something changed that the page should see at once.
    dirty: bool,
    drift_max: f64,
    drift_max_at: f64,
    drift_last: f64,
    paced_points: u64,
    frames_dropped: u64,
    histories_sent: u64,
    wakeups: u64,
    gone: bool,
    /// Set when the socket has ended: queued requests are not handled.
    closed: Arc<AtomicBool>,
    /// Loads so far, for a CSV file of each (a download in flight keeps reading its own).
    loads: u64,
}

impl Session {
    fn new(
        token: String,
        config: SessionConfig,
        out: Outbox,
        status: Arc<Mutex<Status>>,
        closed: Arc<AtomicBool>,
    ) -> Session {
        Session {
            token,
            config,
            out,
            status,
            loaded: None,
            speed: Speed::Times(1.0),
            playing: false,
            anchor: None,
            watched: Vec::new(),
            last_frame: Instant::now(),
            recent: VecDeque::new(),
            history_owed: false,
            dirty: false,
            drift_max: 0.0,
            drift_max_at: 0.0,
            drift_last: 0.0,
            paced_points: 0,
            frames_dropped: 0,
            histories_sent: 0,
            wakeups: 0,
            gone: false,
            closed,
            loads: 0,
        }
    }

    fn serve(&mut self, inbox: Receiver<Request>) {
        while !self.gone {
            let request = match self.wake_in() {
                None => inbox.recv().map_err(|_| RecvTimeoutError::Disconnected),
                Some(wait) => inbox.recv_timeout(wait),
            };
            self.wakeups += 1;
            match request {
                Ok(request) => self.handle(request),
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => break,
            }
            while !self.gone {
                let Ok(request) = inbox.try_recv() else {
                    break;
                };
                self.handle(request);
            }
            if self.playing {
                self.advance();
            }
            self.send_frame_if_due();
        }
        if let Some(loaded) = self.loaded.take() {
            let _ = std::fs::remove_file(&loaded.csv_path);
        }
    }

    /// How long the thread may sleep: until the next point is due or the next frame, or
    /// until a message comes when paused.
    fn wake_in(&self) -> Option<Duration> {
        let frame = FRAME_INTERVAL.saturating_sub(self.last_frame.elapsed());
        if self.dirty {
            // A page that does not read is not waited for, but not polled in a loop either.
            if self.out.frames.capacity() == 0 {
                return Some(frame.max(Duration::from_millis(1)));
            }
            return Some(Duration::ZERO);
        }
        if !self.playing {
            return None;
        }
        match (self.speed, self.anchor, &self.loaded) {
            (Speed::Times(factor), Some((wall, sim)), Some(loaded)) => {
                let next = loaded.simulation.time() + loaded.simulation.execution().step_size();
                let due = wall + Duration::from_secs_f64(((next - sim) / factor).max(0.0));
                Some(frame.min(due.saturating_duration_since(Instant::now())))
            }
            _ => Some(Duration::ZERO),
        }
    }

    /// Sends a frame or the history, or any other message as a reply.
    fn send(&mut self, message: Json) -> bool {
        let channel = match message["type"].as_str() {
            Some("frame" | "history") => &self.out.frames,
            _ => &self.out.replies,
        };
        match channel.try_send(message.to_string()) {
            Ok(()) => true,
            Err(mpsc::error::TrySendError::Full(_)) => {
                if message["type"] == "frame" {
                    self.frames_dropped += 1;
                }
                false
            }
            Err(mpsc::error::TrySendError::Closed(_)) => {
                self.gone = true;
                false
            }
        }
    }

    fn error(&mut self, message: impl Into<String>) {
        let message = message.into();
        self.send(json!({"type": "error", "message": message}));
    }

    fn handle(&mut self, request: Request) {
        if self.closed.load(Ordering::SeqCst) {
            self.gone = true;
            return;
        }
        match request {
            Request::Close => self.gone = true,
            Request::Command(command) => {
                if let Err(message) = self.command(command) {
                    self.error(message);
                }
                self.dirty = true;
            }
            Request::Snapshot(reply) => {
                let csv = self.loaded.as_mut().and_then(|loaded| {
                    loaded.csv.flush().ok()?;
                    Some((loaded.csv_path.clone(), loaded.csv.written()))
                });
                let _ = reply.send(Snapshot {
                    csv,
                    scenario: self.scenario(),
                    system: self.loaded.as_ref().map(|l| l.name.clone()),
                });
            }
        }
    }

    fn command(&mut self, command: Command) -> Result<(), String> {
        match command {
            Command::Load { system, stop } => self.load(&system, stop),
            Command::Reset => {
                let loaded = self.loaded_mut()?;
                let (name, stop) = (loaded.name.clone(), loaded.stop);
                self.load(&name, stop)
            }
            Command::Play => {
                let loaded = self.loaded_mut()?;
                if let Some(failure) = &loaded.failed {
                    return Err(format!("the run failed ({failure}); reset to run again"));
                }
                if loaded.finished {
                    return Err("the run has reached its stop time; reset to run again".into());
                }
                self.playing = true;
                self.anchor = None;
                Ok(())
            }
            Command::Pause => {
                self.playing = false;
                self.anchor = None;
                Ok(())
            }
            Command::Step => {
                self.playing = false;
                self.anchor = None;
                self.step_once()
            }
            Command::Speed(speed) => {
                self.speed = speed;
                self.anchor = None;
                Ok(())
            }
            Command::Set { variable, value } => self.set(&variable, &value),
            Command::Watch(variables) => {
                let loaded = self.loaded_mut()?;
                if let Some(unknown) = variables.iter().find(|v| loaded.sampler.index(v).is_none())
                {
                    return Err(format!("{unknown}: no such recorded variable"));
                }
                self.watched = variables;
                self.send_history();
                Ok(())
            }
        }
    }

    fn loaded_mut(&mut self) -> Result<&mut Loaded, String> {
        self.loaded
            .as_mut()
            .ok_or_else(|| "no system is loaded: choose one first".to_string())
    }

    fn load(&mut self, name: &str, stop: Option<f64>) -> Result<(), String> {
        let offered = self
            .config
            .systems
            .iter()
            .find(|s| s.name == name)
            .cloned()
            .ok_or_else(|| format!("no system named \"{name}\" is on offer"))?;
        self.playing = false;
        self.anchor = None;
        if let Some(old) = self.loaded.take() {
            let _ = std::fs::remove_file(&old.csv_path);
        }
        self.loads += 1;
        let loaded = self
            .open(&offered, stop)
            .map_err(|e| format!("{name}: {e}"))?;
        self.watched.retain(|w| loaded.sampler.index(w).is_some());
        let system = json!({
            "type": "system",
            "name": loaded.name,
            "description": loaded.description,
            "components": loaded.description["components"],
            "connections": loaded.description["connections"],
            "roles": loaded.description["roles"],
            "length": loaded.description["length"],
            "recorded": loaded.sampler.names[1..],
            "view": loaded.view,
            "start": loaded.simulation.execution().start_time(),
            "stop": loaded.live.stop_time(),
            "step": loaded.simulation.execution().step_size(),
        });
        self.loaded = Some(loaded);
        self.drift_max = 0.0;
        self.drift_max_at = 0.0;
        self.drift_last = 0.0;
        self.paced_points = 0;
        self.send(system);
        self.send_history();
        self.send_events();
        Ok(())
    }

    fn open(&self, offered: &Offered, stop: Option<f64>) -> Result<Loaded, String> {
        let description = systems::describe(&offered.name, &offered.path)?;
        let mut simulation = Simulation::load(&offered.path)
            .and_then(Simulation::record_outputs)
            .map_err(|e| e.to_string())?;
        if let Some(stop) = stop {
            simulation.set_stop(stop);
        } else if simulation.stop_time().is_none() {
            // A system without a stop time runs for an hour unless the page says otherwise.
            simulation.set_stop(3600.0);
        }
        let outputs = simulation.output_paths();
        let mut variables = HashMap::new();
        for component in description["components"].as_array().into_iter().flatten() {
            let name = component["name"].as_str().unwrap_or("");
            for variable in component["variables"].as_array().into_iter().flatten() {
                let path = format!("{name}.{}", variable["name"].as_str().unwrap_or(""));
                variables.insert(path, variable.clone());
            }
        }
        // The plotted variables: the outputs, and the view's inputs (the desired heading).
        let roles = &description["roles"];
        let view: Vec<String> = VIEW
            .iter()
            .filter_map(|(role, variable)| {
                let component = roles[*role].as_str()?;
                let path = format!("{component}.{variable}");
                variables.contains_key(&path).then_some(path)
            })
            .collect();
        let mut plotted = outputs.clone();
        for path in &view {
            if !plotted.contains(path) {
                plotted.push(path.clone());
            }
        }
        let mut sampler = Sampler::new(&simulation, &plotted).map_err(|e| e.to_string())?;
        let probes = outputs
            .iter()
            .map(|p| simulation.probe(p))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())?;
        std::fs::create_dir_all(&self.config.scratch).map_err(|e| e.to_string())?;
        let csv_path = self
            .config
            .scratch
            .join(format!("{}-{}.csv", self.token, self.loads));
        let file = File::create(&csv_path)
            .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
        let mut csv = CsvRecorder::new(
            probes,
            BufWriter::new(file),
            self.config.csv_limit,
            "the studio's results",
        )
        .map_err(|e| e.to_string())?;
        let live = match simulation.start_live(&mut [&mut csv, &mut sampler]) {
            Ok(live) => live,
            Err(error) => {
                let _ = std::fs::remove_file(&csv_path);
                return Err(error.to_string());
            }
        };
        Ok(Loaded {
            name: offered.name.clone(),
            stop,
            description,
            variables,
            simulation,
            live,
            csv,
            csv_path,
            sampler,
            view,
            events: Vec::new(),
            finished: false,
            failed: None,
        })
    }

    fn set(&mut self, path: &str, value: &Json) -> Result<(), String> {
        let loaded = self.loaded_mut()?;
        if loaded.finished || loaded.failed.is_some() {
            return Err(format!(
                "{path}: the run has ended at t = {} s; reset to run again",
                loaded.simulation.time()
            ));
        }
        let variable = loaded
            .variables
            .get(path)
            .ok_or_else(|| format!("{path}: the system has no such variable"))?;
        let value = check_value(path, variable, value)?;
        let (model, name) = path.split_once('.').expect("checked by the protocol");
        let event = json!({
            "time": loaded.simulation.time(),
            "model": model,
            "variable": name,
            "action": "override",
            "value": value,
        });
        // The same path as a scenario file's: parsed and checked as one, then resolved
        // against the system by the engine.
        let text = json!({ "events": [event] }).to_string();
        let scenario = Scenario::parse(&text, Format::Json, "the studio's event")
            .map_err(|e| e.to_string())?;
        loaded
            .simulation
            .add_live_events(&mut loaded.live, scenario)
            .map_err(|e| e.to_string())?;
        loaded.events.push(event);
        self.send_events();
        Ok(())
    }

    fn scenario(&self) -> Json {
        match &self.loaded {
            Some(loaded) => json!({
                "description": format!(
                    "Made in the ship-cosim studio on {}; replay with `ship-cosim run <the system> --scenario <this file>`",
                    loaded.name
                ),
                "events": loaded.events,
                "end": loaded.live.stop_time(),
            }),
            None => json!({"events": []}),
        }
    }

    fn send_events(&mut self) {
        let Some(loaded) = &self.loaded else {
            return;
        };
        let message = json!({"type": "events", "events": loaded.events});
        self.send(message);
    }

    /// The columns a frame carries: the time, the view's and the watched variables.
    fn frame_columns(&self) -> Vec<usize> {
        let Some(loaded) = &self.loaded else {
            return Vec::new();
        };
        let mut columns = vec![0];
        for name in loaded.view.iter().chain(&self.watched) {
            if let Some(index) = loaded.sampler.index(name) {
                if !columns.contains(&index) {
                    columns.push(index);
                }
            }
        }
        columns
    }

    fn send_history(&mut self) {
        let columns = self.frame_columns();
        let Some(loaded) = &mut self.loaded else {
            return;
        };
        loaded.sampler.pending.clear();
        let message = json!({
            "type": "history",
            "stride": loaded.sampler.history.stride(),
            "samples": loaded.sampler.history_of(&columns),
        });
        let sent = self.send(message);
        self.history_owed = !sent;
        if sent {
            self.histories_sent += 1;
        }
    }

    fn step_once(&mut self) -> Result<(), String> {
        let loaded = self.loaded_mut()?;
        if loaded.finished {
            return Err("the run has reached its stop time; reset to run again".into());
        }
        if let Some(failure) = &loaded.failed {
            return Err(format!("the run failed ({failure}); reset to run again"));
        }
        match loaded.simulation.advance(
            &mut loaded.live,
            &mut [&mut loaded.csv, &mut loaded.sampler],
        ) {
            Ok(more) => {
                loaded.finished = !more;
                if !more {
                    self.playing = false;
                }
                Ok(())
            }
            Err(failure) => {
                let message = format!(
                    "the run stopped at t = {} s: {failure}",
                    loaded.simulation.time()
                );
                loaded.failed = Some(failure.to_string());
                self.playing = false;
                Err(message)
            }
        }
    }

    /// Steps as the speed asks: to the wall clock's time at real-time speeds, for a slice of
    /// time when as fast as possible.
    fn advance(&mut self) {
        let started = Instant::now();
        let Some(loaded) = &self.loaded else {
            self.playing = false;
            return;
        };
        let (wall, sim) = *self
            .anchor
            .get_or_insert((started, loaded.simulation.time()));
        // Up to the next frame, so that stepping never delays one.
        let budget = FRAME_INTERVAL
            .saturating_sub(self.last_frame.elapsed())
            .clamp(Duration::from_millis(1), STEP_BUDGET);
        while self.playing && started.elapsed() < budget {
            let loaded = self.loaded.as_ref().expect("checked above");
            if let Speed::Times(factor) = self.speed {
                let next = loaded.simulation.time() + loaded.simulation.execution().step_size();
                let due = (next - sim) / factor;
                if wall.elapsed().as_secs_f64() + 1e-9 < due {
                    break;
                }
            }
            if let Err(message) = self.step_once() {
                self.error(message);
                self.dirty = true;
                break;
            }
            if let (Speed::Times(factor), Some(loaded)) = (self.speed, &self.loaded) {
                // How late this point is against the wall clock.
                let drift =
                    wall.elapsed().as_secs_f64() - (loaded.simulation.time() - sim) / factor;
                self.drift_last = drift;
                if drift.abs() > self.drift_max {
                    self.drift_max = drift.abs();
                    self.drift_max_at = loaded.simulation.time();
                }
                self.paced_points += 1;
            }
        }
        if self.loaded.as_ref().is_some_and(|l| l.finished) {
            self.dirty = true;
        }
    }

    fn state(&self) -> &'static str {
        match &self.loaded {
            None => "empty",
            Some(loaded) if loaded.failed.is_some() => "failed",
            Some(loaded) if loaded.finished => "done",
            Some(_) if self.playing => "playing",
            Some(_) => "paused",
        }
    }

    fn send_frame_if_due(&mut self) {
        if !(self.dirty || (self.playing && self.last_frame.elapsed() >= FRAME_INTERVAL)) {
            return;
        }
        if self.history_owed && self.out.frames.capacity() > 0 {
            self.send_history();
        }
        if self.out.frames.capacity() == 0 {
            // The page is not reading: no frame is built, and its points wait in the sampler
            // for the next one.
            self.frames_dropped += 1;
            self.last_frame = Instant::now();
            self.update_status();
            return;
        }
        self.dirty = false;
        self.last_frame = Instant::now();
        let columns = self.frame_columns();
        let state = self.state();
        let Some(loaded) = &mut self.loaded else {
            self.update_status();
            return;
        };
        let time = loaded.simulation.time();
        let now = Instant::now();
        self.recent.push_back((now, time));
        while self
            .recent
            .front()
            .is_some_and(|(t, _)| now.duration_since(*t) > Duration::from_secs(1))
        {
            self.recent.pop_front();
        }
        let rtf = match self.recent.front() {
            Some((t, s)) if now.duration_since(*t) > Duration::from_millis(100) => {
                (time - s) / now.duration_since(*t).as_secs_f64()
            }
            _ => 0.0,
        };
        let samples = loaded.sampler.take_pending(&columns);
        let csv_full = loaded.csv.full_at();
        let message = json!({
            "type": "frame",
            "time": time,
            "stop": loaded.live.stop_time(),
            "state": state,
            "speed": self.speed.to_json(),
            "rtf": if self.playing { rtf } else { 0.0 },
            "drift": self.drift_last,
            "csv_full_at": csv_full,
            "samples": samples,
        });
        self.send(message);
        self.update_status();
    }

    fn update_status(&self) {
        let mut status = self.status.lock().unwrap_or_else(|p| p.into_inner());
        status.system = self.loaded.as_ref().map(|l| l.name.clone());
        status.time = self.loaded.as_ref().map_or(0.0, |l| l.simulation.time());
        status.stop = self.loaded.as_ref().map_or(0.0, |l| l.live.stop_time());
        status.state = self.state();
        status.drift_max = self.drift_max;
        status.drift_max_at = self.drift_max_at;
        status.histories_sent = self.histories_sent;
        status.drift_last = self.drift_last;
        status.paced_points = self.paced_points;
        status.frames_dropped = self.frames_dropped;
        status.wakeups = self.wakeups;
    }
}
