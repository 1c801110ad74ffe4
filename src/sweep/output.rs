//! What a sweep writes: the CSV of every scenario's metrics and the heat map.

use super::{HeatMapSpec, METRICS, Reduce, Row, Sweep, SweepError, metric_index};
use std::path::Path;

/// The rows as CSV: index, one column per axis (its level's label), the metrics, the run's
/// wall time and its error (empty when it ran through).
pub fn write_csv(sweep: &Sweep, rows: &[Row], path: &Path) -> Result<(), SweepError> {
    let io = |source| SweepError::Write {
        path: path.display().to_string(),
        source,
    };
    let mut writer = csv::Writer::from_path(path).map_err(|e| io(std::io::Error::other(e)))?;
    let mut header = vec!["scenario".to_string()];
    header.extend(sweep.axes.iter().map(|a| a.name.clone()));
    header.extend(METRICS.iter().map(|(n, _)| n.to_string()));
    header.push("run_seconds".into());
    header.push("error".into());
    writer
        .write_record(&header)
        .map_err(|e| io(std::io::Error::other(e)))?;
    for row in rows {
        let mut record = vec![row.index.to_string()];
        for (axis, &level) in sweep.axes.iter().zip(&row.levels) {
            record.push(axis.levels[level].label.clone());
        }
        match &row.outcome {
            Ok(metrics) => {
                record.extend(METRICS.iter().map(|(_, f)| f(metrics).to_string()));
                record.push(format!("{:.6}", row.seconds));
                record.push(String::new());
            }
            Err(error) => {
                record.extend(METRICS.iter().map(|_| String::new()));
                record.push(format!("{:.6}", row.seconds));
                record.push(error.to_string());
            }
        }
        writer
            .write_record(&record)
            .map_err(|e| io(std::io::Error::other(e)))?;
    }
    writer.flush().map_err(io)
}

/// The grid of a heat map: `values[y level][x level]`, the chosen metric reduced over the
/// other axes (failed scenarios left out; a cell with none is NaN).
pub fn heat_map_values(sweep: &Sweep, spec: &HeatMapSpec, rows: &[Row]) -> Vec<Vec<f64>> {
    let position = |name: &str| sweep.axes.iter().position(|a| a.name == name);
    let (Some(x), Some(y), Some(metric)) = (
        position(&spec.x),
        position(&spec.y),
        metric_index(&spec.metric),
    ) else {
        return Vec::new();
    };
    let (columns, lines) = (sweep.axes[x].levels.len(), sweep.axes[y].levels.len());
    let mut cells: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new(); columns]; lines];
    for row in rows {
        if let Ok(metrics) = &row.outcome {
            let value = (METRICS[metric].1)(metrics);
            if value.is_finite() {
                cells[row.levels[y]][row.levels[x]].push(value);
            }
        }
    }
    cells
        .into_iter()
        .map(|line| {
            line.into_iter()
                .map(|values| {
                    if values.is_empty() {
                        return f64::NAN;
                    }
                    match spec.reduce {
                        Reduce::Mean => values.iter().sum::<f64>() / values.len() as f64,
                        Reduce::Max => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                        Reduce::Min => values.iter().copied().fold(f64::INFINITY, f64::min),
                    }
                })
                .collect()
        })
        .collect()
}

/// Draws the heat map of `spec` (PNG or SVG by the extension).
pub fn draw_heat_map(
    sweep: &Sweep,
    spec: &HeatMapSpec,
    rows: &[Row],
    path: &Path,
) -> Result<(), crate::plot::PlotError> {
    let position = |name: &str| sweep.axes.iter().position(|a| a.name == name);
    let labels = |axis: Option<usize>| -> Vec<String> {
        axis.map(|a| {
            sweep.axes[a]
                .levels
                .iter()
                .map(|l| l.label.clone())
                .collect()
        })
        .unwrap_or_default()
    };
    let (x_levels, y_levels) = (labels(position(&spec.x)), labels(position(&spec.y)));
    let values = heat_map_values(sweep, spec, rows);
    let others: Vec<&str> = sweep
        .axes
        .iter()
        .map(|a| a.name.as_str())
        .filter(|n| *n != spec.x && *n != spec.y)
        .collect();
    let reduce = match spec.reduce {
        Reduce::Mean => "mean",
        Reduce::Max => "max",
        Reduce::Min => "min",
    };
    let title = if others.is_empty() {
        spec.metric.clone()
    } else {
        format!("{} ({reduce} over {})", spec.metric, others.join(", "))
    };
    crate::plot::heat_map(
        path,
        &crate::plot::HeatMap {
            title: &title,
            x_label: &spec.x,
            y_label: &spec.y,
            x_levels: &x_levels,
            y_levels: &y_levels,
            values: &values,
            metric: &spec.metric,
        },
    )
}
