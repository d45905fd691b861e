# End-to-end tests of the mvfit tool: runs the real binary on generated and real
# captures and on malformed inputs.
if(NOT TARGET mvfit-cli)
  mvfit_test_unavailable(test_cli "the mvfit tool is not built (MVFIT_BUILD_CLI is OFF)")
  mvfit_test_unavailable(test_cli_offsets "the mvfit tool is not built (MVFIT_BUILD_CLI is OFF)")
  mvfit_test_unavailable(test_cli_usage "the mvfit tool is not built (MVFIT_BUILD_CLI is OFF)")
  mvfit_test_unavailable(test_cli_multi "the mvfit tool is not built (MVFIT_BUILD_CLI is OFF)")
  mvfit_test_unavailable(test_cli_exports "the mvfit tool is not built (MVFIT_BUILD_CLI is OFF)")
  mvfit_test_unavailable(test_readme "the mvfit tool is not built (MVFIT_BUILD_CLI is OFF)")
  mvfit_test_unavailable(test_cli_convert "the mvfit tool is not built (MVFIT_BUILD_CLI is OFF)")
  mvfit_test_unavailable(test_cli_whole "the mvfit tool is not built (MVFIT_BUILD_CLI is OFF)")
  return()
endif()
find_package(TinyGLTF QUIET)
find_package(nlohmann_json 3 REQUIRED)
if(TARGET TinyGLTF::TinyGLTF)
  mvfit_add_test(test_cli SOURCES test_cli.cpp
    LIBS TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PNG::PNG
    ARGS $<TARGET_FILE:mvfit-cli> TIMEOUT 900)
  target_include_directories(test_cli PRIVATE /usr/include/stb)
  add_dependencies(test_cli mvfit-cli)
else()
  mvfit_test_unavailable(test_cli "tinygltf not found (apt install libtinygltf-dev)" DEPENDENCY)
endif()
mvfit_add_test(test_cli_offsets SOURCES test_cli_offsets.cpp LIBS nlohmann_json::nlohmann_json
  ARGS $<TARGET_FILE:mvfit-cli> TIMEOUT 600)
add_dependencies(test_cli_offsets mvfit-cli)
mvfit_add_test(test_cli_usage SOURCES test_cli_usage.cpp LIBS nlohmann_json::nlohmann_json
  ARGS $<TARGET_FILE:mvfit-cli> TIMEOUT 300)
add_dependencies(test_cli_usage mvfit-cli)
if(TARGET TinyGLTF::TinyGLTF)  # take.glb's scene is played back with Debian's tinygltf
  # take.glb goes through the Khronos glTF validator that tests/gltf installs
  # (its fixture); without node the test fails and says so, as tests/gltf's do.
  find_program(MVFIT_NODE NAMES node nodejs)  # MVFIT_NODE-NOTFOUND when absent
  mvfit_add_test(test_cli_multi SOURCES test_cli_multi.cpp
    LIBS TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PNG::PNG Eigen3::Eigen
    ARGS $<TARGET_FILE:mvfit-cli> ${MVFIT_NODE} ${PROJECT_BINARY_DIR}/tests/gltf/validator TIMEOUT 900)
  target_include_directories(test_cli_multi PRIVATE /usr/include/stb)
  add_dependencies(test_cli_multi mvfit-cli)
  set_tests_properties(test_cli_multi PROPERTIES FIXTURES_REQUIRED gltf_validator)
else()
  mvfit_test_unavailable(test_cli_multi "tinygltf not found (apt install libtinygltf-dev)" DEPENDENCY)
endif()
mvfit_add_test(test_cli_exports SOURCES test_cli_exports.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen
  ARGS $<TARGET_FILE:mvfit-cli> TIMEOUT 300)
add_dependencies(test_cli_exports mvfit-cli)
mvfit_add_test(test_readme SOURCES test_readme.cpp LIBS nlohmann_json::nlohmann_json
  ARGS $<TARGET_FILE:mvfit-cli> ${PROJECT_SOURCE_DIR} TIMEOUT 600)
add_dependencies(test_readme mvfit-cli)
# `model convert` on tests/pkl's pickles (its fixture writes them there).
mvfit_add_test(test_cli_convert SOURCES test_cli_convert.cpp LIBS nlohmann_json::nlohmann_json
  ARGS $<TARGET_FILE:mvfit-cli> ${PROJECT_BINARY_DIR}/tests/pkl/pickles TIMEOUT 300)
add_dependencies(test_cli_convert mvfit-cli)
set_tests_properties(test_cli_convert PROPERTIES FIXTURES_REQUIRED pkl_models)
# Models of other skeletons (SMPL-H, SMPL-X with fingers) through the tool; the
# models come from tests/whole_body's fixture.
mvfit_add_test(test_cli_whole SOURCES test_cli_whole.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen m
  ARGS $<TARGET_FILE:mvfit-cli> ${PROJECT_BINARY_DIR}/tests/whole_body TIMEOUT 300)
add_dependencies(test_cli_whole mvfit-cli)
set_tests_properties(test_cli_whole PROPERTIES FIXTURES_REQUIRED "whole_body_hands;whole_body_face")
# The report's bounded summaries, compiled from the tool's sources (white-box).
mvfit_add_test(test_cli_bounded
  SOURCES test_cli_bounded.cpp ${PROJECT_SOURCE_DIR}/src/cli/running_median.cpp ${PROJECT_SOURCE_DIR}/src/cli/svg_plot.cpp
  TIMEOUT 60)
target_include_directories(test_cli_bounded PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
# The writer thread of `mvfit fit` with the refinement (src/cli/ordered_writer),
# white-box: order, bound, errors, shutdown.
mvfit_add_test(test_cli_writer SOURCES test_cli_writer.cpp ${PROJECT_SOURCE_DIR}/src/cli/ordered_writer.cpp
  LIBS Threads::Threads TIMEOUT 60)
target_include_directories(test_cli_writer PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
# The progress bar: cleared on every way out of a run (white-box).
mvfit_add_test(test_cli_progress SOURCES test_cli_progress.cpp ${PROJECT_SOURCE_DIR}/src/cli/progress.cpp TIMEOUT 60)
target_include_directories(test_cli_progress PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
