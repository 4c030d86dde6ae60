//! Master algorithms: fixed-step Jacobi, Gauss-Seidel and multi-rate, with an
//! initialization that iterates the exchange of initial outputs to a fixed point.
//!
//! The master's own cost per step is a few indexed copies: every connection
//! is resolved once into per-component arrays of value references, signal
//! slots, factors and offsets, and values are exchanged with one get and one
//! set call per component and type. Nothing is allocated per step for
//! Float64, Int32 and Boolean signals, scalars or FMI 3 arrays (an array
//! takes one slot per element and one value reference in its lane). Other
//! types go through [`Value`](fmi_import::Value), exactly: Float32 as f32, integers of every
//! width as i64/u64, strings and binaries as such.

mod comp;
mod options;
mod signals;

use std::time::Instant;

use fmi_import::VarType;

use crate::component::{AnyComponent, Component};
use crate::error::{CosimError, Result};
use crate::graph;
use crate::results::{Cell, Results, RowSink};
use crate::system::SystemSpec;

use comp::{apply_parameters, elements_text, Comp};
pub use options::{Algorithm, RunFailure, RunOptions, RunStats, RunSummary};
use signals::{kind_of, Kind, Lane, Signals, Slot};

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
