# drake-carry walk: the stand-in walker's fixed footsteps (flags override path, speed, distance).
path: straight
speed_mps: 0.2
distance_m: 2.0
gait:
  single_support_s: 0.6
  double_support_s: 0.2
  start_s: 1.0
  end_s: 1.0
  step_height_m: 0.05
  turn_radius_m: 1.0
  max_step_m: 0.35
