# Every .glb mvfit writes must pass the Khronos glTF validator with 0 errors and 0
# warnings. The validator is the npm package gltf-validator at the version pinned
# in package-lock.json, installed by `npm ci` into the build tree (a fixture; it
# needs the npm registry the first time). node and npm come from Debian
# (scripts/install-deps); without them the tests fail and say so.
find_program(MVFIT_NODE NAMES node nodejs)
find_program(MVFIT_NPM NAMES npm)
set(_vdir "${CMAKE_CURRENT_BINARY_DIR}/validator")
add_executable(write_glbs write_glbs.c)
target_link_libraries(write_glbs PRIVATE mvfit m)

if(NOT MVFIT_NODE OR NOT MVFIT_NPM)
  message(WARNING "node/npm not found: the glTF validator tests will FAIL (install nodejs and npm, "
                  "e.g. scripts/install-deps)")
  add_test(NAME gltf_validator COMMAND ${CMAKE_COMMAND} -E echo
           "gltf_validator: node and npm are required (apt install nodejs npm); failing")
  set_tests_properties(gltf_validator PROPERTIES WILL_FAIL TRUE)  # the echo "passes": fail it
  return()
endif()

configure_file(package.json "${_vdir}/package.json" COPYONLY)
configure_file(package-lock.json "${_vdir}/package-lock.json" COPYONLY)
configure_file(validate.js "${_vdir}/validate.js" COPYONLY)
add_test(NAME gltf_validator_install
         COMMAND ${MVFIT_NPM} ci --no-audit --no-fund --loglevel=error
         WORKING_DIRECTORY "${_vdir}")
set_tests_properties(gltf_validator_install PROPERTIES FIXTURES_SETUP gltf_validator TIMEOUT 300)

set(_cli "")
if(TARGET mvfit-cli)
  set(_cli "$<TARGET_FILE:mvfit-cli>")
endif()
add_test(NAME gltf_validator
  COMMAND ${CMAKE_COMMAND} -DNODE=${MVFIT_NODE} -DVALIDATOR_DIR=${_vdir}
          -DWRITER=$<TARGET_FILE:write_glbs> -DCLI=${_cli}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/glbs -DSCRIPT=${_vdir}/validate.js
          -DHANDS_MODEL=${PROJECT_BINARY_DIR}/tests/whole_body/smplh_hands.npz
          -DFACE_MODEL=${PROJECT_BINARY_DIR}/tests/whole_body/smplx_face.npz
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_validator.cmake)
# The SMPL-H with fingers and the SMPL-X with a face come from tests/whole_body's fixtures.
set_tests_properties(gltf_validator PROPERTIES FIXTURES_REQUIRED "gltf_validator;whole_body_hands;whole_body_face"
                     TIMEOUT 600)
