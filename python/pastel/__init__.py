"""Photographs into color pastel, pencil, colored pencil and charcoal drawings, on OpenCL.

    import pastel
    drawing = pastel.render(photo, style="pencil", outline=0.8)   # photo: H x W x 3 uint8 array

Arrays are H x W (grey) or H x W x 1/3/4 (RGB order, alpha ignored) of uint8, uint16 or float32 (in [0, 1]);
the drawing is H x W x 3 of the same dtype. Any `pastel render` flag is a keyword, its dashes as underscores
(``lic_length=8``, ``palette="artist-24"``, ``transparency=[0.2, 0.5]``, ``darker=True``).
"""

from __future__ import annotations

import threading
from typing import Any, Dict, List, Optional

from ._pastel import Error, InvalidArgument, Renderer as _Renderer, devices, palettes, presets, styles, version

__version__ = version()
__all__ = ["Error", "InvalidArgument", "Renderer", "render", "devices", "presets", "palettes", "styles", "__version__"]


def _setting(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(_setting(v) for v in value)
    return str(value)


def _settings(flags: Dict[str, Any]) -> Dict[str, str]:
    return {name.replace("_", "-"): _setting(value) for name, value in flags.items()}


class Renderer:
    """One device (or several, comma separated) with its compiled kernels, reused from one render to the
    next: only the first render compiles. ``device`` as ``pastel render --device`` takes it: an index from
    ``devices()``, "cpu", "gpu" or part of a device's name; "" takes the fastest."""

    def __init__(self, device: str = "") -> None:
        self._renderer = _Renderer(str(device))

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

    def render(self, photo: Any, style: str = "pastel", preset: Optional[str] = None, seed: int = 1,
               **flags: Any) -> Any:
        """The drawing of ``photo``. Raises InvalidArgument (a ValueError) for arguments it refuses."""
        if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2**32:
            raise InvalidArgument(f"seed must be an integer in [0, 2^32), not {seed!r}")
        return self._renderer.render(photo, str(style), "" if preset is None else str(preset), seed, _settings(flags))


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
