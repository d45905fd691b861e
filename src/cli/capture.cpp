// Reading --keypoints: camera folders matched to the calibration, per-frame JSON
// files matched across cameras by the frame number in their names, one person
// per view chosen consistently across views.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "overlays.hpp"
#include "pipeline.hpp"

namespace fs = std::filesystem;

namespace mvcli {
namespace {

using People = std::vector<std::vector<double>>;  // candidates, each K x 3

long frame_number(const std::string& stem) {
  // The last run of digits in the file name (cam01.0012, x_000000000012_keypoints).
  long n = -1;
  for (size_t i = stem.size(); i-- > 0;)
    if (std::isdigit(static_cast<unsigned char>(stem[i]))) {
      size_t j = i;
      while (j > 0 && std::isdigit(static_cast<unsigned char>(stem[j - 1]))) --j;
      n = std::stol(stem.substr(j, i - j + 1));
      break;
    }
  return n;
}

// OpenPose (people[].pose_keypoints_2d) or EasyMocap (annots[].keypoints, or a
// top-level list) file; exit kInput naming the file and what is wrong.
People read_people(const std::string& path, int K) {
  std::ifstream in(path);
  if (!in) die(kInput, path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(ss.str());
  } catch (const std::exception& e) {
    die(kInput, path + ": not valid JSON (" + e.what() + ")");
  }
  People out;
  auto take = [&](const nlohmann::json& flat, const char* key) {
    if (!flat.is_array()) die(kInput, path + ": " + key + " is not an array");
    std::vector<double> kp;
    for (const auto& x : flat) {
      if (x.is_array()) {  // EasyMocap: [[x, y, c], ...]
        for (const auto& y : x) {
          if (!y.is_number()) die(kInput, path + ": " + key + " holds a non-number");
          kp.push_back(y.get<double>());
        }
      } else {
        if (!x.is_number()) die(kInput, path + ": " + key + " holds a non-number");
        kp.push_back(x.get<double>());
      }
    }
    if (kp.empty()) return;
    if (static_cast<int>(kp.size()) != 3 * K)
      die(kInput, path + ": " + key + " has " + std::to_string(kp.size()) + " values, the layout needs " +
                      std::to_string(3 * K) + " (" + std::to_string(K) + " keypoints x 3); wrong --layout?");
    for (double v : kp)
      if (!std::isfinite(v)) die(kInput, path + ": " + key + " holds a non-finite value");
    out.push_back(std::move(kp));
  };
  if (doc.is_object() && doc.contains("people")) {
    if (!doc["people"].is_array()) die(kInput, path + ": people is not an array");
    for (const auto& p : doc["people"]) {
      if (!p.is_object() || !p.contains("pose_keypoints_2d"))
        die(kInput, path + ": a person has no pose_keypoints_2d");
      take(p["pose_keypoints_2d"], "pose_keypoints_2d");
    }
  } else if ((doc.is_object() && doc.contains("annots")) || doc.is_array()) {
    const auto& list = doc.is_array() ? doc : doc["annots"];
    if (!list.is_array()) die(kInput, path + ": annots is not an array");
    for (const auto& p : list) {
      if (!p.is_object() || !p.contains("keypoints")) die(kInput, path + ": an annotation has no keypoints");
      take(p["keypoints"], "keypoints");
    }
  } else {
    die(kInput, path + ": neither OpenPose (people) nor EasyMocap (annots) keypoints");
  }
  return out;
}

double total_confidence(const std::vector<double>& kp) {
  double s = 0;
  for (size_t i = 2; i < kp.size(); i += 3) s += kp[i];
  return s;
}

// Per view, the candidate that agrees with the others: start from the most
// confident candidate in each view, triangulate, then in every view with
// several candidates keep the one closest (median px) to the reprojection.
void choose(const mvfit_rig* rig, const std::vector<People>& views, int K, const std::string& person,
            std::vector<double>& out) {
  const size_t V = views.size();
  out.assign(V * K * 3, 0.0);
  std::vector<int> pick(V, -1);
  if (person != "auto") {
    int n = std::stoi(person);
    for (size_t v = 0; v < V; ++v) pick[v] = n < static_cast<int>(views[v].size()) ? n : -1;
  } else {
    for (size_t v = 0; v < V; ++v) {
      double best = -1;
      for (size_t p = 0; p < views[v].size(); ++p)
        if (total_confidence(views[v][p]) > best) {
          best = total_confidence(views[v][p]);
          pick[v] = static_cast<int>(p);
        }
    }
  }
  auto fill = [&] {
    for (size_t v = 0; v < V; ++v)
      if (pick[v] >= 0) std::copy(views[v][pick[v]].begin(), views[v][pick[v]].end(), out.begin() + v * K * 3);
      else std::fill(out.begin() + v * K * 3, out.begin() + (v + 1) * K * 3, 0.0);
  };
  fill();
  bool ambiguous = false;
  for (const auto& c : views) ambiguous = ambiguous || c.size() > 1;
  if (person != "auto" || !ambiguous) return;
  for (int round = 0; round < 2; ++round) {
    std::vector<double> pts(3 * K), px(2 * K);
    std::vector<mvfit_triangulated_info> info(K);
    if (mvfit_triangulate(pts.data(), info.data(), K, rig, out.data(), V, K, nullptr) != 0) return;
    for (int k = 0; k < K; ++k) if (info[k].status != MVFIT_TRI_OK) pts[3 * k] = pts[3 * k + 1] = pts[3 * k + 2] = 0;
    for (size_t v = 0; v < V; ++v) {
      if (views[v].size() < 2) continue;
      if (mvfit_rig_project(px.data(), nullptr, rig, v, pts.data(), K) != 0) return;
      double best = 1e300;
      for (size_t p = 0; p < views[v].size(); ++p) {
        std::vector<double> e;
        for (int k = 0; k < K; ++k) {
          const double* o = &views[v][p][3 * k];
          if (info[k].status == MVFIT_TRI_OK && o[2] > 0.1 && std::isfinite(px[2 * k]))
            e.push_back(std::hypot(o[0] - px[2 * k], o[1] - px[2 * k + 1]));
        }
        double m = e.size() >= 3 ? median(e) : 1e299;
        if (m < best) {
          best = m;
          pick[v] = static_cast<int>(p);
        }
      }
    }
    fill();
  }
}

}  // namespace

Capture read_capture(const InputArgs& in, const mvfit_rig* rig, const mvfit_layout* layout) {
  Capture cap;
  size_t V = 0;
  check(mvfit_rig_camera_count(&V, rig), kInternal, "rig");
  for (size_t v = 0; v < V; ++v) {
    mvfit_camera_desc d;
    check(mvfit_rig_camera(&d, rig, v), kInternal, "rig");
    cap.cameras.push_back(d.name);
  }
  uint32_t K = 0;
  check(mvfit_layout_num_keypoints(&K, layout), kInternal, "layout");
  cap.num_keypoints = static_cast<int>(K);

  std::error_code ec;
  if (!fs::exists(in.keypoints, ec)) die(kInput, "--keypoints " + in.keypoints + ": no such folder");
  if (!fs::is_directory(in.keypoints, ec)) die(kInput, "--keypoints " + in.keypoints + ": not a folder");
  std::vector<std::string> dirs;
  for (const auto& e : fs::directory_iterator(in.keypoints, ec))
    if (e.is_directory()) {
      bool has_json = false;
      for (const auto& f : fs::directory_iterator(e.path(), ec))
        if (f.path().extension() == ".json") { has_json = true; break; }
      if (has_json) dirs.push_back(e.path().string());
    }
  if (dirs.empty())
    die(kInput, "--keypoints " + in.keypoints + ": no camera sub-folders with .json files");
  cap.folders = match_folders(cap.cameras, dirs, "--keypoints", in.keypoints, &cap.matched_by);

  // Frame range A:B (B exclusive) on the file frame numbers.
  long lo = 0, hi = -1;
  if (!in.frames.empty()) {
    size_t colon = in.frames.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      if (colon > 0) lo = std::stol(in.frames.substr(0, colon));
      if (colon + 1 < in.frames.size()) hi = std::stol(in.frames.substr(colon + 1));
    } catch (const std::exception&) {
      die(kUsage, "--frames " + in.frames + ": expected A:B (e.g. 0:100, 10:, :50)");
    }
  }
  std::map<long, std::vector<std::string>> files;  // frame -> path per view
  for (size_t v = 0; v < V; ++v)
    for (const auto& e : fs::directory_iterator(cap.folders[v], ec)) {
      if (e.path().extension() != ".json") continue;
      long n = frame_number(e.path().stem().string());
      if (n < 0) die(kInput, e.path().string() + ": no frame number in the file name");
      if (n < lo || (hi >= 0 && n >= hi)) continue;
      auto& slot = files[n];
      slot.resize(V);
      if (!slot[v].empty()) die(kInput, e.path().string() + ": frame " + std::to_string(n) + " appears twice in " + cap.folders[v]);
      slot[v] = e.path().string();
    }
  if (files.empty())
    die(kInput, "--keypoints " + in.keypoints + ": no frames" + (in.frames.empty() ? "" : " in --frames " + in.frames));
  for (auto& [n, paths] : files) {
    check_interrupted();
    std::vector<People> views(V);
    for (size_t v = 0; v < V; ++v)
      if (!paths[v].empty()) views[v] = read_people(paths[v], cap.num_keypoints);
    std::vector<double> kp;
    choose(rig, views, cap.num_keypoints, in.person, kp);
    cap.frame_numbers.push_back(n);
    cap.kp2d.push_back(std::move(kp));
  }
  return cap;
}

}  // namespace mvcli
