#!/usr/bin/env python3
"""Parameter sweep of the TankerSlosh FMU on a dask.distributed cluster.

Every case (tank x fill x speed x steer amplitude) runs the FMU (FMI 2.0 Co-Simulation) with fmpy in
vehicle mode through a serpentine (steer = A sin(0.4 t), the paper's eq 46) or a steady circle
(steer = A), and the sweep writes one CSV row per case with the peak |roll_angle|, the peak
|load_transfer_ratio| and whether a wheel lifted (wheel_lift, |LTR| >= 1) at any output point.

Fills are liquid VOLUME fractions (what the FMU's `fill` input takes). Tanks are the paper's T1-T5
(equal cross-section 2.4 m^2, a/b = 1 ... 2), passed as `tank_half_width` / `tank_half_height`.

By default the sweep starts a LocalCluster on this machine; `--scheduler ADDRESS` connects to a
running scheduler instead (e.g. `tcp://10.0.0.5:8786`, started with `dask scheduler` and
`dask worker ADDRESS` on the other machines). The FMU file is sent to the workers with the tasks
(scattered once), so the workers need fmpy but not a shared filesystem.

Example:
    python scripts/sweep_dask.py --tanks T1,T3,T5 --fills 0.3,0.5,0.7,0.9 --speeds 15,20,25 \
        --steers 0.05,0.1,0.2 --steering-ratio 20 --out target/sweep.csv

Dynamic rollover thresholds (docs/model.md section 9) on the same cluster: `sweep_dask.py rollover`
runs `tanker rollover --json` once per case (tank x fill x speed x steer frequency x cargo), with
the tanker binary scattered to the workers like the FMU, and writes one CSV row per case with the
fields of `tanker rollover` (critical_steer, threshold_g, axle, lift_time, static_threshold_g,
dynamic_factor, rearward_amplification, ...):
    python scripts/sweep_dask.py rollover --tanks T1,T3,T5 --fills 0.1:0.9:0.1 \
        --frequencies 0.1:1.5:0.1 --liquids sloshing,rigid --speeds 20 --out target/rollover.csv
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import itertools
import json
import math
import os
import stat
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, asdict

TANK_ASPECT = {"T1": 1.0, "T2": 1.25, "T3": 1.5, "T4": 1.75, "T5": 2.0}
TANK_AREA = 2.4  # m^2, the paper's Table 1 (docs/model.md section 2)
SERPENTINE_OMEGA = 0.4  # rad/s (eq 46)
DEFAULT_FMU = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "target", "fmu", "TankerSlosh.fmu")
DEFAULT_TANKER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "target", "release", "tanker")

COLUMNS = [
    "tank", "tank_half_width", "tank_half_height", "fill", "speed", "steer", "steering_ratio", "maneuver",
    "duration", "step", "peak_roll", "peak_ltr", "wheel_lift", "status", "message", "seconds",
]


def tank_dimensions(name: str) -> tuple[float, float]:
    """(a, b) of a paper tank: a = sqrt(A z / pi), b = a / z."""
    try:
        z = TANK_ASPECT[name.upper()]
    except KeyError:
        raise ValueError(f"unknown tank {name!r} (expected T1..T5)") from None
    a = math.sqrt(TANK_AREA * z / math.pi)
    return a, a / z


@dataclass(frozen=True)
class Case:
    tank: str
    fill: float
    speed: float
    steer: float
    steering_ratio: float
    maneuver: str
    duration: float
    step: float


def cases(tanks, fills, speeds, steers, steering_ratio, maneuver, duration, step) -> list[Case]:
    """The full factorial sweep, in a deterministic order."""
    return [
        Case(t, f, v, s, steering_ratio, maneuver, duration, step)
        for t, f, v, s in itertools.product(tanks, fills, speeds, steers)
    ]


_EXTRACTED: dict[str, str] = {}
_EXTRACT_LOCK = threading.Lock()


def _unzipped(fmu_bytes: bytes) -> str:
    """Extracts the FMU once per worker process (keyed by its hash, thread-safe: a worker may run
    several tasks in threads) and returns the directory."""
    key = hashlib.sha256(fmu_bytes).hexdigest()
    with _EXTRACT_LOCK:
        if key not in _EXTRACTED:
            from fmpy import extract

            d = tempfile.mkdtemp(prefix=f"tankerslosh-fmu-{key[:12]}-")
            path = os.path.join(d, "TankerSlosh.fmu")
            with open(path, "wb") as f:
                f.write(fmu_bytes)
            _EXTRACTED[key] = extract(path, unzipdir=os.path.join(d, "fmu"))
    return _EXTRACTED[key]


def run_case(case: Case, fmu_bytes: bytes) -> dict:
    """Simulates one case with fmpy and returns its CSV row (errors are reported, not raised)."""
    import numpy as np
    from fmpy import simulate_fmu

    t0 = time.perf_counter()
    a, b = tank_dimensions(case.tank)
    row = {**asdict(case), "tank_half_width": a, "tank_half_height": b}
    try:
        n = int(round(case.duration / case.step))
        t = np.linspace(0.0, n * case.step, n + 1)
        if case.maneuver == "serpentine":
            steer = case.steer * np.sin(SERPENTINE_OMEGA * t)
        elif case.maneuver == "circle":
            steer = np.full_like(t, case.steer)
        else:
            raise ValueError(f"unknown maneuver {case.maneuver!r} (expected serpentine or circle)")
        cols = [("time", np.float64), ("steer", np.float64), ("fill", np.float64), ("a_y", np.float64)]
        signals = np.zeros(len(t), dtype=cols)  # a_y (unused in vehicle mode) stays 0
        signals["time"], signals["steer"], signals["fill"] = t, steer, case.fill
        res = simulate_fmu(
            _unzipped(fmu_bytes),
            start_time=0.0,
            stop_time=n * case.step,
            output_interval=case.step,
            start_values={
                "speed": case.speed,
                "steering_ratio": case.steering_ratio,
                "tank_half_width": a,
                "tank_half_height": b,
                "fill": case.fill,
            },
            input=signals,
            output=["roll_angle", "load_transfer_ratio", "wheel_lift"],
        )
        roll = np.asarray(res["roll_angle"], dtype=float)
        ltr = np.asarray(res["load_transfer_ratio"], dtype=float)
        lift = np.asarray(res["wheel_lift"]).astype(bool)
        row.update(
            peak_roll=float(np.max(np.abs(roll))),
            peak_ltr=float(np.max(np.abs(ltr))),
            wheel_lift=int(bool(lift.any())),
            status="ok",
            message="",
        )
    except Exception as e:  # one bad case must not sink the sweep: it is reported in its row
        row.update(peak_roll=float("nan"), peak_ltr=float("nan"), wheel_lift="", status="error", message=str(e))
    row["seconds"] = time.perf_counter() - t0
    return row


def sweep(case_list: list[Case], fmu_path: str, client) -> list[dict]:
    """Runs every case on the cluster behind `client`; rows in the order of `case_list`."""
    with open(fmu_path, "rb") as f:
        fmu_bytes = f.read()
    blob = client.scatter(fmu_bytes, broadcast=True)
    futures = client.map(run_case, case_list, fmu_bytes=blob, pure=False)
    return client.gather(futures)


def write_csv(rows: list[dict], path: str) -> None:
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in COLUMNS})


def _floats(s: str) -> list[float]:
    return [float(x) for x in s.split(",") if x.strip()]


# ---------------------------------------------------------------------------- rollover sweep

ROLLOVER_COLUMNS = [
    "vehicle", "maneuver", "tank", "fill", "speed", "frequency", "liquid", "steering_ratio", "slosh_frequency",
    "extrapolated", "critical_steer", "road_wheel_angle", "threshold_g", "axle", "lift_time", "static_threshold_g",
    "static_steer", "dynamic_factor", "rearward_amplification", "runs", "status", "message", "seconds",
]
MANEUVERS = ["ramp-steer", "step-steer", "lane-change", "double-lane-change", "fishhook"]
LIQUIDS = ["sloshing", "rigid"]


@dataclass(frozen=True)
class RolloverCase:
    tank: str
    fill: float
    speed: float
    frequency: float
    liquid: str
    maneuver: str = "lane-change"
    steering_ratio: float = 20.0
    vehicle: str = "single-unit"


def rollover_cases(tanks, fills, speeds, frequencies, liquids, maneuver="lane-change", steering_ratio=20.0,
                   vehicle="single-unit") -> list[RolloverCase]:
    """The full factorial, tank-major, then fill, speed, frequency, cargo (the order of `tanker rollover`)."""
    for t in tanks:
        tank_dimensions(t)
    for liquid in liquids:
        if liquid not in LIQUIDS:
            raise ValueError(f"unknown liquid {liquid!r} (expected sloshing or rigid)")
    if maneuver not in MANEUVERS:
        raise ValueError(f"unknown maneuver {maneuver!r} (expected {', '.join(MANEUVERS)})")
    return [
        RolloverCase(t, f, v, fr, liq, maneuver, steering_ratio, vehicle)
        for t, f, v, fr, liq in itertools.product(tanks, fills, speeds, frequencies, liquids)
    ]


_BINARIES: dict[str, str] = {}


def _binary(tanker_bytes: bytes) -> str:
    """Writes the tanker binary once per worker process (keyed by its hash) and returns its path."""
    key = hashlib.sha256(tanker_bytes).hexdigest()
    with _EXTRACT_LOCK:
        if key not in _BINARIES:
            d = tempfile.mkdtemp(prefix=f"tankerslosh-bin-{key[:12]}-")
            path = os.path.join(d, "tanker")
            with open(path, "wb") as f:
                f.write(tanker_bytes)
            os.chmod(path, stat.S_IRWXU)
            _BINARIES[key] = path
    return _BINARIES[key]


def run_rollover_case(case: RolloverCase, tanker_bytes: bytes) -> dict:
    """One dynamic threshold by `tanker rollover --json`; its CSV row (errors are reported, not raised)."""
    t0 = time.perf_counter()
    row = {k: v for k, v in asdict(case).items()}
    args = [
        _binary(tanker_bytes), "rollover", "--vehicle", case.vehicle, "--maneuver", case.maneuver,
        "--tank", case.tank, "--fill", repr(case.fill), "--speed", repr(case.speed), "--frequency",
        repr(case.frequency), "--liquid", case.liquid, "--steering-ratio", repr(case.steering_ratio), "--json",
    ]
    try:
        out = subprocess.run(args, capture_output=True, text=True, timeout=600)
        if out.returncode != 0:
            raise RuntimeError(out.stderr.strip().removeprefix("tanker: ") or f"exit status {out.returncode}")
        got = json.loads(out.stdout)
        row.update({k: got.get(k) for k in ROLLOVER_COLUMNS if k in got})
        row.update(status="ok", message="")
    except Exception as e:  # one bad case must not sink the sweep: it is reported in its row
        row.update(status="error", message=str(e))
    row["seconds"] = time.perf_counter() - t0
    return row


def rollover_sweep(case_list: list[RolloverCase], tanker_path: str, client) -> list[dict]:
    """Runs every rollover case on the cluster behind `client`; rows in the order of `case_list`."""
    with open(tanker_path, "rb") as f:
        tanker_bytes = f.read()
    blob = client.scatter(tanker_bytes, broadcast=True)
    futures = client.map(run_rollover_case, case_list, tanker_bytes=blob, pure=False)
    return client.gather(futures)


def write_rollover_csv(rows: list[dict], path: str) -> None:
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=ROLLOVER_COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in ROLLOVER_COLUMNS})


def values(s: str) -> list[float]:
    """A list `a,b,c` or an inclusive range `start:stop:step` (as `tanker rollover` reads them)."""
    if ":" in s:
        parts = s.split(":")
        if len(parts) != 3:
            raise ValueError(f"a range is start:stop:step, got {s!r}")
        a, b, h = (float(p) for p in parts)
        if not (h > 0 and b >= a):
            raise ValueError(f"range {s!r} needs start <= stop and step > 0")
        n = int(math.floor((b - a) / h + 1e-9))
        return [round(a + i * h, 12) for i in range(n + 1)]
    return _floats(s)


def _client(args):
    """A client of the scheduler at --scheduler, or of a new LocalCluster (and that cluster)."""
    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        return Client(args.scheduler), None
    # Worker processes talk over loopback only; threads use the in-process transport.
    local = {} if args.threads else {"host": "127.0.0.1"}
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=not args.threads,
                           dashboard_address=None, **local)
    return Client(cluster), cluster


def rollover_main(argv) -> int:
    p = argparse.ArgumentParser(prog="sweep_dask.py rollover",
                                description="Dynamic rollover thresholds (tanker rollover) on a dask cluster.")
    p.add_argument("--tanker", default=DEFAULT_TANKER, help="path of the tanker binary (default: target/release/tanker)")
    p.add_argument("--vehicle", default="single-unit", help="single-unit | tractor-semitrailer")
    p.add_argument("--maneuver", default="lane-change", choices=MANEUVERS)
    p.add_argument("--tanks", default="T3", help="comma-separated paper tanks")
    p.add_argument("--fills", default="0.2,0.5,0.8", help="volume fractions: list or start:stop:step")
    p.add_argument("--speeds", default="20", help="speeds [m/s]: list or start:stop:step")
    p.add_argument("--frequencies", default="0.1:1.5:0.1", help="steer frequencies [Hz]: list or start:stop:step")
    p.add_argument("--liquids", default="sloshing,rigid", help="comma-separated: sloshing, rigid")
    p.add_argument("--steering-ratio", type=float, default=20.0, help="road-wheel angle = steer / ratio (paper: 20)")
    p.add_argument("--out", default="rollover.csv", help="output CSV")
    p.add_argument("--scheduler", default=None, help="address of a running dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: one per core)")
    p.add_argument("--threads", action="store_true", help="LocalCluster with threads instead of processes")
    args = p.parse_args(argv)
    if not os.path.isfile(args.tanker):
        print(f"sweep_dask: no tanker binary at {args.tanker} (cargo build --release --bin tanker)", file=sys.stderr)
        return 2
    try:
        tanks = [t.strip().upper() for t in args.tanks.split(",") if t.strip()]
        liquids = [x.strip() for x in args.liquids.split(",") if x.strip()]
        case_list = rollover_cases(tanks, values(args.fills), values(args.speeds), values(args.frequencies), liquids,
                                   args.maneuver, args.steering_ratio, args.vehicle)
    except ValueError as e:
        print(f"sweep_dask: {e}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    client, cluster = _client(args)
    try:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import sweep_dask as module

        client.upload_file(os.path.abspath(__file__))
        rows = module.rollover_sweep([module.RolloverCase(**asdict(c)) for c in case_list], args.tanker, client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    write_rollover_csv(rows, args.out)
    failed = [r for r in rows if r["status"] != "ok"]
    print(f"{len(rows)} rollover cases ({len(failed)} failed) in {time.perf_counter() - t0:.1f} s -> {args.out}")
    for r in failed[:5]:
        print(f"  failed: {r['tank']} fill {r['fill']} speed {r['speed']} f {r['frequency']} {r['liquid']}: "
              f"{r['message']}", file=sys.stderr)
    return 1 if failed else 0


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] == "rollover":
        return rollover_main(argv[1:])
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu", default=DEFAULT_FMU, help="path of TankerSlosh.fmu (default: target/fmu/TankerSlosh.fmu)")
    p.add_argument("--tanks", default="T1,T2,T3,T4,T5", help="comma-separated paper tanks")
    p.add_argument("--fills", default="0.3,0.5,0.7,0.9", help="comma-separated liquid volume fractions")
    p.add_argument("--speeds", default="20", help="comma-separated speeds [m/s]")
    p.add_argument("--steers", default="0.1", help="comma-separated steer amplitudes [rad] (input steer)")
    p.add_argument("--steering-ratio", type=float, default=20.0, help="road-wheel angle = steer / ratio (paper: 20)")
    p.add_argument("--maneuver", choices=["serpentine", "circle"], default="serpentine")
    p.add_argument("--duration", type=float, default=60.0, help="simulated time per case [s]")
    p.add_argument("--step", type=float, default=0.01, help="communication step [s]")
    p.add_argument("--out", default="sweep.csv", help="output CSV")
    p.add_argument("--scheduler", default=None, help="address of a running dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: one per core)")
    p.add_argument("--threads", action="store_true", help="LocalCluster with threads instead of processes")
    args = p.parse_args(argv)

    if not os.path.isfile(args.fmu):
        print(f"sweep_dask: no FMU at {args.fmu} (build it with scripts/build_fmu.sh)", file=sys.stderr)
        return 2
    tanks = [t.strip().upper() for t in args.tanks.split(",") if t.strip()]
    for t in tanks:
        tank_dimensions(t)
    case_list = cases(tanks, _floats(args.fills), _floats(args.speeds), _floats(args.steers), args.steering_ratio,
                      args.maneuver, args.duration, args.step)

    from dask.distributed import Client, LocalCluster

    t0 = time.perf_counter()
    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        # Worker processes talk over loopback only; threads use the in-process transport.
        local = {} if args.threads else {"host": "127.0.0.1"}
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=not args.threads,
                               dashboard_address=None, **local)
        client = Client(cluster)
    try:
        # Run the module's own functions (pickled by reference, not by value from __main__) and ship
        # this file to the workers so they can import it, wherever they run.
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import sweep_dask as module

        client.upload_file(os.path.abspath(__file__))
        rows = module.sweep([module.Case(**asdict(c)) for c in case_list], args.fmu, client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    write_csv(rows, args.out)
    failed = [r for r in rows if r["status"] != "ok"]
    print(f"{len(rows)} cases ({len(failed)} failed) in {time.perf_counter() - t0:.1f} s -> {args.out}")
    for r in failed[:5]:
        print(f"  failed: {r['tank']} fill {r['fill']} speed {r['speed']} steer {r['steer']}: {r['message']}",
              file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
