"""Scenario configuration: overrides, type checks, TOML."""

from pathlib import Path

import pytest

from adaptleg.config import config_toml, nest, parse_value, resolve_config
from adaptleg.errors import ConfigurationError

DEFAULTS = {"duration_s": 20.0, "ideal": True, "gains.k": [1.0, 2.0], "name": "x", "dirs": ["+x"]}
DEFAULTS_WITH_SEED = {**DEFAULTS, "seed": 1, "plant.seed": 2}


def test_overrides_are_typed():
    """Numbers, booleans, lists and bare strings parse; an int is accepted for a float."""
    resolved = resolve_config(
        DEFAULTS, ["duration_s=5", "ideal=false", "gains.k=[3, 4.5]", "name=abc"]
    )
    assert resolved == {
        **DEFAULTS,
        "duration_s": 5.0,
        "ideal": False,
        "gains.k": [3.0, 4.5],
        "name": "abc",
    }
    assert isinstance(resolved["duration_s"], float)
    assert parse_value('["+y", "-x"]') == ["+y", "-x"]


@pytest.mark.parametrize(
    ("override", "match"),
    [
        ("durationx=3", "unknown key 'durationx'"),
        ("duration_s=fast", "expected a number"),
        ("ideal=1", "expected a boolean"),
        ("gains.k=[1, true]", "is not a number"),
        ("duration_s", "expected KEY=VALUE"),
        ("duration_s=inf", "finite"),
        ("seed=1.5", "expected an integer like 1"),
        ("seed=nan", "expected an integer"),
        ("seed=-1", "expected an integer >= 0"),
        ("plant.seed=-3", "expected an integer >= 0"),
    ],
)
def test_bad_overrides(override, match):
    """Each malformed override is one line naming the problem (and the valid keys)."""
    with pytest.raises(ConfigurationError, match=match) as info:
        resolve_config(DEFAULTS_WITH_SEED, [override])
    assert "\n" not in str(info.value)


def test_a_whole_number_is_an_integer():
    """seed=3.0 is seed 3, an int (numpy's generators refuse floats)."""
    resolved = resolve_config(DEFAULTS_WITH_SEED, ["seed=3.0"])
    assert resolved["seed"] == 3 and isinstance(resolved["seed"], int)


def test_unknown_key_lists_valid_keys():
    """The valid keys are named."""
    with pytest.raises(ConfigurationError, match="duration_s, ideal, gains.k"):
        resolve_config(DEFAULTS, ["bogus=1"])


def test_nested_toml():
    """Dotted keys become tables; top-level keys come first."""
    assert nest({"a.b": 1, "c": 2}) == {"c": 2, "a": {"b": 1}}
    assert config_toml({"a.b": 1, "c": 2}).startswith("c = 2")


def test_every_scenarios_configuration_reads_back_from_its_config_toml():
    """A run directory's config.toml is read again as overrides (a replay, a rerun): every
    scenario's defaults survive the round trip (no value TOML writes that resolve refuses)."""
    import adaptleg
    from adaptleg.config import config_toml, flatten, resolve_config, tomllib
    from adaptleg.scenarios import get_scenario

    for name in adaptleg.scenario_names():
        defaults = get_scenario(name).defaults
        written = flatten(tomllib.loads(config_toml(defaults)))
        assert resolve_config(defaults, written) == resolve_config(defaults, {}), name


def test_a_byte_order_mark_is_no_content(tmp_path):
    """A TOML file an editor on Windows saved with a BOM: read as without it (tomllib called it
    "Invalid statement (at line 1, column 1)")."""
    from adaptleg.config import flatten, parse_toml

    assert parse_toml("\ufeffduration_s = 1.5\n") == {"duration_s": 1.5}
    leg = tmp_path / "leg.toml"
    import adaptleg

    shipped = (Path(adaptleg.__file__).parent / "data" / "thor_leg.toml").read_text("utf-8")
    leg.write_text("\ufeff" + shipped, encoding="utf-8")
    run = adaptleg.run("knee-sim", duration_s=0.01, leg_file=str(leg))
    assert flatten(run.config)["leg_file"] == str(leg)
