#include "io/results/markers.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/common/error.hpp"
#include "core/model/kinematics.hpp"
#include "io/json_document.hpp"

namespace mvfit::io {

using json = nlohmann::json;

void validate_marker(const MarkerDef& m, int num_vertices, const std::string& where) {
  // NUL too: a file can spell one ("\u0000"), and names are handed out as C strings.
  static const std::string kForbidden(" \t\r\n,\"'\0", 8);
  if (m.name.empty() || m.name.find_first_of(kForbidden) != std::string::npos)
    fail(Errc::inval, where + ": the name '" + m.name + "' is empty or has whitespace, a comma, a quote or a NUL");
  int used = 0;
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    if (m.vertices[i] < 0) continue;
    if (i > used) fail(Errc::inval, where + ": vertices must fill the first slots");
    ++used;
    if (m.vertices[i] >= num_vertices)
      fail(Errc::inval, where + ": vertex " + std::to_string(m.vertices[i]) + " does not exist (the model has " +
                            std::to_string(num_vertices) + " vertices, 0.." + std::to_string(num_vertices - 1) + ")");
    if (!std::isfinite(m.weights[i])) fail(Errc::nonfinite, where + ": a weight is not finite");
    if (m.weights[i] < 0) fail(Errc::inval, where + ": a weight is negative");
    sum += m.weights[i];
  }
  if (used == 0) fail(Errc::inval, where + ": no vertex");
  if (std::abs(sum - 1.0) > 1e-6) fail(Errc::inval, where + ": the weights sum to " + std::to_string(sum) + ", not 1");
  if (!std::isfinite(m.offset)) fail(Errc::nonfinite, where + ": the offset is not finite");
  if (std::abs(m.offset) > 0.2) fail(Errc::inval, where + ": an offset of " + std::to_string(m.offset) + " m (more than 0.2 m)");
}

namespace {

int vertex_id(const json& v, const std::string& where) {
  if (!v.is_number_integer()) fail(Errc::format, where + ": a vertex is not an integer");
  const long long id = v.get<long long>();
  if (id < 0 || id > 0x7fffffff) fail(Errc::inval, where + ": vertex " + std::to_string(id) + " does not exist");
  return static_cast<int>(id);
}

}  // namespace

std::vector<MarkerDef> read_marker_file(const std::string& path, int num_vertices) {
  std::ifstream in(path);
  if (!in) fail(Errc::io, path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  check_json_nesting(text, path);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    fail(Errc::format, path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!doc.is_object()) fail(Errc::format, path + ": expected an object with \"markers\"");
  for (const auto& [k, v] : doc.items())
    if (k != "format" && k != "markers" && k != "num_vertices" && k != "model" && k != "comment")
      fail(Errc::format, path + ": unknown key \"" + k + "\" (known: format, model, num_vertices, markers, comment)");
  if (doc.contains("format") && doc["format"] != "mvfit-markers-1")
    fail(Errc::format, path + ": format " + doc["format"].dump() + " is not \"mvfit-markers-1\"");
  if (doc.contains("num_vertices")) {
    if (!doc["num_vertices"].is_number_integer()) fail(Errc::format, path + ": num_vertices is not an integer");
    const long long n = doc["num_vertices"].get<long long>();
    if (n != num_vertices)
      fail(Errc::inval, path + ": made for a model with " + std::to_string(n) + " vertices; this model has " +
                            std::to_string(num_vertices));
  }
  if (!doc.contains("markers")) fail(Errc::missing, path + ": no \"markers\" list");
  const json& list = doc["markers"];
  if (!list.is_array()) fail(Errc::format, path + ": \"markers\" is not a list");
  if (list.empty()) fail(Errc::inval, path + ": \"markers\" is empty");
  std::vector<MarkerDef> out;
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const json& m = list[i];
    std::string where = path + ": marker " + std::to_string(i);
    if (!m.is_object()) fail(Errc::format, where + " is not an object");
    for (const auto& [k, v] : m.items())
      if (k != "name" && k != "vertex" && k != "vertices" && k != "weights" && k != "offset" && k != "comment")
        fail(Errc::format, where + ": unknown key \"" + k + "\" (known: name, vertex, vertices, weights, offset, comment)");
    if (!m.contains("name") || !m["name"].is_string()) fail(Errc::missing, where + ": no \"name\" string");
    MarkerDef d;
    d.name = m["name"].get<std::string>();
    where = path + ": marker '" + d.name + "'";
    if (!names.insert(d.name).second) fail(Errc::inval, where + " appears twice");
    const bool one = m.contains("vertex"), many = m.contains("vertices");
    if (one == many) fail(one ? Errc::format : Errc::missing, where + ": give \"vertex\" or \"vertices\" (one of them)");
    if (one) {
      d.vertices[0] = vertex_id(m["vertex"], where);
      if (m.contains("weights")) fail(Errc::format, where + ": \"weights\" go with \"vertices\"");
    } else {
      const json& vs = m["vertices"];
      if (!vs.is_array() || vs.empty() || vs.size() > 3) fail(Errc::format, where + ": \"vertices\" must list 1 to 3 vertices");
      for (size_t k = 0; k < vs.size(); ++k) d.vertices[k] = vertex_id(vs[k], where);
      d.weights = {0, 0, 0};
      if (m.contains("weights")) {
        const json& ws = m["weights"];
        if (!ws.is_array() || ws.size() != vs.size())
          fail(Errc::format, where + ": \"weights\" must have one number per vertex");
        for (size_t k = 0; k < ws.size(); ++k) {
          if (!ws[k].is_number()) fail(Errc::format, where + ": a weight is not a number");
          d.weights[k] = ws[k].get<double>();
        }
      } else {
        for (size_t k = 0; k < vs.size(); ++k) d.weights[k] = 1.0 / static_cast<double>(vs.size());
      }
    }
    if (m.contains("offset")) {
      if (!m["offset"].is_number()) fail(Errc::format, where + ": \"offset\" is not a number (metres)");
      d.offset = m["offset"].get<double>();
    }
    validate_marker(d, num_vertices, where);
    out.push_back(d);
  }
  return out;
}

struct MarkerSet::Work {
  Kinematics kin;
  PoseEval eval;
  std::vector<double> betas;
  Work(const Model& m, const std::vector<int>& ids) : kin(m, ids, m.num_betas()), eval(kin.make_eval()), betas(m.num_betas()) {}
};

MarkerSet::MarkerSet(std::shared_ptr<const Model> model, std::vector<MarkerDef> markers)
    : model_(std::move(model)), markers_(std::move(markers)) {
  if (!model_) fail(Errc::inval, "markers: no model");
  if (markers_.empty()) fail(Errc::inval, "markers: no markers");
  std::set<std::string> names;
  for (size_t i = 0; i < markers_.size(); ++i) {
    validate_marker(markers_[i], model_->num_vertices(), "marker '" + markers_[i].name + "'");
    if (!names.insert(markers_[i].name).second) fail(Errc::inval, "marker '" + markers_[i].name + "' appears twice");
  }
  std::map<int, int> index;  // vertex -> eval slot
  auto id_of = [&](int v) {
    auto it = index.find(v);
    if (it != index.end()) return it->second;
    const int i = static_cast<int>(eval_ids_.size());
    eval_ids_.push_back(v);
    index[v] = i;
    return i;
  };
  // Triangles around each vertex (only the markers' vertices need them).
  std::set<int> wanted;
  for (const auto& m : markers_)
    if (m.offset != 0)
      for (int v : m.vertices) if (v >= 0) wanted.insert(v);
  std::map<int, std::vector<std::array<int, 3>>> around;
  for (int f = 0; f < model_->num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (wanted.count(model_->faces(f, c))) around[model_->faces(f, c)].push_back({model_->faces(f, 0), model_->faces(f, 1), model_->faces(f, 2)});
  slot_.resize(markers_.size());
  fans_.resize(markers_.size());
  for (size_t i = 0; i < markers_.size(); ++i)
    for (int s = 0; s < 3; ++s) {
      const int v = markers_[i].vertices[s];
      slot_[i][s] = v >= 0 ? id_of(v) : -1;
      if (v < 0 || markers_[i].offset == 0) continue;
      if (around[v].empty()) fail(Errc::inval, "marker '" + markers_[i].name + "': vertex " + std::to_string(v) +
                                                   " is in no triangle, so it has no normal for the offset");
      for (const auto& t : around[v]) fans_[i][s].push_back({id_of(t[0]), id_of(t[1]), id_of(t[2])});
    }
}

MarkerSet::~MarkerSet() = default;

void MarkerSet::positions(const double* betas, int num_betas, const double* pose, const double* trans, double* out) const {
  if (num_betas < 0 || num_betas > model_->num_betas()) fail(Errc::inval, "markers: num_betas exceeds the model's");
  std::unique_ptr<Work> w;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pool_.empty()) {
      w = std::move(pool_.back());
      pool_.pop_back();
    }
  }
  if (!w) w = std::make_unique<Work>(*model_, eval_ids_);
  std::fill(w->betas.begin(), w->betas.end(), 0.0);
  for (int i = 0; i < num_betas; ++i) w->betas[i] = betas[i];
  w->kin.evaluate(w->betas.data(), pose, trans, false, w->eval);
  const MatX3& P = w->eval.points;
  for (size_t i = 0; i < markers_.size(); ++i) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
    for (int s = 0; s < 3; ++s) {
      if (slot_[i][s] < 0) continue;
      const double wgt = markers_[i].weights[s];
      p += wgt * P.row(slot_[i][s]).transpose();
      Eigen::Vector3d ns = Eigen::Vector3d::Zero();
      for (const auto& t : fans_[i][s]) {
        const Eigen::Vector3d a = P.row(t[0]).transpose(), b = P.row(t[1]).transpose(), c = P.row(t[2]).transpose();
        ns += (b - a).cross(c - a);  // area-weighted, outward for counter-clockwise faces
      }
      if (ns.norm() > 0) n += wgt * ns.normalized();
    }
    if (markers_[i].offset != 0 && n.norm() > 0) p += markers_[i].offset * n.normalized();
    for (int c = 0; c < 3; ++c) out[3 * i + c] = p[c];
  }
  std::lock_guard<std::mutex> lock(mutex_);
  pool_.push_back(std::move(w));
}

}  // namespace mvfit::io
