#include "tag_amcl/filter/pose_bins.h"

#include <cmath>

namespace tag_amcl {
namespace {
constexpr uint64_t kEmpty = ~0ULL;
}  // namespace

void PoseBins::reset(size_t max_bins) {
  yaw_bins_ = std::max(1, static_cast<int>(std::ceil(2.0 * M_PI / size_.yaw - 1e-9)));
  // Load factor <= 1/2 keeps probe chains short.
  size_t slots = 16;
  while (slots < 2 * max_bins) slots <<= 1;
  if (table_keys_.size() != slots) {
    table_keys_.assign(slots, kEmpty);
    table_index_.assign(slots, kNone);
    keys_.reserve(max_bins);
  } else {
    // Clear only the slots in use: cheaper than a full sweep when few bins.
    for (uint64_t key : keys_) {
      size_t slot = Hash(key) & (slots - 1);
      while (table_keys_[slot] != key) slot = (slot + 1) & (slots - 1);
      table_keys_[slot] = kEmpty;
    }
  }
  // Removing keys one by one can break probe chains of keys not yet removed
  // only if some remain; all are removed here, so the table is empty.
  keys_.clear();
  mask_ = slots - 1;
}

uint64_t PoseBins::Pack(int bx, int by, int byaw) {
  // 24 bits per spatial axis (±4 million bins) and 16 for yaw.
  return (static_cast<uint64_t>(static_cast<uint32_t>(bx) & 0xFFFFFF) << 40) |
         (static_cast<uint64_t>(static_cast<uint32_t>(by) & 0xFFFFFF) << 16) |
         (static_cast<uint64_t>(static_cast<uint32_t>(byaw) & 0xFFFF));
}

uint64_t PoseBins::Hash(uint64_t key) {
  key ^= key >> 33;
  key *= 0xff51afd7ed558ccdULL;
  key ^= key >> 33;
  return key;
}

int PoseBins::insert(double x, double y, double yaw) {
  const int bx = static_cast<int>(std::floor(x / size_.xy));
  const int by = static_cast<int>(std::floor(y / size_.xy));
  int byaw = static_cast<int>(std::floor((NormalizeAngle(yaw) + M_PI) / size_.yaw));
  if (byaw >= yaw_bins_) byaw = yaw_bins_ - 1;
  const uint64_t key = Pack(bx, by, byaw);
  size_t slot = Hash(key) & mask_;
  while (true) {
    if (table_keys_[slot] == key) return table_index_[slot];
    if (table_keys_[slot] == kEmpty) break;
    slot = (slot + 1) & mask_;
  }
  if (keys_.size() * 2 >= table_keys_.size()) {
    // Over capacity: grow (rare; reset() sizes for the worst case).
    std::vector<uint64_t> old = keys_;
    reset(keys_.size() * 2);
    for (uint64_t k : old) {
      size_t s = Hash(k) & mask_;
      while (table_keys_[s] != kEmpty) s = (s + 1) & mask_;
      table_keys_[s] = k;
      table_index_[s] = static_cast<int>(keys_.size());
      keys_.push_back(k);
    }
    return insert(x, y, yaw);
  }
  table_keys_[slot] = key;
  table_index_[slot] = static_cast<int>(keys_.size());
  keys_.push_back(key);
  return table_index_[slot];
}

int PoseBins::find(int bx, int by, int byaw) const {
  if (table_keys_.empty()) return kNone;
  const uint64_t key = Pack(bx, by, byaw);
  size_t slot = Hash(key) & mask_;
  while (table_keys_[slot] != kEmpty) {
    if (table_keys_[slot] == key) return table_index_[slot];
    slot = (slot + 1) & mask_;
  }
  return kNone;
}

void PoseBins::coordinates(int index, int* bx, int* by, int* byaw) const {
  const uint64_t key = keys_[index];
  // Sign-extend the 24-bit fields.
  auto extend24 = [](uint64_t v) {
    const int32_t raw = static_cast<int32_t>(v & 0xFFFFFF);
    return (raw & 0x800000) ? raw - 0x1000000 : raw;
  };
  *bx = extend24(key >> 40);
  *by = extend24(key >> 16);
  *byaw = static_cast<int>(key & 0xFFFF);
}

}  // namespace tag_amcl
