"""The AdmittanceController FMU's outputs after initialization are a
controller state, the values of the cycle at the start time computed from
the start inputs, in FMPy's results of both FMI versions: the row at t = 0
equals the row after the first cycle (the inputs held), and is not the
"all zeros" of an FMU that waits for its first step."""

import math

import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import fmu_path

START = {
    "psi_c": math.radians(-4.0),
    "theta_c": math.radians(1.5),
    "Mz_c": 3.0,
    "Fx_c": -1.25,
    "q2_c": 0.79,
    "wrench_cutoff_Mz": 2.0,
    "ee_mass": 1.5,
    "ee_com_z": 0.06,
}


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
def test_row_at_t0_is_the_first_cycle(standard):
    path = str(fmu_path(standard, "AdmittanceController"))
    md = read_model_description(path)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert len(outputs) > 40
    result = simulate_fmu(
        path,
        stop_time=0.05,
        output_interval=0.01,
        start_values=START,
        output=outputs,
    )
    assert result["time"][0] == 0.0 and abs(result["time"][1] - 0.01) < 1e-12
    first, second = result[0], result[1]
    for name in outputs:
        assert first[name] == second[name], f"{standard}: {name} at t = 0 is {first[name]!r}, after the first cycle {second[name]!r}"
    # A real state: the reference pose, Omega of the measured pose, PD+G.
    assert first["z_a"] == 0.75
    assert first["minOmega_c"] > 2.0 and first["minOmega_c"] != first["minOmega_a"]
    assert all(first[f"q{i}_a"] > 0.5 for i in range(1, 5))
    assert first["tau2"] != 0.0 and first["u2"] != 0.0
    assert first["cycles"] == 1
    # The plate's weight was removed at the measured (rotated) pose.
    assert first["Fz_cond"] == pytest.approx(-1.5 * 9.81, rel=1e-12)
