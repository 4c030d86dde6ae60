"""`harness run --output FILE.mat`: the Dymola MAT v4 result, read back with
scipy's `loadmat` the way DyMat reads it (the transposed "binTrans" layout:
`name`/`description` one string per column, `dataInfo` one column per
variable, `data_2` one column per communication point), against the CSV of
the same run: the same names and every value equal (both are written from
the same doubles; the CSV's shortest round-trip text reads back exactly).
"""
import subprocess

import numpy as np
import pytest
import scipy.io

from test_harness_fmpy import built, harness_bin  # noqa: F401 (fixtures)


def read_dymola_mat(path):
    """{name: trajectory} from a Dymola result file, as DyMat resolves it."""
    m = scipy.io.loadmat(str(path))
    aclass = [s.rstrip() for s in m["Aclass"]]
    assert aclass[0] == "Atrajectory" and aclass[1] == "1.1" and aclass[3] == "binTrans", aclass
    names = ["".join(chars).rstrip() for chars in zip(*m["name"])]
    info = m["dataInfo"]
    assert info.shape == (4, len(names))
    out = {}
    for i, name in enumerate(names):
        block, column = int(info[0, i]), int(info[1, i])
        data = m["data_2"] if block in (0, 2) else m[f"data_{block}"]
        out[name] = np.sign(column) * data[abs(column) - 1, :]
    return out, m


def run(harness_bin, fmu, out, *args):
    proc = subprocess.run([str(harness_bin), "run", str(fmu), "--output", str(out), *args], capture_output=True, text=True)
    return proc


CASES = [
    ("CSource2", ["--stop-time", "2", "--step", "0.001", "--set", "amplitude=3"]),
    ("CFeedthrough3", ["--stop-time", "1", "--step", "0.1", "--set", "float64_in=1.5", "--set", "int8_in=-3", "--set", "uint64_in=7", "--set", "boolean_in=true"]),
    ("CDahlquist3", ["--stop-time", "10", "--step", "0.1", "--set", "k=0.7"]),
]


@pytest.mark.parametrize("name,args", CASES, ids=[c[0] for c in CASES])
def test_mat_result_equals_the_csv_of_the_same_run(built, harness_bin, tmp_path, name, args):
    fmu = built / f"{name}.fmu"
    for ext in ("csv", "mat"):
        proc = run(harness_bin, fmu, tmp_path / f"r.{ext}", *args)
        assert proc.returncode == 0, proc.stderr
    csv = np.genfromtxt(tmp_path / "r.csv", delimiter=",", names=True)
    traj, m = read_dymola_mat(tmp_path / "r.mat")
    # Every output but the String and Binary ones, which the MAT run names.
    text = {"string_out", "binary_out"} & set(csv.dtype.names)
    assert list(traj) == [n for n in csv.dtype.names if n not in text]
    for n in text:
        assert n in proc.stderr.split("not recorded (a MAT result holds numbers only):")[1].splitlines()[0], proc.stderr
    for n in traj:
        np.testing.assert_array_equal(traj[n], csv[n], err_msg=n)
    np.testing.assert_array_equal(m["data_1"], [[csv["time"][0], csv["time"][-1]]])


def test_a_crashed_run_leaves_a_readable_mat_with_every_row_before_the_crash(built, harness_bin, tmp_path):
    # 30 001 rows x 2 doubles: past the 256 kB buffer, so the supervisor both
    # keeps what the crashed process wrote and writes what it still held.
    out = tmp_path / "crash.mat"
    proc = run(harness_bin, built / "CCrash2.fmu", out, "--stop-time", "100", "--step", "0.001", "--set", "crash_time=30")
    assert proc.returncode != 0
    assert "killed by SIGSEGV" in proc.stderr and "the 30001 rows up to t = 30 s" in proc.stderr, proc.stderr
    traj, m = read_dymola_mat(out)
    assert len(traj["time"]) == 30001
    np.testing.assert_allclose(traj["time"], np.arange(30001) * 1e-3, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(traj["y"], traj["time"])
    np.testing.assert_array_equal(m["data_1"], [[0.0, 30.0]])


def test_a_failed_in_process_run_leaves_a_sealed_mat(built, harness_bin, tmp_path):
    out = tmp_path / "failed.mat"
    proc = run(harness_bin, built / "CSource2.fmu", out, "--in-process", "--stop-time", "2", "--step", "0.1", "--set", "fail_time=0.35")
    assert proc.returncode != 0
    traj, _ = read_dymola_mat(out)
    np.testing.assert_allclose(traj["time"], [0.0, 0.1, 0.2, 0.3], rtol=0, atol=1e-12)


def test_a_string_output_asked_for_in_a_mat_result_is_refused_by_name(built, harness_bin, tmp_path):
    proc = run(harness_bin, built / "CFeedthrough3.fmu", tmp_path / "s.mat", "--stop-time", "0.2", "--step", "0.1", "--outputs", "float64_out,string_out")
    assert proc.returncode != 0
    assert "column string_out is not a number: a MAT result holds numbers only" in proc.stderr, proc.stderr
