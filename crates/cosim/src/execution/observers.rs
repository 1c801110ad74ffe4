//! Observers: what sees every communication point. A probe addresses one variable; a
//! [`ProbeReader`] reads many in as few FMU calls as it can; a [`Recorder`] keeps them in
//! memory and writes fmpy's CSV.

use super::{Execution, ExecutionError};
use crate::slave::VariableRef;
use crate::timeseries::{ResultsError, TimeSeries, write_header, write_row, write_rows};
use model_description::ValueKind;
use std::io::Write;
use std::path::Path;

/// Sees every communication point (after initialisation and after every step).
pub trait Observer {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError>;
}

/// A variable addressed as `component.variable`.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    pub slave: usize,
    pub variable: VariableRef,
    pub label: String,
}

/// Reads a list of probes: the Real ones of each slave in one `fmi2GetReal`, the others one
/// by one.
pub struct ProbeReader {
    probes: Vec<Probe>,
    batches: Vec<RealBatch>,
}

/// Real variables of one slave read together, and the positions (in the probe list) they go
/// to.
struct RealBatch {
    slave: usize,
    vrs: Vec<u32>,
    positions: Vec<usize>,
    values: Vec<f64>,
}

impl ProbeReader {
    pub fn new(probes: Vec<Probe>) -> Self {
        let mut batches: Vec<RealBatch> = Vec::new();
        for (position, probe) in probes.iter().enumerate() {
            if probe.variable.kind != ValueKind::Real {
                continue;
            }
            let batch = match batches.iter().position(|b| b.slave == probe.slave) {
                Some(b) => &mut batches[b],
                None => {
                    batches.push(RealBatch {
                        slave: probe.slave,
                        vrs: Vec::new(),
                        positions: Vec::new(),
                        values: Vec::new(),
                    });
                    batches.last_mut().expect("just pushed")
                }
            };
            batch.vrs.push(probe.variable.value_reference);
            batch.positions.push(position);
            batch.values.push(0.0);
        }
        ProbeReader { probes, batches }
    }

    pub fn probes(&self) -> &[Probe] {
        &self.probes
    }

    /// The value of probe `k` into `row[k]` (Booleans as 0/1).
    pub fn read(
        &mut self,
        execution: &mut Execution,
        row: &mut [f64],
    ) -> Result<(), ExecutionError> {
        for batch in &mut self.batches {
            execution.get_reals(batch.slave, &batch.vrs, &mut batch.values)?;
            for (&position, &value) in batch.positions.iter().zip(&batch.values) {
                row[position] = value;
            }
        }
        for (position, probe) in self.probes.iter().enumerate() {
            if probe.variable.kind != ValueKind::Real {
                row[position] = execution.get(probe)?.as_f64();
            }
        }
        Ok(())
    }
}

/// Records chosen variables at every communication point, in memory (one flat table, no
/// allocation per point), written as fmpy's CSV.
pub struct Recorder {
    reader: ProbeReader,
    names: Vec<String>,
    /// Row after row, `names.len()` values each.
    values: Vec<f64>,
}

impl Recorder {
    pub fn new(probes: Vec<Probe>) -> Self {
        let mut names = vec!["time".to_string()];
        names.extend(probes.iter().map(|p| p.label.clone()));
        Recorder {
            reader: ProbeReader::new(probes),
            names,
            values: Vec::new(),
        }
    }

    /// The number of points recorded.
    pub fn len(&self) -> usize {
        self.values.len() / self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The rows recorded so far.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.names.len())
    }

    /// The recording as a time series.
    pub fn series(&self) -> TimeSeries {
        let mut series = TimeSeries::new(self.names.clone());
        series.rows = self.rows().map(<[f64]>::to_vec).collect();
        series
    }

    /// Writes the recording as fmpy's CSV.
    pub fn write(&self, path: &Path) -> Result<(), ResultsError> {
        write_rows(path, &self.names, self.rows())
    }
}

impl Observer for Recorder {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        let width = self.names.len();
        if self.values.capacity() - self.values.len() < width {
            // Room for the whole run at once, instead of doubling (and copying) as it grows.
            let remaining = execution.remaining_steps().unwrap_or(0).saturating_add(1);
            let points = remaining.clamp(1, 1 << 22) as usize;
            self.values.reserve(points * width);
        }
        let start = self.values.len();
        self.values.resize(start + width, f64::NAN);
        self.values[start] = time;
        let read = self.reader.read(execution, &mut self.values[start + 1..]);
        if read.is_err() {
            // A point that could not be read completely is not recorded.
            self.values.truncate(start);
        }
        read
    }
}

/// Records chosen variables at every communication point straight into fmpy's CSV, holding one
/// row in memory, so that a live run of any length keeps its memory flat. The bytes are those
/// [`Recorder::write`] writes for the same points. Past `limit` bytes it stops writing (the
/// run goes on) and says so through [`CsvRecorder::full_at`].
pub struct CsvRecorder<W: Write> {
    reader: ProbeReader,
    row: Vec<f64>,
    line: Vec<u8>,
    digits: ryu::Buffer,
    out: W,
    written: u64,
    limit: u64,
    full_at: Option<f64>,
    origin: String,
}

impl<W: Write> CsvRecorder<W> {
    /// Writes the header at once; `origin` names the output in errors.
    pub fn new(
        probes: Vec<Probe>,
        mut out: W,
        limit: u64,
        origin: &str,
    ) -> Result<Self, ResultsError> {
        let mut names = vec!["time".to_string()];
        names.extend(probes.iter().map(|p| p.label.clone()));
        let mut header = Vec::new();
        write_header(&mut header, &names).map_err(|source| io_error(origin, source))?;
        out.write_all(&header)
            .map_err(|source| io_error(origin, source))?;
        Ok(CsvRecorder {
            row: vec![f64::NAN; names.len()],
            reader: ProbeReader::new(probes),
            line: Vec::new(),
            digits: ryu::Buffer::new(),
            out,
            written: header.len() as u64,
            limit,
            full_at: None,
            origin: origin.to_string(),
        })
    }

    /// The time of the first point that did not fit under the limit, if one did not.
    pub fn full_at(&self) -> Option<f64> {
        self.full_at
    }

    /// The bytes written so far.
    pub fn written(&self) -> u64 {
        self.written
    }

    /// Flushes what is buffered, for a reader of the output.
    pub fn flush(&mut self) -> Result<(), ResultsError> {
        self.out
            .flush()
            .map_err(|source| io_error(&self.origin, source))
    }

    /// The values of the last point recorded (column 0 the time).
    pub fn last_row(&self) -> &[f64] {
        &self.row
    }
}

fn io_error(origin: &str, source: std::io::Error) -> ResultsError {
    ResultsError::Io {
        path: origin.to_string(),
        source,
    }
}

impl<W: Write> Observer for CsvRecorder<W> {
    fn observe(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        self.row[0] = time;
        self.reader.read(execution, &mut self.row[1..])?;
        if self.full_at.is_some() {
            return Ok(());
        }
        self.line.clear();
        write_row(&mut self.line, &mut self.digits, &self.row)
            .map_err(|source| io_error(&self.origin, source))?;
        if self.written + self.line.len() as u64 > self.limit {
            self.full_at = Some(time);
            return Ok(());
        }
        self.out
            .write_all(&self.line)
            .map_err(|source| io_error(&self.origin, source))?;
        self.written += self.line.len() as u64;
        Ok(())
    }
}
