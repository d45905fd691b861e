#include "overlays.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "writers.hpp"

namespace fs = std::filesystem;

namespace mvcli {
namespace {

std::string key_of(const std::string& name) {
  std::string k;
  for (char c : name)
    if (std::isalnum(static_cast<unsigned char>(c))) k += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (k.size() > 4 && k.compare(k.size() - 4, 4, "json") == 0) k.resize(k.size() - 4);
  return k;
}

}  // namespace

std::vector<std::string> match_folders(const std::vector<std::string>& cameras,
                                       std::vector<std::string> folders, const std::string& what,
                                       const std::string& root, std::string* how) {
  std::sort(folders.begin(), folders.end());
  std::vector<std::string> out(cameras.size());
  bool by_name = true;
  for (size_t c = 0; c < cameras.size() && by_name; ++c) {
    int hits = 0;
    for (const auto& f : folders)
      if (key_of(fs::path(f).filename().string()) == key_of(cameras[c])) {
        out[c] = f;
        ++hits;
      }
    by_name = hits == 1;
  }
  if (by_name) {
    if (how) *how = "name";
    return out;
  }
  if (folders.size() != cameras.size())
    die(kInput, what + " " + root + ": camera count mismatch: the calibration has " +
                    std::to_string(cameras.size()) + " cameras but there are " +
                    std::to_string(folders.size()) + " camera folders, and their names do not match");
  if (how) *how = "order";
  return folders;
}

Overlays::Overlays(const mvfit_rig* rig, const Capture& cap, const std::string& images_root,
                   bool wireframe)
    : rig_(rig), wireframe_(wireframe) {
  for (size_t v = 0; v < cap.cameras.size(); ++v) {
    mvfit_camera_desc d;
    check(mvfit_rig_camera(&d, rig, v), kInternal, "camera");
    cams_.push_back(d);
  }
  images_.resize(cap.cameras.size());
  if (images_root.empty()) return;
  std::error_code ec;
  if (!fs::is_directory(images_root, ec)) die(kInput, "--images " + images_root + ": not a folder");
  std::vector<std::string> dirs;
  for (const auto& e : fs::directory_iterator(images_root, ec))
    if (e.is_directory()) dirs.push_back(e.path().string());
  auto matched = match_folders(cap.cameras, dirs, "--images", images_root, nullptr);
  for (size_t v = 0; v < matched.size(); ++v) {
    for (const auto& e : fs::directory_iterator(matched[v], ec)) {
      std::string x = e.path().extension().string();
      std::transform(x.begin(), x.end(), x.begin(), ::tolower);
      if (x == ".png" || x == ".jpg" || x == ".jpeg") images_[v].push_back(e.path().string());
    }
    std::sort(images_[v].begin(), images_[v].end());
    if (images_[v].empty()) die(kInput, "--images " + matched[v] + ": no PNG or JPEG images");
  }
}

void Overlays::write(const OutputDir& out, const FrameResult& r, const std::vector<double>& verts,
                     const BodyEval& body, const std::vector<double>& kp2d, const double* rgb, bool over_previous) {
  const size_t nv = verts.size() / 3;
  const int K = body.num_keypoints();
  std::vector<double> px(2 * nv), cam(3 * nv), fit_px(2 * K);
  // Fitted keypoints that are NaN (unattached) are projected from the origin and
  // then blanked.
  std::vector<double> mk = r.model_kp;
  for (double& x : mk) if (!std::isfinite(x)) x = 0;
  for (size_t v = 0; v < cams_.size(); ++v) {
    const auto& d = cams_[v];
    check(mvfit_rig_project(px.data(), nullptr, rig_, v, verts.data(), nv), kInternal, "project");
    for (size_t i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c)
        cam[3 * i + c] = d.rotation[3 * c] * verts[3 * i] + d.rotation[3 * c + 1] * verts[3 * i + 1] +
                         d.rotation[3 * c + 2] * verts[3 * i + 2] + d.translation[c];
    check(mvfit_rig_project(fit_px.data(), nullptr, rig_, v, mk.data(), K), kInternal, "project");
    for (int k = 0; k < K; ++k)
      if (!std::isfinite(r.model_kp[3 * k])) fit_px[2 * k] = fit_px[2 * k + 1] = kNaN;
    mvfit_overlay_options o = MVFIT_OVERLAY_OPTIONS_INIT;
    o.width = d.width > 0 ? d.width : 1920;
    o.height = d.height > 0 ? d.height : 1080;
    o.wireframe = wireframe_;
    if (rgb)
      for (int c = 0; c < 3; ++c) o.mesh_color[c] = rgb[c];
    std::string bg;
    std::string path = out.file("overlays/" + frame_name(r.frame) + "_" + d.name + ".png");
    if (over_previous) {
      bg = path;
      o.background = bg.c_str();
    } else if (!images_[v].empty()) {
      if (r.frame < 0 || static_cast<size_t>(r.frame) >= images_[v].size())
        die(kInput, "--images: camera " + std::string(d.name) + " has no image for frame " +
                        std::to_string(r.frame) + " (" + std::to_string(images_[v].size()) + " images)");
      bg = images_[v][r.frame];
      o.background = bg.c_str();
    }
    check(mvfit_overlay_write(path.c_str(), &o, px.data(), cam.data(), static_cast<uint32_t>(nv),
                              body.faces().data(), static_cast<uint32_t>(body.faces().size() / 3),
                              &kp2d[v * K * 3], K, body.edges().data(),
                              static_cast<uint32_t>(body.edges().size() / 2), fit_px.data()),
          bg.empty() || over_previous ? kOutput : kInput, bg.empty() ? path : bg);
  }
}

}  // namespace mvcli
