"""The README's Python example runs as written against the built FMU."""

import math
import os
import re

from conftest import ROOT


def test_readme_python_example_runs(fmu_path):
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
    assert math.isfinite(r["roll_angle"][-1]) and 0.0 < r["roll_angle"][-1] < 0.1
