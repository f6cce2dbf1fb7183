"""Falcor's RTXDI graph as Falcor's users have it: VBufferRT and RTXDIPass with Falcor's option
names, enums and defaults, the unchanged scripts/RTXDI.py of Falcor's Mogwai, the V-buffer as
the lighting passes' alternative to the G-buffer (same pixels), and pass properties set in
place from Python. The seed-to-seed comparison of RTXDIPass with our ReSTIRDI graph is in
test_falcor_rtxdi_agreement.py (statistical: release stage only)."""
import os
import re
import shutil
import tempfile
import unittest

import numpy

import falcor
from mogwai_test_support import CORNELL_BOX, SOURCE_DIR, describe, read_exr, run_mogwai, script

MOGWAI = falcor.Mogwai(width=16, height=16, validation=True)

FALCOR_RTXDI_DEFAULTS = {
    "mode": "SpatiotemporalResampling", "localLightCandidateCount": 24, "brdfCandidateCount": 1,
    "testCandidateVisibility": True, "biasCorrection": "Basic", "depthThreshold": 0.1, "normalThreshold": 0.5,
    "samplingRadius": 30.0, "spatialSampleCount": 1, "spatialIterations": 5, "maxHistoryLength": 20,
    "presampledTileCount": 128, "presampledTileSize": 1024, "storeCompactLightInfo": True,
    "infiniteLightCandidateCount": 8, "envLightCandidateCount": 8, "brdfCutoff": 0.0, "boilingFilterStrength": 0.0,
    "rayEpsilon": 1e-3, "enableVisibilityShortcut": False, "enablePermutationSampling": False,
    "useEmissiveTextures": False,
}


def graph_script(body):
    """A mogwai script file holding one graph built by `body` (Python source, uses g)."""
    handle, path = tempfile.mkstemp(suffix=".py", text=True)
    with os.fdopen(handle, "w") as f:
        f.write("from falcor import *\ng = RenderGraph('G')\n" + body + "\nm.addGraph(g)\n")
    return path


def run_graph(body, size=8):
    """Runs the graph `body` for one frame on CornellBox; returns the CompletedProcess."""
    path = graph_script(body)
    try:
        return run_mogwai("--headless", "-S", CORNELL_BOX, "-s", path, "--frames", "1", "--width", str(size), "--height",
                          str(size))
    finally:
        os.unlink(path)


def render(body, outputs, frames=4, size=32, extra=()):
    """Renders the graph `body` on CornellBox; returns {output: image} of the last frame."""
    path = graph_script(body)
    try:
        with tempfile.TemporaryDirectory() as out:
            result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", path, "--frames", str(frames), "--width", str(size),
                                "--height", str(size), "--output-dir", out, "--validation", *extra)
            if result.returncode != 0:
                raise AssertionError(describe(result))
            images = {}
            for output in outputs:
                name = f"Mogwai.{output}.{frames - 1}.exr"
                images[output] = read_exr(os.path.join(out, name))[2]
            return images, result
    finally:
        os.unlink(path)


GBUFFER_EDGES = "\n".join(f"g.addEdge('GBufferRT.{c}', 'L.{c}')" for c in
                          ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"])


class RTXDIPassOptions(unittest.TestCase):
    def test_falcors_defaults(self):
        rtxdi = falcor.createPass("RTXDIPass")
        self.assertEqual(rtxdi.getDictionary(), {"options": FALCOR_RTXDI_DEFAULTS})
        self.assertEqual(falcor.createPass("VBufferRT").getDictionary(), {"samplePattern": "Center", "seed": 0})

    def test_enums_names_and_the_options_struct_are_one_value(self):
        by_enum = falcor.createPass("RTXDIPass", {"options": {"mode": falcor.RTXDIMode.SpatialResampling,
                                                              "biasCorrection": falcor.RTXDIBiasCorrection.RayTraced}})
        by_name = falcor.createPass("RTXDIPass", {"options": {"mode": "SpatialResampling", "biasCorrection": "RayTraced"}})
        by_struct = falcor.createPass("RTXDIPass", {"options": falcor.RTXDIOptions(
            mode=falcor.RTXDIMode.SpatialResampling, biasCorrection=falcor.RTXDIBiasCorrection.RayTraced)})
        self.assertEqual(by_enum.getDictionary(), by_name.getDictionary())
        self.assertEqual(by_struct.getDictionary(), by_name.getDictionary())
        self.assertEqual(by_name.getDictionary()["options"]["mode"], "SpatialResampling")
        self.assertEqual([m.name for m in falcor.RTXDIMode],
                         ["NoResampling", "SpatialResampling", "TemporalResampling", "SpatiotemporalResampling"])
        self.assertEqual([b.name for b in falcor.RTXDIBiasCorrection], ["Off", "Basic", "Pairwise", "RayTraced"])

    def test_the_dictionary_remakes_the_same_pass(self):
        rtxdi = falcor.createPass("RTXDIPass", {"options": {"localLightCandidateCount": 12, "visibility": "VisCache",
                                                            "seed": 7}})
        again = falcor.createPass("RTXDIPass", rtxdi.getDictionary())
        self.assertEqual(again.getDictionary(), rtxdi.getDictionary())
        self.assertEqual(rtxdi.getDictionary()["options"]["visibility"], "VisCache")

    def test_bad_options_name_falcors_option(self):
        cases = [({"options": {"mode": "Sometimes"}}, "option 'mode' must be an RTXDIMode"),
                 ({"options": {"localLightCandidateCount": 100}}, "(Falcor's option 'localLightCandidateCount')"),
                 ({"options": {"samplingRadius": -1.0}}, "(Falcor's option 'samplingRadius')"),
                 ({"options": {"biasCorrection": "Always"}}, "'biasCorrection' must be one of"),
                 ({"options": [1, 2]}, "property 'options' must be a dict of Falcor's RTXDI options")]
        for properties, expected in cases:
            with self.assertRaises(falcor.FalcorError, msg=str(properties)) as caught:
                falcor.createPass("RTXDIPass", properties)
            self.assertIn("RTXDIPass", str(caught.exception))
            self.assertIn(expected, str(caught.exception))

    def test_options_set_away_from_falcors_defaults_are_warned_about_once(self):
        """Falcor's UI-saved form (every option, enums, RTXDIOptions): exactly the three options
        set to something Falcor would do differently are warned about."""
        result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", script("falcor_rtxdi_options.py"), "--frames", "2",
                            "--width", "16", "--height", "16")
        self.assertEqual(result.returncode, 0, describe(result))
        warnings = [line for line in result.stderr.splitlines() if "warning" in line]
        self.assertEqual(len(warnings), 3, describe(result))
        for key in ["'rayEpsilon' = 0.01", "'boilingFilterStrength' = 0.25", "samplePattern \"Halton\""]:
            self.assertEqual(sum(key in w for w in warnings), 1, f"{key}: {warnings}")

    def test_unknown_option_is_warned_about(self):
        result = run_graph("g.addPass(createPass('VBufferRT'), 'V')\n"
                            "g.addPass(createPass('RTXDIPass', {'options': {'candidateCount': 3}}), 'R')\n"
                            "g.addEdge('V.vbuffer', 'R.vbuffer')\ng.markOutput('R.color')")
        self.assertEqual(result.returncode, 0, describe(result))
        self.assertIn("RTXDIPass: unknown option 'candidateCount' in 'options'", result.stderr)

    def test_rtxdipass_needs_the_vbuffer(self):
        result = run_graph("g.addPass(createPass('GBufferRT'), 'G')\ng.addPass(createPass('RTXDIPass'), 'R')\n"
                            "g.addEdge('G.mvec', 'R.mvec')\ng.markOutput('R.color')")
        self.assertNotEqual(result.returncode, 0, describe(result))
        self.assertIn("vbuffer", result.stderr)
        self.assertNotIn("posW", result.stderr, "Falcor's pass has no G-buffer inputs to ask for")


class RTXDIPassChannels(unittest.TestCase):
    def test_falcors_demodulated_outputs_are_not_there_and_say_so(self):
        result = run_graph("g.addPass(createPass('VBufferRT'), 'V')\ng.addPass(createPass('RTXDIPass'), 'R')\n"
                            "g.addEdge('V.vbuffer', 'R.vbuffer')\ng.markOutput('R.diffuseIllumination')")
        self.assertNotEqual(result.returncode, 0, describe(result))
        self.assertIn("diffuseIllumination", result.stderr)
        self.assertIn("emission", result.stderr, "the error lists the outputs there are")

    def test_emission_output_is_the_emitted_part_of_color(self):
        images, _ = render("g.addPass(createPass('VBufferRT'), 'V')\ng.addPass(createPass('RTXDIPass'), 'R')\n"
                           "g.addEdge('V.vbuffer', 'R.vbuffer')\ng.markOutput('R.color')\ng.markOutput('R.emission')",
                           ["R.color", "R.emission"], frames=1)
        emission, color = images["R.emission"][..., :3], images["R.color"][..., :3]
        self.assertGreater(float(emission.max()), 1.0, "the ceiling light is seen")
        self.assertEqual(float(emission[..., 0].min()), 0.0, "the walls do not glow")
        self.assertTrue((color >= emission - 1e-6).all(), "color = emission + reflected light")

    def test_the_visibility_cache_is_one_more_option(self):
        """Off by default (Falcor's picture); 'visibility': 'VisCache' with a VisCache pass before
        RTXDIPass traces fewer final rays (the pass's small-scene fallback off: CornellBox is one)."""
        rays = {}
        for visibility in ["Full", "VisCache"]:
            cache = "g.addPass(createPass('VisCache', {'fallback': False}), 'Cache')\ng.addEdge('Cache', 'R')\n" if visibility == "VisCache" else ""
            _, result = render("g.addPass(createPass('VBufferRT'), 'V')\n"
                               f"g.addPass(createPass('RTXDIPass', {{'options': {{'visibility': '{visibility}'}}}}), 'R')\n"
                               + cache + "g.addEdge('V.vbuffer', 'R.vbuffer')\ng.addEdge('V.mvec', 'R.mvec')\n"
                               "g.markOutput('R.color')", ["R.color"], frames=16)
            rays[visibility] = float(re.search(r"shadow rays/pixel=([0-9.]+)", result.stdout).group(1))
        self.assertLess(rays["VisCache"], rays["Full"], rays)


class FalcorsRTXDIScript(unittest.TestCase):
    def test_runs_unchanged_and_writes_its_tone_mapped_capture(self):
        """Falcor's Mogwai script RTXDI.py, byte for byte, with the command line of its README."""
        with tempfile.TemporaryDirectory() as work:
            shutil.copy(script("RTXDI.py"), os.path.join(work, "RTXDI.py"))
            result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", "RTXDI.py", "--frames", "16", "--output-dir",
                                "out/falcor", "--validation", cwd=work)
            self.assertEqual(result.returncode, 0, describe(result))
            self.assertNotIn("warning", result.stderr, "Falcor's own script sets only options that are modelled")
            folder = os.path.join(work, "out", "falcor")
            self.assertEqual(sorted(os.listdir(folder)), ["Mogwai.ToneMapper.dst.15.exr", "Mogwai.ToneMapper.dst.15.png"])
            width, height, image = read_exr(os.path.join(folder, "Mogwai.ToneMapper.dst.15.exr"))
            self.assertEqual((width, height), (256, 256))
            self.assertTrue(numpy.isfinite(image).all())
            self.assertGreater(float(image[..., :3].mean()), 0.05, "the box is lit")


class VBufferAsTheGBuffersAlternative(unittest.TestCase):
    """The V-buffer rebuilds the G-buffer's surfaces from the scene: a lighting pass fed by
    VBufferRT renders what it renders from GBufferRT's channels, up to float rounding (the view
    ray is rebuilt from the camera and the hit point)."""

    def compare(self, lighting, frames):
        vb, _ = render(f"g.addPass(createPass('VBufferRT'), 'VBufferRT')\n"
                       f"g.addPass(createPass('{lighting}'), 'L')\n"
                       f"g.addEdge('VBufferRT.vbuffer', 'L.vbuffer')\n"
                       + ("g.addEdge('VBufferRT.mvec', 'L.mvec')\n" if lighting == "ReSTIRDI" else "")
                       + "g.markOutput('L.color')", ["L.color"], frames=frames)
        gb, _ = render(f"g.addPass(createPass('GBufferRT'), 'GBufferRT')\n"
                       f"g.addPass(createPass('{lighting}'), 'L')\n" + GBUFFER_EDGES + "\n"
                       + ("g.addEdge('GBufferRT.mvec', 'L.mvec')\n" if lighting == "ReSTIRDI" else "")
                       + "g.markOutput('L.color')", ["L.color"], frames=frames)
        a, b = vb["L.color"][..., :3], gb["L.color"][..., :3]
        close = numpy.abs(a - b) <= 1e-4 * (1.0 + numpy.abs(b))
        self.assertGreater(float(b.mean()), 0.05)
        # ReSTIR's random choices compare floats: a rounding difference may flip one of them.
        self.assertGreaterEqual(close.all(axis=2).mean(), 0.99, f"{lighting}: {numpy.abs(a - b).max()}")

    def test_direct_lighting(self):
        self.compare("DirectLighting", 2)

    def test_restirdi(self):
        self.compare("ReSTIRDI", 4)

    def test_both_kinds_connected_is_refused(self):
        result = run_graph("g.addPass(createPass('VBufferRT'), 'V')\ng.addPass(createPass('GBufferRT'), 'G')\n"
                            "g.addPass(createPass('DirectLighting'), 'L')\n" + GBUFFER_EDGES.replace("'L.", "'L.")
                            .replace("GBufferRT.", "G.") + "\ng.addEdge('V.vbuffer', 'L.vbuffer')\ng.markOutput('L.color')")
        self.assertNotEqual(result.returncode, 0, describe(result))
        self.assertIn("input 'posW' and input 'vbuffer' are both connected", result.stderr)

    def test_vbuffer_outputs(self):
        images, _ = render("g.addPass(createPass('VBufferRT'), 'V')\ng.addPass(createPass('GBufferRT'), 'G')\n"
                           "for o in ['V.vbuffer', 'V.viewW', 'V.depth', 'V.mvec', 'G.viewW', 'G.depth', 'G.mtlParams']:\n"
                           "    g.markOutput(o)", ["V.vbuffer", "V.viewW", "V.depth", "G.viewW", "G.depth", "G.mtlParams"],
                           frames=1, size=16)
        vbuffer = images["V.vbuffer"]  # integers as floats: instance + 1, primitive
        hit = vbuffer[..., 0] > 0
        self.assertEqual(hit.mean(), 1.0, "the Cornell box fills the frame")
        self.assertGreater(len(numpy.unique(vbuffer[..., 0])), 3, "several instances are seen")
        numpy.testing.assert_allclose(images["V.viewW"], images["G.viewW"], atol=1e-6)
        numpy.testing.assert_allclose(images["V.depth"][..., 0], images["G.depth"][..., 0], rtol=1e-5)


class PropertiesSetInPlace(unittest.TestCase):
    def test_setting_properties_remakes_the_pass_in_place(self):
        g = falcor.RenderGraph("InPlace")
        tone = falcor.createPass("ToneMapper", {"exposure": 1.0})
        g.addPass(tone, "Tone")
        tone.properties = {"exposure": -2.0, "operator": falcor.ToneMapOp.Reinhard}
        self.assertIs(g.getPass("Tone"), tone)
        self.assertEqual(tone.name, "Tone")
        self.assertEqual(tone.properties["exposure"], -2.0)
        self.assertEqual(tone.getDictionary()["operator"], "Reinhard")
        with self.assertRaises(falcor.FalcorError):
            tone.properties = {"exposure": "bright"}
        self.assertEqual(tone.properties["exposure"], -2.0, "invalid properties change nothing")
        rtxdi = falcor.createPass("RTXDIPass")
        rtxdi.properties = {"options": {"mode": falcor.RTXDIMode.TemporalResampling}}
        self.assertEqual(rtxdi.getDictionary()["options"]["mode"], "TemporalResampling")

    def test_a_pass_changed_in_place_renders_as_one_made_with_those_properties(self):
        body = ("g.addPass(createPass('GBufferRT'), 'GBufferRT')\n"
                "L = createPass('DirectLighting', {PROPS})\ng.addPass(L, 'L')\n" + GBUFFER_EDGES + "\ng.markOutput('L.color')\n")
        changed, _ = render(body.replace("{PROPS}", "{'samplesPerPixel': 1}") +
                            "L.properties = {'samplesPerPixel': 3, 'seed': 5}", ["L.color"], frames=2)
        direct, _ = render(body.replace("{PROPS}", "{'samplesPerPixel': 3, 'seed': 5}"), ["L.color"], frames=2)
        numpy.testing.assert_array_equal(changed["L.color"], direct["L.color"])


if __name__ == "__main__":
    unittest.main()
