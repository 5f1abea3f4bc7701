# A person who leads and carries half the table's weight (the default; with its end held
# at z_ref, the other half is TALOS's, whatever the share). Each hand pulls
# toward its hold on the replayed table pose (the two hands' couple turns the table), at
# most 20 N per hand, and holds its end at z_ref.
pull_toward: table
stiffness_n_per_m: 75.0
damping_n_s_per_m: 30.0
max_force_n: 20.0
height_stiffness_n_per_m: 1000.0
height_damping_n_s_per_m: 100.0
load_share: 0.5
