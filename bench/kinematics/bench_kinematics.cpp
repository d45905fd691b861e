// Times Kinematics::evaluate (24 joints + 11 landmark vertices, 10 betas) with and
// without Jacobians, and the full-mesh forward() for reference. Prints the median
// over many batches of microseconds per call. Usage: bench_kinematics [batches]
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "common/random_model.hpp"
#include "core/model/kinematics.hpp"

using namespace mvfit;

namespace {

volatile double g_sink = 0;  // keeps the optimizer from dropping the work

// Thread CPU time, so time spent descheduled on a shared machine is not counted;
// short batches and the median discard batches disturbed by other processes.
double cpu_us() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

template <class F>
double median_us_per_call(F&& f, int batches, int calls) {
  std::vector<double> t;
  for (int c = 0; c < calls; ++c) f(c);  // warm-up
  for (int b = 0; b < batches; ++b) {
    const double t0 = cpu_us();
    for (int c = 0; c < calls; ++c) f(c);
    t.push_back((cpu_us() - t0) / calls);
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

void run(int num_vertices, double posedirs_scale, int batches) {
  testing::RandomModelOptions o;
  o.num_vertices = num_vertices;
  o.num_betas = 10;
  o.posedirs_scale = posedirs_scale;
  const Model m = testing::make_random_model(o);
  std::vector<int> ids;
  for (int i = 0; i < 11; ++i) ids.push_back((i * 7919) % num_vertices);
  Kinematics kin(m, ids, 10);
  PoseEval ev = kin.make_eval();
  testing::TestRng rng(3);
  const int nsets = 64;
  std::vector<double> poses(nsets * m.num_pose_params()), betas(nsets * 10), trans(nsets * 3);
  for (double& x : poses) x = rng.uniform(-1.0, 1.0);
  for (double& x : betas) x = rng.uniform(-2.0, 2.0);
  for (double& x : trans) x = rng.uniform(-1.0, 1.0);
  auto eval = [&](int c, bool jac) {
    const int s = c % nsets;
    kin.evaluate(&betas[10 * s], &poses[m.num_pose_params() * s], &trans[3 * s], jac, ev);
    g_sink = g_sink + ev.points(0, 0);
  };
  const double t_val = median_us_per_call([&](int c) { eval(c, false); }, batches, 500);
  const double t_jac = median_us_per_call([&](int c) { eval(c, true); }, batches, 500);
  std::vector<double> verts(3 * num_vertices), joints(3 * m.num_joints());
  const int fcalls = std::max(1, 200000 / num_vertices);
  const double t_fwd = median_us_per_call(
      [&](int c) {
        const int s = c % nsets;
        forward(m, &betas[10 * s], 10, &poses[m.num_pose_params() * s], &trans[3 * s], verts.data(),
                joints.data());
        g_sink = g_sink + verts[0];
      },
      std::max(5, batches / 4), fcalls);
  std::printf("N=%5d posedirs=%-4s | evaluate: %7.3f us values, %7.3f us with Jacobians"
              " | forward (full mesh): %9.1f us\n",
              num_vertices, posedirs_scale != 0 ? "yes" : "zero", t_val, t_jac, t_fwd);
}

}  // namespace

int main(int argc, char** argv) {
  const int batches = argc > 1 ? std::max(3, std::atoi(argv[1])) : 201;
  std::printf("Kinematics::evaluate: 24 joints + 11 vertices, 10 betas; median of %d batches\n",
              batches);
  run(240, 0.02, batches);
  run(6890, 0.02, batches);
  run(6890, 0.0, batches);
  return 0;
}
