//! Plots of time series (stacked panels sharing the time axis) and of ship tracks, as PNG or
//! SVG chosen by the file extension.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot draw {path}: {message}")]
    Draw { path: String, message: String },
    #[error("{path}: the extension must be .png or .svg")]
    Extension { path: String },
    #[error("{path}: nothing to plot ({what})")]
    Empty { path: String, what: String },
}

/// One curve.
pub struct Series<'a> {
    pub label: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
    /// Drawn dashed when true (a desired or estimated value beside a measured one).
    pub dashed: bool,
}

impl<'a> Series<'a> {
    /// A solid curve.
    pub fn line(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Self {
        Series {
            label,
            x,
            y,
            dashed: false,
        }
    }

    /// A dashed curve (a desired or estimated value beside a measured one).
    pub fn dashed(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Self {
        Series {
            label,
            x,
            y,
            dashed: true,
        }
    }
}

/// One panel of stacked time plots.
pub struct Panel<'a> {
    pub title: &'a str,
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
}

const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
];

/// Panels stacked vertically, all against the same x axis (`x_label`).
pub fn stacked(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel<'_>],
) -> Result<(), PlotError> {
    let height = 60 + 260 * panels.len() as u32;
    render(
        path,
        (1000, height),
        &Figure::Stacked {
            title,
            x_label,
            panels,
        },
    )
}

/// A column of [`side_by_side`] panels under its own title.
pub struct Column<'a> {
    pub title: &'a str,
    pub panels: Vec<Panel<'a>>,
}

/// Columns of stacked panels side by side, all against the same x axis (`x_label`). The
/// panels of a row share their y range, so that the columns compare at a glance; every column
/// must have the same number of panels.
pub fn side_by_side(
    path: &Path,
    title: &str,
    x_label: &str,
    columns: &[Column<'_>],
) -> Result<(), PlotError> {
    let rows = columns.first().map_or(0, |c| c.panels.len());
    if columns.is_empty() || columns.iter().any(|c| c.panels.len() != rows) {
        return Err(PlotError::Empty {
            path: path.display().to_string(),
            what: "columns with the same number of panels".to_string(),
        });
    }
    let width = 40 + 620 * columns.len() as u32;
    let height = 90 + 240 * rows as u32;
    render(
        path,
        (width, height),
        &Figure::SideBySide {
            title,
            x_label,
            columns,
        },
    )
}

/// A track (x horizontal, y vertical) with equal scales, e.g. east against north.
pub fn track(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<(), PlotError> {
    render(
        path,
        (800, 800),
        &Figure::Track {
            title,
            x_label,
            y_label,
            series,
        },
    )
}

type DrawResult = Result<(), String>;

/// What to draw, independent of the backend.
enum Figure<'a> {
    Stacked {
        title: &'a str,
        x_label: &'a str,
        panels: &'a [Panel<'a>],
    },
    Track {
        title: &'a str,
        x_label: &'a str,
        y_label: &'a str,
        series: &'a [Series<'a>],
    },
    SideBySide {
        title: &'a str,
        x_label: &'a str,
        columns: &'a [Column<'a>],
    },
    HeatMap(&'a HeatMap<'a>),
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &Figure<'_>) -> DrawResult {
    match figure {
        Figure::Stacked {
            title,
            x_label,
            panels,
        } => draw_stacked(root, title, x_label, panels),
        Figure::Track {
            title,
            x_label,
            y_label,
            series,
        } => draw_track(root, title, x_label, y_label, series),
        Figure::SideBySide {
            title,
            x_label,
            columns,
        } => draw_side_by_side(root, title, x_label, columns),
        Figure::HeatMap(map) => draw_heat_map(root, map),
    }
}

fn render(path: &Path, size: (u32, u32), figure: &Figure<'_>) -> Result<(), PlotError> {
    let error = |message: String| PlotError::Draw {
        path: path.display().to_string(),
        message,
    };
    match path.extension().and_then(|e| e.to_str()) {
        Some("png") => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw(&root, figure).map_err(error)?;
            root.present().map_err(|e| error(e.to_string()))
        }
        Some("svg") => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw(&root, figure).map_err(error)?;
            root.present().map_err(|e| error(e.to_string()))
        }
        _ => Err(PlotError::Extension {
            path: path.display().to_string(),
        }),
    }
}

fn bounds<'a>(values: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 1.0, hi + 1.0);
    }
    let margin = 0.05 * (hi - lo);
    (lo - margin, hi + margin)
}

fn draw_stacked<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    panels: &[Panel<'_>],
) -> DrawResult {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let root = root.titled(title, ("sans-serif", 24)).map_err(e)?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (area, panel) in areas.iter().zip(panels) {
        let y_range = bounds(panel.series.iter().flat_map(|s| s.y.iter()));
        draw_panel(area, x_label, panel, y_range)?;
    }
    Ok(())
}

fn draw_side_by_side<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    columns: &[Column<'_>],
) -> DrawResult {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let root = root.titled(title, ("sans-serif", 24)).map_err(e)?;
    let rows = columns.first().map_or(0, |c| c.panels.len());
    let y_ranges: Vec<(f64, f64)> = (0..rows)
        .map(|row| {
            bounds(
                columns
                    .iter()
                    .flat_map(|c| c.panels[row].series.iter().flat_map(|s| s.y.iter())),
            )
        })
        .collect();
    let areas = root.split_evenly((1, columns.len()));
    for (area, column) in areas.iter().zip(columns) {
        let area = area.titled(column.title, ("sans-serif", 20)).map_err(e)?;
        let cells = area.split_evenly((rows, 1));
        for ((cell, panel), y_range) in cells.iter().zip(&column.panels).zip(&y_ranges) {
            draw_panel(cell, x_label, panel, *y_range)?;
        }
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x_label: &str,
    panel: &Panel<'_>,
    (y0, y1): (f64, f64),
) -> DrawResult {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    {
        let (x0, x1) = bounds(panel.series.iter().flat_map(|s| s.x.iter()));
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(panel.y_label)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(e)?;
        for (index, series) in panel.series.iter().enumerate() {
            draw_series(&mut chart, series, PALETTE[index % PALETTE.len()]).map_err(e)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

fn draw_series<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    series: &Series<'_>,
    color: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let points: Vec<(f64, f64)> = series
        .x
        .iter()
        .zip(series.y)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(&x, &y)| (x, y))
        .collect();
    let style = ShapeStyle::from(color).stroke_width(2);
    let annotation = if series.dashed {
        chart.draw_series(DashedLineSeries::new(points, 8, 5, style))?
    } else {
        chart.draw_series(LineSeries::new(points, style))?
    };
    annotation
        .label(series.label.to_string())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    Ok(())
}

fn draw_track<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> DrawResult {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (x0, x1) = bounds(series.iter().flat_map(|s| s.x.iter()));
    let (y0, y1) = bounds(series.iter().flat_map(|s| s.y.iter()));
    // Equal scales: widen the shorter range.
    let half = 0.5 * (x1 - x0).max(y1 - y0);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    for (index, s) in series.iter().enumerate() {
        draw_series(&mut chart, s, PALETTE[index % PALETTE.len()]).map_err(e)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    Ok(())
}

/// A heat map: `values[row][column]` over the levels of two swept quantities (`NaN` cells are
/// left grey), each cell labelled with its value, with a colour scale beside it.
pub struct HeatMap<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x_levels: &'a [String],
    pub y_levels: &'a [String],
    pub values: &'a [Vec<f64>],
    pub metric: &'a str,
}

pub fn heat_map(path: &Path, map: &HeatMap<'_>) -> Result<(), PlotError> {
    if map.x_levels.is_empty() || map.y_levels.is_empty() {
        return Err(PlotError::Empty {
            path: path.display().to_string(),
            what: "no levels".into(),
        });
    }
    let size = (
        (180 + 70 * map.x_levels.len() as u32).clamp(640, 1800),
        (160 + 44 * map.y_levels.len() as u32).clamp(420, 1400),
    );
    render(path, size, &Figure::HeatMap(map))
}

fn draw_heat_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &HeatMap<'_>,
) -> DrawResult {
    use plotters::style::colors::colormaps::ViridisRGB;
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (width, _) = root.dim_in_pixel();
    let (plot_area, scale_area) = root.split_horizontally(width.saturating_sub(120));
    let finite = map.values.iter().flatten().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    let (lo, hi) = if lo.is_finite() {
        (lo, hi.max(lo + 1e-12))
    } else {
        (0.0, 1.0)
    };
    let colour = |v: f64| -> RGBColor {
        if v.is_finite() {
            ViridisRGB::get_color_normalized(v, lo, hi)
        } else {
            RGBColor(200, 200, 200)
        }
    };
    let (columns, rows) = (map.x_levels.len(), map.y_levels.len());
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(map.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(44)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..columns as f64, 0.0..rows as f64)
        .map_err(e)?;
    let x_levels = map.x_levels.to_vec();
    let y_levels = map.y_levels.to_vec();
    let label = |levels: &[String], v: f64| -> String {
        let index = v - 0.5;
        if index >= 0.0 && index.fract().abs() < 1e-9 {
            levels.get(index as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label)
        .y_desc(map.y_label)
        .x_labels(2 * columns + 1)
        .y_labels(2 * rows + 1)
        .x_label_formatter(&|v| label(&x_levels, *v))
        .y_label_formatter(&|v| label(&y_levels, *v))
        .draw()
        .map_err(e)?;
    for (row, values) in map.values.iter().enumerate() {
        for (column, &value) in values.iter().enumerate() {
            let (x, y) = (column as f64, row as f64);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x, y), (x + 1.0, y + 1.0)],
                    colour(value).filled(),
                )))
                .map_err(e)?;
            let bright = value.is_finite() && (value - lo) / (hi - lo) > 0.6;
            let text_colour = if bright { BLACK } else { WHITE };
            let text = if value.is_finite() {
                format!("{value:.3}")
            } else {
                "-".into()
            };
            chart
                .draw_series(std::iter::once(Text::new(
                    text,
                    (x + 0.5, y + 0.5),
                    ("sans-serif", 12).into_font().color(&text_colour).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Center,
                        ),
                    ),
                )))
                .map_err(e)?;
        }
    }
    draw_colour_scale(&scale_area, map.metric, (lo, hi))
}

/// The colour scale beside a heat map, from `lo` to `hi`.
fn draw_colour_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    metric: &str,
    (lo, hi): (f64, f64),
) -> DrawResult {
    use plotters::style::colors::colormaps::ViridisRGB;
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut scale = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(54)
        .margin_right(4)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(e)?;
    let span = hi - lo;
    let decimals = if span >= 100.0 {
        0
    } else if span >= 1.0 {
        1
    } else {
        3
    };
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(metric)
        .axis_desc_style(("sans-serif", 14))
        .y_label_style(("sans-serif", 12))
        .y_labels(8)
        .y_label_formatter(&|v| format!("{v:.decimals$}"))
        .draw()
        .map_err(e)?;
    let bands = 64;
    scale
        .draw_series((0..bands).map(|k| {
            let (a, b) = (
                lo + (hi - lo) * k as f64 / bands as f64,
                lo + (hi - lo) * (k + 1) as f64 / bands as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                ViridisRGB::get_color_normalized(0.5 * (a + b), lo, hi).filled(),
            )
        }))
        .map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_and_svg_are_written_and_other_extensions_refused() {
        let dir = std::env::temp_dir().join(format!("plot-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let t: Vec<f64> = (0..100).map(|i| i as f64).collect();
        let y: Vec<f64> = t.iter().map(|t| (t / 10.0).sin()).collect();
        let panels = [Panel {
            title: "sine",
            y_label: "y",
            series: vec![Series {
                label: "y",
                x: &t,
                y: &y,
                dashed: false,
            }],
        }];
        for name in ["a.png", "a.svg"] {
            let path = dir.join(name);
            stacked(&path, "test", "t (s)", &panels).unwrap();
            assert!(std::fs::metadata(&path).unwrap().len() > 1000, "{name}");
        }
        assert!(matches!(
            stacked(&dir.join("a.jpg"), "t", "t", &panels),
            Err(PlotError::Extension { .. })
        ));
        let levels = vec!["0.1".to_string(), "0.5".to_string(), "1".to_string()];
        let values = vec![vec![1.0, 2.0, f64::NAN], vec![0.5, 3.0, 4.0]];
        let map = HeatMap {
            title: "map",
            x_label: "f1",
            y_label: "f2",
            x_levels: &levels,
            y_levels: &levels[..2],
            values: &values,
            metric: "overshoot (deg)",
        };
        for name in ["h.png", "h.svg"] {
            let path = dir.join(name);
            heat_map(&path, &map).unwrap();
            assert!(std::fs::metadata(&path).unwrap().len() > 1000, "{name}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
