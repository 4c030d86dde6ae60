//! The DAQNavi 4 C ABI of `libbiodaq.so`, loaded at run time.
//!
//! The library exports one entry point, `AdxDaqNaviLibInitialize`, which
//! returns a `DaqNaviLib` table: version, revision and six arrays of function
//! pointers (Global, Base, Ai, Ao, Dio, Cntr). The C API of `bdaqctrl.h`
//! (`InstantAoCtrl_WriteAny`, `UdCounterCtrl_Read`, ... and the
//! `AdxInstantAoCtrlCreate` / `AdxUdCounterCtrlCreate` macros over
//! `DaqCtrlBase_Create(Scenario)`) is inline wrappers that call those arrays
//! by index. The indices and signatures below are the header's (DAQNavi
//! 4.0, `bdaqctrl.h`, C interface); each is named after the C function.

use std::ffi::c_void;
use std::path::Path;

use libloading::Library;

/// A DAQNavi object (control, channel or array) created by the library. Only
/// `Api` makes them, from the library's own pointers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Handle(*mut c_void);
type DaqFn = *const c_void;

/// `DaqNaviLib` of bdaqctrl.h.
#[repr(C)]
struct DaqNaviLib {
    version: i32,
    revision: i32,
    global: *const DaqFn,
    base: *const DaqFn,
    ai: *const DaqFn,
    ao: *const DaqFn,
    dio: *const DaqFn,
    cntr: *const DaqFn,
}

pub const MAX_DEVICE_DESC_LEN: usize = 64;

/// `DeviceInformation` of bdaqctrl.h (wchar_t is 32 bits on Linux).
#[repr(C)]
pub struct DeviceInformation {
    pub device_number: i32,
    pub device_mode: i32,
    pub module_index: i32,
    pub description: [libc::wchar_t; MAX_DEVICE_DESC_LEN],
}

impl DeviceInformation {
    /// A device chosen by its description string, e.g. "PCI-1784,BID#0",
    /// with DeviceNumber -1 as the C++ constructor from a description does.
    pub fn by_description(desc: &str, mode: i32) -> DeviceInformation {
        let mut description = [0 as libc::wchar_t; MAX_DEVICE_DESC_LEN];
        for (d, c) in description
            .iter_mut()
            .zip(desc.chars().take(MAX_DEVICE_DESC_LEN - 1))
        {
            *d = c as libc::wchar_t;
        }
        DeviceInformation {
            device_number: -1,
            device_mode: mode,
            module_index: 0,
            description,
        }
    }
}

// Enumerations (values as in bdaqctrl.h).
pub const MODE_WRITE: i32 = 1; // AccessMode::ModeWrite
pub const MODE_READ: i32 = 0; // AccessMode::ModeRead
pub const SCE_INSTANT_AO: i32 = 1 << 3; // Scenario::SceInstantAo
pub const SCE_INSTANT_DI: i32 = 1 << 5; // Scenario::SceInstantDi
pub const SCE_UD_COUNTER: i32 = 1 << 13; // Scenario::SceUdCounter
pub const V_NEG10_TO10: i32 = 1; // ValueRange::V_Neg10To10
pub const AB_PHASE_X4: i32 = 7; // CountingType::AbPhaseX4

/// `ErrorCode` of bdaqctrl.h.
pub const SUCCESS: u32 = 0;

/// The name of a DAQNavi `ErrorCode`.
pub fn error_name(code: u32) -> &'static str {
    match code {
        0x0000_0000 => "Success",
        0xA000_0000 => "WarningIntrNotAvailable",
        0xA000_0001 => "WarningParamOutOfRange",
        0xA000_0002 => "WarningPropValueOutOfRange",
        0xA000_0003 => "WarningPropValueNotSpted",
        0xA000_0004 => "WarningPropValueConflict",
        0xA000_0005 => "WarningVrgOfGroupNotSame",
        0xA000_0006 => "WarningPropPartialFailed",
        0xA000_0007 => "WarningFuncStopped",
        0xA000_0008 => "WarningFuncTimeout",
        0xA000_0009 => "WarningCacheOverflow",
        0xA000_000A => "WarningBurnout",
        0xA000_000B => "WarningRecordEnd",
        0xA000_000C => "WarningProfileNotValid",
        0xE000_0000 => "ErrorHandleNotValid",
        0xE000_0001 => "ErrorParamOutOfRange",
        0xE000_0002 => "ErrorParamNotSpted",
        0xE000_0003 => "ErrorParamFmtUnexpted",
        0xE000_0004 => "ErrorMemoryNotEnough",
        0xE000_0005 => "ErrorBufferIsNull",
        0xE000_0006 => "ErrorBufferTooSmall",
        0xE000_0007 => "ErrorDataLenExceedLimit",
        0xE000_0008 => "ErrorFuncNotSpted",
        0xE000_0009 => "ErrorEventNotSpted",
        0xE000_000A => "ErrorPropNotSpted",
        0xE000_000B => "ErrorPropReadOnly",
        0xE000_000C => "ErrorPropValueConflict",
        0xE000_000D => "ErrorPropValueOutOfRange",
        0xE000_000E => "ErrorPropValueNotSpted",
        0xE000_000F => "ErrorPrivilegeNotHeld",
        0xE000_0010 => "ErrorPrivilegeNotAvailable",
        0xE000_0011 => "ErrorDriverNotFound",
        0xE000_0012 => "ErrorDriverVerMismatch",
        0xE000_0013 => "ErrorDriverCountExceedLimit",
        0xE000_0014 => "ErrorDeviceNotOpened",
        0xE000_0015 => "ErrorDeviceNotExist",
        0xE000_0016 => "ErrorDeviceUnrecognized",
        0xE000_0017 => "ErrorConfigDataLost",
        0xE000_0018 => "ErrorFuncNotInited",
        0xE000_0019 => "ErrorFuncBusy",
        0xE000_001A => "ErrorIntrNotAvailable",
        0xE000_001B => "ErrorDmaNotAvailable",
        0xE000_001C => "ErrorDeviceIoTimeOut",
        0xE000_001D => "ErrorSignatureNotMatch",
        0xE000_001E => "ErrorFuncConflictWithBfdAi",
        0xE000_001F => "ErrorVrgNotAvailableInSeMode",
        0xE000_0020 => "ErrorVrgNotAvailableIn50ohmMode",
        0xE000_0021 => "ErrorCouplingNotAvailableIn50ohmMode",
        0xE000_0022 => "ErrorCouplingNotAvailableInIEPEMode",
        0xE000_0023 => "ErrorDeviceCommunicationFailed",
        0xE000_0024 => "ErrorFixNumberConflict",
        0xE000_0025 => "ErrorTrigSrcConflict",
        0xE000_0026 => "ErrorPropAllFailed",
        0xE000_FFFF => "ErrorUndefined",
        _ => "unknown ErrorCode",
    }
}

/// Warnings (0xA...) do not stop the operation; errors (0xE...) do.
pub fn is_error(code: u32) -> bool {
    code & 0xE000_0000 == 0xE000_0000
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DaqError {
    #[error("cannot load the DAQNavi library {path}: {reason}")]
    Load { path: String, reason: String },
    #[error(
        "{path} does not export AdxDaqNaviLibInitialize (not a DAQNavi 4 libbiodaq.so): {reason}"
    )]
    Symbol { path: String, reason: String },
    #[error("AdxDaqNaviLibInitialize returned no function table")]
    NoTable,
    #[error("the DAQNavi function table has no entry {table}[{index}] ({function})")]
    MissingEntry {
        table: &'static str,
        index: usize,
        function: &'static str,
    },
    #[error("{function} on {device}: {name} (0x{code:08X})")]
    Vendor {
        function: &'static str,
        device: String,
        code: u32,
        name: &'static str,
    },
    #[error("{function} on {device} returned no object")]
    NullObject {
        function: &'static str,
        device: String,
    },
}

/// The loaded library and its function table.
pub struct Api {
    table: *const DaqNaviLib,
    // Keeps the code the table points into mapped; dropped last.
    _lib: Library,
    pub version: i32,
    pub revision: i32,
}

// SAFETY: the table is immutable after initialisation and DAQNavi objects are
// used from the loop thread only; Api moves to that thread once.
unsafe impl Send for Api {}

macro_rules! entry {
    ($self:ident, $table:ident, $index:expr, $fname:literal, $sig:ty) => {{
        // SAFETY: the table pointer came from AdxDaqNaviLibInitialize and the
        // index and signature are those of bdaqctrl.h for $fname.
        let tbl = unsafe { (*$self.table).$table };
        let p = if tbl.is_null() {
            std::ptr::null()
        } else {
            // SAFETY: a non-null table of bdaqctrl.h has an entry at $index.
            unsafe { *tbl.add($index) }
        };
        if p.is_null() {
            return Err(DaqError::MissingEntry {
                table: stringify!($table),
                index: $index,
                function: $fname,
            });
        }
        // SAFETY: the entry is the function $fname, of signature $sig per bdaqctrl.h.
        unsafe { std::mem::transmute::<DaqFn, $sig>(p) }
    }};
}

impl Api {
    /// Loads `path` and initialises the function table.
    pub fn load(path: &Path) -> Result<Api, DaqError> {
        let shown = path.display().to_string();
        // SAFETY: loading a shared library runs its initialisers; the path is
        // the operator's configured vendor library.
        let lib = unsafe { Library::new(path) }.map_err(|e| DaqError::Load {
            path: shown.clone(),
            reason: e.to_string(),
        })?;
        type Init = unsafe extern "C" fn() -> *const DaqNaviLib;
        // SAFETY: the symbol's signature is bdaqctrl.h's.
        let init: libloading::Symbol<Init> = unsafe { lib.get(b"AdxDaqNaviLibInitialize\0") }
            .map_err(|e| DaqError::Symbol {
                path: shown.clone(),
                reason: e.to_string(),
            })?;
        // SAFETY: a no-argument initialiser returning a static table.
        let table = unsafe { init() };
        if table.is_null() {
            return Err(DaqError::NoTable);
        }
        // SAFETY: non-null table from the library.
        let (version, revision) = unsafe { ((*table).version, (*table).revision) };
        Ok(Api {
            table,
            _lib: lib,
            version,
            revision,
        })
    }

    fn check(code: u32, function: &'static str, device: &str) -> Result<(), DaqError> {
        if is_error(code) {
            Err(DaqError::Vendor {
                function,
                device: device.to_string(),
                code,
                name: error_name(code),
            })
        } else {
            Ok(())
        }
    }

    /// `DaqCtrlBase_Create(Scenario)`: Base\[91\].
    pub fn create(&self, scenario: i32, device: &str) -> Result<Handle, DaqError> {
        let f = entry!(
            self,
            base,
            91,
            "DaqCtrlBase_Create",
            unsafe extern "C" fn(i32) -> *mut c_void
        );
        // SAFETY: bdaqctrl.h signature.
        let h = unsafe { f(scenario) };
        if h.is_null() {
            return Err(DaqError::NullObject {
                function: "DaqCtrlBase_Create",
                device: device.into(),
            });
        }
        Ok(Handle(h))
    }

    /// `xxxCtrl_Dispose`: Base\[84\].
    pub fn dispose(&self, obj: Handle) -> Result<(), DaqError> {
        let f = entry!(
            self,
            base,
            84,
            "DaqCtrlBase_Dispose",
            unsafe extern "C" fn(*mut c_void)
        );
        // SAFETY: obj was created by `create` and is disposed once.
        unsafe { f(obj.0) };
        Ok(())
    }

    /// `xxxCtrl_setSelectedDevice`: Base\[86\].
    pub fn select_device(&self, obj: Handle, description: &str, mode: i32) -> Result<(), DaqError> {
        let f = entry!(
            self,
            base,
            86,
            "setSelectedDevice",
            unsafe extern "C" fn(*mut c_void, *const DeviceInformation) -> u32
        );
        let info = DeviceInformation::by_description(description, mode);
        // SAFETY: info lives across the call.
        Self::check(unsafe { f(obj.0, &info) }, "setSelectedDevice", description)
    }

    /// `Array_getLength`: Base\[1\]; `Array_getItem`: Base\[2\].
    fn array_item(
        &self,
        arr: Handle,
        index: i32,
        device: &str,
        what: &'static str,
    ) -> Result<Handle, DaqError> {
        if arr.0.is_null() {
            return Err(DaqError::NullObject {
                function: what,
                device: device.into(),
            });
        }
        let len = entry!(
            self,
            base,
            1,
            "Array_getLength",
            unsafe extern "C" fn(*mut c_void) -> i32
        );
        let item = entry!(
            self,
            base,
            2,
            "Array_getItem",
            unsafe extern "C" fn(*mut c_void, i32) -> *mut c_void
        );
        // SAFETY: arr is a DAQNavi array from the same library.
        let n = unsafe { len(arr.0) };
        if index < 0 || index >= n {
            let code = 0xE000_0001;
            return Err(DaqError::Vendor {
                function: what,
                device: device.into(),
                code,
                name: error_name(code),
            });
        }
        // SAFETY: index checked against the array length.
        let h = unsafe { item(arr.0, index) };
        if h.is_null() {
            return Err(DaqError::NullObject {
                function: what,
                device: device.into(),
            });
        }
        Ok(Handle(h))
    }

    /// `InstantAoCtrl_getChannels` (Ao\[26\]) item `ch`, then
    /// `AoChannel_setValueRange` (Ao\[2\]).
    pub fn ao_set_value_range(
        &self,
        obj: Handle,
        ch: i32,
        range: i32,
        device: &str,
    ) -> Result<(), DaqError> {
        let chans = entry!(
            self,
            ao,
            26,
            "InstantAoCtrl_getChannels",
            unsafe extern "C" fn(*mut c_void) -> *mut c_void
        );
        let set = entry!(
            self,
            ao,
            2,
            "AoChannel_setValueRange",
            unsafe extern "C" fn(*mut c_void, i32) -> u32
        );
        // SAFETY: obj is an InstantAoCtrl.
        let arr = Handle(unsafe { chans(obj.0) });
        let channel = self.array_item(arr, ch, device, "InstantAoCtrl_getChannels")?;
        // SAFETY: channel is an AoChannel of obj.
        Self::check(
            unsafe { set(channel.0, range) },
            "AoChannel_setValueRange",
            device,
        )
    }

    /// `InstantAoCtrl_WriteAny` (Ao\[32\]) with scaled values (volts).
    pub fn ao_write(
        &self,
        obj: Handle,
        ch_start: i32,
        volts: &mut [f64],
        device: &str,
    ) -> Result<(), DaqError> {
        let f = entry!(
            self,
            ao,
            32,
            "InstantAoCtrl_WriteAny",
            unsafe extern "C" fn(*mut c_void, i32, i32, *mut c_void, *mut f64) -> u32
        );
        // SAFETY: volts holds chCount doubles; raw data is not used (NULL).
        let code = unsafe {
            f(
                obj.0,
                ch_start,
                volts.len() as i32,
                std::ptr::null_mut(),
                volts.as_mut_ptr(),
            )
        };
        Self::check(code, "InstantAoCtrl_WriteAny", device)
    }

    /// `UdCounterCtrl_setChannelStart` (Cntr\[36\]) and `setChannelCount` (Cntr\[38\]).
    pub fn ud_set_channels(
        &self,
        obj: Handle,
        start: i32,
        count: i32,
        device: &str,
    ) -> Result<(), DaqError> {
        let s = entry!(
            self,
            cntr,
            36,
            "UdCounterCtrl_setChannelStart",
            unsafe extern "C" fn(*mut c_void, i32) -> u32
        );
        let c = entry!(
            self,
            cntr,
            38,
            "UdCounterCtrl_setChannelCount",
            unsafe extern "C" fn(*mut c_void, i32) -> u32
        );
        Self::check(
            // SAFETY: obj is a UdCounterCtrl.
            unsafe { s(obj.0, start) },
            "UdCounterCtrl_setChannelStart",
            device,
        )?;
        // SAFETY: as above.
        Self::check(
            unsafe { c(obj.0, count) },
            "UdCounterCtrl_setChannelCount",
            device,
        )
    }

    /// `UdCounterCtrl_getChannels` (Cntr\[128\]) item `ch` (the device's
    /// channel number, as bdaqctrl.h's `UdCounterCtrl_getCHPtr` indexes it), then
    /// `UdChannel_setCountingType` (Cntr\[116\]).
    pub fn ud_set_counting_type(
        &self,
        obj: Handle,
        ch: i32,
        ty: i32,
        device: &str,
    ) -> Result<(), DaqError> {
        let chans = entry!(
            self,
            cntr,
            128,
            "UdCounterCtrl_getChannels",
            unsafe extern "C" fn(*mut c_void) -> *mut c_void
        );
        let set = entry!(
            self,
            cntr,
            116,
            "UdChannel_setCountingType",
            unsafe extern "C" fn(*mut c_void, i32) -> u32
        );
        // SAFETY: obj is a UdCounterCtrl.
        let arr = Handle(unsafe { chans(obj.0) });
        let channel = self.array_item(arr, ch, device, "UdCounterCtrl_getChannels")?;
        // SAFETY: channel is a UdChannel of obj.
        Self::check(
            unsafe { set(channel.0, ty) },
            "UdChannel_setCountingType",
            device,
        )
    }

    /// `UdCounterCtrl_ValueReset` (Cntr\[126\]).
    pub fn ud_value_reset(&self, obj: Handle, device: &str) -> Result<(), DaqError> {
        let f = entry!(
            self,
            cntr,
            126,
            "UdCounterCtrl_ValueReset",
            unsafe extern "C" fn(*mut c_void) -> u32
        );
        // SAFETY: obj is a UdCounterCtrl.
        Self::check(unsafe { f(obj.0) }, "UdCounterCtrl_ValueReset", device)
    }

    /// `UdCounterCtrl_setEnabled` (Cntr\[40\]).
    pub fn ud_set_enabled(&self, obj: Handle, enabled: bool, device: &str) -> Result<(), DaqError> {
        let f = entry!(
            self,
            cntr,
            40,
            "UdCounterCtrl_setEnabled",
            unsafe extern "C" fn(*mut c_void, i8) -> u32
        );
        // SAFETY: obj is a UdCounterCtrl.
        Self::check(
            unsafe { f(obj.0, i8::from(enabled)) },
            "UdCounterCtrl_setEnabled",
            device,
        )
    }

    /// `UdCounterCtrl_Read` (Cntr\[127\]): counts of the selected channels.
    pub fn ud_read(&self, obj: Handle, out: &mut [i32], device: &str) -> Result<(), DaqError> {
        let f = entry!(
            self,
            cntr,
            127,
            "UdCounterCtrl_Read",
            unsafe extern "C" fn(*mut c_void, i32, *mut i32) -> u32
        );
        // SAFETY: out holds `count` int32.
        Self::check(
            unsafe { f(obj.0, out.len() as i32, out.as_mut_ptr()) },
            "UdCounterCtrl_Read",
            device,
        )
    }

    /// `InstantDiCtrl_ReadBit` (Dio\[49\]).
    pub fn di_read_bit(
        &self,
        obj: Handle,
        port: i32,
        bit: i32,
        device: &str,
    ) -> Result<bool, DaqError> {
        let f = entry!(
            self,
            dio,
            49,
            "InstantDiCtrl_ReadBit",
            unsafe extern "C" fn(*mut c_void, i32, i32, *mut u8) -> u32
        );
        let mut v = 0u8;
        Self::check(
            // SAFETY: v outlives the call.
            unsafe { f(obj.0, port, bit, &mut v) },
            "InstantDiCtrl_ReadBit",
            device,
        )?;
        Ok(v != 0)
    }
}
