"""docs/errors.md is true: every message family it lists is really produced, and every message
provoked here is listed.

Each table row of the catalogue starts with a message pattern in backticks, ``<...>`` standing
for the varying parts. The cases below provoke raildyn's errors -- bad files through the public
loaders, bad options through the CLI, runs that stop early -- and collect the messages (one per
line; the CLI's ``raildyn: error: `` prefix removed, a stopped run's message prefixed by
``run stopped: `` as the CLI prints it). Each pattern must match at least one of them, and each
of them at least one pattern.
"""

from __future__ import annotations

import copy
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

import raildyn
from raildyn.cli import main
from raildyn.errors import RaildynError

ROOT = Path(__file__).resolve().parents[2]
CATALOGUE = ROOT / "docs" / "errors.md"
WHEELSET = yaml.safe_load((ROOT / "vehicles" / "single_wheelset.yaml").read_text(encoding="utf-8"))


def catalogue_patterns() -> list[tuple[str, re.Pattern]]:
    """(pattern text, regex) of every table row whose first cell is a backticked message."""
    rows = []
    for line in CATALOGUE.read_text(encoding="utf-8").splitlines():
        match = re.match(r"^\| `(.+?)` \|", line)
        if match:
            text = match.group(1)
            parts = re.split(r"<[^<>]+>", text)
            rows.append((text, re.compile(".+?".join(re.escape(part) for part in parts))))
    return rows


class Collector:
    """Provokes errors and keeps their messages, one entry per line."""

    def __init__(self, folder: Path, capsys):
        self.folder, self.capsys, self.messages, self.count = folder, capsys, [], 0

    def path(self, text: str | bytes, folder: str = "", suffix: str = ".yaml") -> Path:
        self.count += 1
        where = self.folder / folder
        where.mkdir(parents=True, exist_ok=True)
        path = where / f"case_{self.count}{suffix}"
        path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
        return path

    def error(self, function, *args, **kwargs) -> None:
        try:
            function(*args, **kwargs)
        except RaildynError as exc:
            self.messages += str(exc).splitlines()
        else:
            raise AssertionError(f"{function.__name__}{args}: no error")

    def track(self, text: str):
        self.error(raildyn.Track.from_yaml, self.path(text, "tracks"))

    def vehicle(self, change):
        data = copy.deepcopy(WHEELSET)
        change(data)
        self.error(raildyn.Vehicle.from_yaml, self.path(yaml.safe_dump(data, allow_unicode=True), "vehicles"))

    def scenario(self, text: str, vehicle: Path = ROOT / "vehicles" / "single_wheelset.yaml") -> Path:
        head = f"vehicle: {vehicle}\ntrack: {ROOT / 'tracks' / 'straight_1km.yaml'}\n"
        return self.path(head + text, "scenarios")

    def bad_scenario(self, text: str, vehicle: Path = ROOT / "vehicles" / "single_wheelset.yaml"):
        self.error(raildyn.load_scenario, self.scenario(text, vehicle))

    def cli(self, *argv, status: int = 2) -> None:
        assert main([str(a) for a in argv]) == status, argv
        for line in self.capsys.readouterr().err.strip().splitlines():
            self.messages.append(line.removeprefix("raildyn: error: ").removeprefix("raildyn: "))


TINY = "speed: 10 m/s\nrun: {duration: 0.02 s}\nsolver: {output_step: 5 ms}\n"


def _file_errors(c: Collector):
    from raildyn.config import load_yaml

    c.folder.mkdir(parents=True, exist_ok=True)
    c.error(load_yaml, c.folder / "nowhere.yaml")
    c.error(load_yaml, c.folder / ("x" * 300 + ".yaml"))
    c.error(load_yaml, c.path("a: [1, 2\nb: 3\n"))
    c.error(load_yaml, c.path(b"\xff\xfe\x00\x01"))
    c.error(load_yaml, c.path("a: 1\nb: 2\na: 3\n"))
    c.error(load_yaml, c.path("a: &x [1, 2]\nb: *x\n"))
    c.error(load_yaml, c.path("#" * 1_000_001 + "\n"))


def _track_errors(c: Collector):
    straight = "  - {type: straight, length: 50 m}\n"
    c.track("gauge: 1435 mm\n")                                             # segments missing
    c.track("segments:\n  - {type: straight, length: }\n")                  # has no value
    c.track("gague: 1435 mm\nsegments:\n" + straight)                       # unknown key
    c.track("segments: straight\n")                                         # not a list
    c.track("segments:\n  - straight\n")                                    # not a mapping
    c.track("segments:\n  - {type: strait, length: 5 m}\n")                 # not an allowed value
    c.track("name: 5\nsegments:\n" + straight)                              # not a string
    c.track("segments:\n  - {type: curve, length: 5 m, radius: -190 m, hand: left}\n")  # positive
    c.track("gauge: abc\nsegments:\n" + straight)                           # not a quantity
    c.track("gauge: 5 kg\nsegments:\n" + straight)                          # unit
    c.track("gauge: .nan\nsegments:\n" + straight)                          # not finite
    c.track("laying_angle: 5 mm\nsegments:\n" + straight)
    c.track("segments: []\n")
    c.track("segments:\n  -\n" + straight)
    curve = "  - {{type: curve, length: 30 m, radius: 190 m, hand: right, cant: {}}}\n"
    for cant in ("5 kg", "0.1", "1600 mm", "95 deg"):
        c.track("segments:\n" + curve.format(cant))
    c.track("segments:\n  - {type: straight, length: 50 m, cant: 50 mm}\n")
    c.track("segments:\n" + straight + "  - {type: clothoid, length: 5 m}\n  - {type: clothoid, length: 5 m}\n" + straight)
    c.track("segments:\n  - {type: straight, length: 2000 km}\n")
    c.track("segments:\n  - {type: curve, length: 30 m, radius: 190 mm, hand: left}\n")
    c.track("rail: XYZ60\nsegments:\n" + straight)
    c.track("rail: missing_rail.csv\nsegments:\n" + straight)
    c.track("rail: " + "x" * 300 + ".csv\nsegments:\n" + straight)


def _vehicle_errors(c: Collector):
    bodies, elements = "bodies", "elements"
    frame, wheelset = ("bodies", "frame"), ("bodies", "wheelset_1")
    bushing = {"type": "bushing", "name": "extra", "between": ["frame", "wheelset_1"], "x": "0 m",
               "height": "0.46 m", "stiffness": ["1 kN/m", "1 kN/m", "1 kN/m"]}
    stop = {"type": "bump_stop", "name": "stop", "between": ["frame", "wheelset_1"], "x": "0 m", "height": "0.46 m",
            "direction": "y", "table": [["25 mm", "0 N"], ["30 mm", "600 N"], ["35 mm", "1760 N"]]}

    def set_(path, value):
        def change(data):
            target = data
            for key in path[:-1]:
                target = target[key]
            target[path[-1]] = value
        return change

    def add_element(**changes):
        base = stop if changes.pop("stop", False) else bushing
        return lambda data: data[elements].append({**copy.deepcopy(base), **changes})

    c.vehicle(set_((bodies,), {}))
    c.vehicle(set_(wheelset + ("kind",), "bogie"))                          # no wheelset; radius on a bogie
    c.vehicle(set_(frame + ("inertia",), ["1 kg m^2", "2 kg m^2"]))
    c.vehicle(set_(frame + ("inertia",), ["1 kg m^2", "1 kg m^2", "5 kg m^2"]))
    c.vehicle(set_(frame + ("stiffness",), 5))                              # unknown key
    c.vehicle(set_(frame + ("mass",), "-5 kg"))                             # positive
    c.vehicle(set_(frame + ("mass",), "1e9 kg"))
    c.vehicle(set_(frame + ("inertia",), ["4e9 kg m^2", "4e9 kg m^2", "6e9 kg m^2"]))
    c.vehicle(set_(wheelset + ("height",), "0.5 m"))

    def renumber(data):
        data[bodies]["wheelset_2"] = data[bodies].pop("wheelset_1")
        data[elements][0]["between"] = ["frame", "wheelset_2"]
    c.vehicle(renumber)

    def second_wheelset(data):
        data[bodies]["wheelset_2"] = copy.deepcopy(data[bodies]["wheelset_1"])
    c.vehicle(second_wheelset)

    def duplicate_body(data):
        data["templates"] = {"group": {"bodies": {"extra": copy.deepcopy(data[bodies]["frame"])}}}
        data[bodies]["a"] = {"template": "group"}
        data[bodies]["a_extra"] = copy.deepcopy(data[bodies]["frame"])
    c.vehicle(duplicate_body)

    def nested_template(data):
        data["templates"] = {"group": {"bodies": {"inner": {"template": "group"}, "extra": copy.deepcopy(data[bodies]["frame"])}}}
        data[bodies]["a"] = {"template": "group"}
    c.vehicle(nested_template)
    c.vehicle(set_(("templates",), {"group": {"bodies": {}}}))
    c.vehicle(add_element(between="frame"))
    c.vehicle(add_element(between=["frame", "frame"]))
    c.vehicle(add_element(between=["frame", "wheelset_7"]))
    c.vehicle(add_element(between=["wheelset_1", "frame"]))
    c.vehicle(add_element(stiffness=[0, 0, 0]))
    c.vehicle(add_element(damping=["-1 kN s/m", 0, 0]))                     # zero or positive
    c.vehicle(add_element(mirror="yes"))
    c.vehicle(add_element(y="±0 m"))
    c.vehicle(add_element(name="suspension", y="±1.0 m"))                   # name used twice
    c.vehicle(add_element(stop=True, table=[["25 mm"], ["30 mm", "600 N"]]))
    c.vehicle(add_element(stop=True, table=[["25 mm", "0 N"], ["20 mm", "600 N"]]))
    c.vehicle(add_element(stop=True, table=[["25 mm", "0 N"], ["30 mm", "600 N"], ["35 mm", "500 N"]]))
    c.vehicle(add_element(stop=True, table=[["25 mm", "10 N"], ["30 mm", "600 N"]]))
    c.vehicle(add_element(stop=True, free_play="20 mm"))


def _scenario_errors(c: Collector):
    c.error(raildyn.load_scenario, c.path(f"vehicle: missing.yaml\ntrack: {ROOT / 'tracks' / 'straight_1km.yaml'}\n"
                                          + TINY, "scenarios"))
    c.error(raildyn.load_scenario, c.path(f"vehicle: {'x' * 300}.yaml\ntrack: {ROOT / 'tracks' / 'straight_1km.yaml'}\n"
                                          + TINY, "scenarios"))
    c.bad_scenario(TINY + "contact: {wheel: " + "x" * 300 + ".csv}\n")
    c.bad_scenario("speed: 10 m/s\nrun: {}\n")
    c.bad_scenario("speed: 10 m/s\nrun: {duration: 1 s, distance: 10 m}\n")
    c.bad_scenario("speed: 0 m/s\nrun: {distance: 10 m}\n")
    c.bad_scenario("speed: 10 m/s\nrun: {duration: 0.000001 s}\n")
    c.bad_scenario("speed: 10 m/s\nrun: {duration: 1e6 s}\n")
    c.bad_scenario("speed: 10 m/s\nrun: {duration: 1 s, start: somewhere}\n")
    c.bad_scenario("speed: 10 m/s\nrun: {duration: 1 s, start: 2.3e16 m}\n")        # no track reaches it
    c.bad_scenario(TINY + "contact: {normal_damping: 1 m/s}\n")                 # not a known unit
    c.bad_scenario(TINY + "contact: {wheelset_spin: frozen}\n")                 # not one of
    c.bad_scenario(TINY + "contact: {wheel: XYZ}\n")
    c.bad_scenario(TINY + 'name: "a/b"\n')
    c.bad_scenario(TINY + 'description: "a\\x07"\n')
    c.bad_scenario(TINY + "contact: {friction: 2}\n")                            # must lie in
    c.bad_scenario(TINY + "contact: {creep_model: polach, creep_options: {k_s: 0.4}}\n")   # not an option
    c.bad_scenario(TINY + "contact: {friction: 1/0}\n")                          # divides by zero
    vehicle = copy.deepcopy(WHEELSET)
    vehicle["bodies"]["wheelset_2"] = {**copy.deepcopy(vehicle["bodies"]["wheelset_1"]), "x": "-2 m",
                                       "radius": "0.45 m", "height": "0.45 m"}
    path = c.path(yaml.safe_dump(vehicle, allow_unicode=True), "vehicles")
    c.bad_scenario(TINY, vehicle=path)


def _cli_errors(c: Collector, tmp: Path):
    scenario = c.scenario(TINY)
    c.cli("run", scenario, "--duration", "0 s")
    c.cli("run", scenario, "--duration", "0.000001 s")
    c.cli("run", scenario, "--duration", "5 kg")
    c.cli("run", scenario, "--duration", "1e300 s")
    afile = tmp / "a_file"
    afile.write_text("x", encoding="utf-8")
    c.cli("run", scenario, "--out", afile / "out")
    for name, content in (("short", "time [s],distance [m]\n0.0,0.0\n0.01\n"), ("text", "time [s]\nabc\n"),
                          ("empty", ""), ("binary", b"\xff\xfe\x00")):
        damaged = tmp / f"damaged_{name}"
        damaged.mkdir()
        (damaged / "results.csv").write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
        c.cli("plot", damaged)
    for name, content in (("cut", b'{"success": tru'), ("list", b"[1, 2]"), ("binary", b"\xff\xfe")):
        damaged = tmp / f"damaged_metadata_{name}"
        damaged.mkdir()
        (damaged / "results.csv").write_text("time [s],distance [m]\n0.0,0.0\n", encoding="utf-8")
        (damaged / "metadata.json").write_bytes(content)
        c.cli("plot", damaged)
    c.cli("contact", "compare", "--samples", "-5")
    c.cli("contact", "compare", "--tolerance", "0")
    c.cli("nn", "sweep", "--hidden", "25,abc")
    c.cli("nn", "sweep", "--hidden", "0")
    c.cli("nn", "sweep", "--points", "5")
    c.cli("nn", "train", "--hidden", "1:x", "--out", tmp / "weights.npz")
    c.cli("contact", "points", "--gz=-1m")
    used = tmp / "used"
    used.mkdir()
    (used / "something.txt").write_text("x", encoding="utf-8")
    c.cli("run", scenario, "--out", used)
    c.cli("run", scenario, "--creep", "polack", "--out", tmp / "creep")
    figure = tmp / "exists.png"
    figure.write_bytes(b"")
    c.cli("contact", "conicity", "--out", figure)
    c.cli("plot", used)
    c.cli("compare", used)
    c.cli("contact", "points", "--method", "DIF")
    c.cli("contact", "points", "--side", "middle")
    c.cli("contact", "points", "--laying-angle", "1/2")
    c.cli("nn", "train", "--laying-angle", "1/40")                           # the shipped weights exist
    c.cli("curving", scenario, "--radius", "0 m")
    c.cli("stability", scenario, "--speeds=0:100:2")
    c.cli("stability", scenario, "--speeds=-5,10")
    c.cli("stability", scenario, "--ramp-down", "--from=10 m/s", "--to=20 m/s", "--deceleration=0.5 m/s^2")
    c.cli("stability", scenario, "--ramp-down", "--from=80 m/s", "--to=10 m/s", "--deceleration=0 m/s^2")


def _stopped_runs(c: Collector, tmp: Path, monkeypatch):
    from raildyn.dynamics import VehicleModel
    from raildyn.errors import ContactError
    from raildyn.settings import DerailmentSettings, SolverSettings
    from raildyn.simulation import Integration

    def run(extra: str = "", success: bool = False):
        results = raildyn.Simulation(raildyn.load_scenario(c.scenario(TINY + extra))).run()
        assert results.success == success
        if not success:
            c.messages.append(f"run stopped: {results.message}")
        return results

    run("derailment: {flange_margin: 100 mm}\n")                             # every contact is "near the flange tip"
    c.messages.append("run stopped: " + raildyn.Simulation(raildyn.load_scenario(c.scenario(
        "speed: 10 m/s\nrun: {duration: 0.02 s, initial_lateral_displacement: -45 mm}\n"))).run().message)

    original = VehicleModel.accelerations

    def after(time: float, exception, sampled_only: bool = False):
        """accelerations raising ``exception`` beyond ``time`` [s]: during the integration (the
        static equilibrium is solved at t = 0); ``sampled_only``: at the states of the solution
        that are sampled for the results only (a stage's trial state that the contact cannot take
        is a rejected step, not a stopped run)."""
        def accelerations(self, t, state, record=None):
            if t > time and (record is not None or not sampled_only):
                raise exception
            return original(self, t, state, record)
        return accelerations

    with monkeypatch.context() as patch:
        patch.setattr(VehicleModel, "accelerations", after(0.01, KeyboardInterrupt()))
        run()
        patch.setattr(VehicleModel, "accelerations", after(0.01, ContactError("no root of eq (47)"), sampled_only=True))
        run()
        patch.setattr(VehicleModel, "accelerations", after(0.01, ContactError("no root of eq (47)")))
        run()

    from raildyn.results import ResultsWriter

    def full_disk(self, row):
        raise OSError(28, "No space left on device")

    with monkeypatch.context() as patch:
        patch.setattr(ResultsWriter, "append", full_disk)
        results = raildyn.Simulation(raildyn.load_scenario(c.scenario(TINY))).run(out=tmp / "full_disk")
        c.messages.append(f"run stopped: {results.message}")

        def finish(self, results):
            raise OSError(28, "No space left on device")

        patch.setattr(ResultsWriter, "finish", finish)
        c.error(raildyn.Simulation(raildyn.load_scenario(c.scenario(TINY))).run, out=tmp / "full_disk_2")

    from raildyn.rosenbrock import ROS34PW2

    def failing_step(self):
        return False, "step size below the minimum"

    def non_finite_step(self):
        self.y = np.full_like(self.y, np.nan)
        self.t = self.t + 1e-5
        return True, None

    for step in (failing_step, non_finite_step):
        with monkeypatch.context() as patch:
            patch.setattr(ROS34PW2, "_step_impl", step)  # the default method
            run()

    # a wheel without contact: the check of one sample whose contact record is empty
    from raildyn.dynamics import Assembly
    from raildyn.settings import WheelRailSettings

    scenario = raildyn.load_scenario(c.scenario(TINY))
    model = VehicleModel(Assembly.from_vehicle(scenario.vehicle), scenario.track,
                         WheelRailSettings(pair=scenario.pair), scenario.speed, scenario.start)
    check = Integration(model, SolverSettings(), DerailmentSettings())
    empty = {"wheelset": np.zeros(0, int), "right": np.zeros(0, bool), "normal_force": np.zeros(0),
             "wheel": np.zeros((0, 3)), "penetration": np.zeros(0)}
    deep = {"wheelset": np.zeros(1, int), "right": np.zeros(1, bool), "normal_force": np.ones(1),
            "wheel": np.full((1, 3), 0.75), "penetration": np.full(1, 0.123)}  # the 1e9 kg frame's 123 mm
    for record in (empty, deep):
        try:
            check.check(0.5, record, 0.1)
        except RaildynError as exc:
            c.messages.append(f"run stopped: {exc}")


def _contact_errors(c: Collector):
    from raildyn.contact import WheelRailPair, get_backend
    from raildyn.contact.forces.creep import get_creep_model

    pair = WheelRailPair()
    backend = get_backend("DIFF")(pair)
    c.error(backend.find, [0.0, np.nan], 0.0, 0.0)
    c.error(backend.find, [0.0, 1e-3], [0.0, 0.0, 0.0], 0.0)
    c.error(get_backend("GRID"), pair, step=1e-3)
    c.error(get_creep_model, "polach", speed=3)
    c.error(get_creep_model, "polach", spin_split="linear")
    c.error(get_creep_model, "polach", slip_reduction="fast")
    c.error(raildyn.Simulation, "scenario.yaml")
    c.error(raildyn.load_scenario, None)
    c.error(WheelRailPair, gauge="1435 mm")

    import dataclasses

    from raildyn.track import Track
    from raildyn.track.alignment import Curve
    from raildyn.vehicle.bodies import Body

    scenario = raildyn.load_scenario(c.scenario(TINY))
    c.error(raildyn.Simulation, dataclasses.replace(scenario, friction=5.0))
    c.error(raildyn.Simulation, dataclasses.replace(scenario, start=float("nan")))
    c.error(raildyn.Simulation, dataclasses.replace(scenario, start=2e7))
    c.error(Track, [Curve(10.0, 0.7, "left")])
    c.error(Body, "heavy", "bogie", 1e9, (1.0, 1.0, 1.0))
    from raildyn.profiles import load_wheel
    from raildyn.profiles.io import read_profile, write_profile

    wheel = load_wheel("S1002")
    y = np.linspace(*wheel.domain, 100)
    path = write_profile(c.folder / "wide.prw", (y, wheel.evaluate(y)[0]), "wheel")
    path.write_text(path.read_text(encoding="utf-8").replace("units.len.f = 1000.", "units.len.f = 1."), encoding="utf-8")
    c.error(read_profile, path, "wheel")


def _study_errors(c: Collector, tmp: Path, monkeypatch):
    """Studies: bad study files, folders, runs' values and options -- none leaves a cluster running."""
    import logging
    import socket

    from distributed import LocalCluster

    from raildyn.study.definition import read_study
    from raildyn.study.folder import StudyFolder

    scenario = c.scenario(TINY)

    def study(text: str, base: Path = scenario) -> Path:
        return c.path(f"scenario: {base}\n{text}", "studies")

    for parameters in ("{vehicle.bodies.wheelset_l.mass: [1]}", "{'track.segments[3].length': [1]}",
                       "{'track.gauge[0]': [1]}", "{speed.value: [1]}", "{run: [1]}", "{'speed..x': [1]}",
                       "{contact.friction: [0.2], 'contact.friction[0]': [1]}", "{}", "{speed: []}",
                       "{speed: [[1]]}", "{speed: {range: 5}}", "{speed: {range: [5, 1]}}",
                       "{speed: {range: [1 m/s, 2 m]}}", "{speed: {range: [1 m/s, 2 m/s]}}",
                       "{speed: {range: [1 m/s, 2 m/s], count: 2, step: 1 m/s}}",
                       "{speed: {range: [1 m/s, 2 m/s], count: 0}}", "{speed: {range: [1 m/s, 2 m/s], step: 0 m/s}}",
                       "{speed: {range: [1 m/s, 2 m/s], step: 1 s}}"):
        c.cli("sweep", study(f"parameters: {parameters}\n"))
    c.cli("sweep", study("design: random\nruns: 2\nparameters: {speed: {range: [1, 2], count: 2}}\n"))
    c.cli("sweep", study("runs: 2\nparameters: {speed: [1]}\n"))
    c.cli("sweep", study("design: random\nparameters: {speed: {range: [1, 2]}}\n"))
    c.cli("sweep", study("design: random\nruns: 0\nparameters: {speed: {range: [1, 2]}}\n"))
    c.cli("sweep", study("parameters: {speed: [10 m/s]}\nresults: [5, wheelset_1.yaw, wheelset_1.yaw]\n"))
    c.cli("sweep", study("parameters: {speed: [10 m/s]}\nresults: [wheelset_1.yawn]\n"))
    c.cli("sweep", study("parameters: {speed: [900 km/h, 1000 km/h], run.duration: 0.01 s}\n"))
    c.cli("sweep", study("parameters: {speed: [10 m/s, 11 m/s], contact.frictoin: 0.3}\n"))
    made = study("parameters: {speed: [10 m/s, 11 m/s]}\nresults: [wheelset_1.yaw]\n")
    held = tmp / "held_study"
    StudyFolder(held).prepare(read_study(made), overwrite=False)
    c.cli("sweep", made, "--out", held)
    c.cli("sweep", study("parameters: {speed: [12 m/s]}\n"), "--out", held)
    edited = tmp / "edited_study"
    StudyFolder(edited).prepare(read_study(made), overwrite=False)
    scenario.write_text(scenario.read_text(encoding="utf-8") + "# edited\n", encoding="utf-8")
    c.cli("sweep", made, "--out", edited)
    c.cli("sweep", made, "--out", tmp / "used")
    damaged = tmp / "damaged_study"
    damaged.mkdir()
    (damaged / "study.json").write_text("{", encoding="utf-8")
    c.cli("sweep", made, "--out", damaged)
    with socket.socket() as probe:                       # a port nothing listens on
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    c.cli("sweep", made, "--out", tmp / "nothing", "--scheduler", f"tcp://127.0.0.1:{port}")
    with socket.socket() as silent:                      # a server that never speaks
        silent.bind(("127.0.0.1", 0))
        silent.listen()
        c.cli("sweep", made, "--out", tmp / "nothing", "--scheduler", f"127.0.0.1:{silent.getsockname()[1]}")
    c.cli("sweep", made, "--workers", "2", "--scheduler", "tcp://h:1")
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as cluster, monkeypatch.context() as patch:
        patch.setattr(raildyn, "__version__", "99.0")    # this process has a raildyn release its workers do not
        c.cli("sweep", made, "--out", tmp / "nothing", "--scheduler", cluster.scheduler_address)
    c.cli("sweep", made, "--resume", "--overwrite")
    c.error(raildyn.load_study, tmp / "used")
    c.error(raildyn.load_study, held)
    (held / "summary.csv").write_text("run,speed [m/s],status\n", encoding="utf-8")   # no figure column
    c.cli("plot", held)


@pytest.fixture(scope="module")
def messages(tmp_path_factory):
    # module scope: the provocations run once for both tests
    tmp = tmp_path_factory.mktemp("errors")
    with pytest.MonkeyPatch.context() as monkeypatch:
        capture = _Capture(monkeypatch)
        collector = Collector(tmp / "files", capture)
        _file_errors(collector)
        _track_errors(collector)
        _vehicle_errors(collector)
        _scenario_errors(collector)
        _cli_errors(collector, tmp)
        _stopped_runs(collector, tmp, monkeypatch)
        _contact_errors(collector)
        _study_errors(collector, tmp, monkeypatch)
    return collector.messages


class _Capture:
    """capsys for a module-scoped fixture: stderr of the CLI through a patched sys.stderr."""

    def __init__(self, monkeypatch):
        import io
        import sys

        self.buffer = io.StringIO()
        monkeypatch.setattr(sys, "stderr", self.buffer)
        monkeypatch.setattr(sys, "stdout", io.StringIO())

    def readouterr(self):
        class Captured:
            pass

        captured = Captured()
        captured.err = self.buffer.getvalue()
        self.buffer.seek(0)
        self.buffer.truncate()
        return captured


PATTERNS = catalogue_patterns()


def test_the_catalogue_lists_messages_in_every_section():
    assert len(PATTERNS) > 80


@pytest.mark.parametrize("text, pattern", PATTERNS, ids=[text[:60] for text, _ in PATTERNS])
def test_every_catalogued_message_is_produced(messages, text, pattern):
    assert any(pattern.search(message) for message in messages), f"never produced: {text}"


def test_every_provoked_message_is_catalogued(messages):
    missing = [m for m in messages if not any(p.search(m) for _, p in PATTERNS)]
    assert not missing, "not in docs/errors.md:\n" + "\n".join(missing)
