"""TankerSlosh.fmu's wheel-lift options in fmpy 0.3.32 (docs/model.md section 11, single unit,
Co-Simulation): a rigid unit on a slow a_y ramp in mode roll_plane with contact = unilateral lifts
where section 5's model (the default, bilateral) reaches |LTR| = 1, equals it before, keeps `valid`
through the lift, raises lift_height_1 and _2 past the two-inch line, rolls over and ends the
simulation on its side; the default run's wheel-lift outputs stay 0. Model Exchange takes
tyres = magic_formula with contact = bilateral (fmpy's CVode on the FMU's derivatives equals the
Co-Simulation run, the tyres saturate and `sliding` turns true on a road of friction 0.3) and
refuses contact = unilateral."""

import numpy as np
import pytest
from fmpy import simulate_fmu

RIGID = {
    "mode": 2,  # roll_plane
    "liquid": 2,  # rigid
    "vehicle.roll_stiffness": 1e8,
    "vehicle.roll_damping": 1e6,
    "fill": 0.6,
}
# a_y = 0.1 m/s^3 t, interpolated by fmpy at each 10 ms communication point.
RAMP = np.array([(0.0, 0.0), (200.0, 20.0)], dtype=[("time", np.float64), ("a_y", np.float64)])
OUT = [
    "lateral_acceleration", "load_transfer_ratio", "wheel_lift", "valid", "lift_height_1",
    "lift_height_2", "lift_height_3", "rolled_over", "sliding",
]


def run(fmu_path, **extra):
    return simulate_fmu(
        fmu_path, stop_time=120.0, output_interval=0.01, start_values={**RIGID, **extra},
        input=RAMP, output=OUT,
    )


def test_unilateral_ramp_lifts_where_bilateral_does_then_tips(fmu_path):
    b, u = run(fmu_path), run(fmu_path, contact=2)
    assert not np.any(b["lift_height_1"]) and not np.any(b["rolled_over"]) and not np.any(b["sliding"])
    ib, iu = int(np.argmax(b["wheel_lift"])), int(np.argmax(u["wheel_lift"]))
    assert b["wheel_lift"][ib] and u["wheel_lift"][iu] and abs(iu - ib) <= 1
    a_y = u["lateral_acceleration"][iu]
    assert 4.0 < a_y < 7.0, a_y
    # Before the lift the two models agree (LTR within 1e-6 of its peak, 1).
    n = min(ib, iu)
    assert np.max(np.abs(u["load_transfer_ratio"][:n] - b["load_transfer_ratio"][:n])) <= 1e-6
    assert np.all(u["lift_height_1"][:iu] == 0.0)
    # The lift keeps valid with unilateral contact; section 5's model leaves its validity there.
    assert u["valid"][iu] and not b["valid"][ib]
    assert abs(abs(u["load_transfer_ratio"][iu]) - 1.0) < 1e-12
    assert np.max(u["lift_height_1"]) > 0.0508
    assert np.array_equal(u["lift_height_1"], u["lift_height_2"]) and not np.any(u["lift_height_3"])
    assert u["rolled_over"][-1] and not u["valid"][-1]
    # The step to the unit's side returns fmi2Discard and asks to terminate: fmpy stops there.
    assert u["time"][-1] < 120.0 and b["time"][-1] == pytest.approx(120.0)


# Magic Formula tyres on a slippery road under a slow steer ramp, 0.005 rad/s road-wheel angle at
# 20 m/s (mode vehicle, bilateral contact): the lateral force saturates and an axle slides
# (tests/fmi2_model_exchange.rs magic_formula_slides_on_a_slippery_road_as_in_co_simulation). The
# ramp is a staircase held over each 10 ms (a step at each communication point): Co-Simulation
# holds its input over a step, and fmpy's CVode in Model Exchange would otherwise interpolate it
# inside the step (a 5 ms lag of the one against the other, 6e-4 of the sideslip's range); with the
# staircase both see the same input, fmpy's Model Exchange stopping at each step as an input event.
SLIPPERY = {"tyres": 2, "road_friction": 0.3, "fill": 0.6}
_ROWS = [(0.0, 0.0)]
for _k in range(1, 1401):
    # At t_k the value held since t_{k-1}, then (the same time: a step) the new one.
    _ROWS += [(0.01 * _k, 0.005 * 0.01 * (_k - 1)), (0.01 * _k, 0.005 * 0.01 * _k)]
STEER = np.array(_ROWS, dtype=[("time", np.float64), ("steer", np.float64)])
ME_OUT = ["sideslip", "yaw_rate", "roll_angle", "lateral_acceleration", "load_transfer_ratio",
          "lift_height_1", "sliding", "valid"]


def test_model_exchange_takes_magic_formula_tyres(fmu_path):
    """fmpy's CVode (relative tolerance 1e-10) on the Model Exchange derivatives against the
    Co-Simulation run (the FMU's own solver, tolerance 1e-8) over 14 s sampled every 10 ms: the
    states and outputs agree to 1e-5 of their range (measured at most 6.3e-7, sideslip; CVode's
    error dominates it: 6.0e-5 at relative tolerance 1e-8, 7.9e-6 at 1e-9; a 5% error would be
    5e-2); |a_y| saturates (within 1% from 10 s to 14 s while the steer grows by 40%) below
    the tyres' friction limit at the static loads (2.245 m/s^2) and above 90% of it; sliding
    turns true in both at the same sample within one and stays true; no wheel lifts."""
    common = dict(stop_time=14.0, output_interval=0.01, start_values=SLIPPERY, input=STEER,
                  output=ME_OUT)
    cs = simulate_fmu(fmu_path, **common)
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", relative_tolerance=1e-10, **common)
    # fmpy records each input event twice, before and after the step; Co-Simulation's outputs at
    # t_k are those of the input held over the step that ends there: the rows before the event.
    me = me[np.unique(me["time"], return_index=True)[1]]
    assert len(me) == len(cs) and me["time"][-1] == pytest.approx(14.0)
    for n in ["sideslip", "yaw_rate", "roll_angle", "lateral_acceleration", "load_transfer_ratio"]:
        rng = np.max(np.abs(cs[n]))
        assert rng > 0.0, n
        assert np.max(np.abs(me[n] - cs[n])) <= 1e-5 * rng, (n, np.max(np.abs(me[n] - cs[n])), rng)
    a_y = np.abs(me["lateral_acceleration"])
    a10 = a_y[np.argmin(np.abs(me["time"] - 10.0))]
    assert abs(a_y[-1] / a10 - 1.0) < 0.01, (a10, a_y[-1])
    assert 0.9 * 2.245 < a_y[-1] and np.max(a_y) < 2.245, (a_y[-1], np.max(a_y))
    assert np.max(np.abs(me["load_transfer_ratio"])) < 0.6
    assert not np.any(me["lift_height_1"]) and np.all(me["valid"])
    s_me, s_cs = me["sliding"].astype(bool), cs["sliding"].astype(bool)
    assert s_me[-1] and s_cs[-1] and not s_me[0]
    i_me, i_cs = int(np.argmax(s_me)), int(np.argmax(s_cs))
    assert abs(i_me - i_cs) <= 1 and np.all(s_me[i_me:]) and np.all(s_cs[i_cs:])


def test_model_exchange_refuses_unilateral_contact(fmu_path):
    with pytest.raises(Exception):
        simulate_fmu(fmu_path, fmi_type="ModelExchange", stop_time=1.0, start_values={"contact": 2})
    with pytest.raises(Exception):
        simulate_fmu(fmu_path, fmi_type="ModelExchange", stop_time=1.0,
                     start_values={"contact": 2, "tyres": 2})
    with pytest.raises(Exception):
        simulate_fmu(fmu_path, stop_time=1.0, start_values={"road_friction": 3.0})
