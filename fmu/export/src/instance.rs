//! One FMU instance and the call-sequence state machine shared by both
//! standards. The C functions in `fmi2`/`fmi3` only convert pointers and
//! statuses; every rule lives here, once.

use model_description::{Causality, VarType, Variability, TIME_VALUE_REFERENCE};

use crate::boundary::CValue;
use crate::call_sequence::{allowed, Call};
use crate::error::FmiError;
use crate::logging::Log;
use crate::table::{Entry, Table};
use crate::values::{Scalar, Values};
use crate::Model;

/// The states of the FMI 2.0 / 3.0 Co-Simulation state machines that this
/// layer supports (no event mode, no configuration mode, synchronous steps).
/// FMI 2.0 calls `StepMode` "slaveInitialized"/"stepComplete".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
    Error,
}

impl State {
    /// Every state, in the order above.
    pub const ALL: [State; 5] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepMode,
        State::Terminated,
        State::Error,
    ];
}

/// What an `fmi*GetFMUState` captures: everything that changes after instantiation.
pub(crate) struct Snapshot<M> {
    pub(crate) state: State,
    pub(crate) values: Values,
    pub(crate) model: Option<M>,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) init_dirty: bool,
}

pub(crate) struct Instance<M: Model> {
    pub(crate) table: &'static Table,
    pub(crate) log: Log,
    pub(crate) state: State,
    values: Values,
    /// The values before a tunable change in step mode, put back if the
    /// model refuses it (allocated once, so a change allocates nothing).
    backup: Values,
    model: Option<M>,
    start_time: f64,
    stop_time: Option<f64>,
    /// An input or parameter changed in initialization mode since the model
    /// was last built from the values.
    init_dirty: bool,
}

/// Relative tolerance for comparing a communication point with the FMU's
/// time: masters compute `t = start + i*h` while the FMU keeps `t + h`.
const TIME_TOLERANCE: f64 = 1e-9;

/// The longest communication step one `doStep` accepts, in seconds. The
/// models subdivide a step into their internal steps (the plant and leg at
/// 1 ms), so a step's cost grows with its length; an hour keeps every call
/// within seconds, far above any step a co-simulation of these models takes.
pub const MAX_COMMUNICATION_STEP: f64 = 3600.0;

fn entry_for<'t>(table: &'t Table, function: &'static str, vr: u32) -> Result<&'t Entry, FmiError> {
    table
        .entry(vr)
        .ok_or(FmiError::UnknownValueReference { function, vr })
}

/// Reals must be finite and within the variable's [min, max].
fn check_real(function: &'static str, e: &Entry, x: f64) -> Result<(), FmiError> {
    if !x.is_finite() {
        return Err(FmiError::NotFinite {
            function,
            name: e.name,
            value: x,
        });
    }
    if x < e.min || x > e.max {
        return Err(FmiError::OutOfRange {
            function,
            name: e.name,
            value: x,
            min: e.min,
            max: e.max,
        });
    }
    Ok(())
}

fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real/Float64",
        VarType::Integer => "Integer/Int32",
        VarType::Boolean => "Boolean",
    }
}

impl<M: Model> Instance<M> {
    pub(crate) fn new(table: &'static Table, log: Log) -> Self {
        Instance {
            table,
            log,
            state: State::Instantiated,
            values: table.start.clone(),
            backup: table.start.clone(),
            model: None,
            start_time: 0.0,
            stop_time: None,
            init_dirty: true,
        }
    }

    /// Whether `function`, which follows rule `call`, may be called in the
    /// current state ([`crate::call_sequence`]).
    pub(crate) fn require(&self, function: &'static str, call: Call) -> Result<(), FmiError> {
        if allowed(call).contains(self.state) {
            Ok(())
        } else if self.state == State::Error {
            Err(FmiError::InErrorState { function })
        } else {
            Err(FmiError::WrongState {
                function,
                state: self.state,
            })
        }
    }

    /// FMI 2.0 `SetupExperiment` / the time arguments of FMI 3.0
    /// `EnterInitializationMode`.
    pub(crate) fn setup_experiment(
        &mut self,
        function: &'static str,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), FmiError> {
        self.require(function, Call::SetupExperiment)?;
        if !start_time.is_finite() {
            return Err(FmiError::BadArgument {
                function,
                argument: "startTime",
                value: start_time.to_string(),
                reason: "must be finite",
            });
        }
        if let Some(stop) = stop_time {
            if stop.is_nan() || stop < start_time {
                return Err(FmiError::BadArgument {
                    function,
                    argument: "stopTime",
                    value: stop.to_string(),
                    reason: "must not be before startTime",
                });
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.values.set_time(start_time);
        Ok(())
    }

    pub(crate) fn enter_initialization_mode(
        &mut self,
        function: &'static str,
    ) -> Result<(), FmiError> {
        self.require(function, Call::EnterInitializationMode)?;
        self.values.set_time(self.start_time);
        self.state = State::InitializationMode;
        self.init_dirty = true;
        Ok(())
    }

    /// Build the model from the current values if anything changed, so that
    /// outputs read in initialization mode are the initial values.
    fn build_model(&mut self, function: &'static str) -> Result<(), FmiError> {
        if self.model.is_none() || self.init_dirty {
            let model =
                M::initialize(&mut self.values, self.start_time).map_err(|e| FmiError::Model {
                    function,
                    message: e.to_string(),
                })?;
            self.model = Some(model);
            self.init_dirty = false;
        }
        Ok(())
    }

    pub(crate) fn exit_initialization_mode(
        &mut self,
        function: &'static str,
    ) -> Result<(), FmiError> {
        self.require(function, Call::ExitInitializationMode)?;
        self.build_model(function)?;
        self.state = State::StepMode;
        Ok(())
    }

    pub(crate) fn do_step(
        &mut self,
        function: &'static str,
        t: f64,
        h: f64,
    ) -> Result<(), FmiError> {
        self.require(function, Call::DoStep)?;
        let time = self.values.time();
        if !t.is_finite() || (t - time).abs() > TIME_TOLERANCE * time.abs().max(1.0) {
            return Err(FmiError::TimeMismatch { function, t, time });
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(FmiError::BadStepSize { function, h });
        }
        if h > MAX_COMMUNICATION_STEP {
            return Err(FmiError::StepTooLong {
                function,
                h,
                max: MAX_COMMUNICATION_STEP,
            });
        }
        let end = t + h;
        if let Some(stop) = self.stop_time {
            if end > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                return Err(FmiError::PastStopTime {
                    function,
                    end,
                    stop,
                });
            }
        }
        let model = self.model.as_mut().expect("step mode always has a model");
        model
            .do_step(&mut self.values, t, h)
            .map_err(|e| FmiError::Model {
                function,
                message: e.to_string(),
            })?;
        // A non-finite output would flow on into the other FMUs as a number.
        for &vr in &self.table.real_outputs {
            let value = self.values.real(vr);
            if !value.is_finite() {
                let name = self.table.entry(vr).map_or("?", |e| e.name);
                return Err(FmiError::NonFiniteOutput {
                    function,
                    name,
                    value,
                    time: end,
                });
            }
        }
        self.values.set_time(end);
        Ok(())
    }

    pub(crate) fn terminate(&mut self, function: &'static str) -> Result<(), FmiError> {
        self.require(function, Call::Terminate)?;
        self.state = State::Terminated;
        Ok(())
    }

    /// Back to the state after instantiation, with the start values.
    pub(crate) fn reset(&mut self) {
        self.values.copy_from(&self.table.start);
        self.model = None;
        self.start_time = 0.0;
        self.stop_time = None;
        self.init_dirty = true;
        self.state = State::Instantiated;
    }

    /// Values may be read (`call` is the standard's get rule); outputs
    /// read in initialization mode are the initial values.
    pub(crate) fn check_get(&mut self, function: &'static str, call: Call) -> Result<(), FmiError> {
        if !allowed(call).contains(self.state) {
            return Err(FmiError::WrongState {
                function,
                state: self.state,
            });
        }
        if self.state == State::InitializationMode {
            self.build_model(function)?;
        }
        Ok(())
    }

    fn lookup(&self, function: &'static str, vr: u32, requested: VarType) -> Result<(), FmiError> {
        if vr == TIME_VALUE_REFERENCE && requested == VarType::Real {
            return Ok(());
        }
        let e = entry_for(self.table, function, vr)?;
        if e.var_type != requested {
            return Err(FmiError::TypeMismatch {
                function,
                vr,
                name: e.name,
                actual: e.var_type,
                requested: type_name(requested),
            });
        }
        Ok(())
    }

    /// Values of type `T` into `out`, in the C representation `C`. Every
    /// value reference is checked before anything is written.
    pub(crate) fn get<T: Scalar, C: CValue<T>>(
        &mut self,
        function: &'static str,
        call: Call,
        vrs: &[u32],
        out: &mut [C],
    ) -> Result<(), FmiError> {
        self.check_get(function, call)?;
        for &vr in vrs {
            self.lookup(function, vr, T::VAR_TYPE)?;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = C::from_value(self.values.get::<T>(vr));
        }
        Ok(())
    }

    /// A variable of a type this FMU has none of (strings, FMI 3.0's other
    /// integer and float types, binaries, clocks): any value reference is an error.
    pub(crate) fn no_such_type(
        &self,
        function: &'static str,
        vrs: &[u32],
        requested: &'static str,
    ) -> Result<(), FmiError> {
        match vrs.first() {
            None => Ok(()),
            Some(&vr) => match self.table.entry(vr) {
                None if vr != TIME_VALUE_REFERENCE => {
                    Err(FmiError::UnknownValueReference { function, vr })
                }
                None => Err(FmiError::TypeMismatch {
                    function,
                    vr,
                    name: "time",
                    actual: VarType::Real,
                    requested,
                }),
                Some(e) => Err(FmiError::TypeMismatch {
                    function,
                    vr,
                    name: e.name,
                    actual: e.var_type,
                    requested,
                }),
            },
        }
    }

    /// Whether the variable may be set now; which dirty flag a set raises.
    fn check_settable(
        &self,
        function: &'static str,
        vr: u32,
        requested: VarType,
    ) -> Result<&'static Entry, FmiError> {
        if vr == TIME_VALUE_REFERENCE {
            return Err(FmiError::NotSettable {
                function,
                name: "time",
                causality: Causality::Local,
                variability: Variability::Continuous,
                state: self.state,
            });
        }
        let e = entry_for(self.table, function, vr)?;
        if e.var_type != requested {
            return Err(FmiError::TypeMismatch {
                function,
                vr,
                name: e.name,
                actual: e.var_type,
                requested: type_name(requested),
            });
        }
        let v = self.table.variable(e);
        let allowed = match self.state {
            State::Instantiated | State::InitializationMode => v.settable_before_init(),
            State::StepMode => v.settable_in_step(),
            State::Terminated | State::Error => false,
        };
        if !allowed {
            return Err(FmiError::NotSettable {
                function,
                name: e.name,
                causality: e.causality,
                variability: e.variability,
                state: self.state,
            });
        }
        Ok(e)
    }

    pub(crate) fn require_settable_state(&self, function: &'static str) -> Result<(), FmiError> {
        self.require(function, Call::Set)
    }

    /// All values are checked before any is written, so a rejected call
    /// changes nothing.
    pub(crate) fn set<T: Scalar, C: CValue<T>>(
        &mut self,
        function: &'static str,
        vrs: &[u32],
        vals: &[C],
    ) -> Result<(), FmiError> {
        self.require_settable_state(function)?;
        for (&vr, &c) in vrs.iter().zip(vals) {
            let e = self.check_settable(function, vr, T::VAR_TYPE)?;
            if let Some(x) = c.to_value().as_real() {
                check_real(function, e, x)?;
            }
        }
        // A tunable parameter set between steps is handed to the model at
        // once: a value the model refuses is put back, and the instance
        // goes on with the old one.
        let tunable_in_step = self.state == State::StepMode
            && vrs.iter().any(|&vr| {
                self.table
                    .entry(vr)
                    .is_some_and(|e| e.causality == Causality::Parameter)
            });
        if tunable_in_step {
            self.backup.copy_from(&self.values);
        }
        if matches!(self.state, State::Instantiated | State::InitializationMode) {
            self.init_dirty = true;
        }
        for (&vr, &c) in vrs.iter().zip(vals) {
            self.values.set::<T>(vr, c.to_value());
        }
        if tunable_in_step {
            let model = self.model.as_mut().expect("step mode always has a model");
            if let Err(e) = model.tunables_changed(&self.values) {
                self.values.copy_from(&self.backup);
                return Err(FmiError::Refused {
                    function,
                    message: e.to_string(),
                });
            }
        }
        Ok(())
    }

    pub(crate) fn time(&self) -> f64 {
        self.values.time()
    }

    /// A copy of `model` for a snapshot or a restore, if this FMU can get
    /// and set its state at all.
    fn copy_model(&self, function: &'static str, model: &Option<M>) -> Result<Option<M>, FmiError> {
        if !self
            .table
            .description
            .info
            .capabilities
            .can_get_and_set_fmu_state
        {
            return Err(FmiError::Unsupported {
                function,
                reason: "canGetAndSetFMUstate is false for this FMU",
            });
        }
        match model {
            None => Ok(None),
            Some(m) => m.snapshot().map(Some).ok_or(FmiError::Unsupported {
                function,
                reason: "the model cannot copy its state",
            }),
        }
    }

    pub(crate) fn snapshot(&self, function: &'static str) -> Result<Snapshot<M>, FmiError> {
        let model = self.copy_model(function, &self.model)?;
        Ok(Snapshot {
            state: self.state,
            values: self.values.clone(),
            model,
            start_time: self.start_time,
            stop_time: self.stop_time,
            init_dirty: self.init_dirty,
        })
    }

    pub(crate) fn restore(
        &mut self,
        function: &'static str,
        s: &Snapshot<M>,
    ) -> Result<(), FmiError> {
        let model = self.copy_model(function, &s.model)?;
        self.model = model;
        self.values.copy_from(&s.values);
        self.state = s.state;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.init_dirty = s.init_dirty;
        Ok(())
    }
}
