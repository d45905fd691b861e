#include "args.hpp"

#include <mvfit/mvfit.h>

#include <memory>

#include "help.hpp"
#include "names.hpp"

namespace mvcli {
namespace {

std::string layout_help() {
  std::string s = "the detector's keypoint layout: ";
  const auto names = builtin_layout_names();
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s + " (any case, '_' optional: body25, coco, halpe)";
}

const char* kDefaultModel =
    "body model of any skeleton (SMPL, SMPL-H, SMPL-X): SMPL-format .npz or official .pkl (default: the embedded "
    "MakeHuman body)";

void add_inputs(CLI::App* c, InputArgs& in) {
  c->add_option("--calib", in.calib,
                "calibration file: Pose2Sim/aniposelib TOML, EasyMocap YAML, Qualisys .qca.txt or mvfit JSON")
      ->option_text("FILE")
      ->required();
  c->add_option("--keypoints", in.keypoints,
                "folder with one sub-folder of per-frame OpenPose/EasyMocap JSON files per camera")
      ->option_text("DIR")
      ->required();
  c->add_option("--layout", in.layout, layout_help())->option_text("NAME")->required();
  c->add_option("--model", in.model, kDefaultModel)->option_text("FILE");
  c->add_option("--frames", in.frames, "only frames A <= n < B of the file numbers (A: or :B allowed; default: all)")
      ->option_text("A:B");
  c->add_option("--person", in.person,
                "fit: all (every person, tracked, ids in the outputs; docs/multi.md), auto (only the person "
                "consistent across views) or ID (that person's id); triangulate: all or auto (the consistent "
                "person) or N (the N-th detection of every file)")
      ->option_text("all|auto|N")
      ->capture_default_str();
  c->add_option("--min-confidence", in.min_confidence, "ignore detections below this confidence")
      ->option_text("C")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_flag("--robust,!--no-robust", in.robust,
              "robust triangulation, on by default: drop views that disagree; --no-robust keeps every view");
}

void add_fit_inputs(CLI::App* c, InputArgs& in) {
  c->add_flag("--refine,!--no-refine", in.refine,
              "refine the whole take after the per-frame fits, on by default: one shape, smooth motion, "
              "3D and 2D data; --no-refine keeps the per-frame fits (much faster)");
  c->add_option("--refine-window", in.refine_window,
                "frames refined together, 30 of them again with the next window (0: the whole take at once; "
                "memory grows with it)")
      ->option_text("N")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_flag("--learn-offsets", in.learn_offsets,
              "the refinement also learns where the detector puts the hips, shoulders and neck on this "
              "person (off by default: it helps on takes with much leg and arm motion, not on Shelf; "
              "docs/fitting.md)");
  c->add_option("--smooth", in.smooth, "scale of the refinement's smoothness weights (0: none)")
      ->option_text("S")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  c->add_option("--max-people", in.max_people,
                "--person all: at most N people at a time, the first seen kept (0: no limit)")
      ->option_text("N")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--offsets", in.offsets,
                "shift vectors learned by `mvfit offsets learn`, added to the reported joints and keypoints (default: none)")
      ->option_text("FILE");
  c->add_option("--images", in.images,
                "camera images for --overlays: one sub-folder per camera, frame n = its n-th PNG/JPEG by name (default: none, a dark canvas)")
      ->option_text("DIR");
}

enum class Kind { fit, triangulate, demo };

void add_outputs(CLI::App* c, OutputArgs& o, Kind kind) {
  c->add_option("--out", o.out, "output folder, created; it must be absent or empty unless --force")
      ->option_text("DIR")
      ->required();
  c->add_flag("--force", o.force, "replace a non-empty --out folder (only once the new results are complete)");
  c->add_option("--threads", o.threads, "worker threads (0: every core)")
      ->option_text("N")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  c->add_flag("--no-report", o.no_report, "do not write report.html, report_frames.csv and report_keypoints.csv");
  if (kind != Kind::demo)
    c->add_option("--fps", o.fps, "frame rate of the take: time in the take files, smoothness of the refinement")
        ->option_text("F")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
  if (kind == Kind::triangulate) {
    c->add_flag("--csv", o.csv, "also write csv/triangulated.csv (every frame's 3D keypoints)");
    return;
  }
  c->add_option("--export", o.exports,
                "take files, comma-separated: glb (take.glb), bvh (take.bvh), trc (take.trc for OpenSim), "
                "csv (csv/*.csv); none for none")
      ->option_text("LIST")
      ->capture_default_str();
  c->add_flag("--bvh", o.bvh, "add bvh to --export: take.bvh for Blender, MotionBuilder, Maya");
  c->add_flag("--trc", o.trc, "add trc to --export: take.trc, the fitted keypoints (and --markers) for OpenSim");
  c->add_flag("--csv", o.csv, "add csv to --export: triangulated and fitted keypoints, joints and markers");
  c->add_flag("--no-glb", o.no_glb, "leave glb out of --export");
  c->add_option("--markers", o.markers,
                "virtual markers on the body (a marker-set file, docs/formats.md) for take.trc and csv/ (default: none)")
      ->option_text("FILE");
  c->add_option("--bvh-units", o.bvh_units, "units of take.bvh: cm (MotionBuilder's; Blender: import at scale 0.01) or m")
      ->option_text("UNIT")
      ->transform(CLI::IsMember({"cm", "m"}, CLI::ignore_case))
      ->capture_default_str();
  c->add_option("--trc-units", o.trc_units, "units of take.trc: m or mm")
      ->option_text("UNIT")
      ->transform(CLI::IsMember({"m", "mm"}, CLI::ignore_case))
      ->capture_default_str();
  c->add_option("--up", o.up,
                "the world's up axis, for take.glb, .bvh and .trc (Y-up files): auto (from the fitted bodies), y or z")
      ->option_text("AXIS")
      ->transform(CLI::IsMember({"auto", "y", "z"}, CLI::ignore_case))
      ->capture_default_str();
  c->add_option("--meshes", o.meshes, "per-frame posed meshes: none, obj or ply")
      ->option_text("FORMAT")
      ->transform(CLI::IsMember({"none", "obj", "ply"}, CLI::ignore_case))
      ->capture_default_str();
  c->add_option("--overlays", o.overlay_every, "overlay PNGs of every Nth frame, when fitted (0: none)")
      ->option_text("N")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_flag("--wireframe", o.wireframe, "overlays draw the mesh's edges instead of a shaded surface");
}

// A single output file: --out (the form every command uses) and --force.
// Required, but checked by file_output() so the old positional form works.
void add_file_output(CLI::App* c, std::string& out, bool& force, const std::string& what) {
  c->add_option("--out", out, what)->option_text("FILE (required)");
  c->add_flag("--force", force, "replace an existing --out file");
}

}  // namespace

Commands build_app(CLI::App& app, AllArgs& a) {
  app.formatter(std::make_shared<HelpFormatter>());
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(mvfit_version_string()));
  app.get_formatter()->column_width(34);
  Commands c{};

  c.fit = app.add_subcommand("fit", "triangulate and fit a body to every frame; write the results to --out");
  add_inputs(c.fit, a.fit.in);
  add_fit_inputs(c.fit, a.fit.in);
  add_outputs(c.fit, a.fit.out, Kind::fit);

  c.tri = app.add_subcommand("triangulate", "triangulate the 3D keypoints only; write them to --out");
  add_inputs(c.tri, a.tri.in);
  add_outputs(c.tri, a.tri.out, Kind::triangulate);

  DemoArgs& d = a.demo;
  c.demo = app.add_subcommand(
      "demo", "generate a synthetic 4-camera capture of the default body or --model (walk, reach, squat), fit it, "
              "report the accuracy against the truth and write the outputs of `fit` to --out");
  add_outputs(c.demo, d.out, Kind::demo);
  c.demo->add_option("--seconds", d.seconds, "seconds per motion")->option_text("S")->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  c.demo->add_option("--fps", d.fps, "frame rate of the generated capture and of the take")
      ->option_text("F")
      ->check(CLI::Range(1.0, 240.0))
      ->default_str("30");
  c.demo->add_option("--rate", d.rate, "")->check(CLI::Range(1.0, 240.0))->group("");  // the old name of --fps
  c.demo->add_option("--noise", d.noise_px, "Gaussian detection noise, pixels")->option_text("PX")
      ->check(CLI::Range(0.0, 50.0))->capture_default_str();
  c.demo->add_option("--miss-rate", d.miss_rate, "fraction of detections missed or confused")->option_text("R")
      ->check(CLI::Range(0.0, 0.5))->capture_default_str();
  c.demo->add_option("--seed", d.seed, "random seed")->option_text("N")->capture_default_str();
  c.demo->add_option("--model", d.model, kDefaultModel)->option_text("FILE");
  c.demo->add_option("--layout", d.layout,
                     "the layout the capture is detected in (a whole-body layout with a model that has finger "
                     "joints moves the fingers too)")
      ->option_text("NAME")
      ->capture_default_str();
  c.demo->add_flag("--refine,!--no-refine", d.refine,
                   "refine the whole take after the per-frame fits, on by default (as `fit`)");
  c.demo->add_flag("--capture-only", d.capture_only,
                   "write the synthetic capture to --out/input only (test data for `mvfit fit`), without fitting it");

  CLI::App* model = app.add_subcommand("model", "inspect, export or convert a body model");
  model->require_subcommand(1);
  c.model_info = model->add_subcommand("info", "print a model's counts, extent and landmarks, and the layouts");
  c.model_info->add_option("--model", a.minfo.model, kDefaultModel)->option_text("FILE");
  c.model_export = model->add_subcommand(
      "export", "write a model as .npz (SMPL format) or its rest mesh as .obj, .ply or .glb (by --out's extension)");
  add_file_output(c.model_export, a.mexp.output, a.mexp.force, "the file to write: .npz, .obj, .ply or .glb");
  c.model_export->add_option("OUT", a.mexp.legacy_output, "")->group("");  // before --out: deprecated
  c.model_export->add_option("--model", a.mexp.model, kDefaultModel)->option_text("FILE");
  c.model_export->add_option("--betas", a.mexp.betas, "shape coefficients for .obj, .ply and .glb; the rest are 0 (default: none, the mean shape)")
      ->option_text("B")
      ->expected(0, -1);
  c.model_convert = model->add_subcommand(
      "convert", "convert an official SMPL / SMPL-H / SMPL-X .pkl (or any model mvfit reads) to an SMPL-format .npz");
  c.model_convert->add_option("IN", a.mconv.model, "the model to read: .pkl (Python pickle) or .npz")->required();
  add_file_output(c.model_convert, a.mconv.output, a.mconv.force, "the .npz to write");
  c.model_convert->add_option("OUT", a.mconv.legacy_output, "")->group("");  // as calib convert's

  CLI::App* calib = app.add_subcommand("calib", "calibration files");
  calib->require_subcommand(1);
  c.calib_convert = calib->add_subcommand("convert", "convert a calibration file to another format");
  c.calib_convert->add_option("IN", a.cconv.input, "input calibration (any format mvfit reads)")->required();
  add_file_output(c.calib_convert, a.cconv.output, a.cconv.force,
                  "the file to write: .toml, .yml/.yaml or .json (or as --format says)");
  c.calib_convert->add_option("OUT", a.cconv.legacy_output, "")->group("");  // before --out: deprecated
  c.calib_convert->add_option("--format", a.cconv.format, "toml, yaml or json (default: from --out's extension)")
      ->option_text("FORMAT")
      ->transform(CLI::IsMember({"toml", "yaml", "json"}, CLI::ignore_case));

  CLI::App* off = app.add_subcommand("offsets", "per-point shift vectors learned from 3D ground truth (docs/offsets.md)");
  off->require_subcommand(1);
  OffsetsArgs& o = a.olearn;
  c.offsets_learn = off->add_subcommand(
      "learn", "learn offsets from a `mvfit fit` output folder and ground truth; write an offsets file");
  c.offsets_learn->add_option("--fit", o.fit, "output folder of `mvfit fit` (its frames/*.json are read)")
      ->option_text("DIR")
      ->required();
  c.offsets_learn->add_option("--truth", o.truth, "ground truth: JSON or CSV (docs/offsets.md)")
      ->option_text("FILE")
      ->required();
  c.offsets_learn->add_option("--map", o.map, "joint map: a built-in name (shelf, shelf_pelvis_joint, shelf_body25) or a file")
      ->option_text("NAME|FILE")
      ->required();
  c.offsets_learn->add_option("--frames", o.frames, "learn from fit frames A <= n < B only (A: or :B allowed; default: all)")
      ->option_text("A:B");
  c.offsets_learn->add_option("--person", o.person, "ground-truth person id, needed when the truth has several (default: the only one)")
      ->option_text("ID");
  c.offsets_learn->add_option("--model", o.model, "the .npz the fit used (default: the embedded MakeHuman body)")
      ->option_text("FILE");
  c.offsets_learn->add_flag("--median", o.median, "component-wise median instead of the mean");
  add_file_output(c.offsets_learn, o.out, o.force, "the offsets file to write");
  c.offsets_learn->get_option("--out")->required()->option_text("FILE");
  return c;
}

}  // namespace mvcli
