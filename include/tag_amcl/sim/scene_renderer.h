#pragma once
// Renders the extruded world (walls, machines, boxes, floor, ceiling) for a
// camera fixed on the robot, shared by the C920 and the omnicamera renderers:
// colour (0..255 floats) and depth (m) per pixel from base_link's pose in
// the map. The world must outlive it; render() keeps per-frame scratch (one
// renderer per thread).
//
// Why it is cheap: the robot moves in the plane, so every pixel's ray has a
// fixed azimuth relative to base_link and a fixed slope (dz per metre
// travelled horizontally). Each frame casts one exact 2D ray per azimuth
// bin through the grid (GridRayCaster), keeping the runs of low obstacles it
// passes and the first full-height wall; a pixel ray then only needs its
// height at those distances to know what it hits. Colours are computed at
// the pixel corners; a pixel whose four corners agree gets their mean, and
// only pixels across an edge (corner colours differ by more than a
// threshold) are supersampled, so walls' vertical edges are antialiased
// where they are, and nowhere else costs more than one shading per corner.
//
// Shading: albedo x (ambient + diffuse * (0.5 + 0.5 n.l)) x distance falloff
// (LightingParams), so all four wall orientations differ and a near face
// stands out from a far one of the same paint.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/sim/grid_ray_caster.h"
#include "tag_amcl/sim/shading.h"
#include "tag_amcl/sim/world.h"

namespace tag_amcl {

struct SceneRenderParams {
  int edge_samples = 3;         // n x n samples in a pixel across an edge
  float edge_threshold = 3.0f;  // grey levels between corners that make a pixel an edge
  double bin_step = 0.0;        // rad between cast azimuths (<= 0: the camera renderers use a quarter pixel)
  double max_distance = 60.0;   // m, nothing is drawn beyond
};

class SceneRenderer {
 public:
  // `corner_rays`: (width + 1) x (height + 1) ray directions in base_link
  // through the pixel corners, row-major, NaN where the camera has no ray.
  // `viewpoint_in_base`: the projection centre in base_link.
  SceneRenderer(const World& world, int width, int height, const std::vector<Eigen::Vector3f>& corner_rays,
                const Eigen::Vector3d& viewpoint_in_base, const SceneRenderParams& params);

  // Colour (`channels` = 1: grey, 3: RGB; floats 0..255, row-major) and
  // distance along the ray (m, the largest over the pixel's samples) of
  // every pixel whose four corners have rays; other pixels are left alone.
  void render(const Pose2& base_in_map, int channels, float* color, float* depth);

  int width() const { return width_; }
  int height() const { return height_; }
  int binCount() const { return bins_; }
  // Pixels supersampled in the last render (for benchmarks).
  int lastEdgePixels() const { return last_edge_pixels_; }

 private:
  static constexpr int kMaxLayers = 4;
  struct Layer {
    float s_in, s_out, height;
    float face_light;
    uint8_t material;
  };
  struct Bin {
    Layer layers[kMaxLayers];
    int n_layers;
    bool has_wall;
    float wall_s, wall_light;
    uint8_t wall_material;
  };
  struct Material {
    float height, paint_height;
    float color[3], color_above[3], top_color[3];
    float grey, grey_above, top_grey;
  };

  void castProfile(const Pose2& base_in_map);
  template <int C>
  float shade(float bin_coord, float slope, float* out) const;
  template <int C>
  void renderImpl(float* color, float* depth);

  const int width_, height_;
  const SceneRenderParams params_;
  const Eigen::Vector3d viewpoint_in_base_;
  GridRayCaster caster_;
  std::vector<Material> materials_;
  float wall_height_ = 0.0f;
  float max_slope_ = 0.0f;  // steepest upward corner ray
  float floor_color_[3], ceiling_color_[3], background_[3];
  float floor_grey_ = 0, ceiling_grey_ = 0, background_grey_ = 0;
  Shading light_;

  // Corners: continuous bin coordinate and slope (NaN: no ray).
  std::vector<float> corner_bin_, corner_slope_;
  double bin_first_ = 0.0, bin_step_ = 0.0;
  int bins_ = 0;
  bool full_circle_ = false;

  // Per frame.
  std::vector<Bin> profile_;
  float view_z_ = 0.0f;
  std::vector<float> corner_color_, corner_dist_;
  int last_edge_pixels_ = 0;
};

}  // namespace tag_amcl
