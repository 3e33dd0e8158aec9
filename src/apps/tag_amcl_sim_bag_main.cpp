// tag_amcl_sim_bag: runs a scenario as fast as the CPU allows and writes the
// whole run into a bag (no ROS master). Same scenario and seed: a
// byte-identical bag.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/common/command_line.h"
#include "tag_amcl/ros/sim_bag_writer.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/simulator.h"

namespace {

void Usage() {
  std::cerr << "usage: tag_amcl_sim_bag --scenario SCENARIO.yaml [--output RUN.bag] [--seed N]\n"
               "         [--duration S] [--no-camera] [--no-omnicam] [--camera-rate HZ]\n"
               "         [--compression none|lz4|bz2] [--preview DIR --preview-times T1,T2,...]\n"
               "         [--preview-scale F]\n"
               "Writes /scan /odom /tf /tf_static /camera/image_raw /camera/camera_info\n"
               "/omnicam/image_raw /ground_truth. --preview writes the camera and omnicamera\n"
               "frames at the given times (s since the start) as PNGs into DIR.\n";
}


void WritePreview(const cv::Mat& image, double scale, const std::string& path) {
  cv::Mat out = image;
  if (scale != 1.0) cv::resize(image, out, cv::Size(), scale, scale, cv::INTER_AREA);
  if (!cv::imwrite(path, out)) throw std::runtime_error("cannot write " + path);
  std::printf("preview: %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, output, compression = "none", preview_dir, preview_times;
  bool has_seed = false, no_camera = false, no_omnicam = false;
  unsigned long long seed = 0;
  double duration = -1.0, camera_rate = -1.0, preview_scale = 0.5;
  auto option = [&](tag_amcl::CommandLine& args) {
    if (args.is("--scenario")) scenario_path = args.value();
    else if (args.is("--output")) output = args.value();
    else if (args.is("--seed")) {
      seed = args.count();
      has_seed = true;
    } else if (args.is("--duration")) duration = args.positive();
    else if (args.is("--no-camera")) no_camera = true;
    else if (args.is("--no-omnicam")) no_omnicam = true;
    else if (args.is("--camera-rate")) camera_rate = args.positive();
    else if (args.is("--compression")) compression = args.value();
    else if (args.is("--preview")) preview_dir = args.value();
    else if (args.is("--preview-times")) preview_times = args.value();
    else if (args.is("--preview-scale")) preview_scale = args.positive();
    else return false;
    return true;
  };
  const std::optional<int> status = tag_amcl::ReadCommandLine(argc, argv, "tag_amcl_sim_bag", Usage, option);
  if (status) return *status;
  if (scenario_path.empty() || (output.empty() && preview_dir.empty())) {
    Usage();
    return 2;
  }
  try {
    tag_amcl::Scenario scenario = tag_amcl::LoadScenario(scenario_path);
    if (has_seed) scenario.seed = seed;
    if (duration > 0.0) scenario.duration = duration;
    if (scenario.duration <= 0.0) throw std::runtime_error("an endless scenario needs --duration");
    if (no_camera) scenario.camera.enabled = false;
    if (no_omnicam) scenario.omnicam.enabled = false;
    if (camera_rate > 0.0) scenario.camera.rate = camera_rate;
    tag_amcl::Simulator simulator(scenario);

    if (!preview_dir.empty()) {
      tag_amcl::Rng rng(tag_amcl::Simulator::StreamSeed(scenario.seed, 99));
      for (double t : tag_amcl::ParseLooseNumberList(preview_times.empty() ? "0" : preview_times)) {
        const tag_amcl::Pose2 pose = simulator.motion().truthAt(t);
        char suffix[64];
        std::snprintf(suffix, sizeof(suffix), "_t%05.1f.png", t);
        cv::Mat image;
        if (auto* camera = simulator.cameraRenderer()) {
          camera->render(pose, &rng, &image);
          WritePreview(image, preview_scale, preview_dir + "/" + scenario.name + "_camera" + suffix);
        }
        if (auto* omni = simulator.omniRenderer()) {
          omni->render(pose, &rng, &image);
          WritePreview(image, preview_scale, preview_dir + "/" + scenario.name + "_omnicam" + suffix);
        }
      }
      if (output.empty()) return 0;
    }

    tag_amcl::SimBagOptions options;
    options.compression = compression;
    const auto t0 = std::chrono::steady_clock::now();
    tag_amcl::SimBagWriter writer(output, simulator, options);
    simulator.runUntil(simulator.endTime(), &writer);
    writer.close();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("scenario %s, seed %llu: %.1f s simulated in %.2f s wall (%.2fx real time)\n",
                scenario.name.c_str(), static_cast<unsigned long long>(scenario.seed), scenario.duration, wall,
                scenario.duration / wall);
    for (const auto& [topic, n] : writer.counts()) std::printf("  %-24s %6d messages\n", topic.c_str(), n);
    std::printf("bag: %s\n", output.c_str());
  } catch (const std::exception& e) {
    std::cerr << "tag_amcl_sim_bag: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
