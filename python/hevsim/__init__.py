"""hevsim: the hybrid-electric powertrain simulator, from Python.

The same simulator as the command-line tool ``hevsim`` (a C++ extension, ``hevsim._core``):
the same vehicles, cycles and data files, and the same results to the last digit (every
summary is the one ``hevsim ... --json`` prints, converted to Python objects).

    >>> import hevsim
    >>> car = hevsim.load_vehicle("reference-hev", overrides={"battery.parallel_strings": 1})
    >>> run = hevsim.run_cycle(car, "nedc", soc_start=0.6)
    >>> run.summary["fuel_l_per_100km"], run.series["soc"][-1]

Runs release the GIL while they step, so threads run cycles in parallel. Sweeps run on a
dask.distributed cluster: :func:`sweep` (and ``python3 -m hevsim.sweep SPEC``). Bad input
raises :class:`DataError` with the file, line and key it names.
"""

import os as _os
from dataclasses import dataclass as _dataclass, field as _field
from typing import Any as _Any, Dict as _Dict, Mapping as _Mapping, Optional as _Optional

from ._errors import DataError
from . import _core
from ._core import Vehicle, SweepRow, SweepSpec

__all__ = ["DataError", "Vehicle", "CycleRun", "SweepRow", "SweepSpec", "SweepResult", "load_vehicle", "run_cycle",
           "fuel", "perf", "transmission", "sweep", "load_sweep", "shipped_vehicles", "shipped_cycles", "data_dir"]


def load_vehicle(name_or_path, overrides: _Optional[_Mapping[str, _Any]] = None, *, lift_limits: bool = False,
                 dimensioning=None) -> Vehicle:
    """Loads a vehicle: a shipped name (``"reference-hev"``), a ``vehicle.toml`` or a folder holding one.

    ``overrides`` maps data paths ``"ROLE.KEY"`` to values, as the ``[variants]`` of a sweep
    spec: ROLE is ``vehicle`` (vehicle.toml) or a file key of vehicle.toml (``engine``,
    ``generator``, ``traction_motor``, ``battery``, ``transmission``, ``control``, ``driver``),
    KEY the dotted path of an existing number (or true/false) there, a 0-based index reaching
    into an array of tables (``"transmission.drag.0.constant_nm"``). The vehicle is loaded whole
    with the values in place, so a value changes results exactly as the same value written into
    a copy of the file would; the loaders' checks see it.

    ``lift_limits=True``: the vehicle of a dimensioning run, as the CLI's ``--lift-limits``
    (the machines' and the battery's limits lifted as data/tests/dimensioning.toml says, or the
    definition file ``dimensioning``); not together with ``overrides``.

    Returns an immutable :class:`Vehicle`. Raises :class:`DataError`: an unknown path (its
    ``key`` the path), a value or file the loaders refuse (``file``, ``line``, ``key``).
    """
    items = []
    for path, value in (overrides or {}).items():
        if isinstance(value, bool):
            items.append((str(path), value))
        else:
            try:
                items.append((str(path), float(value)))
            except (TypeError, ValueError):
                raise DataError(f"{path}: expected a number or true/false, found {value!r}", key=str(path)) from None
    return _core.load_vehicle(name_or_path, items, bool(lift_limits),
                              None if dimensioning is None else _os.fspath(dimensioning))


def _vehicle(v) -> Vehicle:
    return v if isinstance(v, Vehicle) else load_vehicle(v)


def _cycle_csv(cycle):
    """(name, CSV text) of a cycle given as arrays: (time_s, speed_kmh[, grade_percent]) or a mapping."""
    if isinstance(cycle, _Mapping) or hasattr(cycle, "columns"):
        cols = [cycle["time_s"], cycle["speed_kmh"]]
        if "grade_percent" in cycle:
            cols.append(cycle["grade_percent"])
    else:
        cols = list(cycle)
        if len(cols) not in (2, 3):
            raise DataError("cycle: expected a name, a CSV path, or arrays (time_s, speed_kmh[, grade_percent])",
                            key="cycle")
    cols = [list(c) for c in cols]
    if len({len(c) for c in cols}) != 1:
        raise DataError(f"cycle: the arrays differ in length ({', '.join(str(len(c)) for c in cols)})", key="cycle")
    header = "time_s,speed_kmh" + (",grade_percent" if len(cols) == 3 else "")
    # repr() of a float is its shortest exact decimal: the C++ reads back the same doubles (NaN and
    # infinities print as nan and inf, which the cycle reader refuses with their line).
    lines = [header] + [",".join(repr(float(x)) for x in row) for row in zip(*cols)]
    return "\n".join(lines) + "\n"


@_dataclass(frozen=True)
class CycleRun:
    """A drive-cycle run: ``summary`` (the dict ``hevsim cycle --json`` prints) and ``series``
    (one NumPy array per time-series column, named with its unit as in ``timeseries.csv``:
    ``time_s``, ``speed_kmh``, ``soc``, ``battery_power_w``, ...; empty without ``record``)."""

    summary: _Dict[str, _Any]
    series: _Dict[str, _Any] = _field(repr=False)

    def dataframe(self):
        """The series as a pandas DataFrame (needs pandas: Debian's python3-pandas)."""
        import pandas
        return pandas.DataFrame(self.series)


def run_cycle(vehicle, cycle, *, soc_start: float = 0.6, engine_temp_c: float = 20.0, dt_s: float = 0.01,
              repeat: int = 1, mass_kg: _Optional[float] = None, record: bool = True,
              name: str = "arrays") -> CycleRun:
    """One drive-cycle run, as ``hevsim cycle VEHICLE CYCLE`` (its options by the same names).

    ``vehicle``: a :class:`Vehicle` (or a name or path, loaded without overrides). ``cycle``: a
    shipped name (``"nedc"``), a CSV path (``time_s,speed_kmh[,grade_percent]``), or arrays
    ``(time_s, speed_kmh[, grade_percent])`` or a mapping (a DataFrame) with those keys, checked
    by the CSV file's rules (``name`` is then the cycle's name in the summary). ``soc_start``
    0..1, ``engine_temp_c`` the coolant at the start (20 C: a cold start), ``dt_s`` the fixed
    step (0.001 ... 0.02 s), ``repeat`` the cycle back to back, ``mass_kg`` instead of the test
    mass, ``record`` keeps the 10 Hz time series. The GIL is released while it runs.
    """
    v = _vehicle(vehicle)
    if isinstance(cycle, (str, _os.PathLike)):
        args = (_os.fspath(cycle), None)
    else:
        args = (str(name), _cycle_csv(cycle))
    summary, series = _core.run_cycle(v, args[0], args[1], float(soc_start), float(engine_temp_c), float(dt_s),
                                      int(repeat), None if mass_kg is None else float(mass_kg), bool(record))
    return CycleRun(summary, series if record else {})


def fuel(vehicle, cycle: _Optional[str] = None, *, matrix: bool = False, method=None, soc=None,
         engine_temp_c: _Optional[float] = None, soc_tolerance: _Optional[float] = None,
         max_repeats: _Optional[int] = None, multicycle_soc: _Optional[float] = None,
         balanced_tolerance: _Optional[float] = None, dt_s: float = 0.01, mass_kg: _Optional[float] = None,
         matrix_file=None) -> _Dict[str, _Any]:
    """Fuel corrected to zero battery balance, as ``hevsim fuel VEHICLE [CYCLE] --json``.

    ``cycle``: a fuel-matrix entry (``"ec-city"``, ``"us-combined"``, ...), a shipped cycle or a
    CSV; or ``matrix=True`` for the whole matrix (``matrix_file``, default
    data/tests/fuel_matrix.toml). ``method``: ``"regression"``, ``"multicycle"``, ``"balanced"``,
    ``"all"`` or a list of them; ``soc``: the regression's start SOCs; the other arguments as the
    CLI's options. Returns the dict the CLI prints.
    """
    methods = [] if method is None else [method] if isinstance(method, str) else list(method)
    return _core.fuel(_vehicle(vehicle), None if cycle is None else _os.fspath(cycle), bool(matrix), methods,
                      [float(s) for s in (soc or [])], engine_temp_c, soc_tolerance, max_repeats, multicycle_soc,
                      balanced_tolerance, float(dt_s), mass_kg,
                      None if matrix_file is None else _os.fspath(matrix_file))


def perf(vehicle, test: str, *, from_kmh: _Optional[float] = None, to_kmh: _Optional[float] = None,
         speed_kmh: _Optional[float] = None, mass_kg: _Optional[float] = None, soc_start: _Optional[float] = None,
         engine_temp_c: _Optional[float] = None, dt_s: _Optional[float] = None, tests=None):
    """A performance test, as ``hevsim perf VEHICLE TEST --json``: ``test`` is ``"accel"``
    (``from_kmh``, ``to_kmh``), ``"top-speed"``, ``"grade"`` (``speed_kmh``), ``"takeoff"``,
    ``"traction"`` or ``"summary"`` (a list of rows); conditions default to the test file's
    (``tests``, default data/tests/performance.toml). Returns what the CLI prints."""
    return _core.perf(_vehicle(vehicle), str(test), from_kmh, to_kmh, speed_kmh, mass_kg, soc_start, engine_temp_c,
                      dt_s, None if tests is None else _os.fspath(tests))


def transmission(vehicle, *, diagram: bool = False, wheel_radius_m: _Optional[float] = None,
                 engine_rpm: float = 4000.0, vehicle_kmh: float = 100.0) -> _Dict[str, _Any]:
    """The transmission's modes and derived figures, as ``hevsim transmission VEHICLE --json``
    (``diagram=True``: the speed-ratio diagram of the thesis' fig. 3.3). Of the vehicle as
    loaded, its overrides included."""
    return _core.transmission(_vehicle(vehicle), bool(diagram), wheel_radius_m, float(engine_rpm), float(vehicle_kmh))


def load_sweep(spec) -> SweepSpec:
    """Loads a sweep spec (the TOML of ``hevsim sweep``) and expands its variants as the C++ does."""
    return _core.load_sweep(spec)


def shipped_vehicles():
    """The names of the shipped vehicles (data/vehicles/)."""
    return _core.shipped_vehicles()


def shipped_cycles():
    """The names of the shipped drive cycles (data/cycles/)."""
    return _core.shipped_cycles()


def data_dir():
    """The data folder: $HEVSIM_DATA, else the repository's data/."""
    return _core.data_dir()


from ._dask import SweepResult, sweep  # noqa: E402  (hevsim._dask uses the names above)
