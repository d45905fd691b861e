// Virtual markers on the body's surface (docs/formats.md, "Marker sets"): each
// a mesh vertex, or a blend of up to 3 vertices (a point on a triangle), moved
// along the surface normal by an offset (a marker's radius and base). Evaluated
// like landmarks - only the vertices involved, never the whole mesh.
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/model/model.hpp"

namespace mvfit::io {

struct MarkerDef {
  std::string name;
  std::array<int, 3> vertices{-1, -1, -1};  // 1..3 vertex ids; unused slots -1
  std::array<double, 3> weights{1, 0, 0};   // sum to 1 over the used slots
  double offset = 0;                        // metres along the outward surface normal
};

// Reads a marker-set file ("mvfit-markers-1" JSON) for a model of num_vertices
// vertices. Errors name the file, the marker and the field: Errc::io (cannot
// read), format (not JSON, wrong structure, unknown key), missing, inval (a
// vertex that does not exist, weights not summing to 1, a duplicate name),
// nonfinite.
std::vector<MarkerDef> read_marker_file(const std::string& path, int num_vertices);

class MarkerSet {
 public:
  // Validates every marker against the model (as read_marker_file does).
  MarkerSet(std::shared_ptr<const Model> model, std::vector<MarkerDef> markers);
  ~MarkerSet();
  size_t size() const { return markers_.size(); }
  const MarkerDef& marker(size_t i) const { return markers_[i]; }
  const Model& model() const { return *model_; }
  // out [size()][3] metres for the body (betas: num_betas <= the model's, the
  // rest 0; pose 72; trans 3). Thread-safe.
  void positions(const double* betas, int num_betas, const double* pose, const double* trans, double* out) const;

 private:
  struct Work;
  std::shared_ptr<const Model> model_;
  std::vector<MarkerDef> markers_;
  std::vector<int> eval_ids_;  // vertices evaluated: the markers' and their neighbours'
  // Per marker slot: index into eval_ids_ of the vertex, and the triangles
  // around it (indices into eval_ids_) for its normal.
  std::vector<std::array<int, 3>> slot_;
  std::vector<std::array<std::vector<std::array<int, 3>>, 3>> fans_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<Work>> pool_;
};

// Checks one marker against a model of num_vertices vertices; where names the
// file and marker in messages.
void validate_marker(const MarkerDef& m, int num_vertices, const std::string& where);

}  // namespace mvfit::io
