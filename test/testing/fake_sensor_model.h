#pragma once
// A SensorModel whose log-likelihoods the test dictates, to drive the
// particle filter's weighting, recovery and resampling without a map.

#include <functional>
#include <utility>

#include "tag_amcl/filter/sensor_model.h"

namespace tag_amcl {
namespace testing {

class FakeSensorModel : public SensorModel {
 public:
  // log_likelihood(particle index, particle pose) -> log p(z | x_i).
  using Function = std::function<double(size_t, const Pose2&)>;
  explicit FakeSensorModel(Function f) : f_(std::move(f)) {}
  void computeLogLikelihood(const SelectedBeams& beams, const ParticleSet& particles,
                            double* log_likelihood) override {
    ++calls_;
    for (size_t i = 0; i < particles.size(); ++i) log_likelihood[i] = f_(i, particles.pose(i));
  }
  int calls() const { return calls_; }
  void set(Function f) { f_ = std::move(f); }

 private:
  Function f_;
  int calls_ = 0;
};

}  // namespace testing
}  // namespace tag_amcl
