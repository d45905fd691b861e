# Body model: forward LBS, Kinematics, Jacobians, and the numpy cross-check.
mvfit_add_test(test_forward SOURCES test_forward.cpp INTERNAL LIBS mvfit_model)
mvfit_add_test(test_jacobians SOURCES test_jacobians.cpp INTERNAL LIBS mvfit_model)
mvfit_add_test(test_kinematics_held SOURCES test_kinematics_held.cpp INTERNAL LIBS mvfit_model)

# numpy cross-check: the driver writes models and the library's outputs, then the
# independent smplx-style numpy implementation recomputes and compares (1e-5 m).
set(_xdir "${CMAKE_CURRENT_BINARY_DIR}/lbs_crosscheck")
file(MAKE_DIRECTORY "${_xdir}")
mvfit_add_test(lbs_crosscheck_driver SOURCES lbs_crosscheck_driver.cpp INTERNAL LIBS mvfit_model
               ARGS "${_xdir}")
set_tests_properties(lbs_crosscheck_driver PROPERTIES FIXTURES_SETUP lbs_crosscheck_files)
add_test(NAME lbs_crosscheck_numpy
         COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/lbs_reference.py "${_xdir}"
                 random_model random_model_onehot makehuman)
set_tests_properties(lbs_crosscheck_numpy PROPERTIES FIXTURES_REQUIRED lbs_crosscheck_files
                     TIMEOUT 300)

# Skinning quality under extreme poses (tests/common/extreme_poses.hpp).
mvfit_add_test(test_skinning SOURCES test_skinning.cpp INTERNAL LIBS mvfit_model TIMEOUT 300)
