# drake-carry stand: TALOS in half-sitting on a flat floor (flags override these).
duration_s: 10.0
push_force_n: 0.0
push_start_s: 2.0
push_duration_s: 0.2
push_direction: [1.0, 0.0, 0.0]
