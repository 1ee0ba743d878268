# Type stubs of the package hevsim (python/hevsim/__init__.py and the extension hevsim._core).
import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

PathLike = Union[str, "os.PathLike[str]"]
ArrayLike = Sequence[float]
CycleArg = Union[PathLike, Tuple[ArrayLike, ArrayLike], Tuple[ArrayLike, ArrayLike, ArrayLike], Mapping[str, ArrayLike]]
Json = Any  # a dict, list, str, int, float, bool or None, as the CLI's --json

class DataError(ValueError):
    message: str
    file: Optional[str]
    line: Optional[int]
    key: Optional[str]
    def __init__(self, message: str, file: Optional[str] = ..., line: Optional[int] = ..., key: Optional[str] = ...) -> None: ...

class Vehicle:
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def architecture(self) -> str: ...
    @property
    def file(self) -> os.PathLike[str]: ...
    @property
    def overrides(self) -> Dict[str, Union[float, bool]]: ...
    @property
    def dimensioning(self) -> Optional[os.PathLike[str]]: ...
    def key_figures(self) -> Dict[str, Json]: ...

class CycleRun:
    summary: Dict[str, Json]
    series: Dict[str, np.ndarray]
    def dataframe(self) -> Any: ...  # pandas.DataFrame

class SweepRow:
    variant: int
    cycle: str
    values: List[float]
    ok: bool
    error: str
    fuel_g: float
    fuel_l_per_100km: float
    co2_g_per_km: float
    soc_end: float
    delta_soc: float
    trace_error_max_kmh: float
    trace_missed_s: float
    engine_starts: int

class SweepSpec:
    @property
    def file(self) -> os.PathLike[str]: ...
    @property
    def vehicle(self) -> os.PathLike[str]: ...
    @property
    def cycles(self) -> List[os.PathLike[str]]: ...
    @property
    def soc_start(self) -> float: ...
    @property
    def parameters(self) -> List[str]: ...
    @property
    def variant_values(self) -> List[List[float]]: ...
    @property
    def runs(self) -> int: ...

class SweepResult:
    csv: str
    json: Dict[str, Json]
    json_text: str
    rows: List[SweepRow]
    seconds: float
    def dataframe(self) -> Any: ...  # pandas.DataFrame

def load_vehicle(name_or_path: PathLike, overrides: Optional[Mapping[str, Union[float, int, bool]]] = ..., *,
                 lift_limits: bool = ..., dimensioning: Optional[PathLike] = ...) -> Vehicle: ...
def run_cycle(vehicle: Union[Vehicle, PathLike], cycle: CycleArg, *, soc_start: float = ..., engine_temp_c: float = ...,
              dt_s: float = ..., repeat: int = ..., mass_kg: Optional[float] = ..., record: bool = ...,
              name: str = ...) -> CycleRun: ...
def fuel(vehicle: Union[Vehicle, PathLike], cycle: Optional[PathLike] = ..., *, matrix: bool = ...,
         method: Union[None, str, Sequence[str]] = ..., soc: Optional[Sequence[float]] = ...,
         engine_temp_c: Optional[float] = ..., soc_tolerance: Optional[float] = ..., max_repeats: Optional[int] = ...,
         multicycle_soc: Optional[float] = ..., balanced_tolerance: Optional[float] = ..., dt_s: float = ...,
         mass_kg: Optional[float] = ..., matrix_file: Optional[PathLike] = ...) -> Dict[str, Json]: ...
def perf(vehicle: Union[Vehicle, PathLike], test: str, *, from_kmh: Optional[float] = ..., to_kmh: Optional[float] = ...,
         speed_kmh: Optional[float] = ..., mass_kg: Optional[float] = ..., soc_start: Optional[float] = ...,
         engine_temp_c: Optional[float] = ..., dt_s: Optional[float] = ..., tests: Optional[PathLike] = ...) -> Json: ...
def transmission(vehicle: Union[Vehicle, PathLike], *, diagram: bool = ..., wheel_radius_m: Optional[float] = ...,
                 engine_rpm: float = ..., vehicle_kmh: float = ...) -> Dict[str, Json]: ...
def load_sweep(spec: PathLike) -> SweepSpec: ...
def sweep(spec: PathLike, client: Any = ..., *, workers: Optional[int] = ..., out: Optional[PathLike] = ...,
          progress: Union[bool, Callable[[int, int], None]] = ...) -> SweepResult: ...
def shipped_vehicles() -> List[str]: ...
def shipped_cycles() -> List[str]: ...
def data_dir() -> os.PathLike[str]: ...
