// GlbSceneWriter (glb_scene.hpp): the bodies (glb::append_body, one per person,
// by id), each person's hide/show scale keys, then every person's tracks,
// streamed from its spool into the file (glb_spool.hpp).
#include "io/results/glb_scene.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/common/error.hpp"
#include "io/results/atomic_file.hpp"
#include "io/results/glb_spool.hpp"

namespace mvfit::io {

namespace {

struct Person {
  std::unique_ptr<glb::TrackSpool> spool;
  std::vector<std::pair<int64_t, int64_t>> runs;  // [begin, end) scene frames present, maximal
};

// The i-th frame of a person (0-based among its frames) in scene frames.
int64_t nth_frame(const std::vector<std::pair<int64_t, int64_t>>& runs, size_t i) {
  for (const auto& [b, e] : runs) {
    if (i < static_cast<size_t>(e - b)) return b + static_cast<int64_t>(i);
    i -= static_cast<size_t>(e - b);
  }
  fail(Errc::internal, "frame beyond a person's runs");
}

}  // namespace

struct GlbSceneWriter::Impl {
  std::string path;
  GlbOptions opt;
  int nj = 0;
  std::map<int32_t, Person> people;
  uint64_t samples = 0;  // frames over all people
  bool broken = false, finished = false;

  Impl(std::string p, int joints, const GlbOptions& o) : path(std::move(p)), opt(o), nj(joints) {
    if (path.empty()) fail(Errc::inval, "output path is empty");
    if (nj < 1 || nj > 65535) fail(Errc::inval, "a skin needs 1 to 65535 joints");
    if (!(opt.fps > 0) || !std::isfinite(opt.fps)) fail(Errc::inval, "fps must be positive");
    if (opt.num_expression != 0) fail(Errc::inval, "a scene of several people carries no expressions (num_expression must be 0)");
    check_parent_writable(path);
  }

  void write_file(const std::string& tmp, const std::map<int32_t, SkinData>& skins) {
    tinygltf::Model m;
    glb::start_model(m);
    int64_t frames = 0;  // the scene's length
    for (const auto& [id, p] : people) frames = std::max(frames, p.runs.back().second);
    std::vector<int> nodes;  // each person's mesh node (its root joint is the next)
    tinygltf::Scene scene;
    scene.name = "mvfit";
    for (const auto& [id, p] : people) {
      const std::string name = "person_" + std::to_string(id);
      nodes.push_back(glb::append_body(m, skins.at(id), name, name));
      scene.nodes.push_back(nodes.back());
      scene.nodes.push_back(nodes.back() + 1);
    }
    m.scenes.push_back(scene);
    m.defaultScene = 0;
    // Hide and show: scale 0 or 1 from the frames where it changes (STEP), from
    // frame 0, so a viewer clamping before the first key shows nothing either.
    std::vector<std::pair<int, int>> scale;  // per person: input and output accessors
    for (const auto& [id, p] : people) {
      std::vector<float> t, s;
      auto key = [&](int64_t f, float v) {
        t.push_back(glb::frame_time(static_cast<size_t>(f), opt.fps));
        s.insert(s.end(), {v, v, v});
      };
      if (p.runs.front().first > 0) key(0, 0.f);
      for (const auto& [b, e] : p.runs) {
        key(b, 1.f);
        if (e < frames) key(e, 0.f);
      }
      const int vt = glb::add_data_view(m, t.data(), 4 * t.size());
      const int in = glb::add_data_accessor(m, vt, TINYGLTF_TYPE_SCALAR, t.size(), {double(t.front())},
                                            {double(t.back())});
      const int vs = glb::add_data_view(m, s.data(), 4 * s.size());
      scale.emplace_back(in, glb::add_data_accessor(m, vs, TINYGLTF_TYPE_VEC3, t.size()));
    }
    // The tracks, whose data (streamed from the spools) follows the bodies'.
    size_t end = m.buffers[0].data.size();
    tinygltf::Animation anim;
    anim.name = "take";
    std::vector<glb::TrackLayout> layout;
    size_t i = 0;
    for (const auto& [id, p] : people) {
      const float t0 = glb::frame_time(static_cast<size_t>(p.runs.front().first), opt.fps);
      const float t1 = glb::frame_time(static_cast<size_t>(p.runs.back().second - 1), opt.fps);
      layout.push_back(glb::add_tracks(m, anim, &end, p.spool->frames(), nj, nodes[i] + 1, t0, t1));
      tinygltf::AnimationSampler smp;
      smp.input = scale[i].first;
      smp.output = scale[i].second;
      smp.interpolation = "STEP";
      anim.samplers.push_back(smp);
      tinygltf::AnimationChannel ch;
      ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
      ch.target_node = nodes[i] + 1;
      ch.target_path = "scale";
      anim.channels.push_back(ch);
      ++i;
    }
    m.animations.push_back(anim);

    const std::string head = glb::glb_head(m, end, path);
    const off_t base = static_cast<off_t>(head.size());
    glb::GlbFile out(tmp, path);
    out.put(0, head.data(), head.size());
    out.put(base, m.buffers[0].data.data(), m.buffers[0].data.size());
    i = 0;
    for (auto& [id, p] : people) {
      const auto& runs = p.runs;
      const double fps = opt.fps;
      p.spool->copy(out, base, layout[i++], skins.at(id).rest_joints,
                    [&runs, fps](size_t k) { return glb::frame_time(static_cast<size_t>(nth_frame(runs, k)), fps); });
    }
    const unsigned char zeros[4] = {0, 0, 0, 0};
    if (end % 4) out.put(base + static_cast<off_t>(end), zeros, 4 - end % 4);
    out.close();
  }
};

GlbSceneWriter::GlbSceneWriter(std::string path, int num_joints, const GlbOptions& options)
    : impl_(std::make_unique<Impl>(std::move(path), num_joints, options)) {}

GlbSceneWriter::~GlbSceneWriter() = default;

bool GlbSceneWriter::has_person(int32_t id) const { return impl_->people.count(id) > 0; }

void GlbSceneWriter::add(int32_t id, int64_t first, const double* poses, const double* trans, int64_t n) {
  Impl& m = *impl_;
  if (m.finished) fail(Errc::inval, m.path + ": the writer is finished");
  if (m.broken) fail(Errc::io, m.path + ": an earlier write failed");
  if (id < 0) fail(Errc::inval, "person ids must not be negative (" + std::to_string(id) + ")");
  if (first < 0) fail(Errc::inval, "the first frame must not be negative");
  if (n < 0) fail(Errc::inval, "the frame count must not be negative");
  if (n == 0) return;
  if (!poses || !trans) fail(Errc::inval, "poses and trans must not be NULL");
  auto it = m.people.find(id);
  if (it != m.people.end() && first < it->second.runs.back().second)
    fail(Errc::inval, "person " + std::to_string(id) + ": frame " + std::to_string(first) +
                          " does not follow its last frame (" + std::to_string(it->second.runs.back().second - 1) + ")");
  const size_t nj = static_cast<size_t>(m.nj), N = static_cast<size_t>(n);
  glb::check_finite(poses, 3 * nj * N, "poses");
  glb::check_finite(trans, 3 * N, "trans");
  // The animation alone must fit the GLB's 4 GiB (said now, not at the end);
  // the scene's frame times are floats of frame / fps.
  if ((m.samples + N) * (16 * nj + 16) > glb::kGlbMax || first + n > (int64_t{1} << 31))
    fail(Errc::inval, m.path + ": the take is too long for one .glb (4 GiB)");
  if (it == m.people.end()) {
    Person p;
    p.spool = std::make_unique<glb::TrackSpool>(m.path, m.nj, m.opt);
    it = m.people.emplace(id, std::move(p)).first;
  }
  Person& p = it->second;
  try {
    for (size_t f = 0; f < N; ++f) p.spool->add(poses + 3 * nj * f, trans + 3 * f);
  } catch (...) {
    m.broken = true;  // part of the batch may be spooled
    throw;
  }
  if (!p.runs.empty() && p.runs.back().second == first) p.runs.back().second = first + n;
  else p.runs.emplace_back(first, first + n);
  m.samples += N;
}

void GlbSceneWriter::finish(const std::map<int32_t, SkinData>& skins) {
  Impl& m = *impl_;
  if (m.finished) fail(Errc::inval, m.path + ": the writer is already finished");
  if (m.broken) fail(Errc::io, m.path + ": an earlier write failed");
  if (m.people.empty()) fail(Errc::inval, "a scene needs at least one person's frame");
  for (const auto& [id, p] : m.people) {
    auto s = skins.find(id);
    if (s == skins.end()) fail(Errc::inval, "person " + std::to_string(id) + " has frames but no shape");
    if (s->second.num_joints != m.nj)
      fail(Errc::inval, "the skin has " + std::to_string(s->second.num_joints) + " joints, the frames " +
                            std::to_string(m.nj));
    glb::check_skin(s->second, m.opt);
  }
  for (const auto& [id, s] : skins)
    if (!m.people.count(id)) fail(Errc::inval, "person " + std::to_string(id) + " has a shape but no frame");
  try {
    write_atomically(m.path, [&](const std::string& tmp) { m.write_file(tmp, skins); });
  } catch (...) {
    m.broken = true;
    throw;
  }
  m.finished = true;
  m.people.clear();
}

}  // namespace mvfit::io
