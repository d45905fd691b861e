// Ipopt's clocks, replaced for speed.
//
// Ipopt 3.11 times each of its internal tasks (evaluations, linear solves, the
// line search, ...) with Ipopt::CpuTime() and Ipopt::SysTime(), which both call
// getrusage(): several hundred system calls per iteration. Where system calls
// are expensive (virtual machines), that was ~30 % of a fitting iteration
// (docs/BENCHMARKS.md, "Fitting speed"). Ipopt calls these functions through
// its PLT, so the definitions below, exported by libmvfit.so (cmake/mvfit.map)
// or linked into an executable, take precedence over libipopt's own (ELF
// symbol interposition). They read the monotonic clock, which the vDSO serves
// without a system call.
//
// Consequence, process-wide: Ipopt's max_cpu_time and its "CPU secs" timing
// statistics count wall-clock seconds, and its system time reads 0. Where the
// platform does not interpose (no ELF, or libipopt linked first), Ipopt keeps
// its own clocks and only the speed differs.
#include <time.h>

#include <IpTypes.hpp>

#include "core/fit/ipopt_stage.hpp"

namespace Ipopt {

__attribute__((visibility("default"))) Number CpuTime() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Number>(ts.tv_sec) + 1e-9 * static_cast<Number>(ts.tv_nsec);
}

__attribute__((visibility("default"))) Number SysTime() { return 0.0; }

}  // namespace Ipopt

namespace mvfit::fit {

// Referenced by IpoptStage so that linking the static library keeps this file.
double ipopt_clock_now() { return Ipopt::CpuTime(); }

}  // namespace mvfit::fit
