"""Inputs a hostile or careless user gives, each pinned to the message it must get.

Each case names the key and the value the message must name (``match``), so that a check removed or
a documented limit changed (the 720 km/h speed limit set to 1e9, say) makes a case fail, not only a
message of the wrong form. The cases that once hung or grew to gigabytes (a SIMPACK wheel 130 m
wide, nested YAML aliases, ``dataclasses.replace`` with a bad duration, ``--duration 1e300 s``) run
in a child process that measures its own CPU time and peak memory: each must be refused within
5 s of CPU and the process must stay below 500 MB.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from raildyn.cli import main
from raildyn.errors import OptionError, ScenarioError
from raildyn.plotting import RUN_FIGURES
from raildyn.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
WHEELSET = ROOT / "vehicles" / "single_wheelset.yaml"
STRAIGHT = ROOT / "tracks" / "straight_1km.yaml"
TINY = "speed: 10 m/s\nrun: {duration: 0.02 s}\nsolver: {output_step: 5 ms}\n"


def scenario_text(extra: str = "", vehicle: Path = WHEELSET, track: Path = STRAIGHT, base: str = TINY) -> str:
    return f"name: tiny\nvehicle: {vehicle}\ntrack: {track}\n{base}{extra}"


def write(folder: Path, text: str, name: str = "case.yaml") -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def one_line(capsys) -> str:
    """The one stderr line of a CLI error, without its prefix; nothing on stdout."""
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("raildyn: error: "), captured.err
    return lines[0].removeprefix("raildyn: error: ")


# ------------------------------------------------------------------ documented limits, both sides

@pytest.mark.parametrize("extra, message", [
    ("speed: 721 km/h\n", r"speed: '721 km/h' must lie in \[0, 720 km/h\]"),
    ("contact: {friction: 1.01}\n", r"contact\.friction: 1\.01 must lie in \[0, 1\]"),
    ("contact: {poisson: 0.5}\n", r"contact\.poisson: 0\.5 must lie in \[0, 0\.5\)"),
    ("contact: {youngs_modulus: 0.9 GPa}\n", r"contact\.youngs_modulus: '0\.9 GPa' must lie in \[1 GPa, 10000 GPa\]"),
    ("contact: {normal_damping: 1001 s/m}\n", r"contact\.normal_damping: '1001 s/m' must lie in \[0, 1000\] s/m"),
    ("solver: {rtol: 1.0e-13}\n", r"solver\.rtol: 1e-13 must lie in \[1e-12, 1\]"),
])
def test_a_value_just_beyond_a_documented_limit_is_refused_naming_key_value_and_limit(tmp_path, extra, message):
    base = TINY.replace("speed: 10 m/s\n", "") if extra.startswith("speed") else TINY
    base = base.replace("solver: {output_step: 5 ms}\n", "") if extra.startswith("solver") else base
    with pytest.raises(ScenarioError, match=f"case.yaml: {message}$"):
        load_scenario(write(tmp_path, scenario_text(extra, base=base)))


@pytest.mark.parametrize("extra", ["speed: 719 km/h\n", "contact: {friction: 1}\n", "contact: {poisson: 0.49}\n",
                                   "contact: {normal_damping: 1000 s/m}\n"])
def test_a_value_just_inside_a_documented_limit_is_accepted(tmp_path, extra):
    base = TINY.replace("speed: 10 m/s\n", "") if extra.startswith("speed") else TINY
    load_scenario(write(tmp_path, scenario_text(extra, base=base)))


@pytest.mark.parametrize("start, refused", [("1001 km", True), ("-1e16 m", True), ("1000 km", False), ("-1000 km", False)])
def test_a_start_farther_than_a_longest_track_from_s_0_is_refused(tmp_path, start, refused):
    """A start in [-1000 km, 1000 km] (a longest track's length, track.MAX_TRACK_LENGTH) is a track
    position; farther out a position in metres no longer resolves the contact's micrometres (a
    start of 2.3e16 m made the assessment's 2 m windows empty: their ends rounded together)."""
    path = write(tmp_path, scenario_text(base=f"speed: 10 m/s\nrun: {{duration: 0.02 s, start: {start}}}\n"))
    if refused:
        with pytest.raises(ScenarioError, match=rf"case.yaml: run\.start: '{start}' must lie in \[-1e\+06, 1e\+06\] m$"):
            load_scenario(path)
    else:
        assert load_scenario(path).start == float(start.split()[0]) * 1000.0


def test_a_run_longer_than_the_longest_allowed_is_refused(tmp_path):
    text = scenario_text(base="speed: 10 m/s\nrun: {distance: 1000001 m}\n")
    with pytest.raises(ScenarioError, match=r"run\.distance: '1000001 m' gives a run of 100000 s, longer than the "
                                            r"100000 s a run may last$"):
        load_scenario(write(tmp_path, text))


# ------------------------------------------------------------------ the Python route: replace

@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    return load_scenario(write(tmp_path_factory.mktemp("scenario"), scenario_text()))


@pytest.mark.parametrize("change, message", [
    ({"duration": -1.0}, r"^Scenario\.duration: -1\.0 s must lie in \[0\.01 ms, 100000 s\]$"),
    ({"duration": math.nan}, r"^Scenario\.duration: nan s must lie in"),
    ({"duration": 1e300}, r"^Scenario\.duration: 1e\+300 s must lie in"),
    ({"speed": -1.0}, r"^Scenario\.speed: -1\.0 m/s must lie in \[0, 720 km/h\]$"),
    ({"speed": 200.1}, r"^Scenario\.speed: 200\.1 m/s must lie in \[0, 720 km/h\]$"),
    ({"friction": 5.0}, r"^Scenario\.friction: 5\.0 must lie in \[0, 1\]$"),
    ({"poisson": 0.5}, r"^Scenario\.poisson: 0\.5 must lie in \[0, 0\.5\)$"),
    ({"initial_lateral_displacement": 0.06}, r"^Scenario\.initial_lateral_displacement: 0\.06 m must lie in "
                                             r"\[-50 mm, 50 mm\]$"),
    ({"speed": "40 km/h"}, r"^Scenario\.speed: '40 km/h' must lie in"),
])
def test_a_scenario_changed_by_replace_is_checked_again(scenario, change, message):
    from raildyn.simulation import Simulation

    with pytest.raises(ScenarioError, match=message):
        Simulation(dataclasses.replace(scenario, **change))


def test_a_scenario_changed_by_attribute_assignment_is_checked_before_it_runs(scenario, tmp_path):
    from raildyn.simulation import Simulation

    simulation = Simulation(dataclasses.replace(scenario))
    simulation.scenario.friction = 5.0
    with pytest.raises(ScenarioError, match=r"^Scenario\.friction: 5\.0 must lie in \[0, 1\]$"):
        simulation.run(out=tmp_path / "never")
    assert not (tmp_path / "never").exists()


def test_several_bad_values_are_reported_together(scenario):
    from raildyn.simulation import Simulation

    with pytest.raises(ScenarioError) as info:
        Simulation(dataclasses.replace(scenario, speed=-1.0, friction=5.0))
    assert [line.split(":")[0] for line in str(info.value).splitlines()] == ["Scenario.speed", "Scenario.friction"]


# ------------------------------------------------------------------ files: YAML, tracks, vehicles, profiles

def test_a_duplicate_key_is_refused_naming_the_key_and_both_lines(tmp_path):
    path = write(tmp_path, scenario_text("speed: 20 m/s\n"))
    with pytest.raises(ScenarioError, match=r"case\.yaml:7: key 'speed' given twice \(first at line 4\); "
                                            r"give each key once$"):
        load_scenario(path)


def test_a_duplicate_key_inside_a_flow_mapping_is_refused(tmp_path):
    path = write(tmp_path, scenario_text("contact: {friction: 0.3, friction: 0.5}\n"))
    with pytest.raises(ScenarioError, match=r"case\.yaml:7: key 'friction' given twice \(first at line 7\)"):
        load_scenario(path)


def test_yaml_aliases_are_refused_naming_the_alias(tmp_path):
    path = write(tmp_path, scenario_text("a: &speed 10 m/s\nb: *speed\n"))
    with pytest.raises(ScenarioError, match=r"case\.yaml:8: alias \*speed refused: raildyn files do not use YAML "
                                            r"anchors and aliases"):
        load_scenario(path)


def test_an_oversized_input_file_is_refused_unread(tmp_path):
    from raildyn.config import MAX_FILE_BYTES

    path = write(tmp_path, scenario_text() + "#" * MAX_FILE_BYTES + "\n")
    with pytest.raises(ScenarioError, match=rf"case\.yaml: \d+ bytes is too large for an input file \(at most "
                                            rf"{MAX_FILE_BYTES} bytes\)$"):
        load_scenario(path)


def test_a_long_value_is_shortened_in_its_message(tmp_path):
    path = write(tmp_path, scenario_text("contact: {method: " + "x" * 10000 + "}\n"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert "contact.method: 'xxx" in str(info.value) and len(str(info.value)) < 400


@pytest.mark.parametrize("radius", ["0.5 m", "190 mm"])
def test_a_curve_tighter_than_any_track_is_refused(tmp_path, radius):
    from raildyn.track import Track

    path = write(tmp_path, f"segments:\n  - {{type: curve, length: 30 m, radius: {radius}, hand: left}}\n")
    with pytest.raises(ScenarioError, match=rf"case\.yaml: segments\[0\]\.radius: '{radius}' is below the 5 m of "
                                            rf"the tightest curve a track may have$"):
        Track.from_yaml(path)


def test_a_curve_tighter_than_any_track_is_refused_from_python():
    from raildyn.track import Track
    from raildyn.track.alignment import Curve

    with pytest.raises(ScenarioError, match=r"segments\[0\]: radius 0\.7 m is below the 5 m"):
        Track([Curve(10.0, 0.7, "left")])


def test_a_body_of_a_billion_kilograms_is_refused(tmp_path):
    from raildyn.vehicle import Vehicle

    text = WHEELSET.read_text(encoding="utf-8").replace("mass: 9307.5 kg", "mass: 1e9 kg")
    with pytest.raises(ScenarioError, match=r"case\.yaml: bodies\.frame\.mass: '1e9 kg': 1e\+09 kg exceeds the "
                                            r"1e\+06 kg a body may have"):
        Vehicle.from_yaml(write(tmp_path, text))


def test_an_inertia_beyond_any_body_is_refused(tmp_path):
    from raildyn.vehicle import Vehicle

    text = WHEELSET.read_text(encoding="utf-8").replace("[4000 kg m^2, 4000 kg m^2, 6000 kg m^2]",
                                                        "[4e9 kg m^2, 4e9 kg m^2, 6e9 kg m^2]")
    with pytest.raises(ScenarioError, match=r"bodies\.frame\.inertia: Ixx = 4e\+09 kg m\^2 exceeds the 1e\+09 kg m\^2"):
        Vehicle.from_yaml(write(tmp_path, text))


def _simpack_wheel_in_metres(folder: Path) -> Path:
    """S1002 written by raildyn in mm, with its unit line changed to metres: 1000 times too wide."""
    from raildyn.profiles import load_wheel
    from raildyn.profiles.io import write_profile

    wheel = load_wheel("S1002")
    y = np.linspace(*wheel.domain, 200)
    path = write_profile(folder / "wide.prw", (y, wheel.evaluate(y)[0]), "wheel")
    text = path.read_text(encoding="utf-8").replace("units.len.f = 1000.", "units.len.f = 1.")
    path.write_text(text, encoding="utf-8")
    return path


def test_a_simpack_wheel_whose_unit_does_not_match_its_values_is_refused(tmp_path):
    from raildyn.profiles.io import read_profile

    with pytest.raises(ScenarioError, match=r"wide\.prw: the profile is 1\d\d(\.\d+)? m wide, more than the 300 mm a "
                                            r"wheel or rail profile can be; check the file's length unit"):
        read_profile(_simpack_wheel_in_metres(tmp_path), "wheel")


@pytest.mark.parametrize("call, message", [
    (lambda: load_scenario(None), r"^load_scenario: None is not a file name; give the path of a scenario YAML file$"),
    (lambda: load_scenario(3), r"^load_scenario: 3 is not a file name"),
])
def test_a_scenario_path_that_is_not_a_path(call, message):
    with pytest.raises(OptionError, match=message):
        call()


def test_a_pair_given_a_text_gauge_names_it():
    from raildyn.contact import WheelRailPair

    with pytest.raises(OptionError, match=r"^WheelRailPair: gauge='1435 mm' is not allowed; expected a number in SI "
                                          r"units \(metres"):
        WheelRailPair(gauge="1435 mm")


# ------------------------------------------------------------------ the command line

@pytest.mark.parametrize("argv, message", [
    (["nn", "sweep", "--hidden", "25,abc"], r"^--hidden: '25,abc' is not a comma-separated list of integers"),
    (["nn", "sweep", "--hidden", "0"], r"^--hidden: '0': 0 hidden neurons; a network needs at least 1$"),
    (["nn", "sweep", "--points", "5"], r"^--points: 5 is not one of the networks' numbers of contact points \[1, 2, 3\]$"),
    (["nn", "sweep", "--samples", "0"], r"^--samples: 0 must be a positive integer$"),
    (["nn", "train", "--hidden", "1:0", "--out", "x.npz"], r"^--hidden: '1:0': 0 hidden neurons"),
    (["nn", "train", "--hidden", "7:30", "--out", "x.npz"], r"^--hidden: '7:30': k = 7 is not one of the networks'"),
    (["contact", "compare", "--samples", "-5"], r"^--samples: -5 must be a positive integer$"),
    (["contact", "compare", "--grid-stride", "0"], r"^--grid-stride: 0 must be a positive integer$"),
    (["contact", "compare", "--workers", "0"], r"^--workers: 0 must be a positive integer$"),
    (["contact", "compare", "--tolerance", "nan"], r"^--tolerance: nan must be a positive number of mm$"),
    (["contact", "map", "--workers", "-1"], r"^--workers: -1 must be a positive integer$"),
])
def test_numeric_options_are_checked_before_any_work(argv, message, capsys):
    assert main(argv) == 2
    assert re.search(message, one_line(capsys))
    assert capsys.readouterr().out == ""


def test_a_vertical_position_deep_in_the_rail_is_refused(capsys):
    assert main(["contact", "points", "--gz=-1m"]) == 2
    assert re.match(r"--gz: '-1m' puts the wheel 1\d{3} mm into the rail, beyond the 5 mm a steel contact can take",
                    one_line(capsys))


@pytest.mark.parametrize("duration, message", [
    ("1e300 s", r"^--duration: '1e300 s' is longer than the 100000 s a run may last$"),
    ("100001 s", r"^--duration: '100001 s' is longer than the 100000 s a run may last$"),
])
def test_a_duration_beyond_any_run_is_refused(tmp_path, capsys, duration, message):
    assert main(["run", str(write(tmp_path, scenario_text())), "--duration", duration, "--out", str(tmp_path / "o")]) == 2
    assert re.match(message, one_line(capsys))
    assert not (tmp_path / "o").exists()


def _unwritable_outs(tmp_path: Path):
    afile = tmp_path / "a_file"
    afile.write_text("x", encoding="utf-8")
    return [(afile / "out", r"a_file/out: cannot write the results there \(Not a directory\); choose another --out"),
            (Path("/proc/raildyn_results"), r"^/proc/raildyn_results: cannot write the results there \(.+\); "
                                            r"choose another --out$")]


def test_an_unwritable_results_folder_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    import raildyn.simulation

    def never(*args, **kwargs):
        raise AssertionError("the run started")

    monkeypatch.setattr(raildyn.simulation, "simulate", never)
    scenario_file = write(tmp_path, scenario_text())
    for out, message in _unwritable_outs(tmp_path):
        assert main(["run", str(scenario_file), "--out", str(out), "--no-progress"]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and re.search(message, err[0].removeprefix("raildyn: error: ")), err


def test_plot_of_a_truncated_results_table_names_the_file_and_line(tmp_path, capsys):
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "results.csv").write_text("time [s],distance [m],x [m]\n0.0,0.0,0.0\n0.01,0.1", encoding="utf-8")
    assert main(["plot", str(folder)]) == 2
    assert one_line(capsys) == (f"{folder / 'results.csv'}: damaged results table: line 3 has 2 values, the header "
                                f"names 3 series (a truncated or edited file)")


def test_plot_of_a_corrupt_metadata_file_names_the_file(tmp_path, capsys):
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "results.csv").write_text("time [s],distance [m]\n0.0,0.0\n", encoding="utf-8")
    (folder / "metadata.json").write_text('{"success": tru', encoding="utf-8")
    assert main(["plot", str(folder)]) == 2
    assert re.match(rf"^{re.escape(str(folder / 'metadata.json'))}: damaged run metadata: not JSON at line 1 ",
                    one_line(capsys))


def test_overwriting_with_a_run_that_fails_leaves_no_figure_of_the_old_run(tmp_path, capsys):
    folder = tmp_path / "run"
    folder.mkdir()
    for name in (*RUN_FIGURES, "results.csv", "metadata.json"):
        (folder / name).write_text("old", encoding="utf-8")
    (folder / "notes.txt").write_text("mine", encoding="utf-8")
    failing = write(tmp_path, scenario_text(base="speed: 10 m/s\nrun: {duration: 0.02 s, "
                                                 "initial_lateral_displacement: -45 mm}\n"))
    assert main(["run", str(failing), "--out", str(folder), "--overwrite", "--no-progress"]) == 1
    assert "failed before the first step" in capsys.readouterr().err
    assert sorted(p.name for p in folder.iterdir()) == ["metadata.json", "notes.txt", "results.csv"]
    assert json.loads((folder / "metadata.json").read_text(encoding="utf-8"))["success"] is False


def test_a_wheel_deep_in_its_rail_stops_the_run(scenario):
    from raildyn.dynamics import Assembly, VehicleModel
    from raildyn.settings import DerailmentSettings, SolverSettings, WheelRailSettings
    from raildyn.simulation import ImplausibleMotion, Integration

    model = VehicleModel(Assembly.from_vehicle(scenario.vehicle), scenario.track, WheelRailSettings(pair=scenario.pair),
                         scenario.speed, scenario.start)
    integration = Integration(model, SolverSettings(), DerailmentSettings())
    record = {"wheelset": np.zeros(1, int), "right": np.ones(1, bool), "normal_force": np.ones(1),
              "wheel": np.full((1, 3), -0.75), "penetration": np.full(1, 6e-3)}
    with pytest.raises(ImplausibleMotion, match=r"^implausible motion at t = 0\.500 s: wheelset_1 right wheel 6\.0 mm "
                                                r"deep in its rail, beyond the 5 mm a steel contact can take"):
        integration.check(0.5, record, 0.01)
    record["penetration"][:] = 4e-3  # within the bound: no stop for depth
    integration.check(0.5, record, 0.01)


# ------------------------------------------------------------------ bounded in time and memory

_BOUNDED_CHILD = textwrap.dedent("""
    import dataclasses, io, json, math, resource, sys, contextlib
    import raildyn.contact, raildyn.plotting, raildyn.profiles, raildyn.simulation  # imports before the clock
    from raildyn.cli import main
    from raildyn.errors import RaildynError
    from raildyn.scenario import load_scenario
    from raildyn.simulation import Simulation

    def cpu():
        usage = resource.getrusage(resource.RUSAGE_SELF)
        return usage.ru_utime + usage.ru_stime

    report = []
    for case in json.loads(sys.argv[1]):
        err = io.StringIO()
        start = cpu()
        if case["kind"] == "cli":
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                status = main(case["argv"])
            lines = err.getvalue().strip().splitlines()
        else:
            scenario = load_scenario(case["scenario"])
            try:
                Simulation(dataclasses.replace(scenario, **{case["field"]: float(case["value"])})).run()
                status, lines = 0, []
            except RaildynError as exc:
                status, lines = 2, str(exc).splitlines()
        report.append({"status": status, "lines": lines, "cpu": cpu() - start})
    # the peak resident memory of this process: VmHWM starts afresh at exec, where getrusage's
    # ru_maxrss keeps the forking parent's peak (the test session's, hundreds of MB)
    status = open("/proc/self/status").read()
    peak = int(next(line.split()[1] for line in status.splitlines() if line.startswith("VmHWM:"))) * 1024
    print(json.dumps({"cases": report, "peak_bytes": peak}))
""")


def test_inputs_that_once_hung_or_exploded_are_refused_within_5_s_and_500_mb(tmp_path):
    scenario_file = write(tmp_path, scenario_text())
    laughs = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + "".join(
        f"{name}: &{name} [{', '.join([f'*{previous}'] * 9)}]\n" for previous, name in zip("abcdefgh", "bcdefghi"))
    lol = write(tmp_path, scenario_text(laughs), "laughs.yaml")
    wide = _simpack_wheel_in_metres(tmp_path)
    cases = [
        ({"kind": "cli", "argv": ["contact", "points", "--wheel", str(wide)]}, r"wide\.prw: the profile is 1\d\d(\.\d+)? m wide"),
        ({"kind": "cli", "argv": ["run", str(lol), "--out", str(tmp_path / "o1")]}, r"laughs\.yaml:8: alias \*a refused"),
        ({"kind": "cli", "argv": ["run", str(scenario_file), "--duration", "1e300 s", "--out", str(tmp_path / "o2")]},
         r"--duration: '1e300 s' is longer than"),
        *[({"kind": "replace", "scenario": str(scenario_file), "field": field, "value": value},
           rf"^Scenario\.{field}: {re.escape(shown)} ")
          for field, value, shown in (("duration", "-1", "-1.0 s"), ("duration", "nan", "nan s"),
                                      ("speed", "-1", "-1.0 m/s"), ("friction", "5", "5.0"))],
    ]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
    child = subprocess.run([sys.executable, "-c", _BOUNDED_CHILD, json.dumps([case for case, _ in cases])],
                           capture_output=True, text=True, env=env, timeout=600, cwd=tmp_path)
    assert child.returncode == 0, child.stderr
    report = json.loads(child.stdout.strip().splitlines()[-1])
    for (case, message), outcome in zip(cases, report["cases"]):
        lines = [line.removeprefix("raildyn: error: ") for line in outcome["lines"]]
        assert outcome["status"] == 2 and len(lines) == 1 and re.search(message, lines[0]), (case, outcome)
        assert outcome["cpu"] < 5.0, (case, outcome)
    assert report["peak_bytes"] < 500e6
