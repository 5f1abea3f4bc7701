import numpy as np
import pytest
from pydrake.multibody.tree import BodyIndex

from drake_carry.handling.faults import FaultSizes, parse_fault
from drake_carry.systems.fault_injector import FaultInjector

FAULTS = [parse_fault(t) for t in ("stop@2", "let-go-one-hand@3", "shove-table@1",
                                   "push-robot@1", "noisy-pose@4", "predictor-failure@5.5",
                                   "qp-failure@6")]
VECTOR_OUTPUTS = {"replay_time": 1, "human_holding": 2, "pose_degraded": 1,
                  "predictor_failure": 1, "qp_failure": 1, "active": len(FAULTS)}


@pytest.fixture(scope="module")
def injector():
    return FaultInjector(FAULTS, FaultSizes(), BodyIndex(7), BodyIndex(1), 20.0)


def _outputs(injector, carry_time, replay_time):
    context = injector.CreateDefaultContext()
    injector.GetInputPort("carry_time").FixValue(context, [carry_time])
    injector.GetInputPort("replay_time").FixValue(context, [replay_time])
    values = {name: injector.GetOutputPort(name).Eval(context) for name in VECTOR_OUTPUTS}
    return values, injector.GetOutputPort("applied_force").Eval(context)


def test_the_ports(injector):
    assert {injector.get_input_port(i).get_name() for i in range(injector.num_input_ports())} \
        == {"carry_time", "replay_time"}
    for name, size in VECTOR_OUTPUTS.items():
        assert injector.GetOutputPort(name).size() == size
    with pytest.raises(ValueError, match="at least one fault"):
        FaultInjector([], FaultSizes(), BodyIndex(7), BodyIndex(1), 20.0)


def test_before_the_carry_it_passes_the_clock_and_does_nothing(injector):
    values, applied = _outputs(injector, -1.0, 0.0)
    assert values["replay_time"][0] == 0.0 and list(values["human_holding"]) == [1.0, 1.0]
    assert not values["active"].any() and not values["qp_failure"].any()
    assert [a.body_index for a in applied] == [BodyIndex(7), BodyIndex(1)]
    assert all(np.all(a.F_Bq_W.translational() == 0) for a in applied)


def test_each_fault_acts_from_its_onset(injector):
    values, applied = _outputs(injector, 1.1, 1.1)
    np.testing.assert_array_equal(values["active"], [0, 0, 1, 1, 0, 0, 0])
    np.testing.assert_array_equal(applied[0].F_Bq_W.translational(), [0, 80.0, 0])
    np.testing.assert_array_equal(applied[1].F_Bq_W.translational(), [0, 60.0, 0])
    values, applied = _outputs(injector, 6.01, 6.01)
    np.testing.assert_array_equal(values["active"], [1, 1, 0, 0, 1, 1, 1])
    assert values["replay_time"][0] == 2.0  # stopped at 2 s
    assert list(values["human_holding"]) == [0.0, 1.0]
    assert values["pose_degraded"][0] == values["predictor_failure"][0] == 1.0
    assert values["qp_failure"][0] == 1.0
    assert all(np.all(a.F_Bq_W.translational() == 0) for a in applied)
