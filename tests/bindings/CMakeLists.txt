# The Rust and C# bindings, built and tested against this build tree's libmvfit.so.
# Everything they write goes under this binary dir (cargo target dir, C# assemblies).
if(NOT MVFIT_BUILD_BINDINGS_TESTS)
  mvfit_test_unavailable(bindings_rust "MVFIT_BUILD_BINDINGS_TESTS is OFF")
  mvfit_test_unavailable(bindings_csharp "MVFIT_BUILD_BINDINGS_TESTS is OFF")
  return()
endif()
if(MVFIT_SANITIZE)
  # mono and cargo's test binaries are not instrumented: an instrumented
  # libmvfit.so cannot be loaded into them ("ASan runtime does not come first").
  mvfit_test_unavailable(bindings_rust "MVFIT_SANITIZE: cargo's test binaries are not instrumented")
  mvfit_test_unavailable(bindings_csharp "MVFIT_SANITIZE: mono is not instrumented")
  return()
endif()

set(_lib_dir "$<TARGET_FILE_DIR:mvfit>")
# Skips of the shared-data tests go to a marker file; the wrapper turns one into
# ctest's "Skipped" (exit 77).
set(_skippable bash "${PROJECT_SOURCE_DIR}/tests/common/run_skippable.sh")
set(_ld_path "${_lib_dir}")
# The 52-joint SMPL-H-shaped model ctest's whole_body_hands fixture writes
# (tests/whole_body), for the bindings' whole-body tests.
set(_smplh "${PROJECT_BINARY_DIR}/tests/whole_body/smplh_hands.npz")
if(DEFINED ENV{LD_LIBRARY_PATH} AND NOT "$ENV{LD_LIBRARY_PATH}" STREQUAL "")
  string(APPEND _ld_path ":$ENV{LD_LIBRARY_PATH}")
endif()

# ---- Rust: cargo test over the workspace (mvfit-sys layout tests + mvfit tests) ----
# rustup installs cargo in ~/.cargo/bin, Debian in /usr/bin.
find_program(MVFIT_CARGO cargo HINTS "$ENV{HOME}/.cargo/bin")
if(MVFIT_CARGO)
  # bindgen needs libclang; point clang-sys at Debian's copy when it is there.
  find_library(MVFIT_LIBCLANG NAMES clang clang-14 libclang.so.1
    HINTS /usr/lib/llvm-14/lib /usr/lib/llvm-15/lib /usr/lib/llvm-13/lib)
  set(_clang_env)
  if(MVFIT_LIBCLANG)
    get_filename_component(_clang_dir "${MVFIT_LIBCLANG}" DIRECTORY)
    set(_clang_env "LIBCLANG_PATH=${_clang_dir}")
  endif()
  # One environment for every cargo invocation against the build tree.
  set(_cargo_env
      "CARGO_TARGET_DIR=${CMAKE_CURRENT_BINARY_DIR}/cargo"
      "CARGO_BUILD_JOBS=2"
      "MVFIT_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/include"
      "MVFIT_LIB_DIR=${_lib_dir}"
      "MVFIT_NO_PKG_CONFIG=1"
      "MVFIT_SHARED_DATA=${MVFIT_SHARED_DATA}"
      "MVFIT_TEST_SMPLH=${_smplh}"
      "LD_LIBRARY_PATH=${_ld_path}"
      ${_clang_env})
  # The working directory must be bindings/rust: cargo finds .cargo/config.toml
  # (offline, Debian's vendored registry) from the current directory.
  add_test(NAME bindings_rust
    COMMAND ${_skippable} "${CMAKE_CURRENT_BINARY_DIR}/rust_skipped.txt" ${CMAKE_COMMAND} -E env
      ${_cargo_env}
      ${MVFIT_CARGO} test --offline --workspace --all-targets
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}/bindings/rust")
  set_tests_properties(bindings_rust PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE SKIP_RETURN_CODE ${MVFIT_TEST_SKIPPED}
    FIXTURES_REQUIRED "whole_body_hands;whole_body_face")
  # The example, run as a user would (it fits a synthetic frame when fit.h is there).
  add_test(NAME bindings_rust_example
    COMMAND ${CMAKE_COMMAND} -E env
      ${_cargo_env}
      ${MVFIT_CARGO} run --offline -p mvfit --example quickstart
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}/bindings/rust")
  set_tests_properties(bindings_rust_example PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE
    DEPENDS bindings_rust)
else()
  mvfit_test_unavailable(bindings_rust "cargo not found (apt install cargo rustc)" DEPENDENCY)
endif()

# ---- C#: compile with Mono's mcs, run with mono ----
find_program(MVFIT_MCS mcs)
find_program(MVFIT_MONO mono)
if(MVFIT_MCS AND MVFIT_MONO)
  add_test(NAME bindings_csharp
    COMMAND ${_skippable} "${CMAKE_CURRENT_BINARY_DIR}/csharp_skipped.txt" ${CMAKE_COMMAND}
      "-DMCS=${MVFIT_MCS}" "-DMONO=${MVFIT_MONO}"
      "-DSRC=${PROJECT_SOURCE_DIR}/bindings/csharp"
      "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/csharp"
      "-DLIB=$<TARGET_FILE:mvfit>"
      "-DLD_PATH=${_ld_path}"
      "-DSHARED_DATA=${MVFIT_SHARED_DATA}"
      "-DSMPLH=${_smplh}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_csharp.cmake")
  set_tests_properties(bindings_csharp PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE ${MVFIT_TEST_SKIPPED}
    FIXTURES_REQUIRED "whole_body_hands;whole_body_face")
else()
  mvfit_test_unavailable(bindings_csharp "mcs/mono not found (apt install mono-mcs mono-runtime)" DEPENDENCY)
endif()
