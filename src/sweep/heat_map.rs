//! The heat maps of a sweep: which scenarios fall into a cell, their reduction, the output
//! names, the drawing and the summary table.

use super::{HeatMapSpec, Reduce, Row, Sweep, SweepError, axis_names};
use std::fmt::Write as _;
use std::path::Path;

impl HeatMapSpec {
    /// The axes the cells reduce over: neither on the map nor held by `fixed_levels`, in the
    /// order of the sweep's axes.
    pub fn reduced_axes<'a>(&self, sweep: &'a Sweep) -> Vec<&'a str> {
        sweep
            .axes
            .iter()
            .map(|a| a.name.as_str())
            .filter(|name| {
                *name != self.x
                    && *name != self.y
                    && !self.fixed_levels.iter().any(|(axis, _)| axis == name)
            })
            .collect()
    }

    /// The map's title: the metric, the reduction and the axes it runs over, and the levels
    /// held.
    pub fn title(&self, sweep: &Sweep) -> String {
        let mut parts = Vec::new();
        let over = self.reduced_axes(sweep);
        if !over.is_empty() {
            parts.push(format!("{} over {}", self.reduce, over.join(", ")));
        }
        if !self.fixed_levels.is_empty() {
            parts.push(
                self.fixed_levels
                    .iter()
                    .map(|(axis, level)| format!("{axis} = {level}"))
                    .collect::<Vec<_>>()
                    .join(", "),
            );
        }
        if parts.is_empty() {
            self.metric.clone()
        } else {
            format!("{} ({})", self.metric, parts.join("; "))
        }
    }
}

/// A name as a piece of a file name: letters, digits, `.` and `-` kept, any run of other
/// characters one `_` (`fault time (s)` becomes `fault_time_s`).
fn file_name_piece(name: &str) -> String {
    let mut piece = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
            piece.push(c);
        } else if !piece.ends_with('_') {
            piece.push('_');
        }
    }
    let piece = piece.trim_matches('_');
    if piece.is_empty() {
        "_".into()
    } else {
        piece.into()
    }
}

impl Sweep {
    /// The name of a heat map's files, without the extension (`.png`, `.svg`, `.md`).
    ///
    /// A single mapping in the file that gives one map (and no reductions from the command
    /// line) keeps the short name `heatmap-<metric>`. Otherwise the name says everything that
    /// tells the maps apart: `heatmap-<metric>-<reduce>`, then `-<axis>=<level>` for each axis
    /// held by `where`, then `-over-<axis>+<axis>...` for the axes reduced over; the two axes
    /// on the map are the ones left. Any run of characters other than letters, digits, `.`
    /// and `-` becomes one `_`.
    pub fn heat_map_stem(&self, spec: &HeatMapSpec) -> String {
        if self.short_heat_map_names {
            return format!("heatmap-{}", file_name_piece(&spec.metric));
        }
        let mut stem = format!(
            "heatmap-{}-{}",
            file_name_piece(&spec.metric),
            file_name_piece(&spec.reduce.to_string())
        );
        for (axis, level) in &spec.fixed_levels {
            let _ = write!(
                stem,
                "-{}={}",
                file_name_piece(axis),
                file_name_piece(level)
            );
        }
        let over = spec.reduced_axes(self);
        if !over.is_empty() {
            let over: Vec<String> = over.iter().map(|a| file_name_piece(a)).collect();
            let _ = write!(stem, "-over-{}", over.join("+"));
        }
        stem
    }

    /// Sets the heat maps: identical ones once, and two that would write the same files are
    /// an error.
    pub(super) fn set_heat_maps(
        &mut self,
        maps: Vec<HeatMapSpec>,
        short_names: bool,
    ) -> Result<(), SweepError> {
        let mut distinct: Vec<HeatMapSpec> = Vec::new();
        for map in maps {
            if !distinct.contains(&map) {
                distinct.push(map);
            }
        }
        self.short_heat_map_names = short_names && distinct.len() == 1;
        self.heat_maps = distinct;
        let stems: Vec<String> = self
            .heat_maps
            .iter()
            .map(|m| self.heat_map_stem(m))
            .collect();
        for (i, stem) in stems.iter().enumerate() {
            if let Some(j) = stems[..i].iter().position(|s| s == stem) {
                let (a, b) = (&self.heat_maps[j], &self.heat_maps[i]);
                return Err(self.error(format!(
                    "heatmap: two maps would write {stem}.png, .svg and .md: {} by {} and {} by \
                     {} (a map and its transpose, or names that differ only in punctuation)",
                    a.x, a.y, b.x, b.y
                )));
            }
        }
        Ok(())
    }

    /// The command line's choices over the file's: every heat map of `metric`, and each drawn
    /// once per reduction of `reductions` (which gives every map its full name).
    pub fn override_heat_maps(
        &mut self,
        metric: Option<&str>,
        reductions: &[Reduce],
    ) -> Result<(), SweepError> {
        if metric.is_none() && reductions.is_empty() {
            return Ok(());
        }
        let option = if metric.is_some() {
            "--metric"
        } else {
            "--reduce"
        };
        if self.heat_maps.is_empty() {
            return Err(self.error(format!(
                "{option}: the sweep file has no heatmap (x and y axes) to draw"
            )));
        }
        if let Some(metric) = metric {
            if !self.metrics.has(metric) {
                return Err(self.error(format!(
                    "--metric {metric}: no such metric (the metrics are {})",
                    self.metrics.names().join(", ")
                )));
            }
        }
        let mut maps = Vec::new();
        for map in &self.heat_maps {
            let mut map = map.clone();
            if let Some(metric) = metric {
                map.metric = metric.to_string();
            }
            if reductions.is_empty() {
                maps.push(map);
            } else {
                for reduce in reductions {
                    maps.push(HeatMapSpec {
                        reduce: *reduce,
                        ..map.clone()
                    });
                }
            }
        }
        let short = self.short_heat_map_names && reductions.is_empty();
        self.set_heat_maps(maps, short)
    }
}

/// How many scenarios fall into a heat-map cell, and how many of them are left out.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CellCount {
    pub scenarios: usize,
    /// Scenarios that failed (no metrics).
    pub failed: usize,
    /// Scenarios that ran, with the metric NaN or infinite (a t90 never reached, say).
    pub without_value: usize,
}

impl CellCount {
    /// The scenarios whose value the reduction takes.
    pub fn used(&self) -> usize {
        self.scenarios - self.failed - self.without_value
    }
}

/// A heat map's cells: the reduced values and what went into them.
#[derive(Debug, Clone)]
pub struct HeatMapTable {
    pub spec: HeatMapSpec,
    pub title: String,
    /// The sweep file, for the summary.
    pub sweep_file: String,
    pub x_levels: Vec<String>,
    pub y_levels: Vec<String>,
    pub reduced_axes: Vec<String>,
    /// `values[y level][x level]`; NaN where no scenario has a value.
    pub values: Vec<Vec<f64>>,
    /// `counts[y level][x level]`.
    pub counts: Vec<Vec<CellCount>>,
}

/// The cells of heat map `spec` over the rows of a sweep: for each level of `x` and `y`, the
/// metric of the scenarios at the map's fixed levels, reduced over the other axes. Failed
/// scenarios and values that are NaN or infinite are left out (and counted); a cell left with
/// nothing is NaN.
pub fn heat_map_table(
    sweep: &Sweep,
    spec: &HeatMapSpec,
    rows: &[Row],
) -> Result<HeatMapTable, SweepError> {
    let position = |name: &str| {
        sweep
            .axes
            .iter()
            .position(|a| a.name == name)
            .ok_or_else(|| {
                sweep.error(format!(
                    "heatmap: no axis named \"{name}\" (the axes are {})",
                    axis_names(&sweep.axes)
                ))
            })
    };
    let (x, y) = (position(&spec.x)?, position(&spec.y)?);
    if !sweep.metrics.has(&spec.metric) {
        return Err(sweep.error(format!("heatmap: no metric \"{}\"", spec.metric)));
    }
    let mut fixed = Vec::new();
    for (axis, label) in &spec.fixed_levels {
        let index = position(axis)?;
        let level = sweep.axes[index]
            .levels
            .iter()
            .position(|l| &l.label == label)
            .ok_or_else(|| {
                sweep.error(format!("heatmap: axis \"{axis}\" has no level \"{label}\""))
            })?;
        fixed.push((index, level));
    }
    let labels = |axis: usize| -> Vec<String> {
        sweep.axes[axis]
            .levels
            .iter()
            .map(|l| l.label.clone())
            .collect()
    };
    let (x_levels, y_levels) = (labels(x), labels(y));
    let (columns, lines) = (x_levels.len(), y_levels.len());
    let mut cells: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new(); columns]; lines];
    let mut counts = vec![vec![CellCount::default(); columns]; lines];
    for row in rows {
        if fixed.iter().any(|&(axis, level)| row.levels[axis] != level) {
            continue;
        }
        let (line, column) = (row.levels[y], row.levels[x]);
        let count = &mut counts[line][column];
        count.scenarios += 1;
        match &row.outcome {
            Ok(scores) => {
                let value = scores.value(&spec.metric).unwrap_or(f64::NAN);
                if value.is_finite() {
                    cells[line][column].push(value);
                } else {
                    count.without_value += 1;
                }
            }
            Err(_) => count.failed += 1,
        }
    }
    let values = cells
        .iter()
        .map(|line| line.iter().map(|v| spec.reduce.of(v)).collect())
        .collect();
    Ok(HeatMapTable {
        spec: spec.clone(),
        title: spec.title(sweep),
        sweep_file: sweep.path.display().to_string(),
        x_levels,
        y_levels,
        reduced_axes: spec
            .reduced_axes(sweep)
            .into_iter()
            .map(String::from)
            .collect(),
        values,
        counts,
    })
}

/// `value` with four significant digits (at most six decimals), as the summary prints it.
fn four_digits(value: f64) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    let magnitude = if value == 0.0 {
        0
    } else {
        value.abs().log10().floor() as i32
    };
    let decimals = (3 - magnitude).clamp(0, 6) as usize;
    format!("{value:.decimals$}")
}

impl HeatMapTable {
    /// The total over the cells.
    pub fn total(&self) -> CellCount {
        let mut total = CellCount::default();
        for count in self.counts.iter().flatten() {
            total.scenarios += count.scenarios;
            total.failed += count.failed;
            total.without_value += count.without_value;
        }
        total
    }

    /// Draws the map (PNG or SVG by the extension); NaN cells are grey.
    pub fn draw(&self, path: &Path) -> Result<(), crate::plot::PlotError> {
        let total = self.total();
        let left_out = total.failed + total.without_value;
        let title = if left_out == 0 {
            self.title.clone()
        } else {
            format!(
                "{} [{left_out} of {} scenarios left out]",
                self.title, total.scenarios
            )
        };
        crate::plot::heat_map(
            path,
            &crate::plot::HeatMap {
                title: &title,
                x_label: &self.spec.x,
                y_label: &self.spec.y,
                x_levels: &self.x_levels,
                y_levels: &self.y_levels,
                values: &self.values,
                metric: &self.spec.metric,
            },
        )
    }

    /// The summary in Markdown: what the map shows, how its cells were reduced, what was left
    /// out, and the table of the cells (rows the levels of `y`, columns those of `x`).
    pub fn summary(&self) -> String {
        let spec = &self.spec;
        let total = self.total();
        let mut text = format!("# {}\n\n", self.title);
        let _ = writeln!(text, "- sweep file: {}", self.sweep_file);
        let _ = writeln!(
            text,
            "- metric: {}; x: {} ({} levels); y: {} ({} levels)",
            spec.metric,
            spec.x,
            self.x_levels.len(),
            spec.y,
            self.y_levels.len()
        );
        let fixed = if spec.fixed_levels.is_empty() {
            "none".to_string()
        } else {
            spec.fixed_levels
                .iter()
                .map(|(axis, level)| format!("{axis} = {level}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(text, "- held at one level (`where`): {fixed}");
        let reduced = if self.reduced_axes.is_empty() {
            "none".to_string()
        } else {
            self.reduced_axes.join(", ")
        };
        let cells = self.x_levels.len() * self.y_levels.len();
        let _ = writeln!(
            text,
            "- reduced over: {reduced} ({} scenarios in {cells} cells)",
            total.scenarios
        );
        let _ = writeln!(
            text,
            "- reduction: {}, {}",
            spec.reduce,
            spec.reduce.definition()
        );
        let _ = writeln!(
            text,
            "- left out before reducing: failed scenarios ({} here) and values that are NaN or \
             infinite ({} here); a cell left with none is NaN (grey on the map){}",
            total.failed,
            total.without_value,
            if total.failed + total.without_value > 0 {
                "; a cell marked (k of n) reduces k of its n scenarios"
            } else {
                ""
            }
        );
        let escape = |s: &str| s.replace('|', "\\|");
        let _ = write!(text, "\n| {} \\ {} |", escape(&spec.y), escape(&spec.x));
        for level in &self.x_levels {
            let _ = write!(text, " {} |", escape(level));
        }
        text.push_str("\n|---|");
        text.push_str(&"---:|".repeat(self.x_levels.len()));
        text.push('\n');
        for ((level, values), counts) in self.y_levels.iter().zip(&self.values).zip(&self.counts) {
            let _ = write!(text, "| {} |", escape(level));
            for (value, count) in values.iter().zip(counts) {
                let _ = write!(text, " {}", four_digits(*value));
                if count.used() < count.scenarios {
                    let _ = write!(text, " ({} of {})", count.used(), count.scenarios);
                }
                text.push_str(" |");
            }
            text.push('\n');
        }
        text
    }

    /// Writes [`HeatMapTable::summary`] to `path`.
    pub fn write_summary(&self, path: &Path) -> Result<(), SweepError> {
        std::fs::write(path, self.summary()).map_err(|source| SweepError::Write {
            path: path.display().to_string(),
            source,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::RunError;
    use closed_loop::{MetricOptions, Metrics};

    /// 2 x 2 x 4 x 2 = 32 scenarios (the system is not loaded: nothing runs).
    fn grid(heatmap: &str) -> Sweep {
        let text = format!(
            "system: none.ssd\nstop: 10\naxes:\n\
             \x20 - {{name: a, parameter: gear.f1, values: [0.5, 1]}}\n\
             \x20 - {{name: b (deg), parameter: rcs.psi_d, unit: deg, values: [10, 30]}}\n\
             \x20 - {{name: seed, parameter: sea.seed, values: [1, 2, 3, 4]}}\n\
             \x20 - name: health\n\
             \x20   levels:\n\
             \x20     - {{label: healthy, set: {{gear.f1: 1}}}}\n\
             \x20     - {{label: faulted, set: {{gear.f1: 0.3}}}}\n\
             heatmap: {heatmap}\n"
        );
        Sweep::parse(&text, Path::new("grid.yaml")).unwrap()
    }

    /// Overshoot `10 a + 100 b + s^2` (levels from 0, s = seed level) when faulted, 1000 more
    /// when healthy; scenarios (a 0, b 1, faulted, seed 3) and (a 1, b 1, faulted, any seed)
    /// fail; t90 is reached only at seed level 0.
    fn rows(sweep: &Sweep) -> Vec<Row> {
        (0..sweep.len())
            .map(|index| {
                let levels = sweep.levels_of(index);
                let [a, b, s, health] = [levels[0], levels[1], levels[2], levels[3]];
                let faulted = health == 1;
                let fails = faulted && b == 1 && (a == 1 || s == 3);
                let outcome = if fails {
                    Err(RunError::NoPoints)
                } else {
                    let mut metrics = Metrics::of(&[], 0.0, &MetricOptions::default());
                    metrics.overshoot_deg =
                        (10 * a + 100 * b + s * s) as f64 + if faulted { 0.0 } else { 1000.0 };
                    metrics.t90_s = (s == 0).then_some(5.0 + a as f64);
                    Ok(crate::sweep::Scores {
                        calm: metrics,
                        sea: None,
                        detection: None,
                    })
                };
                Row {
                    index,
                    levels,
                    outcome,
                    seconds: 0.0,
                }
            })
            .collect()
    }

    #[test]
    fn a_percentile_map_holds_its_where_levels_and_leaves_failures_out() {
        let sweep = grid(
            "{x: a, y: b (deg), metric: overshoot_deg, reduce: p95, where: {health: faulted}}",
        );
        assert_eq!(sweep.heat_maps.len(), 1);
        let spec = &sweep.heat_maps[0];
        assert_eq!(spec.reduce, Reduce::Percentile(95.0));
        assert_eq!(spec.reduced_axes(&sweep), ["seed"]);
        // One map written as a mapping keeps the short name.
        assert_eq!(sweep.heat_map_stem(spec), "heatmap-overshoot_deg");
        let table = heat_map_table(&sweep, spec, &rows(&sweep)).unwrap();
        assert_eq!(table.x_levels, ["0.5", "1"]);
        assert_eq!(table.y_levels, ["10", "30"]);
        // The seeds give 0, 1, 4, 9 over the cell's base: p95 has rank 0.95 * 3 = 2.85,
        // 4 + 0.85 * (9 - 4) = 8.25. With seed 3 failed: 0, 1, 4, rank 1.9, 1 + 0.9 * 3 = 3.7.
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(table.values[0][0], 8.25), "{:?}", table.values);
        assert!(close(table.values[0][1], 18.25), "{:?}", table.values);
        assert!(close(table.values[1][0], 103.7), "{:?}", table.values);
        assert!(table.values[1][1].is_nan(), "{:?}", table.values);
        let count = |scenarios, failed| CellCount {
            scenarios,
            failed,
            without_value: 0,
        };
        assert_eq!(
            table.counts,
            [[count(4, 0), count(4, 0)], [count(4, 1), count(4, 4)]]
        );
        let summary = table.summary();
        assert!(
            summary.starts_with("# overshoot_deg (p95 over seed; health = faulted)\n"),
            "{summary}"
        );
        for expected in [
            "- sweep file: grid.yaml",
            "- held at one level (`where`): health = faulted",
            "- reduced over: seed (16 scenarios in 4 cells)",
            "the 95th percentile by linear interpolation between closest ranks",
            "failed scenarios (5 here)",
            "NaN or infinite (0 here)",
            "a cell marked (k of n) reduces k of its n scenarios",
            "| b (deg) \\ a | 0.5 | 1 |",
            "| 10 | 8.250 | 18.25 |",
            "| 30 | 103.7 (3 of 4) | NaN (0 of 4) |",
        ] {
            assert!(summary.contains(expected), "{expected}:\n{summary}");
        }
    }

    #[test]
    fn a_list_of_maps_reduces_over_what_it_does_not_hold() {
        let sweep = grid(
            "[{x: a, y: b (deg), metric: [overshoot_deg, t90_s], reduce: [mean, median]},\n\
             \x20 {x: seed, y: a, metric: t90_s, reduce: max, where: {health: healthy, b (deg): 30}, \
             over: []}]",
        );
        assert_eq!(sweep.heat_maps.len(), 5);
        let stems: Vec<String> = sweep
            .heat_maps
            .iter()
            .map(|m| sweep.heat_map_stem(m))
            .collect();
        assert_eq!(
            stems,
            [
                "heatmap-overshoot_deg-mean-over-seed+health",
                "heatmap-overshoot_deg-median-over-seed+health",
                "heatmap-t90_s-mean-over-seed+health",
                "heatmap-t90_s-median-over-seed+health",
                "heatmap-t90_s-max-b_deg=30-health=healthy",
            ]
        );
        let rows = rows(&sweep);
        // Mean over 4 seeds x 2 health of the cell (a 0, b 0): (0 + 1 + 4 + 9) * 2 / 8 + 500.
        let mean = heat_map_table(&sweep, &sweep.heat_maps[0], &rows).unwrap();
        assert_eq!(mean.values[0][0], 503.5);
        // Cell (a 1, b 1): only the 4 healthy runs are left, 1110 + s^2.
        assert_eq!(mean.values[1][1], 1113.5);
        assert_eq!(mean.counts[1][1].failed, 4);
        // The median of (a 0, b 1): faulted 100, 101, 104 and healthy 1100, 1101, 1104, 1109.
        let median = heat_map_table(&sweep, &sweep.heat_maps[1], &rows).unwrap();
        assert_eq!(median.values[1][0], 1100.0);
        // t90 only at seed level 0: the other seeds have no value and are counted so.
        let t90 = heat_map_table(&sweep, &sweep.heat_maps[2], &rows).unwrap();
        assert_eq!(t90.values[0], [5.0, 6.0]);
        assert_eq!(
            t90.counts[1][1],
            CellCount {
                scenarios: 8,
                failed: 4,
                without_value: 3
            }
        );
        assert!(
            t90.summary()
                .contains("| 30 | 5.000 (2 of 8) | 6.000 (1 of 8) |")
        );
        // Held at b = 30 and healthy, reduced over nothing: one scenario a cell.
        let held = heat_map_table(&sweep, &sweep.heat_maps[4], &rows).unwrap();
        assert_eq!(held.title, "t90_s (b (deg) = 30, health = healthy)");
        assert_eq!(held.x_levels, ["1", "2", "3", "4"]);
        assert_eq!(held.values[0][0], 5.0);
        assert!(held.values[1][1].is_nan());
        assert!(held.counts.iter().flatten().all(|c| c.scenarios == 1));
        assert!(
            held.summary()
                .contains("- reduced over: none (8 scenarios in 8 cells)")
        );
    }

    #[test]
    fn the_command_line_redraws_every_map_per_reduction_under_full_names() {
        let mut sweep = grid("{x: a, y: b (deg), metric: overshoot_deg, reduce: max}");
        assert_eq!(
            sweep.heat_map_stem(&sweep.heat_maps[0]),
            "heatmap-overshoot_deg"
        );
        // A metric alone keeps the short name.
        sweep.override_heat_maps(Some("t90_s"), &[]).unwrap();
        assert_eq!(sweep.heat_map_stem(&sweep.heat_maps[0]), "heatmap-t90_s");
        sweep
            .override_heat_maps(None, &[Reduce::Mean, Reduce::Percentile(99.5)])
            .unwrap();
        let stems: Vec<String> = sweep
            .heat_maps
            .iter()
            .map(|m| sweep.heat_map_stem(m))
            .collect();
        assert_eq!(
            stems,
            [
                "heatmap-t90_s-mean-over-seed+health",
                "heatmap-t90_s-p99.5-over-seed+health",
            ]
        );
        // Maps the override makes equal are drawn once.
        let mut sweep = grid("[{x: a, y: seed, metric: t90_s}, {x: a, y: seed}]");
        assert_eq!(sweep.heat_maps.len(), 2);
        sweep.override_heat_maps(Some("t90_s"), &[]).unwrap();
        assert_eq!(sweep.heat_maps.len(), 1);
        let error = sweep
            .override_heat_maps(Some("speed"), &[])
            .unwrap_err()
            .to_string();
        assert!(
            error.starts_with("grid.yaml: --metric speed: no such metric"),
            "{error}"
        );
    }

    #[test]
    fn the_sea_state_maps_of_the_documentation_parse_as_it_says() {
        let levels = |labels: &[&str]| {
            labels
                .iter()
                .map(|l| format!("{{label: {l}, set: {{rcs.compensator: 1}}}}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let text = format!(
            "system: none.ssd\nstop: 10\naxes:\n\
             \x20 - {{name: Hs, parameter: sea.hs, values: [0.9, 2, 3.25, 4, 5]}}\n\
             \x20 - {{name: direction, parameter: sea.dir, unit: deg, values: [0, 45, 90, 180]}}\n\
             \x20 - {{name: seed, parameter: sea.seed, values: [1, 2, 3]}}\n\
             \x20 - {{name: health, levels: [{}]}}\n\
             \x20 - {{name: compensator, levels: [{}]}}\n\
             heatmap:\n\
             \x20 - x: Hs\n\
             \x20   y: direction\n\
             \x20   metric: [overshoot_deg, max_abs_c_deg]\n\
             \x20   reduce: [mean, p95]\n\
             \x20   where: {{health: faulted, compensator: C1}}\n\
             \x20   over: [seed]\n\
             \x20 - {{x: Hs, y: direction, metric: max_abs_c_deg, reduce: max, where: {{health: healthy}}}}\n",
            levels(&["healthy", "faulted"]),
            levels(&["\"off\"", "C1", "C2"]),
        );
        let sweep = Sweep::parse(&text, Path::new("sea.yaml")).unwrap();
        let stems: Vec<String> = sweep
            .heat_maps
            .iter()
            .map(|m| sweep.heat_map_stem(m))
            .collect();
        assert_eq!(
            stems,
            [
                "heatmap-overshoot_deg-mean-health=faulted-compensator=C1-over-seed",
                "heatmap-overshoot_deg-p95-health=faulted-compensator=C1-over-seed",
                "heatmap-max_abs_c_deg-mean-health=faulted-compensator=C1-over-seed",
                "heatmap-max_abs_c_deg-p95-health=faulted-compensator=C1-over-seed",
                "heatmap-max_abs_c_deg-max-health=healthy-over-seed+compensator",
            ]
        );
        // A held level found by its value.
        let by_value = text.replace("{health: healthy}", "{health: healthy, Hs: 3.25}");
        let by_value = by_value.replace(
            "x: Hs, y: direction, metric: max",
            "x: seed, y: direction, metric: max",
        );
        let sweep = Sweep::parse(&by_value, Path::new("sea.yaml")).unwrap();
        assert_eq!(
            sweep.heat_maps[4].fixed_levels,
            [
                ("Hs".to_string(), "3.25".to_string()),
                ("health".to_string(), "healthy".to_string())
            ]
        );
    }

    #[test]
    fn file_name_pieces_are_safe() {
        assert_eq!(file_name_piece("fault time (s)"), "fault_time_s");
        assert_eq!(file_name_piece("-30"), "-30");
        assert_eq!(file_name_piece("a/b\\c:d"), "a_b_c_d");
        assert_eq!(file_name_piece("(?)"), "_");
    }

    #[test]
    fn four_significant_digits() {
        assert_eq!(four_digits(8.25), "8.250");
        assert_eq!(four_digits(103.7), "103.7");
        assert_eq!(four_digits(12345.6), "12346");
        assert_eq!(four_digits(0.012345), "0.01235");
        assert_eq!(four_digits(0.0), "0.000");
        assert_eq!(four_digits(f64::NAN), "NaN");
    }
}
