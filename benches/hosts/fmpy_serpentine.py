"""Timing of the benches' serpentine through fmpy.simulate_fmu (fmpy's Python master): steer
0.1 sin(0.4 t) rad as an input table (fmpy interpolates it at each communication point),
steering_ratio 20, fill 0.6, 1 ms communication steps, roll_angle and load_transfer_ratio
recorded. Prints the median wall time of simulate_fmu over the repeats.

    python fmpy_serpentine.py <TankerSlosh.fmu> <seconds> [repeats]
"""
import statistics
import sys
import time

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu


def main():
    fmu, seconds = sys.argv[1], float(sys.argv[2])
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    md = read_model_description(fmu)
    unzip = extract(fmu)
    t = np.arange(0.0, seconds + 0.05, 0.01)
    signal = np.array(list(zip(t, 0.1 * np.sin(0.4 * t))), dtype=[("time", np.float64), ("steer", np.float64)])
    walls, roll = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = simulate_fmu(
            unzip,
            model_description=md,
            start_values={"steering_ratio": 20.0, "fill": 0.6},
            input=signal,
            output=["roll_angle", "load_transfer_ratio"],
            stop_time=seconds,
            step_size=1e-3,
            output_interval=1e-3,
            fmi_type="CoSimulation",
        )
        walls.append(time.perf_counter() - t0)
        roll = res["roll_angle"][-1]
    med = statistics.median(walls)
    n = round(seconds / 1e-3)
    print(
        f"fmpy.simulate_fmu: {seconds:.0f} s serpentine at 1 ms: median {med:.3f} s wall ({repeats} runs), "
        f"real-time factor {seconds / med:.0f}x, {1e6 * med / n:.1f} us per step, final roll {roll:.9e}"
    )


if __name__ == "__main__":
    main()
