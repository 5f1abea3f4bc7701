import pytest

from drake_carry.errors import BadInput
from drake_carry.report.proactivity import (
    at_pace,
    carry_scenario,
    leads_markdown,
    proactivity_specs,
    summarise_leads,
    work_against,
)


def _row(lead: str, work: float, trajectory: str = "d2_p7_jaune_1", **changes) -> dict:
    row = {"trajectory": trajectory, "robot_side": 1, "lead": lead, "error": "", "fell": False,
           "qp_failures": 0, "predictor_failures": 0, "human_force_mean_n": 20.0,
           "human_force_p95_n": 30.0, "human_force_limit_fraction": 0.5,
           "human_work_per_m_j": work, "hand_horizontal_force_mean_n": 15.0,
           "table_lag_rmse_m": 0.2, "table_speed_mean_mps": 0.45,
           "replay_speed_mean_mps": 0.5, "time_to_goal_s": 9.0, "table_goal_error_rad": 0.1}
    return {**row, **changes}


def test_every_trajectory_end_and_lead_is_a_run():
    specs = proactivity_specs(["a", "b"], ("predictor", "reactive"))
    assert len(specs) == 8 and len({spec.key for spec in specs}) == 8
    assert {spec.overrides["lead"] for spec in specs} == {"predictor", "reactive"}


def test_a_variant_sweep_sets_dotted_settings_over_the_shipped_ones_in_every_run():
    variant = {"walking_config": "stride", "admittance.max_speed_mps": 0.4}
    specs = proactivity_specs(["d2_p7_jaune_1"], ("oracle",), settings=variant)
    shipped = proactivity_specs(["d2_p7_jaune_1"], ("oracle",))
    assert {s.key for s in specs}.isdisjoint(s.key for s in shipped)  # rows apart
    scenario = carry_scenario(specs[1])
    assert (scenario.walking_config, scenario.admittance.max_speed_mps) == ("stride", 0.4)
    assert (scenario.robot_side, scenario.lead) == (2, "oracle")
    default = carry_scenario(shipped[1])
    assert scenario.admittance.damping_n_s_per_m == default.admittance.damping_n_s_per_m
    assert (default.walking_config, default.lead) == ("carry", "oracle")


@pytest.mark.parametrize("settings, key", [({"admittance.max_speed": 0.4}, "max_speed"),
                                           ({"admittance.max_speed_mps": -1.0}, "max_speed_mps")])
def test_a_bad_variant_setting_is_refused_naming_its_key(settings, key):
    spec = proactivity_specs(["d2_p7_jaune_1"], ("oracle",), settings=settings)[0]
    with pytest.raises(BadInput, match=key):
        carry_scenario(spec)


def test_a_run_is_at_the_pace_with_little_lag_and_the_humans_speed():
    assert at_pace(_row("predictor", 1.0))
    assert not at_pace(_row("predictor", 1.0, table_lag_rmse_m=0.31))
    assert not at_pace(_row("predictor", 1.0, table_speed_mean_mps=0.42))  # 16 % slow


def test_medians_falls_and_the_work_ratios_per_lead():
    rows = [_row("reactive", w) for w in (40.0, 50.0, 60.0)]
    rows += [_row("predictor", w) for w in (30.0, 35.0, 100.0)]
    rows += [_row("predictor", 0.0, error="RuntimeError: boom"),
             _row("predictor", 20.0, trajectory="d1_p4_gris_1", fell=True,
                  table_goal_error_rad=0.4, qp_failures=7)]
    summary = summarise_leads(rows)
    assert list(summary) == ["predictor", "reactive"]  # in LEADS order
    predictor = summary["predictor"]
    assert (predictor["runs"], predictor["failed"], predictor["falls"]) == (5, 1, 1)
    assert predictor["qp_failures"] == 7
    assert (predictor["turning_on_heading"], predictor["turning"]) == (0, 1)
    assert predictor["human_work_per_m_j"] == pytest.approx(32.5)  # the failed run left out
    assert work_against(summary, "predictor", "reactive") == pytest.approx(32.5 / 50 - 1)
    assert work_against(summary, "predictor", "oracle") is None
    assert "`predictor` against `reactive`: -35%" in leads_markdown(summary)
