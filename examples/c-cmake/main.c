/* Out-of-tree consumer built with CMake's find_package(mvfit): loads the
 * embedded default model and prints its counts. */
#include <stdio.h>

#include <mvfit/mvfit.h>

int main(void) {
  mvfit_model *model = NULL;
  if (mvfit_model_new_default(&model) != MVFIT_OK) {
    fprintf(stderr, "mvfit_model_new_default: %s\n", mvfit_error_last()->message);
    return 1;
  }
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  if (mvfit_model_get_info(model, &info) != MVFIT_OK) {
    fprintf(stderr, "mvfit_model_get_info: %s\n", mvfit_error_last()->message);
    mvfit_model_free(model);
    return 1;
  }
  printf("mvfit %s (CMake consumer)\n", mvfit_version_string());
  printf("vertices %d\nfaces %d\njoints %d\nbetas %d\nlandmarks %d\n", info.num_vertices,
         info.num_faces, info.num_joints, info.num_betas, info.num_landmarks);
  mvfit_model_free(model);
  return 0;
}
