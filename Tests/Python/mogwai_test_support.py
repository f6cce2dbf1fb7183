"""Shared helpers of the runner and module tests: paths, running `mogwai`, reading captures."""
import os
import re
import subprocess
import sys

SOURCE_DIR = os.environ.get("VISCACHE_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
SCRIPTS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scripts")
CORNELL_BOX = os.path.join(SOURCE_DIR, "Scenes", "CornellBox.gltf")
DIRECT_LIGHTING = os.path.join(SOURCE_DIR, "scripts", "graphs", "DirectLighting.py")

# The exact line the runner prints after its last frame (docs/USAGE.md, "Mogwai").
STATS_LINE = re.compile(
    r"^stats: graph=(?P<graph>\S+) scene=(?P<scene>\S+) resolution=(?P<width>\d+)x(?P<height>\d+) "
    r"frames=(?P<frames>\d+) ms/frame=(?P<ms>[0-9.]+) shadow rays/pixel=(?P<rays>[0-9.]+)$", re.M)


def mogwai_path():
    path = os.environ.get("MOGWAI")
    if not path:
        raise RuntimeError("MOGWAI is not set: run these tests through ctest (it passes the runner's path)")
    return path


def run_mogwai(*args, timeout=600, env=None, cwd=None):
    """Runs the runner with `args` (and extra environment variables `env`, in folder `cwd`);
    returns the CompletedProcess (text stdout/stderr)."""
    environment = dict(os.environ, **(env or {}))
    return subprocess.run([mogwai_path(), *args], capture_output=True, text=True, timeout=timeout, env=environment,
                          cwd=cwd)


def script(name):
    return os.path.join(SCRIPTS_DIR, name)


def read_exr(path):
    """(width, height, float32 array of shape (height, width, 4)) through falcor.read_exr."""
    import falcor
    import numpy
    width, height, texels = falcor.read_exr(path)
    return width, height, numpy.frombuffer(texels, dtype=numpy.float32).reshape(height, width, 4)


def describe(result):
    """The process's output, for assertion messages."""
    return f"exit code {result.returncode}\n--- stdout\n{result.stdout}\n--- stderr\n{result.stderr}"
