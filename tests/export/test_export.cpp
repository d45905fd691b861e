// mvfit/export.h: meshes, the glTF take, overlays. The .glb is read back with
// Debian's libtinygltf and re-skinned from its own data, which must reproduce
// the linear blend skinning the poses describe.
#include <mvfit/mvfit.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "temp_dir.hpp"

// cmocka last: it defines a fail() macro that clashes with iostreams.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace {

std::string tmpdir;

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

// A bar along +y split into 3 segments, 3 joints in a chain; vertices carry at
// most 2 influences so glTF's top-4 truncation is exact.
struct Bar {
  std::vector<double> v, w, j;
  std::vector<int32_t> f, parents{-1, 0, 1};
  int nv = 0;
  Bar() {
    j = {0, 0, 0, 0, 1, 0, 0, 2, 0};
    for (int ring = 0; ring <= 6; ++ring) {
      double y = ring * 0.5;
      double corners[4][2] = {{-.1, -.1}, {.1, -.1}, {.1, .1}, {-.1, .1}};
      for (auto& c : corners) {
        v.insert(v.end(), {c[0], y, c[1]});
        std::vector<double> ww(3, 0.0);
        double s = y;  // joint 0 until 0.5, blend to joint 1, ...
        int a = std::min(2, int(s));
        double t = s - a;
        if (a < 2 && t > 0.5) { ww[a] = 1.5 - t; ww[a + 1] = t - 0.5; }
        else ww[a] = 1.0;
        w.insert(w.end(), ww.begin(), ww.end());
      }
    }
    nv = static_cast<int>(v.size() / 3);
    for (int ring = 0; ring < 6; ++ring)
      for (int k = 0; k < 4; ++k) {
        int a = 4 * ring + k, b = 4 * ring + (k + 1) % 4, c = a + 4, d = b + 4;
        f.insert(f.end(), {a, b, d, a, d, c});
      }
  }
  mvfit_skin skin() const {
    mvfit_skin s{};
    s.rest_vertices = v.data();
    s.faces = f.data();
    s.weights = w.data();
    s.rest_joints = j.data();
    s.parents = parents.data();
    s.num_vertices = nv;
    s.num_faces = static_cast<uint32_t>(f.size() / 3);
    s.num_joints = 3;
    return s;
  }
};

Eigen::Matrix3d rod(const double* aa) {
  Eigen::Vector3d a(aa);
  return a.norm() < 1e-12 ? Eigen::Matrix3d::Identity()
                          : Eigen::AngleAxisd(a.norm(), a.normalized()).toRotationMatrix();
}

// Reference LBS (SMPL's chain): world transforms along parents, minus rest joints.
std::vector<Eigen::Vector3d> lbs(const Bar& b, const double* pose, const double* trans) {
  std::vector<Eigen::Matrix4d> G(3);
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix4d L = Eigen::Matrix4d::Identity();
    L.topLeftCorner<3, 3>() = rod(pose + 3 * k);
    Eigen::Vector3d jk(&b.j[3 * k]);
    L.topRightCorner<3, 1>() = k == 0 ? jk : Eigen::Vector3d(jk - Eigen::Vector3d(&b.j[3 * b.parents[k]]));
    G[k] = k == 0 ? L : Eigen::Matrix4d(G[b.parents[k]] * L);
  }
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < b.nv; ++i) {
    Eigen::Vector4d acc = Eigen::Vector4d::Zero();
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector4d r;
      r << Eigen::Vector3d(&b.v[3 * i]) - Eigen::Vector3d(&b.j[3 * k]), 1.0;
      acc += b.w[3 * i + k] * (G[k] * r);
    }
    out.push_back(acc.head<3>() + Eigen::Vector3d(trans));
  }
  return out;
}

template <class T>
const T* acc_data(const tinygltf::Model& m, int a) {
  const auto& acc = m.accessors[a];
  const auto& bv = m.bufferViews[acc.bufferView];
  return reinterpret_cast<const T*>(&m.buffers[bv.buffer].data[bv.byteOffset + acc.byteOffset]);
}

Eigen::Matrix4d node_matrix(const std::vector<double>& t, const std::vector<double>& q) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  if (q.size() == 4) M.topLeftCorner<3, 3>() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
  if (t.size() == 3) M.topRightCorner<3, 1>() = Eigen::Vector3d(t[0], t[1], t[2]);
  return M;
}

void make_take(int F, std::vector<double>& poses, std::vector<double>& trans) {
  poses.assign(9 * F, 0.0);
  trans.assign(3 * F, 0.0);
  for (int f = 0; f < F; ++f) {
    poses[9 * f + 0] = 0.3 * f;       // root twists about x
    poses[9 * f + 5] = -0.4 * f;      // joint 1 about z
    poses[9 * f + 6] = 0.2 + 0.1 * f; // joint 2 about x
    trans[3 * f + 0] = 0.05 * f;
    trans[3 * f + 2] = 1.0;
  }
}

// Frame f of a .glb as a viewer would show it, from the file's own data: node
// transforms with the animation's tracks at that frame, the skin's inverse bind
// matrices and the mesh's joints and weights (which must sum to 1).
struct Reskinned {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Matrix4d> node_world;  // per node
};

Reskinned reskin(const tinygltf::Model& m, int f) {
  const auto& anim = m.animations.at(0);
  const auto& prim = m.meshes.at(0).primitives.at(0);
  const int nv = static_cast<int>(m.accessors[prim.attributes.at("POSITION")].count);
  const float* pos = acc_data<float>(m, prim.attributes.at("POSITION"));
  const uint16_t* jn = acc_data<uint16_t>(m, prim.attributes.at("JOINTS_0"));
  const float* wt = acc_data<float>(m, prim.attributes.at("WEIGHTS_0"));
  const float* ibm = acc_data<float>(m, m.skins[0].inverseBindMatrices);
  std::vector<std::vector<double>> T(m.nodes.size()), Q(m.nodes.size());
  for (size_t n = 0; n < m.nodes.size(); ++n) { T[n] = m.nodes[n].translation; Q[n] = m.nodes[n].rotation; }
  for (const auto& ch : anim.channels) {
    const auto& s = anim.samplers[ch.sampler];
    const float* out = acc_data<float>(m, s.output);
    if (ch.target_path == "rotation") Q[ch.target_node].assign(out + 4 * f, out + 4 * f + 4);
    else T[ch.target_node].assign(out + 3 * f, out + 3 * f + 3);
  }
  Reskinned r;
  r.node_world.assign(m.nodes.size(), Eigen::Matrix4d::Identity());
  std::vector<int> parent(m.nodes.size(), -1);
  for (size_t n = 0; n < m.nodes.size(); ++n) for (int c : m.nodes[n].children) parent[c] = int(n);
  for (size_t n = 0; n < m.nodes.size(); ++n) {
    r.node_world[n] = node_matrix(T[n], Q[n]);
    for (int p = parent[n]; p >= 0; p = parent[p]) r.node_world[n] = node_matrix(T[p], Q[p]) * r.node_world[n];
  }
  for (int i = 0; i < nv; ++i) {
    Eigen::Vector4d v(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1.0), acc = Eigen::Vector4d::Zero();
    double wsum = 0;
    for (int k = 0; k < 4; ++k) {
      int jj = jn[4 * i + k];
      Eigen::Matrix4d IB = Eigen::Map<const Eigen::Matrix4f>(ibm + 16 * jj).cast<double>();
      acc += wt[4 * i + k] * (r.node_world[m.skins[0].joints[jj]] * IB * v);
      wsum += wt[4 * i + k];
    }
    assert_true(std::abs(wsum - 1.0) < 1e-6);
    r.vertices.push_back(acc.head<3>());
  }
  return r;
}

void check_glb(bool z_up) {
  Bar bar;
  mvfit_skin skin = bar.skin();
  const int F = 5;
  std::vector<double> poses, trans;
  make_take(F, poses, trans);
  mvfit_glb_options o;
  assert_int_equal(mvfit_glb_options_init(&o, MVFIT_GLB_OPTIONS_VERSION), 0);
  o.fps = 10.0;
  o.z_up = z_up;
  std::string path = tmpdir + (z_up ? "/take_zup.glb" : "/take.glb");
  assert_int_equal(mvfit_glb_write(path.c_str(), &skin, poses.data(), trans.data(), F, &o), 0);

  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  assert_true(loader.LoadBinaryFromFile(&m, &err, &warn, path));
  assert_int_equal(m.nodes.size(), 1 + 3);
  assert_int_equal(m.skins.size(), 1);
  assert_int_equal(m.skins[0].joints.size(), 3);
  assert_int_equal(m.accessors[m.skins[0].inverseBindMatrices].count, 3);
  assert_int_equal(m.animations.size(), 1);
  const auto& anim = m.animations[0];
  assert_int_equal(anim.channels.size(), 3 + 1);
  const auto& tin = m.accessors[anim.samplers[0].input];
  assert_int_equal(tin.count, F);
  assert_true(tin.maxValues.size() == 1 && std::abs(tin.maxValues[0] - (F - 1) / 10.0) < 1e-6);
  const auto& prim = m.meshes.at(0).primitives.at(0);
  for (const char* key : {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"})
    assert_true(prim.attributes.count(key) == 1);
  const auto& pa = m.accessors[prim.attributes.at("POSITION")];
  assert_int_equal(pa.count, bar.nv);
  assert_int_equal(pa.minValues.size(), 3);
  assert_int_equal(pa.maxValues.size(), 3);
  assert_true(std::abs(pa.maxValues[1] - 3.0) < 1e-6 && std::abs(pa.minValues[0] + 0.1) < 1e-6);

  // Re-skin every frame from the file's own nodes, tracks and matrices.
  Eigen::Matrix3d wrap = Eigen::AngleAxisd(z_up ? -M_PI / 2 : 0.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  double worst = 0;
  for (int f = 0; f < F; ++f) {
    const Reskinned got = reskin(m, f);
    auto ref = lbs(bar, &poses[9 * f], &trans[3 * f]);
    for (int i = 0; i < bar.nv; ++i) worst = std::max(worst, (got.vertices[i] - wrap * ref[i]).norm());
  }
  assert_true(worst < 1e-5);
}

void test_glb_roundtrip(void**) { check_glb(false); }
void test_glb_roundtrip_z_up(void**) { check_glb(true); }

// mvfit_glb_write_model: the default body with a shape baked in, through a
// take. Re-skinned from the file, every frame must be the model's own forward
// pass (the default body has no pose correctives, which glTF cannot carry) to
// float precision, joint nodes named as SMPL names them and placed on the
// model's joints.
void test_glb_write_model(void**) {
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  assert_int_equal(mvfit_model_get_info(model, &info), 0);
  assert_int_equal(info.has_pose_correctives, 0);
  const int F = 3, nv = info.num_vertices;
  const double betas[4] = {1.2, -0.8, 0.5, 0.3};
  std::vector<double> poses(72 * F), trans(3 * F);
  for (int f = 0; f < F; ++f) {
    for (int k = 0; k < 72; ++k) poses[72 * f + k] = 0.5 * std::sin(0.9 * f + 1.3 * k);
    trans[3 * f] = 0.1 * f;
    trans[3 * f + 1] = 0.9;
    trans[3 * f + 2] = -0.05 * f;
  }
  const std::string path = tmpdir + "/model.glb";
  assert_int_equal(mvfit_glb_write_model(path.c_str(), model, betas, 4, poses.data(), trans.data(), F, nullptr), 0);
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  assert_true(loader.LoadBinaryFromFile(&m, &err, &warn, path));
  assert_int_equal(m.skins.at(0).joints.size(), 24);
  for (int k = 0; k < 24; ++k) {
    const char* name = nullptr;
    assert_int_equal(mvfit_model_joint_name(model, k, &name), 0);
    assert_string_equal(m.nodes[m.skins[0].joints[k]].name.c_str(), name);
  }
  assert_int_equal(m.accessors[m.animations.at(0).samplers.at(0).input].count, F);
  std::vector<double> v(3 * static_cast<size_t>(nv)), j(72);
  double worst_v = 0, worst_j = 0;
  for (int f = 0; f < F; ++f) {
    assert_int_equal(mvfit_model_forward(model, betas, 4, &poses[72 * f], &trans[3 * f], v.data(), v.size(),
                                         j.data(), 72), 0);
    const Reskinned got = reskin(m, f);
    assert_int_equal(got.vertices.size(), nv);
    for (int i = 0; i < nv; ++i)
      worst_v = std::max(worst_v, (got.vertices[i] - Eigen::Vector3d(&v[3 * i])).norm());
    for (int k = 0; k < 24; ++k)
      worst_j = std::max(worst_j, (got.node_world[m.skins[0].joints[k]].topRightCorner<3, 1>() -
                                   Eigen::Vector3d(&j[3 * k])).norm());
  }
  std::printf("glb of the default body: vertices within %.2g m, joints within %.2g m of the forward pass\n", worst_v,
              worst_j);
  // float32 storage: 1.7e-7 / 4.9e-8 m when written (a float's step at 1-2 m is
  // 1.2e-7 m); 1e-6 m leaves room for another order of the chained transforms
  // and is far below any wrong offset, shape or rotation (millimetres).
  assert_true(worst_v < 1e-6);
  assert_true(worst_j < 1e-6);
  mvfit_model_free(model);
}

void test_glb_errors(void**) {
  Bar bar;
  mvfit_skin skin = bar.skin();
  std::vector<double> poses, trans;
  make_take(2, poses, trans);
  std::string path = tmpdir + "/bad.glb";
  std::vector<int32_t> cyc{-1, 2, 1};
  skin.parents = cyc.data();
  assert_int_equal(mvfit_glb_write(path.c_str(), &skin, poses.data(), trans.data(), 2, NULL), MVFIT_ETREE);
  skin = bar.skin();
  poses[4] = NAN;
  assert_int_equal(mvfit_glb_write(path.c_str(), &skin, poses.data(), trans.data(), 2, NULL), MVFIT_ENONFINITE);
  poses[4] = 0;
  assert_int_equal(mvfit_glb_write(path.c_str(), &skin, poses.data(), trans.data(), 0, NULL), MVFIT_EINVAL);
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.version = 99;
  assert_int_equal(mvfit_glb_write(path.c_str(), &skin, poses.data(), trans.data(), 2, &o), MVFIT_EVERSION);
  assert_false(exists(path));
  std::string nodir = tmpdir + "/no/such/dir/x.glb";
  assert_int_equal(mvfit_glb_write(nodir.c_str(), &skin, poses.data(), trans.data(), 2, NULL), MVFIT_EIO);
  assert_non_null(strstr(mvfit_error_last()->message, "no/such/dir"));
}

void test_mesh_obj_ply(void**) {
  Bar bar;
  std::string obj = tmpdir + "/bar.obj", ply = tmpdir + "/bar.ply";
  uint32_t nf = static_cast<uint32_t>(bar.f.size() / 3);
  assert_int_equal(mvfit_mesh_write(obj.c_str(), MVFIT_MESH_OBJ, bar.v.data(), bar.nv, bar.f.data(), nf), 0);
  std::ifstream in(obj);
  std::string line;
  int nv = 0, nff = 0, maxid = 0;
  std::vector<double> first;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      double x, y, z;
      assert_int_equal(std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z), 3);
      if (nv == 0) first = {x, y, z};
      ++nv;
    } else if (line.rfind("f ", 0) == 0) {
      int a, b, c;
      assert_int_equal(std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c), 3);
      maxid = std::max({maxid, a, b, c});
      assert_true(std::min({a, b, c}) >= 1);
      ++nff;
    }
  }
  assert_int_equal(nv, bar.nv);
  assert_int_equal(nff, nf);
  assert_int_equal(maxid, bar.nv);  // 1-based
  assert_true(std::abs(first[0] - bar.v[0]) < 1e-6 && std::abs(first[2] - bar.v[2]) < 1e-6);

  assert_int_equal(mvfit_mesh_write(ply.c_str(), MVFIT_MESH_PLY, bar.v.data(), bar.nv, bar.f.data(), nf), 0);
  std::ifstream pin(ply, std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(pin)), std::istreambuf_iterator<char>());
  size_t hdr = all.find("end_header\n");
  assert_true(hdr != std::string::npos);
  assert_true(all.find("element vertex " + std::to_string(bar.nv)) < hdr);
  assert_int_equal(all.size() - (hdr + 11), size_t(bar.nv) * 12 + size_t(nf) * 13);
  float x0;
  std::memcpy(&x0, all.data() + hdr + 11, 4);
  assert_true(std::abs(x0 - bar.v[0]) < 1e-6);

  // Bad face ids and non-finite vertices write nothing.
  std::string bad = tmpdir + "/bad.obj";
  std::vector<int32_t> f = bar.f;
  f[5] = bar.nv;
  assert_int_equal(mvfit_mesh_write(bad.c_str(), MVFIT_MESH_OBJ, bar.v.data(), bar.nv, f.data(), nf), MVFIT_EINVAL);
  std::vector<double> v = bar.v;
  v[7] = INFINITY;
  assert_int_equal(mvfit_mesh_write(bad.c_str(), MVFIT_MESH_PLY, v.data(), bar.nv, bar.f.data(), nf), MVFIT_ENONFINITE);
  assert_int_equal(mvfit_mesh_write(bad.c_str(), 7, bar.v.data(), bar.nv, bar.f.data(), nf), MVFIT_EINVAL);
  assert_false(exists(bad));
}

// Reads an RGB PNG with libpng (the writer uses libpng too, but this checks
// pixels, not bytes).
std::vector<uint8_t> read_png(const std::string& path, int& w, int& h) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) return {};
  img.format = PNG_FORMAT_RGB;
  std::vector<uint8_t> px(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) return {};
  w = img.width;
  h = img.height;
  return px;
}

void test_overlay(void**) {
  // One big triangle in front of the camera, one detection, one edge.
  double pix[] = {50, 50, 150, 50, 100, 150};
  double cam[] = {-0.5, -0.5, 2, 0.5, -0.5, 2, 0, 0.5, 2};
  int32_t tri[] = {0, 1, 2};
  double kp[] = {20, 180, 0.9, 180, 180, 0.9, 100, 20, 0.1};
  int32_t edges[] = {0, 1};
  mvfit_overlay_options o;
  assert_int_equal(mvfit_overlay_options_init(&o, MVFIT_OVERLAY_OPTIONS_VERSION), 0);
  o.width = 200;
  o.height = 200;
  std::string path = tmpdir + "/overlay.png";
  assert_int_equal(mvfit_overlay_write(path.c_str(), &o, pix, cam, 3, tri, 1, kp, 3, edges, 1, NULL), 0);
  int w = 0, h = 0;
  auto px = read_png(path, w, h);
  assert_int_equal(w, 200);
  assert_int_equal(h, 200);
  auto at = [&](int x, int y) { return &px[3 * (y * w + x)]; };
  const uint8_t* inside = at(100, 80);
  const uint8_t* outside = at(10, 10);
  assert_int_equal(outside[0], 40);                 // blank canvas untouched
  assert_true(inside[2] > inside[0] + 30);          // mesh is blue-ish
  const uint8_t* line = at(100, 180);
  assert_true(line[1] > line[0] + 50);              // skeleton edge is green
  const uint8_t* det = at(20, 180);
  assert_true(det[0] > 200 && det[1] > 150);        // confident detection: yellow

  // The overlay can be drawn over that PNG as a background.
  o.background = path.c_str();
  std::string path2 = tmpdir + "/overlay2.png";
  assert_int_equal(mvfit_overlay_write(path2.c_str(), &o, pix, cam, 3, tri, 1, NULL, 0, NULL, 0, NULL), 0);
  auto px2 = read_png(path2, w, h);
  assert_int_equal(w, 200);
  assert_int_equal(px2[3 * (180 * 200 + 100) + 1], line[1]);  // background kept

  // A background that is not an image, a missing one, bad ids: errors, no file.
  std::string junk = tmpdir + "/junk.png", out3 = tmpdir + "/overlay3.png";
  std::ofstream(junk) << "not a png";
  o.background = junk.c_str();
  assert_int_equal(mvfit_overlay_write(out3.c_str(), &o, pix, cam, 3, tri, 1, NULL, 0, NULL, 0, NULL), MVFIT_EFORMAT);
  assert_non_null(strstr(mvfit_error_last()->message, "junk.png"));
  std::string none = tmpdir + "/none.png";
  o.background = none.c_str();
  assert_int_equal(mvfit_overlay_write(out3.c_str(), &o, pix, cam, 3, tri, 1, NULL, 0, NULL, 0, NULL), MVFIT_EIO);
  o.background = NULL;
  int32_t badtri[] = {0, 1, 3};
  assert_int_equal(mvfit_overlay_write(out3.c_str(), &o, pix, cam, 3, badtri, 1, NULL, 0, NULL, 0, NULL), MVFIT_EINVAL);
  int32_t badedge[] = {0, 3};
  assert_int_equal(mvfit_overlay_write(out3.c_str(), &o, pix, cam, 3, tri, 1, kp, 3, badedge, 1, NULL), MVFIT_EINVAL);
  o.version = 0;
  assert_int_equal(mvfit_overlay_write(out3.c_str(), &o, pix, cam, 3, tri, 1, NULL, 0, NULL, 0, NULL), MVFIT_EVERSION);
  assert_false(exists(out3));

  // Version 2: the mesh's colour (one per person); version 1 keeps the default blue.
  assert_int_equal(mvfit_overlay_options_init(&o, 2), 0);
  o.width = o.height = 200;
  o.mesh_opacity = 1.0;
  o.mesh_color[0] = 1.0, o.mesh_color[1] = 0.2, o.mesh_color[2] = 0.1;
  std::string red = tmpdir + "/overlay_red.png";
  assert_int_equal(mvfit_overlay_write(red.c_str(), &o, pix, cam, 3, tri, 1, NULL, 0, NULL, 0, NULL), 0);
  auto pr = read_png(red, w, h);
  const uint8_t* ri = &pr[3 * (80 * w + 100)];
  assert_true(ri[0] > ri[2] + 60 && ri[0] > ri[1] + 60);  // red-ish, shaded
  o.mesh_color[1] = 1.5;
  assert_int_equal(mvfit_overlay_write(red.c_str(), &o, pix, cam, 3, tri, 1, NULL, 0, NULL, 0, NULL), MVFIT_EINVAL);
  mvfit_overlay_options v1;
  memset(&v1, 0x7f, sizeof v1);  // a version-1 caller never writes mesh_color: garbage there must not be read
  assert_int_equal(mvfit_overlay_options_init(&v1, 1), 0);
  assert_int_equal(v1.version, 1);
  v1.width = v1.height = 200;
  v1.mesh_opacity = 1.0;
  std::string blue = tmpdir + "/overlay_v1.png";
  assert_int_equal(mvfit_overlay_write(blue.c_str(), &v1, pix, cam, 3, tri, 1, NULL, 0, NULL, 0, NULL), 0);
  auto pb = read_png(blue, w, h);
  const uint8_t* bi = &pb[3 * (80 * w + 100)];
  assert_true(bi[2] > bi[0] + 60);  // the default light blue
  assert_int_equal(mvfit_overlay_options_init(&o, 3), MVFIT_EVERSION);
}

int setup(void**) {
  tmpdir = mvfit::testing::make_temp_dir("mvfit_export_");
  return tmpdir.empty() ? -1 : 0;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(tmpdir); }

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_glb_roundtrip),
      cmocka_unit_test(test_glb_roundtrip_z_up),
      cmocka_unit_test(test_glb_write_model),
      cmocka_unit_test(test_glb_errors),
      cmocka_unit_test(test_mesh_obj_ply),
      cmocka_unit_test(test_overlay),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
