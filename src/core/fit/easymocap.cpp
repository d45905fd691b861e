#include "core/fit/easymocap.hpp"

#include "core/fit/rotation.hpp"

namespace mvfit::fit {

void rest_root(const Model& model, const double* betas, int num_betas, double out[3], const double* expression,
               int num_expression) {
  for (int c = 0; c < 3; ++c) {
    double v = model.j_template(0, c);
    for (int i = 0; i < num_betas && i < model.num_betas(); ++i) v += model.j_shapedirs(c, i) * betas[i];
    for (int i = 0; expression && i < num_expression && i < model.num_expression(); ++i)
      v += model.j_exprdirs(c, i) * expression[i];
    out[c] = v;
  }
}

void to_easymocap(const Model& model, const double* betas, int num_betas, const double* pose,
                  const double* trans, double rh[3], double th[3], const double* expression,
                  int num_expression) {
  double j0[3];
  rest_root(model, betas, num_betas, j0, expression, num_expression);
  const Eigen::Vector3d aa(pose[0], pose[1], pose[2]);
  const Eigen::Vector3d root(j0[0], j0[1], j0[2]);
  const Eigen::Vector3d t = Eigen::Vector3d(trans[0], trans[1], trans[2]) + root - rodrigues(aa) * root;
  for (int c = 0; c < 3; ++c) {
    rh[c] = pose[c];
    th[c] = t[c];
  }
}

void from_easymocap(const Model& model, const double* betas, int num_betas, const double* rh,
                    const double* th, double trans[3]) {
  double j0[3];
  rest_root(model, betas, num_betas, j0);
  const Eigen::Vector3d root(j0[0], j0[1], j0[2]);
  const Eigen::Vector3d g =
      Eigen::Vector3d(th[0], th[1], th[2]) - root + rodrigues(Eigen::Vector3d(rh[0], rh[1], rh[2])) * root;
  for (int c = 0; c < 3; ++c) trans[c] = g[c];
}

}  // namespace mvfit::fit
