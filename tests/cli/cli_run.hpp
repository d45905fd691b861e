// Running the mvfit tool from a test and reading what it wrote (shared by the
// CLI suites). Include after <cmocka.h>.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "temp_dir.hpp"

namespace mvfit::testing {

struct Run {
  int rc;
  std::string out;  // stdout and stderr
};

inline Run run_tool(const std::string& bin, const std::string& args) {
  std::string cmd = "'" + bin + "' " + args + " 2>&1";
  Run r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int st = pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline nlohmann::json load_json(const std::string& path) {
  std::ifstream in(path);
  assert_true(in.good());
  return nlohmann::json::parse(in);
}

inline bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

// The run exited `rc` and printed `needle` (else the output is shown and the test fails).
inline void expect_run(const Run& r, int rc, const std::string& needle) {
  if (r.rc != rc || !contains(r.out, needle))
    std::fprintf(stderr, "want rc %d and '%s', got rc %d:\n%s\n", rc, needle.c_str(), r.rc, r.out.c_str());
  assert_int_equal(r.rc, rc);
  assert_true(contains(r.out, needle));
}

}  // namespace mvfit::testing
