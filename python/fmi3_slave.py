"""An FMI 3.0 Co-Simulation instance behind the calls this project's FMI 2.0 masters make on
FMPy's FMU2Slave (python/drilling_system.py's `master`, python/asst_fmu.py's `Instance`), so that
the same master runs fmu/fmi3/*.fmu: setupExperiment's times go to fmi3EnterInitializationMode,
Real and Integer are Float64 and Int32, fmi2GetFMUstate is fmi3GetFMUState, and so on. FMI 3.0
Co-Simulation has no input derivatives (docs/fmi3.md): setRealInputDerivatives refuses, so a
master that passes them cannot be run on it by mistake.

`FMU3AsFMU2(md, unzipdir, name, early_return=False, event_mode=False)`; `doStep` returns what
fmi3DoStep hands back (eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime).
"""

from __future__ import annotations

from fmpy.fmi3 import FMU3Slave


class FMU3AsFMU2:
    def __init__(self, md, unzipdir: str, name: str, early_return: bool = False, event_mode: bool = False):
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=str(unzipdir),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.early_return, self.event_mode = early_return, event_mode
        self.times = (0.0, None)

    def instantiate(self, loggingOn: bool = False, logMessage=None):
        self.fmu.instantiate(loggingOn=loggingOn, eventModeUsed=self.event_mode,
                             earlyReturnAllowed=self.early_return, logMessage=logMessage)

    def setupExperiment(self, tolerance=None, startTime=0.0, stopTime=None):
        self.times = (startTime, stopTime)

    def enterInitializationMode(self):
        start, stop = self.times
        self.fmu.enterInitializationMode(startTime=start, stopTime=stop)

    def exitInitializationMode(self):
        self.fmu.exitInitializationMode()
        if self.event_mode:
            # Event mode after initialization (FMI 3.0, section 2.3.3): nothing to update.
            while self.fmu.updateDiscreteStates()[0]:
                pass
            self.fmu.enterStepMode()

    def setReal(self, vr, values):
        self.fmu.setFloat64(vr, values)

    def setInteger(self, vr, values):
        self.fmu.setInt32(vr, values)

    def getReal(self, vr):
        return self.fmu.getFloat64(vr)

    def getInteger(self, vr):
        return self.fmu.getInt32(vr)

    def getRealOutputDerivatives(self, vr, order):
        return self.fmu.getOutputDerivatives(vr, order)

    def setRealInputDerivatives(self, vr, order, values):
        raise NotImplementedError("FMI 3.0 Co-Simulation has no input derivatives (docs/fmi3.md)")

    def doStep(self, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint=True):
        return self.fmu.doStep(currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)

    def getFMUstate(self):
        return self.fmu.getFMUState()

    def setFMUstate(self, state):
        self.fmu.setFMUState(state)

    def freeFMUstate(self, state):
        self.fmu.freeFMUState(state)

    def terminate(self):
        self.fmu.terminate()

    def freeInstance(self):
        self.fmu.freeInstance()


def slave(md, unzipdir: str, name: str, fmu2_slave):
    """FMPy's FMU2Slave (`fmu2_slave`) for an FMI 2.0 description, FMU3AsFMU2 for an FMI 3.0 one."""
    if md.fmiVersion.startswith("3"):
        return FMU3AsFMU2(md, unzipdir, name)
    return fmu2_slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=name)
