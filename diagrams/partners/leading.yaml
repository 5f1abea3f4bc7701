# A person who leads and carries 60 % of the table's weight (the default: TALOS's arms,
# at most 22 N m at the shoulder and 18 N m at the elbow, hold the rest at 0.9 m). Each hand pulls
# toward its hold on the replayed table pose (the two hands' couple turns the table), at
# most 20 N per hand, and holds its end at z_ref.
pull_toward: table
stiffness_n_per_m: 75.0
damping_n_s_per_m: 30.0
max_force_n: 20.0
height_stiffness_n_per_m: 1000.0
height_damping_n_s_per_m: 100.0
load_share: 0.6
