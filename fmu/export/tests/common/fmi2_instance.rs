// An FMI 2.0 Co-Simulation instance of an FMU crate's model, called
// in-process through that crate's exported `fmi2*` functions; shared by the
// tests of the FMU crates. It names no crate: include it inside a module
// that glob-imports the crate's exports, e.g.
//
//     #[allow(dead_code)] // not every test file uses every helper
//     mod fmi2 {
//         pub use knee_robot::__fmi2_exports::*;
//         include!("../../export/tests/common/fmi2_instance.rs");
//     }

use std::ffi::{c_int, c_void, CString};
use std::ptr::{null, null_mut};

use fmu_export::fmi_abi::fmi2::fmi2CallbackFunctions;
use fmu_export::Model;

/// The instance and its callbacks (kept alive as long as the instance).
pub struct Fmu(pub *mut c_void, Box<fmi2CallbackFunctions>);

impl Fmu {
    /// A Co-Simulation instance of `M` without a logger; fails the test if
    /// the FMU refuses.
    pub fn instantiate<M: Model>(name: &str) -> Fmu {
        let cb = Box::new(fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: null_mut(),
        });
        let guid = CString::new(M::description().guid()).unwrap();
        let name = CString::new(name).unwrap();
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        let c = unsafe { fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), null(), &*cb, 0, 0) };
        assert!(!c.is_null());
        Fmu(c, cb)
    }

    /// SetupExperiment from t = 0 without stop time, then initialization mode.
    pub fn enter_init(&self) {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.0, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(fmi2EnterInitializationMode(self.0), 0);
        }
    }

    pub fn exit_init(&self) -> c_int {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2ExitInitializationMode(self.0) }
    }

    /// [`Fmu::enter_init`] then exitInitializationMode.
    pub fn init(&self) -> c_int {
        self.enter_init();
        self.exit_init()
    }

    pub fn set(&self, vr: u32, x: f64) -> c_int {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SetReal(self.0, &vr, 1, &x) }
    }

    pub fn real(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        assert_eq!(unsafe { fmi2GetReal(self.0, &vr, 1, &mut x) }, 0);
        x
    }

    pub fn int(&self, vr: u32) -> i32 {
        let mut x = -1;
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        assert_eq!(unsafe { fmi2GetInteger(self.0, &vr, 1, &mut x) }, 0);
        x
    }

    pub fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2DoStep(self.0, t, h, 1) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2FreeInstance(self.0) };
    }
}
