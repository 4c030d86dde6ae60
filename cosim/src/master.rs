//! Master algorithms: fixed-step Jacobi, Gauss-Seidel and multi-rate, with an
//! initialization that iterates the exchange of initial outputs to a fixed point.
//!
//! The master's own cost per step is a few indexed copies: every connection
//! is resolved once into per-component arrays of value references, signal
//! slots, factors and offsets, and values are exchanged with one get and one
//! set call per component and type. Nothing is allocated per step for
//! Float64, Int32 and Boolean signals, scalars or FMI 3 arrays (an array
//! takes one slot per element and one value reference in its lane). Other
//! types go through [`Value`], exactly: Float32 as f32, integers of every
//! width as i64/u64, strings and binaries as such.

use std::time::{Duration, Instant};

use fmi_import::{FmiVersion, InstanceOptions, StepEnd, Value, VarType};

use crate::component::{AnyComponent, Component, ComponentError};

use crate::error::{CosimError, Result};
use crate::graph;
use crate::input::InputTable;
use crate::results::{Cell, Results, RowSink};
use crate::system::SystemSpec;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// All components step from the same inputs (outputs of the previous communication point).
    Jacobi,
    /// Components step one after another in connection order, each using the newest outputs.
    GaussSeidel,
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Algorithm, String> {
        match s {
            "jacobi" => Ok(Algorithm::Jacobi),
            "gauss-seidel" | "gs" => Ok(Algorithm::GaussSeidel),
            _ => Err(format!("unknown algorithm \"{s}\" (jacobi, gauss-seidel)")),
        }
    }
}

#[derive(Clone)]
pub struct RunOptions {
    pub start_time: f64,
    pub stop_time: f64,
    /// The base communication step.
    pub step: f64,
    pub algorithm: Algorithm,
    /// Component steps (integer multiples of `step`); others use `step`.
    pub component_steps: Vec<(usize, f64)>,
    /// Variables to record; `None` records every output.
    pub outputs: Option<Vec<(usize, usize)>>,
    /// Record every n-th communication point (0: only start and end).
    pub record_every: u64,
    pub input: Option<InputTable>,
    pub instance: InstanceOptions,
    pub init_tolerance: f64,
    pub max_init_iterations: usize,
    /// FMI 3: let FMUs return early at events (the master then completes the step).
    pub early_return: bool,
    /// Set from elsewhere (a signal handler) to stop the run at the next
    /// communication point; the run then ends with [`CosimError::Interrupted`].
    pub cancel: Option<&'static std::sync::atomic::AtomicBool>,
    /// A step an FMU discards is retried from the state saved before it, in
    /// two halves, up to this many times nested (0: a discard ends the run).
    /// Only for components that can get and set their state; costs a state
    /// save per step of those components.
    pub retry_discarded: u32,
}

impl RunOptions {
    /// Options from the system's defaults: its experiment, else 0..1 s with 1 ms steps.
    pub fn for_system(sys: &SystemSpec) -> RunOptions {
        let start = sys.start_time.unwrap_or(0.0);
        let stop = sys.stop_time.unwrap_or(start + 1.0);
        let step = sys.step_size.unwrap_or(((stop - start) / 500.0).min(1e-3));
        RunOptions {
            start_time: start,
            stop_time: stop,
            step,
            algorithm: Algorithm::Jacobi,
            component_steps: sys.component_steps.clone(),
            outputs: None,
            record_every: 1,
            input: None,
            instance: InstanceOptions::default(),
            init_tolerance: 1e-10,
            max_init_iterations: 1000,
            early_return: false,
            cancel: None,
            retry_discarded: 0,
        }
    }
}

/// What a finished run reports when its rows went to a [`RowSink`].
#[derive(Debug, Clone)]
pub struct RunStats {
    /// Base communication steps taken.
    pub steps: u64,
    pub wall: Duration,
    pub init_iterations: usize,
    /// Simulated time reached.
    pub end_time: f64,
    /// A component that asked to end the simulation, and when.
    pub terminated_by: Option<(String, f64)>,
    /// Components whose discarded steps were retried, and how many times.
    pub retried: Vec<(String, u64)>,
}

impl RunStats {
    pub fn real_time_factor(&self, start: f64) -> f64 {
        (self.end_time - start) / self.wall.as_secs_f64().max(1e-12)
    }
}

/// What a finished run reports.
#[derive(Debug)]
pub struct RunSummary {
    pub results: Results,
    /// Base communication steps taken.
    pub steps: u64,
    pub wall: Duration,
    pub init_iterations: usize,
    /// Simulated time reached.
    pub end_time: f64,
    /// A component that asked to end the simulation, and when.
    pub terminated_by: Option<(String, f64)>,
}

impl RunSummary {
    pub fn real_time_factor(&self, start: f64) -> f64 {
        (self.end_time - start) / self.wall.as_secs_f64().max(1e-12)
    }
}

/// A run that failed, with the rows it computed before the failure.
#[derive(Debug)]
pub struct RunFailure {
    pub error: CosimError,
    pub results: Results,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Real,
    Int,
    Bool,
    Other,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Slot {
    kind: Kind,
    index: usize,
}

fn kind_of(t: VarType, version: FmiVersion) -> Kind {
    match t {
        VarType::Float64 => Kind::Real,
        VarType::Int32 => Kind::Int,
        VarType::Enumeration if version == FmiVersion::V2 => Kind::Int,
        VarType::Boolean => Kind::Bool,
        _ => Kind::Other,
    }
}

#[derive(Default)]
struct Signals {
    real: Vec<f64>,
    int: Vec<i32>,
    boolean: Vec<bool>,
    other: Vec<Value>,
}

impl Signals {
    /// `len` consecutive slots (an array's elements); the first is returned.
    fn alloc_n(&mut self, kind: Kind, len: usize) -> Slot {
        let first = self.alloc(kind);
        for _ in 1..len {
            self.alloc(kind);
        }
        first
    }

    fn alloc(&mut self, kind: Kind) -> Slot {
        let index = match kind {
            Kind::Real => {
                self.real.push(0.0);
                self.real.len() - 1
            }
            Kind::Int => {
                self.int.push(0);
                self.int.len() - 1
            }
            Kind::Bool => {
                self.boolean.push(false);
                self.boolean.len() - 1
            }
            Kind::Other => {
                self.other.push(Value::Real(0.0));
                self.other.len() - 1
            }
        };
        Slot { kind, index }
    }

    #[inline]
    fn cell(&self, s: Slot) -> Cell {
        match s.kind {
            Kind::Real => Cell::Real(self.real[s.index]),
            Kind::Int => Cell::Int(self.int[s.index].into()),
            Kind::Bool => Cell::Bool(self.boolean[s.index]),
            Kind::Other => match &self.other[s.index] {
                Value::Real(x) => Cell::Real(*x),
                Value::Float32(x) => Cell::Float32(*x),
                Value::Integer(i) => Cell::Int(*i),
                Value::UInt(u) => Cell::UInt(*u),
                Value::Boolean(b) => Cell::Bool(*b),
                Value::String(t) => Cell::String(t.clone()),
                Value::Binary(b) => Cell::Binary(b.clone()),
                // Slots hold elements: an array is spread over its slots.
                Value::Array(_) => Cell::Real(f64::NAN),
            },
        }
    }

    /// Slot `s` into `cell`, reusing a string's or binary's buffer the
    /// cell already has (recording allocates nothing per row).
    #[inline]
    fn cell_into(&self, s: Slot, cell: &mut Cell) {
        if s.kind == Kind::Other {
            match (&self.other[s.index], &mut *cell) {
                (Value::String(t), Cell::String(c)) => return c.clone_from(t),
                (Value::Binary(b), Cell::Binary(c)) => return c.clone_from(b),
                _ => {}
            }
        }
        *cell = self.cell(s);
    }

    fn value(&self, s: Slot) -> Value {
        match s.kind {
            Kind::Real => Value::Real(self.real[s.index]),
            Kind::Int => Value::Integer(self.int[s.index].into()),
            Kind::Bool => Value::Boolean(self.boolean[s.index]),
            Kind::Other => self.other[s.index].clone(),
        }
    }
}

/// Value references and slots for one direction and type of exchange.
#[derive(Default)]
struct Lane<T> {
    vrs: Vec<u32>,
    slots: Vec<usize>,
    buf: Vec<T>,
}

impl<T: Copy> Lane<T> {
    /// Reads the lane's outputs with `get` into their slots of `signals`.
    fn publish(
        &mut self,
        signals: &mut [T],
        get: impl FnOnce(&[u32], &mut [T]) -> std::result::Result<(), ComponentError>,
    ) -> std::result::Result<(), ComponentError> {
        if self.vrs.is_empty() {
            return Ok(());
        }
        get(&self.vrs, &mut self.buf)?;
        for (v, &s) in self.buf.iter().zip(&self.slots) {
            signals[s] = *v;
        }
        Ok(())
    }

    /// Sets the lane's inputs with `set` from their slots of `signals`, each
    /// value passed through `convert(k, value)` for the lane's k-th input.
    fn apply(
        &mut self,
        signals: &[T],
        convert: impl Fn(usize, T) -> T,
        set: impl FnOnce(&[u32], &[T]) -> std::result::Result<(), ComponentError>,
    ) -> std::result::Result<(), ComponentError> {
        if self.vrs.is_empty() {
            return Ok(());
        }
        for (k, (b, &s)) in self.buf.iter_mut().zip(&self.slots).enumerate() {
            *b = convert(k, signals[s]);
        }
        set(&self.vrs, &self.buf)
    }
}

/// Names the component and the time of a failed FMI call.
fn step_err(component: &str, time: f64) -> impl Fn(ComponentError) -> CosimError + '_ {
    move |source| CosimError::Step {
        component: component.to_string(),
        time,
        source: Box::new(source),
    }
}

struct Comp {
    name: String,
    inst: AnyComponent,
    /// How many nested halvings a discarded step may be retried with.
    retry_depth: u32,
    /// Discarded steps retried so far.
    retried: u64,
    ratio: u64,
    next_tick: u64,
    out_real: Lane<f64>,
    out_int: Lane<i32>,
    out_bool: Lane<bool>,
    /// Outputs read through [`Value`]: (variable, first slot, elements).
    out_other: Vec<(fmi_import::Variable, usize, usize)>,
    in_real: Lane<f64>,
    in_factor: Vec<f64>,
    in_offset: Vec<f64>,
    in_int: Lane<i32>,
    in_bool: Lane<bool>,
    /// Inputs fed through [`Value`]: (variable, first source slot,
    /// elements, factor, offset).
    in_other: Vec<(fmi_import::Variable, Slot, usize, f64, f64)>,
    /// Published variables as (variable index, first slot, slots), for diagnostics.
    published: Vec<(usize, Slot, usize)>,
}

impl Comp {
    fn fmi_err(&self, time: f64) -> impl Fn(ComponentError) -> CosimError + '_ {
        step_err(&self.name, time)
    }

    fn publish(&mut self, sig: &mut Signals, time: f64) -> Result<()> {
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

    fn apply_inputs(&mut self, sig: &Signals, time: f64) -> Result<()> {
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
    fn step(&mut self, t0: f64, t1: f64) -> Result<Option<f64>> {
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
enum Stepped {
    Done,
    /// The FMU asked to terminate at this time.
    Terminate(f64),
    /// The FMU discarded the step, having reached this time.
    Discarded(f64),
}

/// How a stepping loop ended: steps taken, time reached, who asked to terminate.
type RunEnd = (u64, f64, Option<(String, f64)>);

/// The most base steps a run may take: 2^53, the last count at which every
/// communication point `start + k * step` is computed from an exact `k`.
pub const MAX_STEPS: u64 = 1 << 53;

/// A system instantiated and wired, ready to initialize and run.
pub struct Master {
    comps: Vec<Comp>,
    sig: Signals,
    order: Vec<usize>,
    /// Connection order (sources first), used for the initialization exchange.
    init_order: Vec<usize>,
    record: Vec<Slot>,
    /// The row being recorded, reused.
    row: Vec<Cell>,
    columns: Vec<String>,
    opts: RunOptions,
    /// (input of the table, component, variable)
    csv_inputs: Vec<(usize, usize, fmi_import::Variable)>,
    base_ticks: u64,
    names: Vec<Vec<String>>,
    /// Outputs left out of the default recording (arrays, strings, ...).
    unrecorded: Vec<String>,
    /// The first signal slot and the element count of each published
    /// variable, by (component, variable).
    slot_of: Vec<Vec<Option<(Slot, usize)>>>,
    /// Base ticks taken.
    tick: u64,
    /// The current communication point.
    now: f64,
    /// Initialization mode entered (from then on the components are terminated at the end).
    entered: bool,
    /// Initialization done: the master may step.
    initialized: bool,
    /// The components were terminated.
    terminated: bool,
    terminated_by: Option<(String, f64)>,
}

impl Master {
    /// Instantiates every component, applies parameters and wires connections.
    pub fn new(sys: &SystemSpec, opts: RunOptions) -> Result<Master> {
        for (what, v) in [
            ("start time", opts.start_time),
            ("stop time", opts.stop_time),
            ("step", opts.step),
        ] {
            if !v.is_finite() {
                return Err(CosimError::Usage(format!(
                    "the {what} {v} s (from the command line or the default experiment) is not a finite number"
                )));
            }
        }
        if opts.step <= 0.0 || opts.stop_time <= opts.start_time {
            return Err(CosimError::Usage(format!(
                "need a positive step and stop time after start time (step {}, start {}, stop {})",
                opts.step, opts.start_time, opts.stop_time
            )));
        }
        let span = opts.stop_time - opts.start_time;
        if span / opts.step > MAX_STEPS as f64 {
            return Err(CosimError::Usage(format!(
                "from {:e} s to {:e} s in steps of {:e} s: more than 2^53 = {MAX_STEPS} steps, \
                 beyond which the time grid is no longer exact; choose a nearer stop time or a longer step",
                opts.start_time, opts.stop_time, opts.step
            )));
        }
        let base_ticks = (span / opts.step - 1e-9).ceil().max(1.0) as u64;

        let mut ratios = vec![1u64; sys.components.len()];
        for &(ci, h) in &opts.component_steps {
            let r = h / opts.step;
            if (r - r.round()).abs() > 1e-9 * r.max(1.0) || r.round() < 1.0 {
                return Err(CosimError::Component {
                    component: sys.components[ci].name.clone(),
                    message: format!(
                        "step {h} s is not an integer multiple of the base step {} s",
                        opts.step
                    ),
                });
            }
            ratios[ci] = r.round() as u64;
        }
        // A stop time off the step grid shortens every component's last step.
        let ragged_end = (span / opts.step - (base_ticks as f64)).abs() > 1e-9;
        for (ci, c) in sys.components.iter().enumerate() {
            let cs = c.model.model_description().co_simulation.as_ref();
            let variable_ok = cs.is_some_and(|cs| cs.can_handle_variable_communication_step_size);
            let ragged = ragged_end || base_ticks % ratios[ci] != 0;
            if ragged && !variable_ok {
                return Err(CosimError::Component {
                    component: c.name.clone(),
                    message: format!(
                        "its last step would be shortened to end at the stop time {} s, but the FMU cannot \
                         handle variable communication step sizes; choose a stop time on its step grid",
                        opts.stop_time
                    ),
                });
            }
        }
        if opts.algorithm == Algorithm::GaussSeidel {
            if let Some(cycle) = graph::algebraic_loop(sys) {
                return Err(CosimError::AlgebraicLoop(cycle.join(" -> ")));
            }
        }

        // Array extents, from the structural parameters' values as bound
        // (or their start values); sizes are fixed for the run.
        let mut shapes: Vec<Vec<Option<Vec<usize>>>> = sys
            .components
            .iter()
            .map(|c| vec![None; c.variables().len()])
            .collect();
        let mut shape_of = |ci: usize, vi: usize| -> Result<Vec<usize>> {
            if let Some(s) = &shapes[ci][vi] {
                return Ok(s.clone());
            }
            let s = sys.shape(ci, vi)?;
            shapes[ci][vi] = Some(s.clone());
            Ok(s)
        };
        for (ci, c) in sys.components.iter().enumerate() {
            for (vi, value, origin) in &c.parameters {
                let var = &c.variables()[*vi];
                if var.is_array {
                    let shape = shape_of(ci, *vi)?;
                    let count: usize = shape.iter().product();
                    if value.len() != count {
                        return Err(CosimError::Variable {
                            component: c.name.clone(),
                            variable: var.name.clone(),
                            message: format!(
                                "has shape {} ({count} elements), the value ({origin}) has {}",
                                fmi_import::value::shape_text(&shape),
                                value.len()
                            ),
                        });
                    }
                }
            }
        }

        let mut sig = Signals::default();
        let mut comps = Vec::with_capacity(sys.components.len());
        let mut names = Vec::new();
        for (ci, c) in sys.components.iter().enumerate() {
            let mut iopts = opts.instance.clone();
            iopts.early_return_allowed = opts.early_return;
            let inst = c
                .model
                .instantiate(&c.name, &iopts)
                .map_err(|source| CosimError::Fmu {
                    component: c.name.clone(),
                    file: c.model.location().to_path_buf(),
                    source: Box::new(source),
                })?;
            let mut comp = Comp {
                name: c.name.clone(),
                inst,
                retry_depth: opts.retry_discarded,
                retried: 0,
                ratio: ratios[ci],
                next_tick: 0,
                out_real: Lane::default(),
                out_int: Lane::default(),
                out_bool: Lane::default(),
                out_other: Vec::new(),
                in_real: Lane::default(),
                in_factor: Vec::new(),
                in_offset: Vec::new(),
                in_int: Lane::default(),
                in_bool: Lane::default(),
                in_other: Vec::new(),
                published: Vec::new(),
            };
            apply_parameters(c, &mut comp)?;
            names.push(c.variables().iter().map(|v| v.name.clone()).collect());
            comps.push(comp);
        }

        // Published variables: every connected output and every recorded
        // variable, each with its first slot and element count.
        let mut slot_of: Vec<Vec<Option<(Slot, usize)>>> = sys
            .components
            .iter()
            .map(|c| vec![None; c.variables().len()])
            .collect();
        let mut publish = |ci: usize,
                           vi: usize,
                           comps: &mut Vec<Comp>,
                           sig: &mut Signals,
                           shape_of: &mut dyn FnMut(usize, usize) -> Result<Vec<usize>>|
         -> Result<(Slot, usize)> {
            if let Some(s) = slot_of[ci][vi] {
                return Ok(s);
            }
            let var = &sys.components[ci].variables()[vi];
            let n: usize = shape_of(ci, vi)?.iter().product();
            let kind = kind_of(var.var_type, sys.components[ci].model.version());
            let s = sig.alloc_n(kind, n);
            let comp = &mut comps[ci];
            let slots = s.index..s.index + n;
            match kind {
                _ if n == 0 => {}
                Kind::Real => {
                    comp.out_real.vrs.push(var.value_reference);
                    comp.out_real.slots.extend(slots);
                    comp.out_real.buf.resize(comp.out_real.slots.len(), 0.0);
                }
                Kind::Int => {
                    comp.out_int.vrs.push(var.value_reference);
                    comp.out_int.slots.extend(slots);
                    comp.out_int.buf.resize(comp.out_int.slots.len(), 0);
                }
                Kind::Bool => {
                    comp.out_bool.vrs.push(var.value_reference);
                    comp.out_bool.slots.extend(slots);
                    comp.out_bool.buf.resize(comp.out_bool.slots.len(), false);
                }
                Kind::Other => comp.out_other.push((var.clone(), s.index, n)),
            }
            comp.published.push((vi, s, n));
            slot_of[ci][vi] = Some((s, n));
            Ok((s, n))
        };
        for c in &sys.connections {
            let (src, n) = publish(c.from.0, c.from.1, &mut comps, &mut sig, &mut shape_of)?;
            let dvar = &sys.components[c.to.0].variables()[c.to.1];
            let dn: usize = shape_of(c.to.0, c.to.1)?.iter().product();
            let svar = &sys.components[c.from.0].variables()[c.from.1];
            if dn != n || dvar.is_array != svar.is_array {
                return Err(CosimError::Variable {
                    component: sys.components[c.to.0].name.clone(),
                    variable: dvar.name.clone(),
                    message: format!(
                        "has {} but its source {} has {}",
                        elements_text(dvar.is_array, dn),
                        sys.column_name(c.from.0, c.from.1),
                        elements_text(svar.is_array, n)
                    ),
                });
            }
            let dkind = kind_of(dvar.var_type, sys.components[c.to.0].model.version());
            let comp = &mut comps[c.to.0];
            let slots = src.index..src.index + n;
            match (src.kind, dkind) {
                _ if n == 0 => {}
                (Kind::Real, Kind::Real) => {
                    comp.in_real.vrs.push(dvar.value_reference);
                    comp.in_real.slots.extend(slots);
                    comp.in_real.buf.resize(comp.in_real.slots.len(), 0.0);
                    comp.in_factor.resize(comp.in_real.slots.len(), c.factor);
                    comp.in_offset.resize(comp.in_real.slots.len(), c.offset);
                }
                (Kind::Int, Kind::Int) => {
                    comp.in_int.vrs.push(dvar.value_reference);
                    comp.in_int.slots.extend(slots);
                    comp.in_int.buf.resize(comp.in_int.slots.len(), 0);
                }
                (Kind::Bool, Kind::Bool) => {
                    comp.in_bool.vrs.push(dvar.value_reference);
                    comp.in_bool.slots.extend(slots);
                    comp.in_bool.buf.resize(comp.in_bool.slots.len(), false);
                }
                _ => comp
                    .in_other
                    .push((dvar.clone(), src, n, c.factor, c.offset)),
            }
        }
        // Every type is recorded but Clocks.
        let recordable = |v: &fmi_import::Variable| v.var_type != VarType::Clock;
        let mut unrecorded = Vec::new();
        let recorded: Vec<(usize, usize)> = match &opts.outputs {
            Some(list) => list.clone(),
            None => {
                let mut all = Vec::new();
                for (ci, c) in sys.components.iter().enumerate() {
                    for (vi, v) in c.variables().iter().enumerate() {
                        if v.causality != fmi_import::Causality::Output {
                            continue;
                        }
                        if recordable(v) {
                            all.push((ci, vi));
                        } else {
                            unrecorded.push(format!(
                                "{} ({})",
                                sys.column_name(ci, vi),
                                crate::system::shape_text(v)
                            ));
                        }
                    }
                }
                all
            }
        };
        let mut record = Vec::new();
        let mut columns = Vec::new();
        for &(ci, vi) in &recorded {
            let var = &sys.components[ci].variables()[vi];
            if var.var_type == VarType::Clock {
                return Err(CosimError::Variable {
                    component: sys.components[ci].name.clone(),
                    variable: var.name.clone(),
                    message: "is a Clock; clocked (FMI 3 scheduled and event) co-simulation is not supported"
                        .to_string(),
                });
            }
            let shape = shape_of(ci, vi)?;
            let (first, n) = publish(ci, vi, &mut comps, &mut sig, &mut shape_of)?;
            for k in 0..n {
                record.push(Slot {
                    kind: first.kind,
                    index: first.index + k,
                });
            }
            columns.extend(sys.element_names(ci, vi, &shape));
        }
        let mut csv_inputs = Vec::new();
        if let Some(table) = &opts.input {
            for (k, input) in table.inputs.iter().enumerate() {
                let var = &sys.components[input.component].variables()[input.variable];
                csv_inputs.push((k, input.component, var.clone()));
            }
        }
        let order = match opts.algorithm {
            Algorithm::GaussSeidel => graph::component_order(sys),
            Algorithm::Jacobi => (0..sys.components.len()).collect(),
        };
        let init_order = graph::component_order(sys);
        let opts_start = opts.start_time;
        Ok(Master {
            comps,
            sig,
            order,
            init_order,
            row: vec![Cell::Real(0.0); record.len()],
            record,
            columns,
            opts,
            csv_inputs,
            base_ticks,
            names,
            unrecorded,
            slot_of,
            tick: 0,
            now: opts_start,
            entered: false,
            initialized: false,
            terminated: false,
            terminated_by: None,
        })
    }

    /// The time of base tick `k`: exact multiples of the step, the last
    /// one the stop time.
    fn point(&self, k: u64) -> f64 {
        if k >= self.base_ticks {
            self.opts.stop_time
        } else {
            self.opts.start_time + k as f64 * self.opts.step
        }
    }

    #[inline]
    fn record_row<S: RowSink + ?Sized>(&mut self, sink: &mut S, t: f64) -> Result<()> {
        for (cell, s) in self.row.iter_mut().zip(&self.record) {
            self.sig.cell_into(*s, cell);
        }
        sink.write_row(t, &self.row)
            .map_err(|source| CosimError::Write { time: t, source })
    }

    /// Stops the run at `t` if the cancel flag is set.
    fn check_cancel(&self, t: f64) -> Result<()> {
        match self.opts.cancel {
            Some(flag) if flag.load(std::sync::atomic::Ordering::Relaxed) => {
                Err(CosimError::Interrupted { time: t })
            }
            _ => Ok(()),
        }
    }

    fn apply_csv(&mut self, t: f64, only_due: Option<u64>) -> Result<()> {
        let Some(table) = &self.opts.input else {
            return Ok(());
        };
        for (j, ci, var) in &self.csv_inputs {
            let comp = &mut self.comps[*ci];
            if let Some(k) = only_due {
                if comp.next_tick != k {
                    continue;
                }
            }
            let v = table.input_value_at(*j, t, var.is_array);
            comp.inst
                .set_value(var, &v)
                .map_err(|source| CosimError::Step {
                    component: comp.name.clone(),
                    time: t,
                    source: Box::new(source),
                })?;
        }
        Ok(())
    }

    /// Initialization mode for all components: inputs and outputs exchanged
    /// in connection order until no published value changes by more than
    /// the tolerance (relative), then initialization mode is left.
    /// Returns the number of exchange passes.
    pub fn initialize(&mut self) -> Result<usize> {
        if self.entered {
            return Err(CosimError::Usage("the master is initialized once".into()));
        }
        self.entered = true;
        let t0 = self.opts.start_time;
        let stop = Some(self.opts.stop_time);
        for c in &mut self.comps {
            c.inst
                .enter_initialization_mode(None, t0, stop)
                .map_err(|source| CosimError::Step {
                    component: c.name.clone(),
                    time: t0,
                    source: Box::new(source),
                })?;
        }
        self.apply_csv(t0, None)?;
        let order = self.init_order.clone();
        let mut passes = 0;
        loop {
            let before_real = self.sig.real.clone();
            let before_int = self.sig.int.clone();
            let before_bool = self.sig.boolean.clone();
            let before_other = self.sig.other.clone();
            for &ci in &order {
                let c = &mut self.comps[ci];
                c.apply_inputs(&self.sig, t0)?;
                c.publish(&mut self.sig, t0)?;
            }
            passes += 1;
            let tol = self.opts.init_tolerance;
            let mut worst = (0.0f64, None);
            for (i, (a, b)) in before_real.iter().zip(&self.sig.real).enumerate() {
                let d = (a - b).abs() / (1.0 + b.abs());
                if d > worst.0 || (d.is_nan() && worst.0.is_finite()) {
                    worst = (
                        d,
                        Some(Slot {
                            kind: Kind::Real,
                            index: i,
                        }),
                    );
                }
            }
            let discrete_changed = before_int != self.sig.int
                || before_bool != self.sig.boolean
                || before_other != self.sig.other;
            if passes > 1 && worst.0 <= tol && !discrete_changed {
                break;
            }
            if passes >= self.opts.max_init_iterations {
                let variable = worst
                    .1
                    .map(|s| self.slot_name(s))
                    .unwrap_or_else(|| "a discrete variable".into());
                return Err(CosimError::InitializationDiverged {
                    iterations: passes,
                    change: worst.0,
                    variable,
                });
            }
        }
        for c in &mut self.comps {
            c.inst
                .exit_initialization_mode()
                .map_err(|source| CosimError::Step {
                    component: c.name.clone(),
                    time: t0,
                    source: Box::new(source),
                })?;
        }
        for c in &mut self.comps {
            c.publish(&mut self.sig, t0)?;
        }
        self.initialized = true;
        self.now = t0;
        Ok(passes)
    }

    fn slot_name(&self, s: Slot) -> String {
        for c in &self.comps {
            for (vi, slot, n) in &c.published {
                if slot.kind == s.kind && (slot.index..slot.index + n).contains(&s.index) {
                    return format!("{}.{}", c.name, self.names_of(c)[*vi]);
                }
            }
        }
        "?".into()
    }

    fn names_of(&self, c: &Comp) -> &[String] {
        let ci = self
            .comps
            .iter()
            .position(|x| std::ptr::eq(x, c))
            .unwrap_or(0);
        &self.names[ci]
    }

    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The outputs the default recording leaves out, each with its type.
    pub fn unrecorded(&self) -> &[String] {
        &self.unrecorded
    }

    /// Initializes and runs to the stop time, keeping every row in memory.
    /// `progress` gets the fraction done.
    pub fn run(
        self,
        progress: &mut dyn FnMut(f64),
    ) -> std::result::Result<RunSummary, Box<RunFailure>> {
        let mut results = Results::new(self.columns.clone());
        let every = self.opts.record_every;
        let rows = self.base_ticks.checked_div(every).unwrap_or(0) + 2;
        results.reserve(usize::try_from(rows).unwrap_or(usize::MAX));
        match self.run_into(&mut results, progress) {
            Ok(stats) => Ok(RunSummary {
                results,
                steps: stats.steps,
                wall: stats.wall,
                init_iterations: stats.init_iterations,
                end_time: stats.end_time,
                terminated_by: stats.terminated_by,
            }),
            Err(error) => Err(Box::new(RunFailure { error, results })),
        }
    }

    /// Initializes and runs to the stop time, handing each recorded row to
    /// `sink` as it is computed (memory does not grow with the run). On an
    /// error the rows before it are in the sink, and `finish` was called.
    /// The sink is a type parameter, so a concrete sink's row is written
    /// without a virtual call (`&mut dyn RowSink` works too).
    pub fn run_into<S: RowSink + ?Sized>(
        mut self,
        sink: &mut S,
        progress: &mut dyn FnMut(f64),
    ) -> Result<RunStats> {
        let started = Instant::now();
        let outcome = self.run_steps(sink, progress);
        self.terminate();
        let finished = sink.finish().map_err(|source| CosimError::Write {
            time: outcome.as_ref().map_or(f64::NAN, |o| o.1 .1),
            source,
        });
        let (init_iterations, (steps, end_time, terminated_by)) = outcome?;
        finished?;
        Ok(RunStats {
            steps,
            wall: started.elapsed(),
            init_iterations,
            end_time,
            terminated_by,
            retried: self.retried(),
        })
    }

    /// Components whose discarded steps were retried, and how many times.
    pub fn retried(&self) -> Vec<(String, u64)> {
        self.comps
            .iter()
            .filter(|c| c.retried > 0)
            .map(|c| (c.name.clone(), c.retried))
            .collect()
    }

    /// The run loop over [`Master::step`]: a row at the start and at every
    /// recorded communication point.
    fn run_steps<S: RowSink + ?Sized>(
        &mut self,
        sink: &mut S,
        progress: &mut dyn FnMut(f64),
    ) -> Result<(usize, RunEnd)> {
        sink.begin(&self.columns)
            .map_err(|source| CosimError::Write {
                time: self.opts.start_time,
                source,
            })?;
        let init_iterations = self.initialize()?;
        self.record_row(sink, self.opts.start_time)?;
        let n = self.base_ticks;
        while self.tick < n {
            let k = self.tick;
            let t1 = self.step()?;
            if self.terminated_by.is_some() {
                self.record_row(sink, t1)?;
                let by = self.terminated_by.clone();
                return Ok((init_iterations, (self.tick, t1, by)));
            }
            if self.should_record(self.tick) {
                self.record_row(sink, t1)?;
            }
            if k % 256 == 0 {
                progress(k as f64 / n as f64);
                self.check_cancel(t1)?;
            }
        }
        progress(1.0);
        Ok((init_iterations, (n, self.opts.stop_time, None)))
    }

    // `is_multiple_of` needs Rust 1.87; the workspace's MSRV is 1.80.
    #[allow(clippy::manual_is_multiple_of)]
    fn should_record(&self, k: u64) -> bool {
        k == self.base_ticks || (self.opts.record_every > 0 && k % self.opts.record_every == 0)
    }

    /// The current communication point: the start time after
    /// [`Master::initialize`], then the time each [`Master::step`] reached.
    pub fn time(&self) -> f64 {
        self.now
    }

    /// Base communication steps taken so far.
    pub fn steps_taken(&self) -> u64 {
        self.tick
    }

    /// The base communication step.
    pub fn step_size(&self) -> f64 {
        self.opts.step
    }

    /// Whether the run is over: the stop time reached, or a component
    /// asked to terminate ([`Master::terminated_by`]).
    pub fn finished(&self) -> bool {
        self.tick >= self.base_ticks || self.terminated_by.is_some()
    }

    /// The component that asked to end the simulation, and when.
    pub fn terminated_by(&self) -> Option<(&str, f64)> {
        self.terminated_by.as_ref().map(|(c, t)| (c.as_str(), *t))
    }

    /// One base communication step, from the current point to the next:
    /// every component whose own step starts here steps (Jacobi: all from
    /// the outputs of this point; Gauss-Seidel: in connection order, each
    /// from the newest outputs), and the outputs due at the next point are
    /// published, so [`Master::value`] and the components' getters read
    /// them. Returns the time reached. Inputs a connection does not feed
    /// may be set through [`Master::component_mut`] before the call.
    pub fn step(&mut self) -> Result<f64> {
        if !self.initialized {
            return Err(CosimError::Usage(
                "the master steps only after initialize()".into(),
            ));
        }
        if self.finished() {
            return Err(CosimError::Usage(format!(
                "the run has ended at t = {} s; no further step",
                self.now
            )));
        }
        let k = self.tick;
        let t = self.point(k);
        if self.opts.input.is_some() {
            self.apply_csv(t, Some(k))?;
        }
        let mut terminated = None;
        let t1 = self.point(k + 1);
        match self.opts.algorithm {
            Algorithm::Jacobi => {
                for ci in 0..self.comps.len() {
                    self.step_if_due(ci, k, &mut terminated)?;
                }
                for c in &mut self.comps {
                    // After a request to terminate, every output is read at the end.
                    if c.next_tick == k + 1 || terminated.is_some() {
                        c.publish(&mut self.sig, t1)?;
                    }
                }
            }
            Algorithm::GaussSeidel => {
                for oi in 0..self.order.len() {
                    let ci = self.order[oi];
                    if let Some(t1) = self.step_if_due(ci, k, &mut terminated)? {
                        self.comps[ci].publish(&mut self.sig, t1)?;
                    }
                }
            }
        }
        self.tick = k + 1;
        self.now = match &terminated {
            Some((_, at)) => at.min(t1),
            None => t1,
        };
        self.terminated_by = terminated;
        Ok(self.now)
    }

    /// Steps until the communication point at `t` (to within a
    /// millionth of the base step) or the end of the run; returns the time
    /// reached. A `t` between two points stops at the one before it.
    pub fn step_until(&mut self, t: f64) -> Result<f64> {
        let slack = 1e-6 * self.opts.step;
        while !self.finished() && self.point(self.tick + 1) <= t + slack {
            self.step()?;
        }
        Ok(self.now)
    }

    /// Ends every component's run (fmi2Terminate / fmi3Terminate), once;
    /// errors are ignored, as the run's outcome is what counts. The
    /// instances are freed when the master is dropped.
    pub fn terminate(&mut self) {
        if !self.entered || std::mem::replace(&mut self.terminated, true) {
            return;
        }
        for c in &mut self.comps {
            let _ = c.inst.terminate();
        }
    }

    /// The published value of `variable` (an index into the component's
    /// variables) of component `component` at the current point: every
    /// connected output and every recorded variable is published; `None`
    /// for others. An array's elements are read with [`Master::elements`].
    pub fn value(&self, component: usize, variable: usize) -> Option<Cell> {
        match (*self.slot_of.get(component)?.get(variable)?)? {
            (s, 1) => Some(self.sig.cell(s)),
            _ => None,
        }
    }

    /// The published elements of an array `variable` of `component` at the
    /// current point (row-major; one for a scalar), as [`Master::value`].
    pub fn elements(&self, component: usize, variable: usize) -> Option<Vec<Cell>> {
        let (first, n) = (*self.slot_of.get(component)?.get(variable)?)?;
        Some(
            (0..n)
                .map(|k| {
                    self.sig.cell(Slot {
                        kind: first.kind,
                        index: first.index + k,
                    })
                })
                .collect(),
        )
    }

    /// The instance of component `component`, for inputs no connection
    /// feeds and outputs nothing publishes (same indices as the system's).
    pub fn component_mut(&mut self, component: usize) -> &mut AnyComponent {
        &mut self.comps[component].inst
    }

    /// Steps component `ci` over its own step if base tick `k` starts one:
    /// inputs applied from the current signals, the step taken, its next
    /// tick set. Returns the time its step reached; the first component to
    /// ask to terminate is kept in `terminated`.
    #[inline]
    fn step_if_due(
        &mut self,
        ci: usize,
        k: u64,
        terminated: &mut Option<(String, f64)>,
    ) -> Result<Option<f64>> {
        if self.comps[ci].next_tick != k {
            return Ok(None);
        }
        let (t, next) = (
            self.point(k),
            (k + self.comps[ci].ratio).min(self.base_ticks),
        );
        let t1 = self.point(next);
        let c = &mut self.comps[ci];
        c.apply_inputs(&self.sig, t)?;
        if let Some(at) = c.step(t, t1)? {
            terminated.get_or_insert((c.name.clone(), at));
        }
        c.next_tick = next;
        Ok(Some(t1))
    }
}

impl Drop for Master {
    fn drop(&mut self) {
        self.terminate();
    }
}

/// Applies a component's bound values (SSP parameter bindings, `--set`)
/// to its new instance: FMI 3 structural parameters first, in
/// configuration mode (the only mode in which the standard lets them
/// change), then the rest.
fn apply_parameters(c: &crate::system::ComponentSpec, comp: &mut Comp) -> Result<()> {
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
fn elements_text(is_array: bool, n: usize) -> String {
    if is_array {
        format!("an array of {n} elements")
    } else {
        "a scalar".to_string()
    }
}

/// Builds, initializes and runs a system.
pub fn simulate(
    sys: &SystemSpec,
    opts: RunOptions,
    progress: &mut dyn FnMut(f64),
) -> std::result::Result<RunSummary, Box<RunFailure>> {
    let master = Master::new(sys, opts).map_err(|error| {
        Box::new(RunFailure {
            error,
            results: Results::default(),
        })
    })?;
    master.run(progress)
}
