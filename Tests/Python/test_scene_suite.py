"""The committed scene suite (Scenes/): valid glTF by the Khronos validator, regenerated
byte-for-byte by its generator, each scene the hard case its README line promises, and
scaled copies that keep every radiance."""
import base64
import glob
import json
import os
import shutil
import struct
import zlib
import subprocess
import sys
import tempfile
import unittest

from mogwai_test_support import SOURCE_DIR

SCENES_DIR = os.path.join(SOURCE_DIR, "Scenes")
GENERATOR = os.path.join(SCENES_DIR, "generate_scenes.py")
VALIDATE_GLTF = os.path.join(SOURCE_DIR, "Tests", "Scenes", "validate_gltf.js")
SUITE = ["CornellBox", "CornellLights", "Pillars", "Blinds", "City", "Orbit", "Sun"]
HARD = ["Canopy", "NightCity", "Gratings", "Fans", "Foliage"]
MAX_SCENE_BYTES = 3 * 1024 * 1024


def generate(*args):
    """Runs the generator (with the interpreter running the tests; it needs only the
    standard library)."""
    return subprocess.run([sys.executable, GENERATOR, *args], capture_output=True, text=True, timeout=300)


def load(name, directory=SCENES_DIR):
    with open(os.path.join(directory, name + ".gltf")) as file:
        return json.load(file)


def triangle_count(gltf):
    return sum(gltf["accessors"][p["indices"]]["count"] // 3 for m in gltf["meshes"] for p in m["primitives"])


def emissive_triangle_count(gltf):
    """Emissive triangles as the renderer sees them: every instance of every emissive primitive."""
    count = 0
    for node in gltf["nodes"]:
        for primitive in gltf["meshes"][node["mesh"]]["primitives"] if "mesh" in node else []:
            if any(c > 0 for c in gltf["materials"][primitive["material"]].get("emissiveFactor", [0, 0, 0])):
                count += gltf["accessors"][primitive["indices"]]["count"] // 3
    return count


def punctual_lights(gltf):
    return gltf.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])


def validate(paths):
    """Khronos glTF-Validator reports (one dict per file) from Tests/Scenes/validate_gltf.js."""
    node = shutil.which("node")
    if node is None:
        raise AssertionError("node is not on PATH: the glTF validator needs Node.js (Debian: nodejs npm), "
                             "then scripts/install-node-tools.sh")
    result = subprocess.run([node, VALIDATE_GLTF, *paths], capture_output=True, text=True, timeout=600)
    if result.returncode != 0:
        raise AssertionError(f"validate_gltf.js failed (exit code {result.returncode}):\n{result.stderr}"
                             f"{result.stdout}")
    return [json.loads(line) for line in result.stdout.splitlines()]


class KhronosValidator(unittest.TestCase):
    def test_every_committed_scene_has_no_validator_errors(self):
        paths = sorted(glob.glob(os.path.join(SCENES_DIR, "*.gltf")))
        self.assertEqual(sorted(os.path.basename(p)[:-5] for p in paths), sorted(SUITE),
                         "every committed scene is in the suite (and this test)")
        reports = validate(paths)
        self.assertEqual(len(reports), len(paths))
        for report in reports:
            name = os.path.basename(report["file"])
            print(f"{name}: {report['errors']} errors, {report['warnings']} warnings, {report['infos']} infos, "
                  f"{report['hints']} hints (glTF-Validator {report['validatorVersion']})")
            self.assertEqual(report["errors"], 0, f"{name}:\n" + "\n".join(report["messages"]))

    def test_the_validator_finds_errors(self):
        # A broken file must be reported: otherwise the test above passes for any input.
        gltf = load("Orbit")
        gltf["accessors"][0]["min"] = [123.0, 123.0, 123.0]
        gltf["nodes"][0]["mesh"] = 999
        with tempfile.TemporaryDirectory() as directory:
            path = os.path.join(directory, "Broken.gltf")
            with open(path, "w") as file:
                json.dump(gltf, file)
            report, = validate([path])
        self.assertGreaterEqual(report["errors"], 2, report["messages"])
        self.assertTrue(any("ACCESSOR_MIN_MISMATCH" in m for m in report["messages"]), report["messages"])

    def test_scaled_copies_have_no_validator_errors(self):
        with tempfile.TemporaryDirectory() as directory:
            result = generate("--scale", "0.01", "--output-dir", directory, "Orbit", "Sun", "Blinds")
            self.assertEqual(result.returncode, 0, result.stderr)
            for report in validate(sorted(glob.glob(os.path.join(directory, "*.gltf")))):
                self.assertEqual(report["errors"], 0, "\n".join(report["messages"]))


class Generator(unittest.TestCase):
    def test_regenerating_gives_the_committed_files_byte_for_byte(self):
        with tempfile.TemporaryDirectory() as directory:
            result = generate("--output-dir", directory)
            self.assertEqual(result.returncode, 0, result.stderr)
            written = sorted(os.listdir(directory))
            committed = sorted(f for f in os.listdir(SCENES_DIR) if f.endswith((".gltf", ".bin")))
            self.assertEqual(written, committed)
            for name in written:
                with open(os.path.join(directory, name), "rb") as new, open(os.path.join(SCENES_DIR, name), "rb") as old:
                    self.assertTrue(new.read() == old.read(),
                                    f"Scenes/{name} differs from what generate_scenes.py writes: regenerate and commit")

    def test_scale_without_an_output_dir_is_refused(self):
        result = generate("--scale", "0.5", "CornellBox")
        self.assertEqual(result.returncode, 2)
        self.assertIn("--output-dir", result.stderr)

    def test_unknown_scene_is_refused_naming_the_known_ones(self):
        with tempfile.TemporaryDirectory() as directory:
            result = generate("--output-dir", directory, "NoSuchScene")
            self.assertEqual(os.listdir(directory), [], "a refused run writes nothing")
        self.assertEqual(result.returncode, 2)
        self.assertIn("NoSuchScene", result.stderr)
        self.assertIn("CornellLights", result.stderr)

    def test_scaled_copy_scales_lengths_and_keeps_radiance(self):
        scale = 0.01
        with tempfile.TemporaryDirectory() as directory:
            result = generate("--scale", repr(scale), "--output-dir", directory, "Orbit", "Sun")
            self.assertEqual(result.returncode, 0, result.stderr)
            for name in ("Orbit", "Sun"):
                original, scaled = load(name), load(name, directory)
                self.assertEqual(triangle_count(scaled), triangle_count(original))
                position = original["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
                for bound in ("min", "max"):
                    for a, b in zip(original["accessors"][position][bound], scaled["accessors"][position][bound]):
                        self.assertAlmostEqual(b, a * scale, delta=1e-6 * max(1.0, abs(a)))
                for a, b in zip(original["nodes"], scaled["nodes"]):
                    for c, d in zip(a.get("translation", []), b.get("translation", [])):
                        self.assertAlmostEqual(d, c * scale, delta=1e-6 * max(1.0, abs(c)))
                    self.assertEqual(a.get("rotation"), b.get("rotation"), "orientations do not scale")
                for a, b in zip(punctual_lights(original), punctual_lights(scaled)):
                    # Candela × s² keeps I/d² when every distance d becomes s·d; lux stays.
                    factor = 1.0 if a["type"] == "directional" else scale * scale
                    self.assertAlmostEqual(b["intensity"], a["intensity"] * factor, delta=1e-6 * a["intensity"])
                for a, b in zip(original["cameras"], scaled["cameras"]):
                    self.assertAlmostEqual(b["perspective"]["znear"], a["perspective"]["znear"] * scale)
                    self.assertEqual(b["perspective"]["yfov"], a["perspective"]["yfov"])
            # Animated translations scale too: the STEP keys of the jumping block.
            original, scaled = load("Orbit"), load("Orbit", directory)
            for a, b in zip(original["accessors"], scaled["accessors"]):
                if a["type"] == "VEC3" and "bufferView" in a and "target" not in original["bufferViews"][a["bufferView"]]:
                    for c, d in zip(a["max"], b["max"]):
                        self.assertAlmostEqual(d, c * scale, delta=1e-6 * max(1.0, abs(c)))


class HardScenes(unittest.TestCase):
    """The benchmark's hard scenes (generate_scenes.py --hard): not committed, so generated
    here, validated like the suite and checked for what Scenes/README.md promises."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="viscache-hard-scenes-")
        cls.directory = cls.tmp.name
        cls.result = generate("--hard", "--output-dir", cls.directory)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)

    def test_the_hard_scenes_have_no_validator_errors(self):
        paths = sorted(glob.glob(os.path.join(self.directory, "*.gltf")))
        self.assertEqual(sorted(os.path.basename(p)[:-5] for p in paths), sorted(HARD))
        for report in validate(paths):
            self.assertEqual((report["errors"], report["warnings"]), (0, 0),
                             f"{report['file']}:\n" + "\n".join(report["messages"]))

    def test_regenerating_gives_the_same_bytes(self):
        import hashlib
        with tempfile.TemporaryDirectory() as again:
            result = generate("--hard", "--output-dir", again)
            self.assertEqual(result.returncode, 0, result.stderr)
            for name in sorted(os.listdir(self.directory)):
                digests = [hashlib.sha256(open(os.path.join(d, name), "rb").read()).hexdigest()
                           for d in (self.directory, again)]
                self.assertEqual(digests[0], digests[1], name)

    def test_the_hard_scenes_are_never_written_into_scenes(self):
        result = generate("Canopy")
        self.assertEqual(result.returncode, 2)
        self.assertIn("--output-dir", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(SCENES_DIR, "Canopy.gltf")))

    def test_canopy_has_a_million_leaves_a_sun_and_64_small_lamps(self):
        gltf = load("Canopy", self.directory)
        leaves = next(m for m in gltf["meshes"] if m["name"] == "Leaves")
        self.assertGreaterEqual(triangle_count({"accessors": gltf["accessors"], "meshes": [leaves]}), 1_000_000)
        self.assertEqual(gltf["accessors"][leaves["primitives"][0]["indices"]]["componentType"], 5125,
                         "one 32-bit-indexed primitive: one large BLAS")
        lights = punctual_lights(gltf)
        self.assertEqual([light["type"] for light in lights].count("directional"), 1)
        lanterns = [n for n in gltf["nodes"] if n["name"].startswith("Lantern")]
        self.assertGreaterEqual([light["type"] for light in lights].count("point") + len(lanterns), 64)
        self.assertGreater(emissive_triangle_count(gltf), 0)
        position = gltf["accessors"][leaves["primitives"][0]["attributes"]["POSITION"]]
        self.assertGreater(position["max"][1] - position["min"][1], 3.0, "a canopy several metres deep")

    def test_night_city_has_10k_emissive_triangles_among_its_buildings(self):
        gltf = load("NightCity", self.directory)
        self.assertGreaterEqual(emissive_triangle_count(gltf), 10_000)
        self.assertGreaterEqual(triangle_count(gltf), 100_000)
        self.assertEqual(punctual_lights(gltf), [], "lit by its windows and street lamps alone")
        camera = next(n for n in gltf["nodes"] if "camera" in n)
        self.assertLess(camera["translation"][1], 2.0, "seen from the pavement")

    def test_gratings_put_millimetre_bars_in_front_of_every_panel(self):
        gltf = load("Gratings", self.directory)
        grille = next(m for m in gltf["meshes"] if m["name"] == "CeilingGrille")
        position = gltf["accessors"][grille["primitives"][0]["attributes"]["POSITION"]]
        self.assertGreater(position["max"][0] - position["min"][0], 0.99, "a grille spans its panel")
        panels = [n for n in gltf["nodes"] if n["name"].startswith("CeilingPanel")]
        grilles = [n for n in gltf["nodes"] if n["name"].startswith("CeilingGrille")]
        self.assertEqual(len(panels), len(grilles))
        housings = [n for n in gltf["nodes"] if n["name"].startswith("Housing")]
        self.assertEqual(len(housings), len(panels), "every tube has a housing")
        housing_mesh = gltf["meshes"][housings[0]["mesh"]]
        housing_bottom = gltf["accessors"][housing_mesh["primitives"][0]["attributes"]["POSITION"]]["min"][1]
        for panel, housing, grille_node in zip(panels, housings, grilles):
            # Far enough below that a light point's bar shadow repeats within a few pixels.
            self.assertLess(grille_node["translation"][1], panel["translation"][1] - 0.3, "the grille hangs well below")
            # The housing's walls reach down to the grille: no ray leaves the tube beside it.
            self.assertAlmostEqual(housing["translation"][1] + housing_bottom, grille_node["translation"][1], delta=0.01)
        self.assertGreater(triangle_count({"accessors": gltf["accessors"], "meshes": [grille]}), 40 * 2 * 10,
                           "tens of bars each way")
        self.assertGreater(emissive_triangle_count(gltf), 0)

    def test_foliage_is_alpha_tested_leaf_cards_with_their_texture(self):
        gltf = load("Foliage", self.directory)
        cards = next(m for m in gltf["meshes"] if m["name"] == "LeafCards")
        primitive = cards["primitives"][0]
        material = gltf["materials"][primitive["material"]]
        self.assertEqual(material["alphaMode"], "MASK")
        self.assertIn("baseColorTexture", material["pbrMetallicRoughness"])
        self.assertIn("TEXCOORD_0", primitive["attributes"])
        self.assertGreaterEqual(triangle_count({"accessors": gltf["accessors"], "meshes": [cards]}), 2 * 36_000)
        image = gltf["images"][gltf["textures"][material["pbrMetallicRoughness"]["baseColorTexture"]["index"]]["source"]]
        self.assertEqual(image["mimeType"], "image/png")
        # The texture is a mask: some texels are clear and some are leaf (PNG IHDR, then decoded).
        data = open(os.path.join(self.directory, gltf["buffers"][0]["uri"]), "rb").read()
        view = gltf["bufferViews"][image["bufferView"]]
        png = data[view["byteOffset"]:view["byteOffset"] + view["byteLength"]]
        width, height = struct.unpack(">II", png[16:24])
        raw = zlib.decompress(png[png.index(b"IDAT") + 4:png.index(b"IEND") - 8])
        alpha = [raw[y * (4 * width + 1) + 1 + 4 * x + 3] for y in range(height) for x in range(width)]
        leaf = sum(a == 255 for a in alpha) / len(alpha)
        self.assertTrue(0.2 < leaf < 0.7 and all(a in (0, 255) for a in alpha), f"leaf fraction {leaf}")
        lights = punctual_lights(gltf)
        self.assertEqual([light["type"] for light in lights].count("directional"), 1)
        self.assertGreater(emissive_triangle_count(gltf), 0)

    def test_fans_move_their_occluders_and_loop(self):
        gltf = load("Fans", self.directory)
        moved = set()
        for animation in gltf["animations"]:
            for channel in animation["channels"]:
                moved.add(gltf["nodes"][channel["target"]["node"]]["name"])
        self.assertTrue({"Fan0", "Fan1", "Fan2", "Fan3", "Cart"} <= moved)
        self.assertTrue(any(name.startswith("Louvre") for name in moved))
        camera = next(n["name"] for n in gltf["nodes"] if "camera" in n)
        self.assertNotIn(camera, moved, "the camera stands still: every change is an occluder's")
        self.assertGreaterEqual(len(punctual_lights(gltf)) + emissive_triangle_count(gltf), 16)
        # Looping: every channel ends on the value it starts with (glTF has no loop flag).
        data = base64.b64decode(gltf["buffers"][0]["uri"].split(",", 1)[1])
        for animation in gltf["animations"]:
            for sampler in animation["samplers"]:
                accessor = gltf["accessors"][sampler["output"]]
                view = gltf["bufferViews"][accessor["bufferView"]]
                width = {"VEC3": 3, "VEC4": 4}[accessor["type"]]
                values = struct.unpack_from("<%df" % (width * accessor["count"]), data,
                                            view["byteOffset"] + accessor.get("byteOffset", 0))
                first, last = values[:width], values[-width:]
                if width == 4:  # q and -q are the same rotation
                    self.assertAlmostEqual(abs(sum(a * b for a, b in zip(first, last))), 1.0, places=6,
                                           msg="a rotation channel that does not loop")
                else:
                    self.assertEqual(first, last, "a translation channel that does not loop")


class HardCases(unittest.TestCase):
    """What Scenes/README.md promises of each scene."""

    def test_every_scene_is_small_and_has_a_perspective_camera(self):
        for name in SUITE:
            gltf = load(name)
            size = sum(os.path.getsize(os.path.join(SCENES_DIR, f)) for f in os.listdir(SCENES_DIR)
                       if os.path.splitext(f)[0] == name and f.endswith((".gltf", ".bin")))
            self.assertLess(size, MAX_SCENE_BYTES, name)
            self.assertTrue(any(c["type"] == "perspective" for c in gltf["cameras"]), name)
            self.assertTrue(any("camera" in n for n in gltf["nodes"]), name)
            for buffer in gltf["buffers"]:
                uri = buffer["uri"]
                if not uri.startswith("data:"):
                    self.assertEqual(os.path.getsize(os.path.join(SCENES_DIR, uri)), buffer["byteLength"], name)

    def test_cornell_lights_is_closed_and_lit_by_64_ceiling_tiles(self):
        gltf = load("CornellLights")
        tiles = [n for n in gltf["nodes"] if n["name"].startswith("CeilingTile")]
        self.assertEqual(len(tiles), 64)
        self.assertEqual(emissive_triangle_count(gltf), 128)
        self.assertEqual(punctual_lights(gltf), [])
        self.assertIn("KHR_materials_emissive_strength", gltf["extensionsUsed"])
        room = next(m for m in gltf["meshes"] if m["name"] == "Room")
        self.assertEqual(sum(gltf["accessors"][p["indices"]]["count"] // 6 for p in room["primitives"]), 6,
                         "six walls: the box is closed")

    def test_pillars_has_64_pillars_and_at_least_256_lights_at_mixed_heights(self):
        gltf = load("Pillars")
        pillars = next(m for m in gltf["meshes"] if m["name"] == "Pillars")
        self.assertEqual(triangle_count({"accessors": gltf["accessors"], "meshes": [pillars]}), 64 * 10)
        lights = punctual_lights(gltf)
        self.assertGreaterEqual(len(lights) + emissive_triangle_count(gltf) // 2, 256)
        heights = [n["translation"][1] for n in gltf["nodes"] if "extensions" in n]
        self.assertLess(min(heights), 1.0)
        self.assertGreater(max(heights), 3.0, "some lights are above the 3 m pillar tops")

    def test_blinds_has_thin_slats_between_the_lights_and_the_room(self):
        gltf = load("Blinds")
        slats = [n for n in gltf["nodes"] if n["name"].startswith("Slat")]
        self.assertGreaterEqual(len(slats), 20)
        slat = next(m for m in gltf["meshes"] if m["name"] == "Slat")
        position = gltf["accessors"][slat["primitives"][0]["attributes"]["POSITION"]]
        thickness = position["max"][1] - position["min"][1]
        self.assertLess(thickness, 0.005, "slats are millimetres thin")
        self.assertGreater(emissive_triangle_count(gltf), 0)
        for node in gltf["nodes"]:
            if "extensions" in node:
                self.assertGreater(node["translation"][0], 2.0, "the light is outside the window")

    def test_city_has_100k_triangles_and_1000_street_lamps(self):
        gltf = load("City")
        self.assertGreaterEqual(triangle_count(gltf), 100_000)
        self.assertGreaterEqual(emissive_triangle_count(gltf), 2 * 1000)
        self.assertFalse(gltf["buffers"][0]["uri"].startswith("data:"), "City's buffer is an external .bin")
        for mesh in gltf["meshes"]:
            for primitive in mesh["primitives"]:
                self.assertEqual(gltf["accessors"][primitive["indices"]]["componentType"], 5123,
                                 "16-bit indices: primitives are split below 65535 vertices")

    def test_orbit_animates_an_occluder_and_the_camera_and_loops(self):
        gltf = load("Orbit")
        camera_node = next(i for i, n in enumerate(gltf["nodes"]) if "camera" in n)
        channels = {}
        for animation in gltf["animations"]:
            for channel in animation["channels"]:
                sampler = animation["samplers"][channel["sampler"]]
                channels[(gltf["nodes"][channel["target"]["node"]]["name"], channel["target"]["path"])] = sampler
        self.assertEqual(channels[("PlatePivot", "rotation")]["interpolation"], "LINEAR")
        self.assertEqual(channels[("Hopper", "translation")]["interpolation"], "STEP")
        camera_name = gltf["nodes"][camera_node]["name"]
        self.assertEqual(channels[(camera_name, "translation")]["interpolation"], "LINEAR")
        self.assertEqual(channels[(camera_name, "rotation")]["interpolation"], "LINEAR")
        self.assertGreater(len(punctual_lights(gltf)), 0)

    def test_sun_has_one_directional_and_one_spot_light(self):
        gltf = load("Sun")
        self.assertEqual(sorted(light["type"] for light in punctual_lights(gltf)), ["directional", "spot"])
        self.assertGreater(triangle_count(gltf), 2000, "clutter")


if __name__ == "__main__":
    unittest.main()
