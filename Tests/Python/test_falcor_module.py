"""The importable `falcor` module: render graphs and the runner driven from a plain Python."""
import os
import runpy
import tempfile
import unittest

import numpy

import falcor
from mogwai_test_support import CORNELL_BOX, DIRECT_LIGHTING, read_exr

# One runner (and device) for the whole file: creating a device costs more than the tests.
MOGWAI = falcor.Mogwai(width=32, height=24, validation=True)


class GraphEditing(unittest.TestCase):
    def test_properties_round_trip_with_their_python_types(self):
        g = falcor.RenderGraph("Properties")
        g.create_pass("ToneMapper", "ToneMapper", {"exposure": 0.5, "autoExposure": True})
        properties = g.get_pass("ToneMapper").properties
        self.assertEqual(properties["exposure"], 0.5)
        self.assertIs(properties["autoExposure"], True, "a bool stays a bool, not 1")
        self.assertEqual(g.getPass("ToneMapper").type, "ToneMapper")
        self.assertEqual(g.getPass("ToneMapper").name, "ToneMapper")

    def test_camel_case_aliases_edit_the_same_graph(self):
        g = falcor.RenderGraph("Aliases")
        g.createPass("Accumulate", "AccumulatePass", {"enabled": False})
        g.createPass("ToneMapper", "ToneMapper")
        g.addEdge("Accumulate.output", "ToneMapper.src")
        g.markOutput("ToneMapper.dst")
        g.mark_output("Accumulate.output")
        self.assertEqual(g.outputs, ["ToneMapper.dst", "Accumulate.output"])
        g.unmark_output("Accumulate.output")
        self.assertEqual(g.outputs, ["ToneMapper.dst"])
        self.assertEqual(sorted(g.passes), ["Accumulate", "ToneMapper"])
        g.remove_edge("Accumulate.output", "ToneMapper.src")

    def test_unconvertible_property_is_a_type_error_naming_the_key(self):
        g = falcor.RenderGraph("BadProperty")
        with self.assertRaises(TypeError) as caught:
            g.create_pass("ToneMapper", "ToneMapper", {"exposure": {1, 2}})
        self.assertIn("['exposure']", str(caught.exception))
        with self.assertRaises(TypeError):
            g.create_pass("ToneMapper", "ToneMapper", ["not", "a", "dict"])

    def test_graph_errors_are_falcor_errors_with_context(self):
        g = falcor.RenderGraph("Errors")
        with self.assertRaises(falcor.FalcorError) as caught:
            g.create_pass("X", "NoSuchPassType")
        self.assertIn("NoSuchPassType", str(caught.exception))
        self.assertTrue(issubclass(falcor.FalcorError, RuntimeError))
        g.create_pass("ToneMapper", "ToneMapper")
        with self.assertRaises(falcor.FalcorError) as caught:
            g.add_edge("Missing.out", "ToneMapper.src")
        self.assertIn("Missing", str(caught.exception))
        with self.assertRaises(KeyError):
            g.get_pass("Missing")

    def test_old_scripts_can_load_pass_libraries_by_file_name(self):
        path = falcor.loadRenderPassLibrary("ToneMapper.dll")
        self.assertTrue(path.endswith(os.path.join("plugins", "ToneMapper.so")), path)
        with self.assertRaises(falcor.FalcorError) as caught:
            falcor.load_render_pass_library("NoSuchLibrary")
        self.assertIn("NoSuchLibrary", str(caught.exception))

    def test_render_frame_without_a_graph_is_an_error(self):
        runner = falcor.Mogwai(width=8, height=8)
        with self.assertRaises(falcor.FalcorError) as caught:
            runner.renderFrame()
        self.assertIn("no render graph", str(caught.exception))

    def test_clock_rejects_invalid_values(self):
        with self.assertRaises(ValueError):
            MOGWAI.clock.frame = -1
        with self.assertRaises(falcor.FalcorError):
            MOGWAI.clock.framerate = 0


class ExrFiles(unittest.TestCase):
    def test_write_exr_is_the_inverse_of_read_exr(self):
        texels = numpy.random.default_rng(3).uniform(-2.0, 5.0, size=(3, 5, 4)).astype(numpy.float32)
        with tempfile.TemporaryDirectory() as directory:
            path = os.path.join(directory, "round_trip.exr")
            falcor.write_exr(path, 5, 3, texels.tobytes())
            width, height, data = falcor.read_exr(path)
        self.assertEqual((width, height), (5, 3))
        numpy.testing.assert_array_equal(numpy.frombuffer(data, numpy.float32).reshape(3, 5, 4), texels)

    def test_write_exr_refuses_texels_of_the_wrong_size(self):
        with tempfile.TemporaryDirectory() as directory:
            path = os.path.join(directory, "wrong.exr")
            with self.assertRaises(ValueError) as caught:
                falcor.write_exr(path, 4, 4, bytes(4 * 4 * 3 * 4))  # RGB, not RGBA
            self.assertFalse(os.path.exists(path), "nothing is written")
        self.assertIn("expected width * height * 4 float32 = 256", str(caught.exception))


class StandaloneRendering(unittest.TestCase):
    def test_render_and_capture_from_plain_python(self):
        MOGWAI.load_scene(CORNELL_BOX)
        # The graph script's `m.addGraph` raises NameError outside the runner; the graph is
        # still defined, as in Falcor.
        graph = runpy.run_path(DIRECT_LIGHTING)["DirectLighting"]
        MOGWAI.add_graph(graph)
        self.assertIs(MOGWAI.active_graph, graph)
        MOGWAI.clock.frame = 7
        MOGWAI.render_frame()
        MOGWAI.renderFrame()
        self.assertEqual(MOGWAI.clock.frame, 9)
        self.assertEqual(graph.execution_order, ["GBufferRT", "DirectLighting", "AccumulatePass", "ToneMapper"])

        stats = MOGWAI.stats
        self.assertEqual(stats["frame"], 8)
        self.assertEqual(stats["graph"], "DirectLighting")
        self.assertEqual(list(stats["passes"]), graph.execution_order)
        self.assertAlmostEqual(stats["shadowRaysPerPixel"], stats["shadowRays"] / (32 * 24))

        with tempfile.TemporaryDirectory() as out:
            MOGWAI.frame_capture.output_dir = out
            MOGWAI.frameCapture.baseFilename = "Module"
            paths = MOGWAI.frameCapture.capture()
            expected = [os.path.join(out, name) for name in
                        ("Module.ToneMapper.dst.8.exr", "Module.ToneMapper.dst.8.png",
                         "Module.AccumulatePass.output.8.exr")]
            self.assertEqual(paths, expected)
            for path in paths:
                self.assertTrue(os.path.isfile(path), path)
            width, height, image = read_exr(expected[0])
            self.assertEqual((width, height), (32, 24))
            self.assertTrue(numpy.isfinite(image).all())
            self.assertGreater(image[..., :3].mean(), 0.01)

        MOGWAI.resize_frame_buffer(20, 10)
        MOGWAI.render_frame()
        with tempfile.TemporaryDirectory() as out:
            MOGWAI.frameCapture.outputDir = out
            width, height, _ = read_exr(MOGWAI.frameCapture.capture()[0])
            self.assertEqual((width, height), (20, 10))

        self.assertEqual(falcor.device().validation_message_count, 0, falcor.device().validation_messages)


if __name__ == "__main__":
    unittest.main()
