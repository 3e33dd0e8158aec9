// The smallest useful tag_amcl measurement plugin, as an example of the API
// (include/tag_amcl/ros/measurement_model.h) and for measurement_plugin.test:
// it favours particles near a point given as parameters (a stand-in for
// "a beacon says the robot is near here") and publishes how often the
// filter called it.
#include <pluginlib/class_list_macros.hpp>
#include <std_msgs/UInt32.h>

#include <cmath>
#include <stdexcept>

#include "tag_amcl/ros/measurement_model.h"

namespace tag_amcl_test {

class ExampleMeasurementModel : public tag_amcl::MeasurementModel {
 public:
  void initialize(const std::string& name, ros::NodeHandle nh, ros::NodeHandle private_nh,
                  std::shared_ptr<const tag_amcl::OccupancyMap> map) override {
    name_ = name;
    private_nh.param("x", x_, 0.0);
    private_nh.param("y", y_, 0.0);
    private_nh.param("sigma", sigma_, 1.0);
    if (!(sigma_ > 0.0)) throw std::runtime_error("~" + name + "/sigma must be > 0");
    calls_publisher_ = private_nh.advertise<std_msgs::UInt32>("calls", 10, true);
    map_ = std::move(map);
  }

  bool reweight(const tag_amcl::ReweightContext& context, tag_amcl::ParticleSet* particles) override {
    double* w = particles->weight();
    for (size_t i = 0; i < particles->size(); ++i) {
      const double dx = particles->x()[i] - x_, dy = particles->y()[i] - y_;
      w[i] *= std::exp(-0.5 * (dx * dx + dy * dy) / (sigma_ * sigma_));
    }
    particles->normalizeWeights();
    std_msgs::UInt32 calls;
    calls.data = ++calls_;
    calls_publisher_.publish(calls);
    return true;
  }

  std::string name() const override { return name_; }

 private:
  std::string name_;
  double x_ = 0.0, y_ = 0.0, sigma_ = 1.0;
  uint32_t calls_ = 0;
  ros::Publisher calls_publisher_;
  std::shared_ptr<const tag_amcl::OccupancyMap> map_;
};

}  // namespace tag_amcl_test

PLUGINLIB_EXPORT_CLASS(tag_amcl_test::ExampleMeasurementModel, tag_amcl::MeasurementModel)
