# Type stubs for concur (the Python face of the C++ library); see __init__.py
# for what each function returns.
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
KIND_NAMES: Dict[int, str]
TIE_NAMES: Dict[int, str]

Number = Union[int, float, str, Any]  # also fractions.Fraction and numpy scalars
Grasp = Mapping[str, Any]  # {"id": any, "mu": Number, "contacts": [{"position", "normal", "mu"?} x 3]}
ArrayLike = npt.ArrayLike

def judge(grasp: Grasp, outward_normals: bool = ..., certificate: bool = ...) -> Dict[str, Any]: ...
def judge_line(line: str, as_double: bool = ..., outward_normals: bool = ...) -> str: ...
def judge_file_range(input: Union[str, os.PathLike], start: int, end: int, output: Union[str, os.PathLike],
                     as_double: bool = ..., outward_normals: bool = ..., fast: bool = ...,
                     threads: int = ...) -> Tuple[int, int, np.ndarray]: ...
def draw(grasp: Grasp, name: Optional[str] = ..., outward_normals: bool = ...) -> str: ...
def judge_batch(positions: ArrayLike, normals: ArrayLike, mu: ArrayLike, outward_normals: bool = ...,
                fast: bool = ..., threads: int = ..., critical: bool = ...,
                certificate: bool = ...) -> Dict[str, Union[np.ndarray, List[Optional[str]], List[Optional[Dict[str, Any]]]]]: ...
def critical_mu(grasp: Grasp, outward_normals: bool = ..., digits: int = ...) -> Dict[str, Any]: ...
def profile(grasp: Grasp, outward_normals: bool = ..., digits: int = ...) -> Dict[str, Any]: ...
def critical_mu_batch(positions: ArrayLike, normals: ArrayLike, mu: ArrayLike, outward_normals: bool = ...,
                      samples: Optional[ArrayLike] = ..., threads: int = ...) -> Dict[str, Union[np.ndarray, List[Optional[str]]]]: ...
def probability_force_closure(mu_star: ArrayLike, distribution: str, *params: float) -> np.ndarray: ...
