"""RTXDIPass's option mapping: Falcor's RTXDI.py with accumulation on renders what our own
ReSTIRDI graph renders with the same options (GBufferRT + ReSTIRDI with RTXDIPass's defaults
translated: 24 light candidates, one BRDF candidate, Basic bias correction, ...): 64 frames of
CornellBox at 32², tone mapped, over independent seeds. RTXDIPass runs a ReSTIRDI pass, so this
is no comparison with another renderer: what it can fail on is the translation of Falcor's
options and channels (a wrong default, a mapped option lost, the V-buffer's surfaces).

  * Means: the mean image mean of the RTXDI runs and of ours differ by at most 3 standard errors
    (the SE from the seed-to-seed spread of both sets).
  * Noise: the relMSE of an RTXDI run against one of ours (different seeds) is at most twice the
    relMSE between two of ours; a different estimator (other candidate counts, another bias
    correction) would separate them.
  * Same seed: with equal seeds the two graphs run the same estimator on the same surfaces (the
    V-buffer rebuilds the G-buffer's), so ≥ 99 % of the pixels agree to 1e-4 relative; a wrong
    option mapping changes the random streams and fails this at once.

Power: with K = 4 seeds per side the 3-SE test rejects a true mean difference above ~4 SE with
probability ~0.9 and falsely rejects at ~1 % (t-distributed, 6 dof: ~2 %). Statistical: run in
the release stage only, not again under the sanitizers (test_falcor_rtxdi runs the same passes
there)."""
import os
import re
import tempfile
import unittest

import numpy

from mogwai_test_support import CORNELL_BOX, describe, read_exr, run_mogwai, script

SEEDS = 4
FRAMES = 64
SIZE = 32

OUR_GRAPH = """from falcor import *
g = RenderGraph("ReSTIRDI")
g.create_pass("GBufferRT", "GBufferRT", {{}})
g.create_pass("ReSTIRDI", "ReSTIRDI", {{"mode": "Spatiotemporal", "initialLightSamples": 24, "initialBrdfSamples": 1,
    "candidateVisibility": True, "biasCorrection": "Basic", "depthThreshold": 0.1, "normalThreshold": 0.5,
    "spatialRadius": 30.0, "spatialSamples": 1, "maxHistoryLength": 20, "seed": {seed}}})
g.create_pass("AccumulatePass", "AccumulatePass", {{"enabled": True}})
g.create_pass("ToneMapper", "ToneMapper", {{"exposure": 0.0, "autoExposure": False}})
for c in ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive", "mvec"]:
    g.add_edge("GBufferRT." + c, "ReSTIRDI." + c)
g.add_edge("ReSTIRDI.color", "AccumulatePass.input")
g.add_edge("AccumulatePass.output", "ToneMapper.src")
g.mark_output("ToneMapper.dst")
m.addGraph(g)
"""


def falcor_script(seed):
    """Falcor's RTXDI.py with AccumulatePass enabled and our seed option added to RTXDIPass."""
    with open(script("RTXDI.py")) as f:
        text = f.read()
    text, n = re.subn(r"'enabled': False", "'enabled': True", text)
    assert n == 1
    text, n = re.subn(r'createPass\("RTXDIPass"\)', f'createPass("RTXDIPass", {{"options": {{"seed": {seed}}}}})', text)
    assert n == 1
    return text


def render(source):
    with tempfile.TemporaryDirectory() as out:
        path = os.path.join(out, "graph.py")
        with open(path, "w") as f:
            f.write(source)
        result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", path, "--frames", str(FRAMES), "--width", str(SIZE),
                            "--height", str(SIZE), "--output-dir", out)
        if result.returncode != 0:
            raise AssertionError(describe(result))
        return read_exr(os.path.join(out, f"Mogwai.ToneMapper.dst.{FRAMES - 1}.exr"))[2][..., :3].astype(numpy.float64)


def rel_mse(a, b):
    return float(numpy.mean((a - b) ** 2 / (0.5 * (a + b) + 1e-2) ** 2))


class RTXDIPassOptionsTranslateToTheSameReSTIRDI(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.falcor = [render(falcor_script(seed)) for seed in range(1, SEEDS + 1)]
        cls.ours = [render(OUR_GRAPH.format(seed=seed)) for seed in range(SEEDS + 1, 2 * SEEDS + 1)]
        cls.ours_paired = render(OUR_GRAPH.format(seed=1))

    def test_image_means_within_three_standard_errors(self):
        f = numpy.array([image.mean() for image in self.falcor])
        o = numpy.array([image.mean() for image in self.ours])
        se = numpy.sqrt(f.var(ddof=1) / len(f) + o.var(ddof=1) / len(o))
        print(f"\nimage means: RTXDI {f.mean():.6f}, ours {o.mean():.6f}, difference {f.mean() - o.mean():+.6f}, SE {se:.6f}")
        self.assertGreater(se, 0.0, "different seeds give different images")
        self.assertLessEqual(abs(f.mean() - o.mean()), 3 * se, f"RTXDI {f}, ours {o}, SE {se}")

    def test_relmse_within_twice_seed_to_seed(self):
        across = numpy.mean([rel_mse(a, b) for a in self.falcor for b in self.ours])
        within = numpy.mean([rel_mse(self.ours[i], self.ours[j]) for i in range(SEEDS) for j in range(i + 1, SEEDS)])
        print(f"\nrelMSE: RTXDI vs ours {across:.5f}, ours seed-to-seed {within:.5f}, ratio {across / within:.3f}")
        self.assertLessEqual(across, 2 * within, f"across {across}, seed-to-seed {within}")

    def test_same_seed_same_pixels(self):
        a, b = self.falcor[0], self.ours_paired
        close = (numpy.abs(a - b) <= 1e-4 * (1.0 + numpy.abs(b))).all(axis=2)
        print(f"\nsame seed: {close.mean():.2%} of pixels within 1e-4, max difference {numpy.abs(a - b).max():.3g}")
        self.assertGreaterEqual(close.mean(), 0.99, f"max difference {numpy.abs(a - b).max()}")


if __name__ == "__main__":
    unittest.main()
