//! Version queries and the process-wide log callback.

use std::ffi::CStr;
use std::os::raw::{c_char, c_int, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Arc, Mutex};

use mvfit_sys as sys;

use crate::error::{check, Result};

/// The loaded library's version (major, minor, patch).
pub fn version() -> (i32, i32, i32) {
    let (mut a, mut b, mut c) = (0, 0, 0);
    // SAFETY: plain out-parameters.
    unsafe { sys::mvfit_version_parts(&mut a, &mut b, &mut c) };
    (a, b, c)
}

/// The loaded library's version string ("0.1.0").
pub fn version_string() -> &'static str {
    // SAFETY: static storage, never NULL.
    unsafe { CStr::from_ptr(sys::mvfit_version_string()) }.to_str().unwrap_or("")
}

/// The version of the header these bindings were generated from; compare it with
/// `version()` to detect a library/binding mismatch.
pub const HEADER_VERSION: (u32, u32, u32) =
    (sys::MVFIT_VERSION_MAJOR, sys::MVFIT_VERSION_MINOR, sys::MVFIT_VERSION_PATCH);

/// Severity of a library log message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum LogLevel {
    Debug,
    Info,
    Warning,
    Error,
}

impl LogLevel {
    fn raw(self) -> c_int {
        match self {
            LogLevel::Debug => sys::MVFIT_LOG_DEBUG as c_int,
            LogLevel::Info => sys::MVFIT_LOG_INFO as c_int,
            LogLevel::Warning => sys::MVFIT_LOG_WARNING as c_int,
            LogLevel::Error => sys::MVFIT_LOG_ERROR as c_int,
        }
    }
    fn from_raw(v: c_int) -> LogLevel {
        // The C enum's underlying type is unsigned; compare as integers.
        if v == sys::MVFIT_LOG_DEBUG as c_int {
            LogLevel::Debug
        } else if v == sys::MVFIT_LOG_INFO as c_int {
            LogLevel::Info
        } else if v == sys::MVFIT_LOG_WARNING as c_int {
            LogLevel::Warning
        } else {
            LogLevel::Error
        }
    }
}

type LogFn = dyn Fn(LogLevel, &str) + Send + Sync;

// The installed Rust callback. The C side only ever sees the trampoline, so a
// callback can be replaced while another thread is inside the old one (it holds
// its own Arc clone).
static LOGGER: Mutex<Option<Arc<LogFn>>> = Mutex::new(None);

extern "C" fn trampoline(level: c_int, message: *const c_char, _payload: *mut c_void) {
    let f = match LOGGER.lock() {
        Ok(g) => g.clone(),
        Err(p) => p.into_inner().clone(),
    };
    if let Some(f) = f {
        if message.is_null() {
            return;
        }
        // SAFETY: the library passes a NUL-terminated UTF-8 message.
        let msg = unsafe { CStr::from_ptr(message) }.to_string_lossy();
        // A panic must not unwind into C.
        let _ = catch_unwind(AssertUnwindSafe(|| f(LogLevel::from_raw(level), &msg)));
    }
}

/// Routes the library's log messages at or above `min_level` to `f` (process-wide;
/// `f` may be called from any thread that calls into mvfit).
pub fn set_log_callback<F>(min_level: LogLevel, f: F) -> Result<()>
where
    F: Fn(LogLevel, &str) + Send + Sync + 'static,
{
    *LOGGER.lock().unwrap_or_else(|p| p.into_inner()) = Some(Arc::new(f));
    // SAFETY: the trampoline is 'static and ignores the payload.
    check(unsafe { sys::mvfit_log_set_callback(Some(trampoline), std::ptr::null_mut(), min_level.raw()) })
}

/// Restores the default logger (warnings and errors to stderr).
pub fn reset_log_callback() -> Result<()> {
    // SAFETY: NULL restores the library's default sink.
    let rc = unsafe { sys::mvfit_log_set_callback(None, std::ptr::null_mut(), sys::MVFIT_LOG_WARNING as c_int) };
    *LOGGER.lock().unwrap_or_else(|p| p.into_inner()) = None;
    check(rc)
}
