#include "tag_amcl/map/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tag_amcl {
namespace {

// Column distances squared are kept in 32 bits (4 bytes a cell: the largest
// buffer of a map's load); a square beyond this is no nearer than infinity
// for any map (sides below 2^16 cells are exact).
constexpr uint32_t kFar = std::numeric_limits<uint32_t>::max();

// 1-D squared distance transform of f (kFar: no source) into d:
// d[q] = min_i (q - i)^2 + f[i], by the lower envelope of the parabolas.
void SquaredDistance1D(const uint32_t* f, int n, std::vector<int64_t>* d, std::vector<int>* v,
                       std::vector<double>* z) {
  int k = -1;
  double s = 0.0;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kFar) continue;
    const double fq = static_cast<double>(f[q]) + static_cast<double>(q) * q;
    while (k >= 0) {
      const int p = (*v)[k];
      s = (fq - (static_cast<double>(f[p]) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > (*z)[k]) break;
      --k;
    }
    ++k;
    (*v)[k] = q;
    (*z)[k] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
  }
  if (k < 0) {
    std::fill(d->begin(), d->begin() + n, -1);  // no source in reach
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && (*z)[j + 1] < q) ++j;
    const int64_t dq = q - (*v)[j];
    (*d)[q] = dq * dq + f[(*v)[j]];
  }
}

uint32_t Squared(int64_t cells) {
  const uint64_t square = static_cast<uint64_t>(cells) * static_cast<uint64_t>(cells);
  return square >= kFar ? kFar : static_cast<uint32_t>(square);
}

}  // namespace

void EuclideanDistanceTransform(const std::vector<uint8_t>& source, int width, int height,
                                const std::function<void(int row, const float* distances)>& row_out) {
  const size_t cells = static_cast<size_t>(width) * height;
  std::vector<uint32_t> squared(cells, kFar);
  // Columns: distance to the nearest source cell in the same column.
  for (int i = 0; i < width; ++i) {
    int64_t last = -1;
    for (int j = 0; j < height; ++j) {
      if (source[static_cast<size_t>(j) * width + i]) last = j;
      if (last >= 0) squared[static_cast<size_t>(j) * width + i] = Squared(j - last);
    }
    last = -1;
    for (int j = height - 1; j >= 0; --j) {
      if (source[static_cast<size_t>(j) * width + i]) last = j;
      if (last >= 0) {
        uint32_t& s = squared[static_cast<size_t>(j) * width + i];
        s = std::min(s, Squared(last - j));
      }
    }
  }
  // Rows: the exact 2-D squared distance from the columns' ones, a row at a time.
  std::vector<int64_t> d(width);
  std::vector<int> v(width);
  std::vector<double> z(width + 1);
  std::vector<float> out(width);
  for (int j = 0; j < height; ++j) {
    SquaredDistance1D(&squared[static_cast<size_t>(j) * width], width, &d, &v, &z);
    for (int i = 0; i < width; ++i) {
      out[i] = d[i] < 0 ? std::numeric_limits<float>::infinity() : std::sqrt(static_cast<float>(d[i]));
    }
    row_out(j, out.data());
  }
}

std::vector<float> EuclideanDistanceTransform(const std::vector<uint8_t>& source, int width, int height) {
  std::vector<float> all(static_cast<size_t>(width) * height);
  EuclideanDistanceTransform(source, width, height, [&all, width](int row, const float* distances) {
    std::copy(distances, distances + width, all.begin() + static_cast<size_t>(row) * width);
  });
  return all;
}

}  // namespace tag_amcl
