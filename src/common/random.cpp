#include "tag_amcl/common/random.h"

namespace tag_amcl {
namespace internal {
namespace {

// Right edge of the base layer and the common area of the 128 layers.
constexpr double kTailStart = 3.442619855899;
constexpr double kLayerArea = 9.91256303526217e-3;
constexpr double kScale = 2147483648.0;  // 2^31: hz is a signed 32-bit integer

ZigguratTables BuildZigguratTables() {
  ZigguratTables t;
  double edge = kTailStart, previous_edge = kTailStart;
  const double q = kLayerArea / std::exp(-0.5 * edge * edge);
  t.k[0] = static_cast<uint32_t>((edge / q) * kScale);
  t.k[1] = 0;
  t.w[0] = q / kScale;
  t.w[127] = edge / kScale;
  t.f[0] = 1.0;
  t.f[127] = std::exp(-0.5 * edge * edge);
  for (int i = 126; i >= 1; --i) {
    edge = std::sqrt(-2.0 * std::log(kLayerArea / edge + std::exp(-0.5 * edge * edge)));
    t.k[i + 1] = static_cast<uint32_t>((edge / previous_edge) * kScale);
    previous_edge = edge;
    t.f[i] = std::exp(-0.5 * edge * edge);
    t.w[i] = edge / kScale;
  }
  return t;
}

}  // namespace

const ZigguratTables& GetZigguratTables() {
  static const ZigguratTables tables = BuildZigguratTables();
  return tables;
}

}  // namespace internal

double Rng::gaussianSlowPath(int32_t hz, int layer) {
  const internal::ZigguratTables& t = internal::GetZigguratTables();
  for (;;) {
    const double x = hz * t.w[layer];
    if (layer == 0) {
      // The tail beyond kTailStart (Marsaglia 1964).
      double tail, y;
      do {
        tail = -std::log(uniformOpen()) / internal::kTailStart;
        y = -std::log(uniformOpen());
      } while (y + y < tail * tail);
      return hz > 0 ? internal::kTailStart + tail : -internal::kTailStart - tail;
    }
    // A wedge: accept under the density.
    if (t.f[layer] + uniform() * (t.f[layer - 1] - t.f[layer]) < std::exp(-0.5 * x * x)) return x;
    const uint64_t bits = next();
    layer = static_cast<int>(bits & 127);
    hz = static_cast<int32_t>(bits >> 32);
    const uint32_t magnitude = hz < 0 ? 0u - static_cast<uint32_t>(hz) : static_cast<uint32_t>(hz);
    if (magnitude < t.k[layer]) return hz * t.w[layer];
  }
}

}  // namespace tag_amcl
