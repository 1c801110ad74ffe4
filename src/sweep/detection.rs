//! The metrics of a rudder sensor check (`metrics: detection`): whether and when the
//! RcsController's check flagged a rudder sensor fault, and how close its statistic came to
//! the threshold (see the `rcs::sensor_check` module).

/// The variables the detection metrics read, in this order.
pub const DETECTION_VARIABLES: [&str; 2] = ["rcs.sensor_fault", "rcs.consistency_sum"];

/// What the check reported over one run, from the first point after the start.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectionMetrics {
    /// 1 if the flag was set at any point, else 0 (the flag's maximum).
    pub detected: f64,
    /// The first time the flag was set, s; `None` if it never was.
    pub detection_time_s: Option<f64>,
    /// The largest CUSUM statistic, deg.
    pub max_consistency_sum_deg: f64,
}

/// One point of a run: its time, the flag (0 or 1) and the CUSUM statistic, rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectionSample {
    pub t: f64,
    pub sensor_fault: f64,
    pub consistency_sum: f64,
}

impl DetectionMetrics {
    /// The metrics of the points of one run (none: nothing detected, statistic 0).
    pub fn of(samples: &[DetectionSample]) -> DetectionMetrics {
        let detection_time_s = samples.iter().find(|s| s.sensor_fault > 0.5).map(|s| s.t);
        DetectionMetrics {
            detected: if detection_time_s.is_some() { 1.0 } else { 0.0 },
            detection_time_s,
            max_consistency_sum_deg: samples
                .iter()
                .map(|s| s.consistency_sum.to_degrees())
                .fold(0.0, f64::max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, sensor_fault: f64, consistency_sum: f64) -> DetectionSample {
        DetectionSample {
            t,
            sensor_fault,
            consistency_sum,
        }
    }

    #[test]
    fn the_first_point_with_the_flag_set_is_the_detection_time() {
        let samples = [
            sample(0.1, 0.0, 0.0),
            sample(0.2, 0.0, 0.01),
            sample(0.3, 1.0, 0.03),
            sample(0.4, 1.0, 0.02),
            sample(0.5, 1.0, 0.05),
        ];
        let metrics = DetectionMetrics::of(&samples);
        assert_eq!(metrics.detected, 1.0);
        assert_eq!(metrics.detection_time_s, Some(0.3));
        assert_eq!(metrics.max_consistency_sum_deg, 0.05_f64.to_degrees());
    }

    #[test]
    fn a_run_without_the_flag_has_no_detection_time() {
        let samples = [sample(0.1, 0.0, 0.004), sample(0.2, 0.0, 0.002)];
        let metrics = DetectionMetrics::of(&samples);
        assert_eq!(metrics.detected, 0.0);
        assert_eq!(metrics.detection_time_s, None);
        assert_eq!(metrics.max_consistency_sum_deg, 0.004_f64.to_degrees());
        let empty = DetectionMetrics::of(&[]);
        assert_eq!((empty.detected, empty.max_consistency_sum_deg), (0.0, 0.0));
    }
}
