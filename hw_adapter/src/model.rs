//! What the loop needs from a co-simulation model (the controller FMU, and in
//! sim mode the plant and leg FMUs): typed get/set by value reference,
//! initialisation and doStep. `FmuModel` implements it over `fmi_import`;
//! the tests implement it in Rust where no FMU is built yet.

/// The type of a variable as the loop moves it (everything as f64 in logs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    /// Strings and other types: not moved by the loop.
    Other,
}

/// The causality classes the loop cares about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Input,
    Output,
    Parameter,
    Other,
}

#[derive(Debug, Clone, PartialEq)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub kind: Kind,
    pub role: Role,
}

#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("{model}: {source}")]
    Fmi {
        model: String,
        source: fmi_import::Error,
    },
    #[error("{model}: no variable `{name}`")]
    NoVariable { model: String, name: String },
    #[error("{model}: variable `{name}`: {reason}")]
    BadValue {
        model: String,
        name: String,
        reason: String,
    },
    /// The sim's system (its wiring, parameters or a step of the master).
    #[error("sim: {0}")]
    System(Box<cosim::CosimError>),
    #[error("{model}: {source}")]
    Component {
        model: String,
        source: Box<cosim::ComponentError>,
    },
    #[error("{model}: doStep at t = {time} s: {reason}")]
    Step {
        model: String,
        time: f64,
        reason: String,
    },
}

/// A co-simulation slave.
pub trait Model {
    fn name(&self) -> &str;
    fn variables(&self) -> &[VarInfo];
    /// Sets a parameter (or start value) before initialisation.
    fn set_start(&mut self, name: &str, value: &toml::Value) -> Result<(), ModelError>;
    /// Enters and leaves initialisation mode at `t0`.
    fn initialize(&mut self, t0: f64) -> Result<(), ModelError>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError>;
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ModelError>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ModelError>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ModelError>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ModelError>;
    /// Integer and Boolean writes are needed only for a live parameter
    /// change (every input is Real); a model without them refuses.
    fn set_integer(&mut self, vrs: &[u32], _values: &[i32]) -> Result<(), ModelError> {
        Err(self.not_settable(vrs, "Integer"))
    }
    fn set_boolean(&mut self, vrs: &[u32], _values: &[bool]) -> Result<(), ModelError> {
        Err(self.not_settable(vrs, "Boolean"))
    }
    fn terminate(&mut self);

    fn not_settable(&self, vrs: &[u32], kind: &str) -> ModelError {
        ModelError::BadValue {
            model: self.name().to_string(),
            name: format!("vr {vrs:?}"),
            reason: format!("this model cannot set {kind} variables"),
        }
    }

    fn find(&self, name: &str) -> Result<&VarInfo, ModelError> {
        self.variables()
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| ModelError::NoVariable {
                model: self.name().to_string(),
                name: name.to_string(),
            })
    }
}

/// A fixed set of variables read or written together each cycle, with the
/// scratch buffers to do it without allocating.
#[derive(Debug, Clone)]
pub struct Group {
    pub names: Vec<String>,
    reals: Vec<(u32, usize)>,
    ints: Vec<(u32, usize)>,
    bools: Vec<(u32, usize)>,
    real_vrs: Vec<u32>,
    int_vrs: Vec<u32>,
    bool_vrs: Vec<u32>,
    rbuf: Vec<f64>,
    ibuf: Vec<i32>,
    bbuf: Vec<bool>,
}

impl Group {
    pub fn new<M: Model + ?Sized>(m: &M, names: &[String]) -> Result<Group, ModelError> {
        let mut g = Group {
            names: names.to_vec(),
            reals: Vec::new(),
            ints: Vec::new(),
            bools: Vec::new(),
            real_vrs: Vec::new(),
            int_vrs: Vec::new(),
            bool_vrs: Vec::new(),
            rbuf: Vec::new(),
            ibuf: Vec::new(),
            bbuf: Vec::new(),
        };
        for (pos, n) in names.iter().enumerate() {
            let v = m.find(n)?;
            match v.kind {
                Kind::Real => g.reals.push((v.vr, pos)),
                Kind::Integer => g.ints.push((v.vr, pos)),
                Kind::Boolean => g.bools.push((v.vr, pos)),
                Kind::Other => {
                    return Err(ModelError::BadValue {
                        model: m.name().into(),
                        name: n.clone(),
                        reason: "not a number".into(),
                    })
                }
            }
        }
        g.real_vrs = g.reals.iter().map(|r| r.0).collect();
        g.int_vrs = g.ints.iter().map(|r| r.0).collect();
        g.bool_vrs = g.bools.iter().map(|r| r.0).collect();
        g.rbuf = vec![0.0; g.reals.len()];
        g.ibuf = vec![0; g.ints.len()];
        g.bbuf = vec![false; g.bools.len()];
        Ok(g)
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Reads every variable of the group into `out` (integers and booleans as f64).
    pub fn get<M: Model + ?Sized>(&mut self, m: &mut M, out: &mut [f64]) -> Result<(), ModelError> {
        if !self.reals.is_empty() {
            m.get_real(&self.real_vrs, &mut self.rbuf)?;
            for (k, &(_, pos)) in self.reals.iter().enumerate() {
                out[pos] = self.rbuf[k];
            }
        }
        if !self.ints.is_empty() {
            m.get_integer(&self.int_vrs, &mut self.ibuf)?;
            for (k, &(_, pos)) in self.ints.iter().enumerate() {
                out[pos] = f64::from(self.ibuf[k]);
            }
        }
        if !self.bools.is_empty() {
            m.get_boolean(&self.bool_vrs, &mut self.bbuf)?;
            for (k, &(_, pos)) in self.bools.iter().enumerate() {
                out[pos] = f64::from(u8::from(self.bbuf[k]));
            }
        }
        Ok(())
    }

    /// Writes the group's Real variables from `values` (a group to write
    /// holds Reals only: every input of the three FMUs is Real).
    pub fn set<M: Model + ?Sized>(&mut self, m: &mut M, values: &[f64]) -> Result<(), ModelError> {
        if let Some(&(vr, pos)) = self.ints.first().or(self.bools.first()) {
            let name = self.names[pos].clone();
            return Err(ModelError::BadValue {
                model: m.name().into(),
                name,
                reason: format!("vr {vr} is not Real; only Real inputs are written"),
            });
        }
        for (k, &(_, pos)) in self.reals.iter().enumerate() {
            self.rbuf[k] = values[pos];
        }
        m.set_real(&self.real_vrs, &self.rbuf)
    }
}

/// Applies a TOML table of parameter overrides.
pub fn apply_parameters<M: Model + ?Sized>(
    m: &mut M,
    table: &toml::Table,
) -> Result<(), ModelError> {
    for (name, value) in table {
        m.set_start(name, value)?;
    }
    Ok(())
}
