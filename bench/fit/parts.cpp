// bench_fit --parts: the pieces of one warm stage-2 solve, timed one by one.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <Eigen/Cholesky>

#include "common.hpp"
#include "core/fit/dense_solver.hpp"
#include "core/fit/fit_2d.hpp"
#include "core/fit/ipopt_stage.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/lm_presolve.hpp"
#include "core/fit/stage_energy.hpp"

namespace mvfit::bench_fit {
namespace {

// --parts: the pieces of one warm stage-2 solve at a fixed frame, each timed
// over many calls (median of 31 batches): far steadier on a shared machine
// than whole-frame timings, so code changes can be compared one by one.
template <class F>
double time_us(F&& f, int calls = 200) {
  std::vector<double> batches;
  for (int b = 0; b < 31; ++b) {
    const double t0 = cpu_now();
    for (int i = 0; i < calls; ++i) f();
    batches.push_back((cpu_now() - t0) / calls);
  }
  return 1e6 * median(batches);
}

}  // namespace

int run_parts(const Model& m, const fit::FitLayout& layout, const fit::FitOptions& base) {
  using namespace fit;
  // The frame: frame 39 of bench_fit's warm take (2 px noise, triangulated),
  // started from the fitter's result for frame 38, as in sequence mode.
  const std::vector<synth::Truth> seq = make_sequence(40);
  ModelKeypoints kp(m, layout, 10), kp_e(m, layout, 10);
  const Rig rig = synth::make_rig(4);
  Triangulator tri(rig);
  tri.set_options(triangulate_options(base));
  testing::TestRng rng(7);
  Fitter fitter(m, base);
  fitter.set_layout(layout);
  fitter.set_pose_prior(bench_prior());
  TriangulatedFrame frame;
  FitResult prev;
  for (int f = 0; f < 40; ++f) {
    const std::vector<double> obs = synth::project(rig, synth::truth_keypoints(kp, seq[f]), 2.0, rng);
    if (f < 39)
      prev = fit_2d(fitter, tri, obs.data(), layout.size());
    else
      frame = triangulate_frame(tri, obs.data(), layout.size());
  }
  StageEnergy e(kp_e);
  const PosePrior& prior = *bench_prior();
  std::vector<double> betas(10, 0.0);
  StageSetup s;
  s.kind = StageKind::keypoints;
  s.vars = StageVars{85, 0, 72, 82, 10};
  s.weights = base.stage2;
  s.target = &frame.points;
  s.conf = &frame.conf;
  s.prior = &prior;
  s.fixed_betas = betas.data();
  s.gn_damping = base.gn_damping;  // as the fitter sets it (StageSetup's own default is 1)
  e.setup(s);
  const JointLimits& lim = default_joint_limits();
  std::vector<double> lo(85, -1e20), hi(85, 1e20), x0(85, 0.0);
  for (int i = 0; i < 72; ++i) {
    lo[i] = lim.lower[i];
    hi[i] = lim.upper[i];
    x0[i] = std::clamp(prev.pose[i], lo[i], hi[i]);
  }
  for (int i = 0; i < 10; ++i) x0[72 + i] = std::clamp(prev.betas[i], -base.shape_bound, base.shape_bound);
  for (int i = 0; i < 3; ++i) x0[82 + i] = prev.trans[i];
  for (int i = 72; i < 82; ++i) {
    lo[i] = -base.shape_bound;
    hi[i] = base.shape_bound;
  }
  std::vector<double> x = x0, g(85), h(85 * 85);
  double sink = 0.0;
  int flip = 0;
  // Alternate two points so the energy's cache never answers.
  std::vector<double> x1 = x0;
  x1[10] += 1e-3;
  auto pick = [&]() -> const double* { return (++flip & 1) ? x0.data() : x1.data(); };
  std::printf("| part (stage 2, 85 variables, BODY_25) | us per call (median) |\n|---|---:|\n");
  std::printf("| value (kinematics, no Jacobian) | %.1f |\n", time_us([&] { sink += e.value(pick()); }));
  std::printf("| gradient (kinematics + Jacobian) | %.1f |\n", time_us([&] { e.gradient(pick(), g.data()); }));
  e.gradient(x0.data(), g.data());
  std::printf("| Hessian, lower triangle (J^T J + prior), Jacobian cached | %.1f |\n",
              time_us([&] { e.hessian_lower(x0.data(), h.data()); }));
  std::printf("| Hessian, full (mirrored) | %.1f |\n", time_us([&] { e.hessian(x0.data(), h.data()); }));
  Eigen::MatrixXd hm = Eigen::Map<Eigen::MatrixXd>(h.data(), 85, 85), a(85, 85);
  for (int i = 0; i < 85; ++i) hm(i, i) *= 1.0 + 1e-4;
  std::printf("| Cholesky 85 x 85 (unblocked) | %.1f |\n", time_us([&] {
                a = hm;
                sink += Eigen::internal::llt_inplace<double, Eigen::Lower>::unblocked(a);
              }));
  PresolveResult pre;
  std::printf("| LM pre-solve from the previous frame's fit | %.1f |\n", time_us([&] {
                pre = lm_presolve(e, x0, lo, hi, base.presolve_iter, base.presolve_tol);
              }, 5));
  std::printf("| (its iterations) | %d |\n", pre.iterations);
  IpoptStage ip(e, base, base.max_iter_stage2, 1e-3);
  StageReport rep;
  // Ipopt from a fully converged pre-solve: its fixed cost per solve.
  const PresolveResult conv = lm_presolve(e, x0, lo, hi, 500, 1e-12);
  for (const PresolveResult* p : {static_cast<const PresolveResult*>(&pre), &conv}) {
    StageSolveInput in;
    in.x0 = p->x;
    in.lower = lo;
    in.upper = hi;
    in.z_lower = &p->z_lower;
    in.z_upper = &p->z_upper;
    if (p == &conv && std::getenv("PARTS_PROFILE_IPOPT"))
      for (int i = 0; i < 3000; ++i) rep = ip.solve(in, x);  // for perf
    const long f0 = dense_solver_factorizations();
    rep = ip.solve(in, x);
    const long per_solve = dense_solver_factorizations() - f0;
    const double us = time_us([&] { rep = ip.solve(in, x); }, 5);
    std::printf("| Ipopt from the %s pre-solve's point (%d iterations, %ld factorizations) | %.1f |\n",
                p == &pre ? "default" : "fully converged", rep.iterations, per_solve, us);
  }
  // PARTS_ALT="name=value;...": the converged solve with these Ipopt options
  // too, timed alternately with the defaults in this process (A/B that the
  // machine's drift cannot bias).
  if (const char* alt = std::getenv("PARTS_ALT")) {
    FitOptions o2 = base;
    std::string spec = alt;
    for (size_t p0 = 0; p0 < spec.size();) {
      size_t p1 = spec.find(';', p0);
      if (p1 == std::string::npos) p1 = spec.size();
      const std::string kv = spec.substr(p0, p1 - p0);
      const size_t eq = kv.find('=');
      if (kv == "reuse")
        o2.reuse_solver = true;  // ReOptimizeTNLP
      else if (eq != std::string::npos)
        o2.ipopt_extra.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
      p0 = p1 + 1;
    }
    IpoptStage ip2(e, o2, base.max_iter_stage2, 1e-3);
    StageSolveInput in;
    in.x0 = conv.x;
    in.lower = lo;
    in.upper = hi;
    in.z_lower = &conv.z_lower;
    in.z_upper = &conv.z_upper;
    std::vector<double> ta, tb;
    StageReport ra, rb;
    for (int round = 0; round < 15; ++round) {
      ta.push_back(time_us([&] { ra = ip.solve(in, x); }, 3));
      tb.push_back(time_us([&] { rb = ip2.solve(in, x); }, 3));
    }
    std::printf("| A/B converged solve: defaults %.1f us (%d it), with %s %.1f us (%d it) |\n", median(ta),
                ra.iterations, alt, median(tb), rb.iterations);
  }
  if (std::getenv("PARTS_DIFF"))
    for (int i = 0; i < 85; ++i)
      if (std::abs(x[i] - pre.x[i]) > 0.01) std::printf("  var %d: %.3f -> %.3f\n", i, pre.x[i], x[i]);
  return sink == 12345.678 ? 1 : 0;
}


}  // namespace mvfit::bench_fit
