"""Result files: modes as any tool gives them, atomic writes (a full disk leaves the old file), checks first."""

import errno
import os
import stat

import numpy as np
import pytest

from wgpu_ocean import cli
from wgpu_ocean import io as wio
from wgpu_ocean.io import InputError, OutputError, check_output, read_text, write_png, write_text

IMAGE = np.zeros((4, 4, 3), dtype=np.uint8)


@pytest.fixture
def umask():
    """Set a umask for one test, and put the old one back."""
    saved = os.umask(0o022)
    yield os.umask
    os.umask(saved)


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_new_files_follow_the_umask_and_overwrites_keep_the_mode(tmp_path, umask):
    umask(0o027)
    png = write_png(tmp_path / "a.png", IMAGE, "--out")
    assert mode(png) == 0o640
    umask(0o022)
    assert mode(write_text(tmp_path / "a.json", "{}", "--json", ".json")) == 0o644
    os.chmod(png, 0o604)
    umask(0o077)
    write_png(png, IMAGE + 1, "--out")
    assert mode(png) == 0o604


def test_render_writes_its_png_with_the_umask(tmp_path, umask):
    umask(0o022)
    out = tmp_path / "frame.png"
    assert cli.main(["render", "--width", "8", "--height", "8", "--out", str(out)]) == 0
    assert mode(out) == 0o644


def test_a_full_disk_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, capsys):
    out = tmp_path / "frame.png"
    out.write_bytes(b"the old picture")

    def no_space(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(wio.os, "fsync", no_space)
    assert cli.main(["render", "--width", "8", "--height", "8", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "No space left on device" in err and str(out) in err, err
    assert out.read_bytes() == b"the old picture"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frame.png"]


@pytest.mark.parametrize("name, message", [
    ("folder.json", "is a folder"), ("missing/x.json", "does not exist"), ("x.txt", "must end in .json"),
])
def test_outputs_are_checked_before_any_work(tmp_path, name, message):
    (tmp_path / "folder.json").mkdir()
    with pytest.raises(OutputError, match=message):
        check_output(tmp_path / name, "--json", ".json")


def test_a_pipe_or_device_is_not_a_result_file(tmp_path):
    os.mkfifo(tmp_path / "pipe.json")
    with pytest.raises(OutputError, match="not a regular file"):
        check_output(tmp_path / "pipe.json", "--json", ".json")


def test_inputs_are_small_regular_utf8_files(tmp_path):
    text = tmp_path / "scene.toml"
    text.write_bytes(b"\xef\xbb\xbftime = 1\n")
    assert read_text(text) == "time = 1\n"
    with pytest.raises(InputError, match="not a regular file"):
        read_text("/dev/zero")
    with pytest.raises(InputError, match="too large"):
        read_text(text, limit=4)
    text.write_bytes(b"time = 1 # caf\xe9\n")
    with pytest.raises(InputError, match="not UTF-8 text"):
        read_text(text)
