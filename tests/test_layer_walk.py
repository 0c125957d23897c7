"""The walk of a scene from the command line to the kernels (issue 21): the work passes the CLI, the API and the
workflows in that order, and every call stack that reaches the physics or the kernels goes down the layers only, so
that it enters each once (the issue asks at most twice; a layer calling back up, or a job entering another job's
room and back, would show as a second visit). The CLI renders a result through its own ``report()``, a method of
the workflow's result type, which may call the physics's formatting: that stack goes from the CLI to the workflows
past the API."""

from __future__ import annotations

import contextlib
import io
import sys
from collections import Counter
from pathlib import Path

import pytest

import touchdown
from touchdown.cli.app import main

PACKAGE = Path(touchdown.__file__).resolve().parent
#: The layers, from the top: each is a sub-package of touchdown (the package's own top modules are 'top').
LAYERS = ("cli", "api", "plots", "workflows", "catalogue", "physics", "kernels")


def _layer(filename: str) -> str | None:
    try:
        relative = Path(filename).resolve().relative_to(PACKAGE)
    except ValueError:
        return None
    return relative.parts[0] if len(relative.parts) > 1 else "top"


def _walks(argv: list[str]) -> Counter:
    """The layer sequences of every call stack, in the run of ``touchdown ARGV``, at each entry into the physics or
    the kernels (consecutive frames of one layer count once)."""
    walks: Counter = Counter()

    def profile(frame, event, arg):
        if event != "call" or (room := _layer(frame.f_code.co_filename)) not in ("physics", "kernels"):
            return
        if frame.f_back is not None and _layer(frame.f_back.f_code.co_filename) == room:
            return  # within a room: its entry was walked
        rooms: list[str] = []
        while frame is not None:
            room = _layer(frame.f_code.co_filename)
            if room is not None and (not rooms or rooms[-1] != room):
                rooms.append(room)
            frame = frame.f_back
        if len(rooms) > 1:  # a lone kernel frame has no Python caller (the compiled kernels' dispatcher calls it)
            walks[tuple(reversed(rooms))] += 1

    with contextlib.redirect_stdout(io.StringIO()):
        assert main(argv) == 0  # warm: the kernels compiled and the catalogue read outside the profile
        sys.setprofile(profile)
        try:
            code = main(argv)
        finally:
            sys.setprofile(None)
    assert code == 0
    return walks


@pytest.fixture(scope="module")
def record(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("walk") / "record.csv"
    with contextlib.redirect_stdout(io.StringIO()):
        assert main(["simulate", "--probe", "mascot", "--quantity", "acceleration", "--out", str(path)]) == 0
    return path


@pytest.mark.parametrize(
    "argv",
    [
        ["predict", "--probe", "mascot", "--samples", "20", "--seed", "1"],
        ["predict", "--probe", "philae", "--restitution", "0.3", "--incidence-angle", "30 deg"],
        ["trade", "--probe", "mascot,philae", "--speed", "0.1,0.5", "--samples", "20"],
        ["requirement", "--probe", "mascot", "--noise", "30 um"],
        "invert",
    ],
    ids=["predict", "predict-oblique", "trade", "requirement", "invert"],
)
def test_a_scene_walks_down_the_layers_entering_each_once(argv, record):
    if argv == "invert":
        argv = ["invert", str(record), "--probe", "mascot", "--body", "ryugu", "--impact-speed", "0.11 m/s"]
    walks = _walks(argv)
    assert walks, "no call reached the physics or the kernels"
    assert any(walk[:3] == ("cli", "api", "workflows") for walk in walks), "the command's work goes through the API"
    for walk in walks:  # the CLI also renders a result (its report(), a method of the workflow's result type)
        _check(walk)


def _check(walk: tuple[str, ...]) -> None:
    assert walk[0] == "cli", f"a call outside the command: {' > '.join(walk)}"
    order = [LAYERS.index(room) for room in walk if room in LAYERS]
    assert order == sorted(set(order)), f"a layer called one above it or was entered twice: {' > '.join(walk)}"


@pytest.mark.parametrize("walk", [("cli", "api", "workflows", "physics", "workflows", "physics"),
                                  ("cli", "workflows", "plots", "physics"), ("api", "workflows", "physics")])
def test_a_walk_back_up_or_from_outside_the_command_is_caught(walk):
    with pytest.raises(AssertionError):
        _check(walk)
    _check(("cli", "api", "workflows", "catalogue", "physics", "kernels"))
