"""The README's Python example runs as written against the built FMU, and its numbers equal the
`tanker simulate` run of the same case (the core as the command line drives it) to 1e-9."""

import csv
import os
import re
import subprocess

import numpy as np

from conftest import ROOT


def test_readme_python_example_runs(fmu_path, tanker, tmp_path):
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "README has no python example"
    code = blocks[0].replace('"target/fmu/TankerSlosh.fmu"', repr(fmu_path))
    scope = {}
    cwd = os.getcwd()
    try:
        os.chdir(ROOT)
        exec(compile(code, "README.md", "exec"), scope)
    finally:
        os.chdir(cwd)
    r = scope["r"]
    assert len(r["time"]) == 6001 and r["time"][-1] == 60.0
    # The same case through the command line: T3 (the FMU's default tank), volume fill 0.8, steer 0.1
    # held from t = 0, steering ratio 20, modal pendulum source, 0.01 s steps for 60 s.
    out = tmp_path / "readme.csv"
    subprocess.run(
        [tanker, "simulate", "--mode", "vehicle", "--tank", "T3", "--fill", "0.8", "--maneuver", "circle",
         "--steer", "0.1", "--steering-ratio", "20", "--source", "modal", "--duration", "60", "--dt", "0.01",
         "--out", str(out)],
        check=True,
    )
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 6001
    for name in ["roll_angle", "load_transfer_ratio", "pendulum_angle", "yaw_rate"]:
        want = np.array([float(x[name]) for x in rows])
        got = np.asarray(r[name], dtype=float)
        err = np.abs(got - want)
        # 1e-9 of the channel's largest value (the roll and LTR start at 0).
        assert np.all(err <= 1e-9 * np.max(np.abs(want))), (name, err.max())
    assert 0.0 < r["roll_angle"][-1] < 0.1
