"""Shared fixtures of the FMU tests.

The tests load the real FMU files from ``dist/`` (not the Rust crates). The
session starts by running ``cargo xtask dist`` so ``dist/`` matches the
sources (incremental: quick when nothing changed); set ``FMU_DIST_PREBUILT=1``
to use ``dist/`` as it is.
"""

import ctypes
import os
import pathlib
import shutil
import subprocess
import tempfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"


def _build_dist():
    if os.environ.get("FMU_DIST_PREBUILT") == "1":
        return
    subprocess.run(["cargo", "xtask", "dist"], cwd=ROOT, check=True)


_build_dist()

FMI2_FMUS = sorted((DIST / "fmi2").glob("*.fmu"))
FMI3_FMUS = sorted((DIST / "fmi3").glob("*.fmu"))
ALL_FMUS = FMI2_FMUS + FMI3_FMUS


def fmu_id(path):
    return f"{path.parent.name}/{path.stem}"


def fmu_path(standard, name):
    path = DIST / standard / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: `cargo xtask dist` did not build {name}")
    return path


# FMPy's native logger proxy (`fmpy.logging.addLoggerProxy`) keeps the Python
# logger it forwards to in one process-wide variable: the last callbacks
# registered win, for every FMI 2 instance FMPy creates afterwards, its own
# default callbacks included. A capture's logger must therefore outlive the
# capture, or the next FMU that logs through FMPy calls a freed closure (an
# abort in libffi). Every logger registered here stays alive for the process.
_REGISTERED_LOGGERS = []


class LogCapture:
    """Collects (status, category, message) of one instance's log callback."""

    def __init__(self):
        self.messages = []

    def fmi2_callbacks(self):
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
        from fmpy.logging import addLoggerProxy

        def logger(env, instance_name, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        cb = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(logger)  # keep alive
        cb.logger = self._logger
        # allocateMemory/freeMemory stay NULL: the FMUs declare
        # canNotUseMemoryManagementFunctions="true".
        # FMPy's native proxy formats the variadic arguments (ctypes cannot).
        addLoggerProxy(ctypes.byref(cb))
        self._cb = cb
        _REGISTERED_LOGGERS.append(self._logger)
        return cb

    def fmi3_logger(self):
        def log(env, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        return log

    def errors(self):
        return [m for s, _, m in self.messages if s == 3]

    def contains(self, text):
        return any(text in m for _, _, m in self.messages)


@pytest.fixture
def log_capture():
    return LogCapture()


@pytest.fixture
def unzipped():
    """Extract an FMU into a fresh temporary directory; removed afterwards."""
    dirs = []

    def extract(path):
        from fmpy import extract as fmpy_extract

        d = tempfile.mkdtemp(prefix="fmu-test-")
        dirs.append(d)
        return fmpy_extract(str(path), d)

    yield extract
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def controller_reference(tmp_path_factory):
    """The controller library's own outputs for an input table, written by
    the `library_reference` example of the admittance_controller crate."""
    out = tmp_path_factory.mktemp("controller-reference")
    subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "admittance_controller", "--example", "library_reference", "--", str(out)],
        cwd=ROOT,
        check=True,
    )
    import numpy as np

    inputs = np.genfromtxt(out / "inputs.csv", delimiter=",", names=True)
    reference = np.genfromtxt(out / "reference.csv", delimiter=",", names=True)
    return inputs, reference
