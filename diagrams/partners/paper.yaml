# The paper's simulated human (Eq. 6): each hand a spring-damper toward the replayed
# subject's measured horizontal position and the height z_ref, with no weight
# compensation and no force limit (K = 1 N/m, mu = 4 N s/m, Kz = 300 N/m, mu_z = 50 N s/m).
pull_toward: subject
stiffness_n_per_m: 1.0
damping_n_s_per_m: 4.0
max_force_n: .inf
max_couple_force_n: .inf
height_stiffness_n_per_m: 300.0
height_damping_n_s_per_m: 50.0
height_integral_n_per_m_s: 0.0
load_share: 0.0
