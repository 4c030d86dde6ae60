#!/usr/bin/env python3
"""The chain benchmark's Python master: the same Jacobi steps as the harness,
driven through FMPy's FMU2Slave classes. Prints one JSON line with the wall
time of the stepping loop and a checksum of the recorded output.

usage: fmpy_master.py FMU_DIR STEPS STEP_SIZE
"""
import json
import sys
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def load(path: Path, name: str):
    md = read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def main():
    fmus, steps, h = Path(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
    src, vs = load(fmus / "CSource2.fmu", "src")
    chain = [load(fmus / "CFeedthrough2.fmu", f"ft{i}") for i in range(1, 4)]
    y, x_in, x_out = [vs["y"]], [chain[0][1]["real_in"]], [chain[0][1]["real_out"]]
    fts = [f for f, _ in chain]
    every = [src, *fts]
    outs = [src.getReal(y)[0]] + [f.getReal(x_out)[0] for f in fts]
    record = []
    start = time.perf_counter()
    for k in range(steps):
        t = k * h
        for i, f in enumerate(fts):
            f.setReal(x_in, [outs[i]])
        for f in every:
            f.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        outs[0] = src.getReal(y)[0]
        for i, f in enumerate(fts):
            outs[i + 1] = f.getReal(x_out)[0]
        record.append(outs[3])
    wall = time.perf_counter() - start
    for f in every:
        f.terminate()
        f.freeInstance()
    print(json.dumps({"wall": wall, "checksum": sum(record), "last": outs[3]}))


if __name__ == "__main__":
    main()
