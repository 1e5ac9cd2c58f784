"""docs/importing.md's Python example runs as written against the built FMU, and its results show two
documented facts of the model description, not values of an earlier run: mode vehicle ignores the
input a_y (the same run with a_y = 0 gives the same roll, bit for bit), and in mode roll_plane the
output lateral_acceleration is the input a_y (fmpy samples the outputs after each step, before it
sets the next input, so the output at t is a_y at t - step)."""

import os
import re

import numpy as np
from fmpy import simulate_fmu

from conftest import ROOT


def test_importing_doc_python_example_runs(fmu_path):
    text = (ROOT / "docs" / "importing.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/importing.md has no python example"
    code = blocks[0].replace('"target/fmu/TankerSlosh.fmu"', repr(fmu_path))
    scope = {}
    cwd = os.getcwd()
    try:
        os.chdir(ROOT)
        exec(compile(code, "docs/importing.md", "exec"), scope)
    finally:
        os.chdir(cwd)
    vehicle, roll_plane, inputs = scope["vehicle"], scope["roll_plane"], scope["inputs"]
    assert len(vehicle) == len(roll_plane) == 1001 and vehicle["time"][-1] == 10.0
    assert abs(vehicle["roll_angle"]).max() > 1e-3

    no_a_y = inputs.copy()
    no_a_y["a_y"] = 0.0
    again = simulate_fmu(fmu_path, stop_time=10, output_interval=0.01, input=no_a_y)
    assert np.array_equal(again["roll_angle"], vehicle["roll_angle"])

    t = roll_plane["time"]
    held = np.interp(np.maximum(t - 0.01, 0.0), inputs["time"], inputs["a_y"])
    assert np.allclose(roll_plane["lateral_acceleration"], held, rtol=1e-12, atol=1e-12)
