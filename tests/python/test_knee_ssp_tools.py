"""The knee-rotation SSP (dist/systems/knee_rotation.ssp) run by three
masters: `harness run`, libcosim (libcosimpy, which reads the controller's
10 ms step from its `osp:StepSizeHint` annotation and the 1 ms base step
from `osp:FixedStepAlgorithm`) and Ecos (ecospy, which steps every component
at the base step, so it is compared with `harness run --component-step
controller=0.001`). Each tool's run is a subprocess, so its native logging
stays out of pytest's output; each writes the same controller and robot
signals at every 1 ms communication point."""

import csv
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile

import pytest

from test_harness_knee import SSP, harness_bin  # noqa: F401 (fixture)

STOP = 10.0
SIGNALS = {
    "controller": ["u1", "u2", "u3", "u4", "q1_d", "q2_d", "q3_d", "q4_d"],
    "robot": ["x", "z", "theta", "psi", "q1_c", "q2_c", "q3_c", "q4_c"],
}
COLUMNS = [f"{c}.{v}" for c, vs in SIGNALS.items() for v in vs]

LIBCOSIM = textwrap.dedent(
    """
    import csv, json, sys
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    ssp, stop, out, signals = sys.argv[1], float(sys.argv[2]), sys.argv[3], json.loads(sys.argv[4])
    ex = CosimExecution.from_ssp_file(ssp_path=ssp)  # steps from the SSP's annotations
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    idx = {i.name.decode(): i.index for i in ex.slave_infos()}
    refs = {}
    for comp, names in signals.items():
        by = {v.name.decode(): v.reference for v in ex.slave_variables(idx[comp])}
        refs[comp] = [by[n] for n in names]
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        for k in range(1, round(stop / 1e-3) + 1):
            assert ex.step(1), f"libcosim step {k} failed"
            row = [k * 1e-3]
            for comp in signals:
                row += obs.last_real_values(idx[comp], refs[comp])
            w.writerow(row)
    """
)

ECOS = textwrap.dedent(
    """
    import csv, json, sys
    from ecospy.EcosSimulation import EcosSimulation
    ssp, stop, out, signals = sys.argv[1], float(sys.argv[2]), sys.argv[3], json.loads(sys.argv[4])
    ids = [f"{c}::{v}" for c, vs in signals.items() for v in vs]
    with EcosSimulation(ssp_path=ssp, step_size=1e-3) as sim, open(out, "w", newline="") as f:
        w = csv.writer(f)
        sim.init()
        for k in range(1, round(stop / 1e-3) + 1):
            sim.step()
            w.writerow([k * 1e-3] + [sim.get_real(i) for i in ids])
        w.writerow(["time", repr(sim.get_time())])
        sim.terminate()
    """
)


def other_tool(script, out):
    import json

    proc = subprocess.run(
        [sys.executable, "-c", script, str(SSP), str(STOP), str(out), json.dumps(SIGNALS)],
        capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    rows = list(csv.reader(open(out)))
    return rows


def harness_rows(exe, tmp_path, *extra):
    out = tmp_path / "harness.csv"
    proc = subprocess.run(
        [str(exe), "run", str(SSP), "--stop-time", str(STOP), "--outputs", ",".join(COLUMNS), "--output", str(out), *extra],
        capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader(open(out)))
    return {round(float(r["time"]), 9): [float(r[c]) for c in COLUMNS] for r in rows}


def worst(harness, rows, until=STOP):
    """The largest absolute difference over the signals up to `until`, and where."""
    big = (0.0, None, None)
    for r in rows:
        t = float(r[0])
        if t > until + 1e-9:
            break
        h = harness[round(t, 9)]
        for name, a, b in zip(COLUMNS, h, map(float, r[1:])):
            if abs(a - b) > big[0]:
                big = (abs(a - b), t, name)
    return big


def test_the_archive_carries_the_steps_in_libcosims_annotations():
    with zipfile.ZipFile(SSP) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    osp = "{http://opensimulationplatform.com/SSP/OSPAnnotations}"
    ssd = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
    hints = {c.get("name"): [h.get("value") for h in c.iter(f"{osp}StepSizeHint")] for c in root.iter(f"{ssd}Component")}
    assert hints == {"controller": ["0.01"], "robot": [], "leg": []}
    base = [a.get("baseStepSize") for a in root.iter(f"{osp}FixedStepAlgorithm")]
    assert base == ["0.001"]


def test_harness_and_libcosim_give_the_same_signals(harness_bin, tmp_path):
    harness = harness_rows(harness_bin, tmp_path)
    rows = other_tool(LIBCOSIM, tmp_path / "libcosim.csv")
    assert len(rows) == round(STOP / 1e-3)
    diff, t, name = worst(harness, rows)
    print(f"\nharness vs libcosim, {STOP} s, {len(COLUMNS)} signals: max |diff| {diff:.3g} ({name} at t = {t} s)")
    assert diff <= 1e-9, (diff, t, name)


def test_ecos_agrees_with_harness_stepping_every_component_at_the_base_step(harness_bin, tmp_path):
    harness = harness_rows(harness_bin, tmp_path, "--component-step", "controller=0.001")
    rows = other_tool(ECOS, tmp_path / "ecos.csv")
    *rows, (_, end) = rows
    assert len(rows) == round(STOP / 1e-3)
    early = worst(harness, rows, until=8.0)
    full = worst(harness, rows)
    print(
        f"\nharness --component-step controller=0.001 vs Ecos: max |diff| {early[0]:.3g} up to 8 s, "
        f"{full[0]:.3g} up to {STOP} s ({full[2]} at t = {full[1]} s); Ecos's own time after "
        f"{len(rows)} steps of 1 ms: {end}"
    )
    assert early[0] <= 1e-9, early
    # Ecos accumulates its time (t += h: 6.083000000000366 after 6083 steps),
    # harness computes start + k h; the loop amplifies that 1e-15 seed by
    # about 10 every 0.7 s once the patient pushes, to ~1e-8 at 10 s.
    assert float(end) != STOP and abs(float(end) - STOP) < 1e-11
    assert full[0] <= 1e-7, full
