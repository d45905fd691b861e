#include "diagnose.hpp"

#include <cmath>
#include <cstdio>

#include "core/layout/layout.hpp"
#include "metrics.hpp"

namespace bench {
namespace {

// Observation classes: against the exact projection of the detector's point.
enum Cls { kClean, kLow, kOutlier, kSwap, kNumCls };
const char* const kClsName[kNumCls] = {"clean (conf >= 0.5, < 20 px)", "low confidence (< 0.5, occluded)",
                                       "gross: outlier (>= 20 px)", "gross: left/right swap"};
constexpr double kGrossPx = 20.0;

struct ObsClass {
  std::vector<signed char> cls;  // [view][keypoint], -1 absent
  bool swapped_frame = false;
};

ObsClass classify(const CaptureFrame& fr, const mvfit::Rig& rig, const std::vector<int>& partner) {
  const int K = static_cast<int>(fr.keypoints.rows()), V = rig.size();
  ObsClass out;
  out.cls.assign(static_cast<size_t>(V * K), -1);
  for (int v = 0; v < V; ++v)
    for (int k = 0; k < K; ++k) {
      const double* o = &fr.obs[(static_cast<size_t>(v) * K + k) * 3];
      if (!(o[2] > 0)) continue;
      Eigen::Vector2d p;
      if (!rig[v].project(fr.keypoints.row(k).transpose(), &p)) continue;
      const double e = std::hypot(o[0] - p.x(), o[1] - p.y());
      Cls c = o[2] < 0.5 ? kLow : kClean;
      if (e >= kGrossPx) {
        c = kOutlier;
        Eigen::Vector2d q;
        const int m = partner[static_cast<size_t>(k)];
        if (m >= 0 && rig[v].project(fr.keypoints.row(m).transpose(), &q) &&
            std::hypot(o[0] - q.x(), o[1] - q.y()) < kGrossPx) {
          c = kSwap;
          out.swapped_frame = true;
        }
      }
      out.cls[static_cast<size_t>(v * K + k)] = static_cast<signed char>(c);
    }
  return out;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, std::isfinite(v) ? "%.1f" : "-", v);
  return b;
}

}  // namespace

std::string diagnose(const std::vector<Capture>& caps, const RigSpec& rig, const std::vector<VariantRun>& runs) {
  const mvfit::Layout layout = mvfit::builtin_layout("BODY_25");
  const int K = layout.size(), V = rig.rig.size();
  std::vector<int> partner(static_cast<size_t>(K), -1);
  for (const auto& [l, r] : lr_pairs(layout)) {
    partner[static_cast<size_t>(l)] = r;
    partner[static_cast<size_t>(r)] = l;
  }
  std::vector<std::vector<ObsClass>> cls(caps.size());
  for (size_t c = 0; c < caps.size(); ++c)
    for (const CaptureFrame& fr : caps[c].frames) cls[c].push_back(classify(fr, rig.rig, partner));
  std::string md;
  char b[512];

  md += "Per take (mean over frames, mm):\n\n| take | frames |";
  for (const VariantRun& r : runs) md += " " + r.name.substr(0, 1) + " 24 | " + r.name.substr(0, 1) + " 22 |";
  md += " triangulation |\n|---|---|";
  for (size_t i = 0; i < runs.size(); ++i) md += "---|---|";
  md += "---|\n";
  for (size_t c = 0; c < caps.size(); ++c) {
    md += "| " + caps[c].take + " | " + std::to_string(caps[c].frames.size()) + " |";
    std::vector<double> tri;
    for (const VariantRun& r : runs) {
      std::vector<double> a, h;
      tri.clear();
      for (const FrameScore& s : r.scores[c]) {
        if (std::isfinite(s.tri_mm)) tri.push_back(s.tri_mm);
        if (!s.ok) continue;
        a.push_back(s.joints_mm);
        double nh = 0;
        for (int j = 0; j < 22; ++j) nh += s.per_joint_mm[j] / 22;
        h.push_back(nh);
      }
      md += " " + fmt(mean(a)) + " | " + fmt(mean(h)) + " |";
    }
    md += " " + fmt(mean(tri)) + " |\n";
  }

  // Observation classes and what the (robust) triangulation kept, from the first run.
  long n[kNumCls] = {0}, kept[kNumCls] = {0};
  const VariantRun& r0 = runs.front();
  for (size_t c = 0; c < caps.size(); ++c)
    for (size_t f = 0; f < caps[c].frames.size(); ++f) {
      const FrameScore& s = r0.scores[c][f];
      for (int v = 0; v < V; ++v)
        for (int k = 0; k < K; ++k) {
          const int q = cls[c][f].cls[static_cast<size_t>(v * K + k)];
          if (q < 0) continue;
          ++n[q];
          if (static_cast<int>(s.view_mask.size()) == K && (s.view_mask[static_cast<size_t>(k)] >> v & 1u)) ++kept[q];
        }
    }
  md += "\n2D observations (against the exact projection of the detector's point) and the share the "
        "triangulation kept:\n\n| class | observations | kept by the triangulation |\n|---|---|---|\n";
  for (int q = 0; q < kNumCls; ++q) {
    std::snprintf(b, sizeof b, "| %s | %ld | %.1f %% |\n", kClsName[q], n[q], 100.0 * kept[q] / std::max(1L, n[q]));
    md += b;
  }

  // Per keypoint: triangulated vs fitted, split by a surviving gross error.
  md += "\nPer keypoint (mean, mm): triangulated and fitted keypoints against the detector's 3D points; "
        "'gross kept' = a gross 2D error among the views the triangulation used.\n\n| keypoint | gross kept (%) |"
        " tri | tri, clean | tri, gross kept |";
  for (const VariantRun& r : runs) md += " " + r.name.substr(0, 1) + " fit | " + r.name.substr(0, 1) + " fit, gross kept |";
  md += "\n|---|---|---|---|---|";
  for (size_t i = 0; i < runs.size(); ++i) md += "---|---|";
  md += "\n";
  for (int k = 0; k < K; ++k) {
    std::vector<double> tri, tri_clean, tri_gross;
    std::vector<std::vector<double>> fit(runs.size()), fit_gross(runs.size());
    long total = 0, gross = 0;
    for (size_t c = 0; c < caps.size(); ++c)
      for (size_t f = 0; f < caps[c].frames.size(); ++f) {
        const FrameScore& s = r0.scores[c][f];
        if (static_cast<int>(s.tri_kp_mm.size()) != K) continue;
        bool g = false;
        for (int v = 0; v < V; ++v) {
          const int q = cls[c][f].cls[static_cast<size_t>(v * K + k)];
          if ((q == kOutlier || q == kSwap) && static_cast<int>(s.view_mask.size()) == K &&
              (s.view_mask[static_cast<size_t>(k)] >> v & 1u))
            g = true;
        }
        const double t = s.tri_kp_mm[static_cast<size_t>(k)];
        if (std::isfinite(t)) {
          ++total;
          gross += g;
          tri.push_back(t);
          (g ? tri_gross : tri_clean).push_back(t);
        }
        for (size_t i = 0; i < runs.size(); ++i) {
          const FrameScore& si = runs[i].scores[c][f];
          if (static_cast<int>(si.fit_kp_mm.size()) != K || !std::isfinite(si.fit_kp_mm[static_cast<size_t>(k)])) continue;
          fit[i].push_back(si.fit_kp_mm[static_cast<size_t>(k)]);
          if (g) fit_gross[i].push_back(si.fit_kp_mm[static_cast<size_t>(k)]);
        }
      }
    std::snprintf(b, sizeof b, "| %s | %.1f | %s | %s | %s |", layout.keypoints[static_cast<size_t>(k)].c_str(),
                  100.0 * gross / std::max(1L, total), fmt(mean(tri)).c_str(), fmt(mean(tri_clean)).c_str(),
                  fmt(mean(tri_gross)).c_str());
    md += b;
    for (size_t i = 0; i < runs.size(); ++i) md += " " + fmt(mean(fit[i])) + " | " + fmt(mean(fit_gross[i])) + " |";
    md += "\n";
  }

  // Frames with a swapped view, and the frames next to them.
  md += "\nFrames by condition (22-joint mean, mm; 'near' = within 2 frames of a swapped one):\n\n| run | swapped "
        "frames | near | others |\n|---|---|---|---|\n";
  for (const VariantRun& r : runs) {
    std::vector<double> sw, near, other;
    for (size_t c = 0; c < caps.size(); ++c) {
      const size_t F = caps[c].frames.size();
      for (size_t f = 0; f < F; ++f) {
        const FrameScore& s = r.scores[c][f];
        if (!s.ok) continue;
        double nh = 0;
        for (int j = 0; j < 22; ++j) nh += s.per_joint_mm[j] / 22;
        bool nb = false;
        for (size_t g = f >= 2 ? f - 2 : 0; g <= std::min(F - 1, f + 2); ++g) nb |= g != f && cls[c][g].swapped_frame;
        (cls[c][f].swapped_frame ? sw : nb ? near : other).push_back(nh);
      }
    }
    std::snprintf(b, sizeof b, "| %s | %s (%zu) | %s (%zu) | %s (%zu) |\n", r.name.substr(0, 1).c_str(),
                  fmt(mean(sw)).c_str(), sw.size(), fmt(mean(near)).c_str(), near.size(), fmt(mean(other)).c_str(),
                  other.size());
    md += b;
  }

  // Bias and jitter per joint: e_f = truth - fit, bias = |mean_f e_f| per take.
  md += "\nPer joint (mm): mean error; |per-take mean error vector| (bias); mean |e - take mean| (what moves); "
        "the error of a centred 3- and 5-frame average of the fitted joints.\n\n| joint |";
  for (const VariantRun& r : runs) {
    const std::string v = r.name.substr(0, 1);
    md += " " + v + " | " + v + " bias | " + v + " moving | " + v + " avg3 | " + v + " avg5 |";
  }
  md += "\n|---|";
  for (size_t i = 0; i < runs.size(); ++i) md += "---|---|---|---|---|";
  md += "\n";
  std::vector<std::vector<double>> totals(runs.size(), std::vector<double>(5, 0.0));
  for (int j = 0; j <= 24; ++j) {
    md += j < 24 ? std::string("| ") + kJointNames[j] + " |" : "| mean, 22 joints (no hands) |";
    for (size_t i = 0; i < runs.size(); ++i) {
      if (j == 24) {
        for (double t : totals[i]) md += " " + fmt(t / 22) + " |";
        continue;
      }
      std::vector<double> err, bias, mov, a3, a5;
      for (size_t c = 0; c < caps.size(); ++c) {
        const auto& sc = runs[i].scores[c];
        const size_t F = sc.size();
        Eigen::Vector3d m = Eigen::Vector3d::Zero();
        int cnt = 0;
        for (size_t f = 0; f < F; ++f)
          if (sc[f].ok) {
            m += (sc[f].fit_joints.row(j) - caps[c].frames[f].joints.row(j)).transpose();
            ++cnt;
          }
        if (!cnt) continue;
        m /= cnt;
        bias.push_back(1e3 * m.norm());
        for (size_t f = 0; f < F; ++f) {
          if (!sc[f].ok) continue;
          const Eigen::Vector3d e = (sc[f].fit_joints.row(j) - caps[c].frames[f].joints.row(j)).transpose();
          err.push_back(1e3 * e.norm());
          mov.push_back(1e3 * (e - m).norm());
          for (int h : {1, 2}) {
            if (f < static_cast<size_t>(h) || f + h >= F) continue;
            Eigen::Vector3d avg = Eigen::Vector3d::Zero();
            bool ok = true;
            for (size_t g = f - h; g <= f + h; ++g) {
              ok &= sc[g].ok;
              if (ok) avg += sc[g].fit_joints.row(j).transpose();
            }
            if (!ok) continue;
            avg /= 2 * h + 1;
            (h == 1 ? a3 : a5).push_back(1e3 * (avg - caps[c].frames[f].joints.row(j).transpose()).norm());
          }
        }
      }
      const double vals[5] = {mean(err), mean(bias), mean(mov), mean(a3), mean(a5)};
      for (int q = 0; q < 5; ++q) {
        md += " " + fmt(vals[q]) + " |";
        if (j < 22) totals[i][static_cast<size_t>(q)] += vals[q];
      }
    }
    md += "\n";
  }
  return md;
}

}  // namespace bench
