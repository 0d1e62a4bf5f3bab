# The Event Camera Dataset (Mueggler et al., IJRR 2017) sequences of the paper
# "Research on Event Accumulator Settings for Event-Based SLAM" (Xiao et al., ICRCA 2022),
# with the paper's Table 2 accumulator settings and Table 1 results, and the sensor facts the
# authors' VINS configuration used. Tools take their defaults from here.

sensors:
  DAVIS240C:
    width: 240
    height: 180
    # Pinhole, radial-tangential, from the authors' VINS configuration.
    camera: {fx: 200.9354865692783, fy: 200.89946616435034, cx: 133.58676606909603, cy: 112.08505671136956,
             k1: -0.38640748987579837, k2: 0.20391235914789577, p1: 0.0012730390721902355,
             p2: -0.00032779390763385696, k3: 0.0}
    # Camera to IMU body, row-major 4x4: p_body = body_T_cam * p_cam.
    body_T_cam: [0.99991843, -0.01197069, 0.00445458, 0.0046474,
                 0.01194681, 0.99991433, 0.00534932, -0.00591917,
                 -0.00451823, -0.00529567, 0.99997577, 0.02987307,
                 0, 0, 0, 1]
    # The estimator's IMU noise (continuous-time densities): the device's (imu_sensor) inflated
    # 5x for the accelerometer and 23x for the gyroscope, for what the model leaves out. The
    # authors' VINS configuration had acc_n 0.1 and gyr_n 0.05: with those the IMU weighs so little
    # against 200 px pixels that pixel noise shrinks the scale (x0.6 on 1 px synthetic tracks) and
    # the gravity direction wanders (issue 5 note). Put them back with --vio to run their setting.
    imu: {rate_hz: 1000, acc_n: 0.02, gyr_n: 0.002, acc_w: 0.002, gyr_w: 4.0e-5, g_norm: 9.81007}
    # What the device (InvenSense MPU-6150) does, which es-sim draws: the datasheet's noise
    # densities, 400 ug/sqrt(Hz) and 0.005 deg/s/sqrt(Hz); the random walks as above; its samples
    # 2.5 ms behind the events (time_offset_s, t_imu = t_cam + offset: the paper's Kalibr estimate).
    imu_sensor: {rate_hz: 1000, acc_n: 0.0039, gyr_n: 8.7e-5, acc_w: 0.002, gyr_w: 4.0e-5, g_norm: 9.81007,
                 time_offset_s: 0.0025}
    # Camera-IMU time offset, s (t_imu = t_cam + td), as the estimator assumes it: the device's
    # calibration, as VINS configs carry `td`. The DAVIS stamps events, frames and IMU on one clock,
    # yet Kalibr finds its IMU samples 2.5 ms behind the events (the paper's estimate, the authors'
    # VINS configuration's td; imu_sensor.time_offset_s is the same figure for es-sim to draw).
    # Event frames reach the estimator at the mean time of their events
    # (lib/vio/include/es/vio/frame_sources.hpp), which takes out the slice's own lag. Estimating td
    # online (the authors' estimate_td: true) drifted by 10-30 ms on the twins (boxes_6dof: yaw error
    # 0.094 against 0.022 deg/m); the option stays for sensors without a common clock.
    td: 0.0025
    estimate_td: false
    groundtruth_rate_hz: 200
    aps_rate_hz: 24
  # The paper's UAV flight and most other DAVIS recordings (MVSEC, ...); no ECD sequence uses it.
  # Their bags carry the same topics and messages as the ECD's (`topics:` below sets others) and
  # their own sensor_msgs/CameraInfo, which es reads over this nominal camera: a 4.5 mm lens on the
  # 18.5 um pixels (fx = fy ~ 243 px, principal point at the centre, no distortion), what es-sim
  # renders a DAVIS346 twin with. Same IMU (InvenSense MPU-6150) and clock as the DAVIS240C.
  DAVIS346:
    width: 346
    height: 260
    camera: {fx: 243.0, fy: 243.0, cx: 172.5, cy: 129.5, k1: 0.0, k2: 0.0, p1: 0.0, p2: 0.0, k3: 0.0}
    body_T_cam: [1, 0, 0, 0,
                 0, 1, 0, 0,
                 0, 0, 1, 0,
                 0, 0, 0, 1]
    imu: {rate_hz: 1000, acc_n: 0.02, gyr_n: 0.002, acc_w: 0.002, gyr_w: 4.0e-5, g_norm: 9.81007}
    imu_sensor: {rate_hz: 1000, acc_n: 0.0039, gyr_n: 8.7e-5, acc_w: 0.002, gyr_w: 4.0e-5, g_norm: 9.81007}
    td: 0.0
    estimate_td: false
    groundtruth_rate_hz: 200
    aps_rate_hz: 24
    topics: {events: /dvs/events, imu: /dvs/imu, image: /dvs/image_raw, camera_info: /dvs/camera_info,
             pose: /optitrack/davis}

# The authors' estimator settings (VINS-Mono names).
estimator:
  max_cnt: 100
  min_dist: 10
  F_threshold: 1.0
  flow_back: true
  max_num_iterations: 10
  keyframe_parallax: 10
  frame_rate_hz: 30
  # Ours, not the authors' (VINS stops on its 8-10 iterations or a time budget): Ceres' relative cost
  # change at which a solve stops. 1e-3 scores like 1e-6 on the twins with 40-60 % fewer
  # iterations (lib/vio/include/es/vio/estimator_options.hpp).
  function_tolerance: 1.0e-3
  # Ours: whether the initial SfM's bundle adjustment estimates a gyroscope bias correction (true)
  # or takes the gyroscope's rotations as they are and leaves the bias to the window solves
  # (false). On event frames of a camera sliding past a plane its correction was 0.10-0.18 rad/s
  # off (bas-relief: a short window of a camera sliding past a plane trades rotation for
  # translation, and event tracks are 2-4x noisier than image tracks). Over the 10 full-length
  # twins false gave the smaller error on 7 of 10 on events (shapes_translation 2.83 -> 0.40 %) and
  # true on 8 of 10 on images (dynamic_translation 3 restarts -> 0): The commit that set it has the figures (git log -S on the key).
  sfm_gyro_bias: true
  # Ours: the KLT backward check's bound on event frames, px (VINS-Fusion's 0.5 px is set for 752 px
  # images; the DAVIS240C's are 240 px wide). Event tracks are 4-6x further off their true place than
  # image tracks after one frame; at 0.25 the tracks kept drift 9-16 % less against the twins'
  # ray-cast truth (es-probe-person), and over two full-length draws of the 10 twins the position
  # error was smaller on 6 of 10 (geometric mean x0.90, x0.87; hdr_poster 5.5 -> 3.1 %; poster_6dof
  # and hdr_boxes worse); on the twins re-rendered with the measured refractory period, the median
  # of three draws per twin gave a geometric mean of 0.636 % against 0.688. Images keep 0.5 (0.25
  # did not help them). The commit that set it has the figures (git log -S on the key).
  # Ours: event tracks are refined against their first frame's patch where the frame-to-frame
  # place is within 1 px of it (anchor_refine_max_px; frame-to-frame KLT random-walks on event
  # frames: drift against the twins' truth 1.59 -> 1.30 px over all observations, 5.67 -> 4.09 px at
  # 16+ frames; over three draws of the 10 twins the geometric mean of the medians 0.636 -> 0.531 %,
  # better on 6 of 10; 2 px drifts less but one hdr_poster draw did not initialize before 16 s).
  # The commit that set it has the figures (git log -S on the key). Images are not screened with it.
  # VINS-Fusion's post-solve outlier rejection (outliersRejection), on images at 5 px (x 460 on the
  # normalized plane; VINS-Fusion's is 3): two screens of three draws of the 10 twins, median
  # per twin: geometric mean 0.154 -> 0.133 % and 0.158 -> 0.132 % (the twins
  # of the new sampler), position better on 7 and 8 of 10, dynamic_translation 0.575 -> 0.209, no
  # restart. On event frames, at VINS-Fusion's own 3 px: over five frame-clock draws of the 10
  # full-length twins the geometric mean of the medians 0.496 -> 0.478 % (x0.92 +- 0.07 by
  # screen_compare.py, better on 6 of 10) and 0.069 -> 0.056 deg/m (x0.72 +- 0.14, 9 of 10), no
  # restart; most of it the person of dynamic_*, whose tracks the front end's checks keep almost as
  # often as the static scene's (es-probe-person: 86 % against 91 %): dynamic_6dof yaw 0.351 -> 0.252,
  # dynamic_translation 0.569 -> 0.256 deg/m. 2 px: x1.00 and x0.94, not kept. (On the older twins
  # 5 px had not helped: 0.636 -> 0.607 %, better on 4 of 10.)
  # VINS-Fusion's predictPtsInNextFrame from the IMU-propagated pose (predict_with_depth) on event
  # frames: over five draws of the 10 twins (F_threshold 0.98-1.02) the geometric mean of the
  # medians 0.593 -> 0.547 %, 0.098 -> 0.082 deg/m, better on 7 of 10 in each, no restart (most of
  # it hdr_poster, 1.02 -> 0.61 %; 0.558 -> 0.540 % without it). Images: no change (0.158 -> 0.156 %,
  # 5 of 10), so off there. The commits that set them have the figures (git log -S on the key).
  # Event frames drawn with the gyroscope's turn taken out of each slice (compensate_rotation, step
  # decay only: with another decay the run takes its frames as they are and says so), blurred by
  # 1 px before corners and KLT, and VINS-Mono's rule for which tracks enter the solve (2
  # observations, a start 2 frames before the window's end). On the twins with the poster at the
  # real poster's density, five draws of the 10: geometric mean of the medians 0.540
  # -> 0.454 %, 0.081 -> 0.062 deg/m, better on 7 of 10, no restart in 100 runs (on the earlier
  # poster twins, whose frames were smeared 4x, 0.547 -> 0.531 and the poster twins doubled).
  # The commit that set it has the figures (git log -S on the key).
  # On images only, VINS-Mono's Cauchy loss on the reprojections (reprojection_loss: cauchy), each
  # window's first 5 s after its initialization under Huber: from an initialization the person of
  # dynamic_* has corrupted, Cauchy let the IMU run away with the window (one of three draws of
  # dynamic_translation, 638 %), which the convex start prevents. Five draws of the 10 twins
  #, geometric mean of the medians 0.152 -> 0.119 %, 0.028 -> 0.021 deg/m, better on 9
  # of 10. On event frames 0.501 -> 0.492 % and 0.060 -> 0.067 deg/m over five draws
  # (dynamic_translation 1.99 -> 2.72 %): not there. The commit that set it has the figures (git log -S on the key).
  # On images only, VINS-Mono's paper's keyframe rule (keyframe_parallax_derotated): the parallax
  # that makes a keyframe is measured with the gyroscope's turn between the two frames taken out (its
  # code compares the raw points). Nine draws of the 10 twins: position x0.814 +- 0.025
  # (screen_compare.py), yaw x0.971 +- 0.059; the paper's position met in all 90 runs (dynamic_6dof
  # 0.569 -> 0.130 %, poster_6dof 0.084 -> 0.142). On event frames x1.069 +- 0.053, yaw x1.22: not
  # there. The commit that set it has the figures (git log -S on the key).
  # On images only, the front end's outlier mask (outlier_mask_px 15, for 90 frames, where two
  # rejected tracks lie within 30 px of each other): no new corner where the solve keeps rejecting
  # tracks, what the person of dynamic_* makes, whose strong corners otherwise refill its place at
  # once. Five frame-clock draws of the 10 twins: position x0.922 +- 0.049 (screen_compare.py),
  # yaw x0.766 +- 0.075, dynamic_6dof 0.102 -> 0.034 deg/m; on seeds 1 and 2 of the dynamic twins
  # x0.83 and x0.66, no restart. One restart in the 50 default-scene runs (dynamic_translation,
  # draw 4), whose initialization had already carried the accelerometer bias to 2.3 m/s^2 without
  # the mask. On event frames x0.95 +- 0.19, yaw x0.95 +- 0.44 on the dynamic twins: not there. The
  # commit that set it has the figures (git log -S on the key).
  # Over the keys above for one frame kind.
  events: {sfm_gyro_bias: false, flow_back_max_px: 0.25, anchor_refine_max_px: 1, predict_with_depth: true,
           compensate_rotation: true, blur_sigma_px: 1.0, track_min_observations: 2, track_start_margin: 2,
           outlier_reprojection_px: 3}
  images: {outlier_reprojection_px: 5, reprojection_loss: cauchy, keyframe_parallax_derotated: true,
           outlier_mask_px: 15, outlier_mask_frames: 90, outlier_mask_cluster: 2}

evaluation:
  align: se3
  align_window_s: [3, 8]       # seconds after the first ground-truth stamp
  max_time_difference_s: 0.02

# Table 2 of the paper: every ECD sequence slices by time and number at 30 Hz, rectifies polarity
# and uses step decay; they differ in event contribution and event window size.
accumulator_defaults:
  slice_method: time_and_number
  frame_rate_hz: 30
  no_motion_threshold: 0
  polarity: rectify
  decay_function: step
  decay_param: 0.1
  min_potential: 0.0
  max_potential: 1.0
  neutral_potential: 0.0

# sim_twin: the es-sim twin, replaying the sequence's recorded motion (its ground truth in the shared
# data); sim_twin_fallback: the analytic-motion twin taken when the shared data is absent
# (es::sweep::choose_twin; es-sweep render-twins and es-eval --paper say which one ran).
# table1: the paper's Table 1, on the recording. vins_fusion: the paper's estimator on the twin, what
# es-vio is held to (scripts/acceptance_report.py): VINS-Fusion with the authors' DAVIS240C
# configuration (mono + IMU, multiple_thread 0, td fixed at 0, no solver time limit), run offline by
# the peer runner in ../shared/peers/vins-fusion (draws.sh) on main at 31698dd, on that commit's
# full-length replay twins: on the Table 2 event frames es-accumulate writes (events) and on the
# rendered images (images). Mean position error % and mean yaw error deg/m as es-eval scores them.
# events: the median of three draws, keyframe_parallax 10.0, 9.9 and 10.1 (a 1 % nudge; VINS-Fusion
# never calls rejectWithF, so F_threshold draws are one run). Their per-draw yaw was kept only as a
# range, [lowest, highest] (yaw_deg_per_m_range): where the median is known it is yaw_deg_per_m
# (dynamic_6dof and boxes_translation, stated with the draws; poster_translation,
# shapes_translation and hdr_poster, whose three draws gave the same figure); elsewhere the range
# alone is known, and a range's midpoint is not its median. images: one figure per twin, as it was
# recorded, taken as the median es-vio is to meet (the draws behind it were not listed). The runs'
# outputs were not kept, so nothing more can be recovered; draws.sh on today's twins (es-sim has
# changed since) would measure other twins.
sequences:
  dynamic_6dof:
    sensor: DAVIS240C
    scene: dynamic
    motion: 6dof
    url: https://rpg.ifi.uzh.ch/datasets/davis/dynamic_6dof.zip
    sim_twin: configs/sim/dynamic_6dof.yaml
    sim_twin_fallback: configs/sim/dynamic_6dof_analytic.yaml
    accumulator: {event_contribution: 0.2, event_window_size: 10000}
    table1: {proposed: {position_pct: 0.29, yaw_deg_per_m: 0.02}, state_of_the_art: {position_pct: 0.56, yaw_deg_per_m: 0.41}}
    vins_fusion: {events: {position_pct: 1.82, yaw_deg_per_m: 0.21, yaw_deg_per_m_range: [0.15, 0.30]},
                  images: {position_pct: 0.615, yaw_deg_per_m: 0.025}}
  dynamic_translation:
    sensor: DAVIS240C
    scene: dynamic
    motion: translation
    url: https://rpg.ifi.uzh.ch/datasets/davis/dynamic_translation.zip
    sim_twin: configs/sim/dynamic_translation.yaml
    sim_twin_fallback: configs/sim/dynamic_translation_analytic.yaml
    accumulator: {event_contribution: 0.33, event_window_size: 10000}
    table1: {proposed: {position_pct: 0.24, yaw_deg_per_m: 0.05}, state_of_the_art: {position_pct: 0.39, yaw_deg_per_m: 0.06}}
    vins_fusion: {events: {position_pct: 3.20, yaw_deg_per_m_range: [0.25, 4.4]},
                  images: {position_pct: 0.425, yaw_deg_per_m: 0.046}}
  shapes_6dof:
    sensor: DAVIS240C
    scene: shapes
    motion: 6dof
    url: https://rpg.ifi.uzh.ch/datasets/davis/shapes_6dof.zip
    sim_twin: configs/sim/shapes_6dof.yaml
    sim_twin_fallback: configs/sim/shapes_6dof_analytic.yaml
    accumulator: {event_contribution: 0.2, event_window_size: 3000}
    table1: {proposed: {position_pct: 0.55, yaw_deg_per_m: 0.08}, state_of_the_art: {position_pct: 0.42, yaw_deg_per_m: 0.18}}
    vins_fusion: {events: {position_pct: 6.06, yaw_deg_per_m_range: [0.49, 0.58]},
                  images: {position_pct: 0.475, yaw_deg_per_m: 0.091}}
  shapes_translation:
    sensor: DAVIS240C
    scene: shapes
    motion: translation
    url: https://rpg.ifi.uzh.ch/datasets/davis/shapes_translation.zip
    sim_twin: configs/sim/shapes_translation.yaml
    sim_twin_fallback: configs/sim/shapes_translation_analytic.yaml
    accumulator: {event_contribution: 0.2, event_window_size: 3000}
    table1: {proposed: {position_pct: 0.45, yaw_deg_per_m: 0.11}, state_of_the_art: {position_pct: 0.46, yaw_deg_per_m: 0.10}}
    vins_fusion: {events: {position_pct: 2.64, yaw_deg_per_m: 0.40},
                  images: {position_pct: 0.629, yaw_deg_per_m: 0.124}}
  boxes_6dof:
    sensor: DAVIS240C
    scene: boxes
    motion: 6dof
    url: https://rpg.ifi.uzh.ch/datasets/davis/boxes_6dof.zip
    sim_twin: configs/sim/boxes_6dof.yaml
    sim_twin_fallback: configs/sim/boxes_6dof_analytic.yaml
    accumulator: {event_contribution: 0.2, event_window_size: 15000}
    table1: {proposed: {position_pct: 0.29, yaw_deg_per_m: 0.05}, state_of_the_art: {position_pct: 0.36, yaw_deg_per_m: 0.11}}
    vins_fusion: {events: {position_pct: 804, yaw_deg_per_m_range: [1.2, 1.7]},
                  images: {position_pct: 0.369, yaw_deg_per_m: 0.082}}
  boxes_translation:
    sensor: DAVIS240C
    scene: boxes
    motion: translation
    url: https://rpg.ifi.uzh.ch/datasets/davis/boxes_translation.zip
    sim_twin: configs/sim/boxes_translation.yaml
    sim_twin_fallback: configs/sim/boxes_translation_analytic.yaml
    accumulator: {event_contribution: 0.2, event_window_size: 15000}
    table1: {proposed: {position_pct: 0.28, yaw_deg_per_m: 0.03}, state_of_the_art: {position_pct: 0.31, yaw_deg_per_m: 0.08}}
    vins_fusion: {events: {position_pct: 0.560, yaw_deg_per_m: 0.020, yaw_deg_per_m_range: [0.014, 0.031]},
                  images: {position_pct: 0.198, yaw_deg_per_m: 0.063}}
  poster_6dof:
    sensor: DAVIS240C
    scene: poster
    motion: 6dof
    url: https://rpg.ifi.uzh.ch/datasets/davis/poster_6dof.zip
    sim_twin: configs/sim/poster_6dof.yaml
    sim_twin_fallback: configs/sim/poster_6dof_analytic.yaml
    accumulator: {event_contribution: 0.2, event_window_size: 10000}
    table1: {proposed: {position_pct: 0.21, yaw_deg_per_m: 0.02}, state_of_the_art: {position_pct: 0.40, yaw_deg_per_m: 0.16}}
    vins_fusion: {events: {position_pct: 60.9, yaw_deg_per_m_range: [1.2, 1.3]},
                  images: {position_pct: 0.595, yaw_deg_per_m: 0.115}}
  poster_translation:
    sensor: DAVIS240C
    scene: poster
    motion: translation
    url: https://rpg.ifi.uzh.ch/datasets/davis/poster_translation.zip
    sim_twin: configs/sim/poster_translation.yaml
    sim_twin_fallback: configs/sim/poster_translation_analytic.yaml
    accumulator: {event_contribution: 0.33, event_window_size: 10000}
    table1: {proposed: {position_pct: 0.13, yaw_deg_per_m: 0.04}, state_of_the_art: {position_pct: 0.46, yaw_deg_per_m: 0.10}}
    vins_fusion: {events: {position_pct: 5.84, yaw_deg_per_m: 1.5},
                  images: {position_pct: 0.163, yaw_deg_per_m: 0.069}}
  hdr_poster:
    sensor: DAVIS240C
    scene: hdr_poster
    motion: 6dof
    url: https://rpg.ifi.uzh.ch/datasets/davis/hdr_poster.zip
    sim_twin: configs/sim/hdr_poster.yaml
    sim_twin_fallback: configs/sim/hdr_poster_analytic.yaml
    accumulator: {event_contribution: 0.2, event_window_size: 10000}
    table1: {proposed: {position_pct: 0.30, yaw_deg_per_m: 0.05}, state_of_the_art: {position_pct: 0.33, yaw_deg_per_m: 0.19}}
    vins_fusion: {events: {position_pct: 10.9, yaw_deg_per_m: 0.87},
                  images: {position_pct: 0.745, yaw_deg_per_m: 0.209}}
  hdr_boxes:
    sensor: DAVIS240C
    scene: hdr_boxes
    motion: 6dof
    url: https://rpg.ifi.uzh.ch/datasets/davis/hdr_boxes.zip
    sim_twin: configs/sim/hdr_boxes.yaml
    sim_twin_fallback: configs/sim/hdr_boxes_analytic.yaml
    accumulator: {event_contribution: 0.2, event_window_size: 20000}
    table1: {proposed: {position_pct: 0.27, yaw_deg_per_m: 0.02}, state_of_the_art: {position_pct: 0.59, yaw_deg_per_m: 0.20}}
    vins_fusion: {events: {position_pct: 0.797, yaw_deg_per_m_range: [0.18, 0.23]},
                  images: {position_pct: 0.634, yaw_deg_per_m: 0.109}}

# Not an ECD sequence: the paper's own UAV flight with a DAVIS346 (Table 2, last row).
other_settings:
  uav_flight:
    sensor: DAVIS346
    accumulator: {slice_method: time_and_number, frame_rate_hz: 30, polarity: rectify, decay_function: step,
                  event_contribution: 0.5, event_window_size: 20000, no_motion_threshold: 200}
