"""Container FMUs made by FMPy, through `harness run` and through FMPy.

FMPy 0.3.32 builds a container FMU with ``fmpy.container_fmu.cli.create_container_fmu``
(the older ``fmpy.fmucontainer.create_fmu_container`` is gone): the nested
FMUs go to ``resources/``, a ``container.json`` describes the connections
and the variable mappings, and FMPy's prebuilt ``container_fmu`` binary (in
the wheel for x86_64-linux, x86_64/aarch64-darwin and x86_64-windows; no
compiler step) runs them with its own fixed internal step. Here the nested
FMUs are the project's C test FMUs, FMI 2 and FMI 3 mixed, in an FMI 2.0 and
an FMI 3.0 container.

Both tools load the same container binary, which calls the same nested
binaries over the same communication points, so the results must agree to
the last bits (1e-12 absolute, as in test_harness_fmpy.py, for the time grid
each tool computes); the source's output is also checked against its
closed form, so agreement is not that of two empty runs.
"""
import subprocess
import zipfile

import attrs
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.container_fmu.cli import create_container_fmu
from fmpy.container_fmu.config import Component, Configuration, Connection
from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable

from test_harness_fmpy import built, harness_bin  # noqa: F401 (fixtures)

INTERNAL_STEP = 0.01


def component(fmus, instance, model):
    path = fmus / f"{model}.fmu"
    md = read_model_description(path)
    return Component(name=instance, filename=path, modelDescription=md), {v.name: v for v in md.modelVariables}


def connector(v):
    # FMPy 0.3.32's write_configuration maps an FMI 2 "Real" to "Float64" for
    # the container's variables but writes the connections' type as it is,
    # and its own container binary then refuses the configuration ("unknown
    # variant `Real`, expected one of `Float32`, `Float64`, ..."): the start
    # connector is passed with its FMI 3 type name.
    return attrs.evolve(v, type="Float64") if v.type == "Real" else v


def container(fmus, tmp_path, fmi_version):
    """src (CSource2) -> ft -> integrator (FMI 2), or src -> ft (FMI 3) and a
    Dahlquist FMU beside them (FMI 3): the container's amplitude and x0 are
    mapped to the nested FMUs' parameters."""
    real = "Real" if fmi_version == "2.0" else "Float64"
    src, sv = component(fmus, "src", "CSource2")

    def var(name, causality, **kw):
        variability = "fixed" if causality == "parameter" else "continuous"
        return ModelVariable(type=real, name=name, causality=causality, variability=variability, **kw)

    amplitude = var("amplitude", "parameter", start="1", initial="exact")
    y = var("y", "output", initial="calculated")
    out = var("out", "output", initial="calculated")
    mappings = {amplitude: [(src, sv["amplitude"])], y: [(src, sv["y"])]}
    if fmi_version == "2.0":
        ft, fv = component(fmus, "ft", "CFeedthrough2")
        integ, iv = component(fmus, "integrator", "CIntegrator2")
        x0 = var("x0", "parameter", start="1", initial="exact")
        x = var("x", "output", initial="calculated")
        comps = [src, ft, integ]
        connections = [
            Connection(src, [connector(sv["y"])], ft, [fv["real_in"]]),
            Connection(ft, [connector(fv["real_out"])], integ, [iv["u"]]),
        ]
        mappings.update({out: [(ft, fv["real_out"])], x0: [(integ, iv["x0"])], x: [(integ, iv["x"])]})
        variables = [amplitude, x0, y, out, x]
    else:
        ft, fv = component(fmus, "ft", "CFeedthrough3")
        dq, dv = component(fmus, "dq", "CDahlquist3")
        x = var("x", "output", initial="calculated")
        comps = [src, ft, dq]
        connections = [Connection(src, [connector(sv["y"])], ft, [fv["float64_in"]])]
        mappings.update({out: [(ft, fv["float64_out"])], x: [(dq, dv["x"])]})
        variables = [amplitude, y, out, x]
    md = ModelDescription(
        fmiVersion=fmi_version,
        modelName=f"Chain{fmi_version[0]}",
        instantiationToken="{c0ffee0%s-c0a7-4000-8000-00000000000a}" % fmi_version[0],
        defaultExperiment=DefaultExperiment(stopTime="1", stepSize=str(INTERNAL_STEP)),
        coSimulation=CoSimulation(fixedInternalStepSize=INTERNAL_STEP),
        modelVariables=[ModelVariable(type=real, name="time", causality="independent", variability="continuous")] + variables,
    )
    # The container binary finds a variable's mapping by its value reference
    # (its place in modelVariables, time being 0) while write_configuration
    # writes the mappings in the dict's order: the two orders must agree, or
    # each container variable silently reaches another nested variable.
    ordered = {v: mappings[v] for v in variables}
    config = Configuration(parallelDoStep=False, modelDescription=md, components=comps, connections=connections, variableMappings=ordered)
    work = tmp_path / f"container{fmi_version[0]}"
    work.mkdir()
    fmu = tmp_path / f"Chain{fmi_version[0]}.fmu"
    create_container_fmu(config, work, fmu)
    return fmu


@pytest.mark.parametrize("fmi_version", ["2.0", "3.0"])
@pytest.mark.parametrize("step", [INTERNAL_STEP, 5 * INTERNAL_STEP])
def test_fmpy_container_fmu_runs_the_same_in_harness_and_fmpy(built, harness_bin, tmp_path, fmi_version, step):
    fmu = container(built, tmp_path, fmi_version)
    start = {"amplitude": 2.0}
    if fmi_version == "2.0":
        start["x0"] = 0.5
    stop = 1.0
    ref = simulate_fmu(str(fmu), stop_time=stop, output_interval=step, start_values=start)
    out = tmp_path / "harness.csv"
    sets = [a for k, v in start.items() for a in ("--set", f"{k}={v}")]
    proc = subprocess.run(
        [str(harness_bin), "run", str(fmu), "--stop-time", str(stop), "--step", str(step), "--output", str(out), *sets],
        capture_output=True, text=True,
    )
    assert proc.returncode == 0, proc.stderr
    got = np.genfromtxt(out, delimiter=",", names=True)
    assert len(got) == len(ref) == round(stop / step) + 1
    np.testing.assert_allclose(got["time"], ref["time"], rtol=0, atol=1e-12)
    names = [n for n in ref.dtype.names if n != "time"]
    assert sorted(names) == sorted(n for n in got.dtype.names if n != "time")
    for n in names:
        np.testing.assert_allclose(got[n], ref[n], rtol=0, atol=1e-12, err_msg=n)
    # What the nested FMUs computed, from their closed forms: the source with
    # the container's amplitude, the feedthrough at the same point (the
    # container passes outputs on after each internal step), and the last FMU
    # stepped at the container's internal step whatever the communication
    # step: the integrator from the container's x0 by explicit Euler with
    # the input held, Dahlquist (k = 1) by explicit Euler.
    t = got["time"]
    np.testing.assert_allclose(got["y"], 2.0 * np.sin(2 * np.pi * t), rtol=0, atol=1e-12)
    np.testing.assert_allclose(got["out"], got["y"], rtol=0, atol=0)
    n = np.rint(t / INTERNAL_STEP).astype(int)
    if fmi_version == "2.0":
        u = 2.0 * np.sin(2 * np.pi * np.arange(n[-1]) * INTERNAL_STEP)
        x = 0.5 + INTERNAL_STEP * np.concatenate([[0.0], np.cumsum(u)])
        np.testing.assert_allclose(got["x"], x[n], rtol=0, atol=1e-12)
    else:
        np.testing.assert_allclose(got["x"], (1 - INTERNAL_STEP) ** n, rtol=0, atol=1e-12)


def test_the_container_holds_fmpys_prebuilt_binary_and_the_nested_fmus(built, tmp_path):
    fmu = container(built, tmp_path, "3.0")
    names = zipfile.ZipFile(fmu).namelist()
    assert "binaries/x86_64-linux/container_fmu.so" in names
    assert "resources/container.json" in names
    assert "resources/CSource2/binaries/linux64/CSource2.so" in names
    assert read_model_description(str(fmu)).coSimulation.modelIdentifier == "container_fmu"
