# drake-carry walk (flags override path, speed, distance, generator, walking_config).
path: straight
speed_mps: 0.2
distance_m: 2.0
# nmpc: the NMPC walking pattern generator; fixed: the stand-in ZmpPlanner walker.
generator: nmpc
# The NMPC's shipped config (fast: T = 0.1 s, 0.8 s steps; paper: T = 0.3 s, 2.4 s steps)
# or a YAML file; CoM height and foot separation are set from TALOS's half-sitting.
walking_config: fast
# Timing of the stand-in walker only.
gait:
  single_support_s: 0.6
  double_support_s: 0.2
  start_s: 1.0
  end_s: 1.0
  step_height_m: 0.05
  turn_radius_m: 1.0
  max_step_m: 0.35
