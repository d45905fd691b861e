// Rodrigues vector <-> rotation matrix (OpenCV's cv::Rodrigues convention:
// axis * angle, radians). Small-angle and near-pi branches keep both directions
// accurate everywhere.
#pragma once

#include <Eigen/Core>

namespace mvfit {

Eigen::Matrix3d rodrigues_to_matrix(const Eigen::Vector3d& r);
Eigen::Vector3d matrix_to_rodrigues(const Eigen::Matrix3d& R);

// True if R is orthonormal with det +1 within tol (max abs entry of R^T R - I).
bool is_rotation(const Eigen::Matrix3d& R, double tol = 1e-6);

}  // namespace mvfit
