/* Out-of-tree consumer built with nothing but `pkg-config --cflags --libs mvfit`:
 * loads the embedded default model and prints its counts. */
#include <stdio.h>

#include <mvfit/mvfit.h>

int main(void) {
  mvfit_model *model = NULL;
  if (mvfit_model_new_default(&model) != MVFIT_OK) {
    fprintf(stderr, "mvfit_model_new_default: %s\n", mvfit_error_last()->message);
    return 1;
  }
  printf("mvfit %s (pkg-config consumer)\n", mvfit_version_string());
  printf("vertices %d\nfaces %d\njoints %d\nbetas %d\nlandmarks %d\n",
         mvfit_model_num_vertices(model), mvfit_model_num_faces(model),
         mvfit_model_num_joints(model), mvfit_model_num_betas(model),
         mvfit_model_num_landmarks(model));
  mvfit_model_free(model);
  return 0;
}
