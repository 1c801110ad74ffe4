//! The value of a variable, and the one set of rules by which a value written in a file (an
//! SSP parameter value, a scenario event, a sweep level) becomes a value of a variable.
//!
//! [`Value`] has the four kinds of the FMI 2.0 C interface; an Enumeration travels as an
//! Integer (`fmi2SetInteger`, `fmi2GetInteger`). [`coerce`] is the only conversion:
//!
//! | variable | accepted |
//! |---|---|
//! | Real | a Real; an Integer (exactly, as every 32-bit integer is a double) |
//! | Integer | an Integer; a Real that is a whole number within 32 bits (`2.0` is 2; `2.5` is refused) |
//! | Enumeration | as Integer, and it must be the value of one of the type's items; or a String naming an item |
//! | Boolean | a Boolean only (`1` is refused: libcosim refuses it too, and it hides typos) |
//! | String | a String only |
//!
//! Nothing is rounded, truncated or guessed: anything else is a [`CoercionError`] that names
//! the value and the variable's type.

use crate::{BaseType, EnumerationItem, ValueKind};
use std::fmt;

/// A typed value of an FMU variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    /// The kind at the C interface.
    pub fn kind(&self) -> ValueKind {
        match self {
            Value::Real(_) => ValueKind::Real,
            Value::Integer(_) => ValueKind::Integer,
            Value::Boolean(_) => ValueKind::Boolean,
            Value::String(_) => ValueKind::String,
        }
    }

    /// The value as a number (Booleans 0/1; NaN for a String), for results and plots.
    pub fn as_f64(&self) -> f64 {
        match self {
            Value::Real(v) => *v,
            Value::Integer(v) => f64::from(*v),
            Value::Boolean(v) => f64::from(u8::from(*v)),
            Value::String(_) => f64::NAN,
        }
    }

    /// A whole number read from a file: an Integer when it fits 32 bits, else a Real (which a
    /// Real variable takes and an Integer variable refuses as out of range).
    pub fn from_i64(value: i64) -> Value {
        match i32::try_from(value) {
            Ok(integer) => Value::Integer(integer),
            Err(_) => Value::Real(value as f64),
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) => write!(f, "{v}"),
            Value::Integer(v) => write!(f, "{v}"),
            Value::Boolean(v) => write!(f, "{v}"),
            Value::String(v) => write!(f, "{v:?}"),
        }
    }
}

/// Why a value cannot be a value of a variable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CoercionError {
    #[error("the value {value} does not fit the {target} variable")]
    Mismatch { value: Value, target: BaseType },
    #[error("the value {0} is not a whole number within the 32 bits of an Integer variable")]
    OutOfRange(f64),
    #[error("{value} is not an item of the enumeration (its items are {items})")]
    NotAnItem { value: Value, items: String },
}

/// `value` as a value of a variable of type `target`, by the rules of the module's table;
/// `items` are the items of an Enumeration variable's type (ignored for other types).
pub fn coerce(
    value: &Value,
    target: BaseType,
    items: &[EnumerationItem],
) -> Result<Value, CoercionError> {
    let mismatch = || CoercionError::Mismatch {
        value: value.clone(),
        target,
    };
    match (target, value) {
        (BaseType::Real, Value::Real(_))
        | (BaseType::Integer, Value::Integer(_))
        | (BaseType::Boolean, Value::Boolean(_))
        | (BaseType::String, Value::String(_)) => Ok(value.clone()),
        (BaseType::Real, Value::Integer(integer)) => Ok(Value::Real(f64::from(*integer))),
        (BaseType::Integer, Value::Real(real)) => whole(*real).map(Value::Integer),
        (BaseType::Enumeration, Value::String(name)) => items
            .iter()
            .find(|item| item.name == *name)
            .map(|item| Value::Integer(item.value))
            .ok_or_else(|| not_an_item(value, items)),
        (BaseType::Enumeration, Value::Integer(_) | Value::Real(_)) => {
            let number = match value {
                Value::Integer(integer) => *integer,
                _ => whole(value.as_f64())?,
            };
            if items.iter().any(|item| item.value == number) {
                Ok(Value::Integer(number))
            } else {
                Err(not_an_item(value, items))
            }
        }
        _ => Err(mismatch()),
    }
}

/// `real` as a 32-bit integer, if it is one exactly.
fn whole(real: f64) -> Result<i32, CoercionError> {
    if real.fract() == 0.0 && real >= f64::from(i32::MIN) && real <= f64::from(i32::MAX) {
        Ok(real as i32)
    } else {
        Err(CoercionError::OutOfRange(real))
    }
}

fn not_an_item(value: &Value, items: &[EnumerationItem]) -> CoercionError {
    CoercionError::NotAnItem {
        value: value.clone(),
        items: items
            .iter()
            .map(|item| format!("{} = {}", item.name, item.value))
            .collect::<Vec<_>>()
            .join(", "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn items() -> Vec<EnumerationItem> {
        ["pass", "invert", "hold"]
            .iter()
            .zip(1..)
            .map(|(name, value)| EnumerationItem {
                name: name.to_string(),
                value,
                description: None,
            })
            .collect()
    }

    fn ok(value: Value, target: BaseType) -> Value {
        coerce(&value, target, &items()).unwrap()
    }

    fn err(value: Value, target: BaseType) -> CoercionError {
        coerce(&value, target, &items()).unwrap_err()
    }

    #[test]
    fn each_kind_takes_its_own_values() {
        assert_eq!(ok(Value::Real(0.25), BaseType::Real), Value::Real(0.25));
        assert_eq!(
            ok(Value::Integer(-3), BaseType::Integer),
            Value::Integer(-3)
        );
        assert_eq!(
            ok(Value::Boolean(true), BaseType::Boolean),
            Value::Boolean(true)
        );
        let text = Value::String("a & b".into());
        assert_eq!(ok(text.clone(), BaseType::String), text);
    }

    #[test]
    fn numbers_convert_only_exactly() {
        assert_eq!(ok(Value::Integer(7), BaseType::Real), Value::Real(7.0));
        assert_eq!(ok(Value::Real(2.0), BaseType::Integer), Value::Integer(2));
        assert_eq!(
            ok(Value::Real(-2147483648.0), BaseType::Integer),
            Value::Integer(i32::MIN)
        );
        assert_eq!(
            err(Value::Real(2.5), BaseType::Integer),
            CoercionError::OutOfRange(2.5)
        );
        assert_eq!(
            err(Value::Real(3e9), BaseType::Integer),
            CoercionError::OutOfRange(3e9)
        );
        assert!(matches!(
            err(Value::Real(f64::NAN), BaseType::Integer),
            CoercionError::OutOfRange(v) if v.is_nan()
        ));
    }

    #[test]
    fn booleans_and_strings_take_nothing_else() {
        for (value, target) in [
            (Value::Integer(1), BaseType::Boolean),
            (Value::Real(0.0), BaseType::Boolean),
            (Value::Boolean(true), BaseType::Integer),
            (Value::Boolean(false), BaseType::Real),
            (Value::Integer(7), BaseType::String),
            (Value::String("1".into()), BaseType::Real),
            (Value::String("1".into()), BaseType::Integer),
        ] {
            assert_eq!(
                err(value.clone(), target),
                CoercionError::Mismatch { value, target },
                "{target}"
            );
        }
    }

    #[test]
    fn an_enumeration_takes_its_items_by_name_or_value() {
        assert_eq!(
            ok(Value::String("invert".into()), BaseType::Enumeration),
            Value::Integer(2)
        );
        assert_eq!(
            ok(Value::Integer(3), BaseType::Enumeration),
            Value::Integer(3)
        );
        assert_eq!(
            ok(Value::Real(1.0), BaseType::Enumeration),
            Value::Integer(1)
        );
        let error = err(Value::String("reverse".into()), BaseType::Enumeration);
        assert_eq!(
            error.to_string(),
            "\"reverse\" is not an item of the enumeration (its items are pass = 1, invert = 2, hold = 3)"
        );
        assert!(matches!(
            err(Value::Integer(4), BaseType::Enumeration),
            CoercionError::NotAnItem { .. }
        ));
        assert!(matches!(
            err(Value::Boolean(true), BaseType::Enumeration),
            CoercionError::Mismatch { .. }
        ));
    }

    #[test]
    fn whole_numbers_from_files_keep_their_value() {
        assert_eq!(Value::from_i64(-5), Value::Integer(-5));
        assert_eq!(Value::from_i64(3_000_000_000), Value::Real(3e9));
    }
}
