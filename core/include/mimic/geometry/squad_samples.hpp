// Evenly spaced samples of the Squad spline (thesis §4.4.1.2, eq. 4.20-4.22) for resampling a
// whole path: the values of SquadSpline, with each segment's two inner Slerps set up once for all
// its samples.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace mimic {

// SquadSpline(q)(i, j / k) for every segment i and j = 0..k-1, then the last node: (n - 1) k + 1
// quaternions (the nodes normalised, with consistent signs, when n < 2 or k < 1).
std::vector<Eigen::Quaterniond> squad_samples(std::vector<Eigen::Quaterniond> q, int k);

}  // namespace mimic
