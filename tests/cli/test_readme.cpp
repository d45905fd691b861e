// Every command in README.md, as written. The shell blocks are read from the
// README itself; each command is one of:
//  - the build set-up (`cmake -S . -B build ...`, `cmake --build build ...`):
//    it must configure `build` and build the tool (all targets or mvfit-cli),
//    and the tool under test must sit where that puts it (<build>/bin/mvfit);
//  - `build/bin/mvfit ...`: run verbatim by /bin/sh from a copy of the
//    README's layout (a folder with build/bin/mvfit, ../shared beside it); the
//    text block after it is what it prints, line for line: counts exactly,
//    errors within 10 % (a wrong person or a mirrored fit is off by far more;
//    a change of defaults that moves them must update the README), the speed
//    line's form only (it depends on the machine);
//  - `scripts/NAME ...`: an executable script of the repository (they install
//    Debian packages and rebuild, so they are not run here; scripts/test runs
//    this suite);
//  - the linking example (`export PKG_CONFIG_PATH=...`, `cc app.c ...`): the
//    consumers suite builds examples/c-pkgconfig the same way.
// Any other command fails the test, so a new README command needs a check.
// Skips without ../shared (the Pose2Sim capture).
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/shared_data.hpp"

#include "cli/cli_run.hpp"

namespace fs = std::filesystem;
using mvfit::testing::contains;

namespace {

std::string g_bin, g_src, g_tmp;

struct Block {
  std::string lang;
  std::vector<std::string> lines;
};

std::vector<Block> readme_blocks() {
  std::ifstream in(g_src + "/README.md");
  assert_true(in.good());
  std::vector<Block> blocks;
  std::string line;
  bool open = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (!open) blocks.push_back({line.substr(3), {}});
      open = !open;
      continue;
    }
    if (open) blocks.back().lines.push_back(line);
  }
  assert_false(open);
  return blocks;
}

// A shell block's commands: continuation lines joined, comments dropped.
std::vector<std::string> commands(const Block& b) {
  std::vector<std::string> out;
  std::string cur;
  for (std::string l : b.lines) {
    const size_t hash = l.find(" #");
    if (l.rfind("#", 0) == 0) continue;
    if (hash != std::string::npos) l = l.substr(0, hash);
    const bool more = !l.empty() && l.back() == '\\';
    if (more) l.pop_back();
    cur += l;
    if (!more) {
      if (cur.find_first_not_of(' ') != std::string::npos) out.push_back(cur);
      cur.clear();
    }
  }
  return out;
}

bool starts(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

std::vector<double> numbers(const std::string& s) {
  std::vector<double> v;
  static const std::regex num(R"(-?[0-9]+(\.[0-9]+)?)");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), num); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod(it->str()));
  return v;
}

// s with every number replaced by '#': the line's form.
std::string form(const std::string& s) { return std::regex_replace(s, std::regex(R"(-?[0-9]+(\.[0-9]+)?)"), "#"); }

void check_printed(const std::string& cmd, const std::string& got, const Block& expected) {
  std::vector<std::string> lines;
  std::istringstream in(got);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  if (lines.size() != expected.lines.size()) std::printf("%s printed:\n%s\n", cmd.c_str(), got.c_str());
  assert_int_equal(lines.size(), expected.lines.size());
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& want = expected.lines[i];
    const std::string& have = lines[i];
    if (starts(want, "outputs: ")) {  // the tool prints the folder's full path
      const std::string dir = want.substr(9);
      assert_true(have.size() >= dir.size() && have.compare(have.size() - dir.size(), dir.size(), dir) == 0);
      continue;
    }
    if (form(have) != form(want)) std::printf("README: %s\nprinted: %s\n", want.c_str(), have.c_str());
    assert_string_equal(form(have).c_str(), form(want).c_str());
    if (starts(want, "speed: ")) continue;
    const auto a = numbers(have), b = numbers(want);
    for (size_t k = 0; k < a.size(); ++k) {
      const bool count = std::floor(b[k]) == b[k] && !contains(want, "error");
      const bool ok = count ? a[k] == b[k] : std::abs(a[k] - b[k]) <= 0.1 * std::abs(b[k]);
      if (!ok) std::printf("README: %s\nprinted: %s\n", want.c_str(), have.c_str());
      assert_true(ok);
    }
  }
}

void test_readme_commands(void**) {
  MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo/calibration/Calib_qualisys.toml");
  // The README's layout: the repository (its build/bin/mvfit) next to ../shared.
  const std::string repo = g_tmp + "/repo";
  fs::create_directories(repo + "/build/bin");
  fs::create_directories(g_tmp + "/shared");
  fs::create_symlink(fs::absolute(g_bin), repo + "/build/bin/mvfit");
  fs::create_symlink(fs::absolute(MVFIT_SHARED_DATA), g_tmp + "/shared/data");
  // The tool under test is where a CMake build puts it.
  assert_true(fs::path(g_bin).parent_path().filename() == "bin");

  const auto blocks = readme_blocks();
  int ran = 0, setup = 0, scripts = 0, linking = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i].lang != "sh") continue;
    for (const std::string& c : commands(blocks[i])) {
      if (starts(c, "cmake -S . -B build") || starts(c, "cmake --build build")) {
        if (starts(c, "cmake --build build") && contains(c, "--target"))
          assert_true(contains(c, "--target mvfit-cli"));
        assert_false(contains(c, "-DMVFIT_BUILD_CLI=OFF"));
        ++setup;
      } else if (starts(c, "build/bin/mvfit ")) {
        const std::string cmd = "cd '" + repo + "' && " + c + " 2>&1";
        FILE* p = popen(cmd.c_str(), "r");
        assert_non_null(p);
        std::string out;
        char buf[4096];
        for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
        const int st = pclose(p);
        if (st != 0) std::printf("%s\n%s\n", c.c_str(), out.c_str());
        assert_int_equal(st, 0);
        // What it prints: the next block, when that is plain text.
        if (i + 1 < blocks.size() && blocks[i + 1].lang.empty()) check_printed(c, out, blocks[i + 1]);
        ++ran;
      } else if (starts(c, "scripts/")) {
        const std::string script = g_src + "/" + c.substr(0, c.find(' '));
        assert_int_equal(access(script.c_str(), X_OK), 0);
        ++scripts;
      } else if (starts(c, "export PKG_CONFIG_PATH=") || starts(c, "cc app.c $(pkg-config")) {
        assert_true(fs::exists(g_src + "/examples/c-pkgconfig"));
        ++linking;
      } else {
        std::printf("README command without a check in test_readme: %s\n", c.c_str());
        fail();
      }
    }
  }
  std::printf("README: %d mvfit commands run, %d set-up, %d scripts, %d linking lines\n", ran, setup, scripts, linking);
  assert_true(ran >= 1 && setup >= 2 && scripts >= 2);
  // The outputs the README names.
  for (const char* f : {"take.glb", "take.bvh", "take.trc", "report.html", "report_frames.csv", "report_keypoints.csv"})
    assert_true(fs::exists(repo + "/pose2sim-out/" + f));
}

int setup(void**) {
  g_tmp = mvfit::testing::make_temp_dir("readme_");
  if (g_tmp.empty()) return -1;
  return 0;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(g_tmp); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: test_readme PATH_TO_MVFIT SOURCE_DIR\n");
    return 2;
  }
  g_bin = argv[1];
  g_src = argv[2];
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_readme_commands)};
  return mvfit_test_exit(cmocka_run_group_tests(tests, setup, teardown));
}
