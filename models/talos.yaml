# TALOS adaptation data for Drake (read by drake_carry.robot and drake_carry.control).
model:
  urdf: talos_data/robots/talos_reduced.urdf
  srdf: talos_data/srdf/talos.srdf
  posture: half_sitting
  base_body: base_link
  torso_body: torso_2_link
  left_sole_frame: left_sole_link
  right_sole_frame: right_sole_link
  left_hand_frame: gripper_left_base_link
  right_hand_frame: gripper_right_base_link
  # Contact rectangle centred on each sole frame (the ankle mesh spans -0.116..0.105 m
  # along x and +-0.067 m along y), sampled by one small sphere per corner.
  sole_length: 0.20
  sole_width: 0.13
  contact_sphere_radius: 0.005
  friction: 1.0
  # Joints that get an actuator; the URDF's effort limit is their torque limit.
  actuated_joint_prefixes: [leg_, torso_, arm_, gripper_, head_]
controller:
  # Linearised friction cone used by the QP (inner pyramid of the simulated one).
  friction: 0.7
  min_normal_force: 1.0
  contact_damping: 20.0
  max_joint_acceleration: 200.0
  regularization: 1.0e-6
  force_regularization: 1.0e-5
  # The CoM must outweigh the other tasks by far, or it lags sideways by centimetres.
  com:
    weight: 10000.0
    kp: 100.0
    kd: 20.0
  swing_foot:
    weight: 100.0
    kp: 400.0
    kd: 40.0
  # The pelvis's orientation as heavy as the hands' grip. At 1, a partner holding on with
  # one hand tilted TALOS's pelvis by 0.4-0.6 rad under the table's uneven load
  # (d1_p4_gris_1, subject 2's end, let-go-one-hand; with walk_with_load it fell); at 10,
  # by 0.18 rad at most, and it stayed up. The torso stays at 1: at 10 it kept TALOS's
  # chest upright at its hands' expense, and the table tilted 0.13 rad instead of 0.10.
  waist:
    weight: 10.0
    kp: 100.0
    kd: 20.0
  torso:
    weight: 1.0
    kp: 100.0
    kd: 20.0
  posture:
    weight: 0.05
    kp: 30.0
    kd: 10.0
  hand:  # used only when hand poses are given; the grip's position matters most
    weight: 10.0
    kp: 400.0
    kd: 40.0
    rotation_weight: 0.5
