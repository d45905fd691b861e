#include "scene.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace mvcli {
namespace {

// SMPL joints used by the motions.
enum J { kPelvis = 0, kLHip = 1, kRHip = 2, kSpine1 = 3, kLKnee = 4, kRKnee = 5, kSpine2 = 6,
         kLAnkle = 7, kRAnkle = 8, kSpine3 = 9, kNeck = 12, kLCollar = 13, kRCollar = 14,
         kHead = 15, kLShoulder = 16, kRShoulder = 17, kLElbow = 18, kRElbow = 19 };

void set(Params& p, int joint, double x, double y, double z) {
  p.pose[3 * joint] = x;
  p.pose[3 * joint + 1] = y;
  p.pose[3 * joint + 2] = z;
}

// Model frame: y up, +z front, +x the person's left. Knee flexion is +x,
// hip flexion (thigh forward) is -x, a forward bend of the spine is +x.
void relaxed_arms(Params& p, double swing_l, double swing_r) {
  set(p, kLShoulder, swing_l, 0.0, -1.15);
  set(p, kRShoulder, swing_r, 0.0, 1.15);
  set(p, kLElbow, 0.0, -0.25, 0.0);
  set(p, kRElbow, 0.0, 0.25, 0.0);
}

Params walk(int nj, double t, double T) {
  Params p(nj);
  double ph = 2 * M_PI * 1.6 * t;  // ~1.6 strides per second
  set(p, kLHip, -0.45 * std::sin(ph), 0, 0.03);
  set(p, kRHip, 0.45 * std::sin(ph), 0, -0.03);
  set(p, kLKnee, 0.15 + 0.55 * std::max(0.0, std::sin(ph + 1.2)), 0, 0);
  set(p, kRKnee, 0.15 + 0.55 * std::max(0.0, -std::sin(ph + 1.2)), 0, 0);
  set(p, kLAnkle, -0.1 * std::sin(ph), 0, 0);
  set(p, kRAnkle, 0.1 * std::sin(ph), 0, 0);
  set(p, kSpine2, 0.05, 0.08 * std::sin(ph), 0);
  relaxed_arms(p, 0.35 * std::sin(ph), -0.35 * std::sin(ph));
  (void)T;
  return p;
}

Params reach(int nj, double t, double T) {
  Params p(nj);
  double s = 0.5 - 0.5 * std::cos(2 * M_PI * t / T);  // 0 -> 1 -> 0
  set(p, kSpine1, 0.25 * s, 0.0, 0.0);
  set(p, kSpine2, 0.15 * s, 0.1 * s, 0.0);
  // Right arm forward and up, left arm out to the side.
  set(p, kRShoulder, 0.0, 1.3 * s, 1.15 * (1 - s));
  set(p, kRElbow, 0.0, 0.6 * (1 - s), 0.0);
  set(p, kLShoulder, 0.0, -0.4 * s, -1.15 + 0.9 * s);
  set(p, kLElbow, 0.0, -0.3 - 0.5 * s, 0.0);
  set(p, kLKnee, 0.1 * s, 0, 0);
  set(p, kRKnee, 0.1 * s, 0, 0);
  set(p, kHead, 0.2 * s, 0.2 * s, 0);
  return p;
}

Params squat(int nj, double t, double T) {
  Params p(nj);
  double s = 0.5 - 0.5 * std::cos(2 * M_PI * t / T);
  set(p, kLHip, -1.25 * s, 0, 0.12 * s);
  set(p, kRHip, -1.25 * s, 0, -0.12 * s);
  set(p, kLKnee, 1.9 * s, 0, 0);
  set(p, kRKnee, 1.9 * s, 0, 0);
  set(p, kLAnkle, -0.55 * s, 0, 0);
  set(p, kRAnkle, -0.55 * s, 0, 0);
  set(p, kSpine1, 0.35 * s, 0, 0);
  // Arms forward for balance.
  set(p, kRShoulder, 0.0, 1.2 * s, 1.15 * (1 - s));
  set(p, kLShoulder, 0.0, -1.2 * s, -1.15 * (1 - s));
  return p;
}

// The motions pose SMPL's body joints by index: a model must have them first
// (SMPL, SMPL-H and SMPL-X do), else the demo says so rather than pose others.
void require_smpl_body(const mvfit_model* model) {
  static const char* const body[] = {"pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee",
                                     "spine2", "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot",
                                     "neck", "left_collar", "right_collar", "head", "left_shoulder",
                                     "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist"};
  const char* mname = "";
  mvfit_model_name(model, &mname);
  const int nj = mvfit_model_num_joints(model);
  for (int j = 0; j < 22; ++j) {
    const char* n = "";
    if (j < nj) mvfit_model_joint_name(model, j, &n);
    if (j >= nj || std::string(n) != body[j])
      die(kInput, std::string("--model: model '") + mname + "' has " +
                      (j >= nj ? "no joint " + std::to_string(j) : "'" + std::string(n) + "' as joint " + std::to_string(j)) +
                      ", not SMPL's '" + body[j] + "': the demo poses SMPL's 22 body joints (SMPL, SMPL-H, SMPL-X)");
  }
}

// A finger joint of a model with hands (SMPL-H / SMPL-X names: left_index1,
// ..., right_thumb3): its index, side (+1 left) and place in the finger.
struct Finger {
  int joint, side, finger, segment;
};

std::vector<Finger> finger_joints(const mvfit_model* model) {
  static const char* names[] = {"index", "middle", "pinky", "ring", "thumb"};
  std::vector<Finger> out;
  for (int side = 0; side < 2; ++side)
    for (int f = 0; f < 5; ++f)
      for (int seg = 1; seg <= 3; ++seg) {
        const std::string n = std::string(side ? "right_" : "left_") + names[f] + std::to_string(seg);
        int32_t j = -1;
        if (mvfit_model_joint_find(model, n.c_str(), &j) == 0) out.push_back({j, side ? -1 : 1, f, seg - 1});
      }
  return out;
}

// The fingers curl and open (towards the palm: about -z on the left hand, +z
// on the right, in the T pose's palm-down frame), each with its own phase; the
// thumb folds across the palm.
void move_fingers(Params& p, const std::vector<Finger>& fingers, double t) {
  for (const Finger& f : fingers) {
    const double c = 0.25 + 0.2 * std::sin(2 * M_PI * 0.8 * t + f.finger);
    double* r = &p.pose[3 * static_cast<size_t>(f.joint)];
    if (f.finger == 4) {
      r[1] = -f.side * 0.3 * c;
      r[2] = -f.side * 0.4 * c;
    } else {
      r[2] = -f.side * c * (1.0 + 0.2 * f.finger - 0.2 * f.segment);
    }
  }
}

// Rotation matrix (row-major) -> axis-angle through the public API.
void matrix_to_aa(const double R[9], double* aa) {
  check(mvfit_rotation_from_matrix(aa, R), kInternal, "rotation");
}

void mat_mul(const double A[9], const double B[9], double C[9]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      C[3 * r + c] = 0;
      for (int k = 0; k < 3; ++k) C[3 * r + c] += A[3 * r + k] * B[3 * k + c];
    }
}

// Global orientation: model y-up -> world z-up, then a heading about world z.
void orient(Params& p, double yaw) {
  const double Rx[9] = {1, 0, 0, 0, 0, -1, 0, 1, 0};  // +90 deg about x: y -> z
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double Rz[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  double R[9];
  mat_mul(Rz, Rx, R);
  matrix_to_aa(R, p.pose.data());
}

mvfit_camera_desc make_camera(int i, double azimuth) {
  mvfit_camera_desc d;
  check(mvfit_camera_desc_init(&d), kInternal, "camera");
  std::snprintf(d.name, sizeof d.name, "cam_%02d", i + 1);
  d.width = 1280;
  d.height = 720;
  d.fx = d.fy = 1000.0;
  d.cx = 640.0;
  d.cy = 360.0;
  d.distortion_model = MVFIT_DISTORTION_OPENCV;
  d.distortion[0] = -0.04;  // a little barrel distortion, as real lenses have
  d.distortion[1] = 0.01;
  const double C[3] = {4.5 * std::cos(azimuth), 4.5 * std::sin(azimuth), 1.7};
  const double target[3] = {0, 0, 0.9};
  double z[3] = {target[0] - C[0], target[1] - C[1], target[2] - C[2]};
  double n = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
  for (double& v : z) v /= n;
  // x = z cross up (right), y = z cross x (down): OpenCV's camera axes.
  double x[3] = {z[1] * 1 - z[2] * 0, z[2] * 0 - z[0] * 1, 0};
  n = std::sqrt(x[0] * x[0] + x[1] * x[1]);
  x[0] /= n;
  x[1] /= n;
  double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
  for (int c = 0; c < 3; ++c) {
    d.rotation[c] = x[c];
    d.rotation[3 + c] = y[c];
    d.rotation[6 + c] = z[c];
  }
  for (int r = 0; r < 3; ++r)
    d.translation[r] = -(d.rotation[3 * r] * C[0] + d.rotation[3 * r + 1] * C[1] + d.rotation[3 * r + 2] * C[2]);
  return d;
}

}  // namespace

Scene make_scene(const mvfit_model* model, const mvfit_layout* layout, const BodyEval& body,
                 const DemoArgs& a) {
  Scene sc;
  std::vector<mvfit_camera_desc> cams;
  for (int i = 0; i < 4; ++i) cams.push_back(make_camera(i, M_PI / 4 + i * M_PI / 2 + 0.2 * (i % 2)));
  mvfit_rig* rig = nullptr;
  check(mvfit_rig_new(&rig, cams.data(), cams.size()), kInternal, "demo rig");
  sc.rig.reset(rig);
  for (auto& c : cams) sc.camera_names.push_back(c.name);

  std::mt19937 rng(a.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  // A person who is not the mean shape (beta ~ N(0, 0.8^2) on the first 4).
  std::vector<double> betas(mvfit_model_num_betas(model), 0.0);
  for (size_t i = 0; i < betas.size() && i < 4; ++i) betas[i] = 0.8 * gauss(rng);

  require_smpl_body(model);
  const int nj = body.num_joints();
  const std::vector<Finger> fingers = finger_joints(model);
  sc.layout_name = mvfit_layout_name(layout);
  sc.motions = {"walk", "reach", "squat"};
  const int per = std::max(2, static_cast<int>(std::lround(a.seconds * a.fps)));
  sc.num_keypoints = body.num_keypoints();
  const int K = sc.num_keypoints, V = 4;
  for (int m = 0; m < 3; ++m)
    for (int f = 0; f < per; ++f) {
      double t = f / a.fps, T = per / a.fps;
      Params p = m == 0 ? walk(nj, t, T) : m == 1 ? reach(nj, t, T) : squat(nj, t, T);
      move_fingers(p, fingers, t);
      p.betas = betas;
      double yaw = m == 0 ? M_PI / 2 : (m == 1 ? 0.6 : -2.2);
      orient(p, yaw);
      // Walk crosses the floor along +x; the others stay near the centre.
      double x = m == 0 ? -0.8 + 1.6 * t / T : 0.1;
      // Feet on the floor (z = 0.08 for the lowest ankle): measure, then shift.
      std::vector<double> joints;
      body.evaluate(p, nullptr, &joints, nullptr);
      double lowest = std::min(joints[3 * kLAnkle + 2], joints[3 * kRAnkle + 2]);
      p.trans = {x, m == 0 ? 0.0 : -0.1, 0.08 - lowest};
      sc.truth.push_back(p);
      sc.motion_of_frame.push_back(m);

      std::vector<double> kp3;
      body.evaluate(p, nullptr, nullptr, &kp3);
      std::vector<double> obs(static_cast<size_t>(V) * K * 3, 0.0), px(2 * K);
      // Project attached keypoints (NaN ones stay undetected).
      std::vector<double> pts(3 * K, 0.0);
      for (int k = 0; k < 3 * K; ++k) pts[k] = std::isfinite(kp3[k]) ? kp3[k] : 0.0;
      for (int v = 0; v < V; ++v) {
        check(mvfit_rig_project(px.data(), nullptr, sc.rig.get(), v, pts.data(), K), kInternal, "project");
        for (int k = 0; k < K; ++k) {
          double* o = &obs[(static_cast<size_t>(v) * K + k) * 3];
          double u = px[2 * k], w = px[2 * k + 1];
          if (!std::isfinite(kp3[3 * k]) || !std::isfinite(u) || u < 0 || w < 0 || u >= 1280 || w >= 720)
            continue;  // outside the image: not detected (0, 0, 0)
          double r = uni(rng);
          if (r < a.miss_rate * 0.5) continue;  // missed outright
          if (r < a.miss_rate) {
            // A confused detection: far off, low confidence.
            o[0] = u + 40 * gauss(rng);
            o[1] = w + 40 * gauss(rng);
            o[2] = 0.05 + 0.15 * uni(rng);
            continue;
          }
          o[0] = u + a.noise_px * gauss(rng);
          o[1] = w + a.noise_px * gauss(rng);
          o[2] = 0.6 + 0.38 * uni(rng);
        }
      }
      sc.kp2d.push_back(std::move(obs));
    }
  return sc;
}

void write_scene_inputs(const Scene& sc, const std::string& calib_path, const std::string& root) {
  check(mvfit_rig_save(sc.rig.get(), calib_path.c_str(), MVFIT_CALIB_TOML), kOutput, calib_path);
  const int K = sc.num_keypoints, V = static_cast<int>(sc.camera_names.size());
  for (int v = 0; v < V; ++v) {
    std::string dir = root + "/" + sc.camera_names[v];
    std::filesystem::create_directories(dir);
    for (size_t f = 0; f < sc.kp2d.size(); ++f) {
      nlohmann::json person;
      person["person_id"] = {-1};
      std::vector<double> kp(sc.kp2d[f].begin() + static_cast<long>(v) * K * 3,
                             sc.kp2d[f].begin() + static_cast<long>(v + 1) * K * 3);
      if (sc.layout_name == "BODY_25_HANDS_FACE" && K == 137) {
        // OpenPose's whole-body files: body, hands and face in their own arrays.
        const auto part = [&](long from, long n) {
          return std::vector<double>(kp.begin() + 3 * from, kp.begin() + 3 * (from + n));
        };
        person["pose_keypoints_2d"] = part(0, 25);
        person["hand_left_keypoints_2d"] = part(25, 21);
        person["hand_right_keypoints_2d"] = part(46, 21);
        person["face_keypoints_2d"] = part(67, 70);
      } else {
        person["pose_keypoints_2d"] = kp;
      }
      nlohmann::json doc = {{"version", 1.3}, {"people", nlohmann::json::array({person})}};
      char name[64];
      std::snprintf(name, sizeof name, "/%s_%012zu_keypoints.json", sc.camera_names[v].c_str(), f);
      std::ofstream out(dir + name);
      out << doc.dump() << "\n";
      if (!out) die(kOutput, dir + name + ": cannot write");
    }
  }
}

}  // namespace mvcli
