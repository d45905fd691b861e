# Tools built with the tests: render_model draws the mannequin (docs/mannequin*.png).
add_executable(render_model render_model.cpp)
target_link_libraries(render_model PRIVATE mvfit_model PNG::PNG)
target_include_directories(render_model PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# `cmake --build <dir> --target mannequin_pictures` regenerates the pictures in docs/.
add_custom_target(mannequin_pictures
  COMMAND render_model ${PROJECT_SOURCE_DIR}/docs/mannequin.png --big --cols 1 0 0@pose
  COMMAND render_model ${PROJECT_SOURCE_DIR}/docs/mannequin_shapes.png
          b1=-2 b1=2 b2=-2 b2=2 b3=-2 b3=2 b4=-2 b4=2 b5=-2 b5=2
          b6=-2 b6=2 b7=-2 b7=2 b8=-2 b8=2 b9=-2 b9=2 b10=-2 b10=2
  DEPENDS render_model
  COMMENT "Rendering the mannequin into docs/")
