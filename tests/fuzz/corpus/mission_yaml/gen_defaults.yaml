# Vantage mission configuration. Units are in the key names (_m metres, _s seconds,
# _deg degrees, _rad radians, _mps metres per second). Positions are local ENU metres
# (x east, y north, z up, z = 0 the ground) around the home point below.

# the box, the start, time and the flight envelope
mission:
  box_min_m: [-14.5, -16.0, 0.0]  # exploration box, minimum corner [x, y, z] (local ENU)
  box_max_m: [14.5, 16.0, 25.0]  # exploration box, maximum corner [x, y, z]
  start_m: [0.0, -23.0, 0.0]  # start and landing point [x, y, z] on the ground
  time_limit_s: 1200.0  # t_max: the vehicle must be home by then
  max_views: 40  # viewpoint budget
  cruise_speed_mps: 1.0  # v, cruise speed (also climb and descent)
  hover_per_view_s: 0.0  # hover time added at each viewpoint
  takeoff_altitude_m: 0.0  # vertical take-off height; 0 = first view's height
  return_guarantee: true  # drop candidates from which home is out of time
  time_cost: true  # time-dependent cost of Eq. (17) after t_critical
  stop_on_nonpositive_utility: false  # true: end the mission when no candidate has U > 0; false: fly to argmax U (paper Eq. 5)
  stop_when_explored: true  # end 'explored' and fly home when no candidate's gain per metre reaches gain.worth_fraction of a new-surface frame (false: fly every view, the paper)
  reserve_s: 30.0  # t_reserve kept on top of the return time
  lead_fraction: 0.2  # t_lead = lead_fraction * time_limit_s: T(t) engages at t_max - t_return - t_reserve - t_lead
  landing_tolerance_m: 1.0  # land when this close to the start
  min_altitude_m: 2.0  # minimum flight altitude (take-off and landing excepted)
  max_altitude_m: 120.0  # maximum flight altitude
  seed: 1  # random seed: the same seed repeats the same run

# geodetic origin of the local ENU frame (the start point)
home:
  latitude_deg: 50.726  # home latitude, WGS84
  longitude_deg: 7.0863  # home longitude, WGS84
  altitude_amsl_m: 60.0  # home altitude above mean sea level

# voxel map and OctoMap sensor model (MODEL 2)
map:
  voxel_size_m: 0.5  # voxel edge s (paper 3.6)
  prob_hit: 0.7  # OctoMap sensor model: hit probability
  prob_miss: 0.4  # OctoMap sensor model: miss probability
  clamp_min: 0.12  # OctoMap clamping, lower
  clamp_max: 0.97  # OctoMap clamping, upper
  occupancy_threshold: 0.5  # occupied above this probability
  max_views_per_voxel: 10  # K, stored view centres per surface voxel
  sigma_max_sq_m2: 1e+07  # variance of an unknown voxel (paper 4.2)
  protect_surface: true  # a ray carves an occupied surface voxel only through its core and far from its own end (docs/model.md 19); false: OctoMap's rule
  grazing_angle_deg: 10.0  # with protect_surface: rays meeting a surface at this angle or steeper do not carve it

# camera and depth sensor (MODEL 1)
camera:
  fov_deg: 86.0  # field of view, both axes (paper 4.1)
  model_image_size_px: 2040  # image size of the uncertainty model; f = (W/2)/tan(FOV/2)
  render_image_size_px: 256  # resolution of simulated depth frames
  mount_pitch_deg: 45.0  # camera mount pitch below horizontal
  max_range_m: 20.0  # sensor range
  frame_rate_hz: 20.0  # frame rate
  sigma_img_px: 1.0  # image-point standard deviation (paper 3.3)
  depth_noise: false  # add stereo-like noise to simulated depth
  depth_noise_coeff_per_m: 0.001  # noise std = coeff * range^2

# information gain (MODEL 5, 9)
gain:
  model: "expected_uncertainty"  # gain model: expected_uncertainty (the paper), proximity_count, vasquez_gomez, occlusion_aware, unobserved_voxel, rear_side_voxel, rear_side_entropy, average_entropy
  rays_per_axis: 64  # R: R x R rays per predicted frame
  min_visibility: 0.05  # a ray through unknown space stops below this P_vis
  unknown_occupancy: 0.5  # prior occupancy of unknown space
  frame_spacing_m: 1.0  # predicted frames every this many metres of path
  path_gain: "distinct_voxels"  # distinct_voxels: a voxel counts once per path (first frame reaching it); sum_of_frames: the frames' gains summed (MODEL 6 as printed)
  balance: "per_decision"  # per_decision: U = I / I_max - d / d_max - theta / pi - time terms / (w_d d_max) over the decision's candidates (no scale to calibrate); gain_scale: U = gain_scale * I - cost (the paper's form)
  worth_fraction: 0.0003  # a candidate is worth flying to when its gain per metre reaches this share of a new-surface frame (every ray meets new surface at the hull offset) per frame spacing
  gain_scale: 0.3  # s in U = s I - cost with balance gain_scale; 0.3 matched the paper's turn balance on the bundled scenes (docs/model.md)
  proximity_max_distance_m: 2.0  # proximity count: unknown voxels within this distance behind a surface

# cost weights (Eq. 16-18, Table 1)
cost:
  distance_weight_per_m: 1000.0  # w_d, cost per metre of path (Table 1)
  turn_weight_per_rad: 30000.0  # w_theta, cost per radian of the largest change of direction (Table 1)
  obstacle_below_weight_min: 5000.0  # f(t): cost when occupied non-ground voxels lie below the candidate, w_min (Table 1)
  obstacle_below_weight_max: 6000.0  # f(t), w_max
  start_distance_weight_min_per_m: 5000.0  # d_start(t): cost per metre from the start, w_min (Table 1)
  start_distance_weight_max_per_m: 12000.0  # d_start(t), w_max
  altitude_weight_min_per_m: 300.0  # z(t): cost per metre of altitude, w_min (Table 1)
  altitude_weight_max_per_m: 4000.0  # z(t), w_max
  ramp_start_fraction: 0.8  # Eq. (18): dynamic weights go from w_min at this share of t_max to w_max at t_max (with weight_ramp: time_limit)
  turn_includes_view_legs: true  # theta also counts the turn between the straight lines previous view -> vehicle -> candidate (the direction-change metric); false: turns along the path only (MODEL 6)
  weight_ramp: "remaining_time"  # remaining_time: dynamic weights ramp from w_min at t_critical to w_max at t_max - reserve_s; time_limit: Eq. (18) as printed

# alpha-wrapped hull (MODEL 7)
hull:
  offset_m: 5.0  # hull distance from the non-free voxels (paper 4.1)
  alpha_m: 2.0  # alpha of CGAL alpha_wrap_3 (larger alphas cut corners)
  refine_tolerance_m: 0.2  # split hull edges whose midpoint is further than this off the offset; 0 = raw wrap

# candidate viewpoints (MODEL 7)
candidates:
  count: 100  # N_c, candidate viewpoints per decision (paper 4.1)
  max_resample_rounds: 10  # rounds of resampling rejected candidates
  clearance_m: 1.0  # minimum distance to occupied and unknown voxels

# collision-free paths (MODEL 6, 7)
paths:
  planner: "rrt_connect"  # OMPL planner when the straight segment is blocked: rrt_connect, rrt_star
  max_iterations: 2000  # OMPL iterations per path query: the search ends there on any machine (repeatable runs)
  time_cap_s: 1.0  # wall-clock guard per path query; a query it stops fails, the one machine-dependent end
  simplify: true  # simplify OMPL paths
  check_step_m: 0.0  # clearance check spacing along a segment; 0 = voxel_size_m/2

# flight area (geofence) polygon in lat/lon
area:
  polygon_file: ""  # flight area polygon: a KML, KMZ, GeoJSON, QGroundControl .plan (its geofence) or Mission Planner .poly file, relative to this file ("" = none)
  polygon_latlon: ""  # flight area polygon inline: "lat,lon; lat,lon; ..."
  min_height_m: 0.0  # box floor above home when the box comes from the polygon
  max_height_m: 30.0  # box top above home when the box comes from the polygon
