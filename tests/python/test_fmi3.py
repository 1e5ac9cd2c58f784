"""TankerSlosh3.fmu (FMI 3.0 Co-Simulation) in fmpy 0.3.32 (issue 18): `fmpy validate` finds
nothing, and fmpy drives it to the same results as the FMI 2.0 TankerSlosh.fmu (the independent
reference here: the same core behind another FMI face, itself checked against `tanker simulate`
in test_fmu.py) to 1e-12 in a steady circle, a serpentine, the roll plane and the tank; FMU states
serialize and restore; a bad value is refused with a message and the last good state kept."""

import math
import os
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave, fmi3LogMessageCallback  # noqa: F401 (the callback type fmpy wraps)
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
OUTPUTS = [
    "roll_angle", "pendulum_angle", "slosh_force", "slosh_force_vertical", "slosh_moment",
    "lateral_acceleration", "yaw_rate", "sideslip", "roll_rate", "pendulum_rate", "load_transfer_ratio",
    "slosh_frequency",
]
SCENARIOS = {
    # name: (start values, input name, input as a function of t)
    "steady_circle": ({"steering_ratio": 20.0, "fill": 0.8}, "steer", lambda t: 0.05),
    "serpentine": ({"steering_ratio": 20.0, "fill": 0.6}, "steer", lambda t: 0.1 * math.sin(2 * math.pi * 0.5 * t)),
    "roll_plane": ({"mode": 2, "fill": 0.7}, "a_y", lambda t: 2.0 * math.sin(2 * math.pi * 0.4 * t)),
    "tank": ({"mode": 3, "fill": 0.5}, "a_y", lambda t: 1.5 if t >= 0.5 else 0.0),
}


@pytest.fixture(scope="session")
def fmu3_path():
    path = Path(os.environ.get("TANKER_FMU3", ROOT / "target" / "fmu" / "TankerSlosh3.fmu"))
    assert path.is_file(), f"{path} is missing: run scripts/build_fmu.sh first"
    return str(path)


@pytest.fixture(scope="session")
def fmu2_path():
    path = Path(os.environ.get("TANKER_FMU", ROOT / "target" / "fmu" / "TankerSlosh.fmu"))
    assert path.is_file(), f"{path} is missing: run scripts/build_fmu.sh first"
    return str(path)


def unpack(path, tmp_path_factory):
    md = read_model_description(path)
    d = extract(path, unzipdir=str(tmp_path_factory.mktemp("fmu")))
    return md, d, {v.name: v for v in md.modelVariables}


class Fmi3:
    """An FMI 3.0 instance through fmpy's FMU3Slave, with its log."""

    def __init__(self, path, tmp_path_factory):
        self.md, d, self.vars = unpack(path, tmp_path_factory)
        self.log = []

        def log_message(env, status, category, message):
            self.log.append((status, category.decode(), message.decode()))

        self.s = FMU3Slave(guid=self.md.guid, unzipDirectory=d, modelIdentifier="TankerSlosh", instanceName="t3")
        self.s.instantiate(loggingOn=True, logMessage=log_message)

    def set(self, name, v):
        var = self.vars[name]
        if var.type == "Enumeration":
            self.s.setInt64([var.valueReference], [int(v)])
        elif var.type == "Boolean":
            self.s.setBoolean([var.valueReference], [bool(v)])
        else:
            self.s.setFloat64([var.valueReference], [float(v)])

    def outputs(self):
        vals = self.s.getFloat64([self.vars[n].valueReference for n in OUTPUTS])
        return list(vals) + [float(self.s.getBoolean([self.vars["wheel_lift"].valueReference])[0])]

    def step(self, t, h):
        event, terminate, early, last = self.s.doStep(t, h)
        assert (event, terminate, early) == (False, False, False)
        assert last == pytest.approx(t + h, rel=0, abs=1e-12)


class Fmi2:
    def __init__(self, path, tmp_path_factory):
        self.md, d, self.vars = unpack(path, tmp_path_factory)
        self.s = FMU2Slave(guid=self.md.guid, unzipDirectory=d, modelIdentifier="TankerSlosh", instanceName="t2")
        self.s.instantiate()
        self.s.setupExperiment(startTime=0.0)

    def set(self, name, v):
        var = self.vars[name]
        if var.type == "Enumeration":
            self.s.setInteger([var.valueReference], [int(v)])
        elif var.type == "Boolean":
            self.s.setBoolean([var.valueReference], [bool(v)])
        else:
            self.s.setReal([var.valueReference], [float(v)])

    def outputs(self):
        vals = self.s.getReal([self.vars[n].valueReference for n in OUTPUTS])
        return list(vals) + [float(self.s.getBoolean([self.vars["wheel_lift"].valueReference])[0])]

    def step(self, t, h):
        self.s.doStep(t, h)


def run(fmu, start, input_name, u, duration=10.0, h=0.01):
    for k, v in start.items():
        fmu.set(k, v)
    if isinstance(fmu, Fmi3):
        fmu.s.enterInitializationMode(startTime=0.0)
    else:
        fmu.s.enterInitializationMode()
    fmu.s.exitInitializationMode()
    rows = []
    n = round(duration / h)
    for k in range(n + 1):
        t = k * h
        fmu.set(input_name, u(t))
        rows.append(fmu.outputs())
        if k < n:
            fmu.step(t, h)
    fmu.s.terminate()
    fmu.s.freeInstance()
    return np.array(rows)


def test_validate_finds_nothing(fmu3_path):
    assert validate_fmu(fmu3_path) == []


def test_description_is_fmi3_co_simulation(fmu3_path):
    md = read_model_description(fmu3_path)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.modelIdentifier == "TankerSlosh"
    assert md.modelExchange is None
    types = {v.name: (v.type, v.declaredType.name if v.declaredType else None) for v in md.modelVariables}
    assert types["mode"] == ("Enumeration", "Mode")
    assert types["wheel_lift"][0] == "Boolean"
    assert types["roll_angle"][0] == "Float64"


@pytest.mark.parametrize("name", SCENARIOS)
def test_fmi3_equals_fmi2(name, fmu3_path, fmu2_path, tmp_path_factory):
    start, input_name, u = SCENARIOS[name]
    got = run(Fmi3(fmu3_path, tmp_path_factory), start, input_name, u)
    want = run(Fmi2(fmu2_path, tmp_path_factory), start, input_name, u)
    assert got.shape == want.shape
    assert np.all(np.isfinite(got))
    # The run is not trivial: the roll angle or the slosh force moves.
    assert np.max(np.abs(want[:, 0])) + np.max(np.abs(want[:, 2])) > 1e-3
    err = np.abs(got - want)
    lim = 1e-12 * np.maximum(1.0, np.abs(want))
    assert np.all(err <= lim), f"{name}: max |diff| {err.max()} in column {err.max(axis=0).argmax()}"


def test_serialized_state_restores_the_run(fmu3_path, tmp_path_factory):
    f = Fmi3(fmu3_path, tmp_path_factory)
    f.set("steer", 0.08)
    f.set("steering_ratio", 20.0)
    f.s.enterInitializationMode(startTime=0.0)
    f.s.exitInitializationMode()
    t, h = 0.0, 0.02
    for _ in range(50):
        f.step(t, h)
        t += h
    state = f.s.getFMUState()
    blob = f.s.serializeFMUState(state)
    f.s.freeFMUState(state)
    first = []
    for k in range(50):
        f.step(t + k * h, h)
        first.append(f.outputs())
    restored = f.s.deserializeFMUState(blob)
    f.s.setFMUState(restored)
    f.s.freeFMUState(restored)
    second = []
    for k in range(50):
        f.step(t + k * h, h)
        second.append(f.outputs())
    assert first == second
    f.s.terminate()
    f.s.freeInstance()


def test_bad_value_is_refused_with_a_message_and_the_state_kept(fmu3_path, tmp_path_factory):
    f = Fmi3(fmu3_path, tmp_path_factory)
    f.s.enterInitializationMode(startTime=0.0)
    f.s.exitInitializationMode()
    f.step(0.0, 0.1)
    state = f.s.getFMUState()
    before = f.outputs()
    with pytest.raises(FMICallException):
        f.set("fill", 1.5)
    errors = [m for s, c, m in f.log if s == 3]
    assert errors and "fill" in errors[-1] and "1.5" in errors[-1] and "[0, 1]" in errors[-1], f.log
    f.s.setFMUState(state)
    f.s.freeFMUState(state)
    assert f.outputs() == before
    f.step(0.1, 0.1)
    f.s.terminate()
    f.s.freeInstance()
