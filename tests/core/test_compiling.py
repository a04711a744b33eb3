"""The "compiling kernels, once" notice (tocabs.core.compiling): numba's compile events of tocabs
kernels start it, a short compilation or another package's kernel does not, and it is logged at most
once per process."""

from __future__ import annotations

import logging
import threading
import time
from collections import namedtuple

import numba
import numpy as np
import pytest
from numba.core import event

from tocabs.core import compiling


def _kernel(module: str):
    def total(x):
        s = 0.0
        for i in range(x):
            s += i
        return s

    total.__module__ = module
    return numba.njit(cache=False)(total)


def _event(status: event.EventStatus, module: str) -> event.Event:
    return event.Event("numba:compile", status, data={"dispatcher": _kernel(module)})


@pytest.fixture
def notice():
    """A fresh listener in place of the process's own (which may have fired already)."""
    fresh = compiling._Notice()
    event.unregister("numba:compile", compiling.NOTICE)
    event.register("numba:compile", fresh)
    yield fresh
    event.unregister("numba:compile", fresh)
    event.register("numba:compile", compiling.NOTICE)


def messages(caplog: pytest.LogCaptureFixture) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.name == "tocabs"]


def test_logged_once_while_a_tocabs_kernel_compiles(notice, monkeypatch, caplog) -> None:
    monkeypatch.setattr(compiling, "DELAY", 0.05)
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        notice.on_start(_event(event.EventStatus.START, "tocabs.core.probe"))
        notice.on_start(_event(event.EventStatus.START, "tocabs.core.inner"))  # nested: one timer
        time.sleep(0.3)  # still compiling when the timer fires
        notice.on_end(_event(event.EventStatus.END, "tocabs.core.inner"))
        notice.on_end(_event(event.EventStatus.END, "tocabs.core.probe"))
        notice.on_start(_event(event.EventStatus.START, "tocabs.core.again"))
        time.sleep(0.3)
        notice.on_end(_event(event.EventStatus.END, "tocabs.core.again"))
    assert messages(caplog) == [compiling.MESSAGE]


def test_silent_for_short_compiles_and_other_packages(notice, monkeypatch, caplog) -> None:
    with caplog.at_level(logging.WARNING, logger="tocabs"):
        monkeypatch.setattr(compiling, "DELAY", 30.0)
        _kernel("tocabs.core.probe")(10)  # a real compilation, far shorter than DELAY
        monkeypatch.setattr(compiling, "DELAY", 0.0)
        _kernel("somebody.else")(10)  # not a tocabs kernel
        time.sleep(0.1)
    assert messages(caplog) == []
    assert notice.depth == 0


def test_inner_kernel_runs_from_kernels_and_refuses_python() -> None:
    """An inner kernel (no Python entry) gives a kernel that calls it the same result as its Python
    function, and a call from Python is a TypeError naming it, not a crash."""

    def twice(x):
        return 2.0 * x

    helper = compiling.inner(twice)

    @numba.njit(cache=False)
    def outer(x):
        return helper(x) + 1.0

    assert outer(3.0) == twice(3.0) + 1.0
    with pytest.raises(TypeError, match="twice is called only from compiled kernels"):
        helper(3.0)


Model = compiling.record(namedtuple("Model", "scale lay"), readonly=True)
Scratch = compiling.record(namedtuple("Scratch", "out"))


def _fill(m, wk):
    for i in range(wk.out.size):
        wk.out[i] = m.scale[i] * m.lay[1]
    return wk.out.sum()


def test_entry_passes_records_as_twins_sharing_their_arrays() -> None:
    """A kernel Python calls with the namedtuple records reads the model's fields and writes into the
    very arrays of the Python-side Work (the twin references them), with the model typed read-only."""
    fill = compiling.entry(_fill)
    scale = np.arange(4.0)
    scale.flags.writeable = False
    m, wk = Model(scale, (0, 3)), Scratch(np.zeros(4))
    assert fill(m, wk) == 18.0
    np.testing.assert_array_equal(wk.out, 3.0 * scale)
    (sig,) = fill.signatures
    assert all(isinstance(a, compiling.Record) for a in sig)
    assert sig[0].field_dict["scale"].mutable is False and sig[1].field_dict["out"].mutable is True
    writable = m._replace(scale=np.ones(4))  # a replaced field: a twin of its own, of the same type
    assert compiling.compiled(writable) is not compiling.compiled(m)
    assert compiling.compiled(m) is compiling.compiled(m)
    assert fill(writable, wk) == 12.0 and len(fill.signatures) == 1
    assert fill(m, wk=wk) == 18.0 and len(fill.signatures) == 1  # a record by keyword travels as its twin too


def test_twins_built_in_threads_at_once() -> None:
    """Four threads each building 20000 twins (the table trimmed to TWINS_KEPT all the while): no thread
    fails. The trim used to iterate the table while another thread added to it: 'dictionary changed size
    during iteration' in 3 of 4 threads (hostile test)."""
    errors: list[BaseException] = []

    def build() -> None:
        try:
            for _ in range(20000):
                compiling.compiled(Scratch(np.zeros(1)))
        except BaseException as e:  # any failure of a thread fails the test
            errors.append(e)

    threads = [threading.Thread(target=build) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == [] and len(compiling._TWINS) <= compiling.TWINS_KEPT


def _unaligned() -> np.ndarray:
    raw = np.zeros(8 * 4 + 1, np.uint8)
    a = raw[1:].view(np.float64)
    assert not a.flags.aligned
    return a


def test_memoised_field_types_are_numba_typeof() -> None:
    """A twin's field types come from a memo keyed by numba's type fingerprint: for arrays of every
    layout, dtype, writeability and alignment, in an order that hits the memo with each key in turn, the
    type is numba.typeof's (made read-only for a read-only record); two records of different field types
    get different Record types, records of the same types one Record type."""
    f = np.zeros((3, 4))
    readonly = np.zeros(5)
    readonly.flags.writeable = False
    values = [np.zeros(5), f, np.asfortranarray(f), f[:, ::2], np.zeros((2, 0)), np.zeros(()), np.zeros(3, np.int64),
              np.zeros(3, np.int32), np.zeros(3, np.bool_), np.zeros(3, np.complex128), readonly, _unaligned(),
              np.zeros(2, [("a", np.float64)]), 1.5, 3, True, (1, 2.0)]  # fmt: skip
    for _ in range(2):  # the second pass reads the memo
        for v in values:
            for ro in (False, True):
                expected = numba.typeof(v)
                if ro and isinstance(expected, numba.types.Array):
                    expected = expected.copy(readonly=True)
                assert compiling._field_type(v, ro) == expected, (v, ro)
    a, b = Scratch(np.zeros(3)), Scratch(np.zeros(3, np.int64))
    assert compiling._record_type(a) is compiling._record_type(Scratch(np.ones(7)))
    assert compiling._record_type(a) != compiling._record_type(b)
