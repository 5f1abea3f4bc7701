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
