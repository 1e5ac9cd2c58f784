"""The FMI Cross-Check layout (issue 14, item 5), built by scripts/cross_check.sh.

Rests on fmpy's own cross-check tools, independent of this project: every model directory passes
`fmpy.cross_check.validate_vendor_repo.validate_test_fmu`, and fmpy's cross-check run
(`fmpy.cross_check.cross_check.cross_check`, fmpy as the importer) simulates every Linux case and
finds it within the epsilon band of its reference, which for SteadyCircle and Serpentine is the
`tanker simulate` run of the physics core without the FMI layer. A control with a wrong reference
must fail, so the check can tell.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.cross_check import cross_check as xc
from fmpy.cross_check.validate_vendor_repo import validate_repo, validate_test_fmu

from conftest import ROOT

OUT = ROOT / "target" / "cross-check"
MODELS = ["SteadyCircle", "Serpentine", "SteerRamp"]


@pytest.fixture(scope="module")
def layout():
    subprocess.run(["bash", str(ROOT / "scripts" / "cross_check.sh")], check=True, cwd=ROOT)
    fmus = sorted(p.parent for p in (OUT / "fmus").glob("2.0/*/*/tanker-slosh/*/*/*.fmu"))
    return fmus


def simulate(options):
    """fmpy.cross_check's own simulate (python -m fmpy.cross_check --simulate), without validation."""
    from fmpy.util import read_csv

    inp = read_csv(options["input_filename"]) if "input_filename" in options else None
    return fmpy.simulate_fmu(filename=options["fmu_filename"], validate=False, step_size=options["step_size"],
                             stop_time=options["stop_time"], input=inp, output=options["output_variable_names"])


def run_cross_check(vendor, monkeypatch):
    """fmpy's cross-check of the Linux cases under vendor/fmus, results in vendor/results. The plot of
    each result (plotly and kaleido, not part of the check) is left out."""
    monkeypatch.setattr(xc, "plot_result", lambda *a, **k: None)
    skip = (lambda o: o["platform"] != "linux64") if sys.platform.startswith("linux") else (lambda o: True)
    xc.cross_check(fmus_dir=str(vendor / "fmus"), report=str(vendor / "report.html"),
                   result_dir=str(vendor / "results"), simulate=simulate, tool_name="FMPy",
                   tool_version=fmpy.__version__, skip=skip, readme=lambda: "fmpy.cross_check\n")
    return {p.parent.name: p.name for p in (vendor / "results").glob("2.0/*/linux64/FMPy/*/tanker-slosh/*/*/*")
            if p.name in ("passed", "failed", "rejected")}


def test_layout_has_every_case_and_fmpy_validates_each(layout):
    md = read_model_description(str(ROOT / "target" / "fmu" / "TankerSlosh.fmu"))
    interfaces = ["cs"] + (["me"] if md.modelExchange is not None else [])
    want = {(i, pl, m) for i in interfaces for pl in ("linux64", "win64") for m in MODELS}
    got = {(d.parents[3].name, d.parents[2].name, d.name) for d in layout}
    assert got == want
    for d in layout:
        m = d.name
        for f in (f"{m}.fmu", f"{m}_in.csv", f"{m}_ref.csv", f"{m}_ref.opt", "ReadMe.md", "LICENSE"):
            assert (d / f).is_file(), d / f
        assert validate_test_fmu(str(d)) == [], d
    # The whole vendor tree (FMUs only so far) has no problem either.
    count, results, problems = validate_repo(str(OUT))
    assert (count, results, problems) == (len(want), 0, [])


def test_fmpy_cross_check_passes_every_linux_case(layout, monkeypatch, tmp_path):
    vendor = tmp_path / "vendor"
    shutil.copytree(OUT / "fmus", vendor / "fmus")
    status = run_cross_check(vendor, monkeypatch)
    linux = {d.name for d in layout if d.parents[2].name == "linux64"}
    assert set(status) == linux and all(s == "passed" for s in status.values()), status
    # Closer than fmpy's band: the states roll_angle and yaw_rate of fmpy's result (written with 6
    # digits) equal the reference to 1e-5 of their largest magnitude. (The other outputs depend on
    # the input directly: fmpy samples them after each step, before it sets the next input, the
    # CLI with the next input; the band allows for that.)
    from fmpy.util import read_csv

    for out in (vendor / "results").glob("2.0/cs/linux64/FMPy/*/tanker-slosh/*/*/*_out.csv"):
        m = out.parent.name
        ref = read_csv(next(vendor.glob(f"fmus/2.0/cs/linux64/tanker-slosh/*/{m}/{m}_ref.csv")))
        res = read_csv(out)
        assert len(res) == len(ref) and abs(res["time"] - ref["time"]).max() < 1e-9, m
        for n in ("roll_angle", "yaw_rate"):
            scale = abs(ref[n]).max()
            assert abs(res[n] - ref[n]).max() <= 1e-5 * scale + 1e-12, (m, n, abs(res[n] - ref[n]).max(), scale)
    # fmpy's validation of the vendor repository with these results (each within the band of its
    # reference from StartTime to StopTime).
    # One result per Linux case: every interface (cs, and me once the FMU declares it) and model.
    n_linux = sum(1 for d in layout if d.parents[2].name == "linux64")
    count, results, problems = validate_repo(str(vendor))
    assert problems == [] and results == n_linux, (count, results, problems)


def test_a_wrong_reference_fails_the_cross_check(layout, monkeypatch, tmp_path):
    """The control: the Serpentine reference with roll_angle of the other sign must fail (fmpy's
    band is wide: 10 % of a signal's range plus 2 % of the run's time either side, and up to 10 % of
    the samples may lie outside, so a reference 1.3 times too large still passes)."""
    src = next(d for d in layout if d.name == "Serpentine" and d.parents[2].name == "linux64")
    vendor = tmp_path / "vendor"
    dst = vendor / src.relative_to(OUT)
    shutil.copytree(src, dst)
    ref = dst / "Serpentine_ref.csv"
    lines = ref.read_text().splitlines()
    head = lines[0].split(",")
    k = head.index('"roll_angle"')
    rows = [line.split(",") for line in lines[1:]]
    for r in rows:
        r[k] = repr(-float(r[k]))
    ref.write_text("\n".join([lines[0]] + [",".join(r) for r in rows]) + "\n")
    assert run_cross_check(vendor, monkeypatch) == {"Serpentine": "failed"}
