"""Property-based fuzzing of the track, vehicle and scenario YAML loaders and of the CLI on them.

Each example starts from a shipped file, mutates one or two entries (deleted, replaced by a value
of the wrong type, empty, non-physical, non-finite, a string or a wrong unit for a number, an
unknown key next to a known one) and loads the result. The outcome must be a valid object or a
:class:`~raildyn.errors.RaildynError` -- never another exception -- whose message has one line
per problem, each naming the file and the key. A single changed value (not a whole section) gives
at most two lines. Through the CLI: exit status 2, the same lines on stderr, no traceback.

``RAILDYN_FUZZ_EXAMPLES=500`` multiplies the examples (a longer sweep than CI's bounded one).
"""

from __future__ import annotations

import itertools
import math
import os

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzing import ROOT, assert_problem_lines, mutations, odd_values, shipped_tree, write_yaml

import raildyn
from raildyn.cli import main
from raildyn.errors import RaildynError
from raildyn.track import Track
from raildyn.vehicle import Vehicle

SCALE = max(1, int(os.environ.get("RAILDYN_FUZZ_EXAMPLES", "60")) // 60)
FUZZ = settings(max_examples=60 * SCALE, deadline=None, suppress_health_check=[HealthCheck.too_slow])
_names = itertools.count()


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    return shipped_tree(tmp_path_factory.mktemp("shipped"))


def _base(relative: str):
    return yaml.safe_load((ROOT / relative).read_text(encoding="utf-8"))


def _is_leaf(base, path) -> bool:
    """Whether ``path`` of the unmutated ``base`` holds a plain value (not a mapping or a list)."""
    value = base
    for key in path:
        value = value[key]
    return not isinstance(value, (dict, list))


def _check_load(loader, folder, base, mutated):
    data, done = mutated
    path = write_yaml(folder / f"fuzz_{next(_names)}.yaml", data)
    try:
        result = loader(path)
    except RaildynError as exc:
        lines = assert_problem_lines(str(exc), [path, folder])
        if len(done) == 1 and done[0][0] == "replace" and _is_leaf(base, done[0][1]):
            assert len(lines) <= 2, f"one changed value {done}, {len(lines)} problems: {lines}"
        return None
    return result


TRACK = _base("tracks/s_curve_r190.yaml")
VEHICLE = _base("vehicles/manchester_wagon.yaml")
SINGLE_WHEELSET = _base("vehicles/single_wheelset.yaml")
SCENARIO = _base("scenarios/manchester_s_curve.yaml")


@FUZZ
@given(mutated=mutations(TRACK))
def test_a_mutated_track_file_loads_or_names_file_and_key(tree, mutated):
    track = _check_load(Track.from_yaml, tree / "tracks", TRACK, mutated)
    if track is not None:  # a valid track is a usable one: finite geometry along its length
        s = [0.0, 0.5 * track.length, track.length]
        assert math.isfinite(track.length) and 0.0 < track.length
        assert all(math.isfinite(v) for v in track.curvature(s)) and all(math.isfinite(v) for v in track.cant(s))


@FUZZ
@given(mutated=mutations(VEHICLE))
def test_a_mutated_wagon_file_loads_or_names_file_and_key(tree, mutated):
    vehicle = _check_load(Vehicle.from_yaml, tree / "vehicles", VEHICLE, mutated)
    if vehicle is not None:
        assert vehicle.wheelsets and math.isfinite(vehicle.total_mass) and vehicle.total_mass > 0


@FUZZ
@given(mutated=mutations(SINGLE_WHEELSET))
def test_a_mutated_single_wheelset_file_loads_or_names_file_and_key(tree, mutated):
    _check_load(Vehicle.from_yaml, tree / "vehicles", SINGLE_WHEELSET, mutated)


@FUZZ
@given(mutated=mutations(SCENARIO))
def test_a_mutated_scenario_file_loads_or_names_file_and_key(tree, mutated):
    scenario = _check_load(raildyn.load_scenario, tree / "scenarios", SCENARIO, mutated)
    if scenario is not None:
        assert scenario.duration > 0 and 0 <= scenario.speed and math.isfinite(scenario.start)


def _cli(capsys, argv):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err.strip().splitlines()


@settings(max_examples=25 * SCALE, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutated=mutations(TRACK))
def test_track_show_on_a_mutated_track_exits_2_with_the_problems_or_draws(tree, tmp_path, capsys, mutated):
    data, _ = mutated
    path = write_yaml(tree / "tracks" / f"cli_{next(_names)}.yaml", data)
    figure = tmp_path / f"{path.stem}.png"
    code, out, err = _cli(capsys, ["track", "show", str(path), "--out", str(figure)])
    if code == 0:
        assert figure.stat().st_size > 0 and not err
        return
    assert code == 2 and err and not any("Traceback" in line for line in err)
    assert all(line.startswith("raildyn: error: ") for line in err)
    assert_problem_lines("\n".join(line[len("raildyn: error: "):] for line in err), [path, tree])


# the run through the CLI: a one-wheelset scenario, so that a valid mutation runs in about a
# second; the solver and derailment keys are left alone (a max_step of 1 us is valid and slow)
TINY = {"name": "tiny", "vehicle": "../vehicles/single_wheelset.yaml", "track": "../tracks/straight_1km.yaml",
        "speed": "10 m/s", "contact": {"method": "DIFF", "friction": 0.4, "wheel": "S1002"},
        "run": {"duration": "0.01 s", "start": "auto", "initial_lateral_displacement": "1 mm"},
        "solver": {"output_step": "5 ms"}}


@settings(max_examples=12 * SCALE, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutated=mutations({key: value for key, value in TINY.items() if key != "solver"}))
def test_run_on_a_mutated_scenario_exits_2_with_the_problems_or_runs(tree, tmp_path, capsys, mutated):
    data, _ = mutated
    data["solver"] = TINY["solver"]
    path = write_yaml(tree / "scenarios" / f"run_{next(_names)}.yaml", data)
    out = tmp_path / f"{path.stem}_results"
    code, _, err = _cli(capsys, ["run", str(path), "--out", str(out), "--no-progress", "--duration", "0.01 s"])
    assert not any("Traceback" in line or "Warning" in line for line in err)
    if code in (0, 1):  # ran (1: stopped early, e.g. derailed): results and one line saying why
        assert (out / "results.csv").is_file() and len(err) == int(code == 1)
        return
    assert code == 2 and err and all(line.startswith("raildyn: error: ") for line in err)
    assert_problem_lines("\n".join(line[len("raildyn: error: "):] for line in err), [path, tree])


# the Python route: a loaded scenario changed by dataclasses.replace, as the user guide shows;
# the documented intervals (SI; docs/errors.md, the scenario module's docstring; poisson open at 0.5)
_DOCUMENTED = {"speed": (0.0, 200.0), "duration": (1e-5, 1e5), "friction": (0.0, 1.0),
               "youngs_modulus": (1e9, 1e13), "poisson": (0.0, 0.5), "normal_damping": (0.0, 1000.0),
               "initial_lateral_displacement": (-0.05, 0.05), "start": (-1e6, 1e6)}
_REPLACED = tuple(_DOCUMENTED)


def _documented_valid(field: str, value) -> bool:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    low, high = _DOCUMENTED[field]
    try:
        value = float(value)
    except OverflowError:
        return False
    return math.isfinite(value) and low <= value <= high and (field != "poisson" or value < 0.5)


@pytest.fixture(scope="module")
def loaded(tree):
    return raildyn.load_scenario(write_yaml(tree / "scenarios" / "replace_base.yaml", TINY))


@FUZZ
@given(field=st.sampled_from(_REPLACED), value=odd_values)
def test_a_scenario_replaced_with_an_odd_value_is_accepted_only_inside_its_limits(loaded, field, value):
    import dataclasses

    changed = dataclasses.replace(loaded, **{field: value})
    valid = _documented_valid(field, value)
    try:
        raildyn.Simulation(changed)
    except RaildynError as exc:
        lines = str(exc).splitlines()
        assert not valid and len(lines) == 1 and lines[0].startswith(f"Scenario.{field}: "), lines
        assert len(lines[0]) < 300  # a long value is shortened
    else:
        assert valid, f"{field} = {value!r} accepted"


# numeric options of the commands, checked before any work is done
_COUNTED = [["contact", "compare", "--samples"], ["contact", "compare", "--grid-stride"],
            ["contact", "compare", "--workers"], ["nn", "sweep", "--samples"], ["nn", "sweep", "--points"],
            ["nn", "evaluate", "--samples"]]


@settings(max_examples=30 * SCALE, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(option=st.sampled_from(_COUNTED), value=st.integers(max_value=0) | st.sampled_from([4, 5, 99]))
def test_a_bad_count_option_is_one_line_naming_it_before_any_output(capsys, option, value):
    if option[-1] != "--points" and value > 0:
        value = -value
    code, out, err = _cli(capsys, [*option, str(value)])
    assert code == 2 and out == "" and len(err) == 1
    assert err[0].startswith(f"raildyn: error: {option[-1]}: {value} ")
