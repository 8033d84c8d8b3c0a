"""A client-side workaround for notebooks with Output widgets run by nbclient (papermill, Voila).

nbclient echoes what a cell draws into an ``ipywidgets.Output`` back to the
kernel as a ``comm_msg`` on the shell socket while it waits on that socket
for the cell's ``execute_reply``. When the two meet, the asyncio wake-up of
jupyter_client's :class:`~jupyter_client.channels.AsyncZMQSocketChannel` can
be lost: the reply sits in the socket and the client, waiting without a
timeout (Voila, papermill's cells), waits forever with the kernel idle
(nbclient issue #312 describes the symptom; a message trace here showed the
reply sent 0.7-11 ms before the client's ``comm_msg`` and found only at the
next poll). Measured on this machine: 40 late replies in 225 runs of a
31-cell widget notebook with the stock method, none in 80 with this one; the
pins of ipykernel 6.29.5, pyzmq 26.4.0 or jupyter_client 8.6.3 did not help.

:func:`sliced_replies` makes the channel wait in slices of
:data:`SLICE` seconds, each ending in a direct poll of the socket, so that a
lost wake-up costs at most one slice. It changes nothing else: a message is
returned as soon as one is there, and a timeout still raises ``queue.Empty``.

:data:`BATCH_ENVIRONMENT` is the environment of the kernels that the batch
runners (``python -m tgvkit reproduce``, :func:`tgvkit.sweep.notebook`) start:
it lives here, below both, so that the study layer does not import the command
line.
"""

from __future__ import annotations

import time
from queue import Empty

#: the longest wait of one poll [s]
SLICE = 0.5

#: the environment of a batch run's kernels (``reproduce``, ``sweep``): figures inline (the executed notebook
#: holds them), no progress bars (tqdm's and tgvkit's, :mod:`tgvkit.progress_bars`); see ``tgvkit.cli._environment``
#: for why ``TQDM_DELAY`` is set as well
BATCH_ENVIRONMENT = {
    "MPLBACKEND": "module://matplotlib_inline.backend_inline",
    "TQDM_DISABLE": "1",
    "TQDM_DELAY": "1e9",
    "TGVKIT_PROGRESS": "0",
}


def sliced_replies() -> None:
    """Install the sliced wait on jupyter_client's asyncio channels (idempotent; this process only)."""
    from jupyter_client.channels import AsyncZMQSocketChannel

    if getattr(AsyncZMQSocketChannel.get_msg, "_tgvkit_sliced", False):
        return

    async def get_msg(self, timeout=None):
        """Get a message if one is ready within ``timeout`` [s] (None: wait), polling in slices."""
        assert self.socket is not None
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            step = SLICE if left is None else min(SLICE, left)
            if await self.socket.poll(int(step * 1000)):
                return await self._recv()
            if deadline is not None and time.monotonic() >= deadline:
                raise Empty

    get_msg._tgvkit_sliced = True
    AsyncZMQSocketChannel.get_msg = get_msg


def voila_main() -> int:
    """Run Voila (``python -m tgvkit._jupyter ARGS``: Voila's own arguments) with the sliced wait installed."""
    sliced_replies()
    from voila.app import main

    return main()


if __name__ == "__main__":
    import sys

    sys.exit(voila_main())
