# drake-carry carry (flags override): TALOS takes subject `robot_side`'s end of the
# 20.7 kg table; a spring-damper human holds the other end and leads it along the
# replayed mean carriage `trajectory`.
trajectory: d2_p7_jaune_1
robot_side: 1
n0: 50
n_oc: 150
weights: paper
walking_config: carry
settle_s: 2.0
# A goal [x, y, theta] for the table (world frame) replaces the replay by the OC path there.
goal: []
partner:
  stiffness_n_per_m: 150.0
  damping_n_s_per_m: 60.0
  max_force_n: 40.0
  height_stiffness_n_per_m: 2000.0
  height_damping_n_s_per_m: 200.0
  load_share: 0.5
  yaw_stiffness_n_m_per_rad: 100.0
  yaw_damping_n_m_s_per_rad: 30.0
  max_torque_n_m: 30.0
