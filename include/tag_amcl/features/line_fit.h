#pragma once
// Least-squares line through points in the paper's normal form (eq. 2): the
// orthogonal (total least squares) regression, which minimises the
// perpendicular residuals and so, unlike y = a x + b, treats every wall
// orientation alike.
//
// The parameters' covariance is the linearised one: with e_i the points'
// errors across the line, t_i their coordinates along it, S_tt = sum (t_i -
// t_mean)^2 and t_mean the centroid's coordinate from the foot of the normal
// through the origin, d alpha = -sum (t_i - t_mean) e_i / S_tt and d c =
// mean(e) + t_mean d alpha. Each e_i^2 is taken from its own residual (a
// "sandwich" estimate), so it stays right when the noise across the line
// differs from point to point: a laser's range noise projects onto the
// wall's normal with the incidence, so the far, grazing points that set
// alpha are less noisy than the near ones, and one sigma for all overstates
// var(alpha) about twice on a long corridor wall. For equal noise sigma it
// is var(alpha) = sigma^2 / S_tt, var(c) = sigma^2 / n + t_mean^2
// var(alpha), cov(alpha, c) = t_mean var(alpha).

#include <vector>

#include "tag_amcl/features/line_point_set.h"
#include "tag_amcl/features/line_segment.h"

namespace tag_amcl {

// Fits points[indices[0..count)]. The normal is oriented along the points'
// mean facing. When the residuals' sigma (n - 2 degrees of freedom) is below
// `sigma_floor` (m), the covariance is that of equal noise sigma_floor, so a
// perfect synthetic or rasterised wall does not claim zero variance. Returns
// false for fewer than 2 points or points that are all the same.
bool FitLine(const LinePointSet& points, const int* indices, int count, double sigma_floor,
             LineSegment* line);

}  // namespace tag_amcl
