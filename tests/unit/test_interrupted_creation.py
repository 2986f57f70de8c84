"""An interrupt that arrives as a product's temporary file is made leaves no temporary file behind."""

from __future__ import annotations

import os

import pytest

from stickslip import storage


class Interrupt(BaseException):
    """Stands for a KeyboardInterrupt (which pytest would take as its own)."""


class InterruptedAfterCreate:
    """The os module, but closing a file descriptor is interrupted right after it succeeds.

    atomic_path makes its temporary file with os.open and closes it at once:
    the interrupt lands between the file existing and anything else the
    write does, the moment a SIGINT sent as a point file appears can hit.
    """

    def __getattr__(self, name):
        return getattr(os, name)

    def close(self, fd):
        os.close(fd)
        raise Interrupt


def test_an_interrupt_just_after_the_temporary_file_is_made_removes_it(tmp_path, monkeypatch):
    target = tmp_path / "point.nc.sha256"
    monkeypatch.setattr(storage, "os", InterruptedAfterCreate())
    with pytest.raises(Interrupt), storage.atomic_path(target):
        pass  # never reached
    monkeypatch.undo()
    assert list(tmp_path.iterdir()) == []
    assert storage.leftover_temporaries(tmp_path) == []
