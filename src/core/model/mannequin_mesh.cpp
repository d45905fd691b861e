// Meshing the SDF: naive surface nets on a regular grid (one vertex per cell
// that straddles the surface, one quad per grid edge with a sign change), then
// the vertices are projected onto the zero set and relaxed tangentially.
//
// Surface nets give well-shaped, evenly spaced triangles with about one vertex
// per h^2 of surface. Ambiguous cells (two sheets in one cell, e.g. at a saddle
// in the crotch) could make the surface non-manifold; the result is checked and
// the grid is shifted by a fixed sequence of sub-cell offsets until the surface
// is a single closed oriented 2-manifold of genus 0. Every step is deterministic.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "core/common/error.hpp"
#include "core/model/mannequin_impl.hpp"

namespace mvfit::mannequin {
namespace {

struct Grid {
  Vec3 origin;
  double h;
  int n[3];
  std::vector<double> f;
  long idx(int i, int j, int k) const { return (static_cast<long>(k) * n[1] + j) * n[0] + i; }
};

Mesh surface_nets(const Skeleton& s, const Vec3& lo, const Vec3& hi, double h) {
  Grid g;
  g.origin = lo;
  g.h = h;
  for (int c = 0; c < 3; ++c) g.n[c] = static_cast<int>(std::ceil((hi[c] - lo[c]) / h)) + 1;
  g.f.resize(static_cast<size_t>(g.n[0]) * g.n[1] * g.n[2]);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        double v = sdf(s, lo + h * Vec3(i, j, k));
        if (v == 0.0) v = 1e-12;  // no sample exactly on the surface
        g.f[g.idx(i, j, k)] = v;
      }

  Mesh m;
  const int cx = g.n[0] - 1, cy = g.n[1] - 1, cz = g.n[2] - 1;
  std::vector<int> cell_vertex(static_cast<size_t>(cx) * cy * cz, -1);
  auto cidx = [&](int i, int j, int k) { return (static_cast<long>(k) * cy + j) * cx + i; };
  static const int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                    {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int k = 0; k < cz; ++k)
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) {
        double v[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          v[c] = g.f[g.idx(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
          inside += v[c] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        Vec3 sum = Vec3::Zero();
        int cnt = 0;
        for (const auto& e : kEdges) {
          const double a = v[e[0]], b = v[e[1]];
          if ((a < 0) == (b < 0)) continue;
          const double t = a / (a - b);
          const Vec3 pa((e[0] & 1), (e[0] >> 1) & 1, (e[0] >> 2) & 1);
          const Vec3 pb((e[1] & 1), (e[1] >> 1) & 1, (e[1] >> 2) & 1);
          sum += pa + t * (pb - pa);
          ++cnt;
        }
        cell_vertex[cidx(i, j, k)] = static_cast<int>(m.v.size());
        m.v.push_back(lo + h * (Vec3(i, j, k) + sum / cnt));
      }

  // One quad per crossing edge, wound so that its normal points from the
  // inside (f < 0) end of the edge to the outside end.
  for (int k = 1; k < g.n[2] - 1; ++k)
    for (int j = 1; j < g.n[1] - 1; ++j)
      for (int i = 1; i < g.n[0] - 1; ++i) {
        const int p[3] = {i, j, k};
        const double f0 = g.f[g.idx(i, j, k)];
        for (int a = 0; a < 3; ++a) {
          int q[3] = {i, j, k};
          q[a] += 1;
          if (q[a] >= g.n[a]) continue;
          const double f1 = g.f[g.idx(q[0], q[1], q[2])];
          if ((f0 < 0) == (f1 < 0)) continue;
          const int u = (a + 1) % 3, w = (a + 2) % 3;
          static const int kAround[4][2] = {{-1, -1}, {0, -1}, {0, 0}, {-1, 0}};
          int quad[4];
          for (int c = 0; c < 4; ++c) {
            int cc[3] = {p[0], p[1], p[2]};
            cc[u] += kAround[c][0];
            cc[w] += kAround[c][1];
            quad[c] = cell_vertex[cidx(cc[0], cc[1], cc[2])];
          }
          if (!(f0 < 0)) std::swap(quad[1], quad[3]);
          const double d02 = (m.v[quad[0]] - m.v[quad[2]]).squaredNorm();
          const double d13 = (m.v[quad[1]] - m.v[quad[3]]).squaredNorm();
          if (d02 <= d13) {
            m.f.push_back({quad[0], quad[1], quad[2]});
            m.f.push_back({quad[0], quad[2], quad[3]});
          } else {
            m.f.push_back({quad[0], quad[1], quad[3]});
            m.f.push_back({quad[1], quad[2], quad[3]});
          }
        }
      }
  return m;
}

// Keeps the connected component with the most faces and drops unused vertices.
void keep_largest_component(Mesh& m) {
  const int nv = static_cast<int>(m.v.size());
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : m.f) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::vector<int> count(nv, 0);
  for (const auto& t : m.f) ++count[find(t[0])];
  const int root = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  std::vector<int> remap(nv, -1);
  Mesh out;
  for (const auto& t : m.f) {
    if (find(t[0]) != root) continue;
    std::array<int, 3> nt;
    for (int c = 0; c < 3; ++c) {
      if (remap[t[c]] < 0) {
        remap[t[c]] = static_cast<int>(out.v.size());
        out.v.push_back(m.v[t[c]]);
      }
      nt[c] = remap[t[c]];
    }
    out.f.push_back(nt);
  }
  m = std::move(out);
}

void project(const Skeleton& s, Vec3& p, int iters) {
  for (int it = 0; it < iters; ++it) {
    Vec3 g;
    const double f = sdf_grad(s, p, g);
    const double g2 = g.squaredNorm();
    if (g2 < 1e-12) return;
    p -= (f / g2) * g;
  }
}

// Tangential Laplacian relaxation followed by re-projection: evens out the
// spacing without moving the surface.
void relax(const Skeleton& s, Mesh& m, int rounds) {
  const auto nb = vertex_neighbours(m);
  for (int r = 0; r < rounds; ++r) {
    std::vector<Vec3> next(m.v.size());
    for (size_t i = 0; i < m.v.size(); ++i) {
      Vec3 avg = Vec3::Zero();
      for (int j : nb[i]) avg += m.v[j];
      avg /= static_cast<double>(nb[i].size());
      Vec3 n;
      sdf_grad(s, m.v[i], n);
      n.normalize();
      Vec3 d = 0.5 * (avg - m.v[i]);
      d -= d.dot(n) * n;
      next[i] = m.v[i] + d;
      project(s, next[i], 1);
    }
    m.v = std::move(next);
  }
}

}  // namespace

std::vector<std::vector<int>> vertex_neighbours(const Mesh& m) {
  std::vector<std::vector<int>> nb(m.v.size());
  for (const auto& t : m.f)
    for (int c = 0; c < 3; ++c) {
      nb[t[c]].push_back(t[(c + 1) % 3]);
      nb[t[c]].push_back(t[(c + 2) % 3]);
    }
  for (auto& l : nb) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  return nb;
}

Topology topology(const Mesh& m) {
  Topology t;
  const long nv = static_cast<long>(m.v.size());
  std::unordered_map<long, int> directed;
  directed.reserve(m.f.size() * 3);
  for (const auto& f : m.f)
    for (int c = 0; c < 3; ++c) ++directed[f[c] * nv + f[(c + 1) % 3]];
  long undirected = 0;
  for (const auto& [key, count] : directed) {
    const long a = key / nv, b = key % nv;
    auto rev = directed.find(b * nv + a);
    if (count != 1 || rev == directed.end() || rev->second != 1) ++t.bad_edges;
    if (a < b) ++undirected;
  }
  // Vertex manifoldness: the faces around each vertex form one fan.
  std::vector<std::vector<std::pair<int, int>>> fan(m.v.size());
  for (const auto& f : m.f)
    for (int c = 0; c < 3; ++c) fan[f[c]].push_back({f[(c + 1) % 3], f[(c + 2) % 3]});
  for (const auto& l : fan) {
    if (l.empty()) {
      ++t.bad_edges;  // isolated vertex
      continue;
    }
    int cur = l[0].first, steps = 0;
    do {
      auto it = std::find_if(l.begin(), l.end(), [&](const auto& e) { return e.first == cur; });
      if (it == l.end()) break;
      cur = it->second;
      ++steps;
    } while (cur != l[0].first && steps <= static_cast<int>(l.size()));
    if (steps != static_cast<int>(l.size())) ++t.bad_edges;
  }
  t.euler = static_cast<int>(nv - undirected + static_cast<long>(m.f.size()));
  // Components over faces.
  std::vector<int> parent(m.v.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& f : m.f) {
    parent[find(f[1])] = find(f[0]);
    parent[find(f[2])] = find(f[0]);
  }
  for (size_t i = 0; i < m.v.size(); ++i) t.components += find(static_cast<int>(i)) == static_cast<int>(i);
  return t;
}

double signed_volume(const std::vector<Vec3>& v, const std::vector<std::array<int, 3>>& f) {
  double vol = 0.0;
  for (const auto& t : f) vol += v[t[0]].dot(v[t[1]].cross(v[t[2]]));
  return vol / 6.0;
}

Mesh build_mesh(const Skeleton& s, double h) {
  const Vec3 lo(-0.93, s.floor_y - 0.04, -0.17), hi(0.93, kStature + 0.04, 0.22);
  // Fixed sequence of sub-cell grid offsets, tried in order.
  static const double kOffsets[][3] = {{0.0, 0.0, 0.0}, {0.37, 0.21, 0.43}, {0.61, 0.53, 0.17},
                                       {0.13, 0.79, 0.67}, {0.83, 0.41, 0.29}};
  for (const auto& o : kOffsets) {
    Mesh m = surface_nets(s, lo + h * Vec3(o[0], o[1], o[2]), hi, h);
    keep_largest_component(m);
    const Topology t = topology(m);
    if (t.bad_edges != 0 || t.euler != 2 || t.components != 1) continue;
    for (Vec3& p : m.v) project(s, p, 2);
    relax(s, m, 2);
    if (signed_volume(m.v, m.f) <= 0.0) continue;
    return m;
  }
  fail(Errc::internal, "mannequin: could not mesh the body as a closed genus-0 surface");
}

}  // namespace mvfit::mannequin
