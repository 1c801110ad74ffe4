//! The generalised bell membership function and its parameter derivatives.

use serde::{Deserialize, Serialize};

/// Generalised bell membership function (MATLAB `gbellmf`):
///
/// ```text
/// mu(x) = 1 / (1 + ((x - c) / a)^2)^b   written here as   1 / (1 + t2),  t2 = (t1^2)^b,  t1 = (x - c) / a
/// ```
///
/// (`((x-c)/a)^2` is raised to the power `b`, which is MATLAB's `abs((x-c)/a)^(2b)`.)
/// `a` is the half width (`mu = 0.5` at `x = c +- a`), `b` controls the slope
/// (`-b / (2a)` at the crossover points) and `c` is the centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BellMf {
    /// Half width; must be > 0 in a valid FIS.
    pub a: f64,
    /// Shape (slope) exponent.
    pub b: f64,
    /// Centre.
    pub c: f64,
}

/// Value and parameter derivatives of a bell MF at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BellEval {
    /// `mu(x)`.
    pub mu: f64,
    /// `d mu / d a`.
    pub da: f64,
    /// `d mu / d b`.
    pub db: f64,
    /// `d mu / d c`.
    pub dc: f64,
}

impl BellMf {
    /// A bell MF with the given parameters.
    pub const fn new(a: f64, b: f64, c: f64) -> Self {
        Self { a, b, c }
    }

    /// The parameters as `[a, b, c]` (the MATLAB order).
    pub const fn params(&self) -> [f64; 3] {
        [self.a, self.b, self.c]
    }

    /// `mu(x)`. Exactly 1 at `x = c` (for `b > 0`), 0 for `x = +-inf`.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let t1 = (x - self.c) / self.a;
        let t2 = (t1 * t1).powf(self.b);
        1.0 / (1.0 + t2)
    }

    /// `mu(x)` and its derivatives w.r.t. `a`, `b`, `c`.
    ///
    /// With `t1 = (x-c)/a`, `t2 = (t1^2)^b`, `D = (1+t2)^2`:
    /// `dmu/da = 2 b t2 / (a D)`, `dmu/db = -ln(t1^2) t2 / D`, `dmu/dc = 2 b t2 / ((x-c) D)`.
    ///
    /// Numerically, `t2 / D` is computed as `t2 mu^2`, which is 0 (not NaN) when `t2`
    /// overflows; `dmu/db` and `dmu/dc` are defined as 0 at `x = c` (their limits for `b > 1/2`)
    /// and whenever `t2 / D` is 0. No NaN arises for finite `x` and finite parameters with
    /// `a != 0`.
    #[inline]
    pub fn eval_with_derivatives(&self, x: f64) -> BellEval {
        let d = x - self.c;
        let t1 = d / self.a;
        let s = t1 * t1;
        let l = s.ln();
        // exp(b ln s) is pow(s, b) for 0 < s < inf; pow handles the edge cases (s = 0: t2 = 0
        // for b > 0, s = inf: t2 = inf for b > 0).
        let t2 = if s > 0.0 && s < f64::INFINITY {
            (self.b * l).exp()
        } else {
            s.powf(self.b)
        };
        let mu = 1.0 / (1.0 + t2);
        // q = t2 / (1 + t2)^2, robust to t2 = inf.
        let q = if t2.is_finite() { t2 * mu * mu } else { 0.0 };
        let two_b_q = 2.0 * self.b * q;
        let da = two_b_q / self.a;
        let db = if d == 0.0 || q == 0.0 { 0.0 } else { -l * q };
        let dc = if d == 0.0 || q == 0.0 {
            0.0
        } else {
            two_b_q / d
        };
        BellEval { mu, da, db, dc }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossover_and_centre() {
        let mf = BellMf::new(2.0, 3.0, 1.0);
        assert_eq!(mf.eval(1.0), 1.0);
        assert!((mf.eval(3.0) - 0.5).abs() < 1e-15);
        assert!((mf.eval(-1.0) - 0.5).abs() < 1e-15);
        assert_eq!(mf.eval(f64::INFINITY), 0.0);
        assert_eq!(mf.eval(f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn derivatives_at_centre_are_finite() {
        let mf = BellMf::new(0.7, 2.0, 0.3);
        let e = mf.eval_with_derivatives(0.3);
        assert_eq!(e.mu, 1.0);
        assert_eq!(e.da, 0.0);
        assert_eq!(e.db, 0.0);
        assert_eq!(e.dc, 0.0);
    }

    #[test]
    fn derivatives_far_away_are_zero_not_nan() {
        let mf = BellMf::new(0.5, 2.0, 0.0);
        for x in [1e100, -1e160, 1e300, f64::MAX, f64::INFINITY] {
            let e = mf.eval_with_derivatives(x);
            assert!(e.mu.is_finite() && e.da.is_finite() && e.db.is_finite() && e.dc.is_finite());
            assert!(e.mu >= 0.0);
        }
    }

    #[test]
    fn matches_eval() {
        let mf = BellMf::new(1.3, 1.7, -0.4);
        for i in -50..50 {
            let x = i as f64 * 0.173;
            let e = mf.eval_with_derivatives(x);
            assert!((e.mu - mf.eval(x)).abs() < 1e-14, "x = {x}");
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mf = BellMf::new(1.3, 1.7, -0.4);
        let h = 1e-6;
        for i in -20..20 {
            let x = i as f64 * 0.31 + 0.05;
            let e = mf.eval_with_derivatives(x);
            let fd = |f: &dyn Fn(f64) -> BellMf, p: f64| {
                (f(p + h).eval(x) - f(p - h).eval(x)) / (2.0 * h)
            };
            let da = fd(&|a| BellMf::new(a, mf.b, mf.c), mf.a);
            let db = fd(&|b| BellMf::new(mf.a, b, mf.c), mf.b);
            let dc = fd(&|c| BellMf::new(mf.a, mf.b, c), mf.c);
            assert!((e.da - da).abs() <= 1e-7 * (1.0 + da.abs()), "da at {x}");
            assert!((e.db - db).abs() <= 1e-7 * (1.0 + db.abs()), "db at {x}");
            assert!((e.dc - dc).abs() <= 1e-7 * (1.0 + dc.abs()), "dc at {x}");
        }
    }
}
