//! The ABI against the headers' facts: list sizes per interface, symbol
//! names, struct layouts, enumerator values.

use std::ffi::c_void;
use std::mem::{align_of, size_of};

use fmi_abi::{fmi2, fmi3, Function};

#[test]
fn function_lists_have_the_headers_sizes() {
    // fmi2FunctionTypes.h: 25 common, 10 Model Exchange, 9 Co-Simulation.
    assert_eq!(fmi2::COMMON.len(), 25);
    assert_eq!(fmi2::MODEL_EXCHANGE.len(), 10);
    assert_eq!(fmi2::CO_SIMULATION.len(), 9);
    // fmi3Functions.h: 75 functions in all.
    let fmi3 = fmi3::COMMON.len()
        + fmi3::MODEL_EXCHANGE.len()
        + fmi3::CO_SIMULATION.len()
        + fmi3::SCHEDULED_EXECUTION.len();
    assert_eq!(fmi3, 75);
    assert_eq!(fmi3::SCHEDULED_EXECUTION, ["fmi3ActivateModelPartition"]);
}

#[test]
fn symbol_markers_carry_the_exported_name() {
    assert_eq!(fmi2::symbol::fmi2DoStep::NAME.to_str(), Ok("fmi2DoStep"));
    assert_eq!(
        fmi3::symbol::fmi3InstantiateCoSimulation::NAME.to_bytes_with_nul(),
        b"fmi3InstantiateCoSimulation\0"
    );
    // The FMI 2.0 spelling of the state functions differs from FMI 3.0's.
    assert_eq!(
        fmi2::symbol::fmi2GetFMUstate::NAME.to_str(),
        Ok("fmi2GetFMUstate")
    );
    assert_eq!(
        fmi3::symbol::fmi3GetFMUState::NAME.to_str(),
        Ok("fmi3GetFMUState")
    );
}

#[test]
fn structs_have_the_c_layout() {
    // Five pointer-sized fields, in the header's order.
    let p = size_of::<*mut c_void>();
    assert_eq!(size_of::<fmi2::fmi2CallbackFunctions>(), 5 * p);
    assert_eq!(align_of::<fmi2::fmi2CallbackFunctions>(), p);
    // Five C ints then a double (8-aligned under #pragma pack(8)).
    assert_eq!(size_of::<fmi2::fmi2EventInfo>(), 32);
    // A NULL callback is `None`, as C allows.
    assert_eq!(size_of::<fmi3::fmi3LogMessageCallback>(), p);
}

#[test]
fn enumerators_are_numbered_as_in_the_headers() {
    assert_eq!(
        (fmi2::fmi2OK, fmi2::fmi2Fatal, fmi2::fmi2Pending),
        (0, 4, 5)
    );
    assert_eq!((fmi2::fmi2ModelExchange, fmi2::fmi2CoSimulation), (0, 1));
    assert_eq!((fmi2::fmi2DoStepStatus, fmi2::fmi2Terminated), (0, 3));
    assert_eq!((fmi3::fmi3OK, fmi3::fmi3Fatal), (0, 4));
    assert_eq!((fmi3::fmi3Independent, fmi3::fmi3Dependent), (0, 5));
    assert_eq!(fmi3::fmi3IntervalChanged, 2);
    assert_eq!(fmi2::fmi2TypesPlatform.to_str(), Ok("default"));
    assert_eq!(fmi3::fmi3Version.to_str(), Ok("3.0"));
}
