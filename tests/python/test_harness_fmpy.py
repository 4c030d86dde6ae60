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


def harness_csv(harness_bin, fmu, tmp_path, *args):
    """Runs harness and returns (header, rows) of its CSV as text fields."""
    import csv

    out = tmp_path / (fmu.stem + "-exact.csv")
    proc = subprocess.run([str(harness_bin), "run", str(fmu), "--output", str(out), *args], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize(
    "start",
    [
        {"int64_in": 9007199254740993, "uint64_in": 9223372036854775807},
        # Beyond i64::MAX: 2^63 and 2^64 - 1, exact only as UInt64 end to end.
        {"int64_in": -9223372036854775808, "uint64_in": 9223372036854775808},
        {"int64_in": 9223372036854775807, "uint64_in": 18446744073709551615},
    ],
    ids=["2^53+1", "2^63", "2^64-1"],
)
def test_int64_values_are_recorded_exactly_as_fmpy_records_them(built, harness_bin, tmp_path, start):
    fmu = built / "CFeedthrough3.fmu"
    ref = simulate_fmu(str(fmu), stop_time=0.2, output_interval=0.1, start_values=start)
    sets = [a for k, v in start.items() for a in ("--set", f"{k}={v}")]
    header, rows = harness_csv(harness_bin, fmu, tmp_path, "--stop-time", "0.2", "--step", "0.1", "--outputs", "int64_out,uint64_out", *sets)
    assert header == ["time", "int64_out", "uint64_out"]
    assert ref["uint64_out"].dtype == np.uint64 and ref["int64_out"].dtype == np.int64
    assert [int(r[1]) for r in rows] == [int(v) for v in ref["int64_out"]] == [start["int64_in"]] * 3
    assert [int(r[2]) for r in rows] == [int(v) for v in ref["uint64_out"]] == [start["uint64_in"]] * 3


def test_float32_is_exchanged_and_recorded_as_float32(built, harness_bin, tmp_path):
    fmu = built / "CFeedthrough3.fmu"
    start = {"float32_in": 0.1}
    ref = simulate_fmu(str(fmu), stop_time=0.2, output_interval=0.1, start_values=start)
    header, rows = harness_csv(harness_bin, fmu, tmp_path, "--stop-time", "0.2", "--step", "0.1", "--outputs", "float32_out", "--set", "float32_in=0.1")
    assert ref["float32_out"].dtype == np.float32
    # The shortest text of the f32 (0.1), not of its f64 widening (0.10000000149011612).
    assert [r[1] for r in rows] == ["0.1"] * 3
    assert [np.float32(r[1]) for r in rows] == list(ref["float32_out"])


def test_arrays_match_fmpy_element_by_element(built, harness_bin, tmp_path):
    """CArrays3: Float64, UInt64, Int32 (2 x 3), Boolean and Float32 arrays.
    FMPy records each as one shaped field; harness as name[i] / name[i,j]
    columns in row-major order, 1-based.

    counts[2] = seed - steps starts at i64::MAX here: FMPy (0.3.x) builds a
    UInt64 array's row through a signed cast, and records the default seed
    2^64 - 1 as 0 (harness records it exactly: harness/tests/cli_types.rs)."""
    fmu = built / "CArrays3.fmu"
    start = {"u": [1.5, -2.0, 4.0], "gain": 2.0, "A": [1, 2, 0, 0, 1, 0, 0, 0, 3], "seed": 9223372036854775807}
    ref = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, start_values=start)
    header, rows = harness_csv(
        harness_bin, fmu, tmp_path, "--stop-time", "1", "--step", "0.1",
        "--set", "u=[1.5, -2, 4]", "--set", "gain=2", "--set", "A=[[1, 2, 0], [0, 1, 0], [0, 0, 3]]",
        "--set", "seed=9223372036854775807",
    )
    assert len(rows) == len(ref)
    expected = ["time"]
    for name in ref.dtype.names[1:]:
        shape = ref[name].shape[1:]
        if not shape:
            expected.append(name)
            continue
        for index in np.ndindex(*shape):
            expected.append(f"{name}[{','.join(str(i + 1) for i in index)}]")
    assert sorted(header) == sorted(expected), (header, expected)
    col = {n: j for j, n in enumerate(header)}
    np.testing.assert_allclose([float(r[0]) for r in rows], ref["time"], rtol=0, atol=1e-12)
    for name in ref.dtype.names[1:]:
        values = ref[name].reshape(len(ref), -1)
        names = [n for n in expected if n == name or n.startswith(name + "[")]
        for k, n in enumerate(names):
            got = [r[col[n]] for r in rows]
            want = values[:, k]
            if want.dtype.kind in "ui":
                assert [int(g) for g in got] == [int(w) for w in want], n
            elif want.dtype.kind == "b":
                assert [g == "1" for g in got] == [bool(w) for w in want], n
            elif want.dtype == np.float32:
                assert [np.float32(g) for g in got] == list(want), n
            else:
                np.testing.assert_allclose([float(g) for g in got], want.astype(float), rtol=1e-12, atol=1e-12, err_msg=n)
