#pragma once
// Particles stored as structure-of-arrays (x, y, yaw, weight), so the sensor
// update streams through contiguous memory. Storage is reserved once for the
// filter's maximum size; resizing within it never allocates.

#include <cstddef>
#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

class ParticleSet {
 public:
  ParticleSet() = default;
  explicit ParticleSet(size_t capacity) { reserve(capacity); }

  void reserve(size_t capacity) {
    x_.resize(capacity);
    y_.resize(capacity);
    yaw_.resize(capacity);
    weight_.resize(capacity);
    if (size_ > capacity) size_ = capacity;
  }
  size_t capacity() const { return x_.size(); }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // Grows storage only if `n` exceeds the capacity.
  void resize(size_t n) {
    if (n > capacity()) reserve(n);
    size_ = n;
  }

  Pose2 pose(size_t i) const { return {x_[i], y_[i], yaw_[i]}; }
  void setPose(size_t i, const Pose2& p) {
    x_[i] = p.x;
    y_[i] = p.y;
    yaw_[i] = p.yaw;
  }

  double* x() { return x_.data(); }
  double* y() { return y_.data(); }
  double* yaw() { return yaw_.data(); }
  double* weight() { return weight_.data(); }
  const double* x() const { return x_.data(); }
  const double* y() const { return y_.data(); }
  const double* yaw() const { return yaw_.data(); }
  const double* weight() const { return weight_.data(); }

  void setUniformWeights() {
    const double w = size_ ? 1.0 / static_cast<double>(size_) : 0.0;
    for (size_t i = 0; i < size_; ++i) weight_[i] = w;
  }

  // Normalises weights to sum 1; returns the sum before normalising. When the
  // sum is zero or not finite the weights become uniform (nothing to trust).
  double normalizeWeights();

  void swap(ParticleSet& other) {
    x_.swap(other.x_);
    y_.swap(other.y_);
    yaw_.swap(other.yaw_);
    weight_.swap(other.weight_);
    std::swap(size_, other.size_);
  }

 private:
  std::vector<double> x_, y_, yaw_, weight_;
  size_t size_ = 0;
};

}  // namespace tag_amcl
