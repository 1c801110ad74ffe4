//! The sweep file as serde reads it, and its checks.

use super::{
    Axis, HeatMapSpec, Level, METRICS, Reduce, Sweep, SweepError, axis_names, metric_index,
};
use cosim::execution::Algorithm;
use cosim::slave::Value;
use serde::Deserialize;
use std::collections::BTreeMap;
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
    heatmap: Option<RawHeatMap>,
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
    metric: Option<String>,
    reduce: Option<String>,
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
        let heat_map = raw
            .heatmap
            .map(|h| h.checked(&axes))
            .transpose()
            .map_err(invalid)?;
        Ok(Sweep {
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
            heat_map,
        })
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
    /// The heat map, checked against the axes.
    fn checked(self, axes: &[Axis]) -> Result<HeatMapSpec, String> {
        for axis in [&self.x, &self.y] {
            if !axes.iter().any(|a| &a.name == axis) {
                return Err(format!(
                    "heatmap: no axis named \"{axis}\" (the axes are {})",
                    axis_names(axes)
                ));
            }
        }
        if self.x == self.y {
            return Err("heatmap: x and y must be different axes".into());
        }
        let metric = self
            .metric
            .unwrap_or_else(|| "command_total_variation_deg".into());
        if metric_index(&metric).is_none() {
            return Err(format!(
                "heatmap: no metric \"{metric}\" (the metrics are {})",
                METRICS.map(|(n, _)| n).join(", ")
            ));
        }
        let reduce = match self.reduce.as_deref() {
            None | Some("mean") => Reduce::Mean,
            Some("max") => Reduce::Max,
            Some("min") => Reduce::Min,
            Some(other) => {
                return Err(format!(
                    "heatmap: reduce \"{other}\": expected mean, max or min"
                ));
            }
        };
        Ok(HeatMapSpec {
            x: self.x,
            y: self.y,
            metric,
            reduce,
        })
    }
}
