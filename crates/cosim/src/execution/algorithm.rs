//! The co-simulation algorithms: the order of transfers and steps in one communication step.

use super::modifiers::Manipulator;
use super::{Execution, ExecutionError};

/// The co-simulation algorithm.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Algorithm {
    /// All slaves step from the same communication point with the inputs of that point; the
    /// outputs are transferred after all have stepped (libcosim's fixed-step algorithm).
    Jacobi,
    /// Slaves step one after another in this order (indices of slaves); each takes its inputs
    /// from the outputs already computed for the new point where its sources have stepped.
    GaussSeidel(Vec<usize>),
}

impl Execution {
    /// One communication step from the current point.
    pub fn step(
        &mut self,
        manipulator: Option<&mut dyn Manipulator>,
    ) -> Result<(), ExecutionError> {
        let time = self.time();
        if let Some(manipulator) = manipulator {
            manipulator.manipulate(time, self)?;
        }
        // The step handed to the FMUs is the difference of the two points, so that their own
        // `t + h` lands exactly on the next point (libcosim does the same).
        let h = self.time_at(self.steps_done + 1) - time;
        // Taken out for the step so that the order is not copied every step.
        let algorithm = std::mem::replace(&mut self.algorithm, Algorithm::Jacobi);
        let stepped = self.step_with(&algorithm, time, h);
        self.algorithm = algorithm;
        stepped?;
        self.steps_done += 1;
        Ok(())
    }

    fn step_with(
        &mut self,
        algorithm: &Algorithm,
        time: f64,
        h: f64,
    ) -> Result<(), ExecutionError> {
        match algorithm {
            Algorithm::Jacobi => {
                for index in 0..self.slaves.len() {
                    self.do_step(index, time, h)?;
                }
            }
            Algorithm::GaussSeidel(order) => {
                for &index in order {
                    // Inputs of this slave from its sources, already stepped or not.
                    self.connections.transfer_into(
                        index,
                        &mut self.slaves,
                        &self.modifiers,
                        &mut self.timings,
                    )?;
                    self.do_step(index, time, h)?;
                }
            }
        }
        self.transfer_all()?;
        Ok(())
    }

    fn do_step(&mut self, index: usize, time: f64, h: f64) -> Result<(), ExecutionError> {
        let slave = &mut self.slaves[index];
        slave.set_time(time);
        Ok(super::timing::timed(&mut self.timings, index, || {
            slave.do_step(h)
        })?)
    }
}
