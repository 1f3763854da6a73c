"""The case cache: one file per finished case, named by the case's key, written whole or
not at all."""

from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from pathlib import Path
from typing import Any

from ...errors import OutputError
from .keys import Case

__all__ = ["CaseFiles"]

#: first line of a case file: what it is and the layout version of the file
_MAGIC = b"hypoid-exu case file 1\n"
def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class CaseFiles:
    """The case cache: one file ``<key>.pkl`` per finished case in ``folder``.

    A file is the magic line, the sha256 of the payload in hex and a newline, then the
    payload: a pickle of ``{"key", "case", "result"}``.
    """

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)  # made with the first finished case: a run stopped
        # before it leaves no empty folder behind

    def path(self, key: str) -> Path:
        return self.folder / f"{key}.pkl"

    def load(self, key: str) -> tuple[bool, Any]:
        """(True, result) of a whole file of ``key``; (False, None) if there is none or
        it is not whole (then it is removed)."""
        path = self.path(key)
        try:
            data = path.read_bytes()
        except OSError:
            return False, None
        head = len(_MAGIC) + 65
        ok = (data.startswith(_MAGIC) and data[head - 1:head] == b"\n"
              and hashlib.sha256(data[head:]).hexdigest().encode() == data[len(_MAGIC):head - 1])
        if ok:
            try:
                stored = pickle.loads(data[head:])
                ok = isinstance(stored, dict) and stored.get("key") == key
            except Exception:  # a class renamed since: computed anew like a torn file
                ok = False
        if not ok:
            path.unlink(missing_ok=True)
            return False, None
        return True, stored["result"]

    def store(self, case: Case, result: Any) -> None:
        payload = pickle.dumps({"key": case.key, "case": case.name, "result": result},
                               protocol=pickle.HIGHEST_PROTOCOL)
        digest = hashlib.sha256(payload).hexdigest().encode()
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(f"case cache {str(self.folder)!r}: cannot create the folder"
                              f" ({exc.strerror})") from None
        try:
            fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=f".{case.key}-", suffix=".tmp")
        except OSError as exc:
            raise OutputError(f"case cache {str(self.folder)!r}: cannot write"
                              f" ({exc.strerror})") from None
        try:
            os.fchmod(fd, 0o666 & ~_umask())  # a plain file's mode, not mkstemp's 0600
            with os.fdopen(fd, "wb") as fh:
                fh.write(_MAGIC + digest + b"\n" + payload)
            os.replace(tmp, self.path(case.key))
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
