#pragma once
// The histogram of particle poses over (x, y, yaw) bins that KLD sampling
// counts and the cluster estimate groups: a fixed-capacity open-addressing hash
// set of bin keys (Fox 2003 uses a k-d tree; a hash is O(1) per insert and
// allocates nothing once sized).

#include <cstdint>
#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

struct BinSize {
  double xy = 0.5;                  // m (amcl: 0.5)
  double yaw = 10.0 * M_PI / 180.0; // rad (amcl: 10 deg)
};

class PoseBins {
 public:
  static constexpr int kNone = -1;

  explicit PoseBins(const BinSize& size = BinSize()) : size_(size) { reset(16); }

  // Empties the set and makes room for at least `max_bins` distinct bins.
  void reset(size_t max_bins);
  // Inserts the bin of `pose`; returns its dense index (0, 1, ... in order of
  // first insertion).
  int insert(double x, double y, double yaw);
  // Dense index of the bin with integer coordinates (bx, by, byaw), or kNone.
  int find(int bx, int by, int byaw) const;
  int count() const { return static_cast<int>(keys_.size()); }

  // Integer coordinates of the bin with dense index `index`.
  void coordinates(int index, int* bx, int* by, int* byaw) const;
  int yawBinCount() const { return yaw_bins_; }
  const BinSize& binSize() const { return size_; }

 private:
  static uint64_t Pack(int bx, int by, int byaw);
  static uint64_t Hash(uint64_t key);

  BinSize size_;
  int yaw_bins_ = 36;
  std::vector<uint64_t> table_keys_;  // slot -> key (kEmpty when free)
  std::vector<int> table_index_;      // slot -> dense index
  std::vector<uint64_t> keys_;        // dense index -> key
  uint64_t mask_ = 0;
};

}  // namespace tag_amcl
