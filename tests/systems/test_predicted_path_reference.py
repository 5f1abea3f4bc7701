import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

from drake_carry.systems.predicted_path_reference import PredictedPathReference
from drake_carry.table_model.prediction import PredictedPath


def test_predicted_path_reference_ports_and_values():
    system = PredictedPathReference(n_points=3)
    builder = DiagramBuilder()
    path = PredictedPath(t=np.array([1.0, 1.1, 1.2]),
                         poses=np.array([[0, 0, 0], [0.1, 0, 0.1], [0.2, 0, 0.2]]))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(path)))
    builder.AddSystem(system)
    builder.Connect(source.get_output_port(), system.GetInputPort("predicted_path"))
    diagram = builder.Build()
    context = system.GetMyContextFromRoot(diagram.CreateDefaultContext())
    reference = system.GetOutputPort("table_path").Eval(context)
    assert (reference.start_time, reference.end_time) == pytest.approx((1.0, 1.2))
    assert reference.pose(1.1) == pytest.approx([0.1, 0, 0.1])
