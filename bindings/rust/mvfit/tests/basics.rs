//! Version, error model and logging through the safe API.

use std::ptr;

use mvfit::{sys, Error, ErrorCode};

#[test]
fn runtime_version_matches_header() {
    let (a, b, c) = mvfit::version();
    let (ha, hb, hc) = mvfit::HEADER_VERSION;
    assert_eq!((a as u32, b as u32, c as u32), (ha, hb, hc));
    assert_eq!(mvfit::version_string(), format!("{}.{}.{}", a, b, c));
}

#[test]
fn code_names_come_from_the_library() {
    assert_eq!(ErrorCode::Io.name(), "MVFIT_EIO");
    assert_eq!(ErrorCode::BufferSize.name(), "MVFIT_EBUFSIZE");
    assert_eq!(ErrorCode::Internal.raw(), -100);
    assert_eq!(ErrorCode::from_raw(-13), ErrorCode::NotFound);
    assert_eq!(ErrorCode::from_raw(-55), ErrorCode::Unknown(-55));
    assert_eq!(ErrorCode::Unknown(-55).name(), "MVFIT_EUNKNOWN");
    for raw in [-1, -2, -3, -4, -5, -6, -7, -8, -9, -10, -11, -12, -13, -14, -15, -16, -17, -100] {
        assert_eq!(ErrorCode::from_raw(raw).raw(), raw);
    }
}

#[test]
fn raw_failure_becomes_error_with_code_and_message() {
    // min_level 99 is not a log level: the library must refuse it.
    let rc = unsafe { sys::mvfit_log_set_callback(None, ptr::null_mut(), 99) };
    assert_eq!(rc, sys::MVFIT_EINVAL);
    let e = Error::from_last(rc);
    assert_eq!(e.code(), ErrorCode::InvalidArgument);
    assert!(e.message().contains("mvfit_log_set_callback"), "{}", e.message());
    assert!(e.message().contains("min_level"), "{}", e.message());
    assert!(e.to_string().ends_with("(MVFIT_EINVAL)"));
}

#[test]
fn errors_are_per_thread() {
    let rc = unsafe { sys::mvfit_log_set_callback(None, ptr::null_mut(), 99) };
    assert_ne!(rc, 0);
    let other = std::thread::spawn(|| unsafe { (*sys::mvfit_error_last()).code }).join().unwrap();
    assert_eq!(other, sys::MVFIT_OK);
    assert_eq!(unsafe { (*sys::mvfit_error_last()).code }, sys::MVFIT_EINVAL);
}
