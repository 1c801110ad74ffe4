//! The lifecycle calls of a sequence: instantiation, freeing, setup, initialisation,
//! termination, reset, and the steps.

use super::oracle::{Expect, Function, LARGEST_STEP, State, TIME_TOLERANCE};
use super::run::{Judged, Learn, Run, fail};
use super::strategy::{Call, Point};
use crate::{OK, fmi2 as c};
use proptest::test_runner::TestCaseError;

impl Run<'_> {
    /// An instance is live: a second, bad instantiation must give NULL and leave this one
    /// alone.
    pub(super) fn bad_instantiation(&mut self, bad: u8) -> Result<(), TestCaseError> {
        let fmu = self.subject.fmu;
        let library = &fmu.library;
        let resources = fmu.resource_uri.as_deref();
        let refused = match bad % 3 {
            0 => library.instantiate(Some("x"), Some("{not-the-guid}"), resources, false),
            1 => library.instantiate(None, Some(fmu.guid()), resources, false),
            _ => library.instantiate_typed(
                Some("x"),
                c::fmi2Type_fmi2ModelExchange,
                Some(fmu.guid()),
                resources,
                false,
            ),
        };
        if refused.is_ok() {
            return Err(fail("a bad fmi2Instantiate returned an instance".into()));
        }
        Ok(())
    }

    pub(super) fn free(&mut self) {
        let instance = self.instance.take().expect("live");
        let component = instance.component;
        // SAFETY: a live component, freed once here; the harness frees it again on drop,
        // which is the repeated free the FMU must survive.
        unsafe { instance.library.binding.fmi2FreeInstance(component) };
        drop(instance);
        self.stale = Some(component);
        self.states.clear();
        self.freed_states.clear();
    }

    /// Back to a running instance from wherever the sequence has got to.
    pub(super) fn ready(&mut self) -> Result<(), TestCaseError> {
        if !matches!(
            self.model.state,
            State::Instantiated | State::Init | State::StepComplete
        ) {
            self.call(&Call::Reset)?;
        }
        for (call, state) in [
            (
                Call::SetupExperiment {
                    start: 0.0,
                    stop: None,
                    tolerance: None,
                },
                State::Instantiated,
            ),
            (Call::EnterInit, State::Instantiated),
            (Call::ExitInit, State::Init),
        ] {
            if self.model.state == state {
                self.call(&call)?;
            }
        }
        Ok(())
    }

    /// `n` good steps of the subject's step size.
    pub(super) fn steps(&mut self, n: u8) -> Result<(), TestCaseError> {
        for _ in 0..n {
            self.call(&Call::DoStep {
                point: Point::Current,
                step: self.subject.step,
            })?;
        }
        Ok(())
    }

    pub(super) fn setup_experiment(
        &mut self,
        start: f64,
        stop: Option<f64>,
        tolerance: Option<f64>,
    ) -> Judged {
        let (b, component) = self.live();
        let valid = start.is_finite()
            && stop.is_none_or(|s| s.is_finite() && s >= start)
            && tolerance.is_none_or(|t| t.is_finite() && t > 0.0);
        // SAFETY: a live component; plain numbers.
        let status = unsafe {
            b.fmi2SetupExperiment(
                component,
                tolerance.is_some() as c::fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as c::fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        let expect = self.expect(Function::SetupExperiment, valid);
        if status == OK && expect == Expect::Ok {
            self.model.time = start;
            self.model.stop = stop;
        }
        Judged::new(status, expect)
    }

    /// fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2Terminate, fmi2Reset.
    pub(super) fn transition(&mut self, call: &Call) -> Judged {
        let (b, component) = self.live();
        // SAFETY: a live component.
        let (status, function) = unsafe {
            match call {
                Call::EnterInit => (
                    b.fmi2EnterInitializationMode(component),
                    Function::EnterInitializationMode,
                ),
                Call::ExitInit => (
                    b.fmi2ExitInitializationMode(component),
                    Function::ExitInitializationMode,
                ),
                Call::Terminate => (b.fmi2Terminate(component), Function::Terminate),
                Call::Reset => (b.fmi2Reset(component), Function::Reset),
                _ => unreachable!("not a transition: {call:?}"),
            }
        };
        let expect = match function {
            // Whether the model can start from the parameters it was given depends on it,
            // unless they are known good.
            Function::ExitInitializationMode if self.allowed(function) => {
                self.model_dependent(Expect::OkOrError)
            }
            _ => self.expect(function, true),
        };
        Judged::new(status, expect)
    }

    pub(super) fn do_step(&mut self, point: &Point, step: f64) -> Judged {
        let (b, component) = self.live();
        let time = self.model.time;
        let point = match point {
            Point::Current => time,
            Point::Off(d) => time + d,
            Point::NotFinite(p) => *p,
        };
        let end = point + step;
        let tolerance = TIME_TOLERANCE * time.abs().max(1.0);
        let valid = point.is_finite()
            && step.is_finite()
            && step > 0.0
            && step <= LARGEST_STEP
            && (point - time).abs() <= tolerance
            && self
                .model
                .stop
                .is_none_or(|stop| end <= stop + TIME_TOLERANCE * stop.abs().max(1.0));
        // SAFETY: a live component; plain numbers.
        let status = unsafe { b.fmi2DoStep(component, point, step, 1) };
        if self.allowed(Function::DoStep) && valid {
            // A step the model cannot take ends the run (fmi2Discard) or fails, unless the
            // instance is known good.
            let expect = self.model_dependent(Expect::Step);
            Judged::new(status, expect).learning(Learn::StepEnds(end))
        } else {
            Judged::new(status, Expect::Error)
        }
    }
}
