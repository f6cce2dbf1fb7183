"""Every glTF file of Debian's assimp-testmodels package (its models/glTF2 folder: Khronos
sample models, the glTF Asset Generator's primitive modes, and deliberately malformed files; and
its models/glTF folder of glTF 1.0 files, CesiumMilkTruck among them, which the importer reads
as glTF 2.0), loaded and rendered by the DirectLighting graph in one process (53 files in a few
seconds): each one either renders a finite image, with the warnings that name what it uses and
the renderer does not model, or is refused with a message that starts with its path and names
the field at fault. Nothing crashes, and the validation layer stays quiet.

The package is installed by scripts/install-deps.sh; without it the test is skipped, saying so."""
import os
import runpy
import tempfile
import unittest

import numpy

import falcor
from mogwai_test_support import DIRECT_LIGHTING, read_exr

MODELS = "/usr/share/assimp/models/glTF2"
GLTF1_MODELS = "/usr/share/assimp/models/glTF"
ALBEDO = os.path.join(os.path.dirname(DIRECT_LIGHTING), "Albedo.py")
# Textured models, each with the number of distinct colours its albedo image must exceed (one
# material each: without textures they would show one colour, edges aside).
TEXTURED = {"BoxTextured-glTF/BoxTextured.gltf": 20, "BoxTextured-glTF-Binary/BoxTextured.glb": 20,
            "textureTransform/TextureTransformTest.gltf": 20,
            "../glTF/CesiumMilkTruck/CesiumMilkTruck.gltf": 20, "../glTF/BoxTextured-glTF/BoxTextured.gltf": 20}

# The files the importer refuses, each with a part of its message (the rest render).
REFUSED = {
    "BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf": "extensionsRequired[0]: 'KHR_technique_webgl' is required",
    "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb": "attributes.POSITION: element 0 of accessors[2] is (-inf",
    "IncorrectVertexArrays/Cube.gltf": "count 35; expected a multiple of 3 for TRIANGLES",
    "IndexOutOfRange/AllIndicesOutOfRange.gltf": "indices: element 0 of accessors[0] is 65535; expected an index",
    "IndexOutOfRange/IndexOutOfRange.gltf": "indices: element 0 of accessors[0] is 255; expected an index < 24",
    "MissingBin/BoxTextured.gltf": "buffers[0].uri: file 'BoxTextured0.bin' not found",
    "RecursiveNodes/RecursiveNodes.gltf": "nodes[0]: is its own ancestor",
    "SchemaFailures/sceneWrongType.gltf": "buffers[0].uri: file 'BoxTextured0.bin' not found",
    "TestNoRootNode/NoScene.gltf": "the file has no scenes",
    "draco/2CylinderEngine.gltf": "accessor[0] invalid bufferView",
    "wrongTypes/badNumber.gltf": "'index' property is missing in NormalTextureInfo",
}

# The glTF 1.0 files the importer refuses: the package's BoxTextured.glb is 33 bytes shorter than
# its header says (the end of its JPEG is missing), and Cube_v1 is the 1.0 twin of Cube.gltf.
REFUSED_GLTF1 = {
    "BoxTextured-glTF-Binary/BoxTextured.glb": "header says 17754 bytes, but the file has 17721",
    "IncorrectVertexArrays/Cube_v1.gltf": "count 35; expected a multiple of 3 for TRIANGLES",
}

# Warnings some rendered files must give (a part of each).
NO_LIGHTS = "the scene has no lights"
READ_AS_2 = "glTF 1.0, read as glTF 2.0"
EXPECTED_WARNINGS = {
    "2CylinderEngine-glTF-Binary/2CylinderEngine.glb": [NO_LIGHTS],
    "BoxTextured-glTF-Binary/BoxTextured.glb": [NO_LIGHTS],
    "BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf": ["KHR_materials_pbrSpecularGlossiness is not modelled"],
    "ClearCoat-glTF/ClearCoatTest.gltf": ["KHR_materials_clearcoat is not modelled", "alphaMode BLEND is rendered as MASK"],
    "cameras/Cameras.gltf": ["only perspective cameras are modelled"],
    "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf": ["primitive mode POINTS is not modelled"],
    "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf": ["primitive mode LINES is not modelled"],
    "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf": ["morph targets are not modelled"],
    "simple_skin/simple_skin.gltf": ["skins are not modelled"],
    "textureTransform/TextureTransformTest.gltf": [NO_LIGHTS],
}


EXPECTED_WARNINGS_GLTF1 = {
    "CesiumMilkTruck/CesiumMilkTruck.gltf": [READ_AS_2, "glTF 1.0 features not read: animations", NO_LIGHTS],
    "BoxTextured-glTF-MaterialsCommon/BoxTextured.gltf": [READ_AS_2, NO_LIGHTS],
    "TwoBoxes/TwoBoxes.gltf": [READ_AS_2],
}


def model_files(root):
    files = []
    for folder, _, names in os.walk(root):
        files += [os.path.join(folder, n) for n in names if n.endswith((".gltf", ".glb"))]
    return sorted(files)


@unittest.skipUnless(os.path.isdir(MODELS), f"{MODELS} is missing: install Debian's assimp-testmodels "
                     "(scripts/install-deps.sh does)")
class KhronosModels(unittest.TestCase):
    def render_every_model(self, root, minimum, refused, expected_warnings):
        files = model_files(root)
        self.assertGreaterEqual(len(files), minimum, f"the package's {root} folder lost files")
        runner = falcor.Mogwai(width=32, height=32, validation=True)
        runner.add_graph(runpy.run_path(DIRECT_LIGHTING)["DirectLighting"])
        rendered = 0
        with tempfile.TemporaryDirectory() as out:
            runner.frame_capture.output_dir = out
            for index, path in enumerate(files):
                name = os.path.relpath(path, root)
                with self.subTest(model=name):
                    try:
                        runner.load_scene(path)
                        runner.render_frame()
                    except falcor.FalcorError as error:
                        message = str(error)
                        self.assertIn(name, refused, f"refused unexpectedly: {message}")
                        self.assertTrue(message.startswith(path + ": "), message)
                        self.assertIn(refused[name], message)
                        continue
                    self.assertNotIn(name, refused, "rendered, but expected to be refused")
                    rendered += 1
                    runner.frame_capture.base_filename = f"model{index}"
                    exr = [p for p in runner.frame_capture.capture() if p.endswith(".exr")][0]
                    _, _, image = read_exr(exr)
                    self.assertTrue(numpy.isfinite(image).all(), "non-finite pixels")
                    warnings = runner.scene_warnings
                    for part in expected_warnings.get(name, []):
                        self.assertTrue(any(part in w for w in warnings), f"no warning with '{part}': {warnings}")
                    for warning in warnings:
                        self.assertTrue(warning.startswith(path + ": "), f"a warning that does not name the file: {warning}")
        print(f"{root}: {rendered} of {len(files)} models rendered, {len(files) - rendered} refused with their message")
        self.assertEqual(rendered, len(files) - len(refused))
        self.assertEqual(falcor.device().validation_message_count, 0, falcor.device().validation_messages)

    def test_every_model_renders_or_is_refused_clearly(self):
        self.render_every_model(MODELS, 46, REFUSED, EXPECTED_WARNINGS)

    @unittest.skipUnless(os.path.isdir(GLTF1_MODELS), f"{GLTF1_MODELS} is missing")
    def test_every_gltf1_model_renders_or_is_refused_clearly(self):
        """The package's glTF 1.0 folder (CesiumMilkTruck, BoxTextured in four forms, TwoBoxes, a
        malformed cube), read as glTF 2.0."""
        self.render_every_model(GLTF1_MODELS, 7, REFUSED_GLTF1, EXPECTED_WARNINGS_GLTF1)

    def test_textured_models_show_their_textures(self):
        """The Albedo graph (base colour, unlit) on the textured models: their textures make the
        image vary where the factors alone would give one colour per material."""
        runner = falcor.Mogwai(width=64, height=64, validation=True)
        runner.add_graph(runpy.run_path(ALBEDO)["Albedo"])
        with tempfile.TemporaryDirectory() as out:
            runner.frame_capture.output_dir = out
            for index, name in enumerate(TEXTURED):
                with self.subTest(model=name):
                    runner.load_scene(os.path.join(MODELS, name))
                    for _ in range(4):
                        runner.render_frame()
                    runner.frame_capture.base_filename = f"textured{index}"
                    exr = [p for p in runner.frame_capture.capture() if p.endswith(".exr")][0]
                    _, _, image = read_exr(exr)
                    seen = image[..., :3][image[..., :3].sum(axis=-1) > 0]
                    self.assertGreater(len(seen), 200, "the model covers the view")
                    colours = numpy.unique(numpy.round(seen, 2), axis=0)
                    self.assertGreater(len(colours), TEXTURED[name], f"{len(colours)} distinct colours")
        self.assertEqual(falcor.device().validation_message_count, 0, falcor.device().validation_messages)


if __name__ == "__main__":
    unittest.main()
