// The progress bar (src/cli/progress): a run that ends by an exception (the
// one-person fit stopped by a crowded frame, an error) leaves no bar on the
// terminal, and a finished bar is cleared once.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "progress.hpp"

// cmocka last: its macros (fail, ...) clash with the standard headers.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

namespace {

// Runs f with stderr sent to a file; returns what it wrote.
template <class F>
std::string captured(F f) {
  char path[] = "/tmp/mvfit_progress_XXXXXX";
  const int fd = mkstemp(path);
  assert_true(fd >= 0);
  std::fflush(stderr);
  const int saved = dup(2);
  dup2(fd, 2);
  f();
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  close(fd);
  std::ifstream in(path, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  unlink(path);
  return s;
}

const std::string kClear = "\r" + std::string(100, ' ') + "\r";

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void test_cleared_when_an_exception_ends_the_run(void**) {
  const std::string out = captured([] {
    try {
      mvcli::Progress bar("fitting", 100, true);
      bar.update(10);
      throw std::runtime_error("crowded");
    } catch (const std::runtime_error&) {
    }
  });
  assert_true(out.find("10/100 frames") != std::string::npos);
  assert_true(ends_with(out, kClear));
}

void test_cleared_once_and_silent_when_disabled(void**) {
  const std::string out = captured([] {
    mvcli::Progress bar("fitting", 100, true);
    bar.update(100);
    bar.finish();
  });  // the destructor does not clear a second time
  assert_true(ends_with(out, kClear));
  assert_true(out.find(kClear) == out.size() - kClear.size());
  const std::string off = captured([] {
    mvcli::Progress bar("fitting", 100, false);
    bar.update(50);
  });
  assert_true(off.empty());
  const std::string never = captured([] { mvcli::Progress bar("fitting", 100, true); });
  assert_true(never.empty());  // nothing drawn, nothing to clear
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cleared_when_an_exception_ends_the_run),
      cmocka_unit_test(test_cleared_once_and_silent_when_disabled),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
