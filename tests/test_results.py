"""The result base: exact JSON round trips of constructor fields, and its refusals."""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np
import pytest

from hypoid_exu import results
from hypoid_exu.errors import OutputError
from hypoid_exu.results import Result, decode, encode


@pytest.fixture(autouse=True)
def _trust_this_module(monkeypatch):
    """The dataclasses below live in the tests, not in the package."""
    monkeypatch.setattr(results, "TRUSTED_PACKAGES", (*results.TRUSTED_PACKAGES, __name__))


@dataclass(frozen=True, kw_only=True)
class _Inner(Result):
    values: tuple[float, ...]
    label: str = ""


@dataclass(frozen=True, kw_only=True)
class _Outer(Result):
    real: np.ndarray
    cplx: np.ndarray
    flags: np.ndarray
    ints: np.ndarray
    scalar: np.float64
    number: complex
    missing: float
    inner: _Inner
    table: dict
    seq: list
    optional: _Inner | None = None
    derived: float = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "derived", float(self.real.sum()))


def _outer() -> _Outer:
    rng = np.random.default_rng(1)
    return _Outer(real=rng.standard_normal((3, 4)),
                  cplx=(rng.standard_normal(5) + 1j * rng.standard_normal(5)).astype(np.complex64),
                  flags=np.array([True, False]), ints=np.arange(6, dtype=np.int32).reshape(2, 3),
                  scalar=np.float64(np.pi), number=1.5 - 2.25j, missing=float("nan"),
                  inner=_Inner(values=(1.0, float("inf")), label="drive"),
                  table={(1, 2): "pair", "x": [1, (2, 3)]}, seq=[None, 0.1])


def test_round_trip_is_exact(tmp_path, same_result):
    res = _outer()
    path = res.save(tmp_path / "r.json")
    back = _Outer.load(path)
    same_result(res, back)
    assert back.derived == res.derived  # recomputed by the constructor, not stored
    assert "derived" not in json.loads(path.read_text())["result"]["fields"]
    assert back.real.flags.writeable


def test_file_is_strict_json(tmp_path):
    path = _outer().save(tmp_path / "r.json")
    text = path.read_text()
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text)["format"] == "hypoid-exu result"


def test_load_refuses_another_result(tmp_path):
    path = _Inner(values=(1.0,)).save(tmp_path / "inner.json")
    with pytest.raises(OutputError, match=r"inner.json: holds a _Inner, expected a _Outer"):
        _Outer.load(path)


@pytest.mark.parametrize("text, match", [
    ("{", "not a result file"),
    ('{"format": "other"}', "not a result file"),
    ('{"format": "hypoid-exu result", "version": 99}', "version 99, expected 1"),
    ('{"format": "hypoid-exu result", "version": 1, "result": {"__dataclass__":'
     ' "os:system", "fields": {}}}', "class 'os:system' is not one of hypoid_exu's"),
    ('{"format": "hypoid-exu result", "version": 1, "result": {"__ndarray__": "!!",'
     ' "dtype": "<f8", "shape": [1]}}', "damaged entry"),
])
def test_load_refuses_bad_files(tmp_path, text, match):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(OutputError, match=match):
        Result.load(path)


def test_save_names_the_field_it_cannot_write(tmp_path):
    res = _Inner(values=(1.0, lambda: 0))  # type: ignore[arg-type]
    with pytest.raises(OutputError, match=r"_Inner.values\[1\]: a function cannot be saved"):
        res.save(tmp_path / "x.json")
    assert list(tmp_path.iterdir()) == []  # nothing half written


def test_save_into_a_missing_folder_is_one_error(tmp_path):
    with pytest.raises(OutputError, match="cannot write the result file"):
        _Inner(values=()).save(tmp_path / "no" / "x.json")


def test_encode_decode_scalars():
    for v in (np.int64(3), np.float32(0.1), np.complex128(1 + 2j), np.bool_(True)):
        back = decode(encode(v))
        assert type(back) is type(v) and back == v
