//! Time series in the CSV format fmpy reads and writes: a quoted header of names whose first
//! column is the time, then one row of numbers per sample.

use std::io::Write;
use std::path::Path;

/// Why a results file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {source}")]
    Csv { path: String, source: csv::Error },
    #[error("{path}, line {line}: {message}")]
    Format {
        path: String,
        line: u64,
        message: String,
    },
    #[error("{path}: no column named \"{name}\"")]
    MissingColumn { path: String, name: String },
}

/// Columns of samples; column 0 is the time.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl TimeSeries {
    pub fn new(names: Vec<String>) -> Self {
        TimeSeries {
            names,
            rows: Vec::new(),
        }
    }

    /// The values of the column `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let index = self.names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|row| row[index]).collect())
    }

    /// Like [`column`](Self::column), with an error that names the file.
    pub fn require(&self, name: &str, path: &str) -> Result<Vec<f64>, ResultsError> {
        self.column(name)
            .ok_or_else(|| ResultsError::MissingColumn {
                path: path.to_string(),
                name: name.to_string(),
            })
    }

    pub fn time(&self) -> Vec<f64> {
        self.rows.iter().map(|row| row[0]).collect()
    }

    /// Reads a CSV file with a header; every cell must be a number (Booleans as 0/1).
    pub fn read(path: impl AsRef<Path>) -> Result<Self, ResultsError> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_path(path)
            .map_err(|source| ResultsError::Csv {
                path: origin.clone(),
                source,
            })?;
        let names: Vec<String> = reader
            .headers()
            .map_err(|source| ResultsError::Csv {
                path: origin.clone(),
                source,
            })?
            .iter()
            .map(|name| name.trim().to_string())
            .collect();
        let mut series = TimeSeries::new(names);
        for record in reader.records() {
            let record = record.map_err(|source| ResultsError::Csv {
                path: origin.clone(),
                source,
            })?;
            let line = record.position().map_or(0, |p| p.line());
            let row = record
                .iter()
                .enumerate()
                .map(|(column, cell)| {
                    cell.trim()
                        .parse::<f64>()
                        .map_err(|_| ResultsError::Format {
                            path: origin.clone(),
                            line,
                            message: format!(
                                "column \"{}\": \"{cell}\" is not a number",
                                series.names[column]
                            ),
                        })
                })
                .collect::<Result<Vec<f64>, _>>()?;
            if row.len() != series.names.len() {
                return Err(ResultsError::Format {
                    path: origin,
                    line,
                    message: format!(
                        "{} values, the header has {}",
                        row.len(),
                        series.names.len()
                    ),
                });
            }
            series.rows.push(row);
        }
        Ok(series)
    }

    /// Writes the series as fmpy does: quoted names, shortest round-trip numbers.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), ResultsError> {
        write_rows(
            path.as_ref(),
            &self.names,
            self.rows.iter().map(Vec::as_slice),
        )
    }
}

/// Writes rows of numbers under `names` as fmpy does (see [`TimeSeries::write`]).
pub fn write_rows<'a>(
    path: &Path,
    names: &[String],
    rows: impl Iterator<Item = &'a [f64]>,
) -> Result<(), ResultsError> {
    let io = |source| ResultsError::Io {
        path: path.display().to_string(),
        source,
    };
    let file = std::fs::File::create(path).map_err(io)?;
    let mut out = std::io::BufWriter::new(file);
    write_header(&mut out, names).map_err(io)?;
    let mut digits = ryu::Buffer::new();
    for row in rows {
        write_row(&mut out, &mut digits, row).map_err(io)?;
    }
    out.flush().map_err(io)
}

/// The header line of fmpy's CSV: the names, quoted.
pub fn write_header(out: &mut impl Write, names: &[String]) -> std::io::Result<()> {
    let header: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    writeln!(out, "{}", header.join(","))
}

/// One row of fmpy's CSV. Shortest round-trip digits (ryu), written straight into the
/// buffer: at 10^5 rows and more, formatting is a noticeable share of a run.
pub fn write_row(
    out: &mut impl Write,
    digits: &mut ryu::Buffer,
    row: &[f64],
) -> std::io::Result<()> {
    for (column, value) in row.iter().enumerate() {
        if column > 0 {
            out.write_all(b",")?;
        }
        out.write_all(digits.format(*value).as_bytes())?;
    }
    out.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_then_read_is_exact_and_bad_cells_name_the_line() {
        let dir = std::env::temp_dir().join(format!("results-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.csv");
        let mut series = TimeSeries::new(vec!["time".into(), "y".into()]);
        series.rows.push(vec![0.0, 0.1 + 0.2]);
        series.rows.push(vec![0.1, -1e-300]);
        series.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("\"time\",\"y\"\n"), "{text}");
        assert_eq!(TimeSeries::read(&path).unwrap(), series);
        std::fs::write(&path, "\"time\",\"y\"\n0,1\n0.1,True\n").unwrap();
        let error = TimeSeries::read(&path).unwrap_err().to_string();
        assert!(
            error.contains("line 3") && error.contains("True"),
            "{error}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
