#include "core/multi/hungarian.hpp"

#include <cmath>
#include <limits>

namespace mvfit::multi {

std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost0, double forbidden) {
  const bool transpose = cost0.rows() > cost0.cols();  // the method wants rows <= cols
  const Eigen::MatrixXd cost = transpose ? Eigen::MatrixXd(cost0.transpose()) : cost0;
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  std::vector<int> row_of_col(static_cast<size_t>(m) + 1, 0);  // 1-based rows; 0 = free
  if (n > 0) {
    auto c = [&](int i, int j) {  // 1-based
      const double v = cost(i - 1, j - 1);
      return std::isfinite(v) && v < forbidden ? v : forbidden;
    };
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> u(static_cast<size_t>(n) + 1, 0.0), v(static_cast<size_t>(m) + 1, 0.0);
    std::vector<int> way(static_cast<size_t>(m) + 1, 0);
    for (int i = 1; i <= n; ++i) {
      row_of_col[0] = i;
      int j0 = 0;
      std::vector<double> minv(static_cast<size_t>(m) + 1, inf);
      std::vector<char> used(static_cast<size_t>(m) + 1, 0);
      do {
        used[static_cast<size_t>(j0)] = 1;
        const int i0 = row_of_col[static_cast<size_t>(j0)];
        double delta = inf;
        int j1 = 0;
        for (int j = 1; j <= m; ++j) {
          if (used[static_cast<size_t>(j)]) continue;
          const double cur = c(i0, j) - u[static_cast<size_t>(i0)] - v[static_cast<size_t>(j)];
          if (cur < minv[static_cast<size_t>(j)]) minv[static_cast<size_t>(j)] = cur, way[static_cast<size_t>(j)] = j0;
          if (minv[static_cast<size_t>(j)] < delta) delta = minv[static_cast<size_t>(j)], j1 = j;
        }
        for (int j = 0; j <= m; ++j) {
          if (used[static_cast<size_t>(j)]) {
            u[static_cast<size_t>(row_of_col[static_cast<size_t>(j)])] += delta;
            v[static_cast<size_t>(j)] -= delta;
          } else {
            minv[static_cast<size_t>(j)] -= delta;
          }
        }
        j0 = j1;
      } while (row_of_col[static_cast<size_t>(j0)] != 0);
      do {
        const int j1 = way[static_cast<size_t>(j0)];
        row_of_col[static_cast<size_t>(j0)] = row_of_col[static_cast<size_t>(j1)];
        j0 = j1;
      } while (j0);
    }
  }
  std::vector<int> out(static_cast<size_t>(cost0.rows()), -1);
  for (int j = 1; j <= m; ++j) {
    const int i = row_of_col[static_cast<size_t>(j)];
    if (i == 0) continue;
    const double v = cost(i - 1, j - 1);
    if (!(std::isfinite(v) && v < forbidden)) continue;
    if (transpose) out[static_cast<size_t>(j - 1)] = i - 1;
    else out[static_cast<size_t>(i - 1)] = j - 1;
  }
  return out;
}

}  // namespace mvfit::multi
