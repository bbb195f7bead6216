//! The four C symbols `osqp-rust-sys` expects from macOS, where its c2rust
//! translation was generated: its timer (`mach_absolute_time`,
//! `mach_timebase_info`) and two ctype helpers (`__tolower`, `__toupper`, used
//! to compare linear-solver names). Linux's libc has none of them, so we define
//! them here. The timer is a monotonic nanosecond clock (timebase 1/1), which is
//! what OSQP's `time_limit` and its setup/solve timings read.

use std::os::raw::{c_int, c_uint};
use std::sync::OnceLock;
use std::time::Instant;

#[repr(C)]
pub struct MachTimebaseInfo {
    numer: c_uint,
    denom: c_uint,
}

fn epoch() -> Instant {
    static EPOCH: OnceLock<Instant> = OnceLock::new();
    *EPOCH.get_or_init(Instant::now)
}

#[no_mangle]
pub extern "C" fn mach_absolute_time() -> u64 {
    epoch().elapsed().as_nanos() as u64
}

/// # Safety
/// `info` must be null or point to a writable `mach_timebase_info` struct.
#[no_mangle]
pub unsafe extern "C" fn mach_timebase_info(info: *mut MachTimebaseInfo) -> c_int {
    if let Some(info) = info.as_mut() {
        info.numer = 1;
        info.denom = 1;
    }
    0
}

#[no_mangle]
pub extern "C" fn __tolower(c: c_int) -> c_int {
    match u8::try_from(c) {
        Ok(b) => b.to_ascii_lowercase() as c_int,
        Err(_) => c,
    }
}

#[no_mangle]
pub extern "C" fn __toupper(c: c_int) -> c_int {
    match u8::try_from(c) {
        Ok(b) => b.to_ascii_uppercase() as c_int,
        Err(_) => c,
    }
}
