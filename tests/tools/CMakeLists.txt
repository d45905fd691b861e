# Tools built with the tests: render_model draws body models (docs/model*.png).
add_executable(render_model render_model.cpp)
target_link_libraries(render_model PRIVATE mvfit_model PNG::PNG)
target_include_directories(render_model PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# `cmake --build <dir> --target model_pictures` regenerates the pictures in docs/:
# model.png (shapes, then the skinning test's extreme poses, front and side) and
# model_shapes.png (each shape direction at -2 and +2 sigma).
set(_poses "arms overhead:0@arms-overhead" "hands behind back:0@hands-behind-back"
    "hands on hips:0@hands-on-hips,-collar-back" "shrug:0@shrug,-arms-down" "hug:0@hug"
    "deep squat:0@deep-squat" "twisted torso:0@twisted-torso" "full flexion:0@full-flexion"
    "high kick:0@high-kick" "tall, squat:b1=2@deep-squat" "heavy, kick:b4=-2@high-kick")
add_custom_target(model_pictures
  COMMAND render_model ${PROJECT_SOURCE_DIR}/docs/model.png --cols 6
          "mean body:0" "b1 -2 (short):b1=-2" "b1 +2 (tall):b1=2" "b2 -2:b2=-2" "b2 +2:b2=2"
          "b4 -2 (heavier):b4=-2" "b4 +2 (slimmer):b4=2" ${_poses}
  COMMAND render_model ${PROJECT_SOURCE_DIR}/docs/model_shapes.png --cols 10 --scale 90
          b1=-2 b1=2 b2=-2 b2=2 b3=-2 b3=2 b4=-2 b4=2 b5=-2 b5=2
          b6=-2 b6=2 b7=-2 b7=2 b8=-2 b8=2 b9=-2 b9=2 b10=-2 b10=2
  DEPENDS render_model
  COMMENT "Rendering the default body into docs/" VERBATIM)
