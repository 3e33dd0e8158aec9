#pragma once
// Which camera frames the tag localizer decodes. Seeds matter at start,
// after a kidnap and on request; while the filter tracks, a seed now and
// then is only a consistency check. So: every frame while the filter wants
// a seed (its status says seed_wanted) or while its state is unknown (no
// status, or its publisher gone); at most `tracking_rate` frames per second
// of image time while it tracks. A frame not decoded costs nothing beyond
// its transport.

namespace tag_amcl {

class DetectionSchedule {
 public:
  // tracking_rate: Hz while tracking; <= 0: every frame, always (the
  // behaviour without a schedule).
  explicit DetectionSchedule(double tracking_rate) : tracking_rate_(tracking_rate) {}

  // The filter's latest word: known = a status arrived and its publisher is
  // still there; seed_wanted as that status says.
  void setFilterState(bool known, bool seed_wanted) { full_rate_ = !known || seed_wanted; }
  // Whether to decode the frame stamped `stamp` (s); remembered when it is.
  bool decode(double stamp);
  bool fullRate() const { return full_rate_ || tracking_rate_ <= 0.0; }

 private:
  double tracking_rate_;
  bool full_rate_ = true;
  bool decoded_any_ = false;
  double last_decoded_ = 0.0;
};

}  // namespace tag_amcl
