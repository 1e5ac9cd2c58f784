"""scripts/sweep_dask.py: a tiny sweep of the FMU on a 2-worker LocalCluster (threads)."""

import csv
import json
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
    # docs/model.md section 2: T1 a = b = 0.8740 m, T5 a = 1.2361 m, b = 0.6180 m.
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


# ------------------------------------------------------------------ dynamic rollover thresholds

def test_rollover_values_parse_lists_and_ranges():
    # The inclusive range of `tanker rollover --frequencies 0.1:1.5:0.1`: 15 values, no float dust.
    assert sweep_dask.values("0.1:1.5:0.1") == [round(0.1 * i, 12) for i in range(1, 16)]
    assert sweep_dask.values("0.2,0.5,0.8") == [0.2, 0.5, 0.8]
    with pytest.raises(ValueError):
        sweep_dask.values("1:0:0.1")
    with pytest.raises(ValueError):
        sweep_dask.rollover_cases(["T3"], [0.5], [20.0], [0.5], ["water"])
    with pytest.raises(ValueError):
        sweep_dask.rollover_cases(["T3"], [0.5], [20.0], [0.5], ["rigid"], maneuver="j-turn")


def test_rollover_sweep_on_a_local_cluster(tanker, tmp_path):
    """The rollover sweep on a 2-worker LocalCluster: every row equals `tanker rollover --json` for its
    case (run here directly, outside dask), the rigid truck needs more lateral acceleration than the
    sloshing one in a lane change at 0.5 Hz (T3 fill 0.5: the slosh mode is at 0.51 Hz), and a bad
    case is reported in its row without sinking the sweep."""
    from dask import distributed

    cases = sweep_dask.rollover_cases(["T3"], [0.5], [22.0], [0.5, 1.0], ["sloshing", "rigid"])
    cases.append(sweep_dask.RolloverCase("T3", 1.5, 22.0, 0.5, "rigid"))
    assert len(cases) == 5
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cl:
        with distributed.Client(cl) as client:
            rows = sweep_dask.rollover_sweep(cases, tanker, client)
    out = tmp_path / "rollover.csv"
    sweep_dask.write_rollover_csv(rows, str(out))
    with open(out) as f:
        got = list(csv.DictReader(f))
    assert list(got[0].keys()) == sweep_dask.ROLLOVER_COLUMNS
    assert [r["status"] for r in got] == ["ok"] * 4 + ["error"]
    assert "fill" in got[4]["message"] and "[0, 1]" in got[4]["message"]
    for r, c in zip(got[:4], cases):
        direct = json.loads(subprocess.run(
            [tanker, "rollover", "--tank", c.tank, "--fill", str(c.fill), "--speed", str(c.speed), "--frequency",
             str(c.frequency), "--liquid", c.liquid, "--steering-ratio", "20", "--json"],
            check=True, capture_output=True, text=True).stdout)
        for k in ["critical_steer", "threshold_g", "lift_time", "static_threshold_g", "dynamic_factor"]:
            assert float(r[k]) == pytest.approx(direct[k], rel=1e-12), k
        assert r["axle"] == "1" and r["rearward_amplification"] == ""  # one unit: no trailer
        assert 0 < float(r["dynamic_factor"]) and float(r["threshold_g"]) > 0
    by = {(float(r["frequency"]), r["liquid"]): float(r["threshold_g"]) for r in got[:4]}
    assert by[(0.5, "rigid")] > by[(0.5, "sloshing")]


def test_rollover_main_writes_the_table(tanker, tmp_path):
    """`sweep_dask.py rollover` end to end (threads cluster), with a range of frequencies."""
    out = tmp_path / "r.csv"
    rc = sweep_dask.main(["rollover", "--tanker", tanker, "--tanks", "T1", "--fills", "0.5", "--speeds", "20",
                          "--frequencies", "0.4:0.6:0.2", "--liquids", "rigid", "--workers", "2", "--threads",
                          "--out", str(out)])
    assert rc == 0
    with open(out) as f:
        got = list(csv.DictReader(f))
    assert [float(r["frequency"]) for r in got] == [0.4, 0.6]
    assert all(r["status"] == "ok" and r["tank"] == "T1" for r in got)
    assert sweep_dask.main(["rollover", "--tanker", str(tmp_path / "missing")]) == 2
