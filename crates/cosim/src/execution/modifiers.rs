//! Modifiers: what scenario events do to variables, in one place, as libcosim's manipulators
//! do. An override holds a variable at a value, a bias adds to what it would otherwise be, a
//! reset ends either.
//!
//! A connection target is modified in the transfer itself ([`super::transfer`] asks
//! [`Modifiers`] for the value to write), so it holds whatever the algorithm does. A variable
//! that no connection writes is set once when the event comes: its value before the first event
//! is kept, a bias adds to that (it does not grow step by step), and a reset sets it back.

use super::{Execution, ExecutionError};
use crate::scenario::Action;
use crate::slave::{Value, VariableRef};
use model_description::Causality;

/// What an event puts on a variable until a reset.
#[derive(Debug, Clone, PartialEq)]
pub enum Modifier {
    /// The variable holds this value.
    Override(Value),
    /// This is added to the variable's value.
    Bias(f64),
}

/// A variable that no connection writes, as it was before the first event changed it.
#[derive(Debug, Clone)]
struct UnconnectedBase {
    slave: usize,
    variable: VariableRef,
    value: Value,
}

/// Every modifier of a running system.
#[derive(Debug, Default)]
pub(crate) struct Modifiers {
    /// Per link: the modifier on its target.
    on_links: Vec<Option<Modifier>>,
    unconnected: Vec<UnconnectedBase>,
}

impl Modifiers {
    pub(crate) fn new(links: usize) -> Self {
        Modifiers {
            on_links: vec![None; links],
            unconnected: Vec::new(),
        }
    }

    /// Removes every modifier (for a run from the start).
    pub(crate) fn clear(&mut self) {
        self.on_links.fill(None);
        self.unconnected.clear();
    }

    /// The value to write into the Real target of link `index`, which transferred `value`.
    pub(crate) fn real_value(&self, index: usize, value: f64) -> f64 {
        match &self.on_links[index] {
            None => value,
            Some(Modifier::Override(held)) => held.as_f64(),
            Some(Modifier::Bias(bias)) => value + bias,
        }
    }

    /// The value to write into the target of link `index` of a type other than Real.
    pub(crate) fn other_value(&self, index: usize, value: Value) -> Value {
        match &self.on_links[index] {
            Some(Modifier::Override(held)) => held.clone(),
            // A bias applies to Real variables only (the scenario checks it).
            None | Some(Modifier::Bias(_)) => value,
        }
    }

    /// The value an event's modifier puts on the target of link `index`, which transferred
    /// `value`; `None` if the target is not modified.
    pub(crate) fn link_value(&self, index: usize, value: f64) -> Option<Value> {
        match self.on_links[index].as_ref()? {
            Modifier::Override(held) => Some(held.clone()),
            Modifier::Bias(bias) => Some(Value::Real(value + bias)),
        }
    }
}

impl Execution {
    /// Puts `modifier` on `variable` of `slave` from now on; `None` removes the one it has.
    pub fn modify(
        &mut self,
        slave: usize,
        variable: &VariableRef,
        modifier: Option<Modifier>,
    ) -> Result<(), ExecutionError> {
        match self.connections.link_into(slave, variable) {
            Some(link) => {
                self.modifiers.on_links[link] = modifier;
                // The value holds from the event on. A reset writes nothing now: the
                // connection's value comes with its next transfer.
                Ok(self.connections.apply_modifier(
                    link,
                    &mut self.slaves,
                    &self.modifiers,
                    &mut self.timings,
                )?)
            }
            None => self.modify_unconnected(slave, variable, modifier),
        }
    }

    fn modify_unconnected(
        &mut self,
        slave: usize,
        variable: &VariableRef,
        modifier: Option<Modifier>,
    ) -> Result<(), ExecutionError> {
        let same = |b: &UnconnectedBase| b.slave == slave && b.variable.is(variable);
        let base = match self.modifiers.unconnected.iter().find(|b| same(b)) {
            Some(base) => base.value.clone(),
            None => {
                let value = self.get_variable(slave, variable)?;
                self.modifiers.unconnected.push(UnconnectedBase {
                    slave,
                    variable: variable.clone(),
                    value: value.clone(),
                });
                value
            }
        };
        let value = match modifier {
            Some(Modifier::Override(value)) => value,
            Some(Modifier::Bias(bias)) => Value::Real(base.as_f64() + bias),
            None => {
                self.modifiers.unconnected.retain(|b| !same(b));
                base
            }
        };
        self.set(slave, variable, &value)
    }
}

/// Changes variables over time (a scenario).
pub trait Manipulator {
    /// Called before the step from `time`; may modify any variable of any slave.
    fn manipulate(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError>;
}

/// A scenario event resolved against a loaded system.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedEvent {
    /// Simulation time, s.
    pub time: f64,
    pub slave: usize,
    pub variable: VariableRef,
    pub action: Action,
}

/// A scenario as a manipulator: events fire at the first communication point at or after
/// their time (within 1e-9 s).
#[derive(Debug, Clone)]
pub struct ScenarioEvents {
    events: Vec<TimedEvent>,
    next: usize,
    /// What fired, for the log: (time, description).
    pub fired: Vec<(f64, String)>,
}

impl ScenarioEvents {
    /// Checks the scenario against the loaded system and resolves its variables.
    pub fn new(
        mut scenario: crate::scenario::Scenario,
        execution: &Execution,
    ) -> Result<Self, ExecutionError> {
        let lookup = |model: &str, variable: &str| {
            let slave = execution.slave_index(model)?;
            let v = execution.slaves[slave].variable(variable).ok()?;
            if matches!(v.causality, Causality::Local | Causality::Independent) {
                return None;
            }
            Some(v.variable_type())
        };
        scenario.validate_against(lookup)?;
        let mut events = Vec::new();
        for event in &scenario.events {
            let slave = execution.slave_index(&event.model).expect("validated");
            let variable = execution.slaves[slave]
                .variable(&event.variable)
                .expect("validated")
                .clone();
            events.push(TimedEvent {
                time: event.time,
                slave,
                variable,
                action: event.action.clone(),
            });
        }
        Ok(Self::from_events(events))
    }

    /// Events already resolved against the system, in any order (sorted here by time; equal
    /// times keep their order).
    pub fn from_events(mut events: Vec<TimedEvent>) -> Self {
        events.sort_by(|a, b| a.time.total_cmp(&b.time));
        ScenarioEvents {
            events,
            next: 0,
            fired: Vec::new(),
        }
    }
}

impl ScenarioEvents {
    /// The same events, none fired yet (for another run).
    pub fn restarted(&self) -> Self {
        ScenarioEvents {
            events: self.events.clone(),
            next: 0,
            fired: Vec::new(),
        }
    }

    /// Adds events to those still to fire, none before `now` (a live run's current time):
    /// each after the events of the same time already there, as a file's later line would be.
    pub fn insert(&mut self, added: ScenarioEvents, now: f64) -> Result<(), ExecutionError> {
        if let Some(early) = added.events.iter().find(|e| e.time < now - 1e-9) {
            return Err(ExecutionError::EventInThePast {
                event: early.time,
                now,
            });
        }
        for event in added.events {
            let at = self.next + self.events[self.next..].partition_point(|e| e.time <= event.time);
            self.events.insert(at, event);
        }
        Ok(())
    }

    /// The events, fired or not, in the order they fire.
    pub fn events(&self) -> &[TimedEvent] {
        &self.events
    }
}

impl Manipulator for ScenarioEvents {
    fn manipulate(&mut self, time: f64, execution: &mut Execution) -> Result<(), ExecutionError> {
        while let Some(event) = self.events.get(self.next) {
            if event.time > time + 1e-9 {
                break;
            }
            self.next += 1;
            let description = format!(
                "{}.{} {}",
                execution.names[event.slave],
                event.variable.name,
                event.action.name()
            );
            let modifier = match &event.action {
                Action::Override(value) => Some(Modifier::Override(value.clone())),
                Action::Bias(bias) => Some(Modifier::Bias(*bias)),
                Action::Reset => None,
            };
            let (slave, variable) = (event.slave, event.variable.clone());
            execution.modify(slave, &variable, modifier)?;
            self.fired.push((time, description));
        }
        Ok(())
    }
}
