#pragma once
// Exact Euclidean distance transform of a grid (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): for every cell, the
// distance in cells to the nearest source cell. Two 1-D passes of squared
// distances in integers, so the result is sqrt of an exact integer: the same
// floats as OpenCV's distanceTransform(DIST_L2, DIST_MASK_PRECISE), without
// OpenCV in the filter (distance_transform_test compares the two).

#include <cstdint>
#include <functional>
#include <vector>

namespace tag_amcl {

// `source`: width * height flags, row-major, non-zero = distance 0. Without
// any source cell every distance is +infinity. Hands the distances over a
// row at a time, in order (width floats, valid during the call): beside the
// source it holds 4 bytes a cell, not a grid of floats.
void EuclideanDistanceTransform(const std::vector<uint8_t>& source, int width, int height,
                                const std::function<void(int row, const float* distances)>& row_out);
// The whole grid of distances, row-major.
std::vector<float> EuclideanDistanceTransform(const std::vector<uint8_t>& source, int width, int height);

}  // namespace tag_amcl
