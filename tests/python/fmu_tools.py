"""Small helpers shared by the fmpy tests: logical (array) variables over
FMI 2 scalars and FMI 3 arrays, and a fixed-step Jacobi co-simulation written
with fmpy's low-level API that follows our system description (.ssd)."""

import json
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

_INDEXED = re.compile(r"^(.*)\[(\d+)\]$")


class Unit:
    """One FMU instance with access to its variables by logical name."""

    def __init__(self, fmu_path, instance_name):
        self.path = str(fmu_path)
        self.md = read_model_description(self.path)
        self.version = int(self.md.fmiVersion[0])
        self.dir = extract(self.path)
        cls = FMU2Slave if self.version == 2 else FMU3Slave
        self.fmu = cls(
            guid=self.md.guid if self.version == 2 else self.md.instantiationToken,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        # logical variables: name -> (type, [vr...]) for FMI 2, (type, vr, n) for FMI 3
        self.vars = {}
        for v in self.md.modelVariables:
            if self.version == 2:
                m = _INDEXED.match(v.name)
                name = m.group(1) if m else v.name
                self.vars.setdefault(name, (v.type, []))[1].append(v.valueReference)
            else:
                n = 1
                if v.dimensions:
                    n = int(v.dimensions[0].start)
                self.vars[v.name] = (v.type, [v.valueReference], n)

    def instantiate(self):
        self.fmu.instantiate()

    def close(self):
        try:
            self.fmu.terminate()
        except Exception:
            pass
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)

    def get(self, name):
        entry = self.vars[name]
        ty, vrs = entry[0], entry[1]
        if self.version == 2:
            if ty == "Real":
                return np.array(self.fmu.getReal(vrs))
            if ty == "Integer":
                return np.array(self.fmu.getInteger(vrs))
            return np.array(self.fmu.getBoolean(vrs))
        n = entry[2]
        if ty == "Float64":
            return np.array(self.fmu.getFloat64(vrs, nValues=n))
        if ty == "Int32":
            return np.array(self.fmu.getInt32(vrs, nValues=n))
        return np.array(self.fmu.getBoolean(vrs, nValues=n))

    def set(self, name, values):
        entry = self.vars[name]
        ty, vrs = entry[0], entry[1]
        values = np.atleast_1d(values).tolist()
        if self.version == 2:
            if ty == "Real":
                self.fmu.setReal(vrs, [float(x) for x in values])
            elif ty == "Integer":
                self.fmu.setInteger(vrs, [int(x) for x in values])
            else:
                self.fmu.setBoolean(vrs, [bool(x) for x in values])
        else:
            if ty == "Float64":
                self.fmu.setFloat64(vrs, [float(x) for x in values])
            elif ty == "Int32":
                self.fmu.setInt32(vrs, [int(x) for x in values])
            else:
                self.fmu.setBoolean(vrs, [bool(x) for x in values])

    def set_parameters(self, params):
        for name, value in params.items():
            self.set(name, value)

    def enter_init(self, stop_time):
        if self.version == 2:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop_time)

    def exit_init(self):
        self.fmu.exitInitializationMode()

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)


def read_ssd(path):
    """Components {name: source} and connections [(src, out, dst, in)] of an .ssd."""
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    root = ET.parse(path).getroot()
    comps = {c.get("name"): c.get("source") for c in root.iterfind(".//ssd:Component", ns)}
    conns = [
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in root.iterfind(".//ssd:Connection", ns)
    ]
    return comps, conns


def jacobi(fmu_dir, run_dir, record=("projectile.contact.force_N", "sensor.gauge.force_N")):
    """Couple the units of `fmu_dir/system.ssd` with fixed-step Jacobi, using the
    parameters and coupling settings `hail run` recorded in `run_dir/parameters.json`.
    Returns (times, rows, names): the scalar outputs `record` ("unit.variable")
    sampled after every step."""
    fmu_dir = Path(fmu_dir)
    setup = json.loads((Path(run_dir) / "parameters.json").read_text())
    comps, conns = read_ssd(fmu_dir / "system.ssd")
    units = {name: Unit(fmu_dir / src, name) for name, src in comps.items()}
    h = setup["coupling"]["step_s"]
    multiple = setup["coupling"]["multiples"]
    end = setup["run"]["end_time_s"]
    n_steps = int(round(end / h))
    record = list(record)
    try:
        for name, u in units.items():
            u.instantiate()
            u.set_parameters(setup["parameters"][name])
            u.enter_init(end)
        for src, out, dst, inp in conns:
            units[dst].set(inp, units[src].get(out))
        for u in units.values():
            u.exit_init()
        times, rows = [], []

        def sample(t):
            times.append(t)
            rows.append([units[r.split(".", 1)[0]].get(r.split(".", 1)[1])[0] for r in record])

        sample(0.0)
        for k in range(n_steps):
            t = k * h
            # Jacobi: all outputs at t, then all inputs, then every unit due at t steps
            values = {(src, out): units[src].get(out) for src, out, _, _ in conns}
            for src, out, dst, inp in conns:
                if k % multiple[dst] == 0:
                    units[dst].set(inp, values[(src, out)])
            for name, u in units.items():
                m = multiple[name]
                if k % m == 0:
                    u.step(t, m * h)
            sample((k + 1) * h)
        return np.array(times), np.array(rows), record
    finally:
        for u in units.values():
            u.close()
