//! The messages between the page and the studio (docs/studio.md): parsed and checked here,
//! before anything reaches a simulation.

use serde::Deserialize;
use serde_json::Value as Json;

/// The largest message the page may send; a larger one is refused with an error and the
/// session goes on.
pub const MAX_MESSAGE_BYTES: usize = 16 * 1024;
/// The longest run a page may ask for, s (a week).
pub const MAX_STOP: f64 = 7.0 * 86_400.0;
/// At most this many variables in a `watch`.
pub const MAX_WATCHED: usize = 16;

/// How fast a run goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// Real time times this factor.
    Times(f64),
    AsFastAsPossible,
}

impl Speed {
    pub fn to_json(self) -> Json {
        match self {
            Speed::Times(factor) => Json::from(factor),
            Speed::AsFastAsPossible => Json::from("max"),
        }
    }
}

/// A message from the page.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// A system by name, and the stop time of its runs (default: the system's).
    Load {
        system: String,
        stop: Option<f64>,
    },
    Play,
    Pause,
    Step,
    Reset,
    Speed(Speed),
    /// An override of `component.variable` at the current time; the value is checked
    /// against the variable by the session, which knows it.
    Set {
        variable: String,
        value: Json,
    },
    Watch(Vec<String>),
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
enum Raw {
    Load { system: String, stop: Option<f64> },
    Play {},
    Pause {},
    Step {},
    Reset {},
    Speed { value: Json },
    Set { variable: String, value: Json },
    Watch { variables: Vec<String> },
}

/// Parses one text message from the page.
pub fn parse(text: &str) -> Result<Command, String> {
    if text.len() > MAX_MESSAGE_BYTES {
        return Err(format!(
            "a message of {} bytes is refused: at most {MAX_MESSAGE_BYTES}",
            text.len()
        ));
    }
    let raw: Raw = serde_json::from_str(text).map_err(|e| format!("malformed message: {e}"))?;
    Ok(match raw {
        Raw::Load { system, stop } => {
            if let Some(stop) = stop.filter(|s| !(s.is_finite() && *s > 0.0 && *s <= MAX_STOP)) {
                return Err(format!(
                    "stop {stop}: a stop time is a number of seconds above 0 and at most {MAX_STOP}"
                ));
            }
            Command::Load { system, stop }
        }
        Raw::Play {} => Command::Play,
        Raw::Pause {} => Command::Pause,
        Raw::Step {} => Command::Step,
        Raw::Reset {} => Command::Reset,
        Raw::Speed { value } => Command::Speed(speed(&value)?),
        Raw::Set { variable, value } => {
            if !variable.contains('.') {
                return Err(format!(
                    "\"{variable}\" is not of the form component.variable"
                ));
            }
            Command::Set { variable, value }
        }
        Raw::Watch { variables } => {
            if variables.len() > MAX_WATCHED {
                return Err(format!(
                    "{} variables to watch: at most {MAX_WATCHED}",
                    variables.len()
                ));
            }
            Command::Watch(variables)
        }
    })
}

fn speed(value: &Json) -> Result<Speed, String> {
    match value {
        Json::String(s) if s == "max" => Ok(Speed::AsFastAsPossible),
        Json::Number(n) => match n.as_f64() {
            Some(f) if [1.0, 10.0, 100.0].contains(&f) => Ok(Speed::Times(f)),
            _ => Err(format!("speed {n}: the speeds are 1, 10, 100 and \"max\"")),
        },
        other => Err(format!(
            "speed {other}: the speeds are 1, 10, 100 and \"max\""
        )),
    }
}

/// Checks a `set` value against the variable it is for: its type, finite, within its range
/// and items. Returns the value as the scenario event will carry it.
pub fn check_value(path: &str, variable: &Json, value: &Json) -> Result<Json, String> {
    let kind = variable["type"].as_str().unwrap_or("");
    let causality = variable["causality"].as_str().unwrap_or("");
    let variability = variable["variability"].as_str().unwrap_or("");
    let settable = causality == "input" || (causality == "parameter" && variability == "tunable");
    if !settable {
        return Err(format!(
            "{path} is a {variability} {causality}: only inputs and tunable parameters can change during a run"
        ));
    }
    let range = |number: f64| -> Result<(), String> {
        if let Some(min) = variable["min"].as_f64().filter(|&min| number < min) {
            return Err(format!("{path} = {number} is below its min {min}"));
        }
        if let Some(max) = variable["max"].as_f64().filter(|&max| number > max) {
            return Err(format!("{path} = {number} is above its max {max}"));
        }
        Ok(())
    };
    let wrong = |wanted: &str| format!("{path} is {kind}: its value must be {wanted}, not {value}");
    match kind {
        "Real" => {
            let number = value.as_f64().ok_or_else(|| wrong("a number"))?;
            if !number.is_finite() {
                return Err(format!("{path}: {number} is not a finite number"));
            }
            range(number)?;
            Ok(Json::from(number))
        }
        "Integer" => {
            let number = value
                .as_i64()
                .filter(|n| i32::try_from(*n).is_ok())
                .ok_or_else(|| wrong("a whole number"))?;
            range(number as f64)?;
            Ok(Json::from(number))
        }
        "Boolean" => value
            .as_bool()
            .map(Json::from)
            .ok_or_else(|| wrong("true or false")),
        "Enumeration" => {
            let items = variable["items"].as_array().cloned().unwrap_or_default();
            let names: Vec<&str> = items.iter().filter_map(|i| i["name"].as_str()).collect();
            let known = match value {
                Json::String(name) => names.contains(&name.as_str()),
                Json::Number(n) => items.iter().any(|i| i["value"].as_i64() == n.as_i64()),
                _ => false,
            };
            if known {
                Ok(value.clone())
            } else {
                Err(format!(
                    "{path} is an Enumeration: its value must be one of {}, not {value}",
                    names.join(", ")
                ))
            }
        }
        _ => Err(format!("{path} is {kind}: the studio does not set it")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn messages_parse_and_bad_ones_are_refused_with_a_reason() {
        assert_eq!(parse(r#"{"type":"play"}"#), Ok(Command::Play));
        assert_eq!(
            parse(r#"{"type":"speed","value":"max"}"#),
            Ok(Command::Speed(Speed::AsFastAsPossible))
        );
        assert_eq!(
            parse(r#"{"type":"load","system":"b6-1"}"#),
            Ok(Command::Load {
                system: "b6-1".into(),
                stop: None
            })
        );
        for (bad, why) in [
            ("{", "malformed"),
            (r#"{"type":"load","system":"b6-1","stop":-1}"#, "above 0"),
            (r#"{"type":"fly"}"#, "unknown variant"),
            (r#"{"type":"play","extra":1}"#, "unknown field"),
            (r#"{"type":"speed","value":7}"#, "the speeds are"),
            (
                r#"{"type":"set","variable":"f1","value":1}"#,
                "component.variable",
            ),
            (
                r#"{"type":"set","variable":"gear.f1","value":1e999}"#,
                "malformed",
            ),
            (r#"[1,2]"#, "malformed"),
        ] {
            let error = parse(bad).unwrap_err();
            assert!(error.contains(why), "{bad}: {error}");
        }
        let big = format!(r#"{{"type":"load","system":"{}"}}"#, "x".repeat(20_000));
        assert!(parse(&big).unwrap_err().contains("at most 16384"));
        let many: Vec<String> = (0..17).map(|i| format!("a.v{i}")).collect();
        let watch = json!({"type": "watch", "variables": many}).to_string();
        assert!(parse(&watch).unwrap_err().contains("at most 16"));
    }

    #[test]
    fn values_are_checked_against_type_range_and_variability() {
        let f1 = json!({"type":"Real","causality":"parameter","variability":"tunable","min":0.0});
        assert_eq!(check_value("gear.f1", &f1, &json!(0.3)), Ok(json!(0.3)));
        assert!(
            check_value("gear.f1", &f1, &json!(-0.1))
                .unwrap_err()
                .contains("below its min 0")
        );
        assert!(
            check_value("gear.f1", &f1, &json!("0.3"))
                .unwrap_err()
                .contains("must be a number")
        );
        assert!(
            check_value("gear.f1", &f1, &json!("NaN"))
                .unwrap_err()
                .contains("must be a number")
        );
        let fixed = json!({"type":"Real","causality":"parameter","variability":"fixed"});
        assert!(
            check_value("ship.L", &fixed, &json!(1.0))
                .unwrap_err()
                .contains("fixed parameter")
        );
        let output = json!({"type":"Real","causality":"output","variability":"continuous"});
        assert!(check_value("ship.psi", &output, &json!(1.0)).is_err());
        let selector = json!({"type":"Integer","causality":"parameter","variability":"tunable","min":1,"max":2});
        assert!(
            check_value("rcs.compensator", &selector, &json!(3))
                .unwrap_err()
                .contains("above its max 2")
        );
        assert!(
            check_value("rcs.compensator", &selector, &json!(1.5))
                .unwrap_err()
                .contains("whole number")
        );
        let switch = json!({"type":"Boolean","causality":"parameter","variability":"tunable"});
        assert_eq!(
            check_value("rcs.compensator_on", &switch, &json!(true)),
            Ok(json!(true))
        );
        assert!(check_value("rcs.compensator_on", &switch, &json!(1)).is_err());
        let filter = json!({"type":"Enumeration","causality":"parameter","variability":"tunable",
            "items":[{"name":"off","value":1},{"name":"passive","value":2}]});
        assert_eq!(
            check_value("rcs.wave_filter", &filter, &json!("passive")),
            Ok(json!("passive"))
        );
        assert!(
            check_value("rcs.wave_filter", &filter, &json!("loud"))
                .unwrap_err()
                .contains("one of off, passive")
        );
    }
}
