import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_carry.systems.prediction_recorder import PredictionRecorder
from drake_carry.systems.table_predictor import TablePredictor
from drake_carry.table_model.prediction import PredictionSettings


def build():
    builder = DiagramBuilder()
    settings = PredictionSettings(n0=5, n_oc=10, step=0.1)
    pose = builder.AddSystem(ConstantVectorSource([1.0, 2.0, 0.5]))
    predictor = builder.AddSystem(TablePredictor(settings, initial_pose=(1.0, 2.0, 0.5)))
    recorder = builder.AddSystem(PredictionRecorder(settings.step))
    builder.Connect(pose.get_output_port(), predictor.GetInputPort("table_pose"))
    builder.Connect(predictor.GetOutputPort("predicted_path"),
                    recorder.GetInputPort("predicted_path"))
    builder.Connect(predictor.GetOutputPort("status"), recorder.GetInputPort("status"))
    return builder.Build(), recorder


def test_it_records_each_update_half_a_period_after_it_in_its_context():
    diagram, recorder = build()
    assert [recorder.get_input_port(i).get_name() for i in range(2)] == ["predicted_path", "status"]
    assert recorder.num_output_ports() == 0
    simulator = Simulator(diagram)
    simulator.AdvanceTo(1.0)
    records = recorder.records(simulator.get_context())
    np.testing.assert_allclose([r.t for r in records], 0.05 + 0.1 * np.arange(10))
    assert all(len(r.status) == 3 for r in records)
    np.testing.assert_allclose(records[-1].path.poses[0], [1.0, 2.0, 0.5], atol=1e-6)
    # a fresh context starts with no record: nothing is kept on the system itself
    assert recorder.records(diagram.CreateDefaultContext()) == []
