"""Model Exchange: the same TankerSlosh.fmu integrated by fmpy's own solvers (CVode, forward Euler)
against its Co-Simulation runs, which integrate the same equations with the FMU's internal
Runge-Kutta solver (docs/model_exchange.md). The independent facts: two different integrators of
one right-hand side agree to within their error tolerances, forward Euler converges at first
order (its error halves with the step, so the Richardson estimate bounds it), and the wheel-lift
event that CVode's root finder locates is the crossing abs(LTR) = 1 that bisection of Co-Simulation
steps (fmi2GetFMUstate / fmi2SetFMUstate) finds.
"""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu
from conftest import Slave

OUT = ["roll_angle", "pendulum_angle", "slosh_force", "load_transfer_ratio", "yaw_rate", "sideslip",
       "lateral_acceleration"]
DT = 0.01


HOLD = 2 * DT


def held(f, stop, dt=HOLD):
    """A piecewise-constant input table (value f(t_k) on [t_k, t_k+1)), as a Co-Simulation master
    holds an input over a step: both interfaces then see exactly the same input."""
    rows = []
    for k in range(int(round(stop / dt)) + 1):
        t = k * dt
        if k > 0:
            rows.append((t, f(t - dt)))
        rows.append((t, f(t)))
    return rows


CASES = {
    "steady_circle": ({"mode": 1, "fill": 0.8, "steering_ratio": 20.0, "steer": 0.05}, None),
    "serpentine": ({"mode": 1, "fill": 0.6, "steering_ratio": 20.0}, ("steer", lambda t: 0.1 * np.sin(0.4 * t))),
    "roll_plane": ({"mode": 2, "fill": 0.8, "a_y": 2.0}, None),
    "tank": ({"mode": 3, "fill": 0.8, "slosh_damping_ratio": 0.02}, ("a_y", lambda t: 0.2 * 9.81 * np.sin(2.0 * t))),
}


def inputs(case, stop):
    sig = CASES[case][1]
    if sig is None:
        return None
    return np.array(held(sig[1], stop), dtype=[("time", float), (sig[0], float)])


def between_events(case, r):
    """The rows of a Co-Simulation run at the output times that are no input event (the input
    changes every HOLD = 2 output intervals): there an output with direct feedthrough has one
    value (at an event, which side a run reports depends on the rounding of its time)."""
    if CASES[case][1] is None:
        return r
    k = np.round(r["time"] / DT).astype(int)
    return r[k % 2 == 1]


def at_cs_points(r, times):
    """The ME rows at the Co-Simulation output times."""
    i = np.searchsorted(r["time"], times - 1e-9, side="left")
    assert np.allclose(r["time"][i], times, rtol=0, atol=1e-9)
    return r[i]


def max_rel(a, b):
    """Largest difference of two runs of each output, relative to the output's largest magnitude."""
    out = {}
    for o in OUT:
        scale = np.max(np.abs(b[o]))
        if scale > 0:
            out[o] = np.max(np.abs(a[o] - b[o])) / scale
        else:
            assert np.all(a[o] == 0), o
    return out


def run(fmu_path, case, stop, **kw):
    return simulate_fmu(fmu_path, stop_time=stop, start_values=CASES[case][0], input=inputs(case, stop),
                        output=OUT, **kw)


def test_model_description_declares_model_exchange(fmu_path):
    md = read_model_description(fmu_path, validate=True)
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "TankerSlosh"
    assert md.modelExchange.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
    # The single unit's six states first, then the tractor-semitrailer's other 18; a pair of
    # wheel-lift indicators per axle group.
    assert md.numberOfEventIndicators == 10 and md.numberOfContinuousStates == 24
    states = ["sideslip", "yaw_rate", "roll_angle", "roll_rate", "pendulum_angle", "pendulum_rate",
              "articulation_rate", "roll_rate_1", "roll_rate_2", "unsprung_roll_rate_1", "unsprung_roll_rate_2",
              "unsprung_roll_rate_3", "pendulum_rate_2", "pendulum_rate_3", "pendulum_rate_4",
              "articulation_angle", "roll_angle_1", "roll_angle_2", "unsprung_roll_angle_1",
              "unsprung_roll_angle_2", "unsprung_roll_angle_3", "pendulum_angle_2", "pendulum_angle_3",
              "pendulum_angle_4"]
    assert [d.variable.name for d in md.derivatives] == [f"der({n})" for n in states]
    assert [d.variable.derivative.name for d in md.derivatives] == states


def test_fmpy_validate_has_no_findings(fmu_path):
    # What `fmpy validate` runs: the schema, the variables, ModelStructure (with Derivatives).
    assert validate_fmu(fmu_path) == []


# CVode at rtol 1e-9 against the internal solver at solver.tolerance 1e-8 (per step): the states
# agree to ~1e-6 of their range. Driven cases are compared between input events (see
# between_events).
CVODE_TOL = 2e-5


@pytest.mark.parametrize("case", list(CASES))
def test_cvode_matches_co_simulation(fmu_path, case):
    stop = 10.0
    cs = between_events(case, run(fmu_path, case, stop, output_interval=DT))
    me = run(fmu_path, case, stop, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-9,
             output_interval=DT)
    me = at_cs_points(me, cs["time"])
    d = max_rel(me, cs)
    assert d, case
    print(f"{case}: CVode vs CS, largest difference / range: " + ", ".join(f"{o} {e:.1e}" for o, e in d.items()))
    for o, e in d.items():
        assert e < CVODE_TOL, f"{case}: {o} differs by {e:.2e} of its range"
    moving = "pendulum_angle" if case == "tank" else "roll_angle"
    assert np.max(np.abs(cs[moving])) > 1e-3


@pytest.mark.parametrize("case", list(CASES))
def test_forward_euler_converges_to_co_simulation(fmu_path, case):
    """Euler at h and h/2: its global error is first order, so err(h/2) ~ err(h) / 2 and the
    distance to the Co-Simulation run is bounded by twice the distance between the two Euler runs."""
    stop, h = 3.0, 2e-4
    cs = between_events(case, run(fmu_path, case, stop, output_interval=DT))
    errs = []
    for step in (2 * h, h):
        eu = run(fmu_path, case, stop, fmi_type="ModelExchange", solver="Euler", step_size=step,
                 output_interval=step)
        eu = at_cs_points(eu, cs["time"])
        errs.append((eu, max_rel(eu, cs)))
    (coarse, e_coarse), (fine, e_fine) = errs
    between = max_rel(coarse, fine)
    print(f"{case}: Euler h = {h} vs CS, largest difference / range: " + ", ".join(f"{o} {e:.1e}" for o, e in e_fine.items()))
    for o in e_fine:
        assert e_fine[o] < 5e-3, f"{case}: {o}: Euler h = {h} differs by {e_fine[o]:.2e}"
        if e_coarse[o] < 1e-12:
            # An output that is an input (lateral_acceleration = a_y outside mode vehicle): equal to
            # the rounding of fmpy's input interpolation, for any step.
            assert e_fine[o] < 1e-12, o
            continue
        # First order: halving the step halves the error (to 20 %), and Richardson bounds it.
        assert 0.4 < e_fine[o] / e_coarse[o] < 0.6, f"{case}: {o}: {e_coarse[o]:.3e} -> {e_fine[o]:.3e}"
        assert e_fine[o] <= 1.2 * between[o], f"{case}: {o}: {e_fine[o]:.3e} vs Richardson {between[o]:.3e}"


def cs_wheel_lift_time(model, start, dt=0.01, tol=1e-10):
    """The time abs(LTR) reaches 1 in Co-Simulation: steps of dt to the first step that ends in wheel
    lift, then bisection of the step from the FMU state saved before it."""
    s = Slave(model, "bisect").start(**start)
    try:
        t = 0.0
        while True:
            before = s.fmu.getFMUstate()
            s.fmu.doStep(t, dt)
            if abs(s.get("load_transfer_ratio")) >= 1.0:
                break
            s.fmu.freeFMUstate(before)
            t += dt
            assert t < 60.0
        lo, hi = 0.0, dt
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            s.fmu.setFMUstate(before)
            s.fmu.doStep(t, mid)
            if abs(s.get("load_transfer_ratio")) >= 1.0:
                hi = mid
            else:
                lo = mid
        s.fmu.freeFMUstate(before)
        return t + hi
    finally:
        s.close()


def test_wheel_lift_event_time_agrees_with_co_simulation(fmu_path, model):
    start = {"steer": 0.1, "stop_on_wheel_lift": True}
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10, stop_time=60.0,
                      start_values=start, output=["load_transfer_ratio", "wheel_lift"])
    # stop_on_wheel_lift: terminateSimulation at the event, so the run ends there (fmpy records the
    # row before the event iteration, so wheel_lift reads false up to the end).
    t_me = me["time"][-1]
    assert t_me < 60.0 and not np.any(me["wheel_lift"])
    assert abs(me["load_transfer_ratio"][-1]) == pytest.approx(1.0, abs=1e-6)
    t_cs = cs_wheel_lift_time(model, {"steer": 0.1})
    assert abs(t_me - t_cs) < 1e-6, f"ME {t_me!r} s, CS {t_cs!r} s"
    print(f"wheel lift: ME {t_me:.9f} s, CS {t_cs:.9f} s, difference {abs(t_me - t_cs):.2e} s")


def test_wheel_lift_changes_only_at_events(fmu_path, model):
    """Without stop_on_wheel_lift the run goes on; wheel_lift switches at the event and stays
    true while abs(LTR) >= 1 (ME holds it between events)."""
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-9, stop_time=20.0,
                      start_values={"steer": 0.1}, output=["load_transfer_ratio", "wheel_lift"])
    lift = me["wheel_lift"].astype(bool)
    ltr = np.abs(me["load_transfer_ratio"])
    assert lift.any() and not lift[0]
    # Away from the event itself, the held value agrees with abs(LTR) >= 1.
    ok = np.abs(ltr - 1.0) > 1e-6
    assert np.array_equal(lift[ok], ltr[ok] >= 1.0)


def test_cvode_stops_the_tractor_semitrailer_at_the_pendulum_bound(fmu_path):
    """Model Exchange ends where Co-Simulation refuses to step on (docs/limits.md): at a 1.6 rad
    steer (issue 30's case, where the liquid once circled its tank) fmpy's CVode locates the zero of
    a pendulum-bound indicator and the event update's terminateSimulation ends the run there, with
    compartment 1 at pi/2 (Co-Simulation refuses the step 0.2948-0.2949 s with the balls exact in
    their angle and the tank's roll, docs/model.md section 8.2: tests/fmi2_model_exchange.rs)."""
    r = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8,
                     stop_time=2.0, output_interval=1e-3,
                     start_values={"vehicle": 2, "fill": 0.5, "steer": 1.6},
                     output=["pendulum_angle_1", "valid"])
    assert 0.2948 < r["time"][-1] <= 0.2949
    assert abs(r["pendulum_angle_1"]).max() == pytest.approx(np.pi / 2, abs=1e-6)
    assert not r["valid"][-1]
