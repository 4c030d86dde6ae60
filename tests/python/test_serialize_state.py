"""FMU state serialization of the project's FMUs through FMPy (FMU2Slave /
FMU3Slave): a state serialized mid-run, restored from its bytes into a new
instance, continues exactly as the uninterrupted run; a state of another FMU
or a damaged one is refused with an error status and the FMU's message."""

import math

import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.fmi1 import FMICallException

from conftest import fmu_path

H = 1e-3
STEPS = 1200
SAVE_AT = 457

# The inputs each FMU is driven with: name -> amplitude around the start value.
DRIVE = {
    "KneeRobot": {"tau1": 60.0, "tau2": -45.0, "tau3": 50.0, "tau4": 8.0, "Fx_ext": 4.0, "Mz_ext": 1.5},
    "PatientLeg": {"x": 0.01, "psi": 0.2, "psi_dot": 0.5, "z_dot": 0.05},
    "AdmittanceController": {"Fx_c": 15.0, "Mz_c": 4.0, "Fz_c": -10.0},
}


class Slave:
    """One FMPy instance of an FMU of either standard, driven by DRIVE."""

    def __init__(self, standard, name, unzipped, instance_name):
        path = fmu_path(standard, name)
        self.md = read_model_description(str(path))
        self.fmi3 = standard == "fmi3"
        token = self.md.instantiationToken if self.fmi3 else self.md.guid
        cls = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = cls(
            guid=token,
            unzipDirectory=unzipped(path),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.fmu.instantiate()
        by_name = {v.name: v for v in self.md.modelVariables}
        self.inputs = [(by_name[n].valueReference, float(by_name[n].start or 0.0), a) for n, a in DRIVE[name].items()]
        outputs = [v for v in self.md.modelVariables if v.causality == "output"]
        real = ("Real", "Float64")
        self.reals = [v.valueReference for v in outputs if v.type in real]
        self.ints = [v.valueReference for v in outputs if v.type in ("Integer", "Int32")]
        self.bools = [v.valueReference for v in outputs if v.type == "Boolean"]

    def initialize(self):
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def step(self, k):
        t = k * H
        values = [start + amp * math.sin(2.0 * t + n) for n, (_, start, amp) in enumerate(self.inputs)]
        vrs = [vr for vr, _, _ in self.inputs]
        if self.fmi3:
            self.fmu.setFloat64(vrs, values)
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            return (
                tuple(self.fmu.getFloat64(self.reals)),
                tuple(self.fmu.getInt32(self.ints)),
                tuple(self.fmu.getBoolean(self.bools)),
            )
        self.fmu.setReal(vrs, values)
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        return (
            tuple(self.fmu.getReal(self.reals)),
            tuple(self.fmu.getInteger(self.ints)),
            tuple(self.fmu.getBoolean(self.bools)),
        )

    def serialize(self):
        state = self.fmu.getFMUState() if self.fmi3 else self.fmu.getFMUstate()
        if self.fmi3:
            data = self.fmu.serializeFMUState(state)
            self.fmu.freeFMUState(state)
        else:
            data = self.fmu.serializeFMUstate(state)
            self.fmu.freeFMUstate(state)
        return bytes(data)

    def restore(self, data):
        if self.fmi3:
            state = self.fmu.deserializeFMUState(data)
            self.fmu.setFMUState(state)
            self.fmu.freeFMUState(state)
        else:
            state = self.fmu.deSerializeFMUstate(data)
            self.fmu.setFMUstate(state)
            self.fmu.freeFMUstate(state)

    def free(self):
        self.fmu.freeInstance()


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
@pytest.mark.parametrize("name", sorted(DRIVE))
def test_restored_from_bytes_in_a_new_instance_continues_exactly(standard, name, unzipped):
    md = read_model_description(str(fmu_path(standard, name)))
    assert md.coSimulation.canSerializeFMUstate and md.coSimulation.canGetAndSetFMUstate

    reference = Slave(standard, name, unzipped, "reference")
    reference.initialize()
    run = [reference.step(k) for k in range(STEPS)]
    reference.free()
    assert run[SAVE_AT] != run[-1], "the drive must move the outputs"

    a = Slave(standard, name, unzipped, "a")
    a.initialize()
    for k in range(SAVE_AT):
        assert a.step(k) == run[k]
    data = a.serialize()
    assert data[:8] == b"FMUSTATE"
    # The original goes on after serializing, undisturbed.
    for k in range(SAVE_AT, STEPS):
        assert a.step(k) == run[k], f"{standard} {name}: original, step {k}"
    a.free()

    b = Slave(standard, name, unzipped, "b")  # instantiated, never initialized
    b.restore(data)
    for k in range(SAVE_AT, STEPS):
        assert b.step(k) == run[k], f"{standard} {name}: restored, step {k}"
    b.free()


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
def test_foreign_and_damaged_states_are_refused(standard, unzipped):
    leg = Slave(standard, "PatientLeg", unzipped, "leg")
    leg.initialize()
    leg.step(0)
    foreign = leg.serialize()
    robot = Slave(standard, "KneeRobot", unzipped, "robot")
    robot.initialize()
    robot.step(0)
    own = robot.serialize()
    damaged = bytearray(own)
    damaged[len(own) // 2] ^= 0x40
    for data in (foreign, own[:-3], bytes(damaged)):
        with pytest.raises(FMICallException):
            robot.restore(data)
    # The refusals changed nothing: the robot goes on as a twin that never saw them.
    twin = Slave(standard, "KneeRobot", unzipped, "twin")
    twin.initialize()
    twin.step(0)
    for k in range(1, 50):
        assert robot.step(k) == twin.step(k)
    for s in (leg, robot, twin):
        s.free()
