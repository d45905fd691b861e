// The tool forgives what users type and says what to fix in their words: a
// bare `mvfit` and `mvfit help ...` print usage; an unknown command, option or
// layout is named with the closest one; layouts are accepted in the spellings
// users type; messages carry no C symbol or error-code names; every optional
// value in every --help shows its default; single-file outputs take --out
// (the old positional form still works, with a note) and --force.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "cli/cli_run.hpp"

namespace fs = std::filesystem;

namespace {

std::string g_bin, g_tmp;
using mvfit::testing::contains;
using mvfit::testing::Run;

Run run(const std::string& args) { return mvfit::testing::run_tool(g_bin, args); }

void expect(const Run& r, int rc, const std::string& needle) { mvfit::testing::expect_run(r, rc, needle); }

// No C function names ("mvfit_rig_load_opts: ") or code names ("[MVFIT_EIO]").
void expect_user_words(const Run& r) {
  if (contains(r.out, "mvfit_") || contains(r.out, "MVFIT_")) std::fprintf(stderr, "internal names in:\n%s\n", r.out.c_str());
  assert_false(contains(r.out, "mvfit_"));
  assert_false(contains(r.out, "MVFIT_"));
}

void test_usage_and_help(void**) {
  expect(run(""), 0, "Usage: mvfit [OPTIONS] COMMAND");
  assert_true(contains(run("").out, "triangulate"));
  expect(run("help"), 0, "Usage: mvfit [OPTIONS] COMMAND");
  expect(run("help fit"), 0, "--calib FILE");
  expect(run("help model export"), 0, "Usage: mvfit model export");
  expect(run("model"), 0, "Usage: mvfit model");  // a group without its command: its usage
  expect(run("model help"), 0, "info");
  expect(run("--version"), 0, "0.");
}

void test_unknown_commands_and_options(void**) {
  Run r = run("fti --out x");
  expect(r, 2, "'fti' is not an mvfit command (did you mean 'fit'?)");
  expect_user_words(r);
  expect(run("triangluate"), 2, "did you mean 'triangulate'?");
  expect(run("help fitt"), 2, "did you mean 'fit'?");
  expect(run("model frob"), 2, "'frob' is not a model command");
  expect(run("model exprt --out a.npz"), 2, "did you mean 'export'?");
  expect(run("calib conver a b"), 2, "did you mean 'convert'?");
  // A typo in an option is reported before a missing required option.
  expect(run("fit --calib x --fsp 30"), 2, "unknown option --fsp (did you mean '--fps'?)");
  expect(run("demo --out d --seeds 3"), 2, "did you mean '--seed'?");
  expect(run("fit --calib x"), 2, "--keypoints is required");
}

// The layout is checked before the calibration is read, so a missing
// calibration (exit 3) says that the layout was understood, exit 2 that it
// was not.
void test_layout_spellings(void**) {
  const std::string args = "fit --calib '" + g_tmp + "/absent.toml' --keypoints '" + g_tmp + "' --out '" + g_tmp + "/o' --layout ";
  for (const char* l : {"BODY_25", "body25", "Body_25", "BODY25", "body-25", "openpose", "body_25b", "BODY25B",
                        "coco", "COCO17", "coco_17", "halpe", "Halpe_26", "wholebody", "coco-wholebody",
                        "COCO_WholeBody_133", "coco133", "halpe136", "Halpe_136", "body25_hands_face",
                        "openpose_wholebody", "body137"}) {
    Run r = run(args + l);
    if (r.rc != 3) std::fprintf(stderr, "--layout %s: rc %d\n%s\n", l, r.rc, r.out.c_str());
    expect(r, 3, "absent.toml: no such file");
  }
  Run r = run(args + "bdy25");
  expect(r, 2, "--layout bdy25: unknown layout (did you mean 'BODY_25'?)");
  expect_user_words(r);
  expect(run(args + "halp26"), 2, "did you mean 'HALPE_26'?");
  expect(run(args + "smpl"), 2, "the layouts are BODY_25, BODY_25B, COCO_17, HALPE_26, BODY_25_HANDS_FACE, COCO_WHOLEBODY_133, HALPE_136");
}

void test_messages_in_user_words(void**) {
  std::ofstream(g_tmp + "/garbage.toml") << "this is [not a calibration\n";
  const std::string tail = " --keypoints '" + g_tmp + "' --layout BODY_25 --out '" + g_tmp + "/o'";
  Run r = run("fit --calib '" + g_tmp + "/nope.toml'" + tail);
  expect(r, 3, "--calib " + g_tmp + "/nope.toml: no such file");
  expect_user_words(r);
  r = run("fit --calib '" + g_tmp + "/garbage.toml'" + tail);
  expect(r, 3, "--calib " + g_tmp + "/garbage.toml: ");
  expect_user_words(r);
  r = run("fit --calib '" + g_tmp + "'" + tail);
  expect(r, 3, "is a folder");
  r = run("model info --model '" + g_tmp + "/garbage.toml'");
  expect(r, 3, "--model " + g_tmp + "/garbage.toml");
  expect_user_words(r);
  r = run("calib convert '" + g_tmp + "/garbage.toml' --out '" + g_tmp + "/c.json'");
  assert_int_equal(r.rc, 3);
  expect_user_words(r);
  assert_false(fs::exists(g_tmp + "/c.json"));
}

// The commands and their help text, collected from `mvfit --help` recursively.
std::vector<std::string> all_commands() {
  std::vector<std::string> out, todo{""};
  while (!todo.empty()) {
    const std::string c = todo.back();
    todo.pop_back();
    Run r = run(c + (c.empty() ? "" : " ") + "--help");
    assert_int_equal(r.rc, 0);
    out.push_back(c);
    std::istringstream in(r.out);
    std::string line;
    bool subs = false;
    while (std::getline(in, line)) {
      if (line.rfind("Subcommands:", 0) == 0) subs = true;
      else if (subs && line.size() > 2 && line[0] == ' ' && line[2] != ' ')
        todo.push_back(c + (c.empty() ? "" : " ") + line.substr(2, line.find(' ', 2) - 2));
    }
  }
  return out;
}

// Every option that takes a value and is not required says its default:
// "[default: X]" from the value itself, or "default: ..." in its text.
void test_defaults_in_every_help(void**) {
  const std::vector<std::string> cmds = all_commands();
  assert_true(cmds.size() >= 9);  // "", fit, triangulate, demo, model, model info, ...
  int checked = 0;
  for (const auto& c : cmds) {
    std::istringstream in(run(c + " --help").out);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("  --", 0) != 0) continue;
      const std::string opt = line.substr(2, line.find("  ", 2) - 2);
      const bool takes_value = opt.find(' ') != std::string::npos && opt.find(", --") == std::string::npos;
      if (!takes_value || contains(opt, "(required)")) continue;
      ++checked;
      if (!contains(line, "default: ")) std::fprintf(stderr, "mvfit %s: no default shown for: %s\n", c.c_str(), line.c_str());
      assert_true(contains(line, "default: "));
    }
  }
  assert_true(checked >= 20);
}

void test_file_outputs(void**) {
  const std::string obj = g_tmp + "/rest.obj";
  Run r = run("model export --out '" + obj + "'");
  expect(r, 0, "wrote");
  assert_true(fs::file_size(obj) > 10000);
  expect(run("model export --out '" + obj + "'"), 4, "exists (use --force to replace it)");
  expect(run("model export --out '" + obj + "' --force --betas 1"), 0, "wrote");
  // The old positional form still works and says how to write it now.
  r = run("model export '" + g_tmp + "/old.ply'");
  expect(r, 0, "deprecated: write --out");
  assert_true(fs::exists(g_tmp + "/old.ply"));
  expect(run("model export --out '" + g_tmp + "/x.xyz'"), 2, "unknown extension");
  expect(run("model export --out '" + g_tmp + "/nodir/x.obj'"), 4, "does not exist");
  expect(run("model export"), 2, "--out FILE is required");
  assert_int_equal(run("model export --out '" + g_tmp + "/m.npz'").rc, 0);
  expect(run("calib convert '" + g_tmp + "/absent.toml' --out '" + g_tmp + "/c.toml'"), 3, "no such file");
}

void test_demo_rate_is_fps(void**) {
  expect(run("demo --out '" + g_tmp + "/d1' --fps 10 --rate 12"), 2, "--rate is the old name of --fps");
  Run r = run("demo --out '" + g_tmp + "/d2' --seconds 0.2 --rate 10 --no-glb");
  expect(r, 0, "deprecated: write --fps 10");
  assert_true(contains(r.out, "6 frames"));  // 3 motions x 0.2 s x 10 fps
}

// A whole-body layout on BODY_25 detections (the demo's): the body fits as
// usual, the summary has a line per part, the hands and face say that none of
// their keypoints was detected and attached (the default body has no fingers).
void test_whole_body_summary(void**) {
  const std::string d = g_tmp + "/dw";
  expect(run("demo --out '" + d + "' --seconds 0.2 --fps 10 --no-glb"), 0, "6 frames");
  Run r = run("fit --calib '" + d + "/input/calibration.toml' --keypoints '" + d +
              "/input/keypoints' --layout body25_hands_face --no-refine --out '" + d + "/fit'");
  expect(r, 0, "6 fitted");
  assert_true(contains(r.out, "  body       "));
  assert_true(contains(r.out, "(25 of 25 keypoints detected and attached)"));
  assert_true(contains(r.out, "  left hand  no keypoint both detected and attached to the model (of 21)"));
  assert_true(contains(r.out, "  face       no keypoint both detected and attached to the model (of 70)"));
  // A body layout has no per-part lines.
  r = run("fit --calib '" + d + "/input/calibration.toml' --keypoints '" + d +
          "/input/keypoints' --layout BODY_25 --no-refine --out '" + d + "/fit25'");
  expect(r, 0, "6 fitted");
  assert_false(contains(r.out, "  body       "));
}

int setup(void**) {
  g_tmp = mvfit::testing::make_temp_dir("cliusage_");
  if (g_tmp.empty()) return -1;
  return 0;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(g_tmp); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: test_cli_usage PATH_TO_MVFIT\n");
    return 2;
  }
  g_bin = argv[1];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_usage_and_help),         cmocka_unit_test(test_unknown_commands_and_options),
      cmocka_unit_test(test_layout_spellings),       cmocka_unit_test(test_messages_in_user_words),
      cmocka_unit_test(test_defaults_in_every_help), cmocka_unit_test(test_file_outputs),
      cmocka_unit_test(test_demo_rate_is_fps),       cmocka_unit_test(test_whole_body_summary),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
