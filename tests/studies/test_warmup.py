"""``adaptleg warmup`` runs each scenario long enough to be a valid run of it."""

import pytest

from adaptleg.scenarios import get_scenario, scenario_names
from adaptleg.studies.warmup import WARMUP_DURATION_S, warmup_duration_s


def test_a_push_scenario_warms_up_past_its_first_push_and_the_others_for_a_second():
    assert warmup_duration_s({"duration_s": 20.0}) == WARMUP_DURATION_S
    assert warmup_duration_s({"pushes.starts_s": [5.5, 7.5], "pushes.duration_s": 1.0}) == 6.5
    assert warmup_duration_s({"pushes.starts_s": [], "pushes.duration_s": 1.0}) == 1.0


@pytest.mark.parametrize("name", scenario_names())
def test_every_scenarios_warmup_run_is_one_it_accepts(name):
    """Its settings pass the scenario's checks (a warm-up that a scenario refuses would stop
    ``adaptleg warmup`` at that scenario: it did, at the first push scenario)."""
    scenario = get_scenario(name)
    if not scenario.available:
        pytest.skip(f"{name}: its extra is not installed")
    duration = warmup_duration_s(scenario.defaults)
    for controller in scenario.controllers or (None,):
        chosen = [f"controller={controller}"] if controller else []
        overrides = [f"duration_s={duration}", *chosen]
        scenario.check(overrides)
