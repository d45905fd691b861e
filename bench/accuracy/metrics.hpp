// Error metrics (millimetres) and small statistics helpers for the benchmark.
#pragma once

#include <vector>

#include "core/model/model.hpp"

namespace bench {

// Mean Euclidean distance between corresponding rows, over rows where mask is
// true (all rows if mask is empty) and both rows are finite. NaN if none.
double mean_error_mm(const mvfit::MatX3& a, const mvfit::MatX3& b, const std::vector<bool>& mask = {});

// Mean error after aligning a to b with the best similarity transform
// (rotation, translation and scale; Umeyama / Procrustes analysis).
double pa_error_mm(const mvfit::MatX3& a, const mvfit::MatX3& b);

double median(std::vector<double> v);
double percentile(std::vector<double> v, double q);  // q in [0, 1], linear interpolation
double mean(const std::vector<double>& v);

}  // namespace bench
