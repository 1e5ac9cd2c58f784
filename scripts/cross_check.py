"""Writes the FMI Cross-Check layout of TankerSlosh.fmu (the rules of modelica/fmi-cross-check,
FMI-CROSS-CHECK-RULES.md, 9.1.4-9.1.5):

    <out>/fmus/2.0/<cs|me>/<linux64|win64>/tanker-slosh/<version>/<Model>/
        <Model>.fmu  <Model>_in.csv  <Model>_ref.csv  <Model>_ref.opt  ReadMe.md  LICENSE

One directory per interface the model description declares (CoSimulation -> cs, ModelExchange ->
me) and per platform the archive has a binary for. Every model runs the FMU at its start values
(vehicle mode, fill 0.6, 20 m/s, steering ratio 1) and differs only by its inputs (_in.csv, all
three inputs a_y, steer, fill, as the rules ask). The references come from the project's own runs:
the `tanker simulate` command line (which runs the physics core directly, without the FMI layer) for
SteadyCircle and Serpentine, fmpy's simulate_fmu of the same FMU for SteerRamp (the CLI has no ramp).

    python scripts/cross_check.py --fmu target/fmu/TankerSlosh.fmu --tanker target/release/tanker \
        --version 0.1.0 --out target/cross-check
"""

import argparse
import csv
import math
import shutil
import subprocess
import tempfile
import zipfile
from pathlib import Path

# The interfaces: (directory, element of modelDescription.xml). A directory is written only when
# the model description has the element, so Model Exchange cases appear once <ModelExchange> exists.
INTERFACES = [("cs", "<CoSimulation"), ("me", "<ModelExchange")]
PLATFORMS = {"linux64": "binaries/linux64/TankerSlosh.so", "win64": "binaries/win64/TankerSlosh.dll"}
OUTPUTS = ["roll_angle", "lateral_acceleration", "yaw_rate", "load_transfer_ratio", "slosh_force"]

def step_of(stop):
    """The communication step of a run of `stop` s [s]: DefaultExperiment's stepSize 0.01 doubled
    until the run has at most 1000 steps. fmpy's simulate_fmu picks the same when it is given no
    output interval (as in its cross-check), so its run communicates at the reference's points."""
    step = 0.01
    while stop / step > 1000:
        step *= 2
    return step


FILL = 0.6  # the start value of the input fill

# name: (stop time [s], steer(t) [rad], what it shows, how the reference is made)
MODELS = {
    "SteadyCircle": (20.0, lambda t: 0.02, "a steady circle: constant steer 0.02 rad (a_y about 1.15 m/s2)",
                     ["--maneuver", "circle", "--steer", "0.02"]),
    "Serpentine": (30.0, lambda t: 0.02 * math.sin(0.4 * t), "a serpentine: steer 0.02 sin(0.4 t) rad",
                   ["--maneuver", "serpentine", "--steer", "0.02"]),
    "SteerRamp": (20.0, lambda t: 0.003 * t, "a steer ramp 0.003 rad/s from rest up to load transfer ratio "
                  "about 0.8 (the dynamic approach to the roll-plane threshold)", None),
}


def fmt(x):
    return repr(float(x))


def input_rows(stop, steer, model):
    """The _in.csv rows: linear segments are given by their ends, other signals on the step grid."""
    step = step_of(stop)
    if model in ("SteadyCircle", "SteerRamp"):
        times = [0.0, stop]
    else:
        n = int(round(stop / step))
        times = [k * step for k in range(n + 1)]
    return [(t, 0.0, steer(t), FILL) for t in times]


def write_csv(path, names, rows):
    with open(path, "w", newline="") as f:
        f.write(",".join(f'"{n}"' for n in names) + "\n")
        for r in rows:
            f.write(",".join(fmt(v) for v in r) + "\n")


def reference_cli(tanker, args, stop):
    step = step_of(stop)
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "run.csv"
        # The FMU's own defaults: the CLI's default steering ratio is 20 (a steering-wheel angle),
        # the FMU's is 1, so it is given here.
        subprocess.run([tanker, "simulate", "--mode", "vehicle", "--fill", str(FILL), "--steering-ratio", "1",
                        "--duration", str(stop), "--dt", repr(step), *args, "--out", str(out)], check=True)
        with open(out) as f:
            rows = list(csv.DictReader(f))
    # The CLI's time accumulates t += dt; the rows are the communication points k * dt.
    return [[k * step] + [float(r[n]) for n in OUTPUTS] for k, r in enumerate(rows)]


def reference_fmpy(fmu, in_csv, stop):
    from fmpy import simulate_fmu
    from fmpy.util import read_csv

    res = simulate_fmu(fmu, fmi_type="CoSimulation", output_interval=step_of(stop), stop_time=stop,
                       input=read_csv(in_csv), output=OUTPUTS)
    return [[r["time"]] + [float(r[n]) for n in OUTPUTS] for r in res]


README = """# {model}

TankerSlosh {version} (FMI 2.0 {iface_long}, {platform}): rollover physics of a partially filled tank
truck (Zheng et al. 2017), exported by the tanker-slosh project.

The run: {what}, {stop:g} s, at the FMU's start values (mode vehicle, fill {fill}, speed 20 m/s,
steering ratio 1, tank T3). `{model}_in.csv` gives all three inputs (`a_y`, ignored in mode vehicle;
`steer`; `fill`), linearly interpolated. `{model}_ref.csv` holds time and {n} outputs
({outputs}) every {step:g} s, computed by {ref_by}.

Settings (`{model}_ref.opt`): fixed communication step {step:g} s; the FMU integrates internally
(an adaptive embedded Runge-Kutta method) and needs no solver of the importer{me_note}. The FMU reads no resources.

Licence: MIT OR Apache-2.0 (see LICENSE).
"""

LICENSE = """tanker-slosh is licensed under either of the Apache License, Version 2.0
(https://www.apache.org/licenses/LICENSE-2.0) or the MIT license, at your option.

MIT License

Copyright (c) the tanker-slosh authors

Permission is hereby granted, free of charge, to any person obtaining a copy of this software and
associated documentation files (the "Software"), to deal in the Software without restriction,
including without limitation the rights to use, copy, modify, merge, publish, distribute,
sublicense, and/or sell copies of the Software, and to permit persons to whom the Software is
furnished to do so, subject to the following conditions:

The above copyright notice and this permission notice shall be included in all copies or
substantial portions of the Software.

THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED, INCLUDING BUT
NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND
NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM,
DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM, OUT
OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.
"""


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--fmu", required=True)
    p.add_argument("--tanker", required=True)
    p.add_argument("--version", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--interfaces", nargs="+", default=[i for i, _ in INTERFACES], choices=[i for i, _ in INTERFACES],
                   help="the interfaces to write (default: all; one the FMU does not declare is skipped)")
    a = p.parse_args()

    with zipfile.ZipFile(a.fmu) as z:
        names = set(z.namelist())
        md = z.read("modelDescription.xml").decode()
    interfaces = [i for i, element in INTERFACES if i in a.interfaces and element in md]
    platforms = [pl for pl, binary in PLATFORMS.items() if binary in names]
    for i, element in INTERFACES:
        if i in a.interfaces and i not in interfaces:
            print(f"cross_check: {i} cases skipped: modelDescription.xml has no {element}>")

    out = Path(a.out) / "fmus" / "2.0"
    shutil.rmtree(Path(a.out), ignore_errors=True)
    with tempfile.TemporaryDirectory() as scratch:
        data = {}
        for model, (stop, steer, what, cli) in MODELS.items():
            in_csv = Path(scratch) / f"{model}_in.csv"
            write_csv(in_csv, ["time", "a_y", "steer", "fill"], input_rows(stop, steer, model))
            ref = reference_cli(a.tanker, cli, stop) if cli else reference_fmpy(a.fmu, str(in_csv), stop)
            ref_by = "`tanker simulate " + " ".join(cli) + "` (the physics core without the FMI layer)" if cli \
                else "fmpy's simulate_fmu of this FMU (Co-Simulation) with this input file"
            data[model] = (in_csv, ref, stop, what, ref_by)
        for iface in interfaces:
            for platform in platforms:
                for model, (in_csv, ref, stop, what, ref_by) in data.items():
                    d = out / iface / platform / "tanker-slosh" / a.version / model
                    d.mkdir(parents=True)
                    shutil.copyfile(a.fmu, d / f"{model}.fmu")
                    shutil.copyfile(in_csv, d / f"{model}_in.csv")
                    write_csv(d / f"{model}_ref.csv", ["time", *OUTPUTS], ref)
                    (d / f"{model}_ref.opt").write_text(
                        f"StartTime, 0.0\nStopTime, {stop}\nStepSize, {step_of(stop)}\nRelTol, 1e-06\n")
                    (d / "ReadMe.md").write_text(README.format(
                        model=model, version=a.version, platform=platform, what=what, stop=stop, fill=FILL,
                        n=len(OUTPUTS), outputs=", ".join(OUTPUTS), step=step_of(stop), ref_by=ref_by,
                        iface_long={"cs": "Co-Simulation", "me": "Model Exchange"}[iface],
                        me_note=" (Model Exchange: any solver of the importer, at most this step)" if iface == "me" else ""))
                    (d / "LICENSE").write_text(LICENSE)
                    print(f"cross_check: wrote {d}")


if __name__ == "__main__":
    main()
