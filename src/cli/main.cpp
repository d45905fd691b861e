// mvfit: multi-view body fitting from the command line (docs/cli.md).
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "util.hpp"

namespace {

// The first signal asks the run to stop cleanly (removing its partial output);
// a second one kills as usual.
void on_signal(int sig) {
  mvcli::g_interrupted = 1;
  std::signal(sig, SIG_DFL);
}

void add_inputs(CLI::App* c, mvcli::InputArgs& in) {
  c->add_option("--calib", in.calib, "calibration file (Pose2Sim TOML, EasyMocap YAML, Qualisys .qca.txt, mvfit JSON)")
      ->required();
  c->add_option("--keypoints", in.keypoints,
                "folder with one sub-folder of per-frame OpenPose/EasyMocap JSON files per camera")
      ->required();
  c->add_option("--layout", in.layout, "keypoint layout: BODY_25, BODY_25B, COCO_17, HALPE_26")->required();
  c->add_option("--model", in.model, "SMPL-format .npz body model (default: the embedded MakeHuman body)");
  c->add_option("--frames", in.frames, "frame range A:B (file frame numbers, B exclusive; A: or :B allowed)");
  c->add_option("--person", in.person,
                "fit: all (every person, tracked, ids in the outputs), auto (only the person consistent across "
                "views) or ID (that person's track id); triangulate: all/auto (the consistent person) or N "
                "(the N-th person of every file)")
      ->capture_default_str();
  c->add_option("--min-confidence", in.min_confidence, "ignore detections below this confidence")
      ->capture_default_str();
  c->add_flag("--robust,!--no-robust", in.robust,
              "robust triangulation (default): drop views that disagree; --no-robust keeps every view");
  c->add_flag("--refine,!--no-refine", in.refine,
              "refine the whole take after the per-frame fits (default): one shape, smooth motion, "
              "3D and 2D data; --no-refine keeps the per-frame fits");
  c->add_option("--refine-window", in.refine_window,
                "frames refined together (0: the whole take at once; memory grows with it)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--smooth", in.smooth, "scale of the refinement's smoothness weights (0: none)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
}

void add_outputs(CLI::App* c, mvcli::OutputArgs& o, bool fit) {
  c->add_option("--out", o.out, "output folder (created; must be absent or empty unless --force)")->required();
  c->add_flag("--force", o.force, "replace a non-empty --out folder");
  if (!fit) return;
  c->add_option("--meshes", o.meshes, "per-frame meshes: none, obj or ply")
      ->check(CLI::IsMember({"none", "obj", "ply"}))
      ->capture_default_str();
  c->add_option("--overlays", o.overlay_every, "write overlay PNGs every N frames (0: none)")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--wireframe", o.wireframe, "overlays: draw the mesh as a wireframe");
  c->add_flag("--no-glb", o.no_glb, "do not write the animated take.glb");
  c->add_option("--fps", o.fps, "frame rate of the take (for take.glb timing)")->check(CLI::PositiveNumber);
  c->add_option("--up", o.up, "world up axis for take.glb: auto (from the fit), y or z")
      ->check(CLI::IsMember({"auto", "y", "z"}))
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  CLI::App app{"mvfit " MVFIT_VERSION_STRING
               ": fit an SMPL-family body to calibrated multi-view 2D keypoints.\n"
               "Exit codes: 0 ok, 1 internal error, 2 usage, 3 bad input, 4 cannot write output,\n"
               "5 nothing could be fitted, 130 interrupted (see docs/cli.md)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(mvfit_version_string()));

  mvcli::FitArgs fit, tri;
  auto* c_fit = app.add_subcommand("fit", "triangulate and fit a body to every frame; write results to --out");
  add_inputs(c_fit, fit.in);
  c_fit->add_option("--offsets", fit.in.offsets,
                    "shift vectors learned by `mvfit offsets learn`: applied to the reported joints and keypoints");
  c_fit->add_option("--max-people", fit.in.max_people, "fit at most N people at a time (0: everyone)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c_fit->add_option("--images", fit.in.images,
                    "folder with one sub-folder of images (PNG/JPEG, sorted = frames) per camera, for overlays");
  add_outputs(c_fit, fit.out, true);

  auto* c_tri = app.add_subcommand("triangulate", "triangulate the 3D keypoints only; write them to --out");
  add_inputs(c_tri, tri.in);
  add_outputs(c_tri, tri.out, false);

  mvcli::DemoArgs demo;
  auto* c_demo = app.add_subcommand(
      "demo", "generate a synthetic 4-camera capture of the default body (walk, reach, squat), fit it, "
              "report accuracy against the truth and write the outputs of `fit` to --out");
  add_outputs(c_demo, demo.out, true);
  c_demo->add_option("--seconds", demo.seconds, "seconds per motion")->check(CLI::Range(0.1, 60.0))->capture_default_str();
  c_demo->add_option("--rate", demo.fps, "frames per second")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  c_demo->add_option("--noise", demo.noise_px, "Gaussian detection noise, pixels")->check(CLI::Range(0.0, 50.0))->capture_default_str();
  c_demo->add_option("--miss-rate", demo.miss_rate, "fraction of detections missed")->check(CLI::Range(0.0, 0.5))->capture_default_str();
  c_demo->add_option("--seed", demo.seed, "random seed")->capture_default_str();
  c_demo->add_option("--model", demo.model, "SMPL-format .npz body model (default: the embedded MakeHuman body)");

  auto* c_model = app.add_subcommand("model", "inspect or export a body model");
  c_model->require_subcommand(1);
  mvcli::ModelArgs minfo, mexp;
  auto* c_info = c_model->add_subcommand("info", "print counts, extent, landmarks of a model");
  c_info->add_option("--model", minfo.model, "SMPL-format .npz (default: the embedded MakeHuman body)");
  auto* c_exp = c_model->add_subcommand("export", "write a model as .npz (SMPL format) or its rest mesh as .obj/.ply/.glb");
  c_exp->add_option("OUT", mexp.output, "output file; the format follows the extension")->required();
  c_exp->add_option("--model", mexp.model, "SMPL-format .npz (default: the embedded MakeHuman body)");
  c_exp->add_option("--betas", mexp.betas, "shape coefficients for .obj/.ply/.glb")->expected(0, -1);

  auto* c_calib = app.add_subcommand("calib", "calibration files");
  c_calib->require_subcommand(1);
  mvcli::CalibArgs cconv;
  auto* c_conv = c_calib->add_subcommand("convert", "convert a calibration file to another format");
  c_conv->add_option("IN", cconv.input, "input calibration (any readable format)")->required()->check(CLI::ExistingFile);
  c_conv->add_option("OUT", cconv.output, "output file (.toml, .yml/.yaml, .json)")->required();
  c_conv->add_option("--format", cconv.format, "toml, yaml or json (default: from OUT's extension)")
      ->check(CLI::IsMember({"toml", "yaml", "json"}));

  auto* c_off = app.add_subcommand("offsets", "per-point shift vectors learned from 3D ground truth (docs/offsets.md)");
  c_off->require_subcommand(1);
  mvcli::OffsetsArgs olearn;
  auto* c_learn = c_off->add_subcommand(
      "learn", "learn offsets from a `mvfit fit` output folder and ground truth; write an offsets file");
  c_learn->add_option("--fit", olearn.fit, "output folder of `mvfit fit` (its frames/*.json are read)")->required();
  c_learn->add_option("--truth", olearn.truth, "ground truth: JSON or CSV (docs/offsets.md)")->required();
  c_learn->add_option("--map", olearn.map, "joint map: a built-in name (shelf, shelf_pelvis_joint, shelf_body25) or a file")
      ->required();
  c_learn->add_option("--frames", olearn.frames, "frame range A:B to learn from (B exclusive; A: or :B allowed)");
  c_learn->add_option("--person", olearn.person, "ground-truth person id (needed when the truth has several)");
  c_learn->add_option("--model", olearn.model, "the .npz the fit used (default: the embedded mannequin)");
  c_learn->add_flag("--median", olearn.median, "component-wise median instead of the mean");
  c_learn->add_option("--out", olearn.out, "offsets file to write")->required();
  c_learn->add_flag("--force", olearn.force, "replace an existing --out file");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);  // prints help/version or the error
    return rc == 0 ? mvcli::kOk : mvcli::kUsage;
  }

  try {
    if (*c_fit) return mvcli::run_fit(fit);
    if (*c_tri) return mvcli::run_triangulate(tri);
    if (*c_demo) return mvcli::run_demo(demo);
    if (*c_info) return mvcli::run_model_info(minfo);
    if (*c_exp) return mvcli::run_model_export(mexp);
    if (*c_conv) return mvcli::run_calib_convert(cconv);
    if (*c_learn) return mvcli::run_offsets_learn(olearn);
  } catch (const mvcli::CliError& e) {
    std::fprintf(stderr, "mvfit: error: %s\n", e.what());
    return e.exit_code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mvfit: internal error: %s\n", e.what());
    return mvcli::kInternal;
  }
  return mvcli::kUsage;
}
