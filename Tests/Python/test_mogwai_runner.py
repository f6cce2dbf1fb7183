"""The `mogwai` executable: rendering and capturing from scripts, its stats line, exit codes."""
import os
import tempfile
import unittest

import numpy

from mogwai_test_support import (CORNELL_BOX, DIRECT_LIGHTING, STATS_LINE, describe, read_exr, run_mogwai,
                                 script)


class RenderAndCapture(unittest.TestCase):
    def test_graph_script_captures_the_last_frame_into_output_dir(self):
        with tempfile.TemporaryDirectory() as out:
            result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", DIRECT_LIGHTING, "--width", "64",
                                "--height", "48", "--frames", "3", "--output-dir", out)
            self.assertEqual(result.returncode, 0, describe(result))
            self.assertNotIn("validation layer reported", result.stderr)

            stats = STATS_LINE.search(result.stdout)
            self.assertIsNotNone(stats, describe(result))
            self.assertEqual(stats["graph"], "DirectLighting")
            self.assertEqual(stats["scene"], CORNELL_BOX)
            self.assertEqual((stats["width"], stats["height"], stats["frames"]), ("64", "48", "3"))
            self.assertGreater(float(stats["ms"]), 0.0)
            self.assertGreater(float(stats["rays"]), 0.0, "DirectLighting traces shadow rays")
            self.assertEqual(len(STATS_LINE.findall(result.stdout)), 1, "exactly one stats line")

            # Frames 0, 1, 2 were rendered; only the last one is captured.
            self.assertEqual(sorted(os.listdir(out)), ["Mogwai.AccumulatePass.output.2.exr",
                                                       "Mogwai.ToneMapper.dst.2.exr",
                                                       "Mogwai.ToneMapper.dst.2.png"])
            width, height, tonemapped = read_exr(os.path.join(out, "Mogwai.ToneMapper.dst.2.exr"))
            self.assertEqual((width, height), (64, 48))
            self.assertTrue(numpy.isfinite(tonemapped).all())
            self.assertGreaterEqual(tonemapped[..., :3].min(), 0.0)
            self.assertLessEqual(tonemapped[..., :3].max(), 1.0)
            self.assertGreater(tonemapped[..., :3].mean(), 0.01, "the lit Cornell box is not black")

            width, height, radiance = read_exr(os.path.join(out, "Mogwai.AccumulatePass.output.2.exr"))
            self.assertEqual((width, height), (64, 48))
            self.assertTrue(numpy.isfinite(radiance).all())
            self.assertGreaterEqual(radiance[..., :3].min(), 0.0)

    def test_script_schedules_captures_and_uses_the_clock(self):
        with tempfile.TemporaryDirectory() as out:
            result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", script("capture_schedule.py"),
                                "--output-dir", out)
            self.assertEqual(result.returncode, 0, describe(result))
            stats = STATS_LINE.search(result.stdout)
            self.assertIsNotNone(stats, describe(result))
            # The script rendered 5 frames and scheduled nothing later: the runner adds none.
            self.assertEqual((stats["width"], stats["height"], stats["frames"]), ("40", "30", "5"))
            files = set(os.listdir(out))
            for frame in (1, 3):
                for output in ("ToneMapper.dst", "AccumulatePass.output"):
                    self.assertIn(f"Scheduled.{output}.{frame}.exr", files)
                self.assertIn(f"Scheduled.ToneMapper.dst.{frame}.png", files)
            self.assertNotIn("Scheduled.ToneMapper.dst.0.exr", files)
            self.assertNotIn("Scheduled.ToneMapper.dst.2.exr", files)
            self.assertNotIn("Scheduled.AccumulatePass.output.1.png", files, "radiance gets no PNG")
            self.assertIn("Paused.ToneMapper.dst.4.exr", files)
            width, height, _ = read_exr(os.path.join(out, "Scheduled.AccumulatePass.output.3.exr"))
            self.assertEqual((width, height), (40, 30))

    def test_frames_rendered_by_the_script_count_towards_frames(self):
        result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", script("renders_two_frames.py"),
                            "--width", "16", "--height", "16", "--frames", "3")
        self.assertEqual(result.returncode, 0, describe(result))
        self.assertEqual(STATS_LINE.search(result.stdout)["frames"], "3", describe(result))
        # The script's own output comes first, not when the interpreter shuts down.
        self.assertEqual(result.stdout.splitlines()[0], "script rendered 2 frames", describe(result))


class Failures(unittest.TestCase):
    def test_python_exception_prints_the_traceback_and_exits_1(self):
        path = script("raises.py")
        result = run_mogwai("--headless", "-s", path)
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertIn("Traceback (most recent call last):", result.stderr)
        self.assertIn(f'File "{path}", line 14, in <module>', result.stderr)
        self.assertIn("in configure_experiment", result.stderr)
        self.assertIn("in check_settings", result.stderr)
        self.assertIn("ValueError: samplesPerPixel must be >= 0 in this experiment", result.stderr)
        self.assertNotIn("stats:", result.stdout)

    def test_unknown_pass_type_names_the_type_and_exits_non_zero(self):
        path = script("unknown_pass.py")
        result = run_mogwai("--headless", "-s", path)
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertIn("NoSuchPassType", result.stderr)
        self.assertIn("FalcorError", result.stderr)
        self.assertIn("in render_graph_Broken", result.stderr, "the traceback points at the script")
        self.assertNotIn("stats:", result.stdout)

    def test_script_exit_code_becomes_the_runner_exit_code(self):
        result = run_mogwai("--headless", "-s", script("exits.py"))
        self.assertEqual(result.returncode, 3, describe(result))

    def test_device_without_ray_queries_names_the_missing_feature(self):
        result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", DIRECT_LIGHTING,
                            env={"VISCACHE_DISABLE_FEATURES": "rayQuery"})
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertIn("no Vulkan device supports what VisCache needs", result.stderr)
        self.assertIn("missing rayQuery", result.stderr)
        self.assertNotIn("Traceback", result.stderr)

    def test_missing_script_is_one_clear_error(self):
        result = run_mogwai("--headless", "-s", "/nonexistent/graph.py")
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertEqual(result.stderr.strip(), "error: script '/nonexistent/graph.py': cannot open the file")

    def test_missing_scene_names_the_path(self):
        result = run_mogwai("--headless", "-S", "/nonexistent/scene.gltf", "-s", DIRECT_LIGHTING)
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertIn("/nonexistent/scene.gltf", result.stderr)
        self.assertTrue(result.stderr.startswith("error: "), describe(result))

    def test_no_graph_is_an_error(self):
        result = run_mogwai("--headless", "--frames", "1")
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertIn("no render graph", result.stderr)

    def test_bad_flags_print_usage_and_exit_2(self):
        for args in (["--bogus"], ["--width", "abc"], ["--width", "0"], ["--frames", "-1"], ["-s"],
                     ["-v", "7"], ["--headless=yes"]):
            with self.subTest(args=args):
                result = run_mogwai(*args)
                self.assertEqual(result.returncode, 2, describe(result))
                self.assertIn("usage: mogwai", result.stderr)

    def test_help_prints_usage_and_exits_0(self):
        result = run_mogwai("--help")
        self.assertEqual(result.returncode, 0, describe(result))
        self.assertIn("--output-dir DIR", result.stdout)


class SceneFiles(unittest.TestCase):
    """A scene's external files must stay in its folder unless --allow-outside-files says otherwise."""

    @staticmethod
    def write_scene(root, uri):
        """A one-triangle glTF in <root>/scene/ whose buffer is `uri`, its bytes in <root>/outside.bin."""
        import json
        import struct
        data = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
        with open(os.path.join(root, "outside.bin"), "wb") as f:
            f.write(data)
        os.makedirs(os.path.join(root, "scene"), exist_ok=True)
        doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
               "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
               "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                              "min": [0, 0, 0], "max": [1, 1, 0]}],
               "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
               "buffers": [{"uri": uri, "byteLength": len(data)}]}
        path = os.path.join(root, "scene", "escape.gltf")
        with open(path, "w") as f:
            json.dump(doc, f)
        return path

    def test_a_buffer_outside_the_folder_is_refused_unless_allowed(self):
        with tempfile.TemporaryDirectory() as root:
            scene = self.write_scene(root, "../outside.bin")
            args = ["--headless", "-S", scene, "-s", DIRECT_LIGHTING, "--width", "8", "--height", "8", "--frames", "1",
                    "--output-dir", os.path.join(root, "out")]
            refused = run_mogwai(*args)
            self.assertEqual(refused.returncode, 1, describe(refused))
            self.assertIn("escape.gltf: buffers[0].uri: '../outside.bin'", refused.stderr)
            self.assertIn("outside the scene's folder", refused.stderr)
            allowed = run_mogwai("--allow-outside-files", *args)
            self.assertEqual(allowed.returncode, 0, describe(allowed))
            # One triangle and no light: it renders, and says why it is black.
            self.assertIn("the scene has no lights", allowed.stderr)


if __name__ == "__main__":
    unittest.main()
