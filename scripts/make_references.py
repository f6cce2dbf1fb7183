#!/usr/bin/env python3
"""Converged references: DirectLighting + AccumulatePass run to a stated number of light
samples per pixel (samplesPerPixel per frame x frames), written as EXR and cached.

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/make_references.py \\
        --scene Scenes/CornellBox.gltf --width 256 --height 256 --spp 4096

Each reference is results/references/<scene>.<camera>.<W>x<H>.<spp>spp.exr (the radiance of
AccumulatePass.output, float RGBA) with a JSON sidecar <same name>.json that states how it was
made (scene, its SHA-256, camera, size, samples per pixel, samples per frame, frames, seed,
seconds). A reference is recomputed only when it is missing, when the scene's hash (the .gltf
and every external buffer it names) differs from the sidecar's, or with --force; a changed
renderer is not detected, so pass --force after changing DirectLighting.

The light samples are independent of any test's: the seed (default 1000) differs from the
graphs' default 0, so a test that measures an estimator against the reference does not
measure against its own noise.
"""
import argparse
import hashlib
import json
import os
import sys
import time

SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
DEFAULT_OUTPUT = os.path.join(SOURCE_DIR, "results", "references")
DEFAULT_SEED = 1000

def scene_hash(scene_path):
    """SHA-256 over the glTF file and the external buffers it references (data: URIs are
    inside the file already)."""
    digest = hashlib.sha256()
    with open(scene_path, "rb") as f:
        text = f.read()
    digest.update(text)
    if scene_path.endswith(".gltf"):
        for buffer in json.loads(text).get("buffers", []):
            uri = buffer.get("uri", "")
            if uri and not uri.startswith("data:"):
                with open(os.path.join(os.path.dirname(scene_path), uri), "rb") as f:
                    digest.update(f.read())
    return digest.hexdigest()


def camera_name(scene_path):
    """The name of the camera the renderer uses by default: the first perspective camera
    referenced by a node ("default" when the scene has none and the importer makes one)."""
    if not scene_path.endswith(".gltf"):
        return "default"
    with open(scene_path) as f:
        gltf = json.load(f)
    cameras = gltf.get("cameras", [])
    for node in gltf.get("nodes", []):
        index = node.get("camera")
        if index is not None and index < len(cameras) and cameras[index].get("type") == "perspective":
            return cameras[index].get("name") or f"cameras[{index}]"
    return "default"


def reference_name(scene_path, width, height, spp, scene_time=None, seed=DEFAULT_SEED):
    scene = os.path.splitext(os.path.basename(scene_path))[0]
    # An animated scene's reference is one pose: the held scene time is part of what it is.
    held = "" if scene_time is None else f".t{scene_time:g}s"
    # Independent references of one scene (the halves whose difference measures the noise)
    # differ in their seed only: it must be in the name, or one would replace the other.
    seeded = "" if seed == DEFAULT_SEED else f".seed{seed}"
    return f"{scene}.{camera_name(scene_path)}.{width}x{height}.{spp}spp{held}{seeded}"


def reference_graph(falcor, samples_per_frame, seed):
    """scripts/graphs/Reference.py's graph (the script is the one definition of the reference)."""
    import importlib.util
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "graphs", "Reference.py")
    spec = importlib.util.spec_from_file_location("viscache_reference_graph", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.render_graph_Reference(samples_per_frame, seed)


def is_current(exr_path, sidecar_path, digest):
    if not (os.path.exists(exr_path) and os.path.exists(sidecar_path)):
        return False
    try:
        with open(sidecar_path) as f:
            return json.load(f).get("sceneSha256") == digest
    except (OSError, ValueError):
        return False


def make_reference(scene, width, height, spp, samples_per_frame, seed, output_dir, force=False, validation=False,
                   quiet=False, scene_time=None):
    """Returns (exr path, sidecar dict); renders only if needed. With `scene_time` (seconds) the clock
    is held there, so every frame of an animated scene accumulates that one pose; without it the
    clock runs from 0 as in any render (a static scene does not care)."""
    if spp % samples_per_frame:
        raise ValueError(f"--spp {spp} must be a multiple of --spp-per-frame {samples_per_frame}")
    scene = os.path.abspath(scene)
    digest = scene_hash(scene)
    if scene_time is not None and not (scene_time >= 0.0):
        raise ValueError(f"--time must be a scene time >= 0 s, got {scene_time}")
    name = reference_name(scene, width, height, spp, scene_time, seed)
    exr_path = os.path.join(output_dir, name + ".exr")
    sidecar_path = os.path.join(output_dir, name + ".json")
    if not force and is_current(exr_path, sidecar_path, digest):
        with open(sidecar_path) as f:
            return exr_path, json.load(f)

    import falcor
    frames = spp // samples_per_frame
    m = falcor.Mogwai(width=width, height=height, validation=validation)
    m.load_scene(scene)
    m.add_graph(reference_graph(falcor, samples_per_frame, seed))
    if scene_time is not None:
        m.clock.time = scene_time
        m.clock.pause()
    start = time.monotonic()
    for frame in range(frames):
        m.render_frame()
        if not quiet and (frame + 1) % max(1, frames // 8) == 0:
            print(f"  {name}: frame {frame + 1}/{frames}, {time.monotonic() - start:.1f} s", flush=True)
    seconds = time.monotonic() - start
    accumulated = m.stats["passes"]["AccumulatePass"]["accumulatedFrames"]
    if accumulated != frames:
        raise RuntimeError(f"AccumulatePass holds {accumulated} frames, expected {frames}")

    os.makedirs(output_dir, exist_ok=True)
    m.frame_capture.output_dir = output_dir
    m.frame_capture.base_filename = name + ".capture"
    written = [p for p in m.frame_capture.capture() if p.endswith(".exr")]
    if len(written) != 1:
        raise RuntimeError(f"expected one EXR capture, got {written}")
    os.replace(written[0], exr_path)
    sidecar = {
        "scene": os.path.relpath(scene, SOURCE_DIR), "sceneSha256": digest, "camera": camera_name(scene),
        "width": width, "height": height, "samplesPerPixel": spp, "samplesPerFrame": samples_per_frame,
        "frames": frames, "seed": seed, "time": scene_time, "graph": "GBufferRT -> DirectLighting -> AccumulatePass.output",
        "seconds": round(seconds, 3), "device": m.device.name,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    tmp = sidecar_path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(sidecar, f, indent=2)
        f.write("\n")
    os.replace(tmp, sidecar_path)
    return exr_path, sidecar


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scene", action="append", help="glTF scene (repeatable; default Scenes/CornellBox.gltf)")
    parser.add_argument("--width", type=int, default=256)
    parser.add_argument("--height", type=int, default=256)
    parser.add_argument("--spp", type=int, default=4096, help="light samples per pixel in total (default 4096)")
    parser.add_argument("--spp-per-frame", type=int, default=64,
                        help="DirectLighting.samplesPerPixel; frames = spp / this (default 64)")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED)
    parser.add_argument("--output-dir", default=DEFAULT_OUTPUT)
    parser.add_argument("--time", type=float, default=None,
                        help="hold the scene's animations at this time in seconds (name gets .t<time>s)")
    parser.add_argument("--force", action="store_true", help="render even if the cached reference is current")
    parser.add_argument("--validation", action="store_true", help="Vulkan validation layer on (slower)")
    args = parser.parse_args()
    for scene in args.scene or [os.path.join(SOURCE_DIR, "Scenes", "CornellBox.gltf")]:
        path, sidecar = make_reference(scene, args.width, args.height, args.spp, args.spp_per_frame, args.seed,
                                       args.output_dir, args.force, args.validation, scene_time=args.time)
        print(f"{path}: {sidecar['samplesPerPixel']} spp ({sidecar['frames']} frames x {sidecar['samplesPerFrame']}),"
              f" {sidecar['seconds']} s to render")


if __name__ == "__main__":
    try:
        main()
    except (OSError, ValueError, RuntimeError) as e:
        sys.exit(f"error: {e}")
