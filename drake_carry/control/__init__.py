"""Whole-body inverse-dynamics QP core (no Drake systems code).

- `model.RobotModel`: M, h (Coriolis, gravity, joint damping), Jacobians at one state,
  computed by Pinocchio on the plant's URDF, in the plant's coordinates.
- `tasks`: `ComTask` (on the contact forces), `FrameTasks` (poses or orientations, stacked),
  `PostureTask`; each adds its weighted rows to the QP's cost `(H, c)` (`add_cost`).
- `contacts.FootContact`: four corner forces per sole, friction pyramids, rigid contact.
- `limits.JointAccelerationLimit`: joint accelerations within bounds and joint position limits.
- `qp.WholeBodyQP.solve`: assembles (with the torque limits) and solves one tick with daqp.
- `controller.WholeBodyController`: the TALOS tasks fed by `References` each tick.
"""
