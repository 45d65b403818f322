"""FMUs unpacked for FMPy into one temporary folder that is removed again: when the block ends,
also when it fails or is interrupted (Ctrl-C), and, for a folder a caller forgets to close, when
the object is collected or the process exits. FMPy's `extract` makes a new folder for every call
and leaves it behind: a coupled run unpacked three FMUs per call, 3e4 folders (3 MB each) for a
study of 1e4 points."""

from __future__ import annotations

import pathlib
import tempfile

from fmpy import extract


class Unpacked:
    """FMUs unpacked into subfolders of one temporary folder: `Unpacked(paths)[i]` is the folder
    of the i-th FMU. Removed by `close()` or at the end of a `with` block; otherwise when it is
    collected or the process exits (tempfile's finalizer)."""

    def __init__(self, fmus, prefix: str = "asst-fmu-"):
        self._tmp = tempfile.TemporaryDirectory(prefix=prefix)
        try:
            root = pathlib.Path(self._tmp.name)
            self.folders = [str(extract(str(f), unzipdir=root / str(k))) for k, f in enumerate(fmus)]
        except BaseException:
            self._tmp.cleanup()
            raise

    def __getitem__(self, k: int) -> str:
        return self.folders[k]

    def close(self):
        self._tmp.cleanup()

    def __enter__(self) -> "Unpacked":
        return self

    def __exit__(self, *exc):
        self.close()

