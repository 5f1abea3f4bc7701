import numpy as np
import pytest
from pydrake.multibody.tree import BodyIndex

from drake_carry.systems.pelvis_push import PelvisPush


@pytest.mark.parametrize("t, pushing", [(0.99, False), (1.0, True), (1.19, True), (1.2, False)])
def test_it_pushes_during_its_window_only(t, pushing):
    push = PelvisPush(BodyIndex(3), np.array([30.0, 0.0, 0.0]), start=1.0, duration=0.2)
    assert push.num_input_ports() == 0 and push.get_output_port().get_name() == "spatial_forces"
    context = push.CreateDefaultContext()
    context.SetTime(t)
    [force] = push.get_output_port().Eval(context)
    assert force.body_index == BodyIndex(3)
    np.testing.assert_array_equal(force.p_BoBq_B, np.zeros(3))
    np.testing.assert_array_equal(force.F_Bq_W.translational(), [30.0 if pushing else 0.0, 0, 0])
    np.testing.assert_array_equal(force.F_Bq_W.rotational(), np.zeros(3))
