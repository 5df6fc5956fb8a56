"""Photographs into color pastel, pencil, colored pencil and charcoal drawings, on OpenCL.

    import pastel
    drawing = pastel.render(photo, style="pencil", outline=0.8)   # photo: H x W x 3 uint8 array

Arrays are H x W (grey) or H x W x 1/3/4 (RGB order; where alpha is below 1 the paper shows through) of uint8,
uint16 or float32 (clamped to [0, 1]), in any layout and byte order (copied where the rows are not packed);
the drawing is H x W x 3 of the same dtype. Any `pastel render` flag is a keyword, its dashes as underscores
(``lic_length=8``, ``palette="artist-24"``, ``transparency=[0.2, 0.5]``, ``darker=True``).
"""

from __future__ import annotations

import numbers
import operator
import threading
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from ._pastel import Error, InvalidArgument, Renderer as _Renderer, devices, palettes, presets, styles, version

__version__ = version()
__all__ = ["Error", "InvalidArgument", "Renderer", "render", "devices", "presets", "palettes", "styles", "__version__"]


_DTYPES = (np.dtype(np.uint8), np.dtype(np.uint16), np.dtype(np.float32))


def _as_photo(photo: Any) -> np.ndarray:
    """The photo as an array the extension reads: native byte order, strides in whole samples."""
    if photo is None or isinstance(photo, (str, bytes, int, float, complex)):
        raise TypeError(f"the photo must be an array (H x W, or H x W x 1, 3 or 4), not {type(photo).__name__}")
    array = np.asarray(photo)
    if array.dtype.newbyteorder("=") not in _DTYPES:
        raise InvalidArgument(f"the photo's dtype must be uint8, uint16 or float32, not {array.dtype} (convert with .astype)")
    if not array.dtype.isnative:
        array = array.astype(array.dtype.newbyteorder("="))
    if any(stride % array.itemsize for stride in array.strides):
        array = np.ascontiguousarray(array)
    return array


def _setting(name: str, value: Any) -> str:
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        if any(isinstance(v, (list, tuple, np.ndarray)) for v in value):
            raise InvalidArgument(f"setting '{name}' takes a flat list of values")
        return ",".join(_setting(name, v) for v in value)
    return str(value)


def _settings(flags: Dict[str, Any]) -> Dict[str, str]:
    settings: Dict[str, str] = {}
    for name, value in flags.items():
        flag = name.replace("_", "-")
        if flag in settings:
            raise InvalidArgument(f"setting '{flag}' is given twice")
        settings[flag] = _setting(flag, value)
    return settings


def _text(value: Any, what: str) -> str:
    """str(value), refused where the extension could not take it (a lone surrogate has no UTF-8)."""
    text = str(value)
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        raise InvalidArgument(f"{what} is not valid text (it holds a lone surrogate): {text!r}") from None
    return text


def _place(place: Any) -> List[str]:
    if isinstance(place, (str, bytes)) or not isinstance(place, (list, tuple)):
        raise InvalidArgument(f"place takes a list of STAGE=DEVICE strings, not {place!r}")
    if not all(isinstance(entry, str) for entry in place):
        raise InvalidArgument(f"place takes a list of STAGE=DEVICE strings, not {place!r}")
    return [_text(entry, "a place entry") for entry in place]


def _memory_limit(mib: Any) -> float:
    if isinstance(mib, (bool, np.bool_)) or not isinstance(mib, numbers.Real):
        raise InvalidArgument(f"device_memory_limit_mib takes a number of MiB, not {mib!r}")
    try:
        return float(mib)
    except OverflowError:
        return float("inf")  # refused by the library with the range it takes


def _seed(seed: Any) -> int:
    try:
        value = operator.index(seed) if not isinstance(seed, (bool, np.bool_)) else None
    except TypeError:
        value = None
    if value is None or not 0 <= value < 2**32:
        raise InvalidArgument(f"seed must be an integer in [0, 2^32), not {seed!r}")
    return value


class Renderer:
    """One device (or several, comma separated) with its compiled kernels, reused from one render to the
    next: only the first render compiles. ``device`` as ``pastel render --device`` takes it: an index from
    ``devices()``, "cpu", "gpu" or part of a device's name; "" takes the first GPU, else the first CPU.
    ``place`` moves stages to other devices of ``device`` ("STAGE=DEVICE", as ``--place``);
    ``device_memory_limit_mib`` pretends each device has only that much memory (0: its own).
    Not for processes forked after pastel was used (multiprocessing's "fork"): use "spawn" there."""

    def __init__(self, device: str = "", place: Sequence[str] = (), device_memory_limit_mib: float = 0.0) -> None:
        self._renderer = _Renderer(_text(device, "the device"), _place(place), _memory_limit(device_memory_limit_mib))

    @property
    def device_name(self) -> str:
        return self._renderer.device_name

    @property
    def programs_built(self) -> int:
        """How many OpenCL programs this renderer has built (or read from the disk cache) so far."""
        return self._renderer.programs_built

    def last_profile(self) -> str:
        """The last render's stage times as JSON, the document ``pastel render --profile`` writes."""
        return self._renderer.last_profile()

    def check(self, width: int, height: int, style: str = "pastel", preset: Optional[str] = None, seed: int = 1,
              **flags: Any) -> None:
        """Raises what ``render`` would for these settings and a photo of this size, without a photo."""
        self._renderer.check(operator.index(width), operator.index(height), str(style),
                             "" if preset is None else str(preset), _seed(seed), _settings(flags))

    def render(self, photo: Any, style: str = "pastel", preset: Optional[str] = None, seed: int = 1,
               **flags: Any) -> Any:
        """The drawing of ``photo``. Raises InvalidArgument (a ValueError) for arguments it refuses."""
        return self._renderer.render(_as_photo(photo), str(style), "" if preset is None else str(preset), _seed(seed),
                                     _settings(flags))


_renderers: Dict[str, Renderer] = {}
_renderers_lock = threading.Lock()


def render(photo: Any, style: str = "pastel", preset: Optional[str] = None, seed: int = 1,
           device: Optional[str] = None, **flags: Any) -> Any:
    """``Renderer(device).render(photo, ...)`` on a renderer kept per device, so that later calls compile
    nothing."""
    key = "" if device is None else str(device)
    with _renderers_lock:
        renderer = _renderers.get(key)
        if renderer is None:
            renderer = _renderers[key] = Renderer(key)
    return renderer.render(photo, style=style, preset=preset, seed=seed, **flags)
