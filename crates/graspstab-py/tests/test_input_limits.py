"""The input cap of `load`, `loads` and `constant_force_load(s)`: 16 MiB read at most, the
read itself capped (``/dev/zero`` has no size), at most 64 fingers and 64 joints."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

import graspstab as gs

MAX_BYTES = 16 * 1024 * 1024
HEADER = "format = 1\ngravity = [0.0, -9.8]\n[object]\nmass = 0.1\n"


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_dev_zero_is_refused_in_bounded_time() -> None:
    start = time.monotonic()
    for reader in (gs.load, gs.constant_force_load):
        with pytest.raises(gs.GraspError) as info:
            reader("/dev/zero")
        assert "larger than 16 MiB" in info.value.reason
        assert info.value.file == "/dev/zero"
    assert time.monotonic() - start < 30.0


def test_a_large_junk_file_is_refused_before_it_is_parsed(tmp_path: Path) -> None:
    path = tmp_path / "junk.toml"
    with path.open("w") as out:
        out.write("format = 1\n")
        i = 0
        while out.tell() <= MAX_BYTES:
            out.write("".join(f"junk_key_{j} = {j}\n" for j in range(i, i + 10_000)))
            i += 10_000
    with pytest.raises(gs.GraspError) as info:
        gs.load(path)
    # Not "unknown key `junk_key_0`": the text was never parsed.
    assert "the file is larger than 16 MiB" in info.value.reason
    assert info.value.key == "" and info.value.line is None


def test_loads_refuses_a_text_over_the_cap() -> None:
    text = HEADER + "#" + "x" * MAX_BYTES + "\n"
    with pytest.raises(gs.GraspError, match="larger than 16 MiB"):
        gs.loads(text)
    with pytest.raises(gs.GraspError, match="larger than 16 MiB"):
        gs.constant_force_loads(text)


def test_too_many_fingers_and_joints() -> None:
    with pytest.raises(gs.GraspError) as info:
        gs.loads(HEADER + "[[finger]]\n" * 65)
    assert info.value.key == "finger[65]"
    assert "at most 64" in info.value.reason
    joints = '  [[finger.joint]]\n  type = "revolute"\n' * 65
    with pytest.raises(gs.GraspError) as info:
        gs.loads(HEADER + "[[finger]]\nbase = { x = 0.0 }\n" + joints)
    assert info.value.key == "finger[1].joint[65]"
