"""What the Python commands print: lines that survive a reader who went away (`| head`), and the
progress of a long run on stderr, as `asst` shows it: a bar on a terminal; off a terminal (a log,
a pipe, CI) a plain line every ASST_PROGRESS seconds (default 10; 0 turns progress off) with the
rate and the time left."""

from __future__ import annotations

import os
import sys
import time


def say(text: str = "", file=None, end: str = "\n"):
    """print() that drops what a closed pipe cannot take instead of raising BrokenPipeError."""
    out = file or sys.stdout
    try:
        print(text, file=out, end=end, flush=True)
    except BrokenPipeError:
        # Python would complain again at exit when it flushes the dead stream.
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), out.fileno())
        except (OSError, ValueError):
            pass


def tell(text: str):
    """A line on stderr."""
    say(text, sys.stderr)


def interval() -> float | None:
    """Seconds between progress lines off a terminal, from ASST_PROGRESS; None: no progress."""
    text = os.environ.get("ASST_PROGRESS", "").strip()
    try:
        seconds = float(text) if text else 10.0
    except ValueError:
        return None
    return seconds if seconds > 0 and seconds == seconds else None


def duration(seconds: float) -> str:
    """42 s, 3 min 05 s, 2 h 07 min."""
    if seconds != seconds or seconds in (float("inf"), float("-inf")):
        return "?"
    s = int(round(max(seconds, 0.0)))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"


def _rate(r: float) -> str:
    return f"{r:.0f}" if r >= 10 else f"{r:.2f}"


class Progress:
    """The progress of `total` units: `unit` names them ("points", "chunks"), or `h` makes them
    communication steps shown as simulated seconds."""

    def __init__(self, what: str, total: int, unit: str = "points", h: float | None = None, stream=None):
        self.what, self.total, self.unit, self.h = what, max(int(total), 0), unit, h
        self.stream = stream or sys.stderr
        self.every = interval()
        self.terminal = self.stream.isatty()
        self.start = self.last = time.monotonic()
        self.drawn = False

    def line(self, done: int, now: float | None = None) -> str:
        now = time.monotonic() if now is None else now
        elapsed = max(now - self.start, 1e-9)
        rate = done / elapsed
        left = duration((self.total - min(done, self.total)) / rate) if done > 0 else "?"
        percent = 100.0 * done / max(self.total, 1)
        if self.h is None:
            return f"{self.what}: {done} of {self.total} {self.unit} ({percent:.0f} %), {_rate(rate)} {self.unit}/s, {left} left"
        t, t_end = done * self.h, self.total * self.h
        return (f"{self.what}: {t:.1f} of {t_end:g} s simulated ({percent:.0f} %), {_rate(rate * self.h)} s per s, "
                f"{left} left")

    def update(self, done: int):
        if self.every is None:
            return
        now = time.monotonic()
        if self.terminal:
            if now - self.last >= 0.2 or done >= self.total:
                self.last = now
                width = 30
                filled = int(width * done / max(self.total, 1))
                say(f"\r{'#' * filled}{'-' * (width - filled)} {self.line(done, now)}\x1b[K", self.stream, end="")
                self.drawn = True
        elif now - self.last >= self.every:
            self.last = now
            say(self.line(done, now), self.stream)

    def finish(self):
        """The bar cleared (the summary follows)."""
        if self.drawn:
            say("\r\x1b[K", self.stream, end="")
            self.drawn = False
