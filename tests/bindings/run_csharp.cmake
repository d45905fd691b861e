# Builds the C# binding, its tests and example with mcs into OUT and runs them with
# mono against the library LIB. Invoked by ctest (see CMakeLists.txt here).
foreach(v MCS MONO SRC OUT LIB LD_PATH)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_csharp.cmake: ${v} not set")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}")
  endif()
endfunction()

file(MAKE_DIRECTORY "${OUT}")
file(GLOB binding_sources "${SRC}/*.cs")
file(GLOB test_sources "${SRC}/tests/*.cs")
file(GLOB example_sources "${SRC}/examples/*.cs")

run(${MCS} -nologo -warnaserror+ -target:library -out:${OUT}/Mvfit.dll ${binding_sources})
run(${MCS} -nologo -warnaserror+ -out:${OUT}/MvfitTests.exe -r:${OUT}/Mvfit.dll ${test_sources})
run(${MCS} -nologo -warnaserror+ -out:${OUT}/Quickstart.exe -r:${OUT}/Mvfit.dll ${example_sources})

# DllImport("mvfit") -> libmvfit.so: put the build tree's library next to the
# assemblies (and on LD_LIBRARY_PATH) so mono resolves it without a system install.
file(CREATE_LINK "${LIB}" "${OUT}/libmvfit.so" SYMBOLIC)
configure_file("${SRC}/Mvfit.dll.config" "${OUT}/Mvfit.dll.config" COPYONLY)

set(ENV{MONO_PATH} "${OUT}")
if(DEFINED SHARED_DATA)
  set(ENV{MVFIT_SHARED_DATA} "${SHARED_DATA}")
endif()
if(DEFINED SMPLH)
  set(ENV{MVFIT_TEST_SMPLH} "${SMPLH}")
endif()
set(ENV{LD_LIBRARY_PATH} "${OUT}:${LD_PATH}")
run(${MONO} --debug "${OUT}/MvfitTests.exe")
run(${MONO} --debug "${OUT}/Quickstart.exe")
