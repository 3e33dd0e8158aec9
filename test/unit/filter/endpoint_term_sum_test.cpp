// Tests src/filter/endpoint_term_sum.h (internal): the AVX2 sensor loop gives
// the scalar loop's sums bit for bit, whatever the particle count (lanes and
// tail) and wherever the endpoints fall (inside, on the edge, off the map).
#include "filter/endpoint_term_sum.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "tag_amcl/common/random.h"
#include "testing/scan_simulator.h"

namespace tag_amcl {
namespace {

class EndpointTermSum : public ::testing::Test {
 protected:
  EndpointTermSum() {
    Rng rng(3);
    std::vector<int8_t> cells(60 * 40, 0);
    for (auto& c : cells) c = rng.uniform() < 0.08 ? 100 : 0;
    map_ = OccupancyMap(60, 40, 0.05, Pose2(-1.0, -0.5, 0.3), std::move(cells));
    field_ = LikelihoodField(map_, 0.5);
    table_.resize(field_.maxCode() + 1);
    for (size_t k = 0; k < table_.size(); ++k) table_[k] = 1.0f / (1.0f + 0.01f * k);
    // Beams long enough that some endpoints leave the 3 m x 2 m map.
    for (int b = 0; b < 37; ++b) {
      const double angle = -2.0 + 0.11 * b, range = 0.2 + 0.08 * b;
      beams_.end_x.push_back(static_cast<float>(range * std::cos(angle)));
      beams_.end_y.push_back(static_cast<float>(range * std::sin(angle)));
      beams_.range.push_back(static_cast<float>(range));
      beams_.bearing.push_back(static_cast<float>(angle));
      beams_.is_max_range.push_back(0);
    }
  }

  ParticleSet RandomParticles(size_t n, uint64_t seed) const {
    Rng rng(seed);
    ParticleSet particles(n);
    particles.resize(n);
    for (size_t i = 0; i < n; ++i) {
      particles.setPose(i, Pose2(rng.uniform(-1.5, 2.5), rng.uniform(-1.0, 2.0), rng.uniform(-M_PI, M_PI)));
    }
    return particles;
  }

  OccupancyMap map_;
  LikelihoodField field_;
  std::vector<float> table_;
  SelectedBeams beams_;
};

TEST_F(EndpointTermSum, DispatchedSumsEqualScalarSumsBitForBit) {
  for (size_t n : {1u, 7u, 8u, 9u, 64u, 1001u}) {
    const ParticleSet particles = RandomParticles(n, n);
    std::vector<float> scalar(n), dispatched(n);
    const internal::GridView grid(field_);
    internal::SumEndpointTermsScalar(grid, beams_, particles, 0, n, table_.data(), scalar.data());
    internal::SumEndpointTerms(grid, beams_, particles, table_.data(), dispatched.data());
    EXPECT_EQ(0, std::memcmp(scalar.data(), dispatched.data(), n * sizeof(float))) << "n = " << n;
  }
}

TEST_F(EndpointTermSum, ScalarSumMatchesOneLookupPerBeam) {
  const ParticleSet particles = RandomParticles(5, 11);
  std::vector<float> sums(5);
  const internal::GridView grid(field_);
  internal::SumEndpointTermsScalar(grid, beams_, particles, 0, 5, table_.data(), sums.data());
  for (size_t i = 0; i < 5; ++i) {
    float expected = 0.0f;
    internal::ForEachEndpointCode(grid, beams_, particles.pose(i),
                                  [&](int, uint16_t code) { expected += table_[code]; });
    EXPECT_EQ(expected, sums[i]);
  }
}

TEST_F(EndpointTermSum, Avx2PathReportsWhetherItRan) {
  const ParticleSet particles = RandomParticles(16, 5);
  std::vector<float> sums(16, -1.0f);
  const bool ran = internal::SumEndpointTermsAvx2(internal::GridView(field_), beams_, particles,
                                                  table_.data(), sums.data());
  if (!ran) GTEST_SKIP() << "no AVX2 on this CPU or build: the scalar loop is used";
  for (float s : sums) EXPECT_GT(s, 0.0f);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
