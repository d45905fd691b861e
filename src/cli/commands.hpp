// The tool's subcommands and their arguments (filled by main.cpp's CLI11 setup).
#pragma once

#include <string>
#include <vector>

namespace mvcli {

struct InputArgs {
  // --person: all (fit's default: every person, tracked with ids; multi.cpp),
  // auto (the one person consistent across views), or N (fit: the track id N;
  // triangulate: the N-th person of every file).
  std::string calib, keypoints, layout, model, frames, person = "all", images;
  int max_people = 0;            // fit --max-people N: at most N people at a time (0: no limit)
  std::string offsets;           // fit --offsets FILE (docs/offsets.md), or empty
  double min_confidence = 0.05;  // detections below it are ignored
  bool robust = true;            // robust triangulation (drop outlier views); --no-robust
  bool refine = true;            // whole-take refinement after the per-frame fits; --no-refine
  int refine_window = 500;       // frames per refinement window (0: the whole take at once)
  double smooth = 1.0;           // scale of the refinement's smoothness weights (0: none)
  bool learn_offsets = false;    // --learn-offsets: the refinement learns the keypoint offsets
};

struct OutputArgs {
  std::string out;
  bool force = false;
  std::string meshes = "none";   // none | obj | ply
  int overlay_every = 0;         // 0: no overlays; N: every Nth fitted frame
  bool wireframe = false;
  bool no_glb = false;
  double fps = 30;               // fit --fps: the take's frame rate
  std::string up = "auto";       // world up axis for take.glb/.bvh/.trc: auto | y | z
  std::string exports = "glb";   // --export: take files, comma-separated (glb, bvh, trc, csv)
  bool bvh = false, trc = false, csv = false;  // --bvh, --trc, --csv: add to --export
  std::string markers;           // --markers FILE: virtual markers for take.trc and csv/
  std::string bvh_units = "cm";  // cm | m
  std::string trc_units = "m";   // m | mm
  bool no_report = false;        // --no-report
  int threads = 0;               // --threads (0: every core)
};

struct FitArgs {
  InputArgs in;
  OutputArgs out;
};

struct DemoArgs {
  OutputArgs out;
  double seconds = 1.5;          // per motion
  double fps = 0;                // of the generated capture and the take (0: 30)
  double rate = 0;               // --rate, the old name of --fps (0: not given)
  double noise_px = 2.0;
  double miss_rate = 0.03;
  unsigned seed = 1;
  std::string model;
  std::string layout = "BODY_25";  // --layout: the capture's keypoints
  bool capture_only = false;     // --capture-only: write the capture, do not fit it
  bool refine = true;            // --no-refine
};

struct ModelArgs {
  std::string model, output, legacy_output;  // --out, or the old positional OUT
  std::vector<double> betas;
  bool force = false;
};

struct OffsetsArgs {
  std::string fit, truth, map, frames, person, model, out;
  bool median = false, force = false;
};

struct CalibArgs {
  std::string input, output, legacy_output, format;  // output: --out (legacy: the old positional OUT)
  bool force = false;
};

int run_fit(const FitArgs& a);
int run_fit_people(const FitArgs& a);  // every person (multi.cpp)
int run_triangulate(const FitArgs& a);
int run_demo(const DemoArgs& a);
int run_model_info(const ModelArgs& a);
int run_model_export(const ModelArgs& a);
int run_model_convert(const ModelArgs& a);  // IN in a.model
int run_calib_convert(const CalibArgs& a);
int run_offsets_learn(const OffsetsArgs& a);

}  // namespace mvcli
