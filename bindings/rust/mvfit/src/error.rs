//! Errors: the C API's pinned codes and the thread's last message, as a Rust error.

use std::ffi::CStr;
use std::fmt;

use mvfit_sys as sys;

/// The pinned error codes of `mvfit/common.h`. `Unknown` keeps any value a newer
/// library may return that this crate does not know yet.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorCode {
    InvalidArgument,
    OutOfMemory,
    Io,
    Format,
    Truncated,
    Missing,
    Shape,
    NonFinite,
    Tree,
    Weights,
    Version,
    BufferSize,
    NotFound,
    Degenerate,
    NoData,
    Solver,
    Units,
    Internal,
    Unknown(i32),
}

impl ErrorCode {
    /// Maps a raw (negative) C code to the enum.
    pub fn from_raw(code: i32) -> ErrorCode {
        use ErrorCode::*;
        match code {
            sys::MVFIT_EINVAL => InvalidArgument,
            sys::MVFIT_ENOMEM => OutOfMemory,
            sys::MVFIT_EIO => Io,
            sys::MVFIT_EFORMAT => Format,
            sys::MVFIT_ETRUNCATED => Truncated,
            sys::MVFIT_EMISSING => Missing,
            sys::MVFIT_ESHAPE => Shape,
            sys::MVFIT_ENONFINITE => NonFinite,
            sys::MVFIT_ETREE => Tree,
            sys::MVFIT_EWEIGHTS => Weights,
            sys::MVFIT_EVERSION => Version,
            sys::MVFIT_EBUFSIZE => BufferSize,
            sys::MVFIT_ENOTFOUND => NotFound,
            sys::MVFIT_EDEGENERATE => Degenerate,
            sys::MVFIT_ENODATA => NoData,
            sys::MVFIT_ESOLVER => Solver,
            sys::MVFIT_EUNITS => Units,
            sys::MVFIT_EINTERNAL => Internal,
            other => Unknown(other),
        }
    }

    /// The raw C value (`MVFIT_EIO` is -3, ...).
    pub fn raw(self) -> i32 {
        use ErrorCode::*;
        match self {
            InvalidArgument => sys::MVFIT_EINVAL,
            OutOfMemory => sys::MVFIT_ENOMEM,
            Io => sys::MVFIT_EIO,
            Format => sys::MVFIT_EFORMAT,
            Truncated => sys::MVFIT_ETRUNCATED,
            Missing => sys::MVFIT_EMISSING,
            Shape => sys::MVFIT_ESHAPE,
            NonFinite => sys::MVFIT_ENONFINITE,
            Tree => sys::MVFIT_ETREE,
            Weights => sys::MVFIT_EWEIGHTS,
            Version => sys::MVFIT_EVERSION,
            BufferSize => sys::MVFIT_EBUFSIZE,
            NotFound => sys::MVFIT_ENOTFOUND,
            Degenerate => sys::MVFIT_EDEGENERATE,
            NoData => sys::MVFIT_ENODATA,
            Solver => sys::MVFIT_ESOLVER,
            Units => sys::MVFIT_EUNITS,
            Internal => sys::MVFIT_EINTERNAL,
            Unknown(c) => c,
        }
    }

    /// The C symbolic name ("MVFIT_EIO"), from the library itself.
    pub fn name(self) -> &'static str {
        // SAFETY: mvfit_error_code_name returns static storage, never NULL.
        unsafe { CStr::from_ptr(sys::mvfit_error_code_name(self.raw())) }
            .to_str()
            .unwrap_or("MVFIT_EUNKNOWN")
    }
}

/// An mvfit failure: the code and the library's message (which names the C
/// function and what was wrong, e.g. "mvfit_model_load: cannot open 'x.npz'").
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    code: ErrorCode,
    message: String,
}

impl Error {
    /// Builds an error from the calling thread's `mvfit_error_last()`, right after a
    /// raw `sys` call returned the non-zero `rc` (for code that uses [`crate::sys`]
    /// directly). `rc` wins if the last error does not match it (a library bug).
    pub fn from_last(rc: i32) -> Error {
        // SAFETY: mvfit_error_last never returns NULL; the message is valid until the
        // next failing call on this thread, and we copy it right away.
        let (code, message) = unsafe {
            let e = &*sys::mvfit_error_last();
            let msg = CStr::from_ptr(e.message).to_string_lossy().into_owned();
            (e.code, msg)
        };
        if code == rc {
            Error { code: ErrorCode::from_raw(code), message }
        } else {
            Error {
                code: ErrorCode::from_raw(rc),
                message: format!("mvfit call failed with {} (no message recorded)", rc),
            }
        }
    }

    /// An error raised by the binding itself before calling into C (e.g. a slice
    /// of the wrong length or a string with an interior NUL).
    pub(crate) fn new(code: ErrorCode, message: impl Into<String>) -> Error {
        Error { code, message: message.into() }
    }

    pub fn code(&self) -> ErrorCode {
        self.code
    }

    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.message, self.code.name())
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// Turns a C return code into a Result.
pub(crate) fn check(rc: i32) -> Result<()> {
    if rc == 0 {
        Ok(())
    } else {
        Err(Error::from_last(rc))
    }
}
