#include "tag_amcl/sim/scene_clutter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {

std::vector<std::string> ValidateSceneClutterParams(const SceneClutterParams& p) {
  std::vector<std::string> errors;
  const std::string k = "clutter.";
  if (p.people < 0) errors.push_back(k + "people (" + std::to_string(p.people) + ") must be >= 0");
  if (p.near_robot < 0 || p.near_robot > p.people) {
    errors.push_back(k + "near_robot (" + std::to_string(p.near_robot) + ") must be in [0, people]");
  }
  if (!(p.radius_min > 0.0 && p.radius_max >= p.radius_min && std::isfinite(p.radius_max))) {
    errors.push_back(k + "radius must be [min, max] with 0 < min <= max (m)");
  }
  if (!(p.speed_min > 0.0 && p.speed_max >= p.speed_min && std::isfinite(p.speed_max))) {
    errors.push_back(k + "speed must be [min, max] with 0 < min <= max (m/s)");
  }
  if (!(p.pause_max >= 0.0) || !std::isfinite(p.pause_max)) errors.push_back(k + "pause_max must be >= 0 s");
  if (!(p.near_distance > 0.0) || !std::isfinite(p.near_distance)) {
    errors.push_back(k + "near_distance must be > 0 m");
  }
  auto rects = [&](const char* name, const std::vector<ClutterRect>& list) {
    for (size_t i = 0; i < list.size(); ++i) {
      const ClutterRect& r = list[i];
      if (!(std::isfinite(r.x_min) && std::isfinite(r.x_max) && std::isfinite(r.y_min) &&
            std::isfinite(r.y_max) && r.x_max > r.x_min && r.y_max > r.y_min)) {
        errors.push_back(k + name + "[" + std::to_string(i) + "] must have x: [min, max], y: [min, max] with min < max");
      }
    }
  };
  rects("objects", p.objects);
  rects("cleared", p.cleared);
  rects("filled", p.filled);
  return errors;
}

namespace {

bool SegmentFree(const OccupancyMap& map, double x0, double y0, double x1, double y1) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const double step = 0.5 * map.resolution();
  for (double s = 0.0; s <= length; s += step) {
    const double f = length > 0.0 ? s / length : 0.0;
    int i, j;
    map.worldToCell(x0 + f * (x1 - x0), y0 + f * (y1 - y0), &i, &j);
    if (!map.inBounds(i, j) || !map.isFree(i, j)) return false;
  }
  return true;
}

bool PointFree(const OccupancyMap& map, double x, double y) {
  int i, j;
  map.worldToCell(x, y, &i, &j);
  return map.inBounds(i, j) && map.isFree(i, j);
}

}  // namespace

SceneClutter::SceneClutter(const SceneClutterParams& params, const OccupancyMap& map, const RobotPath& path,
                           double duration, uint64_t scenario_seed)
    : params_(params) {
  ThrowIfInvalid("", ValidateSceneClutterParams(params_));
  if (params_.people == 0) return;
  Rng rng(params_.seed != 0 ? params_.seed : scenario_seed ^ 0x5ce7e5c1u);
  const double horizon = duration > 0.0 ? duration : 600.0;
  double wx0, wy0, wx1, wy1;
  map.cellCenter(0, 0, &wx0, &wy0);
  map.cellCenter(map.width() - 1, map.height() - 1, &wx1, &wy1);
  const double x_lo = std::min(wx0, wx1), x_hi = std::max(wx0, wx1);
  const double y_lo = std::min(wy0, wy1), y_hi = std::max(wy0, wy1);
  auto random_free = [&](bool near, double* x, double* y) {
    for (int tries = 0; tries < 200; ++tries) {
      if (near) {
        const Pose2 p = path.poseAt(rng.uniform(0.0, std::max(path.endTime(), 1e-6)));
        const double a = rng.uniform(-M_PI, M_PI), d = rng.uniform(0.4, params_.near_distance);
        *x = p.x + d * std::cos(a);
        *y = p.y + d * std::sin(a);
      } else {
        *x = rng.uniform(x_lo, x_hi);
        *y = rng.uniform(y_lo, y_hi);
      }
      if (PointFree(map, *x, *y)) return true;
    }
    return false;
  };
  for (int w = 0; w < params_.people; ++w) {
    Walker walker;
    walker.radius = rng.uniform(params_.radius_min, params_.radius_max);
    const bool near = w < params_.near_robot;
    const double speed = rng.uniform(params_.speed_min, params_.speed_max);
    double x, y;
    if (!random_free(near, &x, &y)) continue;  // a map without free space: nobody walks
    double t = 0.0;
    while (t < horizon) {
      double gx = x, gy = y;
      bool found = false;
      for (int tries = 0; tries < 30 && !found; ++tries) {
        found = random_free(near, &gx, &gy) && SegmentFree(map, x, y, gx, gy);
      }
      if (!found) {  // boxed in: stand for a while
        gx = x;
        gy = y;
      }
      const double walk = std::hypot(gx - x, gy - y) / speed;
      walker.legs.push_back({t, t + walk, x, y, gx, gy});
      t += walk + rng.uniform(0.0, params_.pause_max) + 0.1;
      x = gx;
      y = gy;
    }
    walkers_.push_back(std::move(walker));
  }
}

void SceneClutter::discsAt(double t, std::vector<ClutterDisc>* discs) const {
  discs->clear();
  for (const Walker& w : walkers_) {
    // The last leg that started at or before t.
    auto it = std::upper_bound(w.legs.begin(), w.legs.end(), t,
                               [](double time, const Leg& leg) { return time < leg.t0; });
    const Leg& leg = it == w.legs.begin() ? w.legs.front() : *(it - 1);
    const double f = leg.t1 > leg.t0 ? std::clamp((t - leg.t0) / (leg.t1 - leg.t0), 0.0, 1.0) : 1.0;
    discs->push_back({leg.x0 + f * (leg.x1 - leg.x0), leg.y0 + f * (leg.y1 - leg.y0), w.radius});
  }
}

double SceneClutter::RangeToDiscs(const std::vector<ClutterDisc>& discs, double x, double y, double dx, double dy) {
  double best = std::numeric_limits<double>::infinity();
  for (const ClutterDisc& d : discs) {
    const double ox = d.x - x, oy = d.y - y;
    const double along = ox * dx + oy * dy;
    if (along <= 0.0) continue;
    const double off2 = ox * ox + oy * oy - along * along;
    const double r2 = d.radius * d.radius;
    if (off2 >= r2) continue;
    const double range = along - std::sqrt(r2 - off2);
    if (range > 0.0) best = std::min(best, range);
  }
  return best;
}

bool SceneClutter::blocks(double t, double x0, double y0, double x1, double y1) const {
  if (walkers_.empty()) return false;
  std::vector<ClutterDisc> discs;
  discsAt(t, &discs);
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  for (const ClutterDisc& d : discs) {
    const double f = len2 > 0.0 ? std::clamp(((d.x - x0) * dx + (d.y - y0) * dy) / len2, 0.0, 1.0) : 0.0;
    if (std::hypot(x0 + f * dx - d.x, y0 + f * dy - d.y) < d.radius) return true;
  }
  return false;
}

void SceneClutter::applyStatic(const OccupancyMap& map, std::vector<uint8_t>* solid) const {
  auto paint = [&](const ClutterRect& r, uint8_t value) {
    for (int j = 0; j < map.height(); ++j) {
      for (int i = 0; i < map.width(); ++i) {
        double cx, cy;
        map.cellCenter(i, j, &cx, &cy);
        if (cx >= r.x_min && cx <= r.x_max && cy >= r.y_min && cy <= r.y_max) {
          (*solid)[static_cast<size_t>(map.index(i, j))] = value;
        }
      }
    }
  };
  for (const ClutterRect& r : params_.cleared) paint(r, 0);
  for (const ClutterRect& r : params_.filled) paint(r, 1);
  for (const ClutterRect& r : params_.objects) paint(r, 1);
}

}  // namespace tag_amcl
