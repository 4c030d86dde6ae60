//! The C ABI of FMI 2.0 (2.0.4 headers) and FMI 3.0 (3.0.2 headers), written
//! once: the platform types, the status and enumeration constants, every
//! function's signature as a Rust function-pointer type named like the
//! header's typedef (`fmi2DoStepTYPE`), and the function names.
//!
//! The exporter checks each function it defines against these types at
//! compile time ([`assert_fmi2_common_exports!`] and friends), the importer
//! loads its symbols through [`Function`] (name and type from one place),
//! and the packaging checks that a binary exports every name of
//! [`fmi2::COMMON`], [`fmi2::CO_SIMULATION`] and all of FMI 3.0.
//!
//! Names follow the headers exactly (hence the non-Rust casing), so that a
//! grep for a C name finds its Rust definition. C enumerations are plain
//! `c_int` aliases with one constant per enumerator: a value returned by a
//! foreign binary can be out of range, which a Rust `enum` must never be.
//! Callback typedefs are `Option<fn>`: C allows them to be NULL.
#![allow(non_camel_case_types, non_upper_case_globals)]

use std::ffi::CStr;

pub mod fmi2;
pub mod fmi3;

/// One function of a standard's C API, as a marker type in
/// [`fmi2::symbol`] / [`fmi3::symbol`]: its C signature and its symbol name.
pub trait Function {
    /// The signature, e.g. [`fmi2::fmi2DoStepTYPE`].
    type Type: Copy;
    /// The exported symbol's name, NUL-terminated (what `dlsym` takes).
    const NAME: &'static CStr;
}

/// `name` (with its terminating NUL) as a C string, at compile time.
const fn c_name(name: &'static str) -> &'static CStr {
    match CStr::from_bytes_with_nul(name.as_bytes()) {
        Ok(c) => c,
        Err(_) => panic!("an FMI function name must end in one NUL and contain no other"),
    }
}

/// Declares a standard's functions, section by section, from one list:
/// each line is `name: nameTYPE = fn(args) -> ret;`, transcribed from the
/// header's `typedef ret nameTYPE(args);`. Emits the type aliases, one name
/// list per section, the [`Function`] markers in `symbol`, and one
/// exported macro per section that checks an exporter's definitions.
macro_rules! functions {
    ($std:ident;
     $( $(#[$sec_meta:meta])* $list:ident / $check:ident {
        $( $name:ident : $ty:ident = fn( $($arg:ident : $argty:ty),* ) $(-> $ret:ty)? ; )*
     } )*
    ) => {
        $($(
            #[doc = concat!("`", stringify!($ty), "`: the C signature of `", stringify!($name), "`.")]
            pub type $ty = unsafe extern "C" fn($($arg: $argty),*) $(-> $ret)?;
        )*)*

        $(
            $(#[$sec_meta])*
            pub const $list: &[&str] = &[$(stringify!($name)),*];
        )*

        /// One marker type per function (its [`Function`](crate::Function)
        /// type and name), for loading symbols by name with the right type.
        pub mod symbol {
            $($(
                #[doc = concat!("`", stringify!($name), "`.")]
                #[derive(Debug, Clone, Copy)]
                pub struct $name;
                impl $crate::Function for $name {
                    type Type = super::$ty;
                    const NAME: &'static ::std::ffi::CStr =
                        $crate::c_name(concat!(stringify!($name), "\0"));
                }
            )*)*
        }

        $(
            #[doc = concat!(
                "Checks at compile time that the calling module defines every function of `",
                stringify!($std), "::", stringify!($list),
                "` with the header's signature (`const _: nameTYPE = name;` for each)."
            )]
            #[macro_export]
            macro_rules! $check {
                () => {
                    $( const _: $crate::$std::$ty = $name; )*
                };
            }
        )*
    };
}
pub(crate) use functions;
