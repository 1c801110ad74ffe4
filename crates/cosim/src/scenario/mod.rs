//! Timed events on model variables, in the scenario format of the Open Simulation Platform's
//! libcosim (`cosim::load_scenario`, libcosimpy's `load_scenario`): faults switched on, set
//! points changed, inputs biased at given times.
//!
//! A scenario is a JSON or YAML document:
//!
//! ```json
//! { "description": "K1 and K2 faults",
//!   "defaults": { "model": "gear", "variable": "f1", "action": "override" },
//!   "events": [ { "time": 20.0, "value": 0.3 },
//!               { "time": 80.0, "variable": "f2", "action": "bias", "value": -0.7 },
//!               { "time": 150.0, "model": "rcs", "variable": "psi_d", "action": "reset" } ],
//!   "end": 300.0 }
//! ```
//!
//! - `time`: when the event happens, in seconds of simulation time (required);
//! - `model`: the name of the component (the SSP component / libcosim instance);
//! - `variable`: the variable's name in that component's modelDescription;
//! - `action`: `override` (hold the variable at `value` until reset), `bias` (add `value` to
//!   what the variable would otherwise be) or `reset` (undo the override or bias);
//! - `value`: required for `override` and `bias`, ignored for `reset` (as libcosim does);
//!   `true`/`false` for a Boolean variable;
//! - `defaults`: `model`, `variable` and `action` for events that leave them out;
//! - `end`: when the scenario ends, in seconds (optional); no event may come after it;
//! - `description`: free text.
//!
//! This follows libcosim's parser (`src/cosim/scenario_parser.cpp`, which reads both formats
//! with yaml-cpp, so JSON is read as the YAML it is) in keys, defaults, action names (case
//! sensitive) and value types. It is stricter where libcosim would run a file in a way nobody
//! meant (a file accepted here should run the same in libcosim, not every libcosim file here):
//! - an unknown key is an error (libcosim ignores it, so a typo such as `"modle"` silently
//!   falls back to the default model);
//! - `events` must be present (libcosim reads a missing list as no events);
//! - times and `end` must be finite and not negative, values finite, and no event may come
//!   after `end`;
//! - a bias applies to Real variables only (libcosim also adds to Integers, and to Booleans,
//!   where it means nothing).
//!
//! Reading ([`Scenario::from_path`]) checks the file on its own; [`Scenario::validate_against`]
//! then checks model and variable names and value types against the loaded system. Errors name
//! the file, the line and column where the parser gives one, the event (`events[2]`, counted
//! from 0 in file order), its time, model and variable.

use std::fmt;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};

/// The syntax of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    Json,
    Yaml,
}

impl Format {
    /// By extension: `.json`, or `.yaml` / `.yml` (any letter case).
    pub fn from_path(path: &Path) -> Option<Format> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "json" => Some(Format::Json),
            "yaml" | "yml" => Some(Format::Yaml),
            _ => None,
        }
    }
}

/// A value as written in the file (the model description's [`Value`](model_description::Value),
/// as an SSP parameter value); after [`Scenario::validate_against`] an override's value has the
/// kind of its variable.
pub use model_description::Value;
use model_description::{BaseType, CoercionError, EnumerationItem};
use std::sync::Arc;

/// What [`Scenario::validate_against`] needs to know of a variable: its type, and the items of
/// an Enumeration's type (by whose names an override may give its value).
#[derive(Debug, Clone, PartialEq)]
pub struct VariableType {
    pub base_type: BaseType,
    pub items: Arc<[EnumerationItem]>,
}

/// What an event does to its variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// From the event on, the variable holds this value (until a reset).
    Override(Value),
    /// From the event on, this is added to the variable's value (until a reset).
    Bias(f64),
    /// Ends an override or bias: the variable follows its source again.
    Reset,
}

impl Action {
    /// The action's name in the scenario format: `override`, `bias` or `reset`.
    pub fn name(&self) -> &'static str {
        match self {
            Action::Override(_) => "override",
            Action::Bias(_) => "bias",
            Action::Reset => "reset",
        }
    }
}

/// One timed event, with `defaults` filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Simulation time in seconds, finite and ≥ 0.
    pub time: f64,
    /// The component (instance) name.
    pub model: String,
    pub variable: String,
    pub action: Action,
    /// The position of the event in the file's `events` list, from 0 (errors name it).
    pub index: usize,
}

/// A parsed scenario: events sorted by time, events at the same time in file order.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub description: Option<String>,
    pub events: Vec<Event>,
    /// When the scenario ends, in seconds, if the file says.
    pub end: Option<f64>,
    /// The file, as named in messages.
    pub path: PathBuf,
    format: Format,
    /// The source, kept to locate events when a later check fails.
    text: String,
}

/// Why a scenario is not usable.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{}: {source}", .path.display())]
    Io { path: PathBuf, source: io::Error },
    #[error("{}: cannot tell the scenario format: the name must end in .json, .yaml or .yml", .path.display())]
    UnknownFormat { path: PathBuf },
    #[error("{}{}: {message}", .path.display(), located(.line, .column))]
    Syntax {
        path: PathBuf,
        line: Option<usize>,
        column: Option<usize>,
        message: String,
    },
    #[error("{}: `end` is {end}, but it must be a finite time ≥ 0 s", .path.display())]
    InvalidEnd { path: PathBuf, end: f64 },
    #[error("{0}")]
    Event(Box<EventError>),
}

/// A problem with one event, and where it is: the file, the event's position in the list, its
/// line and column (where the parser tells) and as much of time, model and variable as is known.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: events[{index}]{}: {problem}", .path.display(), located(.line, .column), event_context(.time, .model, .variable))]
pub struct EventError {
    pub path: PathBuf,
    /// The position in the file's `events` list, from 0.
    pub index: usize,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub time: Option<f64>,
    pub model: Option<String>,
    pub variable: Option<String>,
    pub problem: EventProblem,
}

/// What is wrong with one event.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EventProblem {
    #[error("the time must be a finite number of seconds ≥ 0")]
    InvalidTime,
    #[error("`{0}` is given neither in the event nor in `defaults`")]
    MissingField(&'static str),
    #[error("unknown action {0:?}: the actions are override, bias and reset")]
    UnknownAction(String),
    #[error("the action {0} needs a `value`")]
    MissingValue(&'static str),
    #[error("a bias needs a number as its value, not {0}")]
    NonNumericBias(Value),
    #[error("the value {0} is not a finite number")]
    NonFiniteValue(f64),
    #[error("the event comes after the end of the scenario at {end} s")]
    AfterEnd { end: f64 },
    #[error("the system has no such model, or the model no such variable")]
    UnknownVariable,
    #[error(transparent)]
    Value(CoercionError),
    #[error("a bias applies to Real variables only, and this one is {0}")]
    BiasOnNonReal(BaseType),
}

/// Every problem [`Scenario::validate_against`] found, in file order.
pub type ScenarioErrors = crate::errors::Errors<ScenarioError>;

fn located(line: &Option<usize>, column: &Option<usize>) -> String {
    match (line, column) {
        (Some(line), Some(column)) => format!(", line {line}, column {column}"),
        (Some(line), None) => format!(", line {line}"),
        _ => String::new(),
    }
}

fn event_context(time: &Option<f64>, model: &Option<String>, variable: &Option<String>) -> String {
    let mut parts = Vec::new();
    if let Some(time) = time {
        parts.push(format!("t = {time} s"));
    }
    match (model, variable) {
        (Some(model), Some(variable)) => parts.push(format!("{model}.{variable}")),
        (Some(model), None) => parts.push(format!("model {model}")),
        (None, Some(variable)) => parts.push(format!("variable {variable}")),
        (None, None) => {}
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" ({})", parts.join(", "))
    }
}

impl Scenario {
    /// Reads a scenario, JSON or YAML by the file's extension, and checks it on its own: times,
    /// actions, values, `defaults`, `end`. Model and variable names are checked later, by
    /// [`validate_against`](Self::validate_against).
    pub fn from_path(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let format = Format::from_path(path).ok_or_else(|| ScenarioError::UnknownFormat {
            path: path.to_path_buf(),
        })?;
        let text = fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Scenario::parse(&text, format, path)
    }

    /// Parses scenario text; `path` names it in messages.
    pub fn parse(
        text: &str,
        format: Format,
        path: impl AsRef<Path>,
    ) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let raw: RawScenario = match format {
            Format::Json => serde_json::from_str(text).map_err(|error| {
                let (line, column) = match error.line() {
                    0 => (None, None),
                    line => (Some(line), Some(error.column())),
                };
                syntax_error(path, line, column, error.to_string())
            })?,
            Format::Yaml => serde_yaml_ng::from_str(text).map_err(|error| {
                let location = error.location();
                syntax_error(
                    path,
                    location.as_ref().map(|l| l.line()),
                    location.as_ref().map(|l| l.column()),
                    error.to_string(),
                )
            })?,
        };
        let mut scenario = Scenario {
            description: raw.description,
            events: Vec::with_capacity(raw.events.len()),
            end: raw.end,
            path: path.to_path_buf(),
            format,
            text: text.to_string(),
        };
        if let Some(end) = raw.end {
            if !end.is_finite() || end < 0.0 {
                return Err(ScenarioError::InvalidEnd {
                    path: path.to_path_buf(),
                    end,
                });
            }
        }
        let defaults = raw.defaults.unwrap_or_default();
        for (index, event) in raw.events.into_iter().enumerate() {
            let model = event.model.or_else(|| defaults.model.clone());
            let variable = event.variable.or_else(|| defaults.variable.clone());
            let fail = |problem| {
                Err(scenario.event_error(
                    index,
                    Some(event.time),
                    model.clone(),
                    variable.clone(),
                    problem,
                ))
            };
            if !event.time.is_finite() || event.time < 0.0 {
                return fail(EventProblem::InvalidTime);
            }
            let Some(model) = model.clone() else {
                return fail(EventProblem::MissingField("model"));
            };
            let Some(variable) = variable.clone() else {
                return fail(EventProblem::MissingField("variable"));
            };
            let Some(action) = event.action.or_else(|| defaults.action.clone()) else {
                return fail(EventProblem::MissingField("action"));
            };
            let value = event.value.map(|v| v.0);
            let action = match (action.as_str(), value) {
                ("reset", _) => Action::Reset,
                ("override", None) => return fail(EventProblem::MissingValue("override")),
                ("bias", None) => return fail(EventProblem::MissingValue("bias")),
                ("override", Some(Value::Real(value))) if !value.is_finite() => {
                    return fail(EventProblem::NonFiniteValue(value));
                }
                ("override", Some(value)) => Action::Override(value),
                ("bias", Some(Value::Real(value))) if value.is_finite() => Action::Bias(value),
                ("bias", Some(Value::Real(value))) => {
                    return fail(EventProblem::NonFiniteValue(value));
                }
                ("bias", Some(Value::Integer(value))) => Action::Bias(f64::from(value)),
                ("bias", Some(other)) => return fail(EventProblem::NonNumericBias(other)),
                (unknown, _) => return fail(EventProblem::UnknownAction(unknown.to_string())),
            };
            if let Some(end) = scenario.end {
                if event.time > end {
                    return fail(EventProblem::AfterEnd { end });
                }
            }
            scenario.events.push(Event {
                time: event.time,
                model,
                variable,
                action,
                index,
            });
        }
        // A stable sort: events at one time keep their order in the file.
        scenario.events.sort_by(|a, b| a.time.total_cmp(&b.time));
        Ok(scenario)
    }

    /// The syntax the scenario was read in.
    pub fn format(&self) -> Format {
        self.format
    }

    /// Checks every event against the system: `lookup(model, variable)` gives the kind of the
    /// variable, or `None` if there is no such model or variable. (libcosim lets scenarios
    /// change inputs, parameters, outputs and calculated parameters; a master that follows it
    /// answers `None` for local and independent variables.)
    ///
    /// An override's value must fit its variable by the rules of
    /// [`model_description::coerce`] (an Integer for a Real is converted, so `"value": 1`
    /// overrides a Real with 1.0; a whole number for an Integer; an item's name or value for an
    /// Enumeration; `true`/`false` for a Boolean; a string for a String). A bias needs a Real
    /// variable. On success every override value has the kind of its variable. All problems are
    /// reported, in file order.
    pub fn validate_against(
        &mut self,
        lookup: impl Fn(&str, &str) -> Option<VariableType>,
    ) -> Result<(), ScenarioErrors> {
        let mut problems = Vec::new();
        for (position, event) in self.events.iter_mut().enumerate() {
            let Some(variable) = lookup(&event.model, &event.variable) else {
                problems.push((position, EventProblem::UnknownVariable));
                continue;
            };
            match &mut event.action {
                Action::Override(value) => {
                    match model_description::coerce(value, variable.base_type, &variable.items) {
                        Ok(conformed) => *value = conformed,
                        Err(error) => problems.push((position, EventProblem::Value(error))),
                    }
                }
                Action::Bias(_) if variable.base_type != BaseType::Real => {
                    problems.push((position, EventProblem::BiasOnNonReal(variable.base_type)));
                }
                Action::Bias(_) | Action::Reset => {}
            }
        }
        if problems.is_empty() {
            return Ok(());
        }
        let mut errors: Vec<(usize, ScenarioError)> = problems
            .into_iter()
            .map(|(position, problem)| {
                let event = &self.events[position];
                let error = self.event_error(
                    event.index,
                    Some(event.time),
                    Some(event.model.clone()),
                    Some(event.variable.clone()),
                    problem,
                );
                (event.index, error)
            })
            .collect();
        errors.sort_by_key(|(index, _)| *index);
        Err(crate::errors::Errors(
            errors.into_iter().map(|(_, e)| e).collect(),
        ))
    }

    fn event_error(
        &self,
        index: usize,
        time: Option<f64>,
        model: Option<String>,
        variable: Option<String>,
        problem: EventProblem,
    ) -> ScenarioError {
        let (line, column) = match locate_event(&self.text, self.format, index) {
            Some((line, column)) => (Some(line), Some(column)),
            None => (None, None),
        };
        ScenarioError::Event(Box::new(EventError {
            path: self.path.clone(),
            index,
            line,
            column,
            time,
            model,
            variable,
            problem,
        }))
    }
}

/// A syntax or structure error from serde, whose message already carries the position at its
/// end; that suffix is dropped so the position is said once, in front.
fn syntax_error(
    path: &Path,
    line: Option<usize>,
    column: Option<usize>,
    message: String,
) -> ScenarioError {
    let message = match (line, column) {
        (Some(line), Some(column)) => message
            .strip_suffix(&format!(" at line {line} column {column}"))
            .map(str::to_string)
            .unwrap_or(message),
        _ => message,
    };
    ScenarioError::Syntax {
        path: path.to_path_buf(),
        line,
        column,
        message,
    }
}

// ---------------------------------------------------------------------------------------------
// The file as serde reads it

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    description: Option<String>,
    defaults: Option<RawDefaults>,
    events: Vec<RawEvent>,
    end: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawDefaults {
    model: Option<String>,
    variable: Option<String>,
    action: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEvent {
    time: f64,
    model: Option<String>,
    variable: Option<String>,
    action: Option<String>,
    value: Option<RawValue>,
}

struct RawValue(Value);

impl<'de> Deserialize<'de> for RawValue {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ValueVisitor).map(RawValue)
    }
}

struct ValueVisitor;

impl<'de> Visitor<'de> for ValueVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number, true, false or a string")
    }

    fn visit_bool<E: de::Error>(self, value: bool) -> Result<Value, E> {
        Ok(Value::Boolean(value))
    }

    fn visit_i64<E: de::Error>(self, value: i64) -> Result<Value, E> {
        Ok(Value::from_i64(value))
    }

    fn visit_u64<E: de::Error>(self, value: u64) -> Result<Value, E> {
        Ok(i64::try_from(value).map_or(Value::Real(value as f64), Value::from_i64))
    }

    fn visit_f64<E: de::Error>(self, value: f64) -> Result<Value, E> {
        Ok(Value::Real(value))
    }

    fn visit_str<E: de::Error>(self, value: &str) -> Result<Value, E> {
        Ok(Value::String(value.to_string()))
    }
}

// ---------------------------------------------------------------------------------------------
// Locating an event in the source
//
// Neither serde_json nor serde_yaml_ng tells a `Deserialize` implementation where it is, but
// both attach the current position to an error raised inside. So the source is read once more
// with a visitor that skips to `events[index]` and fails there: the error's position is the
// event's. This runs only when an error is reported.

/// The message of the error that stops the search at the event.
const EVENT_FOUND: &str = "(the event sought is here)";

/// Line and column (from 1) where `events[index]` begins.
fn locate_event(text: &str, format: Format, index: usize) -> Option<(usize, usize)> {
    let seed = FindEvent { index };
    match format {
        Format::Json => {
            let mut deserializer = serde_json::Deserializer::from_str(text);
            let error = seed.deserialize(&mut deserializer).err()?;
            if !error.to_string().contains(EVENT_FOUND) {
                return None;
            }
            (error.line() > 0).then(|| json_map_start(text, error.line(), error.column()))
        }
        Format::Yaml => {
            let deserializer = serde_yaml_ng::Deserializer::from_str(text);
            let error = seed.deserialize(deserializer).err()?;
            if !error.to_string().contains(EVENT_FOUND) {
                return None;
            }
            error.location().map(|l| (l.line(), l.column()))
        }
    }
}

/// serde_json reports a position after the event's opening `{` (and maybe some white space):
/// step back to the brace.
fn json_map_start(text: &str, line: usize, column: usize) -> (usize, usize) {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let end = (line_start + column).min(text.len());
    let Some(brace) = text.as_bytes()[..end].iter().rposition(|&b| b == b'{') else {
        return (line, column);
    };
    let brace_line_start = text[..brace].rfind('\n').map_or(0, |i| i + 1);
    (
        text[..brace].matches('\n').count() + 1,
        text[brace_line_start..brace].chars().count() + 1,
    )
}

struct FindEvent {
    index: usize,
}

impl<'de> DeserializeSeed<'de> for FindEvent {
    type Value = ();

    fn deserialize<D: de::Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for FindEvent {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a scenario")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            if key == "events" {
                map.next_value_seed(FindInEvents { index: self.index })?;
            } else {
                map.next_value::<IgnoredAny>()?;
            }
        }
        Ok(())
    }
}

struct FindInEvents {
    index: usize,
}

impl<'de> DeserializeSeed<'de> for FindInEvents {
    type Value = ();

    fn deserialize<D: de::Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for FindInEvents {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a list of events")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        for _ in 0..self.index {
            if seq.next_element::<IgnoredAny>()?.is_none() {
                return Ok(());
            }
        }
        seq.next_element_seed(StopHere)?;
        Ok(())
    }
}

/// Fails as soon as the deserializer has entered the event (a map), so the error carries the
/// event's position.
struct StopHere;

impl<'de> DeserializeSeed<'de> for StopHere {
    type Value = ();

    fn deserialize<D: de::Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for StopHere {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an event")
    }

    fn visit_map<A: MapAccess<'de>>(self, _map: A) -> Result<(), A::Error> {
        Err(de::Error::custom(EVENT_FOUND))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixture_path(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/scenario")
            .join(name)
    }

    fn fixture(name: &str) -> String {
        fs::read_to_string(fixture_path(name)).unwrap()
    }

    /// The line (from 1) of the first occurrence of `needle`.
    fn line_of(text: &str, needle: &str) -> usize {
        text[..text.find(needle).unwrap_or_else(|| panic!("{needle:?}"))]
            .matches('\n')
            .count()
            + 1
    }

    fn json(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::parse(text, Format::Json, "test.json")
    }

    fn yaml(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::parse(text, Format::Yaml, "test.yaml")
    }

    /// The problem, index and line of an event error.
    fn event_problem(error: ScenarioError) -> (EventProblem, usize, Option<usize>) {
        match error {
            ScenarioError::Event(event) => (event.problem, event.index, event.line),
            other => panic!("not an event error: {other}"),
        }
    }

    /// The variables of the ship steering system, as the master would report them.
    fn ship_variables(model: &str, variable: &str) -> Option<VariableType> {
        let base_type = match (model, variable) {
            ("gear", "f1" | "f2" | "K1") => BaseType::Real,
            ("gear", "relay_convention" | "relay_state") => BaseType::Integer,
            ("ship", "internal_rudder") => BaseType::Boolean,
            ("rcs", "psi_d") => BaseType::Real,
            ("rcs", "mode") => BaseType::String,
            ("rcs", "response") => BaseType::Enumeration,
            _ => return None,
        };
        let items = match base_type {
            BaseType::Enumeration => ["lag", "instant"]
                .iter()
                .zip(1..)
                .map(|(name, value)| EnumerationItem {
                    name: name.to_string(),
                    value,
                    description: None,
                })
                .collect(),
            _ => Vec::new(),
        };
        Some(VariableType {
            base_type,
            items: items.into(),
        })
    }

    fn expected_events() -> Vec<Event> {
        let event = |time, model: &str, variable: &str, action, index| Event {
            time,
            model: model.into(),
            variable: variable.into(),
            action,
            index,
        };
        vec![
            event(20.0, "gear", "f1", Action::Override(Value::Real(0.3)), 1),
            event(
                20.0,
                "ship",
                "internal_rudder",
                Action::Override(Value::Boolean(true)),
                3,
            ),
            event(80.0, "gear", "f2", Action::Bias(-0.7), 0),
            event(150.0, "rcs", "psi_d", Action::Reset, 2),
        ]
    }

    #[test]
    fn json_scenario_fills_defaults_and_sorts_stably_by_time() {
        let scenario = Scenario::from_path(fixture_path("faults.json")).unwrap();
        assert_eq!(
            scenario.description.as_deref(),
            Some("K1 and K2 faults of the steering gear, then a heading change")
        );
        assert_eq!(scenario.end, Some(300.0));
        assert_eq!(scenario.format(), Format::Json);
        assert_eq!(scenario.events, expected_events());
    }

    #[test]
    fn yaml_scenario_reads_the_same_as_json() {
        let scenario = Scenario::from_path(fixture_path("faults.yaml")).unwrap();
        assert_eq!(scenario.format(), Format::Yaml);
        assert_eq!(scenario.events, expected_events());
        assert_eq!(scenario.end, Some(300.0));
    }

    #[test]
    fn the_format_follows_the_extension() {
        assert_eq!(Format::from_path(Path::new("a.JSON")), Some(Format::Json));
        assert_eq!(Format::from_path(Path::new("a.yml")), Some(Format::Yaml));
        assert_eq!(Format::from_path(Path::new("a.Yaml")), Some(Format::Yaml));
        assert_eq!(Format::from_path(Path::new("a.txt")), None);
        assert_eq!(Format::from_path(Path::new("scenario")), None);
        let error = Scenario::from_path("faults.txt").unwrap_err();
        assert!(
            matches!(error, ScenarioError::UnknownFormat { .. }),
            "{error}"
        );
        let error = Scenario::from_path("/nonexistent/faults.json").unwrap_err();
        assert!(matches!(error, ScenarioError::Io { .. }), "{error}");
    }

    #[test]
    fn syntax_errors_carry_the_parser_position() {
        let text = fixture("faults.json");
        let truncated = &text[..text.find("\"end\"").unwrap()];
        let error = json(truncated).unwrap_err();
        match &error {
            ScenarioError::Syntax { line, column, .. } => {
                assert_eq!(*line, Some(truncated.lines().count()));
                assert!(column.is_some());
            }
            other => panic!("{other}"),
        }
        let message = error.to_string();
        assert!(message.starts_with("test.json, line "), "{message}");
        assert_eq!(message.matches("line").count(), 1, "{message}");

        let text = "events:\n  - time: 1\n    value: [1, 2\n";
        match yaml(text).unwrap_err() {
            ScenarioError::Syntax { line, .. } => assert!(line.is_some()),
            other => panic!("{other}"),
        }
    }

    #[test]
    fn a_wrongly_typed_field_is_located() {
        let text = edit_json(r#""time": 150.0"#, r#""time": "150 s""#);
        match json(&text).unwrap_err() {
            ScenarioError::Syntax { line, message, .. } => {
                assert_eq!(line, Some(line_of(&text, "150 s")));
                assert!(message.contains("invalid type"), "{message}");
            }
            other => panic!("{other}"),
        }
        let text = fixture("faults.yaml").replace("time: 150.0", "time: soon");
        match yaml(&text).unwrap_err() {
            ScenarioError::Syntax { line, message, .. } => {
                assert_eq!(line, Some(line_of(&text, "soon")));
                assert!(message.contains("events[2].time"), "{message}");
            }
            other => panic!("{other}"),
        }
    }

    #[test]
    fn unknown_keys_are_refused_not_silently_defaulted() {
        let text = edit_json(r#""model": "rcs""#, r#""modle": "rcs""#);
        match json(&text).unwrap_err() {
            ScenarioError::Syntax { line, message, .. } => {
                assert_eq!(line, Some(line_of(&text, "modle")));
                assert!(message.contains("unknown field `modle`"), "{message}");
            }
            other => panic!("{other}"),
        }
    }

    fn edit_json(old: &str, new: &str) -> String {
        let text = fixture("faults.json");
        assert_eq!(text.matches(old).count(), 1, "{old}");
        text.replace(old, new)
    }

    #[test]
    fn negative_and_non_finite_times_are_refused() {
        let text = edit_json(r#""time": 150.0"#, r#""time": -1.0"#);
        let (problem, index, line) = event_problem(json(&text).unwrap_err());
        assert_eq!(problem, EventProblem::InvalidTime);
        assert_eq!((index, line), (2, Some(line_of(&text, "-1.0"))));

        let text = fixture("faults.yaml").replace("time: 150.0", "time: .nan");
        let (problem, index, line) = event_problem(yaml(&text).unwrap_err());
        assert_eq!(problem, EventProblem::InvalidTime);
        assert_eq!((index, line), (2, Some(line_of(&text, ".nan"))));

        let text = fixture("faults.yaml").replace("time: 150.0", "time: .inf");
        let (problem, ..) = event_problem(yaml(&text).unwrap_err());
        assert_eq!(problem, EventProblem::InvalidTime);
    }

    #[test]
    fn unknown_actions_are_refused_with_their_line() {
        let text = edit_json(r#""action": "reset""#, r#""action": "release""#);
        let error = json(&text).unwrap_err();
        let message = error.to_string();
        let (problem, index, line) = event_problem(error);
        assert_eq!(problem, EventProblem::UnknownAction("release".into()));
        assert_eq!((index, line), (2, Some(line_of(&text, "release"))));
        assert!(
            message.contains(&format!(
                "test.json, line {}, column 5: events[2] (t = 150 s, rcs.psi_d): unknown action \"release\"",
                line_of(&text, "release")
            )),
            "{message}"
        );
        // A case difference is an unknown action too, as in libcosim.
        let text = edit_json(r#""action": "reset""#, r#""action": "Reset""#);
        let (problem, ..) = event_problem(json(&text).unwrap_err());
        assert_eq!(problem, EventProblem::UnknownAction("Reset".into()));
    }

    #[test]
    fn override_and_bias_need_a_value() {
        let text = edit_json(r#"{ "time": 20.0, "value": 0.3 }"#, r#"{ "time": 20.0 }"#);
        let (problem, index, line) = event_problem(json(&text).unwrap_err());
        assert_eq!(problem, EventProblem::MissingValue("override"));
        assert_eq!(
            (index, line),
            (1, Some(line_of(&text, r#"{ "time": 20.0 }"#)))
        );

        let text = edit_json(r#", "value": -0.7"#, "");
        let (problem, index, _) = event_problem(json(&text).unwrap_err());
        assert_eq!((problem, index), (EventProblem::MissingValue("bias"), 0));

        let text = edit_json(r#""value": -0.7"#, r#""value": "a lot""#);
        let (problem, ..) = event_problem(json(&text).unwrap_err());
        assert_eq!(
            problem,
            EventProblem::NonNumericBias(Value::String("a lot".into()))
        );

        // A value on a reset is ignored, as libcosim does.
        let text = edit_json(r#""action": "reset""#, r#""action": "reset", "value": 1"#);
        assert_eq!(json(&text).unwrap().events[3].action, Action::Reset);
    }

    #[test]
    fn fields_missing_from_event_and_defaults_are_named() {
        let text = r#"{ "events": [ { "time": 1, "variable": "f1", "action": "reset" } ] }"#;
        let (problem, index, line) = event_problem(json(text).unwrap_err());
        assert_eq!(problem, EventProblem::MissingField("model"));
        assert_eq!((index, line), (0, Some(1)));
        let text = "defaults: { model: gear, variable: f1 }\nevents:\n  - time: 1\n";
        let (problem, _, line) = event_problem(yaml(text).unwrap_err());
        assert_eq!(problem, EventProblem::MissingField("action"));
        assert_eq!(line, Some(3));
        let error = json(r#"{ "end": 1 }"#).unwrap_err();
        assert!(
            error.to_string().contains("missing field `events`"),
            "{error}"
        );
    }

    #[test]
    fn events_after_the_end_are_refused() {
        let text = edit_json(r#""end": 300.0"#, r#""end": 100.0"#);
        let (problem, index, line) = event_problem(json(&text).unwrap_err());
        assert_eq!(problem, EventProblem::AfterEnd { end: 100.0 });
        assert_eq!((index, line), (2, Some(line_of(&text, "150.0"))));
        // An event right at the end is allowed.
        let text = edit_json(r#""end": 300.0"#, r#""end": 150.0"#);
        assert!(json(&text).is_ok());
        let text = edit_json(r#""end": 300.0"#, r#""end": -5"#);
        assert!(matches!(
            json(&text).unwrap_err(),
            ScenarioError::InvalidEnd { end, .. } if end == -5.0
        ));
        let no_end = r#"{ "events": [] }"#;
        assert_eq!(json(no_end).unwrap().end, None);
    }

    #[test]
    fn validation_checks_names_and_types_against_the_system() {
        let mut scenario = Scenario::from_path(fixture_path("faults.json")).unwrap();
        scenario.validate_against(ship_variables).unwrap();

        let text = edit_json(r#""variable": "psi_d""#, r#""variable": "psi_ref""#);
        let mut scenario = json(&text).unwrap();
        let errors = scenario.validate_against(ship_variables).unwrap_err().0;
        assert_eq!(errors.len(), 1);
        let message = errors[0].to_string();
        let (problem, index, line) = event_problem(errors.into_iter().next().unwrap());
        assert_eq!(problem, EventProblem::UnknownVariable);
        assert_eq!((index, line), (2, Some(line_of(&text, "psi_ref"))));
        assert!(message.contains("(t = 150 s, rcs.psi_ref)"), "{message}");
    }

    #[test]
    fn override_values_must_fit_their_variable() {
        let text = r#"{ "defaults": { "action": "override" }, "events": [
            { "time": 1, "model": "gear", "variable": "f1", "value": 1 },
            { "time": 2, "model": "gear", "variable": "relay_convention", "value": 2 },
            { "time": 3, "model": "ship", "variable": "internal_rudder", "value": false },
            { "time": 4, "model": "rcs", "variable": "mode", "value": "manual" },
            { "time": 5, "model": "rcs", "variable": "response", "value": "instant" },
            { "time": 6, "model": "gear", "variable": "relay_convention", "value": 1.0 } ] }"#;
        let mut scenario = json(text).unwrap();
        scenario.validate_against(ship_variables).unwrap();
        let values: Vec<&Action> = scenario.events.iter().map(|e| &e.action).collect();
        assert_eq!(
            values,
            [
                &Action::Override(Value::Real(1.0)),
                &Action::Override(Value::Integer(2)),
                &Action::Override(Value::Boolean(false)),
                &Action::Override(Value::String("manual".into())),
                &Action::Override(Value::Integer(2)),
                &Action::Override(Value::Integer(1)),
            ]
        );

        let text = r#"{ "defaults": { "action": "override" }, "events": [
            { "time": 1, "model": "gear", "variable": "f1", "value": true },
            { "time": 2, "model": "gear", "variable": "relay_convention", "value": 2.5 },
            { "time": 3, "model": "ship", "variable": "internal_rudder", "value": 1 },
            { "time": 4, "model": "gear", "variable": "relay_convention", "value": 3000000000 },
            { "time": 0.5, "model": "rcs", "variable": "mode", "value": 7 },
            { "time": 6, "model": "rcs", "variable": "response", "value": "reverse" } ] }"#;
        let mut scenario = json(text).unwrap();
        let errors = scenario.validate_against(ship_variables).unwrap_err().0;
        let found: Vec<(EventProblem, usize, Option<usize>)> =
            errors.into_iter().map(event_problem).collect();
        assert_eq!(
            found,
            [
                (mismatch(Value::Boolean(true), BaseType::Real), 0, Some(2)),
                (
                    EventProblem::Value(CoercionError::OutOfRange(2.5)),
                    1,
                    Some(3)
                ),
                (mismatch(Value::Integer(1), BaseType::Boolean), 2, Some(4)),
                (
                    EventProblem::Value(CoercionError::OutOfRange(3e9)),
                    3,
                    Some(5)
                ),
                (mismatch(Value::Integer(7), BaseType::String), 4, Some(6)),
                (
                    EventProblem::Value(CoercionError::NotAnItem {
                        value: Value::String("reverse".into()),
                        items: "lag = 1, instant = 2".into()
                    }),
                    5,
                    Some(7)
                ),
            ]
        );
    }

    fn mismatch(value: Value, target: BaseType) -> EventProblem {
        EventProblem::Value(CoercionError::Mismatch { value, target })
    }

    #[test]
    fn a_bias_needs_a_real_variable() {
        let text = "events:\n  - { time: 5, model: gear, variable: relay_state, action: bias, value: 1 }\n  - time: 6\n    model: ship\n    variable: internal_rudder\n    action: bias\n    value: 1\n";
        let mut scenario = yaml(text).unwrap();
        assert_eq!(scenario.events[0].action, Action::Bias(1.0));
        let errors = scenario.validate_against(ship_variables).unwrap_err();
        let message = errors.to_string();
        let found: Vec<(EventProblem, usize, Option<usize>)> =
            errors.0.into_iter().map(event_problem).collect();
        assert_eq!(
            found,
            [
                (EventProblem::BiasOnNonReal(BaseType::Integer), 0, Some(2)),
                (EventProblem::BiasOnNonReal(BaseType::Boolean), 1, Some(3)),
            ]
        );
        assert_eq!(message.lines().count(), 2, "{message}");
        assert!(message.contains("test.yaml, line 3"), "{message}");
    }

    #[test]
    fn non_finite_values_are_refused() {
        let text =
            "events:\n  - { time: 5, model: gear, variable: f1, action: override, value: .inf }\n";
        let (problem, ..) = event_problem(yaml(text).unwrap_err());
        assert_eq!(problem, EventProblem::NonFiniteValue(f64::INFINITY));
        let text =
            "events:\n  - { time: 5, model: gear, variable: f1, action: bias, value: -.inf }\n";
        let (problem, ..) = event_problem(yaml(text).unwrap_err());
        assert_eq!(problem, EventProblem::NonFiniteValue(f64::NEG_INFINITY));
    }

    #[test]
    fn events_are_located_in_both_syntaxes() {
        let text = fixture("faults.yaml");
        for (index, needle) in [(0, "time: 80.0"), (1, "{ time: 20.0"), (3, "time: 20\n")] {
            let (line, _) = locate_event(&text, Format::Yaml, index).unwrap();
            assert_eq!(line, line_of(&text, needle), "events[{index}]");
        }
        let text = fixture("faults.json");
        let (line, column) = locate_event(&text, Format::Json, 3).unwrap();
        assert_eq!((line, column), (line_of(&text, r#""time": 20,"#), 5));
        assert_eq!(locate_event(&text, Format::Json, 9), None);
        let one_line = r#"{"events":[{"time":1},{"time":2}]}"#;
        assert_eq!(locate_event(one_line, Format::Json, 1), Some((1, 23)));
    }
}
