"""The knee-rotation system (dist/systems/knee_rotation.ssp, written by
`cargo xtask dist`): `harness run` with Jacobi against a short Python master
over fmpy.fmi2 instances doing the same multi-rate Jacobi steps, and the
wall time of both.

The Python master reads the same SSD (components, connections,
libcosim's osp:StepSizeHint annotations) and repeats the harness's schedule: at each base
tick, components whose step starts there first publish their outputs (held
in between), then read their inputs and step. Initialization exchanges
outputs and inputs in initialization mode in declaration order until no
value changes.
"""
import functools
import os
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[2]
SSP = Path(os.environ.get("KNEE_SSP", ROOT / "dist" / "systems" / "knee_rotation.ssp"))
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription", "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
OSP = "http://opensimulationplatform.com/SSP/OSPAnnotations"

def needs_knee(test):
    """The test needs dist/systems/knee_rotation.ssp, which conftest builds
    with `cargo xtask dist`; a missing file fails the test, it never skips."""
    def run(*args, **kwargs):
        if not SSP.exists():
            pytest.fail(f"{SSP} is missing: `cargo xtask dist` did not write it")
        return test(*args, **kwargs)
    return functools.wraps(test)(run)


@pytest.fixture(scope="module")
def harness_bin():
    exe = os.environ.get("HARNESS")
    if exe:
        return Path(exe)
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "harness"], cwd=ROOT, check=True)
    return ROOT / "target" / "release" / "harness"


class Component:
    def __init__(self, name, path, md):
        self.name, self.md = name, md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
        self.inputs = []  # (input name, source key, factor, offset)


def python_master(tmp_path, stop, ssp=SSP):
    with zipfile.ZipFile(ssp) as z:
        z.extractall(tmp_path / "ssp")
    root = ET.parse(tmp_path / "ssp" / "SystemStructure.ssd").getroot()
    comps = {}
    for el in root.iter(f"{{{NS['ssd']}}}Component"):
        path = tmp_path / "ssp" / el.get("source")
        comps[el.get("name")] = Component(el.get("name"), path, read_model_description(str(path)))
    for c in root.iter(f"{{{NS['ssd']}}}Connection"):
        lt = c.find("ssc:LinearTransformation", NS)
        factor, offset = (float(lt.get("factor", 1)), float(lt.get("offset", 0))) if lt is not None else (1.0, 0.0)
        comps[c.get("endElement")].inputs.append((c.get("endConnector"), (c.get("startElement"), c.get("startConnector")), factor, offset))
    # Component steps: libcosim's osp:StepSizeHint (what the archive is written
    # with), or the older harness annotation of hand-written test systems.
    steps = {cs.get("component"): float(cs.get("stepSize")) for cs in root.iter("ComponentStep")}
    for el in root.iter(f"{{{NS['ssd']}}}Component"):
        for hint in el.iter(f"{{{OSP}}}StepSizeHint"):
            steps[el.get("name")] = float(hint.get("value"))
    h = min(float(c.md.defaultExperiment.stepSize) for c in comps.values() if c.md.defaultExperiment and c.md.defaultExperiment.stepSize)
    ratio = {n: int(round(steps.get(n, h) / h)) for n in comps}
    order = list(comps)
    sig = {}

    def publish(c):
        vals = c.fmu.getReal([c.vr[o] for o in c.outputs])
        for o, v in zip(c.outputs, vals):
            sig[(c.name, o)] = v

    def apply(c):
        if c.inputs:
            c.fmu.setReal([c.vr[i] for i, _, _, _ in c.inputs], [sig.get(src, 0.0) * f + o for _, src, f, o in c.inputs])

    start = time.perf_counter()
    for c in comps.values():
        c.fmu.instantiate()
        c.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        c.fmu.enterInitializationMode()
    for c in comps.values():
        for o in c.outputs:
            sig[(c.name, o)] = 0.0
    for _ in range(1000):
        before = dict(sig)
        for n in order:
            apply(comps[n])
            publish(comps[n])
        if all(abs(before[k] - sig[k]) <= 1e-10 * (1 + abs(sig[k])) for k in sig):
            break
    for c in comps.values():
        c.fmu.exitInitializationMode()
    for c in comps.values():
        publish(c)
    n_ticks = int(round(stop / h))
    keys = [(n, o) for n in order for o in comps[n].outputs]
    rows = [[0.0] + [sig[k] for k in keys]]
    next_tick = {n: 0 for n in comps}
    for k in range(n_ticks):
        t = k * h
        if k > 0:
            for n in order:
                if next_tick[n] == k:
                    publish(comps[n])
            rows.append([t] + [sig[key] for key in keys])
        for n in order:
            if next_tick[n] == k:
                nxt = min(k + ratio[n], n_ticks)
                apply(comps[n])
                comps[n].fmu.doStep(currentCommunicationPoint=t, communicationStepSize=(stop if nxt == n_ticks else nxt * h) - t)
                next_tick[n] = nxt
    for c in comps.values():
        publish(c)
    rows.append([stop] + [sig[key] for key in keys])
    wall = time.perf_counter() - start
    for c in comps.values():
        c.fmu.terminate()
        c.fmu.freeInstance()
    return ["time"] + [f"{n}.{o}" for n, o in keys], np.array(rows), wall


def compare(harness_bin, tmp_path, ssp, stop):
    out = tmp_path / "run.csv"
    proc = subprocess.run([str(harness_bin), "run", str(ssp), "--stop-time", str(stop), "--output", str(out)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    with open(out) as f:
        header = f.readline().strip().split(",")
    names, ref, py_wall = python_master(tmp_path, stop, ssp)
    # Only the compared (numeric) columns: String outputs are quoted text.
    got = np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2, usecols=[header.index(n) for n in names])
    assert got.shape[0] == ref.shape[0], (got.shape, ref.shape)
    for j, n in enumerate(names):
        np.testing.assert_allclose(got[:, j], ref[:, j], rtol=1e-9, atol=1e-9, err_msg=n)
    wall = float(proc.stderr.split(" s wall time")[0].rsplit(" in ", 1)[1])
    return wall, py_wall, proc.stderr


def test_python_master_repeats_the_harness_schedule(harness_bin, tmp_path):
    """The Python master itself, checked on a multi-rate loop of test FMUs."""
    subprocess.run([sys.executable, str(ROOT / "tests" / "fixtures" / "build_fmus.py"), "--only", "c"], check=True, stdout=subprocess.DEVNULL)
    fmus = ROOT / "tests" / ".cache" / "fmus"
    ssd = f"""<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="decay" xmlns:ssd="{NS['ssd']}" xmlns:ssc="{NS['ssc']}">
  <ssd:System name="decay">
    <ssd:Elements>
      <ssd:Component name="int" source="resources/CIntegrator2.fmu"/>
      <ssd:Component name="gain" source="resources/CFeedthrough2.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="int" startConnector="x" endElement="gain" endConnector="real_in"/>
      <ssd:Connection startElement="gain" startConnector="real_out" endElement="int" endConnector="u"><ssc:LinearTransformation factor="-1"/></ssd:Connection>
    </ssd:Connections>
    <ssd:Annotations><ssc:Annotation type="org.kneerehab.harness"><ComponentStep component="gain" stepSize="0.05"/></ssc:Annotation></ssd:Annotations>
  </ssd:System>
</ssd:SystemStructureDescription>"""
    ssp = tmp_path / "decay.ssp"
    with zipfile.ZipFile(ssp, "w") as z:
        z.writestr("SystemStructure.ssd", ssd)
        for f in ("CIntegrator2", "CFeedthrough2"):
            z.write(fmus / f"{f}.fmu", f"resources/{f}.fmu")
    compare(harness_bin, tmp_path, ssp, 1.0)


@needs_knee
def test_knee_rotation_harness_matches_python_master(harness_bin, tmp_path):
    wall, py_wall, stderr = compare(harness_bin, tmp_path, SSP, 60.0)
    print(f"\nknee_rotation 60 s: harness {wall:.3f} s, Python master over fmpy.fmi2 {py_wall:.3f} s, ratio {py_wall / wall:.1f}")
    print(stderr.strip())
