"""Render-graph scripts in the form Falcor 5-7 users write them: module-level createPass(type,
dict) with graph.addPass(pass, name), updatePass, getDictionary(), and the error for a Falcor
pass type this renderer does not have. A Falcor-style script renders the same image as the same
graph written with this project's own API (scripts/graphs/ReSTIRDI.py)."""
import os
import tempfile
import unittest

import numpy

import falcor
from mogwai_test_support import CORNELL_BOX, SOURCE_DIR, describe, read_exr, run_mogwai, script

MOGWAI = falcor.Mogwai(width=16, height=16, validation=True)


class FalcorScriptingApi(unittest.TestCase):
    def test_create_pass_then_add_pass(self):
        g = falcor.RenderGraph("AddPass")
        tone = falcor.createPass("ToneMapper", {"exposure": 0.5})
        self.assertEqual(tone.type, "ToneMapper")
        self.assertEqual(tone.getDictionary()["exposure"], 0.5)
        g.addPass(tone, "Tone")
        self.assertEqual(tone.name, "Tone")
        self.assertIs(g.getPass("Tone"), tone)
        g.add_pass(falcor.createPass("AccumulatePass"), "Accumulate")
        g.addEdge("Accumulate.output", "Tone.src")
        self.assertEqual(g.passes, ["Tone", "Accumulate"])

    def test_a_pass_belongs_to_one_graph_at_a_time(self):
        first, second = falcor.RenderGraph("First"), falcor.RenderGraph("Second")
        tone = falcor.createPass("ToneMapper")
        first.addPass(tone, "Tone")
        with self.assertRaises(falcor.FalcorError) as caught:
            second.addPass(tone, "Tone")
        self.assertIn("already in graph 'First' as 'Tone'", str(caught.exception))
        with self.assertRaises(falcor.FalcorError):
            first.addPass(tone, "ToneAgain")
        first.removePass("Tone")
        second.addPass(tone, "Tone")  # free again once removed

    def test_update_pass_keeps_edges_and_outputs(self):
        g = falcor.RenderGraph("Update")
        g.addPass(falcor.createPass("AccumulatePass"), "Accumulate")
        g.addPass(falcor.createPass("ToneMapper", {"exposure": 1.0}), "Tone")
        g.addEdge("Accumulate.output", "Tone.src")
        g.markOutput("Tone.dst")
        old = g.getPass("Tone")
        g.updatePass("Tone", {"exposure": -1.5, "autoExposure": True})
        new = g.getPass("Tone")
        self.assertIsNot(new, old)
        self.assertEqual(new.getDictionary()["exposure"], -1.5)
        self.assertIs(new.getDictionary()["autoExposure"], True)
        self.assertEqual(g.outputs, ["Tone.dst"])
        g.removeEdge("Accumulate.output", "Tone.src")  # the edge is still there to remove
        g.addPass(old, "OldTone")  # the replaced pass left the graph
        with self.assertRaises(falcor.FalcorError) as caught:
            g.update_pass("Tone", {"exposure": "bright"})
        self.assertIn("cannot update pass 'Tone' of type 'ToneMapper'", str(caught.exception))
        self.assertEqual(g.getPass("Tone").getDictionary()["exposure"], -1.5, "a failed update leaves the pass")
        with self.assertRaises(falcor.FalcorError):
            g.updatePass("Missing", {})

    def test_a_falcor_pass_we_do_not_have_lists_the_pass_types(self):
        for make in (lambda: falcor.createPass("PathTracer", {}),
                     lambda: falcor.RenderGraph("G").createPass("PT", "GBufferRaster", {})):
            with self.assertRaises(falcor.FalcorError) as caught:
                make()
            message = str(caught.exception)
            self.assertIn("unknown render pass type", message)
            for known in ["'AccumulatePass'", "'GBufferRT'", "'ReSTIRDI'", "'RTXDIPass'", "'ToneMapper'", "'VBufferRT'", "'VisCache'"]:
                self.assertIn(known, message)


class FalcorOptionNames(unittest.TestCase):
    def test_enums_and_their_names_are_one_value(self):
        tone = falcor.createPass("ToneMapper", {"operator": falcor.ToneMapOp.Reinhard, "exposureCompensation": 1.5})
        self.assertEqual(tone.getDictionary()["operator"], "Reinhard")
        self.assertEqual(tone.getDictionary()["exposure"], 1.5)
        self.assertEqual(falcor.createPass("ToneMapper", {"operator": "Reinhard"}).getDictionary(), tone.getDictionary()
                         | {"exposure": 0.0})
        accumulate = falcor.createPass("AccumulatePass", {"overflowMode": falcor.AccumulateOverflowMode.EMA,
                                                          "precisionMode": falcor.AccumulatePrecision.Single,
                                                          "maxFrameCount": 8})
        self.assertEqual(accumulate.getDictionary(), {"enabled": True, "maxFrameCount": 8, "overflowMode": "EMA",
                                                      "precisionMode": "Single"})
        with self.assertRaises(falcor.FalcorError) as caught:
            falcor.createPass("AccumulatePass", {"overflowMode": "Wrap"})
        self.assertIn("'overflowMode' must be", str(caught.exception))

    def test_unmodelled_options_set_to_other_than_falcors_defaults_are_warned_about_once(self):
        result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", script("falcor_options.py"), "--frames", "2",
                            "--width", "16", "--height", "16")
        self.assertEqual(result.returncode, 0, describe(result))
        warnings = [line for line in result.stderr.splitlines() if "is not modelled" in line]
        self.assertEqual(len(warnings), 3, describe(result))
        for key in ["'precisionMode' = \"Double\"", "'whiteBalance' = true", "'exposureValue' = 1.0"]:
            self.assertEqual(sum(key in w for w in warnings), 1, f"{key}: {warnings}")
        self.assertNotIn("whitePoint", result.stderr)
        self.assertNotIn("filmSpeed", result.stderr)
        self.assertNotIn("unknown property", result.stderr)


class FalcorStyleScriptRendersLikeOurs(unittest.TestCase):
    def test_same_capture_as_the_graph_written_with_our_api(self):
        """8 frames of CornellBox at 32² through mogwai: the Falcor-style script (createPass,
        addPass, updatePass, addFrames) and scripts/graphs/ReSTIRDI.py give the same pixels."""
        self.check_same_capture("falcor_style_restir.py", "ReSTIRDI.py")

    def test_same_capture_with_an_execution_edge_and_enums(self):
        """The shipped default graph: Falcor-style (execution edge, enums, addFrames) against
        scripts/graphs/ReSTIRDI_VisCache.py, the same pixels."""
        self.check_same_capture("falcor_style_viscache.py", "ReSTIRDI_VisCache.py")

    def check_same_capture(self, falcor_script, our_script):
        images = {}
        with tempfile.TemporaryDirectory() as out:
            for name, path in [("falcor", script(falcor_script)),
                               ("ours", os.path.join(SOURCE_DIR, "scripts", "graphs", our_script))]:
                folder = os.path.join(out, name)
                result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", path, "--frames", "8", "--width", "32",
                                    "--height", "32", "--output-dir", folder, "--validation")
                self.assertEqual(result.returncode, 0, describe(result))
                exrs = sorted(f for f in os.listdir(folder) if f.endswith(".exr"))
                self.assertTrue(exrs, describe(result))
                images[name] = {f.split(".")[-3] + "." + f.split(".")[-2]: read_exr(os.path.join(folder, f))[2] for f in exrs}
        self.assertEqual(sorted(images["falcor"]), sorted(images["ours"]))
        for output, image in images["falcor"].items():
            self.assertTrue(numpy.isfinite(image).all())
            numpy.testing.assert_array_equal(image, images["ours"][output], err_msg=output)


if __name__ == "__main__":
    unittest.main()
