"""Force laws of the partners: the simulated human's spring-damper and the robot's admittance
(pure functions, no Drake systems)."""
