"""Loading and validating leg parameter files: the THOR file and every error path."""

import math
from importlib import resources

import pytest

from adaptleg import ParameterFileError, SagittalLeg, load_leg_description

BUILTIN = resources.files("adaptleg.data").joinpath("thor_leg.toml").read_text("utf-8")


def _write(tmp_path, text: str):
    path = tmp_path / "leg.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _edited(tmp_path, old: str, new: str):
    assert old in BUILTIN, old
    return _write(tmp_path, BUILTIN.replace(old, new, 1))


def _error(path) -> ParameterFileError:
    with pytest.raises(ParameterFileError) as info:
        load_leg_description(path)
    message = str(info.value)
    assert "\n" not in message, "the error must be one line"
    assert str(path) in message, "the error must name the file"
    return info.value


def test_builtin_thor_in_si():
    """The THOR file loads with Table 3.1 converted from mm and ranges from degrees."""
    leg = load_leg_description()
    assert leg.sagittal.knee_actuator.x1_m == pytest.approx(0.098101)
    assert leg.sagittal.ankle_actuator.y2_m == pytest.approx(0.024797)
    assert leg.sagittal.shin.length_m == 0.4354
    assert leg.sagittal.thigh.length_m == 0.418
    assert leg.joint_range.knee_min_rad == pytest.approx(math.radians(-90.0))
    assert leg.knee_model.inertia_kg_m2 == 1.7346
    assert "ankle_lateral.shin_offset_mm" in leg.assumed


def test_user_file_of_same_shape_loads(tmp_path):
    """A copy of the THOR file on disk gives the same leg as the built-in one."""
    path = _write(tmp_path, BUILTIN)
    assert SagittalLeg.from_file(path).parameters == SagittalLeg.thor().parameters


def test_missing_field(tmp_path):
    """A missing field is named, with what it should be."""
    err = _error(_edited(tmp_path, "mass_kg = 2.25                           # m1\n", ""))
    assert err.field == "shin.mass_kg" and "missing" in str(err) and "[0.001, 10000]" in str(err)


def test_missing_section(tmp_path):
    """A missing section is named."""
    start = BUILTIN.index("[knee_model]")
    err = _error(_write(tmp_path, BUILTIN[:start]))
    assert err.field == "knee_model"


def test_unknown_field(tmp_path):
    """An unknown field is named, with the allowed ones."""
    err = _error(_edited(tmp_path, "[shin]", "[shin]\ncolour = 1.0"))
    assert err.field == "shin.colour" and "mass_kg" in err.allowed


def test_unknown_section(tmp_path):
    """An unknown top-level key is named."""
    err = _error(_write(tmp_path, "hip = 1\n" + BUILTIN))
    assert err.field == "hip"


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_non_finite_value(tmp_path, value):
    """NaN and infinities are refused."""
    err = _error(_edited(tmp_path, "com_x_m = 0.0073", f"com_x_m = {value}"))
    assert err.field == "shin.com_x_m" and "not finite" in str(err)


@pytest.mark.parametrize("value", ["0.0", "-1.0"])
def test_mass_not_positive(tmp_path, value):
    """mass ≤ 0 is refused."""
    err = _error(_edited(tmp_path, "mass_kg = 1.6458", f"mass_kg = {value}"))
    assert err.field == "thigh.mass_kg" and err.allowed == "a number in [0.001, 10000]"


@pytest.mark.parametrize("value", ["0.0", "-0.01"])
def test_inertia_not_positive(tmp_path, value):
    """inertia ≤ 0 is refused."""
    err = _error(_edited(tmp_path, "inertia_kg_m2 = 0.0280", f"inertia_kg_m2 = {value}"))
    assert err.field == "shin.inertia_kg_m2"


def test_value_not_a_number(tmp_path):
    """A string or boolean where a number belongs is refused."""
    err = _error(_edited(tmp_path, "length_m = 0.418", 'length_m = "long"'))
    assert err.field == "thigh.length_m" and "not a number" in str(err)
    err = _error(_edited(tmp_path, "length_m = 0.418", "length_m = true"))
    assert err.field == "thigh.length_m"


def test_moment_arm_zero_inside_range(tmp_path):
    """A knee range over the singularity at +64.6° is refused, naming the singular angles."""
    err = _error(_edited(tmp_path, "knee_max_deg = 30.0", "knee_max_deg = 70.0"))
    assert "knee_max_deg" in err.field and "reaches 0" in str(err) and "64.6" in err.allowed


def test_ankle_moment_arm_zero_inside_range(tmp_path):
    """An ankle range over the singularity at -79.4° is refused."""
    err = _error(_edited(tmp_path, "ankle_min_deg = -45.0", "ankle_min_deg = -85.0"))
    assert "ankle_min_deg" in err.field


def test_empty_joint_range(tmp_path):
    """min ≥ max is refused."""
    err = _error(_edited(tmp_path, "ankle_max_deg = 45.0", "ankle_max_deg = -45.0"))
    assert "ankle" in err.field and "min < max" in err.allowed


def test_angle_out_of_range(tmp_path):
    """An angle beyond ±180° is refused."""
    err = _error(_edited(tmp_path, "knee_min_deg = -90.0", "knee_min_deg = -190.0"))
    assert err.field == "joint_range.knee_min_deg"


def test_not_toml(tmp_path):
    """A syntax error is reported as such."""
    err = _error(_write(tmp_path, "name = \n"))
    assert err.field is None and "not valid TOML" in str(err)


def test_missing_file(tmp_path):
    """An unreadable path is reported with the reason."""
    err = _error(tmp_path / "nope.toml")
    assert "cannot read" in str(err)


def test_assumed_names_unknown_field(tmp_path):
    """An `assumed` entry must name a field of the file."""
    err = _error(_edited(tmp_path, '"joint_range.ankle_min_deg",', '"joint_range.elbow_deg",'))
    assert err.field == "assumed"


def test_section_not_a_table(tmp_path):
    """A section given as a value is refused."""
    start = BUILTIN.index("[knee_model]")
    err = _error(_write(tmp_path, "knee_model = 3\n" + BUILTIN[:start]))
    assert err.field == "knee_model" and "table" in str(err)


def test_empty_name(tmp_path):
    """The name must be a non-empty string."""
    err = _error(_edited(tmp_path, 'name = "THOR 3D-printed leg (thesis prototype)"', 'name = " "'))
    assert err.field == "name"
