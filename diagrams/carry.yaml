# drake-carry carry (flags override): TALOS and a spring-damper human handle the 20.7 kg
# table: it stands on the floor in front of TALOS, they grasp and lift it, the human
# leads it along the replayed mean carriage `trajectory` (TALOS takes subject
# `robot_side`'s place), then they set it down and let go.
trajectory: d2_p7_jaune_1
robot_side: 1
n0: 50
n_oc: 150
weights: paper
walking_config: carry
# After the replay, the carry goes on until the table is within handling.arrive_m and
# arrive_rad of its goal, for at most settle_s (the human leads it there at the
# admittance's 0.25 m/s: in 8 s the turning carriages at subject 1's end stopped 0.3-0.4 m
# short).
settle_s: 12.0
# A goal [x, y, dtheta]: the table's centre at (x, y) in the world frame (TALOS starts at
# the origin facing +x) and its heading turned by dtheta; it replaces the replay by the
# OC model's path there.
goal: []
# What TALOS walks toward: predictor (its prediction of the table's path, moved by the
# lead twist the force it feels asks for), reactive (the measured table moved by that
# twist only: no prediction), prediction-only (the paper's robot: the prediction, not
# the force) or oracle (the replayed carriage's own future, yielding: an upper bound).
lead: predictor
# simulated: the predictor reads the simulated table; replay: the replayed measured one.
predict_from: simulated
# > 0: the carriage played uniformly slower, its table never faster than this (m/s; the
# paper's simulation: 0.2); 0: at the humans' own pace.
replay_max_speed_mps: 0.0
hold_forward_m: 0.26
# TALOS holds each leg in its hands' half-sitting orientation turned this far about its
# wrist's pitch axis (rad). At 0 the wrists reach their 0.70 rad pitch limit once the
# table is lifted, and the hands sag under z_ref (2 cm on d2_p7_jaune_1, the table tilting
# 0.06 rad; 6-10 cm walking backward at subject 2's end); at 0.2 they hold it (0.7 cm,
# 0.02 rad), but TALOS fell setting the table down on d1_p6_gris_2 at subject 1's end,
# with either gait. At 0.1 the predictor's table tilts over 0.1 rad in 4 of the full
# sweep's 28 carries (8 at 0), and the oracle's QP never fails (README, Handling the table).
hold_wrist_pitch_rad: 0.1
# TALOS's reference path at most this fast (m/s; its carry gait reaches 0.6 m/s): a human
# dragging the table faster sent it after the table at 1.2 m/s, and it fell
# (d1_p6_jaune_2, subject 1's end).
max_walk_speed_mps: 0.55
# The walking pattern generator plans the ZMP that the load on TALOS's hands moves (the
# table's weight ahead of the CoM, the human's pull at hand height: up to 7 cm; see
# walking/load.py), so that TALOS leans against it; false: it plans as if unloaded (and
# a sideways shove on the table at subject 1's end of d1_p6_gris_2 and d3_p7_gris_2
# pushed the ZMP out of TALOS's stance foot: it fell).
walk_with_load: true
# Each NMPC update starts from TALOS's measured CoM (CenterOfMassSensor) instead of the
# plan's own: false, the plan runs open loop.
walk_feedback: false
# A turn the human leads and TALOS has not made yet is kept, up to this far ahead of the
# table's measured heading (rad; 0: each update restarts from the measured heading, and
# TALOS at subject 1's end hardly turned d1_p4_gris_1 while led at the full turn rate).
max_heading_ahead_rad: 0.3
# TALOS's hands turn with the table (a partner turning it) by this much at most: 0, off
# (at 0.5 rad TALOS fell in the set-down of d2_p7_jaune_1 and still turned the wrong way
# on the turning goal).
hand_turn_max_rad: 0.0
# The human (`--partner leading|paper|FILE.yaml` replaces this section):
# diagrams/partners/leading.yaml.
partner:
  pull_toward: table
  stiffness_n_per_m: 75.0
  damping_n_s_per_m: 30.0
  max_force_n: 20.0
  max_couple_force_n: 20.0
  height_stiffness_n_per_m: 1000.0
  height_damping_n_s_per_m: 100.0
  height_integral_n_per_m_s: 1000.0
  load_share: 0.5
# How TALOS yields to the wrench it feels through the table (partner/admittance.py): the
# force a lead velocity, the torque about the human's grip a lead turn rate.
admittance:
  damping_n_s_per_m: 80.0
  dead_band_n: 5.0
  max_speed_mps: 0.25
  time_constant_s: 0.3
  period_s: 0.01
  turn_radius_m: 0.5
  max_turn_rate_rad_s: 0.3
  turn_window_s: 1.0
  # > 0: TALOS's reference now already lead * lead_ahead_s ahead of the table (s); 0: the
  # lead only adds speed from now on (0.5, with the stride_low gait and a stiffer lead:
  # the human's 31-37 J/m with a reactive robot became 19-27 on the straight carriage,
  # with no gain on the turning ones: README, Pro-activity).
  lead_ahead_s: 0.0
handling:
  reach_s: 1.5
  grasp_tolerance_m: 0.01
  gate_timeout_s: 1.0
  grip_s: 0.4
  lift_s: 1.5
  carry_height_m: 0.90
  arrive_m: 0.10
  arrive_rad: 0.10
  arrive_speed_mps: 0.05
  settle_blend_s: 1.0
  crouch_m: 0.12
  set_down_s: 1.5
  press_m: 0.01
  set_down_grip: 0.2
  leg_load_n: 5.0
  release_s: 0.4
  stand_s: 1.0
# Faults injected into the carry (handling/faults.py), each NAME@T with T its onset in
# seconds after the carry phase starts: let-go, let-go-one-hand, stop, reverse,
# shove-table, push-robot, heavier, lighter, noisy-pose, predictor-failure, qp-failure
# (`--fault NAME@T`, repeatable, replaces this list). E.g. [let-go@3.0, push-robot@1.5].
faults: []
fault_sizes:
  shove_force_n: 80.0       # on the table's top centre, world +y
  shove_s: 0.3
  push_force_n: 60.0        # on TALOS's pelvis, world +y
  push_s: 0.2
  mass_change: 0.3          # heavier / lighter: of the table's mass
  pose_noise_m: 0.005       # noisy-pose: white, standard deviation
  pose_noise_rad: 0.01
  pose_delay_s: 0.03
  pose_rate_hz: 100.0
  predictor_failure_s: 1.0
  qp_failure_s: 0.02        # 20 controller ticks
# How TALOS reads a motion-capture stream of the table's pose (the noisy-pose fault's):
# a constant-velocity Kalman filter told the stream's data sheet, run forward by its
# latency (handling/pose_filter.py); enabled: false, the stream as it comes.
pose_filter:
  enabled: true
  rate_hz: 100.0
  delay_s: 0.03
  noise_m: 0.005            # standard deviation
  noise_rad: 0.01
  accel_mps2: 2.0           # the table's white acceleration, standard deviation
  angular_accel_rad_s2: 4.0
