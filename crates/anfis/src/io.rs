//! Versioned JSON persistence and export to the MATLAB `.fis` text format.
//!
//! # JSON (`anfis-fis`, version 1)
//!
//! ```json
//! {
//!   "format": "anfis-fis",
//!   "version": 1,
//!   "inputs": [
//!     { "name": "in1", "range": [0.0, 1.0],
//!       "mfs": [ { "a": 0.5, "b": 2.0, "c": 0.0 }, { "a": 0.5, "b": 2.0, "c": 1.0 } ] }
//!   ],
//!   "output": { "name": "out1", "range": [0.0, 1.0] },
//!   "consequents": [ [0.0, 0.0], [0.0, 0.0] ]
//! }
//! ```
//!
//! `consequents` has one `[p_1, ..., p_n, r]` array per rule, rules in grid order (last input
//! fastest). Loading checks the format and version first, then the structure: at least one
//! input, each with at least one MF, one consequent array of length `n + 1` per rule, all values
//! finite, widths `a > 0`, ranges with `min <= max`, valid names. Unknown fields are rejected.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::error::AnfisError;
use crate::fis::{Anfis, InputVar, OutputVar, check_name};
use crate::mf::BellMf;

/// Value of the `format` field.
pub const JSON_FORMAT: &str = "anfis-fis";
/// Current (and only) `version`.
pub const JSON_VERSION: u64 = 1;

#[derive(Deserialize)]
struct Header {
    format: String,
    version: u64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonInput {
    name: String,
    range: [f64; 2],
    mfs: Vec<BellMf>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonOutput {
    name: String,
    range: [f64; 2],
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonFis {
    format: String,
    version: u64,
    inputs: Vec<JsonInput>,
    output: JsonOutput,
    consequents: Vec<Vec<f64>>,
}

/// Format a number for `.fis`: integers without a decimal point, other values with the
/// shortest representation that reads back exactly (exponent form outside `[1e-4, 1e15)`).
fn fis_num(v: f64) -> String {
    let a = v.abs();
    if v == v.trunc() && a < 1e15 {
        format!("{}", v as i64)
    } else if (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn fis_vec(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| fis_num(x)).collect();
    format!("[{}]", parts.join(" "))
}

impl Anfis {
    /// Serialise as versioned JSON (`{"format": "anfis-fis", "version": 1, ...}`, pretty).
    pub fn to_json(&self) -> String {
        let p = self.n_inputs() + 1;
        let doc = JsonFis {
            format: JSON_FORMAT.to_owned(),
            version: JSON_VERSION,
            inputs: self
                .inputs
                .iter()
                .map(|i| JsonInput {
                    name: i.name.clone(),
                    range: i.range,
                    mfs: i.mfs.clone(),
                })
                .collect(),
            output: JsonOutput {
                name: self.output.name.clone(),
                range: self.output.range,
            },
            consequents: self
                .consequents
                .chunks_exact(p)
                .map(<[f64]>::to_vec)
                .collect(),
        };
        serde_json::to_string_pretty(&doc).expect("serialising plain data cannot fail")
    }

    /// Load and validate a FIS written by [`Anfis::to_json`].
    ///
    /// # Errors
    /// [`AnfisError::Json`] for malformed JSON or a wrong shape,
    /// [`AnfisError::UnsupportedFormat`] / [`AnfisError::UnsupportedVersion`] for another
    /// document kind or version, and the structural errors of [`Anfis::new`]
    /// ([`AnfisError::ParameterCount`], [`AnfisError::NonFiniteParameter`],
    /// [`AnfisError::NonPositiveWidth`], ...).
    pub fn from_json(text: &str) -> Result<Self, AnfisError> {
        let header: Header = serde_json::from_str(text)?;
        if header.format != JSON_FORMAT {
            return Err(AnfisError::UnsupportedFormat {
                found: header.format,
            });
        }
        if header.version != JSON_VERSION {
            return Err(AnfisError::UnsupportedVersion {
                found: header.version,
            });
        }
        let doc: JsonFis = serde_json::from_str(text)?;
        let n = doc.inputs.len();
        if n == 0 {
            return Err(AnfisError::InvalidStructure("no inputs".into()));
        }
        let rules = doc
            .inputs
            .iter()
            .try_fold(1usize, |acc, i| acc.checked_mul(i.mfs.len()))
            .ok_or_else(|| AnfisError::InvalidStructure("number of rules overflows".into()))?;
        if doc.consequents.len() != rules {
            return Err(AnfisError::ParameterCount {
                what: "rules (consequent arrays)".into(),
                expected: rules,
                found: doc.consequents.len(),
            });
        }
        for (k, c) in doc.consequents.iter().enumerate() {
            if c.len() != n + 1 {
                return Err(AnfisError::ParameterCount {
                    what: format!("consequent of rule {}", k + 1),
                    expected: n + 1,
                    found: c.len(),
                });
            }
        }
        let inputs = doc
            .inputs
            .into_iter()
            .map(|i| InputVar {
                name: i.name,
                range: i.range,
                mfs: i.mfs,
            })
            .collect();
        let output = OutputVar {
            name: doc.output.name,
            range: doc.output.range,
        };
        Anfis::new(inputs, output, doc.consequents.concat())
    }

    /// Export as MATLAB Fuzzy Logic Toolbox `.fis` text (`readfis`-compatible) with system
    /// name `name`.
    ///
    /// Layout: `[System]` (Type='sugeno', Version=2.0, AndMethod='prod', OrMethod='max',
    /// ImpMethod='prod', AggMethod='sum', DefuzzMethod='wtaver'), one `[InputJ]` section per
    /// input with `MFi='inJmfi':'gbellmf',[a b c]`, `[Output1]` with one `linear` MF per rule
    /// `MFk='out1mfk':'linear',[p_1 ... p_n r]`, and `[Rules]` with lines
    /// `d_1 d_2 ... d_n, k (1) : 1` (1-based MF indices, output MF, weight, AND connection).
    /// Numbers are written so that they read back exactly.
    ///
    /// # Errors
    /// [`AnfisError::InvalidName`] if `name` is empty or contains a quote or line break.
    pub fn to_fis_text(&self, name: &str) -> Result<String, AnfisError> {
        check_name(name)?;
        let n = self.n_inputs();
        let r = self.n_rules();
        let mut s = String::new();
        // Writing to a String cannot fail.
        let _ = writeln!(s, "[System]");
        let _ = writeln!(s, "Name='{name}'");
        let _ = writeln!(s, "Type='sugeno'");
        let _ = writeln!(s, "Version=2.0");
        let _ = writeln!(s, "NumInputs={n}");
        let _ = writeln!(s, "NumOutputs=1");
        let _ = writeln!(s, "NumRules={r}");
        let _ = writeln!(s, "AndMethod='prod'");
        let _ = writeln!(s, "OrMethod='max'");
        let _ = writeln!(s, "ImpMethod='prod'");
        let _ = writeln!(s, "AggMethod='sum'");
        let _ = writeln!(s, "DefuzzMethod='wtaver'");
        for (j, inp) in self.inputs.iter().enumerate() {
            let _ = writeln!(s);
            let _ = writeln!(s, "[Input{}]", j + 1);
            let _ = writeln!(s, "Name='{}'", inp.name);
            let _ = writeln!(s, "Range={}", fis_vec(&inp.range));
            let _ = writeln!(s, "NumMFs={}", inp.mfs.len());
            for (m, mf) in inp.mfs.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "MF{}='in{}mf{}':'gbellmf',{}",
                    m + 1,
                    j + 1,
                    m + 1,
                    fis_vec(&mf.params())
                );
            }
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "[Output1]");
        let _ = writeln!(s, "Name='{}'", self.output.name);
        let _ = writeln!(s, "Range={}", fis_vec(&self.output.range));
        let _ = writeln!(s, "NumMFs={r}");
        for k in 0..r {
            let _ = writeln!(
                s,
                "MF{}='out1mf{}':'linear',{}",
                k + 1,
                k + 1,
                fis_vec(self.rule_consequent(k))
            );
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "[Rules]");
        for k in 0..r {
            let ante: Vec<String> = self
                .rule_antecedent(k)
                .iter()
                .map(|d| (d + 1).to_string())
                .collect();
            let _ = writeln!(s, "{}, {} (1) : 1", ante.join(" "), k + 1);
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::fis_num;

    #[test]
    fn number_format() {
        assert_eq!(fis_num(2.0), "2");
        assert_eq!(fis_num(-3.0), "-3");
        assert_eq!(fis_num(0.0), "0");
        assert_eq!(fis_num(0.25), "0.25");
        assert_eq!(fis_num(-1.5e-7), "-1.5e-7");
        assert_eq!(fis_num(1e20), "1e20");
        for v in [0.1, 1.0 / 3.0, -2.5e-3 - 1.0 / 7.0, 1.234e-9, 6.02e23] {
            assert_eq!(fis_num(v).parse::<f64>().unwrap(), v);
        }
    }
}
