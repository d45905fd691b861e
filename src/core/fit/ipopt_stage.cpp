#include "core/fit/ipopt_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <mutex>

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>

#include "core/common/error.hpp"
#include "core/fit/dense_solver.hpp"

namespace mvfit::fit {

using Ipopt::Index;
using Ipopt::Number;

namespace {

class StageTnlp : public Ipopt::TNLP {
 public:
  explicit StageTnlp(StageEnergy& e) : e_(e) {}
  const StageSolveInput* in = nullptr;
  std::vector<double> x_final, zl_final, zu_final;
  const std::vector<double>* zl_start = nullptr;  // warm start multipliers (null: cold)
  const std::vector<double>* zu_start = nullptr;
  std::vector<double> hbuf;
  int iterations = 0;
  bool finalized = false;
  double eval_seconds = 0.0;
  struct Timer {
    double& acc;
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    ~Timer() { acc += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
  };

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = e_.n();
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    std::copy(in->lower.begin(), in->lower.begin() + n, x_l);
    std::copy(in->upper.begin(), in->upper.begin() + n, x_u);
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index m, bool init_lambda, Number*) override {
    if (init_lambda && m != 0) return false;  // there are no constraints (m = 0)
    if (init_z) {
      if (!zl_start || !zu_start || static_cast<Index>(zl_start->size()) != n) return false;
      std::copy(zl_start->begin(), zl_start->end(), z_l);
      std::copy(zu_start->begin(), zu_start->end(), z_u);
    }
    if (init_x) std::copy(in->x0.begin(), in->x0.begin() + n, x);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    Timer tm{eval_seconds};
    obj = e_.value(x);
    return std::isfinite(obj);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    Timer tm{eval_seconds};
    e_.gradient(x, g);
    for (Index i = 0; i < n; ++i)
      if (!std::isfinite(g[i])) return false;
    return true;
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override {
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool,
              Index nele, Index* irow, Index* jcol, Number* values) override {
    if (!values) {  // structure: dense lower triangle, row by row
      Index k = 0;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j) {
          irow[k] = i;
          jcol[k] = j;
          ++k;
        }
      return k == nele;
    }
    Timer tm{eval_seconds};
    hbuf.resize(static_cast<size_t>(n) * n);
    e_.hessian_lower(x, hbuf.data());
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j) values[k++] = obj_factor * hbuf[static_cast<size_t>(i) * n + j];
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_final.assign(x, x + n);
    zl_final.assign(z_l, z_l + n);
    zu_final.assign(z_u, z_u + n);
    iterations = ip_data ? ip_data->iter_count() : 0;
    finalized = true;
  }

 private:
  StageEnergy& e_;
};

// Debian's Ipopt links the sequential MUMPS, whose Fortran modules keep global
// state (DMUMPS_LOAD_INIT aborts when two solves overlap): every use of an
// Ipopt application that can reach MUMPS (solve, destruction) is serialized
// process-wide. The dense solver (the default) has no global state, so
// applications that use it run concurrently.
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

struct IpoptStage::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<StageTnlp> tnlp;
  bool solved_once = false;
  bool reuse = true;
  bool mumps = true;  // solves must hold ipopt_mutex()
  double warm_mu_init = 1e-6;
  std::vector<double> zl, zu;  // bound multipliers of the last usable solve
  int n = -1;
  std::unique_lock<std::mutex> lock_if_mumps() {
    return mumps ? std::unique_lock<std::mutex>(ipopt_mutex()) : std::unique_lock<std::mutex>();
  }
};

IpoptStage::IpoptStage(StageEnergy& energy, const FitOptions& o, int max_iter, double obj_scale)
    : impl_(std::make_unique<Impl>()), obj_scale_(obj_scale) {
  std::lock_guard<std::mutex> lock(ipopt_mutex());  // creation is rare: always serialized
  (void)ipopt_clock_now();  // keeps ipopt_clock.cpp (Ipopt's clocks) in every link
  impl_->reuse = o.reuse_solver;
  impl_->warm_mu_init = o.warm_mu_init;
  impl_->app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::OptionsList> opt = impl_->app->Options();
  opt->SetIntegerValue("print_level", o.print_level);
  opt->SetStringValue("sb", "yes");
  opt->SetIntegerValue("max_iter", max_iter);
  opt->SetNumericValue("tol", o.tol);
  opt->SetNumericValue("acceptable_tol", o.acceptable_tol);
  opt->SetIntegerValue("acceptable_iter", o.acceptable_iter);
  opt->SetNumericValue("max_cpu_time", o.max_cpu_time);
  opt->SetStringValue("honor_original_bounds", "yes");
  opt->SetStringValue("hessian_approximation", o.limited_memory ? "limited-memory" : "exact");
  opt->SetNumericValue("acceptable_obj_change_tol", o.acceptable_obj_change);
  opt->SetStringValue("mu_strategy", "adaptive");
  // Per-iteration cost (docs/BENCHMARKS.md, "Fitting speed"): the LOQO mu rule
  // needs no extra linear solves (the quality-function oracle does a golden
  // section of them), second-order corrections cannot help a problem without
  // constraints, and a fixed objective scale keeps warm and cold frames alike
  // (gradient-based scaling depends on the start point).
  opt->SetStringValue("mu_oracle", "loqo");
  // Warm starts (used when StageSolveInput::warm_multipliers): keep the start
  // point and multipliers where they are instead of pushing them inwards.
  opt->SetNumericValue("warm_start_bound_push", 1e-9);
  opt->SetNumericValue("warm_start_bound_frac", 1e-9);
  opt->SetNumericValue("warm_start_slack_bound_push", 1e-9);
  opt->SetNumericValue("warm_start_slack_bound_frac", 1e-9);
  opt->SetNumericValue("warm_start_mult_bound_push", 1e-9);
  opt->SetIntegerValue("max_soc", 0);
  opt->SetStringValue("nlp_scaling_method", "none");
  opt->SetNumericValue("obj_scaling_factor", obj_scale);
  if (o.print_level <= 0) opt->SetStringValue("print_timing_statistics", "no");
  if (o.dense_solver && install_dense_solver()) {  // dense_solver.hpp: why
    opt->SetStringValue("linear_solver", "ma27");
    opt->SetStringValue("linear_system_scaling", "none");
    opt->SetNumericValue("ma27_la_init_factor", 1.0);
    opt->SetNumericValue("ma27_liw_init_factor", 1.0);
  }
  for (const auto& kv : o.ipopt_extra) {
    char* end = nullptr;
    const double v = std::strtod(kv.second.c_str(), &end);
    const bool numeric = end && *end == '\0' && !kv.second.empty();
    bool ok;
    if (numeric && kv.second.find_first_of(".eE") == std::string::npos)
      ok = opt->SetIntegerValue(kv.first, static_cast<Index>(v));
    else if (numeric)
      ok = opt->SetNumericValue(kv.first, v);
    else
      ok = opt->SetStringValue(kv.first, kv.second);
    if (!ok) fail(Errc::inval, "Ipopt option " + kv.first + "=" + kv.second + " rejected");
  }
  if (impl_->app->Initialize() != Ipopt::Solve_Succeeded)
    fail(Errc::solver, "Ipopt failed to initialize");
  std::string solver;
  opt->GetStringValue("linear_solver", solver, "");
  impl_->mumps = solver != "ma27";
  impl_->tnlp = new StageTnlp(energy);
}

IpoptStage::~IpoptStage() {
  auto lock = impl_->lock_if_mumps();
  impl_->tnlp = nullptr;
  impl_->app = nullptr;
}

StageReport IpoptStage::solve(const StageSolveInput& in, std::vector<double>& x) {
  StageReport rep;
  rep.ran = true;
  const auto t0 = std::chrono::steady_clock::now();
  StageTnlp& t = *impl_->tnlp;
  t.in = &in;
  t.finalized = false;
  t.iterations = 0;
  t.eval_seconds = 0.0;
  Ipopt::ApplicationReturnStatus st;
  const int n = static_cast<int>(in.x0.size());
  const bool given = in.z_lower && in.z_upper && static_cast<int>(in.z_lower->size()) == n &&
                     static_cast<int>(in.z_upper->size()) == n;
  const bool warm = given || (in.warm_multipliers && static_cast<int>(impl_->zl.size()) == n);
  t.zl_start = given ? in.z_lower : warm ? &impl_->zl : nullptr;
  t.zu_start = given ? in.z_upper : warm ? &impl_->zu : nullptr;
  {  // options are read by every OptimizeTNLP
    Ipopt::SmartPtr<Ipopt::OptionsList> opt = impl_->app->Options();
    opt->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
    opt->SetNumericValue("mu_init", warm ? impl_->warm_mu_init : 0.1);
  }
  try {
    auto lock = impl_->lock_if_mumps();
    if (impl_->solved_once && impl_->reuse && n == impl_->n)
      st = impl_->app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(impl_->tnlp)));
    else
      st = impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(impl_->tnlp)));
  } catch (...) {
    st = Ipopt::Unrecoverable_Exception;
  }
  impl_->solved_once = true;
  impl_->n = n;
  rep.status = static_cast<int>(st);
  rep.status_name = ipopt_status_name(rep.status);
  rep.warm_multipliers = warm;
  if (t.finalized && rep.usable() && static_cast<int>(t.zl_final.size()) == n) {
    impl_->zl = t.zl_final;
    impl_->zu = t.zu_final;
  } else {
    impl_->zl.clear();
    impl_->zu.clear();
  }
  rep.iterations = t.iterations;
  rep.eval_seconds = t.eval_seconds;
  x = t.finalized && static_cast<int>(t.x_final.size()) == n ? t.x_final : in.x0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) x[i] = in.x0[i];
    x[i] = std::clamp(x[i], in.lower[i], in.upper[i]);  // bound_relax_factor slack
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

bool StageReport::usable() const {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Feasible_Point_Found:
    case Ipopt::Restoration_Failed:  // bounds only: the iterate is feasible
      return true;
    default:
      return !ran;
  }
}

std::string ipopt_status_name(int s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
    default: return "Unknown_Status";
  }
}

}  // namespace mvfit::fit
