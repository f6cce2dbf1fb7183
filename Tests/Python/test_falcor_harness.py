"""Falcor's image-test flow and the Mogwai command line and script API it relies on.

The Falcor-style tests in scripts/image_tests/ (our own, in the shape of Falcor's: a helper one
folder up, graphs imported from `graphs/`, `m.script` from a generated file) run through the
runner with the command line Falcor's harness gives it; the other tests cover each option and
call on its own, and the errors for values that are wrong."""
import math
import os
import tempfile
import unittest

import numpy

import falcor
from mogwai_test_support import CORNELL_BOX, DIRECT_LIGHTING, SCRIPTS_DIR, describe, read_exr, run_mogwai

IMAGE_TESTS = os.path.join(SCRIPTS_DIR, "image_tests", "renderpasses")
HARNESS_FLAGS = ["--device-type", "vulkan", "--headless", "--precise"]


def run_image_test(test_name, output_dir, run_only=False):
    """What the harness does: a generate file that sets the capture folder and runs the test
    with m.script, Mogwai started in the test's folder with Falcor's flags."""
    generate = os.path.join(output_dir, "generate.py")
    with open(generate, "w") as f:
        if run_only:
            f.write("import falcor\nfalcor.__dict__['IMAGE_TEST_RUN_ONLY'] = True\n")
        f.write(f"m.frameCapture.outputDir = r'{output_dir}'\n")
        f.write(f"m.script(r'{test_name}')\n")
    log = os.path.join(output_dir, "log.txt")
    result = run_mogwai(*HARNESS_FLAGS, "--script", os.path.relpath(generate, IMAGE_TESTS), "--logfile", log,
                        cwd=IMAGE_TESTS)
    if "validation layer reported" in result.stderr:
        raise AssertionError(describe(result))
    return result, log


def assert_errors(test, cases):
    """Each (action, exception type, exact message) raises that exception with that message."""
    for action, exception, message in cases:
        with test.subTest(message=message):
            with test.assertRaises(exception) as caught:
                action()
            test.assertEqual(str(caught.exception), message)


def captures(folder):
    return sorted(name for name in os.listdir(folder) if name.endswith((".exr", ".png")))


class FalcorImageTests(unittest.TestCase):
    def test_rtxdi_image_test_runs_and_captures_every_listed_frame(self):
        with tempfile.TemporaryDirectory() as out:
            result, log = run_image_test("test_RTXDI.py", out)
            self.assertEqual(result.returncode, 0, describe(result))
            self.assertEqual(captures(out), ["default.ToneMappingPass.dst.1.exr", "default.ToneMappingPass.dst.1.png",
                                             "default.ToneMappingPass.dst.4.exr", "default.ToneMappingPass.dst.4.png"])
            with open(log) as f:
                self.assertIn("--precise: accepted without effect", f.read())

    def test_gbuffer_image_test_writes_falcors_file_names_per_mask(self):
        with tempfile.TemporaryDirectory() as out:
            result, _ = run_image_test("test_GBufferRT.py", out)
            self.assertEqual(result.returncode, 0, describe(result))
            files = captures(out)
            for run in ("default", "dof", "non-indexed"):
                for frame in (1, 4):
                    for name in ("posW", "posW.{}.A", "albedo.{}.RGBA", "linearZ.{}.R", "mvec", "viewW", "texC",
                                 "tangentW.{}.A", "depth", "mvecW", "guideNormalW", "diffuseOpacity.{}.A",
                                 "specRough.{}.A", "disocclusion", "mask"):
                        output = name.format(frame) if "{}" in name else f"{name}.{frame}"
                        self.assertIn(f"{run}.GBufferRT.{output}.exr", files)
            _, _, rgb = read_exr(os.path.join(out, "default.GBufferRT.posW.4.exr"))
            _, _, alpha = read_exr(os.path.join(out, "default.GBufferRT.posW.4.A.exr"))
            numpy.testing.assert_array_equal(alpha[..., 0], rgb[..., 3], "the .A capture is the alpha channel")
            numpy.testing.assert_array_equal(alpha[..., 2], rgb[..., 3])
            self.assertTrue(numpy.all(alpha[..., 3] == 1.0))
            _, _, dof = read_exr(os.path.join(out, "dof.GBufferRT.posW.4.exr"))
            self.assertFalse(numpy.array_equal(dof, rgb), "the rays leave from the lens")

    def test_run_only_mode_renders_without_writing_images(self):
        with tempfile.TemporaryDirectory() as out:
            result, _ = run_image_test("test_RTXDI.py", out, run_only=True)
            self.assertEqual(result.returncode, 0, describe(result))
            self.assertEqual(captures(out), [])


class FalcorCommandLine(unittest.TestCase):
    INEFFECTIVE = [["--silent"], ["--deferred"], ["--precise"], ["--fullscreen"], ["-c"], ["--use-cache"],
                   ["--rebuild-cache"], ["--debug-shaders"], ["--enable-raytracing-validation"],
                   ["--shadercache", "cache"], ["-a", "attributes.json"], ["--device-type", "d3d12"], ["--gpu", "0"]]

    def test_options_that_change_nothing_are_accepted_with_one_warning_each(self):
        args = [word for flag in self.INEFFECTIVE for word in flag]
        result = run_mogwai("--headless", "-d", "vulkan", *args, "--frames", "0")
        self.assertEqual(result.returncode, 0, describe(result))
        warnings = [line for line in result.stderr.splitlines() if line.startswith("warning: ")]
        self.assertEqual(len(warnings), len(self.INEFFECTIVE), describe(result))
        for flag, line in zip(self.INEFFECTIVE, warnings):
            self.assertTrue(line.startswith(f"warning: {flag[0]}"), line)

    def test_enable_debug_layer_is_the_validation_layer(self):
        with tempfile.TemporaryDirectory() as tmp:
            probe = os.path.join(tmp, "probe.py")
            with open(probe, "w") as f:
                f.write("print('validation', m.device.validation_enabled)\n")
            for flags, expected in (([], "False"), (["--enable-debug-layer"], "True")):
                with self.subTest(flags=flags):
                    result = run_mogwai("--headless", *flags, "-s", probe, "--frames", "0",
                                        env={"VISCACHE_VALIDATION": "0"})
                    self.assertEqual(result.returncode, 0, describe(result))
                    self.assertIn(f"validation {expected}", result.stdout)

    def test_list_gpus_prints_the_device_and_exits(self):
        result = run_mogwai("--list-gpus")
        self.assertEqual(result.returncode, 0, describe(result))
        self.assertRegex(result.stdout, r"^GPU 0: \S.*\n$")

    def test_logfile_gets_every_log_line_and_the_final_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            log = os.path.join(tmp, "log.txt")
            with open(log, "w") as f:
                f.write("an earlier run\n")
            result = run_mogwai("--headless", "--precise", "-l", log, "-S", "/nonexistent/scene.gltf",
                                "-s", DIRECT_LIGHTING)
            self.assertEqual(result.returncode, 1, describe(result))
            with open(log) as f:
                lines = f.read().splitlines()
            self.assertEqual(lines[0], "warning: --precise: accepted without effect: "
                                       "the GLSL shaders have no relaxed-precision mode to turn off")
            self.assertTrue(lines[-1].startswith("error: /nonexistent/scene.gltf"), lines)
            self.assertNotIn("an earlier run", lines, "the log file is emptied first, as Falcor does")

    def test_unwritable_logfile_is_one_error_naming_it(self):
        result = run_mogwai("--headless", "--logfile", "/nonexistent/dir/log.txt", "--frames", "0")
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertEqual(result.stderr.strip(), "error: log file '/nonexistent/dir/log.txt': cannot open it for "
                                                "writing: No such file or directory")

    def test_verbosity_takes_falcors_levels(self):
        base = ["--headless", "-S", CORNELL_BOX, "--precise", "--frames", "0"]
        quiet = run_mogwai(*base, "-v", "0")
        self.assertEqual(quiet.returncode, 0, describe(quiet))
        self.assertEqual(quiet.stderr, "", "verbosity 0 logs nothing, not even warnings")
        errors_only = run_mogwai(*base, "-v", "2")
        self.assertNotIn("warning:", errors_only.stderr)
        warnings = run_mogwai(*base, "-v", "3")
        self.assertIn("warning: --precise", warnings.stderr)
        self.assertNotIn("loaded scene", warnings.stderr)
        info = run_mogwai(*base, "--verbosity", "4")
        self.assertIn("loaded scene", info.stderr)
        self.assertNotIn("debug:", info.stderr)


# One runner for the API tests below: creating a device costs more than the tests.
MOGWAI = falcor.Mogwai(width=32, height=24, validation=True)


def tearDownModule():
    if falcor.device().validation_message_count:
        raise AssertionError(falcor.device().validation_messages)


def gbuffer_graph(name):
    g = falcor.RenderGraph(name)
    g.createPass("GBufferRT", "GBufferRT")
    g.markOutput("GBufferRT.posW")
    return g


class ScriptApi(unittest.TestCase):
    def setUp(self):
        MOGWAI.loadScene(CORNELL_BOX)

    def test_ui_is_settable_and_only_takes_a_bool(self):
        MOGWAI.ui = True
        self.assertIs(MOGWAI.ui, True)
        MOGWAI.ui = False
        self.assertIs(MOGWAI.ui, False)
        with self.assertRaises(TypeError) as caught:
            MOGWAI.ui = None
        self.assertEqual(str(caught.exception), "m.ui: expected True or False, got 'NoneType'")

    def test_script_runs_a_file_in_the_script_namespace_and_names_a_missing_one(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "nested.py")
            with open(path, "w") as f:
                f.write("nested_file = __file__\n")
            MOGWAI.script(path)
            import __main__
            self.assertEqual(__main__.nested_file, path)
            with self.assertRaises(falcor.FalcorError) as caught:
                MOGWAI.script(os.path.join(tmp, "missing.py"))
            self.assertEqual(str(caught.exception), f"script '{tmp}/missing.py': cannot open the file")

    def test_camera_pose_and_lens_read_back_what_was_set(self):
        camera = MOGWAI.scene.camera
        camera.position = falcor.float3(0.1, 1.0, 3.0)
        camera.target = [0.0, 1.0, 0.0]
        camera.up = (0, 1, 0)
        self.assertEqual(camera.position, falcor.float3(0.1, 1.0, 3.0))
        self.assertEqual(list(camera.target), [0.0, 1.0, 0.0])
        camera.focalLength = 35.0
        self.assertAlmostEqual(camera.focalLength, 35.0, places=4)
        camera.frameHeight = 12.0
        self.assertAlmostEqual(camera.focalLength, 35.0, places=4, msg="the film changes, the focal length stays")
        self.assertAlmostEqual(camera.frameWidth, 12.0 * 32 / 24, places=4)
        self.assertAlmostEqual(camera.aspectRatio, 32 / 24)
        camera.nearPlane, camera.farPlane = 0.5, 50.0
        self.assertEqual((camera.nearPlane, camera.farPlane), (0.5, 50.0))
        for name, value in (("focalDistance", 3.0), ("apertureRadius", 0.0), ("shutterSpeed", 0.01), ("ISOSpeed", 400.0)):
            setattr(camera, name, value)
            self.assertAlmostEqual(getattr(camera, name), value, places=6)

    def test_a_loaded_scene_starts_with_falcors_lens_defaults(self):
        MOGWAI.scene.camera.focalDistance = 2.0
        MOGWAI.loadScene(CORNELL_BOX)
        camera = MOGWAI.scene.camera
        self.assertEqual((camera.focalDistance, camera.apertureRadius, camera.frameHeight), (10000.0, 0.0, 24.0))
        self.assertAlmostEqual(camera.shutterSpeed, 0.004)
        self.assertEqual(camera.ISOSpeed, 100.0)

    def test_wrong_camera_values_are_clear_errors(self):
        camera = MOGWAI.scene.camera
        cases = [
            (lambda: setattr(camera, "focalLength", 0), ValueError, "camera.focalLength: expected a number > 0, got 0"),
            (lambda: setattr(camera, "apertureRadius", -1), ValueError,
             "camera.apertureRadius: expected a number >= 0, got -1"),
            (lambda: setattr(camera, "focalDistance", "far"), TypeError, "camera.focalDistance: expected a number, got 'str'"),
            (lambda: setattr(camera, "position", (1, 2)), TypeError,
             "camera.position: expected a float3 or 3 numbers, got (1, 2)"),
            (lambda: setattr(camera, "target", (0, math.nan, 0)), ValueError,
             "camera.target[1]: expected a finite number, got nan"),
            (lambda: setattr(camera, "nearPlane", 5000), ValueError,
             f"camera.nearPlane: expected less than farPlane ({camera.farPlane:g}), got 5000"),
            (lambda: setattr(camera, "aspectRatio", 2.0), falcor.FalcorError,
             "camera.aspectRatio: it follows the frame size here (32/24); call m.resizeFrameBuffer(width, height) "
             "to change it"),
        ]
        assert_errors(self, cases)

    def test_a_camera_of_an_unloaded_scene_says_so(self):
        camera = MOGWAI.scene.camera
        MOGWAI.unloadScene()
        self.assertIsNone(MOGWAI.scene)
        self.assertEqual(MOGWAI.scenePath, "")
        with self.assertRaises(falcor.FalcorError) as caught:
            camera.position
        self.assertEqual(str(caught.exception),
                         "m.scene: the scene this object belongs to was unloaded or replaced; read m.scene again")

    def test_graphs_render_without_a_scene_after_unload_scene(self):
        MOGWAI.addGraph(gbuffer_graph("Unloaded"))
        MOGWAI.unloadScene()
        MOGWAI.renderFrame()
        with tempfile.TemporaryDirectory() as out:
            MOGWAI.frameCapture.outputDir = out
            MOGWAI.frameCapture.baseFilename = "Unloaded"
            path, = MOGWAI.frameCapture.capture()
            _, _, pixels = read_exr(path)
            self.assertTrue(numpy.all(pixels == 0.0), "no scene: the G-buffer is cleared")
        MOGWAI.removeGraph("Unloaded")

    def test_load_scene_takes_scene_builder_flags(self):
        flags = falcor.SceneBuilderFlags.NonIndexedVertices | falcor.SceneBuilderFlags.UseCache
        MOGWAI.loadScene(CORNELL_BOX, flags)
        MOGWAI.loadScene(CORNELL_BOX, buildFlags=falcor.SceneBuilderFlags.Default)
        self.assertEqual(int(falcor.SceneBuilderFlags.RebuildCache), 0x20000000)
        with self.assertRaises(ValueError) as caught:
            MOGWAI.loadScene(CORNELL_BOX, 0x80000)
        self.assertEqual(str(caught.exception),
                         f"loadScene('{CORNELL_BOX}'): buildFlags 524288 has bits that are no SceneBuilderFlags")
        with self.assertRaises(TypeError) as caught:
            MOGWAI.loadScene(CORNELL_BOX, "NonIndexedVertices")
        self.assertEqual(str(caught.exception),
                         f"loadScene('{CORNELL_BOX}'): buildFlags: expected SceneBuilderFlags, got 'str'")


class ChannelMasksAndCaptures(unittest.TestCase):
    def test_texture_channel_flags_have_falcors_values(self):
        flags = falcor.TextureChannelFlags
        self.assertEqual([int(flags.Red), int(flags.Green), int(flags.Blue), int(flags.Alpha), int(flags.RGB),
                          int(flags.RGBA)], [1, 2, 4, 8, 7, 15])
        self.assertEqual(flags.Red | flags.Green | flags.Blue, flags.RGB)

    def test_masks_other_than_one_channel_rgb_or_rgba_are_refused(self):
        g = gbuffer_graph("Masks")
        cases = [
            (lambda: g.markOutput("GBufferRT.normW", falcor.TextureChannelFlags.Red | falcor.TextureChannelFlags.Green),
             falcor.FalcorError, "RenderGraph 'Masks': markOutput('GBufferRT.normW'): mask 3 is not one a capture "
                                 "writes; expected TextureChannelFlags Red, Green, Blue, Alpha, RGB or RGBA"),
            (lambda: g.markOutput("GBufferRT.normW", "Alpha"), TypeError,
             "markOutput('GBufferRT.normW'): mask: expected TextureChannelFlags, got 'str'"),
            (lambda: g.markOutput("GBufferRT.normW", 1 << 20), ValueError,
             "markOutput('GBufferRT.normW'): mask 1048576 is no TextureChannelFlags value"),
        ]
        assert_errors(self, cases)
        self.assertEqual(g.outputs, ["GBufferRT.posW"], "a refused mask marks nothing")

    def test_capture_all_outputs_and_falcor_4s_frames(self):
        MOGWAI.loadScene(CORNELL_BOX)
        g = gbuffer_graph("AllOutputs")
        MOGWAI.addGraph(g)
        self.assertIs(MOGWAI.frameCapture.captureAllOutputs, False)
        MOGWAI.frameCapture.frames(g, [MOGWAI.clock.frame])
        self.assertEqual(MOGWAI.frameCapture.pending_frames(g), [MOGWAI.clock.frame])
        with tempfile.TemporaryDirectory() as out:
            MOGWAI.frameCapture.outputDir = out
            MOGWAI.frameCapture.baseFilename = "All"
            frame = MOGWAI.clock.frame
            MOGWAI.frameCapture.captureAllOutputs = True
            try:
                MOGWAI.renderFrame()
            finally:
                MOGWAI.frameCapture.captureAllOutputs = False
            names = captures(out)
            for channel in ("posW", "normW", "faceNormalW", "albedo", "viewW", "linearZ", "mtlParams", "emissive", "mvec"):
                self.assertIn(f"All.GBufferRT.{channel}.{frame}.exr", names)
        with self.assertRaises(TypeError) as caught:
            MOGWAI.frameCapture.captureAllOutputs = 1
        self.assertEqual(str(caught.exception), "frameCapture.captureAllOutputs: expected True or False, got 'int'")
        MOGWAI.removeGraph(g)


# Models of Debian's assimp-testmodels: a textured box, and normal-mapped spheres with tangents.
TESTMODELS = "/usr/share/assimp/models/glTF2"
BOX_TEXTURED = TESTMODELS + "/BoxTextured-glTF/BoxTextured.gltf"
CLEAR_COAT = TESTMODELS + "/ClearCoat-glTF/ClearCoatTest.gltf"


def render_outputs(pass_type, outputs, properties=None):
    """One frame of the loaded scene through `pass_type` alone with `outputs` marked;
    {output: float32 (h, w, 4) array}."""
    g = falcor.RenderGraph(pass_type + "Channels")
    g.createPass(pass_type, pass_type, properties or {})
    for output in outputs:
        g.markOutput(f"{pass_type}.{output}")
    MOGWAI.addGraph(g)
    try:
        MOGWAI.renderFrame()
        with tempfile.TemporaryDirectory() as out:
            MOGWAI.frameCapture.outputDir = out
            MOGWAI.frameCapture.baseFilename = "Channels"
            paths = MOGWAI.frameCapture.capture()
            return {output: read_exr(next(p for p in paths if f".{pass_type}.{output}." in p))[2] for output in outputs}
    finally:
        MOGWAI.removeGraph(g)


class FalcorGBufferChannels(unittest.TestCase):
    """Falcor's GBufferRT channels checked against the channels they derive from."""
    FALCOR = ["texC", "tangentW", "depth", "mvecW", "guideNormalW", "diffuseOpacity", "specRough", "disocclusion",
              "mask", "vbuffer", "texGrads", "mtlData", "normWRoughnessMaterialID"]
    OURS = ["posW", "normW", "albedo", "linearZ", "mtlParams"]

    @classmethod
    def setUpClass(cls):
        MOGWAI.loadScene(CORNELL_BOX)
        cls.box = render_outputs("GBufferRT", cls.FALCOR + cls.OURS)
        cls.camera = MOGWAI.scene.camera
        cls.near, cls.far = cls.camera.nearPlane, cls.camera.farPlane
        MOGWAI.loadScene(BOX_TEXTURED)
        cls.textured = render_outputs("GBufferRT", ["texC", "mask"])
        MOGWAI.loadScene(CLEAR_COAT)
        cls.tangents = render_outputs("GBufferRT", ["tangentW", "mask"])

    def test_mask_guide_normal_and_the_static_scenes_motion(self):
        c = self.box
        hit = c["posW"][..., 3] == 1.0
        self.assertTrue(hit.any() and (~hit).any(), "the view shows surfaces and background")
        numpy.testing.assert_array_equal(c["mask"][..., 0], hit.astype(numpy.float32))
        numpy.testing.assert_array_equal(c["guideNormalW"], c["normW"])
        numpy.testing.assert_array_equal(c["mvecW"], 0.0, "nothing moves: no world-space motion")
        numpy.testing.assert_allclose(c["disocclusion"][..., 0], 0.0, atol=1e-4 * self.far)

    def test_diffuse_and_specular_split_the_base_colour_by_metalness(self):
        c = self.box
        hit = c["mask"][..., 0] == 1.0
        base, metallic, roughness = c["albedo"][..., :3], c["mtlParams"][..., :1], c["mtlParams"][..., 1]
        numpy.testing.assert_allclose(c["diffuseOpacity"][..., :3][hit], (base * (1 - metallic))[hit], rtol=1e-6)
        numpy.testing.assert_array_equal(c["diffuseOpacity"][..., 3], hit.astype(numpy.float32))
        numpy.testing.assert_allclose(c["specRough"][..., :3][hit], (0.04 + (base - 0.04) * metallic)[hit], rtol=1e-5)
        numpy.testing.assert_array_equal(c["specRough"][..., 3][hit], roughness[hit])

    def test_depth_is_the_ndc_depth_of_linear_z_and_one_for_background(self):
        c = self.box
        hit = c["mask"][..., 0] == 1.0
        z = c["linearZ"][..., 0][hit]
        expected = self.far / (self.far - self.near) * (1.0 - self.near / z)
        numpy.testing.assert_allclose(c["depth"][..., 0][hit], expected, rtol=1e-5)
        numpy.testing.assert_array_equal(c["depth"][..., 0][~hit], 1.0)
        self.assertTrue(numpy.all((expected > 0) & (expected < 1)))

    def test_linear_z_has_falcors_slope_and_background_depth(self):
        c = self.box
        hit = c["mask"][..., 0] == 1.0
        numpy.testing.assert_array_equal(c["linearZ"][..., 0][~hit], 1.0e8)
        numpy.testing.assert_array_equal(c["linearZ"][..., 1][~hit], 0.0)
        slope, z = c["linearZ"][..., 1][hit], c["linearZ"][..., 0][hit]
        self.assertTrue(numpy.all(numpy.isfinite(slope) & (slope >= 0) & (slope <= z)))
        # One pixel of a 32x24 frame spans a few hundredths of the depth on surfaces not seen edge-on.
        self.assertLess(numpy.median(slope / z), 0.2)
        self.assertGreater(numpy.median(slope), 0.0)

    def test_texture_coordinates_and_tangents_of_a_textured_mesh(self):
        c = self.textured
        hit = c["mask"][..., 0] == 1.0
        uv = c["texC"][..., :2][hit]
        inside = (uv >= -1e-5) & (uv <= numpy.array([6.0, 1.0]) + 1e-5)
        self.assertTrue(numpy.all(inside), "within the TEXCOORD_0 accessor's bounds, [0, 6] x [0, 1]")
        self.assertGreater(numpy.ptp(uv), 0.5, "they vary over the box")
        numpy.testing.assert_array_equal(c["texC"][..., :2][~hit], 0.0)
        t = self.tangents
        tangent = t["tangentW"][t["mask"][..., 0] == 1.0]
        with_tangent = tangent[:, 3] != 0.0
        self.assertGreater(with_tangent.sum(), 20, "the normal-mapped meshes have tangents")
        numpy.testing.assert_array_equal(numpy.abs(tangent[with_tangent, 3]), 1.0, "w is a handedness sign")
        numpy.testing.assert_allclose(numpy.linalg.norm(tangent[with_tangent, :3], axis=1), 1.0, rtol=1e-4)
        numpy.testing.assert_array_equal(tangent[~with_tangent], 0.0, "a mesh without tangents: zero")

    def test_packed_channels_hold_the_vbuffer_material_and_octahedral_normal(self):
        c = self.box
        hit = c["mask"][..., 0] == 1.0
        vbuffer, material = c["vbuffer"], c["mtlData"]
        numpy.testing.assert_array_equal(vbuffer[..., 0] > 0, hit, "instance + 1 on every hit, 0 for background")
        numpy.testing.assert_array_equal(material[..., 0][hit], c["mtlParams"][..., 2][hit], "the material index")
        numpy.testing.assert_array_equal(material[..., 3][hit], 3.0, "diffuse and specular reflection lobes")
        numpy.testing.assert_array_equal(c["texGrads"], 0.0, "no gradients, as Falcor's default texLOD Mip0")
        packed = c["normWRoughnessMaterialID"]
        n = c["normW"][..., :3][hit]
        p = n[:, :2] / numpy.abs(n).sum(axis=1, keepdims=True)
        below = n[:, 2] < 0
        p[below] = (1 - numpy.abs(p[below][:, ::-1])) * numpy.where(p[below] >= 0, 1.0, -1.0)
        numpy.testing.assert_allclose(packed[..., :2][hit], p * 0.5 + 0.5, atol=1e-3, err_msg="half floats")
        numpy.testing.assert_allclose(packed[..., 2][hit], c["mtlParams"][..., 1][hit], atol=1e-3)
        numpy.testing.assert_array_equal(packed[..., 3], 0.0, "material ID 0, as Falcor writes")

    def test_vbuffer_rt_mask_marks_the_hits(self):
        MOGWAI.loadScene(CORNELL_BOX)
        c = render_outputs("VBufferRT", ["mask", "depth"])
        numpy.testing.assert_array_equal(c["mask"][..., 0], (c["depth"][..., 0] < 1).astype(numpy.float32))
        self.assertTrue(c["mask"].any())


class ThinLens(unittest.TestCase):
    """Falcor's thin lens: apertureRadius and focalDistance move where GBufferRT's rays start."""

    def render(self, aperture, focal_distance=None, properties=None):
        MOGWAI.loadScene(CORNELL_BOX)
        camera = MOGWAI.scene.camera
        camera.apertureRadius = aperture
        if focal_distance is not None:
            camera.focalDistance = focal_distance
        return render_outputs("GBufferRT", ["posW", "linearZ", "viewW"], properties)

    def test_the_focal_plane_stays_sharp_and_the_rest_moves(self):
        pinhole = self.render(0.0)
        centre = (pinhole["posW"].shape[0] // 2, pinhole["posW"].shape[1] // 2)
        depth = float(pinhole["linearZ"][centre][0])
        lens = self.render(0.2, focal_distance=depth)
        numpy.testing.assert_allclose(lens["posW"][centre][:3], pinhole["posW"][centre][:3], atol=1e-4 * depth,
                                      err_msg="a surface at the focal distance is hit where the pinhole hits it")
        moved = numpy.abs(lens["linearZ"][..., 0] - pinhole["linearZ"][..., 0]) > 1e-3 * depth
        self.assertTrue(moved.any(), "away from the focal plane the rays hit elsewhere")
        hit = lens["posW"][..., 3] == 1.0
        numpy.testing.assert_allclose(numpy.linalg.norm(lens["viewW"][..., :3][hit], axis=-1), 1.0, rtol=1e-5)

    def test_use_dof_false_and_a_zero_aperture_keep_the_pinhole(self):
        pinhole = self.render(0.0)
        for name, image in (("useDOF False", self.render(0.2, 1.0, {"useDOF": False})["posW"]),
                            ("aperture 0", self.render(0.0, 1.0)["posW"])):
            with self.subTest(name):
                numpy.testing.assert_array_equal(image, pinhole["posW"])


class FloatVectors(unittest.TestCase):
    def test_constructors_components_and_arithmetic(self):
        v = falcor.float3(1, 2, 3)
        self.assertEqual((v.x, v.y, v.z), (1.0, 2.0, 3.0))
        self.assertEqual(falcor.float2(), falcor.float2(0, 0))
        self.assertEqual(falcor.float4(0.5), falcor.float4(0.5, 0.5, 0.5, 0.5))
        self.assertEqual(falcor.float3([1, 2, 3]), v)
        self.assertEqual(v + v, falcor.float3(2, 4, 6))
        self.assertEqual(v * 2.0, 2.0 * v)
        self.assertEqual(list(-v), [-1.0, -2.0, -3.0])
        self.assertEqual((len(v), v[-1]), (3, 3.0))
        v.y = 5
        self.assertEqual(repr(v), "float3(1.0, 5.0, 3.0)")

    def test_wrong_arguments_are_clear_errors(self):
        cases = [
            (lambda: falcor.float3(1, 2), TypeError,
             "float3(): expected no argument, one number, 3 numbers or a sequence of 3, got 2 arguments"),
            (lambda: falcor.float3((1, 2)), TypeError, "float3(): expected a float3 or 3 numbers, got (1, 2)"),
            (lambda: falcor.float2("ab"), TypeError, "float2(): expected a float2 or 2 numbers, got 'ab'"),
            (lambda: falcor.float4(1, 2, 3, 4, 5), TypeError,
             "float4(): expected no argument, one number, 4 numbers or a sequence of 4, got 5 arguments"),
            (lambda: falcor.float3(1, 2, 3)[3], IndexError, "float3 index 3 is outside 0..2"),
        ]
        assert_errors(self, cases)


if __name__ == "__main__":
    unittest.main()
