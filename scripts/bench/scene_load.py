#!/usr/bin/python3
"""Scene load benchmark (not a test): for each scene, the host time of Mogwai.load_scene
(glTF import, triangle presort, GPU upload, BLAS and TLAS builds) and the part of it spent
building BLASes, as the median of several loads, with the triangle and light counts.

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/scene_load.py            # the suite
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/scene_load.py --repeat 5 Scenes/City.gltf

Prints a Markdown table (Scenes/README.md records one). The first load of a process also
creates pipelines and warms caches, so one extra load is made and not counted.
"""
import argparse
import glob
import os
import statistics
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", help="glTF files (default: Scenes/*.gltf)")
    parser.add_argument("--repeat", type=int, default=3, help="loads per scene whose median is reported")
    args = parser.parse_args()
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    try:
        import falcor
    except ImportError as error:
        sys.exit(f"scene_load: cannot import the falcor module ({error}); "
                 "put the build's bin/ on PYTHONPATH, e.g. PYTHONPATH=build/release/bin")

    scenes = args.scenes or sorted(glob.glob(os.path.join(ROOT, "Scenes", "*.gltf")))
    m = falcor.Mogwai(width=64, height=64)
    print(f"device: {m.device.name}; median of {args.repeat} loads per scene\n")
    print("| Scene | Triangles | Lights (punctual + emissive triangles) | File bytes | Load ms | BLAS build ms | Wall ms |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    m.load_scene(scenes[0])  # warm-up, not counted
    for path in scenes:
        load_ms, blas_ms, wall_ms = [], [], []
        for _ in range(args.repeat):
            start = time.perf_counter()
            m.load_scene(path)
            wall_ms.append(1e3 * (time.perf_counter() - start))
            load_ms.append(m.scene_load_ms)
            blas_ms.append(m.scene_blas_build_ms)
        stem = os.path.splitext(path)[0]
        size = sum(os.path.getsize(stem + ext) for ext in (".gltf", ".bin") if os.path.exists(stem + ext))
        print(f"| {os.path.basename(stem)} | {m.scene_triangle_count} | {m.scene_light_count} | {size} | "
              f"{statistics.median(load_ms):.1f} | {statistics.median(blas_ms):.1f} | {statistics.median(wall_ms):.1f} |",
              flush=True)


if __name__ == "__main__":
    main()
