// Minimum-cost assignment (the Hungarian method, Kuhn-Munkres with potentials,
// O(n^2 m)) for the tracker's and the association's small rectangular problems.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace mvfit::multi {

// cost: rows x cols. Returns, per row, the assigned column or -1. Entries
// >= forbidden (or not finite) are priced at `forbidden` in a complete
// min(rows, cols) assignment and dropped afterwards, so a row is left
// unassigned only when it was matched to a forbidden column.
std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost, double forbidden);

}  // namespace mvfit::multi
