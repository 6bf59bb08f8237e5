"""The harmonic balance runs its small dense solves on one BLAS thread (issue 11: the
default OpenBLAS threads made a 200-speed sweep take minutes on a busy machine)."""

from __future__ import annotations

import pytest

from dctvib.nonlinear.harmonic_balance.threads import _controls, single_blas_thread


def test_one_thread_inside_and_restored_after(monkeypatch):
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    ctl = _controls()
    if not ctl:
        pytest.skip("no OpenBLAS found")
    before = [get() for get, _ in ctl]
    with single_blas_thread():
        assert [get() for get, _ in ctl] == [1] * len(ctl)
        with single_blas_thread():  # nested: still one, then back to one
            pass
        assert [get() for get, _ in ctl] == [1] * len(ctl)
    assert [get() for get, _ in ctl] == before


def test_an_explicit_user_setting_is_left_alone(monkeypatch):
    ctl = _controls()
    if not ctl:
        pytest.skip("no OpenBLAS found")
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")
    before = [get() for get, _ in ctl]
    with single_blas_thread():
        assert [get() for get, _ in ctl] == before
