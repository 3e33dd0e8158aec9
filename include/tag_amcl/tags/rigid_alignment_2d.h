#pragma once
// Closed-form weighted 2D rigid alignment (Procrustes / Umeyama without
// scale): the pose T = (R(theta), t) minimising sum_i w_i |R p_i + t - m_i|^2
// for points p_i in base_link and their map positions m_i.
//
// With the weighted centroids p_c, m_c and centred points p'_i, m'_i:
//   theta = atan2(sum_i w_i cross(p'_i, m'_i), sum_i w_i dot(p'_i, m'_i)),
//   t = m_c - R(theta) p_c
// (S. Umeyama, "Least-squares estimation of transformation parameters
// between two point patterns", IEEE TPAMI 13(4), 1991, restricted to SE(2)).

#include <Eigen/Core>

#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

// Needs at least two points with positive weights that are not all at one
// place; returns false otherwise (the rotation is then undetermined).
bool AlignPoints2D(const std::vector<Eigen::Vector2d>& points_in_base,
                   const std::vector<Eigen::Vector2d>& points_in_map,
                   const std::vector<double>& weights, Pose2* base_in_map);

// |base_in_map * p - m| of one point.
double AlignmentResidual(const Pose2& base_in_map, const Eigen::Vector2d& point_in_base,
                         const Eigen::Vector2d& point_in_map);

}  // namespace tag_amcl
