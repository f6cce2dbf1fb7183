"""ErrorMeasure in a rendered graph, driven from plain Python: its statistics reach Python,
match numpy on the captured image, and tell an unbiased estimator (DirectLighting, 1 sample
per pixel per frame) from a biased one (the same samples through the sRGB tone mapper)
against the converged reference committed in Tests/Data/references/."""
import json
import os
import sys
import unittest

import numpy

import falcor

SOURCE_DIR = os.environ.get("VISCACHE_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts"))
import make_references  # noqa: E402
from image_test_support import scratch_directory  # noqa: E402

SCENE = os.path.join(SOURCE_DIR, "Scenes", "CornellBox.gltf")
REFERENCE_SPP = 4096
REFERENCE = os.path.join(SOURCE_DIR, "Tests", "Data", "references",
                         make_references.reference_name(SCENE, 64, 64, REFERENCE_SPP) + ".exr")
FRAMES = 64
GBUFFER_CHANNELS = ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"]

MOGWAI = falcor.Mogwai(width=64, height=64, validation=True)


def read_exr(path):
    width, height, texels = falcor.read_exr(path)
    return numpy.frombuffer(texels, dtype=numpy.float32).reshape(height, width, 4)


def measured_graph(name, through_tone_mapper=False):
    g = falcor.RenderGraph(name)
    g.create_pass("GBufferRT", "GBufferRT", {})
    g.create_pass("DirectLighting", "DirectLighting", {"samplesPerPixel": 1, "seed": 0})
    g.create_pass("ErrorMeasure", "ErrorMeasure", {"referenceImagePath": REFERENCE})
    for channel in GBUFFER_CHANNELS:
        g.add_edge("GBufferRT." + channel, "DirectLighting." + channel)
    if through_tone_mapper:
        g.create_pass("ToneMapper", "ToneMapper", {"operator": "Linear", "clamp": False})
        g.add_edge("DirectLighting.color", "ToneMapper.src")
        g.add_edge("ToneMapper.dst", "ErrorMeasure.source")
    else:
        g.add_edge("DirectLighting.color", "ErrorMeasure.source")
    g.mark_output("DirectLighting.color")
    g.mark_output("ErrorMeasure.bias")
    g.mark_output("ErrorMeasure.biasStdErr")
    return g


class ErrorMeasureInAGraph(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        sidecar = os.path.splitext(REFERENCE)[0] + ".json"
        if not os.path.exists(REFERENCE) or not os.path.exists(sidecar):
            raise AssertionError(f"missing reference {REFERENCE}: scripts/make_references.py --width 64 --height 64 "
                                 f"--output-dir Tests/Data/references writes it")
        with open(sidecar) as f:
            recorded = json.load(f)["sceneSha256"]
        # A reference of another version of the scene would measure the scene change as bias.
        if recorded != make_references.scene_hash(SCENE):
            raise AssertionError(f"{REFERENCE} was made from another version of {SCENE}; regenerate it with "
                                 f"scripts/make_references.py --width 64 --height 64 --output-dir Tests/Data/references")
        MOGWAI.load_scene(SCENE)

    def render(self, graph):
        MOGWAI.add_graph(graph)
        for _ in range(FRAMES):
            MOGWAI.render_frame()
        self.assertEqual(falcor.device().validation_message_count, 0, falcor.device().validation_messages)
        return MOGWAI.stats["passes"]["ErrorMeasure"]

    def capture(self):
        """{"Pass.field": float64 RGB array} of the last frame's marked outputs."""
        with scratch_directory() as out:
            MOGWAI.frame_capture.output_dir = out
            images = {}
            for path in MOGWAI.frame_capture.capture():
                if path.endswith(".exr"):
                    parts = os.path.basename(path).split(".")  # Mogwai.<Pass>.<field>.<frame>.exr
                    images[parts[1] + "." + parts[2]] = read_exr(path)[..., :3].astype(numpy.float64)
        return images

    @staticmethod
    def bias_mean_std_err(std_err):
        """Standard error of biasMean (the mean of per-pixel biases over pixels and RGB): the
        pixels are independent; the channels of a pixel share their light samples, so they are
        taken as fully correlated (the larger, conservative bound)."""
        per_pixel = std_err.mean(axis=2)
        return numpy.sqrt((per_pixel ** 2).sum()) / per_pixel.size

    def test_unbiased_estimator_stays_within_three_standard_errors(self):
        stats = self.render(measured_graph("Unbiased"))
        self.assertEqual(stats["biasFrames"], FRAMES)
        self.assertEqual(stats["nonFinite"], 0)
        # About 0.99 for a Gaussian mean in three channels at k = 3; pixels whose rare non-zero
        # samples all missed in 64 frames (stderr 0, reference > 0) are the rest.
        self.assertGreater(stats["biasWithinSigma"], 0.97, stats)
        images = self.capture()
        color, bias, std_err = images["DirectLighting.color"], images["ErrorMeasure.bias"], images["ErrorMeasure.biasStdErr"]
        self.assertLess(abs(stats["biasMean"]), 4.0 * self.bias_mean_std_err(std_err), stats)
        reference = read_exr(REFERENCE)[..., :3].astype(numpy.float64)
        # The per-frame metrics are of the last frame's image, as documented.
        d = color - reference
        self.assertAlmostEqual(stats["mse"], (d * d).mean(), delta=1e-4 * (d * d).mean())
        self.assertAlmostEqual(stats["mae"], numpy.abs(d).mean(), delta=1e-4 * numpy.abs(d).mean())
        relative = (d * d / (reference * reference + 1e-2)).mean()
        self.assertAlmostEqual(stats["relMSE"], relative, delta=1e-4 * relative)
        within = numpy.all(numpy.abs(bias) <= 3.0 * std_err, axis=2).mean()
        self.assertAlmostEqual(stats["biasWithinSigma"], within, delta=2.0 / bias[..., 0].size)

    def test_tone_mapped_samples_are_detected_as_biased(self):
        # Linear operator, no clamp: only the sRGB encoding differs, a concave map, so the mean
        # of the encoded samples is not the encoded (let alone the linear) reference.
        stats = self.render(measured_graph("Biased", through_tone_mapper=True))
        self.assertLess(stats["biasWithinSigma"], 0.5, stats)
        std_err = self.capture()["ErrorMeasure.biasStdErr"]
        self.assertGreater(abs(stats["biasMean"]), 10.0 * self.bias_mean_std_err(std_err), stats)


if __name__ == "__main__":
    unittest.main()
