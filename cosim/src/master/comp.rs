//! One component as the master holds it: its instance, its exchange lanes and
//! its step with early returns and retried discards, apart from the scheduling.

use fmi_import::{StepEnd, Value};

use super::signals::{Lane, Signals, Slot};
use crate::component::{AnyComponent, Component, ComponentError};
use crate::error::{CosimError, Result};

/// Names the component and the time of a failed FMI call.
pub(super) fn step_err(component: &str, time: f64) -> impl Fn(ComponentError) -> CosimError + '_ {
    move |source| CosimError::Step {
        component: component.to_string(),
        time,
        source: Box::new(source),
    }
}

pub(super) struct Comp {
    pub(super) name: String,
    pub(super) inst: AnyComponent,
    /// How many nested halvings a discarded step may be retried with.
    pub(super) retry_depth: u32,
    /// Discarded steps retried so far.
    pub(super) retried: u64,
    pub(super) ratio: u64,
    pub(super) next_tick: u64,
    pub(super) out_real: Lane<f64>,
    pub(super) out_int: Lane<i32>,
    pub(super) out_bool: Lane<bool>,
    /// Outputs read through [`Value`]: (variable, first slot, elements).
    pub(super) out_other: Vec<(fmi_import::Variable, usize, usize)>,
    pub(super) in_real: Lane<f64>,
    pub(super) in_factor: Vec<f64>,
    pub(super) in_offset: Vec<f64>,
    pub(super) in_int: Lane<i32>,
    pub(super) in_bool: Lane<bool>,
    /// Inputs fed through [`Value`]: (variable, first source slot,
    /// elements, factor, offset).
    pub(super) in_other: Vec<(fmi_import::Variable, Slot, usize, f64, f64)>,
    /// Published variables as (variable index, first slot, slots), for diagnostics.
    pub(super) published: Vec<(usize, Slot, usize)>,
}

impl Comp {
    fn fmi_err(&self, time: f64) -> impl Fn(ComponentError) -> CosimError + '_ {
        step_err(&self.name, time)
    }

    pub(super) fn publish(&mut self, sig: &mut Signals, time: f64) -> Result<()> {
        let e = step_err(&self.name, time);
        let inst = &mut self.inst;
        self.out_real
            .publish(&mut sig.real, |vrs, buf| inst.get_real(vrs, buf))
            .map_err(&e)?;
        self.out_int
            .publish(&mut sig.int, |vrs, buf| inst.get_integer(vrs, buf))
            .map_err(&e)?;
        self.out_bool
            .publish(&mut sig.boolean, |vrs, buf| inst.get_boolean(vrs, buf))
            .map_err(&e)?;
        for (var, s, len) in &self.out_other {
            if !var.is_array {
                self.inst
                    .get_value_into(var, &mut sig.other[*s])
                    .map_err(&e)?;
            } else if let Value::Array(items) = self.inst.get_array(var, *len).map_err(&e)? {
                for (slot, v) in sig.other[*s..*s + *len].iter_mut().zip(items) {
                    *slot = v;
                }
            }
        }
        Ok(())
    }

    pub(super) fn apply_inputs(&mut self, sig: &Signals, time: f64) -> Result<()> {
        let e = step_err(&self.name, time);
        let inst = &mut self.inst;
        let (factor, offset) = (&self.in_factor, &self.in_offset);
        self.in_real
            .apply(
                &sig.real,
                |k, x| x * factor[k] + offset[k],
                |vrs, v| inst.set_real(vrs, v),
            )
            .map_err(&e)?;
        self.in_int
            .apply(&sig.int, |_, x| x, |vrs, v| inst.set_integer(vrs, v))
            .map_err(&e)?;
        self.in_bool
            .apply(&sig.boolean, |_, x| x, |vrs, v| inst.set_boolean(vrs, v))
            .map_err(&e)?;
        for (var, slot, len, factor, offset) in &self.in_other {
            let element = |k: usize| {
                let s = Slot {
                    kind: slot.kind,
                    index: slot.index + k,
                };
                match sig.value(s) {
                    Value::Real(x) => Value::Real(x * factor + offset),
                    Value::Float32(x) => Value::Float32((f64::from(x) * factor + offset) as f32),
                    other => other,
                }
            };
            let v = if !var.is_array {
                element(0)
            } else {
                Value::Array((0..*len).map(element).collect())
            };
            self.inst.set_value(var, &v).map_err(&e)?;
        }
        Ok(())
    }

    /// One communication step from `t0` to `t1`, completing early returns and
    /// retrying a discarded step in halves where the component can roll
    /// back. Returns the time at which the FMU asked to terminate, if it did.
    #[inline]
    pub(super) fn step(&mut self, t0: f64, t1: f64) -> Result<Option<f64>> {
        if self.retry_depth > 0 {
            return self.step_retrying(t0, t1, self.retry_depth);
        }
        match self.step_once(t0, t1)? {
            Stepped::Done => Ok(None),
            Stepped::Terminate(at) => Ok(Some(at)),
            Stepped::Discarded(stopped) => Err(self.refused(stopped, t0, t1)),
        }
    }

    fn step_retrying(&mut self, t0: f64, t1: f64, depth: u32) -> Result<Option<f64>> {
        let saved = if depth > 0 {
            self.inst.save_state().map_err(self.fmi_err(t0))?
        } else {
            None
        };
        let outcome = self.step_once(t0, t1);
        match (outcome, saved) {
            (Ok(Stepped::Discarded(_)), Some(state)) => {
                self.inst.restore_state(state).map_err(self.fmi_err(t0))?;
                self.retried += 1;
                let mid = t0 + (t1 - t0) / 2.0;
                if let Some(at) = self.step_retrying(t0, mid, depth - 1)? {
                    return Ok(Some(at));
                }
                self.step_retrying(mid, t1, depth - 1)
            }
            (outcome, saved) => {
                if let Some(state) = saved {
                    self.inst.free_state(state).map_err(self.fmi_err(t0))?;
                }
                match outcome? {
                    Stepped::Done => Ok(None),
                    Stepped::Terminate(at) => Ok(Some(at)),
                    Stepped::Discarded(stopped) => Err(self.refused(stopped, t0, t1)),
                }
            }
        }
    }

    /// The error for a step discarded and not (or no longer) retried.
    #[cold]
    fn refused(&self, stopped: f64, t0: f64, t1: f64) -> CosimError {
        CosimError::StepRefused {
            component: self.name.clone(),
            time: t0,
            message: if self.retry_depth == 0 {
                format!("discarded the step to t = {t1} (stopped at {stopped}); retrying needs --retry-discarded N and an FMU that can get and set its state")
            } else {
                format!("discarded the step to t = {t1} (stopped at {stopped}) after {} halvings of the communication step, or it cannot roll back (canGetAndSetFMUstate)", self.retry_depth)
            },
        }
    }

    /// One attempt at the step from `t0` to `t1`. The completed step is
    /// the path every step takes; the rest is out of line.
    #[inline]
    fn step_once(&mut self, t0: f64, t1: f64) -> Result<Stepped> {
        match self.inst.do_step(t0, t1 - t0) {
            Ok(out) if out.end == StepEnd::Completed => Ok(Stepped::Done),
            Ok(out) => self.step_rest(out, t0, t1),
            Err(e) => Err(self.fmi_err(t0)(e)),
        }
    }

    /// A step that did not simply complete: an early return completed by
    /// further doSteps, a request to terminate, a discard.
    #[cold]
    fn step_rest(
        &mut self,
        mut out: fmi_import::DoStepOutcome,
        t0: f64,
        t1: f64,
    ) -> Result<Stepped> {
        let mut t = t0;
        loop {
            match out.end {
                StepEnd::Completed => return Ok(Stepped::Done),
                StepEnd::Terminate => return Ok(Stepped::Terminate(out.last_successful_time)),
                StepEnd::Discarded => return Ok(Stepped::Discarded(out.last_successful_time)),
                StepEnd::EarlyReturn => {
                    let reached = out.last_successful_time;
                    if reached <= t || reached > t1 || reached.is_nan() {
                        return Err(CosimError::StepRefused {
                            component: self.name.clone(),
                            time: t,
                            message: format!("returned early at t = {reached} which is not inside the step ({t}, {t1}]"),
                        });
                    }
                    if reached >= t1 - 1e-12 * t1.abs().max(1.0) {
                        return Ok(Stepped::Done);
                    }
                    t = reached;
                }
            }
            out = self.inst.do_step(t, t1 - t).map_err(self.fmi_err(t))?;
        }
    }
}

/// How one attempt at a step ended.
pub(super) enum Stepped {
    Done,
    /// The FMU asked to terminate at this time.
    Terminate(f64),
    /// The FMU discarded the step, having reached this time.
    Discarded(f64),
}

/// Applies a component's bound values (SSP parameter bindings, `--set`)
/// to its new instance: FMI 3 structural parameters first, in
/// configuration mode (the only mode in which the standard lets them
/// change), then the rest.
pub(super) fn apply_parameters(c: &crate::system::ComponentSpec, comp: &mut Comp) -> Result<()> {
    let failed =
        |var: &fmi_import::Variable, value: &Value, origin: &str, source: ComponentError| {
            CosimError::Variable {
                component: c.name.clone(),
                variable: var.name.clone(),
                message: format!("setting {value} ({origin}) failed: {source}"),
            }
        };
    let structural =
        |vi: usize| c.variables()[vi].causality == fmi_import::Causality::StructuralParameter;
    let first = c.parameters.iter().find(|(vi, _, _)| structural(*vi));
    if let Some((vi, value, origin)) = first {
        let var = &c.variables()[*vi];
        comp.inst.enter_configuration_mode().map_err(|source| CosimError::Variable {
            component: c.name.clone(),
            variable: var.name.clone(),
            message: format!(
                "is a structural parameter, set ({origin}) to {value} in configuration mode, which the FMU refused: {source}"
            ),
        })?;
        for (vi, value, origin) in c.parameters.iter().filter(|(vi, _, _)| structural(*vi)) {
            let var = &c.variables()[*vi];
            comp.inst
                .set_value(var, value)
                .map_err(|e| failed(var, value, origin, e))?;
        }
        comp.inst.exit_configuration_mode().map_err(|source| CosimError::Variable {
            component: c.name.clone(),
            variable: var.name.clone(),
            message: format!("leaving configuration mode after setting the structural parameters failed: {source}"),
        })?;
    }
    for (vi, value, origin) in c.parameters.iter().filter(|(vi, _, _)| !structural(*vi)) {
        let var = &c.variables()[*vi];
        comp.inst
            .set_value(var, value)
            .map_err(|e| failed(var, value, origin, e))?;
    }
    Ok(())
}

/// "a scalar" or "an array of n elements", for shape mismatches.
pub(super) fn elements_text(is_array: bool, n: usize) -> String {
    if is_array {
        format!("an array of {n} elements")
    } else {
        "a scalar".to_string()
    }
}
