"""Faults a long headless run meets, through the real runner and module: a stop signal mid-run,
a capture directory that cannot be written, a device without a required feature, a table
larger than the device can hold, a shader that does not compile, a missing plugin library.
Each test pins the exact message docs/ROBUSTNESS.md quotes."""
import os
import re
import runpy
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest
import zlib

import numpy

import falcor
from mogwai_test_support import (CORNELL_BOX, DIRECT_LIGHTING, SOURCE_DIR, describe, mogwai_path, read_exr,
                                 run_mogwai, script)

CAPTURE_NAME = re.compile(r"^Mogwai\.(ToneMapper\.dst|AccumulatePass\.output)\.(\d+)\.(exr|png)$")
INTERRUPTED = re.compile(r"^mogwai: interrupted by (SIG[A-Z]+) after (\d+) frame\(s\); every capture written so far "
                         r"is complete, the end-of-run capture was skipped$", re.M)
REQUIRED = ["rayQuery", "accelerationStructure", "bufferDeviceAddress", "shaderInt64", "shaderBufferInt64Atomics",
            "timelineSemaphore", "synchronization2", "shaderSampledImageArrayNonUniformIndexing",
            "VK_KHR_acceleration_structure", "VK_KHR_ray_query",
            "VK_KHR_deferred_host_operations"]


def png_size(path):
    """(width, height) of a complete 8-bit RGBA PNG; raises ValueError on anything less: a bad
    signature, a chunk CRC, a missing IEND, or pixel data of the wrong length."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: no PNG signature")
    offset, chunks, idat = 8, [], b""
    while offset < len(data):
        if offset + 12 > len(data):
            raise ValueError(f"{path}: truncated chunk header at byte {offset}")
        length, kind = struct.unpack(">I4s", data[offset:offset + 8])
        body = data[offset + 8:offset + 8 + length]
        crc = data[offset + 8 + length:offset + 12 + length]
        if len(body) != length or len(crc) != 4 or zlib.crc32(kind + body) != struct.unpack(">I", crc)[0]:
            raise ValueError(f"{path}: chunk {kind!r} at byte {offset} is truncated or corrupt")
        chunks.append(kind)
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        offset += 12 + length
    if chunks[0] != b"IHDR" or chunks[-1] != b"IEND":
        raise ValueError(f"{path}: chunks {chunks} do not run from IHDR to IEND")
    if (depth, color) != (8, 6):
        raise ValueError(f"{path}: expected 8-bit RGBA, got depth {depth} colour type {color}")
    if len(zlib.decompress(idat)) != height * (1 + 4 * width):
        raise ValueError(f"{path}: pixel data does not hold {width}x{height} RGBA rows")
    return width, height


class Interrupt(unittest.TestCase):
    """SIGINT/SIGTERM mid-run: the frame in progress finishes, every capture on disk is a
    complete file, no temporary file remains, the exit code is 128 + the signal."""

    SIZE = 32

    def interrupt(self, loop, sig):
        with tempfile.TemporaryDirectory() as out:
            env = dict(os.environ, CAPTURE_LOOP=loop)
            process = subprocess.Popen(
                [mogwai_path(), "--headless", "-S", CORNELL_BOX, "-s", script("capture_every_frame.py"), "--width",
                 str(self.SIZE), "--height", str(self.SIZE), "--frames", "100000", "--output-dir", out],
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
            try:
                # Three frames on disk: the signal lands while frames (and captures) are being made.
                deadline = time.monotonic() + 300
                while not os.path.exists(os.path.join(out, "Mogwai.ToneMapper.dst.2.png")):
                    if process.poll() is not None:
                        self.fail(f"the run ended before it was interrupted: {process.communicate()}")
                    self.assertLess(time.monotonic(), deadline, "no capture appeared")
                    time.sleep(0.02)
                process.send_signal(sig)
                stdout, stderr = process.communicate(timeout=300)
            finally:
                if process.poll() is None:
                    process.kill()
                    process.communicate()
            result = subprocess.CompletedProcess(process.args, process.returncode, stdout, stderr)
            self.assertEqual(process.returncode, 128 + sig, describe(result))
            stopped = INTERRUPTED.search(stderr)
            self.assertIsNotNone(stopped, describe(result))
            self.assertEqual(stopped[1], signal.Signals(sig).name)
            self.assertNotIn("Traceback", stderr)
            self.assertNotIn("stats:", stdout, "an interrupted run prints no stats line")
            frames = int(stopped[2])
            self.assertGreaterEqual(frames, 3)

            # Exactly the captures of the frames rendered, nothing else (no "*.tmp-<pid>").
            expected = {f"Mogwai.{output}.{frame}.{extension}" for frame in range(frames)
                        for output, extension in [("ToneMapper.dst", "exr"), ("ToneMapper.dst", "png"),
                                                  ("AccumulatePass.output", "exr")]}
            self.assertEqual(set(os.listdir(out)), expected)
            for name in sorted(expected):
                path = os.path.join(out, name)
                if name.endswith(".exr"):
                    width, height, texels = read_exr(path)
                    self.assertTrue(numpy.isfinite(texels).all(), name)
                else:
                    width, height = png_size(path)
                self.assertEqual((width, height), (self.SIZE, self.SIZE), name)

    def test_sigint_during_the_runners_frames_leaves_only_complete_captures(self):
        self.interrupt("runner", signal.SIGINT)

    def test_sigint_during_a_script_becomes_keyboard_interrupt_and_stops_the_same_way(self):
        self.interrupt("script", signal.SIGINT)

    def test_sigterm_stops_the_same_way(self):
        self.interrupt("runner", signal.SIGTERM)


class CaptureDirectory(unittest.TestCase):
    def test_unwritable_capture_directory_fails_at_start_naming_it(self):
        with tempfile.TemporaryDirectory() as tmp:
            regular_file = os.path.join(tmp, "file")
            open(regular_file, "w").close()
            cases = [
                (regular_file, f"error: frameCapture: output directory '{regular_file}' exists and is not a directory"),
                (regular_file + "/sub",
                 f"error: frameCapture: cannot create output directory '{regular_file}/sub': Not a directory"),
                # A directory no one may create files in, root included.
                ("/proc", "error: frameCapture: cannot write to output directory '/proc': "),
            ]
            if os.geteuid() != 0:  # root ignores permission bits
                read_only = os.path.join(tmp, "read-only")
                os.mkdir(read_only, 0o500)
                cases.append((read_only,
                              f"error: frameCapture: cannot write to output directory '{read_only}': Permission denied"))
            for directory, message in cases:
                with self.subTest(directory=directory):
                    result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", DIRECT_LIGHTING, "--output-dir",
                                        directory)
                    self.assertEqual(result.returncode, 1, describe(result))
                    self.assertTrue(result.stderr.startswith(message), describe(result))
                    self.assertEqual(len(result.stderr.strip().splitlines()), 1, describe(result))
                    self.assertNotIn("stats:", result.stdout)

    def test_capture_from_a_script_into_an_unwritable_directory_names_it(self):
        with tempfile.TemporaryDirectory() as tmp:
            regular_file = os.path.join(tmp, "file")
            open(regular_file, "w").close()
            m = falcor.Mogwai(width=16, height=16)
            m.load_scene(CORNELL_BOX)
            runpy.run_path(DIRECT_LIGHTING, init_globals={"m": m})
            m.render_frame()
            m.frameCapture.outputDir = regular_file + "/frames"
            with self.assertRaises(falcor.FalcorError) as caught:
                m.frameCapture.capture()
            self.assertEqual(str(caught.exception),
                             f"frameCapture: cannot create output directory '{regular_file}/frames': Not a directory")


class DeviceFeatures(unittest.TestCase):
    def test_every_required_feature_forced_off_is_named(self):
        for name in REQUIRED:
            with self.subTest(feature=name):
                result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", DIRECT_LIGHTING,
                                    env={"VISCACHE_DISABLE_FEATURES": name})
                self.assertEqual(result.returncode, 1, describe(result))
                lines = result.stderr.splitlines()
                self.assertEqual(lines[0], "error: no Vulkan device supports what VisCache needs (ray queries, "
                                           "acceleration structures, buffer device address, 64-bit integers and "
                                           "buffer atomics, descriptor indexing of sampled images):", describe(result))
                # One line per device; lavapipe lacks nothing else, so its line names just this one.
                self.assertTrue(all(re.match(r"^  .+: missing( \S+)+$", line) for line in lines[1:]), describe(result))
                self.assertTrue(any(line.endswith(f": missing {name}") for line in lines[1:]), describe(result))

    def test_misspelt_feature_name_is_refused_listing_the_known_ones(self):
        result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", DIRECT_LIGHTING,
                            env={"VISCACHE_DISABLE_FEATURES": "rayquery"})
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertEqual(result.stderr.strip(),
                         f"error: VISCACHE_DISABLE_FEATURES: unknown feature 'rayquery' (known: {', '.join(REQUIRED)})")


class TableTooLarge(unittest.TestCase):
    """The VisCache `capacity` property asks for a table the device cannot hold."""

    @classmethod
    def setUpClass(cls):
        path = os.path.join(SOURCE_DIR, "scripts", "graphs", "ReSTIRDI_VisCache.py")
        cls.graph = staticmethod(runpy.run_path(path)["render_graph_ReSTIRDI_VisCache"])
        cls.m = falcor.Mogwai(width=16, height=16)
        cls.m.load_scene(CORNELL_BOX)

    def test_capacity_beyond_the_largest_storage_buffer_is_an_error_naming_both(self):
        for capacity in (2 ** 40, 2 ** 64 - 1):
            with self.subTest(capacity=capacity):
                # fallback off: on the Cornell box the pass would fall back to tracing and make no table.
                self.m.add_graph(self.graph(name="Huge", cache={"capacity": capacity, "fallback": False}))
                with self.assertRaises(falcor.FalcorError) as caught:
                    self.m.render_frame()
                self.assertRegex(
                    str(caught.exception),
                    r"^renderFrame \(graph 'Huge', frame \d+\): RenderGraph 'Huge': pass 'VisCache' failed to execute: "
                    rf"VisCache: a table of {capacity} entries \(8 bytes each\) exceeds the largest storage buffer .+ can "
                    r"address \(maxStorageBufferRange = (\d+) bytes, \d+ entries\)$")

    def test_negative_capacity_is_refused_where_the_pass_is_created(self):
        with self.assertRaises(falcor.FalcorError) as caught:
            self.graph(name="Negative", cache={"capacity": -1})
        self.assertEqual(str(caught.exception),
                         "RenderGraph 'Negative': cannot create pass 'VisCache' of type 'VisCache': property 'capacity': "
                         "expected an integer in 0..18446744073709551615, got -1")


class ShaderCompileError(unittest.TestCase):
    def test_broken_shader_fails_with_file_line_and_the_source_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            shaders = os.path.join(tmp, "Shaders")
            shutil.copytree(os.path.join(SOURCE_DIR, "Shaders"), shaders)
            path = os.path.join(shaders, "RenderPasses", "GBufferRT", "GBufferRT.comp")
            with open(path) as f:
                lines = f.read().split("\n")
            broken = lines.index("void main() {") + 2  # 1-based number of the second line of main()
            lines.insert(broken - 1, "    vec2 broken = undefinedJitter;")
            with open(path, "w") as f:
                f.write("\n".join(lines))
            result = run_mogwai("--headless", "-S", CORNELL_BOX, "-s", DIRECT_LIGHTING, "--width", "16", "--height",
                                "16", env={"VISCACHE_SHADER_DIR": shaders, "VISCACHE_SHADER_CACHE_DIR": "none"})
            self.assertEqual(result.returncode, 1, describe(result))
            self.assertIn("falcor.FalcorError: RenderGraph 'DirectLighting': pass 'GBufferRT' rejected the scene: "
                          "shader compilation failed:\n"
                          f"{path}:{broken}: error: 'undefinedJitter' : undeclared identifier \n"
                          "        vec2 broken = undefinedJitter;\n", result.stderr)


class MissingPlugin(unittest.TestCase):
    def test_missing_plugin_library_names_every_directory_searched(self):
        plugins = os.path.join(os.path.dirname(mogwai_path()), "plugins")
        result = run_mogwai("--headless", "-s", script("unknown_pass.py"),
                            env={"VISCACHE_PLUGIN_PATH": "/nonexistent/first:/nonexistent/second"})
        self.assertEqual(result.returncode, 1, describe(result))
        self.assertIn("unknown render pass type 'NoSuchPassType'; the pass types are 'AccumulatePass', 'DirectLighting', "
                      "'ErrorMeasure', 'GBufferRT', 'RTXDIPass', 'ReSTIRDI', 'ToneMapper', 'VBufferRT', 'VisCache' (no plugin library "
                      f"NoSuchPassType.so in /nonexistent/first, /nonexistent/second, {os.path.normpath(plugins)} (searched "
                      "VISCACHE_PLUGIN_PATH, addSearchPath() directories and the framework's plugins/ directory))",
                      result.stderr)


class BadCommandLine(unittest.TestCase):
    """Every bad flag is one line naming the flag and what it expected, then the usage; exit 2."""

    def test_each_bad_flag_names_itself_and_what_it_expected(self):
        cases = [
            (["--bogus"], "mogwai: unknown argument '--bogus'"),
            (["--width", "abc"], "mogwai: --width: expected an integer in 1..16384 in plain decimal digits "
                                 "(no sign, space or prefix), got 'abc'"),
            (["--width", "0"], "mogwai: --width: expected an integer in 1..16384, got '0'"),
            (["--frames", "-1"], "mogwai: --frames: expected an integer in 0..1073741824 in plain decimal digits "
                                 "(no sign, space or prefix), got '-1'"),
            (["--frames", "+64"], "mogwai: --frames: expected an integer in 0..1073741824 in plain decimal digits "
                                  "(no sign, space or prefix), got '+64'"),
            (["--frames", " 64"], "mogwai: --frames: expected an integer in 0..1073741824 in plain decimal digits "
                                  "(no sign, space or prefix), got ' 64'"),
            (["--width", "0x40"], "mogwai: --width: expected an integer in 1..16384 in plain decimal digits "
                                  "(no sign, space or prefix), got '0x40'"),
            (["--width", "99999999999999999999999"],
             "mogwai: --width: expected an integer in 1..16384, got '99999999999999999999999'"),
            (["-s"], "mogwai: -s: missing value"),
            (["-v", "7"], "mogwai: -v: expected an integer in 0..5, got '7'"),
            (["--device-type", "metal"], "mogwai: --device-type: expected 'vulkan' or 'd3d12' (Falcor's device types), "
                                          "got 'metal'"),
            (["--gpu", "1"], "mogwai: --gpu: expected an integer in 0..0, got '1'"),
            (["--logfile="], "mogwai: --logfile: empty file name"),
            (["--precise=yes"], "mogwai: --precise: takes no value"),
            (["--device-types", "vulkan"], "mogwai: unknown argument '--device-types'"),
            (["--headless=yes"], "mogwai: --headless: takes no value"),
            (["--output-dir="], "mogwai: --output-dir: empty directory name"),
        ]
        for args, message in cases:
            with self.subTest(args=args):
                result = run_mogwai(*args)
                self.assertEqual(result.returncode, 2, describe(result))
                lines = result.stderr.splitlines()
                self.assertEqual(lines[0], message)
                self.assertTrue(lines[1].startswith("usage: mogwai"), describe(result))

    def test_bad_paths_are_one_error_line_and_exit_1(self):
        with tempfile.TemporaryDirectory() as tmp:
            cases = [
                (["-s", "/nonexistent/graph.py"], "error: script '/nonexistent/graph.py': cannot open the file"),
                (["-s", tmp], f"error: script '{tmp}': is a directory; expected a Python file"),
                (["--frames", "1"], "error: no render graph: give a script (-s) that calls m.addGraph(g)"),
                (["-S", "/nonexistent/scene.gltf", "-s", DIRECT_LIGHTING],
                 "error: /nonexistent/scene.gltf: cannot open the file; expected a readable .gltf or .glb file"),
            ]
            for args, message in cases:
                with self.subTest(args=args):
                    result = run_mogwai("--headless", *args)
                    self.assertEqual(result.returncode, 1, describe(result))
                    self.assertEqual(result.stderr.strip(), message)

    def test_a_nul_byte_in_the_script_names_its_line_and_column(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "nul.py")
            with open(path, "wb") as f:
                f.write(b"print(1)\nprint(2)\0print(3)\n")
            result = run_mogwai("--headless", "-s", path)
            self.assertEqual(result.returncode, 1, describe(result))
            self.assertEqual(result.stderr.strip(), f"error: script '{path}': line 2, column 9: a NUL byte; expected "
                             "Python source text, which cannot contain NUL bytes")
            self.assertEqual(result.stdout, "", "nothing of the script ran")


class ScriptExitStatus(unittest.TestCase):
    """A script's exit status under the runner is what /usr/bin/python3 gives for the same script,
    run side by side; a code that the status cannot show as it is gets a line saying what it
    became."""
    PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    # (script, whether the status differs from the code, so the runner must say so)
    CASES = [("exit(3)", False), ("exit(0)", False), ("exit()", False), ("exit(None)", False),
             ("exit(True)", False), ("exit(255)", False), ("exit(256)", True), ("exit(257)", True),
             ("exit(-1)", True), ("exit(2**31)", True), ("exit(-2**31 - 1)", True), ("exit(2**63 - 1)", True),
             ("exit(2**63)", True), ("exit(2**100)", True), ("exit(-2**100)", True),
             ("import sys; sys.exit(7)", False), ("raise SystemExit(4)", False),
             ("exit('a message')", False), ("exit(3.5)", False), ("raise SystemExit(2, 3)", False),
             ("import sys; sys.exit([1])", False), ("raise ValueError('x')", False)]

    def test_exit_status_matches_python3_side_by_side(self):
        with tempfile.TemporaryDirectory() as tmp:
            for source, announced in self.CASES:
                with self.subTest(script=source):
                    path = os.path.join(tmp, "exits.py")
                    with open(path, "w") as f:
                        f.write(source + "\n")
                    python = subprocess.run([self.PYTHON, path], capture_output=True, text=True, timeout=60)
                    result = run_mogwai("--headless", "-s", path)
                    self.assertEqual(result.returncode, python.returncode,
                                     f"python3 gave {python.returncode}\n{describe(result)}")
                    self.assertNotIn("Unable to cast", result.stderr)
                    if announced:
                        self.assertIn(f"the exit status is {python.returncode}, as python3 gives for the same script",
                                      result.stderr)
                        if "100" in source or "2**63)" in source:
                            self.assertIn("beyond a 64-bit integer", result.stderr)
                    else:
                        self.assertNotIn("the exit status is", result.stderr)


class BadGraphInput(unittest.TestCase):
    """Graph-building mistakes from a script: a FalcorError (or the script's own ValueError)
    naming the graph, the pass, the property and what was expected."""

    def error_of(self, action, exception=falcor.FalcorError):
        with self.assertRaises(exception) as caught:
            action()
        return str(caught.exception)

    def test_property_values_the_pass_cannot_use(self):
        g = falcor.RenderGraph("Bad")
        cases = [
            (lambda: g.create_pass("A", "AccumulatePass", {"enabled": 3}),
             "RenderGraph 'Bad': cannot create pass 'A' of type 'AccumulatePass': property 'enabled': expected a "
             "boolean, got 3"),
            (lambda: g.create_pass("V", "VisCache", {"levels": 9}),
             "RenderGraph 'Bad': cannot create pass 'V' of type 'VisCache': VisCache: 'levels' must be in [1, 8], got 9"),
            (lambda: g.create_pass("V", "VisCache", {"keyMode": "Foo"}),
             "RenderGraph 'Bad': cannot create pass 'V' of type 'VisCache': VisCache: property 'keyMode' must be "
             "\"PosNormDirDist\" or \"PosPos\", got \"Foo\""),
            (lambda: g.create_pass("R", "ReSTIRDI", {"cacheTracing": "Inline"}),
             "RenderGraph 'Bad': cannot create pass 'R' of type 'ReSTIRDI': ReSTIRDI: property 'cacheTracing' must be "
             "\"PerLane\", \"Subgroup\" or \"Compacted\", got \"Inline\""),
            (lambda: g.create_pass("R", "ReSTIRDI", {"mode": "Foo"}),
             "RenderGraph 'Bad': cannot create pass 'R' of type 'ReSTIRDI': ReSTIRDI: property 'mode' must be one of "
             "\"NoResampling\", \"Temporal\", \"Spatial\", \"Spatiotemporal\", got \"Foo\""),
            (lambda: g.create_pass("E", "ErrorMeasure", {"referenceImagePath": "/nonexistent/ref.exr"}),
             "RenderGraph 'Bad': cannot create pass 'E' of type 'ErrorMeasure': readExr: cannot read "
             "'/nonexistent/ref.exr': Cannot read image file \"/nonexistent/ref.exr\". No such file or directory."),
        ]
        for action, message in cases:
            with self.subTest(message=message):
                self.assertEqual(self.error_of(action), message)

    def test_unknown_preset_of_the_graph_script_lists_the_known_ones(self):
        path = os.path.join(SOURCE_DIR, "scripts", "graphs", "ReSTIRDI_VisCache.py")
        graph = runpy.run_path(path)["render_graph_ReSTIRDI_VisCache"]
        message = self.error_of(lambda: graph("nope"), ValueError)
        self.assertRegex(message, r"^unknown VisCache preset 'nope'; known: ([a-z_]+, )+[a-z_]+$")
        self.assertIn("default", message)

    def test_runner_calls_with_names_or_sizes_it_does_not_have(self):
        m = falcor.Mogwai(width=8, height=8)
        self.assertEqual(self.error_of(lambda: m.set_active_graph("Nope")),
                         "setActiveGraph: no graph named 'Nope' was added")
        self.assertEqual(self.error_of(lambda: m.resize_frame_buffer(0, 10)),
                         "resizeFrameBuffer: frame size 0x10 is outside 1..16384")
        self.assertEqual(self.error_of(lambda: setattr(m.frameCapture, "baseFilename", "a/b")),
                         "frameCapture.baseFilename: expected a file-name prefix without '/', got 'a/b'")


if __name__ == "__main__":
    unittest.main()
