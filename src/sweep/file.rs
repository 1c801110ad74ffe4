//! The sweep file as serde reads it, and its checks.

use super::{Axis, HeatMapSpec, Level, MetricSet, Reduce, Sweep, SweepError, axis_names};
use cosim::execution::Algorithm;
use cosim::slave::Value;
use serde::Deserialize;
use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
use serde::de::{self, Deserializer, IntoDeserializer, MapAccess, SeqAccess, Visitor};
use std::collections::BTreeMap;
use std::fmt;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

/// A value as the sweep file writes it; it becomes a [`Value`] (a whole number an Integer when
/// it fits 32 bits), and the variable's type decides the rest by the one set of rules.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
enum RawValue {
    Boolean(bool),
    Integer(i64),
    Real(f64),
    Text(String),
}

impl RawValue {
    fn value(&self) -> Value {
        match self {
            RawValue::Boolean(b) => Value::Boolean(*b),
            RawValue::Integer(i) => Value::from_i64(*i),
            RawValue::Real(r) => Value::Real(*r),
            RawValue::Text(t) => Value::String(t.clone()),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    system: PathBuf,
    stop: f64,
    step: Option<f64>,
    algorithm: Option<String>,
    scenario: Option<PathBuf>,
    #[serde(default)]
    set: BTreeMap<String, RawValue>,
    axes: Vec<RawAxis>,
    heatmap: Option<OneOrMany<RawHeatMap>>,
    /// `calm` (the default) or `sea`.
    metrics: Option<String>,
}

/// One item or a list of them (`heatmap`, `metric`, `reduce`). Not `#[serde(untagged)]`, so
/// that an error inside the item (an unknown field) keeps its own message.
#[derive(Debug, Clone)]
enum OneOrMany<T> {
    One(T),
    Many(Vec<T>),
}

impl<T> OneOrMany<T> {
    fn into_vec(self) -> Vec<T> {
        match self {
            OneOrMany::One(item) => vec![item],
            OneOrMany::Many(items) => items,
        }
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for OneOrMany<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct OneOrManyVisitor<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for OneOrManyVisitor<T> {
            type Value = OneOrMany<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("one value or a list of them")
            }
            fn visit_str<E: de::Error>(self, text: &str) -> Result<Self::Value, E> {
                T::deserialize(text.into_deserializer()).map(OneOrMany::One)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                T::deserialize(MapAccessDeserializer::new(map)).map(OneOrMany::One)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
                Vec::<T>::deserialize(SeqAccessDeserializer::new(seq)).map(OneOrMany::Many)
            }
        }
        deserializer.deserialize_any(OneOrManyVisitor(PhantomData))
    }
}

/// A level as `where` names it: its label, or a number that a numeric label equals
/// (`Hs: 3.25` for the level labelled `3.25`, `f1: 1` for `1`).
#[derive(Debug, Clone)]
struct LevelName {
    text: String,
    number: Option<f64>,
}

impl LevelName {
    fn matches(&self, label: &str) -> bool {
        label == self.text
            || self
                .number
                .is_some_and(|n| label.trim().parse::<f64>().is_ok_and(|l| l == n))
    }
}

impl<'de> Deserialize<'de> for LevelName {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct LevelVisitor;
        impl Visitor<'_> for LevelVisitor {
            type Value = LevelName;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a level's label or value")
            }
            fn visit_str<E: de::Error>(self, text: &str) -> Result<LevelName, E> {
                Ok(LevelName {
                    text: text.to_string(),
                    number: None,
                })
            }
            fn visit_bool<E: de::Error>(self, value: bool) -> Result<LevelName, E> {
                self.visit_str(&value.to_string())
            }
            fn visit_i64<E: de::Error>(self, value: i64) -> Result<LevelName, E> {
                self.visit_f64(value as f64)
            }
            fn visit_u64<E: de::Error>(self, value: u64) -> Result<LevelName, E> {
                self.visit_f64(value as f64)
            }
            fn visit_f64<E: de::Error>(self, value: f64) -> Result<LevelName, E> {
                Ok(LevelName {
                    text: value.to_string(),
                    number: Some(value),
                })
            }
        }
        deserializer.deserialize_any(LevelVisitor)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    name: String,
    parameter: Option<String>,
    unit: Option<String>,
    values: Option<Vec<f64>>,
    levels: Option<Vec<RawLevel>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLevel {
    label: String,
    set: BTreeMap<String, RawValue>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeatMap {
    x: String,
    y: String,
    metric: Option<OneOrMany<String>>,
    reduce: Option<OneOrMany<String>>,
    /// Axes held at one level: axis name -> level.
    #[serde(rename = "where", default)]
    held: BTreeMap<String, LevelName>,
    /// The axes the cells reduce over, if the file lists them (then it must list them all).
    over: Option<Vec<String>>,
}

impl Sweep {
    /// Parses sweep text; `path` names it in messages, decides the format by its extension
    /// and anchors the relative paths inside.
    pub fn parse(text: &str, path: &Path) -> Result<Sweep, SweepError> {
        let name = path.display().to_string();
        let syntax = |message: String| SweepError::Syntax {
            path: name.clone(),
            message,
        };
        let invalid = |message: String| SweepError::Invalid {
            path: name.clone(),
            message,
        };
        let raw: RawSweep = match path.extension().and_then(|e| e.to_str()) {
            Some("json") => serde_json::from_str(text)
                .map_err(|e| syntax(format!("line {}, column {}: {e}", e.line(), e.column())))?,
            Some("yaml" | "yml") => {
                serde_yaml_ng::from_str(text).map_err(|e| syntax(e.to_string()))?
            }
            _ => {
                return Err(invalid(
                    "a sweep file must end in .yaml, .yml or .json".into(),
                ));
            }
        };
        let base = path.parent().unwrap_or(Path::new("."));
        if !(raw.stop.is_finite() && raw.stop > 0.0) {
            return Err(invalid(format!(
                "stop must be a positive number of seconds, not {}",
                raw.stop
            )));
        }
        let step = raw.step.unwrap_or(0.1);
        if !(step.is_finite() && step > 0.0 && step <= raw.stop) {
            return Err(invalid(format!(
                "step must be a positive number of seconds no longer than stop, not {step}"
            )));
        }
        if raw.stop / step > 1e9 {
            return Err(invalid(format!(
                "stop / step = {:e} communication steps per scenario is too many",
                raw.stop / step
            )));
        }
        let algorithm = match raw.algorithm.as_deref() {
            None | Some("gauss-seidel") => None,
            Some("jacobi") => Some(Algorithm::Jacobi),
            Some(other) => {
                return Err(invalid(format!(
                    "algorithm \"{other}\": expected jacobi or gauss-seidel"
                )));
            }
        };
        let metric_set = match raw.metrics.as_deref() {
            None | Some("calm") => MetricSet::Calm,
            Some("sea") => MetricSet::Sea,
            Some("detection") => MetricSet::Detection,
            Some(other) => {
                return Err(invalid(format!(
                    "metrics \"{other}\": expected calm, sea or detection"
                )));
            }
        };
        if raw.axes.is_empty() {
            return Err(invalid("axes: at least one axis is needed".into()));
        }
        let mut axes: Vec<Axis> = Vec::new();
        for raw_axis in raw.axes {
            let axis = raw_axis.checked(&axes).map_err(&invalid)?;
            axes.push(axis);
        }
        let count = axes
            .iter()
            .try_fold(1_usize, |n, a| n.checked_mul(a.levels.len()));
        match count {
            Some(n) if n <= 10_000_000 => {}
            _ => {
                return Err(invalid(
                    "the grid has more than 10 million scenarios".into(),
                ));
            }
        }
        let (heat_maps, short_names) = match raw.heatmap {
            None => (Vec::new(), false),
            Some(OneOrMany::One(map)) => (
                map.checked("heatmap", &axes, metric_set)
                    .map_err(&invalid)?,
                true,
            ),
            Some(OneOrMany::Many(maps)) => {
                if maps.is_empty() {
                    return Err(invalid(
                        "heatmap: an empty list; leave it out for none".into(),
                    ));
                }
                let mut all = Vec::new();
                for (index, map) in maps.into_iter().enumerate() {
                    let context = format!("heatmap[{index}]");
                    all.extend(map.checked(&context, &axes, metric_set).map_err(&invalid)?);
                }
                (all, false)
            }
        };
        let mut sweep = Sweep {
            path: path.to_path_buf(),
            system: base.join(raw.system),
            stop: raw.stop,
            step,
            algorithm,
            scenario: raw.scenario.map(|s| base.join(s)),
            fixed: raw
                .set
                .iter()
                .map(|(k, v)| (k.clone(), v.value()))
                .collect(),
            axes,
            heat_maps: Vec::new(),
            short_heat_map_names: false,
            metrics: metric_set,
        };
        sweep.set_heat_maps(heat_maps, short_names)?;
        Ok(sweep)
    }
}

impl RawAxis {
    /// The axis, checked on its own and against the axes before it.
    fn checked(self, axes: &[Axis]) -> Result<Axis, String> {
        let axis_error = |message: String| format!("axis \"{}\": {message}", self.name);
        if self.name.trim().is_empty() {
            return Err("an axis has an empty name".into());
        }
        if axes.iter().any(|a| a.name == self.name) {
            return Err(axis_error("two axes have this name".into()));
        }
        let levels = match (&self.parameter, &self.values, &self.levels) {
            (Some(parameter), Some(values), None) => {
                let factor = match self.unit.as_deref() {
                    None => 1.0,
                    Some("deg") => std::f64::consts::PI / 180.0,
                    Some(other) => {
                        return Err(axis_error(format!(
                            "unit \"{other}\": values are SI, or deg (converted to rad)"
                        )));
                    }
                };
                if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
                    return Err(axis_error(format!("the value {bad} is not finite")));
                }
                values
                    .iter()
                    .map(|&v| Level {
                        label: v.to_string(),
                        set: vec![(parameter.clone(), Value::Real(v * factor))],
                    })
                    .collect::<Vec<_>>()
            }
            (None, None, Some(levels)) => {
                if self.unit.is_some() {
                    return Err(axis_error(
                        "unit applies to a parameter axis, not to levels".into(),
                    ));
                }
                levels
                    .iter()
                    .map(|l| Level {
                        label: l.label.clone(),
                        set: l.set.iter().map(|(k, v)| (k.clone(), v.value())).collect(),
                    })
                    .collect()
            }
            _ => {
                return Err(axis_error(
                    "give either `parameter` with `values`, or `levels`".into(),
                ));
            }
        };
        if levels.is_empty() {
            return Err(axis_error("no values".into()));
        }
        Ok(Axis {
            name: self.name,
            levels,
        })
    }
}

impl RawHeatMap {
    /// The maps this entry gives (one per metric and reduction), checked against the axes;
    /// `context` names the entry in messages.
    fn checked(
        self,
        context: &str,
        axes: &[Axis],
        metric_set: MetricSet,
    ) -> Result<Vec<HeatMapSpec>, String> {
        let no_axis = |axis: &str, field: &str| {
            format!(
                "{context}: {field}: no axis named \"{axis}\" (the axes are {})",
                axis_names(axes)
            )
        };
        for (axis, field) in [(&self.x, "x"), (&self.y, "y")] {
            if !axes.iter().any(|a| &a.name == axis) {
                return Err(no_axis(axis, field));
            }
        }
        if self.x == self.y {
            return Err(format!("{context}: x and y must be different axes"));
        }
        let metrics = self.metric.map_or_else(
            || vec!["command_total_variation_deg".to_string()],
            OneOrMany::into_vec,
        );
        if metrics.is_empty() {
            return Err(format!("{context}: metric: an empty list"));
        }
        for metric in &metrics {
            if !metric_set.has(metric) {
                return Err(format!(
                    "{context}: no metric \"{metric}\" (the metrics are {})",
                    metric_set.names().join(", ")
                ));
            }
        }
        let reductions = self
            .reduce
            .map_or_else(|| vec!["mean".to_string()], OneOrMany::into_vec);
        if reductions.is_empty() {
            return Err(format!("{context}: reduce: an empty list"));
        }
        let reductions = reductions
            .iter()
            .map(|r| r.parse::<Reduce>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("{context}: {e}"))?;
        // The held axes in the order of the axes, each at its level's own label.
        let mut fixed_levels = Vec::new();
        for (name, level) in &self.held {
            let Some(axis) = axes.iter().find(|a| &a.name == name) else {
                return Err(no_axis(name, "where"));
            };
            if *name == self.x || *name == self.y {
                return Err(format!(
                    "{context}: where: \"{name}\" is on the map; hold another axis"
                ));
            }
            let Some(found) = axis.levels.iter().find(|l| level.matches(&l.label)) else {
                return Err(format!(
                    "{context}: where: axis \"{name}\" has no level \"{}\" (its levels are {})",
                    level.text,
                    axis.levels
                        .iter()
                        .map(|l| format!("\"{}\"", l.label))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            };
            fixed_levels.push((name.clone(), found.label.clone()));
        }
        fixed_levels.sort_by_key(|(name, _)| axes.iter().position(|a| &a.name == name));
        if let Some(over) = &self.over {
            let placed =
                |name: &str| name == self.x || name == self.y || self.held.contains_key(name);
            for (index, name) in over.iter().enumerate() {
                if !axes.iter().any(|a| &a.name == name) {
                    return Err(no_axis(name, "over"));
                }
                if placed(name) {
                    return Err(format!(
                        "{context}: over: \"{name}\" is on the map or held by `where`"
                    ));
                }
                if over[..index].contains(name) {
                    return Err(format!("{context}: over: \"{name}\" is listed twice"));
                }
            }
            if let Some(left) = axes
                .iter()
                .find(|a| !placed(&a.name) && !over.contains(&a.name))
            {
                return Err(format!(
                    "{context}: axis \"{}\" is neither on the map, held by `where` nor \
                     listed in `over`",
                    left.name
                ));
            }
        }
        let mut maps = Vec::new();
        for metric in &metrics {
            for reduce in &reductions {
                maps.push(HeatMapSpec {
                    x: self.x.clone(),
                    y: self.y.clone(),
                    metric: metric.clone(),
                    reduce: *reduce,
                    fixed_levels: fixed_levels.clone(),
                });
            }
        }
        Ok(maps)
    }
}
