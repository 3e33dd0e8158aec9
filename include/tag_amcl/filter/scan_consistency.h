#pragma once
// How one scan agrees with the map at one pose, in a way that tells clutter
// from a wrong pose (docs/kidnap.md). Each scored beam (readings at
// range_max excluded) is one of:
//   - fit:     its endpoint lies within fit_distance of a mapped obstacle;
//   - through: it ended more than fit_distance *beyond* a mapped obstacle on
//              its ray: it went through a wall the map has, which no object
//              the map does not hold can cause (a moved machine or an open
//              door can, over a narrow angle);
//   - short:   it ended in free space in front of the mapped surface: people,
//              pallets, anything new stops a beam early. Neutral evidence,
//              the beam model's z_short.
// At the right pose clutter only turns fit beams into short ones; at a wrong
// pose about as many beams pass through mapped walls as end short of them.
// So `conflict()` = through / (fit + through) stays low in any clutter and
// rises with a kidnap, where the plain fit fraction falls for both.

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/map/likelihood_field.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

struct ScanConsistency {
  int fit = 0;
  int through = 0;
  int short_of_map = 0;  // "short" above
  int scored() const { return fit + through + short_of_map; }
  // Beams that reached a mapped surface or passed one: the ones that say
  // anything about the pose.
  int informative() const { return fit + through; }
  // Fraction of the informative beams that contradict the pose (0 when none).
  double conflict() const { return informative() > 0 ? static_cast<double>(through) / informative() : 0.0; }
  // Fraction of the scored beams that are informative (1 - clutter share).
  double support() const { return scored() > 0 ? static_cast<double>(informative()) / scored() : 0.0; }
  // Fraction of the scored beams that fit (KidnapMonitor's legacy scan-fit test).
  double fitFraction() const { return scored() > 0 ? static_cast<double>(fit) / scored() : 1.0; }
  // One number to rank two poses on the same scan: fit minus through, over
  // the scored beams (clutter lowers both poses alike).
  double score() const { return scored() > 0 ? static_cast<double>(fit - through) / scored() : 0.0; }
};

// Classifies `beams` (endpoints in base_link) cast from `base_in_map`.
// `field` must be the map's distance field; fit_distance > 0, in metres.
ScanConsistency MeasureScanConsistency(const OccupancyMap& map, const LikelihoodField& field,
                                       const SelectedBeams& beams, const Pose2& base_in_map,
                                       double fit_distance);

}  // namespace tag_amcl
