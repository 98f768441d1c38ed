// The parameter table: one line per parameter. Ids are stable forever: never reuse or renumber
// one; append new parameters with the next free id. Defaults are the paper's values.
//
// HARMONI_PARAM(Enum, id, "dotted.name", type, default, min, max, "unit", live, "description")
// type: Float, Int or Bool. live: true if it may change while the robots move.

// --- arm: torque shaping and safety (ids 1 and 2 are retired: never reuse them; the list of
// retired ids is kRetiredParamIds in params.hpp) ---
HARMONI_PARAM(kArmTauRateLimit, 3, "arm.safety.tau_rate_limit", Float, 1.0, 0.01, 1.0, "Nm/cycle", false,
              "Largest change of any commanded joint torque in one 1 ms cycle")
HARMONI_PARAM(kArmMovingThreshold, 4, "arm.safety.moving_threshold", Float, 0.02, 0.001, 0.5, "rad/s", false,
              "Joint speed above which an arm counts as moving (non-live parameters are refused)")
HARMONI_PARAM(kArmStateTimeout, 5, "arm.safety.state_timeout", Int, 15, 2, 100, "frames", false,
              "An arm state older than this many frames counts as lost (15: the base command is zero 16 ms after the last good state)")
// --- log ---
HARMONI_PARAM(kLogCycleDivider, 20, "log.cycle_divider", Int, 10, 1, 1000, "frames", false,
              "A cycle record is logged every this many frames")
HARMONI_PARAM(kLogEnabled, 21, "log.enabled", Bool, 1, 0, 1, "", true,
              "Write data records to the log")
// --- base ---
HARMONI_PARAM(kBaseCmdPeriod, 100, "base.cmd_period", Int, 20, 10, 100, "frames", false,
              "Period of the 0x111 motion command stream (the Hunter times out after 500 ms)")
HARMONI_PARAM(kBaseFeedbackTimeout, 101, "base.feedback_timeout", Int, 100, 40, 400, "frames", false,
              "No 0x221 motion state for this long stops the base and raises the stop cue")
HARMONI_PARAM(kBaseStateTimeout, 102, "base.state_timeout", Int, 350, 150, 1000, "frames", false,
              "No 0x211 system state for this long stops the base (it is sent every 100 ms)")
HARMONI_PARAM(kBaseRequestRetry, 103, "base.request_retry", Int, 100, 20, 1000, "frames", false,
              "Repeat a CAN-mode or brake-release request until 0x211 confirms it")
HARMONI_PARAM(kBaseMaxAccel, 104, "base.max_accel", Float, 0.8, 0.1, 3.0, "m/s^2", true,
              "Largest rise of the commanded speed magnitude")
HARMONI_PARAM(kBaseMaxDecel, 105, "base.max_decel", Float, 1.5, 0.1, 5.0, "m/s^2", true,
              "Largest fall of the commanded speed magnitude (faults stop at once)")
HARMONI_PARAM(kBaseMaxSteerRate, 106, "base.max_steer_rate", Float, 0.8, 0.05, 3.0, "rad/s", true,
              "Largest change rate of the commanded inner front-wheel angle")
HARMONI_PARAM(kBaseMaxSpeed, 107, "base.max_speed", Float, 1.5, 0.05, 1.5, "m/s", true,
              "Commanded speed limit (the Hunter 2.0 accepts at most 1.5 m/s)")
HARMONI_PARAM(kBaseFaultClearCode, 108, "base.fault_clear_code", Int, 255, 0, 255, "", true,
              "0x441 byte sent to clear base faults: 255 (0xFF) per the protocol sheet, 0 per the "
              "English manual")
HARMONI_PARAM(kBaseRecoverableFaults, 109, "base.recoverable_fault_mask", Int, 4608, 0, 65535, "",
              true,
              "Fault-word bits that stop the base only while set (default 0x1200: host "
              "communication lost in either layout); other bits latch until cleared")
HARMONI_PARAM(kBaseWheelbase, 110, "base.wheelbase", Float, 0.650, 0.3, 1.5, "m", false,
              "Hunter wheelbase L of the bicycle model")
HARMONI_PARAM(kBaseTrack, 111, "base.track", Float, 0.605, 0.3, 1.5, "m", false,
              "Hunter front track W for the inner-wheel angle")
HARMONI_PARAM(kBaseMaxCentralSteer, 112, "base.max_central_steer", Float, 0.461, 0.05, 0.461, "rad",
              false, "Limit of the central (bicycle) steering angle")
HARMONI_PARAM(kBaseMaxInnerSteer, 113, "base.max_inner_steer", Float, 0.576, 0.05, 0.576, "rad",
              false, "Limit of the inner front-wheel angle sent in 0x111")
HARMONI_PARAM(kBaseSteerSpeedFloor, 114, "base.steer_speed_floor", Float, 0.1, 0.01, 0.5, "m/s",
              true, "Below this speed the steering for a yaw-rate request fades linearly to straight")
HARMONI_PARAM(kBaseYawDeadband, 115, "base.yaw_deadband", Float, 0.001, 0.0, 0.1, "rad/s", true,
              "Requested yaw rates smaller than this steer straight (avoids jitter at zero)")
// --- nav ---
HARMONI_PARAM(kNavFootprintLength, 200, "nav.footprint.length", Float, 0.98, 0.3, 2.0, "m", false,
              "Length of the Hunter's rectangular footprint (convex hull of the base, unverified)")
HARMONI_PARAM(kNavFootprintWidth, 201, "nav.footprint.width", Float, 0.75, 0.3, 2.0, "m", false,
              "Width of the Hunter's rectangular footprint")
// Ids 202-204 are retired (never reuse them): nav.footprint.center_offset and nav.min_turn_radius
// are derived (from nav.footprint.rear and from base.wheelbase / base.max_central_steer), and
// nav.wheelbase was base.wheelbase stored twice.
HARMONI_PARAM(kNavInflationRadius, 205, "nav.inflation.radius", Float, 1.0, 0.4, 3.0, "m", false,
              "Inflation reaches this far from obstacles; keep it above the circumscribed radius")
HARMONI_PARAM(kNavInflationScaling, 206, "nav.inflation.cost_scaling", Float, 10.0, 0.1, 100.0, "1/m", false,
              "Exponential decay of inflated cost (costmap_2d cost_scaling_factor)")
HARMONI_PARAM(kNavNeutralCost, 207, "nav.plan.neutral_cost", Float, 50.0, 1.0, 200.0, "", false,
              "Cost of a free cell for the Dijkstra plan (navfn COST_NEUTRAL)")
HARMONI_PARAM(kNavCostFactor, 208, "nav.plan.cost_factor", Float, 0.8, 0.0, 5.0, "", false,
              "Weight of the costmap value in the Dijkstra cell cost (navfn COST_FACTOR)")
HARMONI_PARAM(kNavLidarX, 209, "nav.lidar.x", Float, 0.25, -1.0, 1.5, "m", false,
              "Lidar position ahead of the rear axle (the robot file's lidar.x_m)")
HARMONI_PARAM(kNavLidarY, 210, "nav.lidar.y", Float, 0.0, -1.0, 1.0, "m", false,
              "Lidar position left of the rear axle")
HARMONI_PARAM(kNavLidarYaw, 211, "nav.lidar.yaw", Float, 0.0, -3.1416, 3.1416, "rad", false,
              "Lidar beam 0 direction relative to the base heading")
HARMONI_PARAM(kNavLidarMinRange, 212, "nav.lidar.min_range", Float, 0.12, 0.0, 2.0, "m", false,
              "Returns closer than this are ignored (YDLidar X4: 0.12 m)")
HARMONI_PARAM(kNavLidarMaxRange, 213, "nav.lidar.max_range", Float, 10.0, 1.0, 30.0, "m", false,
              "Returns beyond this are ignored (YDLidar X4: 10 m)")
HARMONI_PARAM(kNavLidarMarkRange, 214, "nav.lidar.mark_range", Float, 5.0, 0.5, 30.0, "m", true,
              "Returns up to this range mark obstacles (costmap_2d obstacle_range)")
HARMONI_PARAM(kNavLidarClearRange, 215, "nav.lidar.clear_range", Float, 6.0, 0.5, 30.0, "m", true,
              "Beams clear free space up to this range (costmap_2d raytrace_range)")
HARMONI_PARAM(kNavDwaSimTime, 216, "nav.dwa.sim_time", Float, 1.7, 0.5, 4.0, "s", false,
              "DWA rollout horizon (dwa_local_planner sim_time)")
HARMONI_PARAM(kNavDwaSimDt, 217, "nav.dwa.sim_dt", Float, 0.05, 0.01, 0.2, "s", false,
              "Step of the DWA forward simulation")
HARMONI_PARAM(kNavDwaSpeedSamples, 218, "nav.dwa.speed_samples", Int, 20, 1, 32, "", false,
              "Speed samples across the dynamic window")
HARMONI_PARAM(kNavDwaSteerSamples, 219, "nav.dwa.steer_samples", Int, 20, 1, 32, "", false,
              "Steering-angle samples across the dynamic window")
HARMONI_PARAM(kNavDwaMaxSpeed, 220, "nav.dwa.max_speed", Float, 0.5, 0.0, 1.5, "m/s", true,
              "Fastest sampled speed (the base is capped at 0.5 m/s)")
HARMONI_PARAM(kNavDwaMinSpeed, 221, "nav.dwa.min_speed", Float, 0.0, -0.5, 0.0, "m/s", true,
              "Slowest sampled speed; negative allows reversing")
HARMONI_PARAM(kNavDwaAccel, 222, "nav.dwa.accel", Float, 1.0, 0.05, 5.0, "m/s^2", true,
              "Speed change limit of the dynamic window (Hunter value unverified)")
HARMONI_PARAM(kNavDwaSteerRate, 223, "nav.dwa.steer_rate", Float, 1.0, 0.05, 5.0, "rad/s", true,
              "Central steering-angle rate limit of the dynamic window (unverified)")
HARMONI_PARAM(kNavDwaWindow, 224, "nav.dwa.window", Float, 1.0, 0.05, 2.0, "s", true,
              "Reach of the dynamic window: current speed and steering +- limit * window")
HARMONI_PARAM(kNavDwaPathBias, 225, "nav.dwa.path_distance_bias", Float, 0.6, 0.0, 100.0, "1/m", true,
              "Weight of the endpoint's distance to the global path (noetic default)")
HARMONI_PARAM(kNavDwaGoalBias, 226, "nav.dwa.goal_distance_bias", Float, 0.8, 0.0, 100.0, "1/m", true,
              "Weight of the endpoint's Dijkstra distance to the goal (noetic default)")
HARMONI_PARAM(kNavDwaOccdistScale, 227, "nav.dwa.occdist_scale", Float, 0.01, 0.0, 10.0, "", true,
              "Weight of the highest costmap value along a rollout (dwa occdist_scale)")
HARMONI_PARAM(kNavDwaOutputDt, 228, "nav.dwa.output_dt", Float, 0.01, 0.005, 0.05, "s", false,
              "Pose spacing of the output trajectory; the haptic cue reads pose t+40 (eq. 9)")
HARMONI_PARAM(kNavGoalTolerance, 229, "nav.goal.xy_tolerance", Float, 0.2, 0.02, 1.0, "m", true,
              "The goal counts as reached within this distance of the rear axle")
HARMONI_PARAM(kNavNearObstacle, 230, "nav.near_obstacle_distance", Float, 0.5, 0.0, 3.0, "m", true,
              "An obstacle this close to the footprint sets the flag that lowers K_v (eq. 7)")
HARMONI_PARAM(kNavSliceUnits, 231, "nav.slice_units", Int, 3000, 100, 100000, "units", false,
              "Planner work per frame (about one cell visit per unit); bounds the slice time")
HARMONI_PARAM(kNavLidarClearNoReturn, 232, "nav.lidar.clear_on_no_return", Bool, 0, 0, 1, "", true,
              "Treat a beam without return as free space up to the clear range")
// --- arm: leader and follower laws (issue 4) ---
HARMONI_PARAM(kArmWsKTrans, 300, "arm.lra.ws_stiffness_yz", Float, 600.0, 0.0, 2000.0, "N/m", true,
              "Navigation workspace impedance of the leader along y and z (tau_T)")
HARMONI_PARAM(kArmWsKRot, 301, "arm.lra.ws_stiffness_roll_pitch", Float, 30.0, 0.0, 100.0, "Nm/rad", true,
              "Navigation workspace impedance of the leader about roll and pitch (tau_T)")
HARMONI_PARAM(kArmWsKHome, 302, "arm.lra.ws_home_stiffness_x", Float, 150.0, 0.0, 1000.0, "N/m", true,
              "Spring along x that drives the leader home after it passed VB_e (eq. 7)")
HARMONI_PARAM(kArmWsDTrans, 303, "arm.lra.ws_damping_trans", Float, 30.0, 0.0, 200.0, "N*s/m", true,
              "Translational damping of the navigation workspace impedance")
HARMONI_PARAM(kArmWsDRot, 304, "arm.lra.ws_damping_rot", Float, 1.5, 0.0, 20.0, "Nm*s/rad", true,
              "Rotational damping of the navigation workspace impedance")
HARMONI_PARAM(kArmFraKpShoulder, 310, "arm.fra.kp_shoulder", Float, 600.0, 0.0, 1500.0, "Nm/rad", true,
              "eq. 2 stiffness of follower joints 1-4")
HARMONI_PARAM(kArmFraKpWrist, 311, "arm.fra.kp_wrist", Float, 150.0, 0.0, 500.0, "Nm/rad", true,
              "eq. 2 stiffness of follower joints 5-7")
HARMONI_PARAM(kArmFraKdShoulder, 312, "arm.fra.kd_shoulder", Float, 40.0, 0.0, 150.0, "Nm*s/rad", true,
              "eq. 2 damping of follower joints 1-4 (opposes the follower's velocity)")
HARMONI_PARAM(kArmFraKdWrist, 313, "arm.fra.kd_wrist", Float, 10.0, 0.0, 50.0, "Nm*s/rad", true,
              "eq. 2 damping of follower joints 5-7")
HARMONI_PARAM(kArmFraReflectTrans, 314, "arm.fra.reflect_stiffness_trans", Float, 200.0, 0.0, 1000.0, "N/m", true,
              "K_fra translational: the follower's pose error felt on the leader (eq. 1)")
HARMONI_PARAM(kArmFraReflectRot, 315, "arm.fra.reflect_stiffness_rot", Float, 10.0, 0.0, 50.0, "Nm/rad", true,
              "K_fra rotational: the follower's orientation error felt on the leader")
HARMONI_PARAM(kArmNsAlpha, 316, "arm.ns.alpha", Float, 1.0, 0.0, 50.0, "Nm/rad", true,
              "eq. 3 null-space stiffness alpha; the damping is beta = 2 sqrt(alpha)")
HARMONI_PARAM(kArmAlignK, 320, "arm.lra.align_stiffness", Float, 300.0, 0.0, 1000.0, "Nm/rad", true,
              "Leader joint stiffness while it is driven to the follower (ALIGN) and homed (RETURN)")
HARMONI_PARAM(kArmAlignD, 321, "arm.lra.align_damping", Float, 25.0, 0.0, 100.0, "Nm*s/rad", true,
              "Leader joint damping in ALIGN and RETURN")
HARMONI_PARAM(kArmLockK, 322, "arm.lra.lock_stiffness", Float, 600.0, 0.0, 1500.0, "Nm/rad", true,
              "Leader joint stiffness while locked during DROP and when its state is stale")
HARMONI_PARAM(kArmLockD, 323, "arm.lra.lock_damping", Float, 40.0, 0.0, 150.0, "Nm*s/rad", true,
              "Leader joint damping while locked")
HARMONI_PARAM(kArmLimitMargin, 324, "arm.safety.limit_margin", Float, 0.1, 0.0, 0.5, "rad", true,
              "Joint-limit repulsion starts this far from a limit")
HARMONI_PARAM(kArmLimitK, 325, "arm.safety.limit_stiffness", Float, 30.0, 0.0, 200.0, "Nm/rad", true,
              "Joint-limit repulsion stiffness")
HARMONI_PARAM(kArmDropSpeedFraction, 326, "arm.fra.drop_speed_fraction", Float, 0.2, 0.05, 0.5, "", false,
              "Fraction of the Panda's joint velocity/acceleration/jerk limits used for the drop motion")
HARMONI_PARAM(kArmDropOpenFrames, 327, "arm.fra.drop_open_frames", Int, 500, 50, 5000, "frames", false,
              "Time the follower waits over the bin with the gripper open")
// eq. 3's pseudo-inverse is exact away from singularities and damped only near them; id 318
// (arm.ns.lambda, a constant damping everywhere) is retired.
HARMONI_PARAM(kArmNsSigmaThreshold, 330, "arm.ns.sigma_threshold", Float, 0.05, 0.005, 0.5, "", true,
              "epsilon: below this smallest singular value of the leader's J the null-space "
              "pseudo-inverse is damped (eq. 3)")
HARMONI_PARAM(kArmNsLambdaMax, 331, "arm.ns.lambda_max", Float, 0.05, 0.01, 1.0, "", true,
              "lambda_max: damping at a singularity, lambda^2 = lambda_max^2 (1 - (sigma/epsilon)^2) "
              "below epsilon (eq. 3); keep it at most epsilon, or N changes abruptly near epsilon")
// --- modes: the state machine (issue 4) ---
HARMONI_PARAM(kModesMarkerId, 400, "modes.marker_id", Int, 7, 0, 1023, "", true,
              "ArUco id of the object's marker; any other id never switches modes")
HARMONI_PARAM(kModesDetections, 401, "modes.detections_needed", Int, 5, 1, 100, "", true,
              "Consecutive detections of the marker in reach before NAV switches to ALIGN")
HARMONI_PARAM(kModesGraspMin, 402, "modes.grasp_min_distance", Float, 0.20, 0.05, 1.0, "m", true,
              "Nearest object distance in front of the follower that counts as graspable")
HARMONI_PARAM(kModesGraspMax, 403, "modes.grasp_max_distance", Float, 0.45, 0.05, 1.5, "m", true,
              "Farthest object distance in front of the follower that counts as graspable")
HARMONI_PARAM(kModesAlignTol, 404, "modes.align_tolerance", Float, 0.05, 0.005, 0.5, "rad", true,
              "ALIGN ends when every leader joint is within this of the follower's")
HARMONI_PARAM(kModesStill, 405, "modes.still_speed", Float, 0.05, 0.001, 0.5, "rad/s", true,
              "Leader joint speed below which it counts as nearly still")
// --- modes: navigation mapping and haptic cue (eq. 7, 8, 9) ---
HARMONI_PARAM(kNavMapVbInner, 420, "teleop.vb_inner", Float, 0.05, 0.0, 0.2, "m", true,
              "VB_i: dead band of the leader's x displacement (eq. 7)")
HARMONI_PARAM(kNavMapVbOuter, 421, "teleop.vb_outer", Float, 0.4, 0.1, 0.6, "m", true,
              "VB_e: beyond it the leader stops commanding the base and is driven home (eq. 7)")
HARMONI_PARAM(kNavMapKvFree, 422, "teleop.k_v_free", Float, 0.5, 0.0, 2.0, "m/s", true,
              "K_v with no obstacle near (eq. 7)")
HARMONI_PARAM(kNavMapKvNear, 423, "teleop.k_v_near", Float, 0.2, 0.0, 2.0, "m/s", true,
              "K_v with an obstacle near (eq. 7)")
HARMONI_PARAM(kNavMapKr, 424, "teleop.k_r", Float, -1.0, -3.0, 3.0, "1/s", true,
              "K_r: base turn rate per radian of leader rotation (eq. 8)")
HARMONI_PARAM(kNavMapVMax, 425, "teleop.v_max", Float, 0.5, 0.0, 0.5, "m/s", true,
              "Base speed cap")
HARMONI_PARAM(kHapticEnabled, 430, "haptic.enabled", Bool, 1, 0, 1, "", true,
              "Haptic cue on; off is the experiment condition 'no haptic' (the reference is still logged)")
HARMONI_PARAM(kHapticKx, 431, "haptic.k_fmr_x", Float, 40.0, 0.0, 200.0, "N/m", true,
              "K_fmr along x: force per metre of along-track error to the t+40 pose (eq. 9)")
HARMONI_PARAM(kHapticKyaw, 432, "haptic.k_fmr_yaw", Float, 2.0, 0.0, 10.0, "Nm/rad", true,
              "K_fmr about z: moment per radian of heading error to the t+40 pose (eq. 9)")
HARMONI_PARAM(kHapticLookahead, 433, "haptic.lookahead_steps", Int, 40, 1, 170, "steps", true,
              "Trajectory step the cue pulls towards (the paper's t+40)")
HARMONI_PARAM(kNavDwaSpeedBias, 233, "nav.dwa.speed_bias", Float, 0.5, 0.0, 10.0, "", true,
              "Cost of standing still relative to full speed (Fox 1997 velocity term; 0 = ROS)")
// --- geometry from the robot file (hal/robot/hunter-panda.toml; issue: one robot description) ---
HARMONI_PARAM(kArmFraCameraX, 460, "arm.fra.camera_x", Float, 0.05, -0.3, 0.3, "m", false,
              "Eye-in-hand camera origin along the FRA flange's x (camera axes = flange axes)")
HARMONI_PARAM(kArmFraCameraY, 461, "arm.fra.camera_y", Float, 0.0, -0.3, 0.3, "m", false,
              "Eye-in-hand camera origin along the FRA flange's y")
HARMONI_PARAM(kArmFraCameraZ, 462, "arm.fra.camera_z", Float, 0.0, -0.3, 0.3, "m", false,
              "Eye-in-hand camera origin along the FRA flange's z (out of the hand)")
HARMONI_PARAM(kNavFootprintRear, 463, "nav.footprint.rear", Float, 0.21, 0.0, 1.0, "m", false,
              "The footprint's rear edge behind the rear axle; its centre is length / 2 - rear ahead")
// --- control laws: leader return about γ (eq. 8) ---
HARMONI_PARAM(kArmWsKHomeGamma, 440, "arm.lra.ws_home_stiffness_gamma", Float, 3.0, 0.0, 30.0, "Nm/rad", true,
              "Spring about the leader flange's own z axis that drives gamma home after VB_e (eq. 8)")
// --- modes, teleop and haptic: tunables that were constants in the code (ids 450-459) ---
HARMONI_PARAM(kHapticFMax, 450, "haptic.f_max", Float, 10.0, 0.0, 30.0, "N", true,
              "Saturation of the haptic cue's force along the leader's x (eq. 9)")
HARMONI_PARAM(kHapticMMax, 451, "haptic.m_max", Float, 1.5, 0.0, 5.0, "Nm", true,
              "Saturation of the haptic cue's moment about the leader's z (eq. 9)")
HARMONI_PARAM(kModesGraspLateralMax, 452, "modes.grasp_lateral_max_distance", Float, 0.15, 0.0, 0.5,
              "m", true, "Largest sideways offset of the object from the follower that counts as graspable")
HARMONI_PARAM(kModesDetectionGap, 453, "modes.detection_gap", Int, 300, 1, 5000, "frames", true,
              "Frames without any marker detection after which the detection count restarts")
HARMONI_PARAM(kNavMapVGammaMax, 454, "teleop.v_gamma_max", Float, 0.5, 0.0, 1.5, "rad/s", true,
              "Cap of the base turn rate the leader commands (eq. 8)")
HARMONI_PARAM(kModesMarkerMaxReproj, 455, "modes.marker_max_reproj_px", Float, 2.0, 0.0, 50.0, "px", true,
              "A marker detection whose corners' RMS reprojection error exceeds this is rejected (not counted)")
HARMONI_PARAM(kModesMarkerMaxAge, 456, "modes.marker_max_age_frames", Int, 200, 0, 5000, "frames", true,
              "A marker detection whose image was captured more than this many frames ago is rejected")
// --- nav: scan staleness (ids 234-235; were kScanStaleFrames / kScanLostFrames in cycle_io.hpp) ---
HARMONI_PARAM(kNavScanStaleFrames, 234, "nav.scan_stale_frames", Int, 500, 10, 10000, "frames", true,
              "No lidar scan for more than this many frames: the base drives as near an obstacle (K_v near)")
HARMONI_PARAM(kNavScanLostFrames, 235, "nav.scan_lost_frames", Int, 1500, 20, 20000, "frames", true,
              "No lidar scan for more than this many frames: navigation commands nothing (the base stops)")
// --- loc: the particle filter in the known map (firmware/loc; amcl's names in brackets) ---
HARMONI_PARAM(kLocEnabled, 500, "loc.enabled", Bool, 1, 0, 1, "", false,
              "Localise with the particle filter; 0: take the HAL's pose fixes and dead-reckon between them")
HARMONI_PARAM(kLocParticles, 501, "loc.particles", Int, 500, 10, 1000, "particles", false,
              "Particle count, fixed (amcl min/max_particles)")
HARMONI_PARAM(kLocParticlesPerSlice, 502, "loc.particles_per_slice", Int, 50, 1, 1000, "particles", false,
              "Particles predicted and weighed per 1 ms frame (the fixed slice)")
HARMONI_PARAM(kLocBeamStride, 503, "loc.beam_stride", Int, 3, 1, 30, "beams", false,
              "Every this many of the 360 beams enters the sensor model (laser_max_beams)")
HARMONI_PARAM(kLocZHit, 504, "loc.z_hit", Float, 0.95, 0.0, 1.0, "", false,
              "Weight of the likelihood-field hit term (laser_z_hit)")
HARMONI_PARAM(kLocZRand, 505, "loc.z_rand", Float, 0.05, 0.0, 1.0, "", false,
              "Weight of the random-measurement term: unknown obstacles (laser_z_rand)")
HARMONI_PARAM(kLocSigmaHit, 506, "loc.sigma_hit_m", Float, 0.05, 0.005, 1.0, "m", false,
              "Standard deviation of the hit term (laser_sigma_hit)")
HARMONI_PARAM(kLocMaxDist, 507, "loc.likelihood_max_dist_m", Float, 1.0, 0.1, 5.0, "m", false,
              "Distance field clamp: a beam this far from the map is unexplained (laser_likelihood_max_dist)")
HARMONI_PARAM(kLocAlpha1, 508, "loc.odom_alpha1", Float, 0.05, 0.0, 2.0, "rad2/rad2", false,
              "Rotation noise from rotation (odom_alpha1, Probabilistic Robotics Table 5.6)")
HARMONI_PARAM(kLocAlpha2, 509, "loc.odom_alpha2", Float, 0.01, 0.0, 2.0, "rad2/m2", false,
              "Rotation noise from translation (odom_alpha2)")
HARMONI_PARAM(kLocAlpha3, 510, "loc.odom_alpha3", Float, 0.01, 0.0, 2.0, "m2/m2", false,
              "Translation noise from translation (odom_alpha3)")
HARMONI_PARAM(kLocAlpha4, 511, "loc.odom_alpha4", Float, 0.01, 0.0, 2.0, "m2/rad2", false,
              "Translation noise from rotation (odom_alpha4)")
HARMONI_PARAM(kLocUpdateMinD, 512, "loc.update_min_d_m", Float, 0.05, 0.0, 2.0, "m", false,
              "Travel between filter updates (update_min_d)")
HARMONI_PARAM(kLocUpdateMinA, 513, "loc.update_min_a_rad", Float, 0.05, 0.0, 3.1416, "rad", false,
              "Rotation between filter updates (update_min_a)")
HARMONI_PARAM(kLocInitSigmaXy, 514, "loc.init_sigma_xy_m", Float, 0.05, 0.0, 2.0, "m", false,
              "Spread of the particles around the initial pose (initial_cov_xx, as a deviation)")
HARMONI_PARAM(kLocInitSigmaYaw, 515, "loc.init_sigma_yaw_rad", Float, 0.03, 0.0, 3.1416, "rad", false,
              "Heading spread around the initial pose (initial_cov_aa, as a deviation)")
HARMONI_PARAM(kLocExplainedDist, 516, "loc.explained_dist_m", Float, 0.15, 0.01, 2.0, "m", false,
              "A beam ending within this of a map obstacle counts as explained by the map")
HARMONI_PARAM(kLocLostFraction, 517, "loc.lost_explained_fraction", Float, 0.5, 0.0, 1.0, "", false,
              "Below this fraction of explained beams at the estimate an update counts as bad")
HARMONI_PARAM(kLocLostUpdates, 518, "loc.lost_updates", Int, 10, 1, 1000, "updates", false,
              "Bad updates in a row after which the core is lost: notification, base stopped")
HARMONI_PARAM(kLocAlphaSlow, 519, "loc.recovery_alpha_slow", Float, 0.001, 0.0, 1.0, "", false,
              "Long-term likelihood average rate (recovery_alpha_slow, PR Table 8.3)")
HARMONI_PARAM(kLocAlphaFast, 520, "loc.recovery_alpha_fast", Float, 0.1, 0.0, 1.0, "", false,
              "Short-term likelihood average rate (recovery_alpha_fast)")
HARMONI_PARAM(kLocRecoveryRadius, 521, "loc.recovery_radius_m", Float, 1.5, 0.0, 10.0, "m", false,
              "Random recovery particles are drawn within this of the estimate")
HARMONI_PARAM(kLocSeed, 522, "loc.seed", Int, 1, 0, 2147483647, "", false,
              "Seed of the filter's random numbers (same seed, same inputs: same bits)")
HARMONI_PARAM(kLocRecoveredFraction, 523, "loc.recovered_explained_fraction", Float, 0.8, 0.0, 1.0, "", false,
              "Once lost, localisation counts as recovered when this fraction of beams is explained again")
