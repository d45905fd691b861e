#include "frame_eval.hpp"

#include <algorithm>
#include <cmath>

#include "offsets.hpp"
#include "writers.hpp"

namespace mvcli {

FrameEmitter::FrameEmitter(const Capture& cap, const mvfit_rig* rig, const mvfit_layout* layout,
                           const mvfit_model* model, const InputArgs& in, const OutputArgs& oa, const RunOptions& ro,
                           const OutputDir& out)
    : cap_(cap), rig_(rig), layout_(layout), model_(model), in_(in), oa_(oa), ro_(ro), out_(out), body_(model, layout), body_kind_(easymocap_body(model)) {
  if (ro.fit && oa.overlay_every > 0)
    overlays_ = std::make_unique<Overlays>(rig, cap, ro.images ? ro.images : "", oa.wireframe);
}

FrameEmitter::~FrameEmitter() = default;

void FrameEmitter::make_folders() const {
  for (const char* d : {"keypoints3d/.", "frames/."}) out_.file(d);
  if (!ro_.fit) return;
  out_.file("smpl/.");
  if (oa_.meshes != "none") out_.file("meshes/.");
  if (overlays_) out_.file("overlays/.");
}

void FrameEmitter::evaluate(FrameResult& r) const {
  const size_t K = static_cast<size_t>(cap_.num_keypoints), V = cap_.cameras.size();
  const mvfit_fit_result* res = r.result.get();
  size_t nb = 0;
  check(mvfit_fit_result_params(res, nullptr, 0, &nb, nullptr, nullptr), kInternal, "fit params");
  r.params.betas.assign(nb, 0.0);
  check(mvfit_fit_result_params(res, r.params.betas.data(), nb, &nb, nullptr, r.params.trans.data()),
        kInternal, "fit params");
  // The pose of any skeleton: J from the result (the model's), never assumed.
  size_t nj = 0;
  check(mvfit_fit_result_pose(nullptr, 0, &nj, res), kInternal, "fit pose");
  r.params.pose.assign(3 * nj, 0.0);
  check(mvfit_fit_result_pose(r.params.pose.data(), nj, &nj, res), kInternal, "fit pose");
  size_t ne = 0;
  check(mvfit_fit_result_expression(nullptr, 0, &ne, res), kInternal, "fit expression");
  r.params.expression.assign(ne, 0.0);
  if (ne > 0) check(mvfit_fit_result_expression(r.params.expression.data(), ne, &ne, res), kInternal, "fit expression");
  check(mvfit_fit_result_easymocap(res, r.Rh, r.Th, nullptr), kInternal, "EasyMocap conversion");
  r.joints.assign(3 * nj, 0.0);
  check(mvfit_fit_result_joints(res, r.joints.data(), r.joints.size()), kInternal, "fitted joints");
  r.model_kp.assign(3 * K, 0.0);
  check(mvfit_fit_result_keypoints(res, r.model_kp.data(), r.model_kp.size(), nullptr), kInternal, "fitted keypoints");
  if (ro_.offsets) apply_offsets(ro_.offsets, model_, layout_, r);
  if (ro_.markers) {
    size_t m = 0;
    check(mvfit_marker_set_count(&m, ro_.markers), kInternal, "markers");
    r.markers.assign(3 * m, 0.0);
    check(mvfit_marker_set_positions(r.markers.data(), m, nullptr, ro_.markers, r.params.betas.data(), nb,
                                     r.params.pose.data(), r.params.trans.data()),
          kInternal, "markers");
  }

  // Reprojection: the fitted keypoints through every camera against the
  // confident detections (>= 0.3: what a person would call a detection).
  const double cmin = std::max(in_.min_confidence, 0.3);
  const std::vector<double>& kp2d = r.kp2d;
  std::vector<double> pts = r.model_kp, px(2 * K), all;
  for (double& x : pts) if (!std::isfinite(x)) x = 0;
  std::vector<std::vector<double>> per_kp(K);
  r.reproj_cam_px.assign(V, kNaN);
  for (size_t v = 0; v < V; ++v) {
    check(mvfit_rig_project(px.data(), nullptr, rig_, v, pts.data(), K), kInternal, "project");
    std::vector<double> cam;
    for (size_t k = 0; k < K; ++k) {
      const double* o = &kp2d[(v * K + k) * 3];
      if (!(o[2] >= cmin) || !std::isfinite(r.model_kp[3 * k]) || !std::isfinite(px[2 * k])) continue;
      const double e = std::hypot(px[2 * k] - o[0], px[2 * k + 1] - o[1]);
      cam.push_back(e);
      per_kp[k].push_back(e);
      all.push_back(e);
    }
    r.reproj_cam_px[v] = median(cam);
  }
  r.reproj_px = median(all);
  r.kp_reproj_px.assign(K, kNaN);
  for (size_t k = 0; k < K; ++k) r.kp_reproj_px[k] = median(per_kp[k]);
  // The fitted keypoints against the triangulation.
  r.kp_err_mm.assign(K, kNaN);
  double sum = 0;
  int n = 0;
  for (size_t k = 0; k < K; ++k) {
    if (r.tri[k].status != MVFIT_TRI_OK || !std::isfinite(r.model_kp[3 * k])) continue;
    double d2 = 0;
    for (int c = 0; c < 3; ++c) d2 += std::pow(r.model_kp[3 * k + c] - r.points3d[3 * k + c], 2);
    r.kp_err_mm[k] = 1000.0 * std::sqrt(d2);
    sum += r.kp_err_mm[k];
    ++n;
  }
  r.mpjpe_tri_mm = n ? sum / n : kNaN;
}

void FrameEmitter::emit(FrameResult& r) const {
  if (r.fitted) evaluate(r);
  const std::string name = frame_name(r.frame) + ".json";
  write_easymocap_keypoints3d(out_.file("keypoints3d/" + name), r);
  write_mvfit_frame(out_.file("frames/" + name), r, cap_, layout_, ro_.fit, ro_.offsets_path);
  if (!r.fitted) return;
  write_easymocap_smpl(out_.file("smpl/" + name), r, body_kind_);
  const bool mesh = oa_.meshes != "none";
  const bool overlay = overlays_ && r.index % static_cast<size_t>(oa_.overlay_every) == 0;
  if (!mesh && !overlay) return;  // the full mesh only for the outputs that show it
  size_t nv = 0;
  check(mvfit_fit_result_vertices(r.result.get(), nullptr, 0, &nv), kInternal, "fitted mesh");
  std::vector<double> verts(3 * nv);
  check(mvfit_fit_result_vertices(r.result.get(), verts.data(), verts.size(), &nv), kInternal, "fitted mesh");
  if (mesh) {
    std::string p = out_.file("meshes/" + frame_name(r.frame) + "." + oa_.meshes);
    check(mvfit_mesh_write(p.c_str(), oa_.meshes == "obj" ? MVFIT_MESH_OBJ : MVFIT_MESH_PLY, verts.data(),
                           static_cast<uint32_t>(nv), body_.faces().data(),
                           static_cast<uint32_t>(body_.faces().size() / 3)),
          kOutput, p);
  }
  if (overlay) overlays_->write(out_, r, verts, body_, r.kp2d);
}

}  // namespace mvcli
