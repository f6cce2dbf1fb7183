"""scripts/make_references.py: the file name states what the reference is, the sidecar
records how it was made, and a reference is rendered again only when the scene changed
(or on --force)."""
import json
import os
import shutil
import sys
import unittest

import numpy

import falcor

SOURCE_DIR = os.environ.get("VISCACHE_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(SOURCE_DIR, "scripts"))
import make_references  # noqa: E402
from image_test_support import scratch_directory  # noqa: E402

CORNELL_BOX = os.path.join(SOURCE_DIR, "Scenes", "CornellBox.gltf")


def read_exr(path):
    width, height, texels = falcor.read_exr(path)
    return numpy.frombuffer(texels, dtype=numpy.float32).reshape(height, width, 4)


class MakeReferences(unittest.TestCase):
    def setUp(self):
        self.dir = scratch_directory()
        self.scene = os.path.join(self.dir.name, "Box.gltf")
        shutil.copyfile(CORNELL_BOX, self.scene)  # a copy the test may edit

    def tearDown(self):
        self.dir.cleanup()

    def make(self, **changes):
        args = dict(scene=self.scene, width=16, height=12, spp=8, samples_per_frame=4, seed=1000,
                    output_dir=os.path.join(self.dir.name, "refs"), validation=True, quiet=True)
        args.update(changes)
        return make_references.make_reference(**args)

    def test_name_and_sidecar_state_scene_camera_size_and_samples(self):
        path, sidecar = self.make()
        self.assertEqual(os.path.basename(path), "Box.Camera.16x12.8spp.exr")
        with open(path[:-4] + ".json") as f:
            self.assertEqual(json.load(f), sidecar)
        self.assertEqual((sidecar["width"], sidecar["height"], sidecar["samplesPerPixel"]), (16, 12, 8))
        self.assertEqual((sidecar["samplesPerFrame"], sidecar["frames"]), (4, 2))
        self.assertEqual(sidecar["sceneSha256"], make_references.scene_hash(self.scene))
        image = read_exr(path)
        self.assertEqual(image.shape, (12, 16, 4))
        self.assertTrue(numpy.isfinite(image).all())
        self.assertGreater(image[..., :3].mean(), 0.0, "the Cornell box is lit")

    def test_current_reference_is_reused_and_a_changed_scene_is_rendered_again(self):
        path, first = self.make()
        os.utime(path, (1, 1))  # a re-render would give the file a new time
        _, again = self.make()
        self.assertEqual(again, first)
        self.assertEqual(os.stat(path).st_mtime, 1, "a current reference must not be rendered again")

        with open(self.scene, "a") as f:
            f.write("\n")  # same scene content, different bytes: the hash decides
        _, changed = self.make()
        self.assertNotEqual(changed["sceneSha256"], first["sceneSha256"])
        self.assertNotEqual(os.stat(path).st_mtime, 1)

        os.utime(path, (1, 1))
        self.make(force=True)
        self.assertNotEqual(os.stat(path).st_mtime, 1, "--force renders even a current reference")

    def test_held_time_names_the_pose_and_renders_it_in_every_frame(self):
        orbit = os.path.join(SOURCE_DIR, "Scenes", "Orbit.gltf")  # animated: the plate turns 90 degrees a second
        held = {t: self.make(scene=orbit, width=32, height=24, spp=64, samples_per_frame=32, scene_time=t)
                for t in (0.5, 1.5)}
        path, sidecar = held[0.5]
        self.assertEqual(os.path.basename(path), "Orbit.Camera.32x24.64spp.t0.5s.exr")
        self.assertEqual((sidecar["time"], sidecar["frames"]), (0.5, 2))
        # The held clock shows the pose of 0.5 s: the image matches one frame at 0.5 s with all 64
        # samples, up to noise, and not the pose of 1.5 s (a clock never moved would show 0 s).
        one_frame, _ = self.make(scene=orbit, width=32, height=24, spp=64, samples_per_frame=64, scene_time=0.5,
                                 output_dir=os.path.join(self.dir.name, "one"))
        a, b, far = read_exr(path)[..., :3], read_exr(one_frame)[..., :3], read_exr(held[1.5][0])[..., :3]
        self.assertLess(numpy.abs(a - b).mean(), 0.5 * numpy.abs(a - far).mean(),
                        "another time shows another pose; the same held time the same one")
        with self.assertRaises(ValueError):
            self.make(scene=orbit, scene_time=-1.0)

    def test_sample_count_must_split_into_whole_frames(self):
        with self.assertRaises(ValueError):
            self.make(spp=10, samples_per_frame=4)


if __name__ == "__main__":
    unittest.main()
