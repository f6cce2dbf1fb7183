"""Every scene of the committed suite renders headless with the DirectLighting graph: the run
is clean (exit 0, no validation message, no importer warning but the known one) and the
capture is finite and lit."""
import os
import tempfile
import time
import unittest

import numpy

from mogwai_test_support import DIRECT_LIGHTING, SOURCE_DIR, STATS_LINE, describe, read_exr, run_mogwai

SUITE = ["CornellBox", "CornellLights", "Pillars", "Blinds", "City", "Orbit", "Sun"]
SIZE, FRAMES = 64, 2
# Until the importer evaluates animations it says once that it keeps the static transforms;
# that is the only warning a suite scene may cause.
ALLOWED_WARNING = "animations are not imported"


def render(name, out):
    path = os.path.join(SOURCE_DIR, "Scenes", name + ".gltf")
    start = time.monotonic()
    # --validation as well as the ctest environment's VISCACHE_VALIDATION=1: this test is about
    # clean runs, so it does not depend on how it is started.
    result = run_mogwai("--headless", "--validation", "-S", path, "-s", DIRECT_LIGHTING, "--width", str(SIZE),
                        "--height", str(SIZE), "--frames", str(FRAMES), "--output-dir", out)
    return path, result, time.monotonic() - start


class SuiteRendersWithDirectLighting(unittest.TestCase):
    def check_scene(self, name):
        with tempfile.TemporaryDirectory() as out:
            path, result, seconds = render(name, out)
            print(f"{name}: rendered {SIZE}x{SIZE}, {FRAMES} frames in {seconds:.1f} s")
            self.assertEqual(result.returncode, 0, describe(result))
            self.assertNotIn("validation layer reported", result.stderr, describe(result))
            warnings = [line for line in result.stderr.splitlines()
                        if line.startswith("warning: ") and ALLOWED_WARNING not in line]
            self.assertEqual(warnings, [], describe(result))
            stats = STATS_LINE.search(result.stdout)
            self.assertIsNotNone(stats, describe(result))
            self.assertEqual(stats["scene"], path)
            self.assertGreater(float(stats["rays"]), 0.0, "DirectLighting traces shadow rays")

            last = FRAMES - 1
            width, height, radiance = read_exr(os.path.join(out, f"Mogwai.AccumulatePass.output.{last}.exr"))
            self.assertEqual((width, height), (SIZE, SIZE))
            self.assertTrue(numpy.isfinite(radiance).all(), f"{name}: non-finite radiance")
            self.assertGreaterEqual(radiance[..., :3].min(), 0.0)
            _, _, tonemapped = read_exr(os.path.join(out, f"Mogwai.ToneMapper.dst.{last}.exr"))
            self.assertTrue(numpy.isfinite(tonemapped).all())
            rgb = tonemapped[..., :3]
            print(f"{name}: tone-mapped mean {rgb.mean():.4f}, lit pixels {(rgb.max(axis=2) > 0.01).mean():.0%}")
            # Not black: lit on average and in more than the few pixels that see an emitter. Two
            # samples per pixel of hundreds of lights leave many pixels black (that is the hard
            # case), so the bounds are low; a scene whose lights do not reach it gives 0.
            self.assertGreater(rgb.mean(), 0.01, f"{name}: the image is (nearly) black")
            self.assertGreater((rgb.max(axis=2) > 0.01).mean(), 0.02, f"{name}: almost every pixel is black")


class SceneStatistics(unittest.TestCase):
    """The runner's read-only scene statistics (scripts/bench/scene_load.py reports them)."""

    def test_counts_and_times_of_a_loaded_scene(self):
        import falcor
        m = falcor.Mogwai(width=16, height=16, validation=True)
        for name in ("scene_load_ms", "scene_blas_build_ms", "scene_triangle_count", "scene_light_count"):
            self.assertIsNone(getattr(m, name), f"{name} before any scene is loaded")
        m.load_scene(os.path.join(SOURCE_DIR, "Scenes", "CornellLights.gltf"))
        self.assertEqual(m.scene_triangle_count, 26, "the room's 12 and the block's 12 once, one tile's 2")
        self.assertEqual(m.scene_light_count, 128, "every instance's emissive triangles")
        self.assertGreater(m.scene_load_ms, 0.0)
        self.assertGreater(m.scene_blas_build_ms, 0.0)
        self.assertLessEqual(m.scene_blas_build_ms, m.scene_load_ms)


def add_scene_test(name):
    setattr(SuiteRendersWithDirectLighting, f"test_{name}", lambda self: self.check_scene(name))


for scene in SUITE:
    add_scene_test(scene)


if __name__ == "__main__":
    unittest.main()
