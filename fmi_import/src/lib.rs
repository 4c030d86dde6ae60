//! Import of FMI 2.0 and FMI 3.0 Co-Simulation FMUs through their shared libraries.
//!
//! ```no_run
//! use fmi_import::{Fmu, InstanceOptions};
//! let fmu = Fmu::open("Dahlquist.fmu".as_ref())?;
//! let x = fmu.model_description.variable("x").unwrap().value_reference;
//! let mut inst = fmu.instantiate("dq", &InstanceOptions::default())?;
//! inst.enter_initialization_mode(None, 0.0, Some(1.0))?;
//! inst.exit_initialization_mode()?;
//! let mut v = [0.0];
//! for i in 0..10 {
//!     inst.do_step(i as f64 * 0.1, 0.1)?;
//!     inst.get_real(&[x], &mut v)?;
//! }
//! inst.terminate()?;
//! # Ok::<(), fmi_import::Error>(())
//! ```

pub mod archive;
mod call;
#[cfg(target_os = "linux")]
mod elf;
mod error;
pub mod fmi2;
pub mod fmi3;
mod instance;
pub mod logging;
pub mod model_description;
mod status;
pub mod value;
pub mod xml;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

pub use error::{Error, Result};
pub use instance::{FmuState, Instance};
pub use logging::{LogLevel, LogRecord, LogSink, MemorySink, StderrSink};
pub use model_description::{
    Causality, CoSimulation, DefaultExperiment, FmiVersion, Initial, ModelDescription,
    ModelDescriptionError, VarType, Variability, Variable,
};
pub use status::Status;
pub use value::Value;

/// How a doStep ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepEnd {
    /// The whole step was computed.
    Completed,
    /// FMI 3 early return: the FMU stopped at `last_successful_time` (an event).
    EarlyReturn,
    /// fmi2Discard / fmi3Discard without a termination request: the step was refused.
    Discarded,
    /// The FMU asks to end the simulation (fmi2Terminated status or fmi3 terminateSimulation).
    Terminate,
}

/// The result of one doStep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoStepOutcome {
    pub end: StepEnd,
    /// The time the FMU reached (t + h when completed).
    pub last_successful_time: f64,
    /// FMI 3: the FMU reported an event (handled inside when event mode is used).
    pub event_handling_needed: bool,
}

/// How to instantiate an FMU.
#[derive(Clone)]
pub struct InstanceOptions {
    pub log_sink: Arc<dyn LogSink>,
    pub log_level: LogLevel,
    pub visible: bool,
    /// FMI 3: use event mode (only when the FMU has `hasEventMode`).
    pub event_mode_used: bool,
    /// FMI 3: allow the FMU to return early from doStep.
    pub early_return_allowed: bool,
}

impl Default for InstanceOptions {
    fn default() -> Self {
        InstanceOptions {
            log_sink: Arc::new(StderrSink),
            log_level: LogLevel::Warning,
            visible: false,
            event_mode_used: false,
            early_return_allowed: false,
        }
    }
}

/// The platform directory name under `binaries/` of each FMI version.
pub fn platform_dir(version: FmiVersion) -> &'static str {
    match version {
        FmiVersion::V2 => {
            if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
                "linux64"
            } else if cfg!(target_os = "linux") {
                "linux32"
            } else if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
                "win64"
            } else if cfg!(target_os = "windows") {
                "win32"
            } else if cfg!(target_os = "macos") {
                "darwin64"
            } else {
                "unknown"
            }
        }
        FmiVersion::V3 => {
            if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
                "x86_64-linux"
            } else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
                "aarch64-linux"
            } else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
                "x86_64-windows"
            } else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
                "aarch64-darwin"
            } else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
                "x86_64-darwin"
            } else {
                "unknown"
            }
        }
    }
}

enum LoadedApi {
    V2(Arc<fmi2::Api>),
    V3(Arc<fmi3::Api>),
}

/// An opened FMU: unpacked, its modelDescription read and checked. The shared
/// library is loaded on the first instantiation and shared by all instances.
pub struct Fmu {
    /// The `.fmu` file (or the unpacked directory it was opened from).
    pub path: PathBuf,
    /// Where the FMU is unpacked.
    pub dir: PathBuf,
    pub model_description: ModelDescription,
    api: Mutex<Option<Arc<LoadedApi>>>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field("dir", &self.dir)
            .finish_non_exhaustive()
    }
}

impl Fmu {
    /// Opens a `.fmu` archive (unpacked once into [`archive::cache_root`]) or an
    /// already unpacked FMU directory.
    pub fn open(path: &Path) -> Result<Fmu> {
        if !path.exists() {
            return Err(Error::Io {
                path: path.to_path_buf(),
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            });
        }
        let dir = if path.is_dir() {
            path.to_path_buf()
        } else {
            archive::unpack(path, &archive::cache_root())?
        };
        Fmu::from_unpacked(path, dir)
    }

    /// Opens an FMU unpacked in `dir`; `origin` names it in errors.
    pub fn from_unpacked(origin: &Path, dir: PathBuf) -> Result<Fmu> {
        let md_path = dir.join("modelDescription.xml");
        let text = std::fs::read_to_string(&md_path).map_err(|source| Error::Io {
            path: md_path.clone(),
            source,
        })?;
        let shown = origin.join("modelDescription.xml");
        let model_description =
            ModelDescription::parse(&text, if origin.is_dir() { &md_path } else { &shown })?;
        if model_description.co_simulation.is_none() {
            return Err(Error::NotCoSimulation {
                file: origin.to_path_buf(),
            });
        }
        Ok(Fmu {
            path: origin.to_path_buf(),
            dir,
            model_description,
            api: Mutex::new(None),
        })
    }

    pub fn version(&self) -> FmiVersion {
        self.model_description.fmi_version
    }

    pub fn model_identifier(&self) -> &str {
        self.model_description
            .model_identifier()
            .unwrap_or_default()
    }

    /// `binaries/<platform>/<modelIdentifier>.<so|dll|dylib>` for this platform.
    pub fn binary_path(&self) -> PathBuf {
        let ext = if cfg!(target_os = "windows") {
            "dll"
        } else if cfg!(target_os = "macos") {
            "dylib"
        } else {
            "so"
        };
        self.dir
            .join("binaries")
            .join(platform_dir(self.version()))
            .join(format!("{}.{ext}", self.model_identifier()))
    }

    pub fn resources_dir(&self) -> PathBuf {
        self.dir.join("resources")
    }

    fn api(&self) -> Result<Arc<LoadedApi>> {
        preload_from_env()?;
        let mut slot = self.api.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(api) = slot.as_ref() {
            return Ok(api.clone());
        }
        let binary = self.binary_path();
        if !binary.is_file() {
            return Err(Error::MissingBinary {
                file: self.path.clone(),
                platform: platform_dir(self.version()),
                binary,
            });
        }
        #[cfg(target_os = "linux")]
        elf::check_shared_object(&binary).map_err(|message| Error::BadBinary {
            binary: binary.clone(),
            message,
        })?;
        // SAFETY: loading runs the library's initialisers; an FMU binary is
        // trusted code by design, and its ELF extents were checked above so a
        // truncated file fails here instead of faulting on an unmapped page.
        let lib = unsafe { libloading::Library::new(&binary) }.map_err(|e| {
            let mut message = e.to_string();
            if message.contains("undefined symbol: _Py") || message.contains("undefined symbol: Py")
            {
                message.push_str(
                    "; this FMU embeds Python (pythonfmu): load libpython first with \
                     FMI_IMPORT_PRELOAD=/path/to/libpython3.x.so and set PYTHONPATH to a \
                     site-packages with pythonfmu (tests/fixtures/python_runtime.py prints both)",
                );
            }
            Error::LoadLibrary {
                binary: binary.clone(),
                message,
            }
        })?;
        let lib = Arc::new(lib);
        let api = Arc::new(match self.version() {
            FmiVersion::V2 => LoadedApi::V2(Arc::new(fmi2::Api::load(lib, &binary)?)),
            FmiVersion::V3 => LoadedApi::V3(Arc::new(fmi3::Api::load(lib, &binary)?)),
        });
        *slot = Some(api.clone());
        Ok(api)
    }

    /// Checks that the binary for this platform exists and exports the API, without instantiating.
    pub fn load_binary(&self) -> Result<()> {
        self.api().map(|_| ())
    }

    /// Instantiates the FMU as a Co-Simulation slave named `name`.
    pub fn instantiate(&self, name: &str, options: &InstanceOptions) -> Result<Instance> {
        let api = self.api()?;
        let once = match self.model_description.co_simulation.as_ref() {
            Some(cs) if cs.can_be_instantiated_only_once_per_process => {
                Some(OnceGuard::take(&self.binary_path(), &self.path)?)
            }
            _ => None,
        };
        let ctx = Box::new(logging::LogContext {
            instance: name.to_string(),
            sink: options.log_sink.clone(),
            level: options.log_level,
            last_problem: Mutex::new(None),
        });
        let logging_on = options.log_level >= LogLevel::Debug;
        let md = &self.model_description;
        match &*api {
            LoadedApi::V2(api) => {
                // FMI 2: a file URI of the resources directory (as FMPy passes it).
                let uri = archive::file_uri(&absolute(&self.resources_dir()));
                let inst = fmi2::Instance2::new(
                    api.clone(),
                    ctx,
                    fmi2::Instantiate2 {
                        name,
                        guid: &md.instantiation_token,
                        resource_uri: &uri,
                        visible: options.visible,
                        logging_on,
                    },
                )?;
                let mut inst = inst;
                inst.once = once;
                Ok(Instance::V2(inst))
            }
            LoadedApi::V3(api) => {
                // FMI 3: an absolute path with a trailing separator.
                let mut path = absolute(&self.resources_dir())
                    .to_string_lossy()
                    .into_owned();
                path.push(std::path::MAIN_SEPARATOR);
                let has_event_mode = md.co_simulation.as_ref().is_some_and(|c| c.has_event_mode);
                let inst = fmi3::Instance3::new(
                    api.clone(),
                    ctx,
                    fmi3::Instantiate3 {
                        name,
                        token: &md.instantiation_token,
                        resource_path: &path,
                        visible: options.visible,
                        logging_on,
                        event_mode_used: options.event_mode_used && has_event_mode,
                        early_return_allowed: options.early_return_allowed,
                    },
                )?;
                let mut inst = inst;
                inst.once = once;
                Ok(Instance::V3(inst))
            }
        }
    }
}

fn absolute(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            std::env::current_dir()
                .map(|d| d.join(p))
                .unwrap_or_else(|_| p.to_path_buf())
        }
    })
}

/// Loads a shared library with global symbol visibility, for FMUs that expect
/// a host runtime already in the process. pythonfmu's binaries, for one, use
/// libpython's symbols without linking it (FMPy provides them by running in
/// Python). The library stays loaded for the life of the process.
pub fn preload_global(path: &Path) -> Result<()> {
    #[cfg(unix)]
    {
        use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
        // SAFETY: runs the library's initialisers, as loading any FMU does.
        let lib = unsafe { Library::open(Some(path), RTLD_NOW | RTLD_GLOBAL) }.map_err(|e| {
            Error::LoadLibrary {
                binary: path.to_path_buf(),
                message: e.to_string(),
            }
        })?;
        std::mem::forget(lib);
        Ok(())
    }
    #[cfg(not(unix))]
    {
        let lib = unsafe { libloading::Library::new(path) }.map_err(|e| Error::LoadLibrary {
            binary: path.to_path_buf(),
            message: e.to_string(),
        })?;
        std::mem::forget(lib);
        Ok(())
    }
}

/// `FMI_IMPORT_PRELOAD`: libraries (separated by `:`) given to [`preload_global`]
/// once, before the first FMU binary is loaded.
fn preload_from_env() -> Result<()> {
    static DONE: Mutex<bool> = Mutex::new(false);
    let mut done = DONE.lock().unwrap_or_else(|p| p.into_inner());
    if *done {
        return Ok(());
    }
    *done = true;
    if let Some(list) = std::env::var_os("FMI_IMPORT_PRELOAD") {
        for p in std::env::split_paths(&list) {
            if !p.as_os_str().is_empty() {
                preload_global(&p)?;
            }
        }
    }
    Ok(())
}

/// Marks a binary of an FMU with `canBeInstantiatedOnlyOncePerProcess` as in
/// use; released when the instance holding it is dropped (after FreeInstance).
pub(crate) struct OnceGuard(PathBuf);

static ONCE_IN_USE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

impl OnceGuard {
    fn take(binary: &Path, fmu: &Path) -> Result<OnceGuard> {
        let key = std::fs::canonicalize(binary).unwrap_or_else(|_| binary.to_path_buf());
        let mut used = ONCE_IN_USE.lock().unwrap_or_else(|p| p.into_inner());
        if used.contains(&key) {
            return Err(Error::OnlyOncePerProcess {
                file: fmu.to_path_buf(),
            });
        }
        used.push(key.clone());
        Ok(OnceGuard(key))
    }
}

impl Drop for OnceGuard {
    fn drop(&mut self) {
        let mut used = ONCE_IN_USE.lock().unwrap_or_else(|p| p.into_inner());
        used.retain(|p| p != &self.0);
    }
}
