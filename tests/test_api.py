"""docs/api.md tells the truth: the names it lists import from drake_carry.api, and its
LeafSystem table lists each system's ports."""

import re
from pathlib import Path

from drake_carry import api
from drake_carry.scenarios.carry import CarryScenario, build_carry_diagram
from drake_carry.scenarios.stand import StandScenario, build_stand_diagram
from drake_carry.systems.prediction_recorder import PredictionRecorder

DOC = (Path(__file__).resolve().parents[1] / "docs" / "api.md").read_text()


def documented_ports() -> dict[str, tuple[set[str], set[str]]]:
    section = DOC.split("## LeafSystems", 1)[1]
    ports = {}
    for row in re.findall(r"^\| `(\w+)` \|[^|]*\|([^|]*)\|([^|]*)\|$", section, re.M):
        name, inputs, outputs = row
        ports[name] = tuple(set(re.findall(r"`(\w+)`", column))
                            - {"PredictedPath", "ReferencePath", "PredictorStatus"}
                            for column in (inputs, outputs))
    return ports


def built_systems(study_data) -> dict:
    """One instance of every LeafSystem, from the Diagrams that use them (the last
    carry's `HandLoadModel` walks with the load: it has the `zmp_shift` ports; its walk
    has the measured CoM's feedback)."""
    carries = [build_carry_diagram(CarryScenario(lead=lead, walk_with_load=lead != "reactive",
                                                 walk_feedback=lead == "oracle",
                                                 faults=["noisy-pose@1"] if lead == "reactive"
                                                 else []),
                                   study_data)[0] for lead in ("predictor", "reactive", "oracle")]
    stand = build_stand_diagram(StandScenario(duration_s=3.0, push_force_n=10.0),
                                foot_forces=True)
    systems = {type(s).__name__: s for sim in (*carries, stand)
               for s in sim.diagram.GetSystems()}
    systems["PredictionRecorder"] = PredictionRecorder(0.1)
    return systems


def ports(system) -> tuple[set[str], set[str]]:
    return ({system.get_input_port(i).get_name() for i in range(system.num_input_ports())},
            {system.get_output_port(i).get_name() for i in range(system.num_output_ports())})


def test_every_listed_name_is_in_the_api():
    for name in set(re.findall(r"^\| `(\w+)", DOC, re.M)):
        assert hasattr(api, name) or name in documented_ports(), name
    assert set(api.__all__) <= set(dir(api))


def test_the_leafsystem_table_lists_every_port(study_data):
    systems = built_systems(study_data)
    documented = documented_ports()
    assert len(documented) == 25
    for name, (inputs, outputs) in documented.items():
        assert name in systems, f"{name} is documented but no Diagram here builds it"
        assert ports(systems[name]) == (inputs, outputs), name
    package_systems = {n for n, s in systems.items()
                       if type(s).__module__.startswith("drake_carry")}
    assert package_systems <= set(documented)
