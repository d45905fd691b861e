# 2D keypoint readers (OpenPose, EasyMocap, folders) and cross-view person
# selection: white-box suites on generated files and on the Pose2Sim demo, and
# the C API.
mvfit_add_test(test_keypoint_readers SOURCES test_keypoint_readers.cpp INTERNAL LIBS mvfit_camera)
mvfit_add_test(test_select_person SOURCES test_select_person.cpp INTERNAL LIBS mvfit_camera)
mvfit_add_test(test_keypoints_capi SOURCES test_keypoints_capi.c)
mvfit_add_test(test_keypoints_whole SOURCES test_keypoints_whole.cpp INTERNAL LIBS mvfit_camera)
