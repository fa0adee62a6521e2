"""Parameter sets: schemas, shipped sets, conversion, and every validation rule."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from motorider_pin.description.urdf import description_mapping
from motorider_pin.params import (
    ParameterError,
    available_sets,
    load_parameter_set,
    vehicle_parameters,
)
from motorider_pin.params.parse import parse_parameter_text
from motorider_pin.params.schema import SCHEMAS

BENCH = dict(load_parameter_set("benchmark").values)
DATA = Path(__file__).resolve().parents[1] / "motorider_pin" / "data"


def test_every_parameter_has_unit_and_description():
    for convention, schema in SCHEMAS.items():
        for name, spec in schema.items():
            assert spec.unit, f"{convention}.{name} has no unit"
            assert len(spec.description) > 5, f"{convention}.{name} has no description"
    assert len(SCHEMAS["meijaard2007"]) == 26


def test_shipped_benchmark_matches_reference(reference_data):
    ref = json.loads((reference_data / "meijaard2007_benchmark.json").read_text())
    pset = load_parameter_set("benchmark")
    assert pset.convention == "meijaard2007"
    assert "Meijaard" in pset.source
    assert pset.as_dict() == ref["parameters"]
    assert "benchmark" in available_sets()


def test_unknown_name_lists_shipped_sets():
    with pytest.raises(ParameterError, match=r"unknown model 'bogus'.*benchmark"):
        load_parameter_set("bogus")


def test_benchmark_axes_converted_once_to_rep103():
    vp = vehicle_parameters(load_parameter_set("benchmark"))
    # z down -> z up: mass centres above ground, xz products change sign.
    np.testing.assert_array_equal(vp.rear_frame.com, [0.3, 0.0, 0.9])
    np.testing.assert_array_equal(vp.front_frame.com, [0.9, 0.0, 0.7])
    assert vp.rear_frame.inertia[0, 2] == -2.4
    assert vp.front_frame.inertia[2, 0] == 0.00756
    assert vp.rear_wheel.crown_radius == 0.0


def test_bare_mapping_is_read_as_meijaard(tmp_path):
    path = tmp_path / "bike.yaml"
    path.write_text(yaml.safe_dump(BENCH))
    pset = load_parameter_set(path)
    assert pset.convention == "meijaard2007"
    assert pset.name == "bike"
    jpath = tmp_path / "bike.json"
    jpath.write_text(json.dumps(BENCH, indent=1))
    assert load_parameter_set(jpath).values == pset.values


def test_vehicle_convention_round_trip(tmp_path):
    """A nested vehicle-convention file equals the converted benchmark."""
    vp = vehicle_parameters(load_parameter_set("benchmark"))
    tree = description_mapping(vp)
    tree.pop("name")
    path = tmp_path / "veh.yaml"
    path.write_text(yaml.safe_dump({"name": "veh", "convention": "vehicle", "parameters": tree}))
    vp2 = vehicle_parameters(load_parameter_set(path))
    assert description_mapping(vp2) == {**description_mapping(vp), "name": "veh"}


def _write(tmp_path, values, suffix=".yaml"):
    path = tmp_path / f"p{suffix}"
    if suffix == ".json":
        path.write_text(json.dumps(values, indent=1))
    else:
        path.write_text("\n".join(f"{k}: {v}" for k, v in values.items()) + "\n")
    return path


BAD = [
    # (change to the benchmark, expected message pattern)
    ({"mB": 0.0}, r"'mB' must be a positive mass"),
    ({"mR": -2.0}, r"'mR' must be a positive mass"),
    ({"rF": 0.0}, r"'rF' must be a positive radius"),
    ({"rR": -0.3}, r"'rR' must be a positive radius"),
    ({"w": 0.5}, r"'w'.*wheels overlap"),
    ({"w": -1.0}, r"'w' must be a positive wheelbase"),
    ({"g": -9.81}, r"'g' must be >= 0"),
    ({"lam": 1.6}, r"'lam'.*steer axis tilt"),
    ({"IBxz": 9.0}, r"'IBxz'.*not positive definite"),
    ({"IHxx": 0.0, "IHxz": 0.0}, r"'IHxz'.*triangle inequality|not positive definite"),
    ({"IBzz": 30.0}, r"'IBxz'.*triangle inequality"),
    ({"IRyy": 0.2}, r"'IRxx'.*triangle inequality"),
    ({"IFxx": -0.1}, r"'IFxx'.*not positive definite"),
    ({"zB": 0.1}, r"'zB'.*above the ground"),
    ({"zH": 0.0}, r"'zH'.*above the ground"),
    ({"c": "nan"}, r"'c' must be finite"),
    ({"c": "inf"}, r"'c' must be finite"),
    ({"c": "'abc'"}, r"'c' must be a number"),
]


@pytest.mark.parametrize(("change", "pattern"), BAD)
def test_each_rule_gives_one_line_naming_the_parameter(tmp_path, change, pattern):
    path = _write(tmp_path, {**BENCH, **change})
    with pytest.raises(ParameterError, match=pattern) as err:
        load_parameter_set(path)
    msg = str(err.value)
    assert "\n" not in msg
    assert str(path) in msg


def test_error_names_file_and_line(tmp_path):
    path = _write(tmp_path, {**BENCH, "mB": -1})
    line = list(BENCH).index("mB") + 1
    with pytest.raises(ParameterError, match=rf"{path}:{line}: parameter 'mB'"):
        load_parameter_set(path)
    jpath = _write(tmp_path, {**BENCH, "mH": -1}, ".json")
    with pytest.raises(ParameterError, match=rf"{jpath}:{list(BENCH).index('mH') + 2}: "):
        load_parameter_set(jpath)


def test_json_nested_key_names_its_own_line(tmp_path):
    """A nested key's error names the line of that key, not of the first key of that name."""
    doc = yaml.safe_load((DATA / "sharp1971.yaml").read_text())
    doc["parameters"]["front_wheel"]["radius"] = -1.0
    text = json.dumps(doc, indent=1)
    path = tmp_path / "nested.json"
    path.write_text(text)
    line = next(n for n, row in enumerate(text.splitlines(), 1) if '"radius": -1.0' in row)
    assert line != next(n for n, row in enumerate(text.splitlines(), 1) if '"radius"' in row)
    expected = rf"nested.json:{line}: parameter 'front_wheel.radius'"
    with pytest.raises(ParameterError, match=expected):
        load_parameter_set(path)


def test_missing_and_unknown_keys(tmp_path):
    values = dict(BENCH)
    values.pop("IHxz")
    with pytest.raises(ParameterError, match=r"missing parameter 'IHxz'"):
        load_parameter_set(_write(tmp_path, values))
    with pytest.raises(ParameterError, match=r"unknown parameter 'mBB'.*did you mean 'mB'"):
        load_parameter_set(_write(tmp_path, {**BENCH, "mBB": 1.0}))


def test_syntax_errors_name_the_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("w: 1.02\nc: [0.08\n")
    with pytest.raises(ParameterError, match=r"bad.yaml:\d+: not valid YAML"):
        load_parameter_set(path)
    path = tmp_path / "bad.json"
    path.write_text('{"w": 1.02,\n "c": }\n')
    with pytest.raises(ParameterError, match=r"bad.json:2: not valid JSON"):
        load_parameter_set(path)
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ParameterError, match="mapping at its top level"):
        load_parameter_set(path)


def test_document_format_errors():
    with pytest.raises(ParameterError, match="unknown convention 'bike'"):
        parse_parameter_text("convention: bike\nparameters: {}\n", "x.yaml", "x")
    with pytest.raises(ParameterError, match="unknown top-level key 'colour'"):
        parse_parameter_text(
            "convention: meijaard2007\ncolour: red\nparameters: {}\n", "x.yaml", "x"
        )


def test_vehicle_convention_crown_radius_rule():
    vp = vehicle_parameters(load_parameter_set("benchmark"))
    tree = description_mapping(vp)
    tree.pop("name")
    tree["front_wheel"]["crown_radius"] = 0.4
    text = yaml.safe_dump({"convention": "vehicle", "parameters": tree})
    with pytest.raises(ParameterError, match=r"'front_wheel.crown_radius': crown radius"):
        parse_parameter_text(text, "v.yaml", "v")


def test_overrides_validate_and_name_the_flag():
    pset = load_parameter_set("benchmark")
    assert pset.with_overrides({"c": 0.1}).values["c"] == 0.1
    with pytest.raises(ParameterError, match=r"--set mB: parameter 'mB' must be a positive mass"):
        pset.with_overrides({"mB": -1.0})
    with pytest.raises(ParameterError, match=r"--set trail: unknown parameter"):
        pset.with_overrides({"trail": 0.1})
