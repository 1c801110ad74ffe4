//! A list of errors of one kind, for the checks that report every problem they find (a system
//! structure's validation, a scenario against a system), not just the first.

use std::fmt;

/// Every problem a check found, in the order it found them; displayed one per line.
#[derive(Debug, Clone, PartialEq)]
pub struct Errors<E>(pub Vec<E>);

impl<E> Errors<E> {
    pub fn iter(&self) -> std::slice::Iter<'_, E> {
        self.0.iter()
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl<E: fmt::Display> fmt::Display for Errors<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (index, error) in self.0.iter().enumerate() {
            if index > 0 {
                writeln!(f)?;
            }
            write!(f, "{error}")?;
        }
        Ok(())
    }
}

impl<E: std::error::Error> std::error::Error for Errors<E> {}

impl<'a, E> IntoIterator for &'a Errors<E> {
    type Item = &'a E;
    type IntoIter = std::slice::Iter<'a, E>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("problem {0}")]
    struct Problem(u8);

    #[test]
    fn every_error_is_shown_on_its_own_line() {
        let errors = Errors(vec![Problem(1), Problem(2)]);
        assert_eq!(errors.to_string(), "problem 1\nproblem 2");
        assert_eq!(errors.len(), 2);
    }
}
