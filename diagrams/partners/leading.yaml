# A person who leads and carries half the table's weight (the default; with its end held
# at z_ref, the other half is TALOS's, whatever the share). Each hand pulls toward its
# hold on the replayed table pose: the common pull at most 20 N per hand and, apart, the
# couple that turns the table at most 20 N per hand. Each hand holds its height z_ref,
# whatever it weighs (integral action), so the table stays level side to side.
pull_toward: table
stiffness_n_per_m: 75.0
damping_n_s_per_m: 30.0
max_force_n: 20.0
max_couple_force_n: 20.0
height_stiffness_n_per_m: 1000.0
height_damping_n_s_per_m: 100.0
height_integral_n_per_m_s: 1000.0
load_share: 0.5
