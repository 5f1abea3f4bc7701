"""The table-handling task's sequence: reach, grasp, lift, carry, set down, release, stand."""
