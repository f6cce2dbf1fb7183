"""Image tests (Falcor's image tests): a graph script renders a scene headless for a number of
frames; each captured output is compared with a committed reference EXR by `imagecompare`
with a metric and a tolerance per output. NaN/Inf in a capture always fails.

A test is a file tests/<Name>.py that defines

    IMAGE_TEST = {
        "graph": "scripts/graphs/DirectLighting.py",   # relative to the source tree
        "scene": "Scenes/CornellBox.gltf",
        "width": 64, "height": 64, "frames": 8,
        "outputs": {"AccumulatePass.output": {"metric": "mse", "tolerance": 1e-9}},
    }

and its references are Tests/Data/images/<Name>/<Pass.field>.exr
(scripts/update_image_references.py writes them).
"""
import os
import runpy
import subprocess

SOURCE_DIR = os.environ.get("VISCACHE_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
TESTS_DIR = os.path.join(SOURCE_DIR, "Tests", "Image", "tests")
REFERENCE_DIR = os.path.join(SOURCE_DIR, "Tests", "Data", "images")
METRICS = ("mse", "rmse", "relmse", "mae")
REQUIRED_KEYS = ("graph", "scene", "width", "height", "frames", "outputs")


def scratch_directory():
    """A fresh temporary directory under $IMAGE_TEST_SCRATCH (ctest sets it to a folder of the
    build tree; created here, since the tests run in parallel in any order), else under the
    system's temporary directory. The caller cleans it up (a TemporaryDirectory)."""
    import tempfile
    scratch = os.environ.get("IMAGE_TEST_SCRATCH")
    if scratch:
        os.makedirs(scratch, exist_ok=True)
    return tempfile.TemporaryDirectory(dir=scratch)


class ImageTestError(Exception):
    """A test definition or a render that cannot be used (not a metric failure)."""


def test_names():
    return sorted(f[:-3] for f in os.listdir(TESTS_DIR) if f.endswith(".py") and not f.startswith("_"))


def load_test(name_or_path):
    """The IMAGE_TEST dict of a test (by name or by path), checked, with "name" added."""
    path = name_or_path if name_or_path.endswith(".py") else os.path.join(TESTS_DIR, name_or_path + ".py")
    test = runpy.run_path(path).get("IMAGE_TEST")
    if not isinstance(test, dict):
        raise ImageTestError(f"{path}: defines no IMAGE_TEST dict")
    missing = [k for k in REQUIRED_KEYS if k not in test]
    if missing:
        raise ImageTestError(f"{path}: IMAGE_TEST lacks {', '.join(missing)}")
    for output, spec in test["outputs"].items():
        if spec.get("metric", "mse") not in METRICS:
            raise ImageTestError(f"{path}: output {output}: metric must be one of {METRICS}")
        if not spec.get("tolerance", 0.0) >= 0.0:
            raise ImageTestError(f"{path}: output {output}: tolerance must be >= 0")
    test = dict(test)
    test["name"] = os.path.splitext(os.path.basename(path))[0]
    return test


def reference_path(test, output):
    return os.path.join(REFERENCE_DIR, test["name"], output + ".exr")


def capture_path(test, output, output_dir):
    # The runner captures the marked outputs of the last frame: <dir>/Mogwai.<output>.<frame>.exr
    return os.path.join(output_dir, f"Mogwai.{output}.{test['frames'] - 1}.exr")


def render(test, mogwai, output_dir, timeout=900):
    """Renders the test headless with the validation layer on; returns {output: capture path}.
    Raises ImageTestError with the runner's output if it fails or the layer reported anything."""
    os.makedirs(output_dir, exist_ok=True)
    command = [mogwai, "--headless", "--validation",
               "-S", os.path.join(SOURCE_DIR, test["scene"]), "-s", os.path.join(SOURCE_DIR, test["graph"]),
               "--width", str(test["width"]), "--height", str(test["height"]),
               "--frames", str(test["frames"]), "--output-dir", output_dir]
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    if result.returncode != 0 or "validation layer reported" in result.stderr:
        raise ImageTestError(f"{' '.join(command)}\nexit code {result.returncode}\n--- stdout\n{result.stdout}"
                             f"\n--- stderr\n{result.stderr}")
    captures = {}
    for output in test["outputs"]:
        path = capture_path(test, output, output_dir)
        if not os.path.exists(path):
            raise ImageTestError(f"the render wrote no capture of {output} (expected {path}); is it a marked output "
                                 f"of the graph?\n--- stdout\n{result.stdout}")
        captures[output] = path
    return captures


def compare(imagecompare, capture, reference, metric, tolerance, heat_map):
    """Runs imagecompare; returns (exit code, metric value or None, its stderr)."""
    result = subprocess.run([imagecompare, "-m", metric, "-t", repr(float(tolerance)), "-e", heat_map,
                             capture, reference], capture_output=True, text=True)
    try:
        value = float(result.stdout.strip())
    except ValueError:
        value = None
    return result.returncode, value, result.stderr.strip()
