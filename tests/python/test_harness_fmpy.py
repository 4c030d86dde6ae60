"""`harness run` against FMPy's simulate_fmu on third-party test FMUs.

The FMUs come from independent exporters (pythonfmu for FMI 2.0, pythonfmu3
for FMI 3.0) and from the project's own C test FMUs compiled against the FMI
headers fmpy ships (tests/fixtures/build_fmus.py). Both tools run each FMU
alone with the same communication step; every output FMPy records must
agree with the harness's CSV at every communication point.
"""
import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

ROOT = Path(__file__).resolve().parents[2]
FMUS = ROOT / "tests" / ".cache" / "fmus"


@pytest.fixture(scope="session")
def built():
    subprocess.run([sys.executable, str(ROOT / "tests" / "fixtures" / "build_fmus.py")], check=True, stdout=subprocess.DEVNULL)
    return FMUS


@pytest.fixture(scope="session")
def harness_bin():
    exe = os.environ.get("HARNESS")
    if exe:
        return Path(exe)
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "harness"], cwd=ROOT, check=True)
    return ROOT / "target" / "release" / "harness"


def harness_env():
    """pythonfmu binaries need libpython loaded globally and pythonfmu importable."""
    env = dict(os.environ)
    lib = Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("LDLIBRARY")
    env["FMI_IMPORT_PRELOAD"] = str(lib)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    return env


def run_harness(harness_bin, fmu, tmp_path, *args):
    out = tmp_path / (fmu.stem + ".csv")
    proc = subprocess.run([str(harness_bin), "run", str(fmu), "--output", str(out), *args], env=harness_env(), capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    return data, proc


CASES = [
    # (FMU, stop time, step, start values)
    ("PyDahlquist2", 2.0, 0.05, {"k": 0.7}),
    ("PyDahlquist3", 2.0, 0.05, {"k": 0.7}),
    ("PyStair2", 2.0, 0.1, {}),
    ("PyResource3", 1.0, 0.5, {}),
    ("CSource2", 1.0, 0.01, {"amplitude": 2.0, "frequency": 3.0}),
    ("CIntegrator2", 1.0, 0.1, {"x0": 0.5}),
    ("CStair3", 2.0, 0.1, {"period": 0.3}),
    ("CResource2", 1.0, 0.5, {}),
    ("CResource3", 1.0, 0.5, {}),
    ("CFeedthrough2", 1.0, 0.1, {"real_in": 1.5, "int_in": 3, "bool_in": True, "gain": 2.0}),
    ("CFeedthrough3", 1.0, 0.1, {"float64_in": 1.5, "int8_in": -3, "uint64_in": 7, "boolean_in": True}),
    ("CDahlquist3", 10.0, 0.1, {"k": 0.7}),
]


@pytest.mark.parametrize("name,stop,step,start", CASES, ids=[c[0] for c in CASES])
def test_harness_matches_fmpy(built, harness_bin, tmp_path, name, stop, step, start):
    fmu = built / f"{name}.fmu"
    ref = simulate_fmu(str(fmu), stop_time=stop, output_interval=step, start_values=start)
    sets = []
    for k, v in start.items():
        sets += ["--set", f"{k}={str(v).lower() if isinstance(v, bool) else v}"]
    got, _ = run_harness(harness_bin, fmu, tmp_path, "--stop-time", str(stop), "--step", str(step), *sets)
    assert len(got) == len(ref), (len(got), len(ref))
    np.testing.assert_allclose(got["time"], ref["time"], rtol=0, atol=1e-12)
    names = [n for n in ref.dtype.names if n != "time"]
    assert names, "FMPy recorded no outputs"
    for n in names:
        assert n in got.dtype.names, f"harness did not record {n}"
        np.testing.assert_allclose(got[n], ref[n].astype(float), rtol=1e-12, atol=1e-12, err_msg=n)


def test_harness_matches_fmpy_with_csv_input(built, harness_bin, tmp_path):
    fmu = built / "CFeedthrough2.fmu"
    signal = np.array([(0.0, 0.0, 1), (0.5, 2.0, 1), (1.0, -1.0, 4)], dtype=[("time", float), ("real_in", float), ("int_in", np.int32)])
    csv = tmp_path / "in.csv"
    csv.write_text("time,real_in,int_in\n" + "".join(f"{t},{r},{i}\n" for t, r, i in signal))
    ref = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, input=signal)
    got, _ = run_harness(harness_bin, fmu, tmp_path, "--stop-time", "1", "--step", "0.1", "--input", str(csv))
    for n in ("real_out", "int_out"):
        np.testing.assert_allclose(got[n], ref[n].astype(float), rtol=1e-12, atol=1e-12, err_msg=n)


def test_failed_run_keeps_rows(built, harness_bin, tmp_path):
    out = tmp_path / "fail.csv"
    proc = subprocess.run(
        [str(harness_bin), "run", str(built / "CSource2.fmu"), "--step", "0.1", "--set", "fail_time=0.35", "--output", str(out)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode != 0
    assert "t = 0.30000000000000004 s" in proc.stderr or "t = 0.3" in proc.stderr, proc.stderr
    assert "CSource2" in proc.stderr and "fmi2DoStep" in proc.stderr
    rows = np.genfromtxt(out, delimiter=",", names=True)
    np.testing.assert_allclose(rows["time"], [0.0, 0.1, 0.2, 0.3], atol=1e-12)


def test_int64_values_are_recorded_exactly_as_fmpy_records_them(built, harness_bin, tmp_path):
    fmu = built / "CFeedthrough3.fmu"
    start = {"int64_in": 9007199254740993, "uint64_in": 9223372036854775807}
    ref = simulate_fmu(str(fmu), stop_time=0.2, output_interval=0.1, start_values=start)
    out = tmp_path / "ints.csv"
    sets = [a for k, v in start.items() for a in ("--set", f"{k}={v}")]
    proc = subprocess.run(
        [str(harness_bin), "run", str(fmu), "--stop-time", "0.2", "--step", "0.1", "--outputs", "int64_out,uint64_out", "--output", str(out), *sets],
        capture_output=True, text=True,
    )
    assert proc.returncode == 0, proc.stderr
    rows = [line.split(",") for line in out.read_text().splitlines()[1:]]
    assert [int(r[1]) for r in rows] == [int(v) for v in ref["int64_out"]] == [9007199254740993] * 3
    assert [int(r[2]) for r in rows] == [int(v) for v in ref["uint64_out"]] == [9223372036854775807] * 3
