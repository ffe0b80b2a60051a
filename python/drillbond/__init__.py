"""drillbond: drillstring vibration models as bond graphs, from Python.

    import drillbond
    model = drillbond.load("models/rlc.xml", set={"R": 1.0})
    result = model.simulate(t_end=5)
    result.time, result["q"], result.units["q"], result.to_pandas()
    model.modes(orders=[1, 3])
    drillbond.sweep("models/rlc.xml", ranges={"R": [0.5, 1, 2]}, analysis="modes")

Reference: docs/python.md.
"""
import os

import numpy as np

from . import _core
from .errors import ModelError, SweepError
from ._sweep import sweep

__all__ = ["load", "Model", "Result", "ModeTable", "ModelError", "SweepError", "sweep", "component_types",
           "describe_component", "integrators"]


def _set_strings(overrides):
    """{name: value} -> ["name=value"] as the CLI's --set takes them (a str value is an expression)."""
    out = []
    for name, value in (overrides or {}).items():
        if isinstance(value, str):
            out.append(f"{name}={value}")
        else:
            out.append(f"{name}={_core.format_double(float(value))}")
    return out


def load(source, set=None):  # noqa: A002 (the contract's name)
    """Load a model from a file path or from XML text, with parameter overrides {name: value}.

    Raises ModelError (file, line, message) for a bad model or an unknown parameter.
    """
    if isinstance(source, os.PathLike):
        source = os.fspath(source)
    if not isinstance(source, str):
        raise TypeError(f"load() takes a path or XML text, not {type(source).__name__}")
    is_text = source.lstrip().startswith("<")
    if not is_text and not os.path.isfile(source):
        raise FileNotFoundError(f"no model file {source!r}")
    return Model(_core.load(source, is_text, _set_strings(set)), dict(set or {}))


class Model:
    """A parsed and built model. Its attributes describe it; simulate(), modes(), equations() use it."""

    def __init__(self, core, overrides):
        self._core = core
        self.overrides = overrides

    name = property(lambda self: self._core.name, doc="the <model name>")
    file = property(lambda self: self._core.file, doc='the file it was read from ("<string>" for XML text)')
    parameters = property(lambda self: dict(self._core.parameters),
                          doc="{name: value} of every parameter, overrides applied")
    parameter_units = property(lambda self: dict(self._core.parameter_units),
                               doc='{name: unit} of the top-level <parameter>s ("" when not given)')
    components = property(lambda self: list(self._core.components),
                          doc="the <component>s and <element>s: dicts of kind, id, type, line, attributes")
    simulation = property(lambda self: dict(self._core.simulation), doc="the <simulation> settings")
    notes = property(lambda self: list(self._core.notes), doc="facts the components report (buckling, ...)")
    states = property(lambda self: list(self._core.states), doc="names of the physical states")
    cases = property(lambda self: list(self._core.cases), doc="names of the <case>s")

    @property
    def outputs(self):
        """{probe name: unit} in column order."""
        return dict(zip(self._core.probe_names, self._core.probe_units))

    def equations(self):
        """The causal assignment and state equations, as `drillbond equations` prints them."""
        return self._core.equations()

    def simulate(self, t_end=None, dt_out=None, integrator=None, accuracy=None, max_step=None, events=None, out=None):
        """Integrate the model; None keeps the model's <simulation> setting.

        Releases the GIL; Ctrl-C stops the run and raises KeyboardInterrupt. With `out` a folder,
        also writes results.csv, energy.csv and run.json there, as `drillbond simulate -o` does.
        A run that stops early (non-finite state, accuracy failure) returns a Result with
        ok False and its message; the arrays hold the samples before the stop.
        """
        raw = self._core.simulate(t_end, dt_out, integrator, accuracy, max_step, events,
                                  os.fspath(out) if out is not None else "")
        return Result(raw)

    def modes(self, orders=None):
        """Natural frequencies and damping of the model linearised at its initial state.

        One row per mechanical mode, as `drillbond modes` lists them: mode, frequency_hz,
        damping_ratio, kind, oscillatory, eigenvalue, and for each order k in `orders`
        critical_rpm_<k>x = 60 f / k (NaN for a mode that does not oscillate).
        """
        raw = self._core.modes([int(k) for k in (orders or [])])
        return ModeTable([ModeRow(r) for r in raw["rows"]], raw["neutral_states"], raw["analytic_jacobian"])

    def __repr__(self):
        return f"<drillbond.Model {self.name!r} from {self.file!r}, {len(self.parameters)} parameters>"


class Result:
    """Results of one run: `time` and `result[probe]` are numpy arrays; units in `units`."""

    def __init__(self, raw):
        self.columns = list(raw["names"])  # "time", then the probes
        self._data = dict(raw["columns"])
        self.units = dict(raw["units"])
        self.ok = bool(raw["ok"])
        self.status = "complete" if self.ok else "partial"
        self.message = raw["message"]
        self.stats = dict(raw["stats"])
        self.energy_max_relative_residual = raw["energy_max_relative_residual"]
        self.energy_final_residual = raw["energy_final_residual"]
        self.parameters = dict(raw["parameters"])
        self.simulation = dict(raw["simulation"])
        self.notes = list(raw["notes"])

    @property
    def time(self):
        return self._data["time"]

    def __getitem__(self, name):
        try:
            return self._data[name]
        except KeyError:
            raise KeyError(f"no column {name!r} (columns: {', '.join(self.columns)})") from None

    def __contains__(self, name):
        return name in self._data

    def keys(self):
        return list(self.columns)

    def to_pandas(self):
        """A DataFrame with one column per result column; `df.attrs["units"]` = {column: unit}."""
        import pandas as pd

        df = pd.DataFrame({c: self._data[c] for c in self.columns})
        df.attrs["units"] = dict(self.units)
        return df

    def __repr__(self):
        return (f"<drillbond.Result {self.status}, {len(self.time)} samples, columns {self.columns}>")


class ModeRow(dict):
    """One mode: a dict whose keys also read as attributes (row["frequency_hz"], row.frequency_hz)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


class ModeTable(list):
    """The rows of model.modes(); table["frequency_hz"] is that column as a numpy array."""

    def __init__(self, rows, neutral_states=0, analytic_jacobian=False):
        super().__init__(rows)
        self.neutral_states = neutral_states  # zero-eigenvalue states, not listed (e.g. a contact in its clearance)
        self.analytic_jacobian = analytic_jacobian

    def __getitem__(self, key):
        if isinstance(key, str):
            return np.array([row[key] for row in self])
        return super().__getitem__(key)

    def to_pandas(self):
        import pandas as pd

        return pd.DataFrame([dict(r) for r in self])


def component_types():
    """{type: summary} of every component type."""
    return dict(_core.component_types())


def describe_component(type_name):
    """One component type's parameters, ports and outputs, as `drillbond components TYPE` prints them."""
    return _core.describe_component(type_name)


def integrators():
    """The integrator names simulate(integrator=...) accepts."""
    return list(_core.integrators())
