//! Small conversions shared by the wrappers: strings and paths to C, C strings back.

use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::path::Path;

use crate::error::{Error, ErrorCode, Result};

/// A NUL-terminated copy of `s`; an interior NUL is an InvalidArgument error.
pub(crate) fn cstring(s: &str, what: &str) -> Result<CString> {
    CString::new(s).map_err(|_| Error::new(ErrorCode::InvalidArgument, format!("{} contains a NUL byte", what)))
}

/// A path as the C API takes it (bytes on Unix, UTF-8 elsewhere).
pub(crate) fn cpath(path: &Path) -> Result<CString> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        CString::new(path.as_os_str().as_bytes())
            .map_err(|_| Error::new(ErrorCode::InvalidArgument, "path contains a NUL byte"))
    }
    #[cfg(not(unix))]
    {
        let s = path
            .to_str()
            .ok_or_else(|| Error::new(ErrorCode::InvalidArgument, "path is not valid UTF-8"))?;
        cstring(s, "path")
    }
}

/// Borrows a library-owned C string as &str (lossy only if the library broke its
/// UTF-8 promise, which would then show as U+FFFD rather than as UB).
///
/// # Safety
/// `p` must be NULL or point to a NUL-terminated string that outlives 'a.
pub(crate) unsafe fn borrowed_str<'a>(p: *const c_char) -> &'a str {
    if p.is_null() {
        return "";
    }
    let c = CStr::from_ptr(p);
    match c.to_str() {
        Ok(s) => s,
        Err(_) => "\u{fffd}",
    }
}

/// Checks that a caller slice has exactly `want` elements.
pub(crate) fn check_len(got: usize, want: usize, what: &str) -> Result<()> {
    if got == want {
        Ok(())
    } else {
        Err(Error::new(ErrorCode::Shape, format!("{} has {} elements, expected {}", what, got, want)))
    }
}
