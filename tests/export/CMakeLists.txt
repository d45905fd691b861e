# Export writers (mesh, glb, overlay) through the C API; the .glb is re-read with
# Debian's tinygltf shared library, an implementation independent of the writer's.
find_package(TinyGLTF QUIET)
if(TARGET TinyGLTF::TinyGLTF)
  mvfit_add_test(test_export SOURCES test_export.cpp LIBS TinyGLTF::TinyGLTF PNG::PNG Eigen3::Eigen TIMEOUT 120)
  target_include_directories(test_export PRIVATE /usr/include/stb)
  # The multi-person scene (mvfit_glb_scene_writer), played back as a viewer would.
  mvfit_add_test(test_glb_scene SOURCES test_glb_scene.cpp LIBS TinyGLTF::TinyGLTF Eigen3::Eigen TIMEOUT 120)
  target_include_directories(test_glb_scene PRIVATE /usr/include/stb ${PROJECT_SOURCE_DIR}/tests)
  # SMPL-X's expressions as morph targets, on tests/whole_body's face fixture.
  mvfit_add_test(test_glb_expression SOURCES test_glb_expression.cpp LIBS TinyGLTF::TinyGLTF Eigen3::Eigen
                 ARGS ${PROJECT_BINARY_DIR}/tests/whole_body TIMEOUT 120)
  target_include_directories(test_glb_expression PRIVATE /usr/include/stb ${PROJECT_SOURCE_DIR}/tests)
  set_tests_properties(test_glb_expression PROPERTIES FIXTURES_REQUIRED whole_body_face)
else()
  mvfit_test_unavailable(test_export "tinygltf not found (apt install libtinygltf-dev)" DEPENDENCY)
  mvfit_test_unavailable(test_glb_scene "tinygltf not found (apt install libtinygltf-dev)" DEPENDENCY)
  mvfit_test_unavailable(test_glb_expression "tinygltf not found (apt install libtinygltf-dev)" DEPENDENCY)
endif()
# The take writers (BVH, .trc, CSV) and virtual markers; files re-read by
# readers written for the tests (bvh_reader.hpp, trc_reader.hpp).
mvfit_add_test(test_export_take SOURCES test_export_take.cpp LIBS Eigen3::Eigen TIMEOUT 120)
# The streaming .glb writer: the same bytes as the one-shot call, nothing left
# behind on failure.
mvfit_add_test(test_glb_stream SOURCES test_glb_stream.cpp TIMEOUT 120)
