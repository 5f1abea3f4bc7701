# drake-carry follow (flags override): TALOS takes subject `robot_side`'s place in a
# replayed mean carriage and walks where the table predictor says the table is going.
trajectory: d2_p7_jaune_1
robot_side: 1
n0: 50
n_oc: 150
weights: paper
walking_config: carry
settle_s: 2.0
# The robot turns toward its direction of travel by up to this (rad), as the humans do.
turn_to_travel_rad: 1.0
# TALOS's reference at most this fast (m/s): the carry gait's reach. Uncapped, the
# walking plan (since it walks its reference at full speed) went after the table at
# 0.9 m/s on d3_p7_gris_2 as subject 2, and TALOS fell.
max_walk_speed_mps: 0.6
