# Walking pattern generator configurations (drake_carry.walking.WalkingConfig).
# `paper`: the carrying settings of the table paper (T = 0.3 s, 2.4 s steps).
# `fast`: the original NMPC's timing (T = 0.1 s, 0.8 s steps), for human speeds.
paper:
  period_s: 0.3
  horizon: 16
  step_duration_s: 2.4
  double_support_s: 0.3
  initial_double_support_s: 1.2
fast:
  period_s: 0.1
  horizon: 16
  step_duration_s: 0.8
  double_support_s: 0.2
  initial_double_support_s: 0.8
# `carry`: quicker 0.5 s steps of at most 0.3 m forward or backward and 0.25 m outward
# (0.6 m/s at most), which TALOS's legs reach at speed while the path turns (0.4 m steps
# at 0.5 m/s with a sideways component left the swing foot short and TALOS fell), and at
# most 0.25 rad of turn per step (0.35 rad steps while walking back at 0.5 m/s felled it).
# The box's outer corners are cut (`reach_diagonal_m`: forward or backward plus outward
# beyond the stance at most 0.40 m): every one of the oracle's 4 falls in the full
# pro-activity sweep (subject 1's end, turning carriages) came after steps 0.3 m back and
# 0.24 m out at once (0.38 m long); with the cut TALOS stayed up in all 4 (README).
carry: &carry
  period_s: 0.1
  horizon: 16
  step_duration_s: 0.5
  double_support_s: 0.1
  initial_double_support_s: 0.8
  reach_forward_m: 0.3
  reach_backward_m: 0.3
  reach_outward_m: 0.25
  max_step_yaw_rad: 0.25
  reach_diagonal_m: 0.40
# `stride`: the `carry` gait with 0.4 m steps forward or backward (0.8 m/s at most; the
# corners cut as `carry`'s since 2026-12-24, after the sweeps below).
# Tried as the carry's gait (README, Pro-activity): with the reference capped at 0.8 m/s
# the oracle kept the humans' pace on the straight d2_p7_jaune_1 (the human 7-13 N), but
# TALOS fell in 5 of 8 oracle and 1 of 8 predictor carries of bench_proactivity's four
# trajectories, against 2 and 0 of 8 with `carry` in the same session.
stride: &stride
  <<: *carry
  reach_forward_m: 0.4
  reach_backward_m: 0.4
# `carry_low` and `stride_low`: those gaits with the CoM carried lower (`com_lowering_m`),
# the knees bent further: TALOS's falls at speed began with a stance knee straight and
# its hip at its pitch limit (README, Pro-activity). Swept on bench_proactivity's four
# trajectories (32 carries each), `carry_low` had no fall and no QP failure with any
# lead (`carry`: the oracle fell once), at the cost of a lower, more tilted table (tilt
# up to 0.157 rad); `stride_low` with the stiffer, forward-leading admittance no
# predictor fall but three oracle and three reactive ones, and tilts up to 0.27 rad.
# With TALOS's grasp turned about its wrists (carry.yaml's hold_wrist_pitch_rad 0.2) the
# table rode as high with `carry_low`, but TALOS fell in one set-down with either gait.
carry_low:
  <<: *carry
  com_lowering_m: 0.04
stride_low:
  <<: *stride
  com_lowering_m: 0.07
