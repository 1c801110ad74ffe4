//! The recent past of a live run, for the plots: a bounded store whose older samples are
//! decimated as it fills, so that a run of any length holds the same memory.

/// Columns of samples (column 0 the time), at most `capacity` points. When full, every other
/// point is dropped and the stride doubles: the kept points stay evenly spaced, every
/// `stride`-th communication point.
pub struct History {
    columns: Vec<Vec<f64>>,
    capacity: usize,
    stride: u64,
    seen: u64,
}

impl History {
    pub fn new(width: usize, capacity: usize) -> Self {
        History {
            columns: vec![Vec::with_capacity(capacity + 1); width],
            capacity: capacity.max(2),
            stride: 1,
            seen: 0,
        }
    }

    /// Offers a point; returns whether it was kept (and so belongs in the next frame).
    pub fn push(&mut self, row: &[f64]) -> bool {
        let kept = self.seen % self.stride == 0;
        self.seen += 1;
        if !kept {
            return false;
        }
        for (column, value) in self.columns.iter_mut().zip(row) {
            column.push(*value);
        }
        if self.len() > self.capacity {
            for column in &mut self.columns {
                let mut index = 0;
                column.retain(|_| {
                    index += 1;
                    (index - 1) % 2 == 0
                });
            }
            self.stride *= 2;
        }
        true
    }

    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Every how many communication points a sample is kept.
    pub fn stride(&self) -> u64 {
        self.stride
    }

    pub fn column(&self, index: usize) -> &[f64] {
        &self.columns[index]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_run_keeps_at_most_its_capacity_evenly_spaced() {
        let mut history = History::new(2, 1000);
        for n in 0..864_000u64 {
            history.push(&[n as f64 * 0.1, n as f64]);
        }
        assert!(
            history.len() <= 1000 && history.len() > 500,
            "{}",
            history.len()
        );
        let points = history.column(1);
        let gaps: Vec<f64> = points.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(
            gaps.iter().all(|&g| g == history.stride() as f64),
            "even spacing"
        );
        assert_eq!(points[0], 0.0, "the start is kept");
        assert!(864_000.0 - points.last().unwrap() <= history.stride() as f64);
    }

    #[test]
    fn points_are_kept_until_the_store_is_full() {
        let mut history = History::new(1, 8);
        for n in 0..8 {
            assert!(history.push(&[n as f64]));
        }
        assert_eq!(history.column(0), &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert!(history.push(&[8.0]));
        assert_eq!(history.column(0), &[0.0, 2.0, 4.0, 6.0, 8.0]);
        assert!(!history.push(&[9.0]));
        assert!(history.push(&[10.0]));
    }
}
