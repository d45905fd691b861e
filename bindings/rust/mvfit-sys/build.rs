//! Generates the raw bindings with bindgen from include/mvfit/mvfit.h and tells
//! cargo where libmvfit is.
//!
//! Where the header and the library are found, first match wins:
//!  1. MVFIT_INCLUDE_DIR / MVFIT_LIB_DIR environment variables (each on its own);
//!  2. the `pkg-config` program (`pkg-config --cflags --libs mvfit`, honouring
//!     PKG_CONFIG_PATH), for an installed mvfit. The `pkg-config` crate is not
//!     packaged in Debian's /usr/share/cargo/registry, so the tool is run directly;
//!  3. the header of the source tree this crate lives in (../../../include) and the
//!     linker's default search path for the library.
//! MVFIT_NO_PKG_CONFIG=1 skips step 2.

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Found {
    include: Option<PathBuf>,
    lib: Option<PathBuf>,
}

/// Asks the pkg-config tool for mvfit's -I and -L directories.
fn from_pkg_config() -> Found {
    let mut found = Found { include: None, lib: None };
    if env::var_os("MVFIT_NO_PKG_CONFIG").is_some() {
        return found;
    }
    let out = match Command::new("pkg-config").args(["--cflags", "--libs", "mvfit"]).output() {
        Ok(o) if o.status.success() => o,
        _ => return found,
    };
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    for tok in text.split_whitespace() {
        if let Some(dir) = tok.strip_prefix("-I") {
            if found.include.is_none() && Path::new(dir).join("mvfit/mvfit.h").exists() {
                found.include = Some(PathBuf::from(dir));
            }
        } else if let Some(dir) = tok.strip_prefix("-L") {
            if found.lib.is_none() {
                found.lib = Some(PathBuf::from(dir));
            }
        }
    }
    found
}

fn main() {
    for var in [
        "MVFIT_INCLUDE_DIR",
        "MVFIT_LIB_DIR",
        "MVFIT_NO_PKG_CONFIG",
        "PKG_CONFIG_PATH",
        "LIBCLANG_PATH",
    ] {
        println!("cargo:rerun-if-env-changed={}", var);
    }

    let pc = from_pkg_config();
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    let source_tree_include = manifest.join("../../../include");

    let include = env::var_os("MVFIT_INCLUDE_DIR")
        .map(PathBuf::from)
        .or(pc.include)
        .or_else(|| {
            if source_tree_include.join("mvfit/mvfit.h").exists() {
                Some(source_tree_include.clone())
            } else {
                None
            }
        })
        .or_else(|| {
            ["/usr/local/include", "/usr/include"]
                .iter()
                .map(PathBuf::from)
                .find(|d| d.join("mvfit/mvfit.h").exists())
        })
        .unwrap_or_else(|| {
            panic!(
                "mvfit-sys: cannot find mvfit/mvfit.h; set MVFIT_INCLUDE_DIR to the folder \
                 that contains mvfit/ (or install mvfit so `pkg-config mvfit` finds it)"
            )
        });
    let header = include.join("mvfit/mvfit.h");
    if !header.exists() {
        panic!("mvfit-sys: {} does not exist (check MVFIT_INCLUDE_DIR)", header.display());
    }

    let lib = env::var_os("MVFIT_LIB_DIR").map(PathBuf::from).or(pc.lib);
    if let Some(dir) = &lib {
        println!("cargo:rustc-link-search=native={}", dir.display());
        println!("cargo:lib_dir={}", dir.display());
    }
    println!("cargo:rustc-link-lib=dylib=mvfit");
    println!("cargo:include={}", include.display());

    // Rebuild the bindings whenever a public header changes.
    if let Ok(entries) = std::fs::read_dir(include.join("mvfit")) {
        for e in entries.flatten() {
            println!("cargo:rerun-if-changed={}", e.path().display());
        }
    }

    let bindings = bindgen::Builder::default()
        .header(header.to_string_lossy())
        .clang_arg(format!("-I{}", include.display()))
        .clang_arg("-std=c11")
        .allowlist_function("mvfit_.*")
        .allowlist_type("mvfit_.*")
        .allowlist_var("MVFIT_.*")
        // Plain integer constants: the C enums are open (values may be added), and a
        // Rust enum holding an unknown discriminant would be undefined behaviour.
        .default_enum_style(bindgen::EnumVariation::Consts)
        .prepend_enum_name(false)
        .size_t_is_usize(true)
        .layout_tests(true)
        .derive_default(true)
        .derive_debug(true)
        .generate_comments(true)
        .generate()
        .expect("mvfit-sys: bindgen failed on mvfit/mvfit.h");

    let out = PathBuf::from(env::var("OUT_DIR").unwrap()).join("bindings.rs");
    bindings.write_to_file(&out).expect("mvfit-sys: cannot write bindings.rs");
}
