#include "writers.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace mvcli {

using ojson = nlohmann::ordered_json;

namespace {

// Numbers rounded to what matters (0.1 mm, 1e-6 rad) to keep files readable;
// NaN becomes null (JSON has no NaN).
ojson num(double v, double scale = 1e6) {
  if (!std::isfinite(v)) return nullptr;
  return std::round(v * scale) / scale;
}

ojson vec(const double* p, size_t n, double scale = 1e6) {
  ojson a = ojson::array();
  for (size_t i = 0; i < n; ++i) a.push_back(num(p[i], scale));
  return a;
}

void write_json(const std::string& path, const ojson& doc, int indent = -1) {
  std::ofstream out(path);
  out << doc.dump(indent) << "\n";
  out.close();
  if (!out) die(kOutput, path + ": cannot write");
}

const char* tri_status_name(int s) {
  switch (s) {
    case MVFIT_TRI_OK: return "ok";
    case MVFIT_TRI_MISSING: return "missing";
    case MVFIT_TRI_DEGENERATE: return "degenerate";
    case MVFIT_TRI_BEHIND_CAMERA: return "behind_camera";
    case MVFIT_TRI_INCONSISTENT: return "inconsistent";
    default: return "unknown";
  }
}

}  // namespace

std::string frame_name(long frame) {
  char b[32];
  std::snprintf(b, sizeof b, "%06ld", frame);
  return b;
}

void write_easymocap_keypoints3d(const std::string& path, const FrameResult& r) {
  ojson kps = ojson::array();
  const size_t K = r.tri.size();
  for (size_t k = 0; k < K; ++k) {
    bool ok = r.tri[k].status == MVFIT_TRI_OK;
    // EasyMocap: c = 0 marks an invisible joint; its position is then unused.
    kps.push_back({ok ? num(r.points3d[3 * k], 1e7) : ojson(0.0), ok ? num(r.points3d[3 * k + 1], 1e7) : ojson(0.0),
                   ok ? num(r.points3d[3 * k + 2], 1e7) : ojson(0.0), ok ? num(r.tri[k].confidence, 1e4) : ojson(0.0)});
  }
  write_json(path, ojson::array({ojson{{"id", 0}, {"keypoints3d", kps}}}));
}

EasyMocapBody easymocap_body(const mvfit_model* model) {
  const int nj = mvfit_model_num_joints(model);
  const char* j22 = "";
  if (nj > 22) mvfit_model_joint_name(model, 22, &j22);
  const std::string n22 = j22 ? j22 : "";
  if (nj == 24) return {"smpl", 0};
  if (nj == 52 && n22 == "left_index1") return {"smplh", 0};
  if (nj == 55 && n22 == "jaw") return {"smplx", 10};
  return {"", 0};
}

void write_easymocap_smpl(const std::string& path, const FrameResult& r, const EasyMocapBody& body) {
  std::vector<double> poses = r.params.pose;
  poses[0] = poses[1] = poses[2] = 0.0;  // the global rotation lives in Rh
  ojson p{{"id", 0},
          {"Rh", ojson::array({vec(r.Rh, 3)})},
          {"Th", ojson::array({vec(r.Th, 3)})},
          {"poses", ojson::array({vec(poses.data(), poses.size())})},
          {"shapes", ojson::array({vec(r.params.betas.data(), r.params.betas.size())})}};
  // SMPL-X: EasyMocap appends the expression to the shape before skinning, so
  // it must be there: the face stage's coefficients, zeros past them (a result
  // without a face stage, or a refined take's, is the neutral face: what was fitted).
  if (body.expression > 0) {
    std::vector<double> e(static_cast<size_t>(body.expression), 0.0);
    size_t n = 0;
    if (r.result && mvfit_fit_result_expression(nullptr, 0, &n, r.result.get()) == 0 && n > 0) {
      std::vector<double> got(n);
      if (mvfit_fit_result_expression(got.data(), n, &n, r.result.get()) == 0)
        std::copy(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(std::min(n, e.size())), e.begin());
    }
    p["expression"] = ojson::array({ojson(e)});
  }
  write_json(path, ojson::array({p}));
}

void write_mvfit_frame(const std::string& path, const FrameResult& r, const Capture& cap,
                       const mvfit_layout* layout, bool fit, const std::string& offsets) {
  ojson d;
  d["format"] = "mvfit-frame-1";
  d["frame"] = r.frame;
  d["fitted"] = r.fitted;
  if (!r.skip_reason.empty()) d["skip_reason"] = r.skip_reason;
  d["layout"] = mvfit_layout_name(layout);
  d["cameras"] = cap.cameras;
  ojson kp = ojson::array();
  for (size_t k = 0; k < r.tri.size(); ++k) {
    const char* name = "";
    mvfit_layout_keypoint_name(&name, layout, static_cast<uint32_t>(k));
    const auto& t = r.tri[k];
    ojson views = ojson::array();
    for (size_t v = 0; v < cap.cameras.size(); ++v)
      if (t.view_mask & (uint64_t(1) << v)) views.push_back(cap.cameras[v]);
    kp.push_back({{"name", name},
                  {"position", vec(&r.points3d[3 * k], 3, 1e7)},
                  {"status", tri_status_name(t.status)},
                  {"confidence", num(t.confidence, 1e4)},
                  {"views", views},
                  {"reproj_error_px", num(t.reproj_error_px, 1e3)}});
  }
  d["keypoints3d"] = kp;
  if (fit && r.fitted) {
    const auto& p = r.params;
    d["betas"] = vec(p.betas.data(), p.betas.size());
    d["pose"] = vec(p.pose.data(), p.pose.size());
    d["trans"] = vec(p.trans.data(), 3);
    d["Rh"] = vec(r.Rh, 3);
    d["Th"] = vec(r.Th, 3);
    ojson joints = ojson::array();
    for (size_t j = 0; j < r.joints.size() / 3; ++j) joints.push_back(vec(&r.joints[3 * j], 3, 1e7));
    d["joints"] = joints;
    ojson mk = ojson::array();
    for (size_t k = 0; k < r.model_kp.size() / 3; ++k) mk.push_back(vec(&r.model_kp[3 * k], 3, 1e7));
    d["model_keypoints"] = mk;
    if (!offsets.empty()) d["offsets"] = offsets;
    ojson stages = ojson::array();
    for (const auto& s : r.stages) {
      ojson e = ojson::object();
      for (const auto& [k, v] : s.energies) e[k] = num(v, 1e9);
      stages.push_back({{"name", s.name}, {"status", s.status}, {"iterations", s.iterations},
                        {"time_ms", num(s.time_ms, 1e3)}, {"energies", e}});
    }
    d["diagnostics"] = {{"stages", stages},
                        {"median_reproj_error_px", num(r.reproj_px, 1e3)},
                        {"mpjpe_to_triangulation_mm", num(r.mpjpe_tri_mm, 1e3)},
                        {"keypoints_triangulated", r.triangulated}};
  } else {
    d["diagnostics"] = {{"keypoints_triangulated", r.triangulated}};
  }
  write_json(path, d, 1);
}

void write_summary_json(const std::string& path, const Summary& s, const Capture& cap,
                        const mvfit_layout* layout, const std::string& model_name, bool fit,
                        const std::string& offsets) {
  ojson d{{"format", "mvfit-summary-1"},
          {"command", fit ? "fit" : "triangulate"},
          {"mvfit_version", mvfit_version_string()},
          {"model", model_name},
          {"layout", mvfit_layout_name(layout)},
          {"cameras", cap.cameras},
          {"keypoint_folders", cap.folders},
          {"cameras_matched_by", cap.matched_by},
          {"frames", s.frames},
          {"fitted", s.fitted},
          {"skipped", s.skipped},
          {"median_reproj_error_px", num(s.median_reproj_px, 1e3)},
          {"median_mpjpe_to_triangulation_mm", num(s.median_mpjpe_tri_mm, 1e3)},
          {"frames_per_second", num(s.fps, 1e2)},
          {"seconds", num(s.seconds, 1e3)},
          {"offsets", offsets.empty() ? ojson(nullptr) : ojson(offsets)}};
  if (fit && !s.parts.empty()) {  // a whole-body layout: the error per part
    ojson parts = ojson::array();
    for (const PartSummary& p : s.parts)
      parts.push_back({{"part", p.name},
                       {"keypoints", p.keypoints},
                       {"attached", p.attached},
                       {"median_mpjpe_to_triangulation_mm", num(p.median_mm, 1e3)}});
    d["parts"] = parts;
  }
  write_json(path, d, 2);
}

}  // namespace mvcli
