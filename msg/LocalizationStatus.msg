# State of tag_amcl_node, published on ~status after every filter update and
# on every state change.
uint8 UNINITIALIZED=0   # no pose yet: waiting for initialpose, a tag seed or global localization
uint8 GLOBAL=1          # particles spread over the free space of the map
uint8 CONVERGING=2      # a pose was given or found; the set is still wide
uint8 TRACKING=3        # the set is tight around one pose
uint8 KIDNAPPED=4       # the estimate is believed wrong

Header header          # stamp of the scan of the last update, frame = global_frame_id
uint8 state
string state_name
uint32 particle_count
float64 sigma_x         # m, weighted standard deviation of the whole particle set
float64 sigma_y         # m
float64 sigma_yaw       # rad, circular standard deviation
float64 w_slow          # augmented-MCL averages (0 when recovery is off)
float64 w_fast
float64 last_seed_age   # s since the last tag seed, -1 if none
uint64 update_count     # filter updates since start
string reason           # why the state last changed ("seeded from tags", "particle spread ...", ...)
float64 scan_fit        # fraction of the scored beams that fit the map at the estimate (last update)
float64 scan_conflict   # fraction of the beams reaching the map that pass through mapped walls (kidnap evidence)
uint32 scored_beams     # beams the laser model scored at the last filter update (laser_max_beams of the valid readings)
float64 scan_support    # fraction of the scored beams that reach the map (1 - share ending short: clutter)
bool recovery_active    # recovery hypotheses are searching beside the tracked set (KIDNAPPED)
uint32 inconsistent_seeds  # tag seeds in a row that disagreed with the estimate
bool seed_wanted        # seeds matter now: the next would replace the set (not TRACKING, ~reseed_from_tags), or the last disagreed
float64 camera_time_offset  # s added to tag seed stamps for the odometry lookup (the estimate once it reports, else the parameter)
bool camera_time_offset_estimated  # the estimator (seed yaw residuals vs yaw rate while TRACKING) reports
float64 camera_time_offset_estimate  # s, its estimate (0 until it reports)
float64 camera_time_offset_sigma     # s, the estimate's standard deviation (-1 until it reports)
uint32 camera_time_offset_samples    # seeds the estimator has accepted
