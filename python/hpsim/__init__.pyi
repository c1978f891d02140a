# Type stubs of the hpsim package (the compiled hpsim._hpsim and hpsim/__init__.py).
import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union, overload

import numpy
import numpy.typing
import pandas

Quantity = Union[float, str]  # SI number, or text with a unit: "5 s", "1 ms"
SetValue = Union[str, float, int, bool]
PathLike = Union[str, os.PathLike]
Array = numpy.typing.NDArray[numpy.float64]

class HpsimError(RuntimeError): ...

class NetlistError(HpsimError):
    file: str
    line: int
    column: int
    reason: str

class SimulationError(HpsimError):
    time: Optional[float]
    culprits: List[str]

class PluginError(HpsimError): ...

class Parameter:
    name: str
    value: Any
    unit: str
    text: str
    description: str
    kind: str
    bounds: Optional[Tuple[float, float]]

class Mode:
    eigenvalue: complex
    frequency: float
    damping_ratio: float
    participation: List[Tuple[str, float]]

class Linearization:
    time: float
    modes: List[Mode]
    A: Array
    B: Array
    C: Array
    D: Array
    states: List[str]
    inputs: List[str]
    outputs: List[str]
    discrete: bool
    sample_time: float
    def modes_table(self) -> pandas.DataFrame: ...

class Result:
    time: Array
    names: List[str]
    units: Dict[str, str]
    stats: Dict[str, Any]
    model_name: str
    values: Array
    def __getitem__(self, name: str) -> Array: ...
    def __contains__(self, name: str) -> bool: ...
    def __len__(self) -> int: ...
    def to_pandas(self) -> pandas.DataFrame: ...
    @overload
    def metrics(
        self,
        specs: Union[str, Sequence[str]],
        *,
        from_: Optional[Quantity] = ...,
        period: float = ...,
        velocity: float = ...,
    ) -> Dict[str, float]: ...
    @overload
    def metrics(
        self,
        specs: Union[str, Sequence[str]],
        *,
        from_: Optional[Quantity] = ...,
        period: float = ...,
        velocity: float = ...,
        units: bool,
    ) -> Dict[str, Any]: ...

class Model:
    name: str
    file: str
    parameters: Dict[str, Parameter]
    outputs: Dict[str, str]
    settings: Dict[str, Any]
    components: Dict[str, str]
    def run(
        self,
        *,
        t_end: Optional[Quantity] = ...,
        output_interval: Optional[Quantity] = ...,
        max_wall: Optional[Quantity] = ...,
        strict: Optional[bool] = ...,
        set: Optional[Dict[str, SetValue]] = ...,
    ) -> Result: ...
    def linearize(
        self,
        *,
        inputs: Sequence[str] = ...,
        outputs: Sequence[str] = ...,
        discrete: Optional[Quantity] = ...,
        set: Optional[Dict[str, SetValue]] = ...,
    ) -> Linearization: ...
    def parameters_table(self) -> pandas.DataFrame: ...

class Study:
    name: str
    file: str
    cases: List[str]
    variants: List[str]
    metrics: List[str]
    def __init__(self, path: PathLike) -> None: ...
    def run(
        self,
        jobs: int = ...,
        output: Optional[PathLike] = ...,
        *,
        resume: bool = ...,
        strict: bool = ...,
        max_wall: Optional[Quantity] = ...,
        progress: Optional[Callable[[Dict[str, Any]], None]] = ...,
        messages: Optional[Callable[[str], None]] = ...,
        quiet: bool = ...,
    ) -> pandas.DataFrame: ...

def load(
    path: PathLike,
    set: Optional[Dict[str, SetValue]] = ...,
    *,
    t_end: Optional[Quantity] = ...,
    output_interval: Optional[Quantity] = ...,
    max_wall: Optional[Quantity] = ...,
    strict: bool = ...,
) -> Model: ...
def load_string(
    text: str, path: PathLike = ..., set: Optional[Dict[str, SetValue]] = ..., **options: Any
) -> Model: ...
def load_plugin(path: PathLike) -> List[str]: ...
def list_components() -> Dict[str, str]: ...
def describe(name: str, markdown: bool = ...) -> str: ...
