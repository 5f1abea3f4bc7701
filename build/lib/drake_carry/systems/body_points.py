"""Where a point fixed on a body is and how fast it moves, from the plant's body outputs."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity


def point_motion(X_WB: RigidTransform, V_WB: SpatialVelocity, p_BQ: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity (world) of the point Q at `p_BQ` in body B's frame."""
    p_BQ_W = X_WB.rotation().matrix() @ p_BQ
    return X_WB.translation() + p_BQ_W, V_WB.translational() + np.cross(V_WB.rotational(), p_BQ_W)
