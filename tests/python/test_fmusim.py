"""The four archives under a third importer: fmusim, the Modelica Association's FMU simulator
(Reference-FMUs v0.0.39, vendored in third_party/fmusim and built by scripts/install_fmusim.sh
against Debian's SUNDIALS 6.4.1), in Co-Simulation and in Model Exchange, against fmpy with the
same inputs and start values (two importers, one model; issue 28). The measure of a difference is
its largest magnitude over the run relative to the output's largest magnitude (fmpy's run).

- Co-Simulation, communication step 0.01 s, an input table held over 0.02 s (the value changes at
  the table's repeated times): fmusim and fmpy call fmi2DoStep/fmi3DoStep at the same points with
  the same inputs, so the only differences are rounding (fmusim's CSV has 16 significant digits)
  grown over 1000 steps: measured 1.2e-15 (TankerSlosh), 6.2e-16 (LiquidLoad); bound 1e-13.
- Model Exchange under fmusim's CVODE (BDF, rtol 1e-10, atol rtol x nominal) with the inputs as
  start values (constant from t = 0: a step from rest) against fmpy's CVode (fmpy's own SUNDIALS
  7.5) at the same rtol: the bound is the solvers' accuracy, 1e-6; CVODE's error scales about with
  rtol, so at 1e-10 each run's is about a hundredth of the difference between rtol 1e-8 and 1e-10,
  which fmpy measures at 5.8e-6 (TankerSlosh) and 4.6e-6 (LiquidLoad). Measured: 4.1e-16 and 4.9e-16 (the two CVODE builds take
  the same steps).
- Model Exchange under fmusim's forward Euler (one step per output interval) with the held input
  table: it converges at first order to fmpy's CVode run (the error halves from 1 ms to 0.5 ms:
  roll_angle 9.7e-4 -> 4.8e-4), and the difference of the two Euler runs bounds the error
  (Richardson).

Not compared: fmusim's CVODE with an input table. fmusim 0.0.39 calls CVode in CV_NORMAL mode
without a stop time, so the solver steps past an input change with the old input and does not
restart there (docs/importing.md: 1.4e-3 at rtol 1e-10 for TankerSlosh, and an error-test failure
right after the first input change of LiquidLoad).
"""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT

ARCHIVES = {
    "TankerSlosh.fmu": "TANKER_FMU",
    "TankerSlosh3.fmu": "TANKER_FMU3",
    "LiquidLoad.fmu": "TANKER_LOAD_FMU",
    "LiquidLoad3.fmu": "TANKER_LOAD_FMU3",
}
# Per model: start values, the input the table drives (with its signal) and the outputs compared.
MODELS = {
    "TankerSlosh": (
        {"mode": 1, "fill": 0.6, "steering_ratio": 20.0},
        ("steer", lambda t: 0.1 * np.sin(0.8 * t)),
        ["roll_angle", "pendulum_angle", "load_transfer_ratio", "slosh_force"],
    ),
    "LiquidLoad": (
        {"load_mode": 2, "slosh_damping_ratio": 0.1, "specific_force_z": 9.81},
        ("specific_force_y", lambda t: np.sin(2.0 * t)),
        ["force_y", "moment_x", "pendulum_angle_1", "pendulum_rate_1"],
    ),
}
# Model Exchange under CVODE: the same inputs as constants (start values).
CONSTANT = {"TankerSlosh": {"steer": 0.05}, "LiquidLoad": {"specific_force_y": 1.0}}
DT, HOLD, STOP = 0.01, 0.02, 10.0
CS_TOL = 1e-13
CVODE_TOL = 1e-6


def archive(name):
    path = Path(os.environ.get(ARCHIVES[name], ROOT / "target" / "fmu" / name))
    assert path.is_file(), f"{path} is missing: run scripts/build_fmu.sh first"
    return str(path)


@pytest.fixture(scope="session")
def fmusim():
    """fmusim, built (once) and checked by scripts/install_fmusim.sh; or $TANKER_FMUSIM."""
    if os.environ.get("TANKER_FMUSIM"):
        return os.environ["TANKER_FMUSIM"]
    out = subprocess.run(["bash", "scripts/install_fmusim.sh", archive("LiquidLoad.fmu")], cwd=ROOT,
                         check=True, capture_output=True, text=True).stdout
    return str(ROOT / out.strip().splitlines()[-1])


def held(f, stop=STOP, hold=HOLD):
    """An input table holding f(t_k) on [t_k, t_k+1): repeated times where the value changes."""
    rows = []
    for k in range(int(round(stop / hold)) + 1):
        t = k * hold
        if k > 0:
            rows.append((t, f(t - hold)))
        rows.append((t, f(t)))
    return rows


def last_per_time(r):
    """One row per output time, the last: after an event both importers record the time twice
    (before and after the event iteration)."""
    _, first_from_end = np.unique(np.round(r["time"][::-1], 9), return_index=True)
    return r[::-1][first_from_end]


def run_fmusim(exe, tmp_path, path, interface, start, outputs, interval, inputs=None, solver=()):
    cmd = [exe, "--interface-type", interface, "--stop-time", str(STOP), "--output-interval", str(interval),
           "--output-file", str(tmp_path / "out.csv"), *solver]
    if inputs is not None:
        np.savetxt(tmp_path / "in.csv", inputs, delimiter=",", header=",".join(inputs.dtype.names), comments="",
                   fmt="%.17g")
        cmd += ["--input-file", str(tmp_path / "in.csv")]
    for name, value in start.items():
        cmd += ["--start-value", name, repr(value)]
    for name in outputs:
        cmd += ["--output-variable", name]
    subprocess.run(cmd + [path], check=True, capture_output=True, text=True)
    return last_per_time(np.genfromtxt(tmp_path / "out.csv", delimiter=",", names=True))


def differences(a, b, outputs):
    """max |a - b| / max |b| per output, a taken at b's times."""
    i = np.searchsorted(a["time"], b["time"] - 1e-9)
    assert np.allclose(a["time"][i], b["time"], rtol=0, atol=1e-9)
    out = {}
    for o in outputs:
        scale = np.max(np.abs(b[o]))
        assert scale > 0, f"{o} is 0 throughout"
        out[o] = np.max(np.abs(a[o][i] - b[o])) / scale
    return out


def case(name):
    model = name.split(".")[0].rstrip("3")
    start, (signal, f), outputs = MODELS[model]
    table = np.array(held(f), dtype=[("time", float), (signal, float)])
    return model, start, table, outputs


def moved(r, outputs):
    # The runs are not a resting state: the first output (an angle or the lateral force) moves.
    assert np.max(np.abs(r[outputs[0]])) > {"roll_angle": 1e-3, "force_y": 1e3}[outputs[0]]


@pytest.mark.parametrize("name", list(ARCHIVES))
def test_co_simulation_steps_as_fmpy_does(fmusim, tmp_path, name):
    path = archive(name)
    _, start, table, outputs = case(name)
    ours = run_fmusim(fmusim, tmp_path, path, "cs", start, outputs, DT, inputs=table)
    ref = simulate_fmu(path, stop_time=STOP, output_interval=DT, start_values=start, input=table, output=outputs)
    assert len(ours) == len(ref) == int(round(STOP / DT)) + 1
    moved(ref, outputs)
    d = differences(ours, ref, outputs)
    print(f"{name} CS: fmusim vs fmpy " + ", ".join(f"{o} {e:.1e}" for o, e in d.items()))
    for o, e in d.items():
        assert e < CS_TOL, f"{name}: {o} differs by {e:.2e} of its range"


@pytest.mark.parametrize("name", list(ARCHIVES))
def test_model_exchange_under_cvode_matches_fmpy(fmusim, tmp_path, name):
    path = archive(name)
    model, start, _, outputs = case(name)
    start = {**start, **CONSTANT[model]}
    ours = run_fmusim(fmusim, tmp_path, path, "me", start, outputs, DT, solver=["--solver", "cvode", "--tolerance", "1e-10"])
    ref = last_per_time(simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                                     stop_time=STOP, output_interval=DT, start_values=start, output=outputs))
    moved(ref, outputs)
    d = differences(ours, ref, outputs)
    print(f"{name} ME: fmusim CVODE vs fmpy CVode " + ", ".join(f"{o} {e:.1e}" for o, e in d.items()))
    for o, e in d.items():
        assert e < CVODE_TOL, f"{name}: {o} differs by {e:.2e} of its range"


@pytest.mark.parametrize("name", list(ARCHIVES))
def test_model_exchange_under_euler_converges_to_fmpy(fmusim, tmp_path, name):
    path = archive(name)
    _, start, table, outputs = case(name)
    ref = last_per_time(simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                                     stop_time=STOP, output_interval=DT, start_values=start, input=table,
                                     output=outputs))
    moved(ref, outputs)
    h = 5e-4
    coarse, fine = (run_fmusim(fmusim, tmp_path, path, "me", start, outputs, step, inputs=table,
                               solver=["--solver", "euler"]) for step in (2 * h, h))
    e_coarse, e_fine = differences(coarse, ref, outputs), differences(fine, ref, outputs)
    between = differences(fine, coarse, outputs)
    print(f"{name} ME: fmusim Euler h = {2 * h} -> {h} vs fmpy CVode "
          + ", ".join(f"{o} {e_coarse[o]:.1e} -> {e_fine[o]:.1e}" for o in outputs))
    for o in outputs:
        assert e_fine[o] < 1e-2, f"{name}: {o}: Euler h = {h} differs by {e_fine[o]:.2e}"
        # First order: halving the step halves the error (to 10 %), and Richardson bounds it.
        assert 0.45 < e_fine[o] / e_coarse[o] < 0.55, f"{name}: {o}: {e_coarse[o]:.3e} -> {e_fine[o]:.3e}"
        assert e_fine[o] <= 1.2 * between[o], f"{name}: {o}: {e_fine[o]:.3e} vs Richardson {between[o]:.3e}"


def test_install_rebuilds_a_binary_that_gives_wrong_numbers(fmusim, tmp_path):
    """scripts/install_fmusim.sh checks what the binary does, not that it is there: a binary whose
    steady force is 5 % off, with the current sources' checksum beside it, is rebuilt, and the rebuilt
    one passes the check."""
    fake = tmp_path / "fmusim"
    fake.write_text(
        "#!/bin/sh\n"
        'while [ $# -gt 1 ]; do [ "$1" = --output-file ] && out=$2; shift; done\n'
        'printf \'"time","force_y","liquid_mass_1"\\n0,-6000,7632\\n30,%s,7632\\n\' -16027.2 > "$out"\n'
    )
    fake.chmod(0o755)
    stamp = Path(fmusim).parent / "sources.sha256"
    (tmp_path / "sources.sha256").write_text(stamp.read_text())
    env = dict(os.environ, TANKER_FMUSIM_DIR=str(tmp_path))
    out = subprocess.run(["bash", "scripts/install_fmusim.sh", archive("LiquidLoad.fmu")], cwd=ROOT, env=env,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == str(tmp_path / "fmusim")
    assert fake.read_bytes()[:4] == b"\x7fELF", "the fake binary was kept"
    assert (tmp_path / "build.log").is_file()
    for interface in ("cs", "me"):
        assert (tmp_path / f"check_{interface}.txt").read_text().startswith("ok:")
