# drake-carry sweep diagrams/sweeps/stand_push.yaml --out out/stand_push.csv
# TALOS standing, pushed on the pelvis for 0.2 s from t = 1 s: how hard, and which way,
# before it falls. 6 runs of 3 simulated seconds (about 1 min in all on 2 cores).
scenario: stand
grid:
  duration_s: [3.0]
  push_start_s: [1.0]
  push_force_n: [0.0, 150.0, 400.0]
  push_direction: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
# The carry sweep (14 trajectories x 2 ends x 3 human force limits: 84 runs, about 45 min
# on 2 cores; rows and summary grouped by robot_side and partner.max_force_n):
# scenario: carry
# grid:
#   trajectory: [all]
#   robot_side: [1, 2]
#   partner.max_force_n: [20.0, 30.0, 40.0]
