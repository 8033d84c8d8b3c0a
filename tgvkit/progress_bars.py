"""Progress bars of long work (a time-domain run, the free field, a train's spectra, a sweep).

One ``tqdm.auto`` bar, shown only when the work lasts longer than
:data:`DELAY` seconds: a widget in Jupyter, a line on a terminal, nothing in a
log (``disable=None``: off when the stream is not a terminal). In a notebook
the bar is displayed with a display id and its output replaced by an empty
one when it closes, so that a notebook executed without a live front end
(papermill, nbclient) saves no bar frozen at the state it had when first
drawn. ``TGVKIT_PROGRESS=0`` (or ``TQDM_DISABLE=1``, which the batch runners
set) turns every bar off.
"""

from __future__ import annotations

import os
import threading

__all__ = ["DELAY", "enabled", "bar", "iterate", "run_kernel"]

#: seconds of work before a bar is drawn
DELAY = 2.0

_OFF = ("0", "false", "no", "off")


def enabled() -> bool:
    """Whether bars are drawn: not with ``TGVKIT_PROGRESS=0`` nor ``TQDM_DISABLE=1``."""
    if os.environ.get("TGVKIT_PROGRESS", "1").strip().lower() in _OFF:
        return False
    return os.environ.get("TQDM_DISABLE", "").strip().lower() in ("", *_OFF)


class _Quiet:
    """A bar that draws nothing (the same calls as tqdm's)."""

    n = 0
    total = None

    def update(self, n=1):
        self.n += n

    def set_postfix_str(self, *_, **__):
        pass

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _notebook_class():
    """tqdm's notebook bar, displayed with a display id and blanked when it closes; None outside a kernel with
    ipywidgets (tqdm.auto then gives its console bar)."""
    from tqdm.auto import tqdm as auto

    try:
        from tqdm.notebook import tqdm as notebook
    except ImportError:  # pragma: no cover - tqdm without its notebook module
        return None
    if not issubclass(auto, notebook):
        return None

    class Bar(notebook):
        _handle = None

        def display(self, *args, check_delay=True, **kwargs):
            super().display(*args, check_delay=False, **kwargs)
            if check_delay and self.delay > 0 and not self.displayed:
                from IPython.display import display

                self._handle = display(self.container, display_id=True)
                self.displayed = True

        def close(self):
            super().close()
            if self._handle is not None:
                # an executed notebook keeps the last update of a display: an empty one, not a frozen bar
                self._handle.update({"text/plain": ""}, raw=True)
                self._handle = None

    return Bar


def bar(total=None, *, desc: str, unit: str = "it", disable: bool = False):
    """A progress bar over ``total`` units of work, drawn after :data:`DELAY` seconds (see the module)."""
    if disable or not enabled():
        return _Quiet()
    cls = _notebook_class()
    if cls is not None:
        return cls(total=total, desc=desc, unit=unit, leave=False, delay=DELAY)
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit=unit, leave=False, delay=DELAY, disable=None)


def iterate(values, *, desc: str, unit: str = "it"):
    """The items of ``values``, with a bar over them (see :func:`bar`)."""
    values = list(values)
    with bar(len(values), desc=desc, unit=unit) as progress:
        for item in values:
            yield item
            progress.update(1)


def run_kernel(kernel, args, counter, total: int, *, desc: str, unit: str = "it", serial_below: int = 0):
    """``kernel(*args)``, a Numba kernel that releases the GIL and counts its work in ``counter[0]``, run in a
    thread while this one draws a bar of ``counter[0]`` out of ``total``; returns what the kernel returns.

    With ``total < serial_below`` or bars off, the kernel runs here, without a thread.
    """
    if total < serial_below or not enabled():
        return kernel(*args)
    outcome = {}

    def work():
        try:
            outcome["value"] = kernel(*args)
        except BaseException as exc:  # noqa: BLE001 - raised again in the caller's thread
            outcome["error"] = exc

    thread = threading.Thread(target=work, name=f"tgvkit {desc}", daemon=True)
    with bar(total, desc=desc, unit=unit) as progress:
        thread.start()
        shown = 0
        while thread.is_alive():
            thread.join(0.2)
            done = min(int(counter[0]), total)
            if done > shown:
                progress.update(done - shown)
                shown = done
    if "error" in outcome:
        raise outcome["error"]
    return outcome["value"]
