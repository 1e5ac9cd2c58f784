"""scripts/sweep_dask.py: a tiny sweep of the FMU on a 2-worker LocalCluster (threads)."""

import csv
import math
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))

import dask.distributed as distributed  # noqa: E402  (scripts/requirements.txt: a missing dask fails)
import sweep_dask  # noqa: E402  (imports dask and fmpy only where it uses them)


def test_tank_dimensions_match_the_paper_table():
    # MODEL.md section 2: T1 a = b = 0.8740 m, T5 a = 1.2361 m, b = 0.6180 m.
    a1, b1 = sweep_dask.tank_dimensions("T1")
    a5, b5 = sweep_dask.tank_dimensions("T5")
    assert abs(a1 - 0.8740) < 1e-4 and abs(b1 - 0.8740) < 1e-4
    assert abs(a5 - 1.2361) < 1e-4 and abs(b5 - 0.6180) < 1e-4
    with pytest.raises(ValueError):
        sweep_dask.tank_dimensions("T9")


def test_tiny_sweep_on_two_workers(tmp_path, fmu_path):
    cases = sweep_dask.cases(["T1", "T5"], [0.5], [20.0], [0.1, 4.0], 20.0, "serpentine", 10.0, 0.01)
    assert len(cases) == 4
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cl:
        with distributed.Client(cl) as client:
            rows = sweep_dask.sweep(cases, fmu_path, client)
    out = tmp_path / "sweep.csv"
    sweep_dask.write_csv(rows, str(out))
    with open(out) as f:
        got = list(csv.DictReader(f))
    assert [r["tank"] for r in got] == ["T1", "T1", "T5", "T5"]
    assert list(got[0].keys()) == sweep_dask.COLUMNS
    for r in got:
        assert r["status"] == "ok", r["message"]
        assert math.isfinite(float(r["peak_roll"])) and float(r["peak_roll"]) > 0
        assert math.isfinite(float(r["peak_ltr"])) and float(r["peak_ltr"]) > 0
        assert r["wheel_lift"] in ("0", "1")
    small = [r for r in got if float(r["steer"]) == 0.1]
    large = [r for r in got if float(r["steer"]) == 4.0]
    # 0.1 rad / 20 is a gentle serpentine; 4 rad / 20 = 0.2 rad road-wheel angle lifts a wheel.
    assert all(r["wheel_lift"] == "0" and float(r["peak_ltr"]) < 1 for r in small)
    assert all(r["wheel_lift"] == "1" and float(r["peak_ltr"]) >= 1 for r in large)
    for s, l in zip(small, large):
        assert float(l["peak_roll"]) > float(s["peak_roll"])


def test_sweep_row_matches_tanker_simulate(tmp_path, fmu_path, tanker):
    case = sweep_dask.cases(["T3"], [0.6], [20.0], [0.1], 20.0, "serpentine", 10.0, 0.01)[0]
    with open(fmu_path, "rb") as f:
        row = sweep_dask.run_case(case, f.read())
    assert row["status"] == "ok", row["message"]
    csv_path = tmp_path / "run.csv"
    subprocess.run(
        [tanker, "simulate", "--tank", "T3", "--fill", "0.6", "--maneuver", "serpentine", "--steer", "0.1",
         "--steering-ratio", "20", "--speed", "20", "--duration", "10", "--dt", "0.01", "--out", str(csv_path)],
        check=True,
    )
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    peak_roll = max(abs(float(r["roll_angle"])) for r in rows)
    peak_ltr = max(abs(float(r["load_transfer_ratio"])) for r in rows)
    # Roll is a state: the FMU and the core agree to the solver tolerance.
    assert row["peak_roll"] == pytest.approx(peak_roll, rel=1e-6)
    # LTR depends on the accelerations, so on the steer input at the output time: fmpy records the
    # outputs after a step before it sets the next input (input held from the step start), tanker
    # simulate after setting it. At 0.01 s steps of 0.1 sin(0.4 t) that is a 1e-4 relative effect.
    assert row["peak_ltr"] == pytest.approx(peak_ltr, rel=1e-3)
