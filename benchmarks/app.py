"""Benchmark: the served app's page (``python -m tgvkit app``) loaded in Chromium, to its three explorers' figures.

As ``tests/test_app.py`` does it: the app on a free port (Voila, one kernel per page), Debian's Chromium
(``TGVKIT_CHROMIUM``, else ``chromium`` on the PATH) through Playwright, the page opened once and polled until
every explorer's figure (an ``img`` in a widget's output) is there. Prints, from the page's ``goto``:

- the time to the first bytes of the page with its heading (Voila starts the page's kernel, then streams the
  cells as they run),
- the time to each figure (1, 2, 3: the explorers in the page's order),

then, in a fresh Python process with the Numba cache as it is (warm after a first run), the breakdown of what
the kernel does: ``import tgvkit, tgvkit.widgets``, and each explorer's construction and first ``widget()``
(its first compute and draw), the parts of the page's time that are tgvkit's own. The server's start (until it
answers) is printed too but is not part of the page's time (the app is started once for many pages).

    python benchmarks/app.py [--repeat 1] [--wait 0] [--no-breakdown]

The app preheats a kernel (Voila's ``preheat_kernel``: it runs the cells when the server starts, and again after
each page has taken one): a page opened at once (``--wait 0``) waits for what that kernel has not yet drawn; one
opened after it is done (``--wait 60`` on this machine) is the page a visitor sees.

Target (issue 25): the page with its three explorers' figures in under 10 s (warm Numba cache; the first
run of a fresh clone compiles the kernels and is not the measurement).
"""

from __future__ import annotations

import argparse
import os
import queue
import re
import shutil
import socket
import subprocess
import sys
import threading
import time

TARGET = 10.0  # [s] the page with its three figures
ADDRESS = re.compile(r"^tgvkit app: (http://127\.0\.0\.1:(\d+)/)$")
CHROMIUM_ARGS = [  # as tests/test_app.py: without these Chromium waits on connections a closed network refuses
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

BREAKDOWN = r"""
import json, time
t0 = time.perf_counter()
import tgvkit as tg
import tgvkit.widgets
out = {"import tgvkit, tgvkit.widgets": time.perf_counter() - t0}
for name in tg.widgets.__all__:
    t0 = time.perf_counter()
    explorer = getattr(tg.widgets, name)()
    t1 = time.perf_counter()
    explorer.widget()
    t2 = time.perf_counter()
    out[f"{name}()"] = t1 - t0
    out[f"{name}().widget() (compute {explorer.last_update_seconds:.2f} s)"] = t2 - t1
print(json.dumps(out))
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _chromium() -> str:
    path = os.environ.get("TGVKIT_CHROMIUM") or shutil.which("chromium")
    if not path:
        sys.exit("no Chromium: set TGVKIT_CHROMIUM or install Debian's chromium package")
    return path


def _serve():
    """Start ``python -m tgvkit app`` on a free port; returns (process, address, seconds until it answered)."""
    port = _free_port()
    t0 = time.monotonic()
    proc = subprocess.Popen(
        [sys.executable, "-m", "tgvkit", "app", "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        stdin=subprocess.DEVNULL,
        text=True,
    )
    lines = queue.Queue()
    threading.Thread(target=lambda: [lines.put(line) for line in proc.stdout], daemon=True).start()
    while True:
        try:
            match = ADDRESS.match(lines.get(timeout=120).rstrip("\n"))
        except queue.Empty:
            proc.kill()
            sys.exit("the app printed no address within 120 s")
        if match:
            return proc, match.group(1), time.monotonic() - t0


def _page(browser, address, n, timeout=300.0):
    """Open the page once; returns (seconds to the heading, [seconds to figure 1, 2, ..., n])."""
    page = browser.new_page(viewport={"width": 1100, "height": 3200})
    images = page.locator(".widget-output img")
    t0 = time.monotonic()
    page.goto(address, wait_until="commit", timeout=60_000)
    heading = None
    figures = []
    deadline = t0 + timeout
    while len(figures) < n and time.monotonic() < deadline:
        if heading is None and page.locator("h1").count():
            heading = time.monotonic() - t0
        count = images.count()
        while len(figures) < count:
            figures.append(time.monotonic() - t0)
        page.wait_for_timeout(100)
    page.close()
    return heading, figures


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=1, help="pages loaded, one after the other (default 1)")
    parser.add_argument(
        "--wait",
        type=float,
        default=0.0,
        help="seconds between the server's answer and the first page, and between pages (default 0: at once)",
    )
    parser.add_argument("--no-breakdown", action="store_true", help="skip the in-process breakdown")
    args = parser.parse_args(argv)
    from playwright.sync_api import sync_playwright

    import tgvkit.app

    n = len(tgvkit.app.explorers())
    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f} (1, 5, 15 min)")
    proc, address, started = _serve()
    totals = []
    try:
        print(f"server answered on {address} after {started:.1f} s (not part of the page's time)")
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=_chromium(), args=CHROMIUM_ARGS, headless=True)
            try:
                for i in range(args.repeat):
                    time.sleep(args.wait)
                    heading, figures = _page(browser, address, n)
                    shown = ", ".join(f"{t:.1f}" for t in figures)
                    head = "-" if heading is None else f"{heading:.1f}"
                    print(f"page {i + 1}: heading at {head} s; figures at {shown} s ({len(figures)} of {n})")
                    totals.append(figures[-1] if len(figures) == n else float("inf"))
            finally:
                browser.close()
    finally:
        proc.terminate()
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            proc.kill()
    if not args.no_breakdown:
        import json

        env = dict(os.environ, MPLBACKEND="Agg")
        out = subprocess.run([sys.executable, "-c", BREAKDOWN], capture_output=True, text=True, env=env, check=True)
        print("in a fresh process (the kernel's work, without Voila and the browser):")
        for what, seconds in json.loads(out.stdout.strip().splitlines()[-1]).items():
            print(f"  {what:62s} {seconds:6.2f} s")
    best = min(totals)
    verdict = "met" if best < TARGET else "NOT met"
    print(f"target: the page with its {n} figures < {TARGET:g} s: {best:.1f} s -> {verdict}")


if __name__ == "__main__":
    main()
