cmake_minimum_required(VERSION 3.16)

# The version lives in include/mvfit/version.h (one source of truth).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/mvfit/version.h" _mvfit_version_lines
     REGEX "^#define MVFIT_VERSION_(MAJOR|MINOR|PATCH) [0-9]+")
foreach(_line ${_mvfit_version_lines})
  string(REGEX REPLACE "^#define MVFIT_VERSION_([A-Z]+) ([0-9]+).*" "\\1;\\2" _pair "${_line}")
  list(GET _pair 0 _k)
  list(GET _pair 1 _v)
  set(MVFIT_VERSION_${_k} ${_v})
endforeach()

project(mvfit
  VERSION ${MVFIT_VERSION_MAJOR}.${MVFIT_VERSION_MINOR}.${MVFIT_VERSION_PATCH}
  DESCRIPTION "Multi-view human body model fitting"
  LANGUAGES C CXX)

option(MVFIT_BUILD_TESTS "Build the test suites" ON)
option(MVFIT_BUILD_CLI "Build the mvfit command-line tool" ON)
option(MVFIT_BUILD_BENCH "Build the benchmarks" ON)
option(MVFIT_BUILD_BINDINGS_TESTS "Test the Rust and C# bindings (needs cargo, mcs, mono)" ON)
option(MVFIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

include(GNUInstallDirs)

if(MVFIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra)

# ---- dependencies (all from Debian) ----
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 REQUIRED)
# Debian's libzip CMake config references the zip tools binaries; use pkg-config.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
# SuiteSparse CHOLMOD: only the tests and benchmarks compare the take
# refinement's factorization with it; libmvfit does not link it (Debian's
# libcholmod holds GPL-2.0 modules; THIRD-PARTY.md).
if(MVFIT_BUILD_TESTS OR MVFIT_BUILD_BENCH)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  add_library(mvfit_cholmod INTERFACE)
  target_include_directories(mvfit_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(mvfit_cholmod INTERFACE ${CHOLMOD_LIBRARY})
endif()
# OpenBLAS, its single-threaded build (libopenblas-serial-dev), for the take
# refinement's dense block products (src/core/take/blas.hpp): the refinement
# runs its own threads, and a threaded BLAS under them would oversubscribe the
# cores. Linked by its path, with that directory in the run path, so the serial
# build is the one loaded whichever variant the system's alternatives choose.
find_library(OPENBLAS_SERIAL_LIBRARY openblas
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-serial NO_DEFAULT_PATH)
if(NOT OPENBLAS_SERIAL_LIBRARY)
  message(FATAL_ERROR "OpenBLAS (serial) not found: apt-get install libopenblas-serial-dev "
                      "(scripts/install-deps installs every package mvfit needs)")
endif()
get_filename_component(OPENBLAS_SERIAL_DIR "${OPENBLAS_SERIAL_LIBRARY}" DIRECTORY)
add_library(mvfit_openblas INTERFACE)
target_link_libraries(mvfit_openblas INTERFACE ${OPENBLAS_SERIAL_LIBRARY})

# ---- internal areas ----
# Each area is a static (PIC) library of the .cpp files under its folders, so that
# test suites can link one area's C++ directly, and libmvfit.so links them all.
# Data flows one way: io -> core -> capi -> (cli, bindings).
function(mvfit_area name)
  cmake_parse_arguments(A "" "" "DIRS;DEPS" ${ARGN})
  set(_srcs)
  foreach(_d ${A_DIRS})
    file(GLOB_RECURSE _s CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${_d}/*.cpp")
    list(APPEND _srcs ${_s})
  endforeach()
  if(NOT _srcs)  # an area not written yet still links
    set(_srcs "${PROJECT_BINARY_DIR}/empty_${name}.cpp")
    file(WRITE "${_srcs}" "// area ${name} has no sources yet\n")
  endif()
  add_library(mvfit_${name} STATIC ${_srcs})
  target_include_directories(mvfit_${name} PUBLIC
    ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
  target_compile_definitions(mvfit_${name} PUBLIC MVFIT_BUILDING)
  target_link_libraries(mvfit_${name} PUBLIC ${A_DEPS})
endfunction()

mvfit_area(base   DIRS src/core/common DEPS Eigen3::Eigen Threads::Threads)
mvfit_area(model  DIRS src/core/model src/io/npz src/io/pkl
                  DEPS mvfit_base PkgConfig::LIBZIP ZLIB::ZLIB)
# The embedded default body (src/io/npz/default_model_data.cpp): the committed .npz
# is assembled into the library with .incbin. Its sha256 is a compile definition,
# so a compiler cache never serves an object built from another version of the
# file, and a changed file re-runs the configure step that computes it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  message(FATAL_ERROR "mvfit embeds its default model with the GNU assembler's .incbin: "
                      "build with GCC or Clang (got ${CMAKE_CXX_COMPILER_ID})")
endif()
set(MVFIT_DEFAULT_MODEL_NPZ "${PROJECT_SOURCE_DIR}/data/makehuman/makehuman.npz")
file(SHA256 "${MVFIT_DEFAULT_MODEL_NPZ}" _mvfit_default_model_sha256)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${MVFIT_DEFAULT_MODEL_NPZ}")
set_source_files_properties("${PROJECT_SOURCE_DIR}/src/io/npz/default_model_data.cpp" PROPERTIES
  OBJECT_DEPENDS "${MVFIT_DEFAULT_MODEL_NPZ}"
  COMPILE_DEFINITIONS "MVFIT_DEFAULT_MODEL_NPZ=\"${MVFIT_DEFAULT_MODEL_NPZ}\";MVFIT_DEFAULT_MODEL_SHA256=\"${_mvfit_default_model_sha256}\"")
mvfit_area(camera DIRS src/core/camera src/core/triangulate src/core/layout
                       src/io/calib src/io/keypoints
                  DEPS mvfit_base nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                       yaml-cpp tinyxml2::tinyxml2)
mvfit_area(fit    DIRS src/core/fit
                  DEPS mvfit_model mvfit_camera PkgConfig::IPOPT)
mvfit_area(take   DIRS src/core/take
                  DEPS mvfit_fit mvfit_openblas)
# CHOLMOD for tests and benchmarks only (not in libmvfit: THIRD-PARTY.md).
if(TARGET mvfit_cholmod)
  mvfit_area(cholmod_factor DIRS src/core/cholmod
                    DEPS mvfit_take mvfit_cholmod)
endif()
mvfit_area(multi  DIRS src/core/multi
                  DEPS mvfit_take mvfit_fit mvfit_camera)
mvfit_area(offsets DIRS src/core/offsets src/io/offsets
                  DEPS mvfit_model mvfit_camera nlohmann_json::nlohmann_json)
mvfit_area(results DIRS src/io/results
                  DEPS mvfit_fit nlohmann_json::nlohmann_json PNG::PNG)

# ---- the shared library ----
file(GLOB_RECURSE MVFIT_CAPI_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/capi/*.cpp")
add_library(mvfit SHARED ${MVFIT_CAPI_SOURCES})
add_library(mvfit::mvfit ALIAS mvfit)
target_link_libraries(mvfit PRIVATE mvfit_results mvfit_multi mvfit_take mvfit_offsets mvfit_fit mvfit_camera mvfit_model mvfit_base)
target_include_directories(mvfit PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(mvfit PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(mvfit PRIVATE MVFIT_BUILDING)
# Only mvfit_* symbols leave the library (C++ template instantiations from
# libstdc++ would otherwise be exported despite -fvisibility=hidden).
target_link_options(mvfit PRIVATE
  "-Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/mvfit.map" "-Wl,--no-undefined")
set_target_properties(mvfit PROPERTIES
  INSTALL_RPATH "${OPENBLAS_SERIAL_DIR}"
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS "${PROJECT_SOURCE_DIR}/cmake/mvfit.map")

# ---- install: library, headers, pkg-config, CMake package ----
include(CMakePackageConfigHelpers)
install(TARGETS mvfit EXPORT mvfitTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/mvfit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT mvfitTargets NAMESPACE mvfit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mvfit)
configure_package_config_file(cmake/mvfitConfig.cmake.in
  "${PROJECT_BINARY_DIR}/mvfitConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mvfit)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/mvfitConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/mvfitConfig.cmake" "${PROJECT_BINARY_DIR}/mvfitConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mvfit)

# pkg-config: the private dependencies are what a static link would need.
set(MVFIT_PC_REQUIRES_PRIVATE "ipopt libzip zlib libpng yaml-cpp tinyxml2 tomlplusplus")
set(MVFIT_PC_LIBS_PRIVATE "-L${OPENBLAS_SERIAL_DIR} -lopenblas -lstdc++ -lm -lpthread")
# prefix is computed from the .pc file's own location so the install relocates
# (cmake --install --prefix DIR works after configuring with another prefix).
file(RELATIVE_PATH MVFIT_PC_RELPREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/$" "" MVFIT_PC_RELPREFIX "${MVFIT_PC_RELPREFIX}")
configure_file(pkgconfig/mvfit.pc.in "${PROJECT_BINARY_DIR}/mvfit.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/mvfit.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Adds every sub-folder of dir that has a CMakeLists.txt, in sorted order, so an
# area adds its suites or benchmarks without editing a shared list.
function(mvfit_add_subfolders dir)
  file(GLOB _subs LIST_DIRECTORIES true "${dir}/*")
  list(SORT _subs)
  foreach(_d ${_subs})
    if(IS_DIRECTORY "${_d}" AND EXISTS "${_d}/CMakeLists.txt")
      add_subdirectory("${_d}")
    endif()
  endforeach()
endfunction()

# ---- the command-line tool, benchmarks, tests ----
if(MVFIT_BUILD_CLI AND EXISTS "${PROJECT_SOURCE_DIR}/src/cli/CMakeLists.txt")
  add_subdirectory(src/cli)
endif()
if(MVFIT_BUILD_BENCH AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
if(MVFIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
