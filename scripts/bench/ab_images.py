#!/usr/bin/python3
"""Two builds, the same pixels? Each configuration below (the visibility rules, bias corrections,
modes and the cache's tracing variants of scripts/graphs/ReSTIRDI_VisCache.py, the cache's
small-scene fallback off so the cache really runs) is rendered on each scene by the mogwai of
checkout A and of checkout B, and the captures (the accumulated EXR, the tone-mapped EXR) and the
stats lines' ray counts are compared byte for byte. For refactors that must not change an image:

    git worktree add /tmp/before <commit> && (cd /tmp/before && cmake -G Ninja -S . -B build/release \\
        -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 && ninja -C build/release)
    /usr/bin/python3 scripts/bench/ab_images.py /tmp/before .

Lavapipe runs on ONE thread here (LP_NUM_THREADS=1): with several, the order in which
workgroups update the cache's table differs from run to run, and so do the images of every
configuration that reads the table (a second run of the same build differs). On one thread a
build renders the same bytes every time, so any difference is the change's. Each checkout renders
with its own shaders and its own copy of the graph script. Exit status 1 if anything differs."""
import argparse
import filecmp
import os
import re
import subprocess
import sys
import tempfile

SCENES = ("Pillars", "Orbit", "CornellLights")
NO_FALLBACK = {"fallback": False}
CONFIGURATIONS = {
    "Full": dict(visibility="Full"),
    "VisCache shipped": dict(preset="no_cache_selection", cache=NO_FALLBACK),
    "VisCache + cacheSelection": dict(preset="default", cache=NO_FALLBACK),
    "Reuse": dict(visibility="Reuse"),
    "NEE++": dict(visibility="NEE++", cache=NO_FALLBACK),
    "None": dict(visibility="None"),
    "VisCache + cachedCandidateVisibility": dict(preset="no_cache_selection", cache=NO_FALLBACK,
                                                 restir={"cachedCandidateVisibility": True}),
    "Pairwise, no candidate test, cacheSelection": dict(preset="default", bias_correction="Pairwise", cache=NO_FALLBACK,
                                                        restir={"candidateVisibility": False}),
    "VisCache tracing Subgroup": dict(preset="no_cache_selection", cache=NO_FALLBACK, restir={"cacheTracing": "Subgroup"}),
    "VisCache tracing PerLane": dict(preset="no_cache_selection", cache=NO_FALLBACK, restir={"cacheTracing": "PerLane"}),
    "VisCache + discardInvisibleSamples": dict(preset="no_cache_selection", cache=NO_FALLBACK,
                                               restir={"discardInvisibleSamples": True}),
    "NoResampling, Basic": dict(visibility="Full", mode="NoResampling", bias_correction="Basic"),
    "Reuse, Spatial x3, discardInvisibleSamples": dict(visibility="Reuse", mode="Spatial",
                                                       restir={"discardInvisibleSamples": True, "spatialIterations": 3}),
}
GRAPH = """import runpy
from falcor import *
graph = runpy.run_path({path!r})["render_graph_ReSTIRDI_VisCache"]
m.addGraph(graph(**{kwargs!r}))
"""
RAYS = re.compile(r"shadow rays/pixel=([0-9.eE+-]+)")


def render(checkout, scene, kwargs, folder, args):
    os.makedirs(folder)
    script = os.path.join(folder, "graph.py")
    with open(script, "w") as f:
        f.write(GRAPH.format(path=os.path.join(checkout, "scripts", "graphs", "ReSTIRDI_VisCache.py"), kwargs=kwargs))
    command = [os.path.join(checkout, "build", "release", "bin", "mogwai"), "--headless", "-S",
               os.path.join(checkout, "Scenes", scene + ".gltf"), "-s", script, "--frames", str(args.frames),
               "--width", str(args.size), "--height", str(args.size), "--output-dir", folder]
    result = subprocess.run(command, capture_output=True, text=True, env={**os.environ, "LP_NUM_THREADS": "1"})
    rays = RAYS.search(result.stdout)
    if result.returncode != 0 or not rays:
        sys.exit(f"ab_images: {' '.join(command)} failed (exit {result.returncode}):\n{result.stderr[-2000:]}")
    return rays.group(1), sorted(f for f in os.listdir(folder) if f.endswith(".exr"))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("checkout_a", help="checkout A (the baseline), holding build/release/bin/mogwai")
    parser.add_argument("checkout_b", help="checkout B")
    parser.add_argument("--size", type=int, default=48)
    parser.add_argument("--frames", type=int, default=8)
    args = parser.parse_args(argv)
    same = different = 0
    with tempfile.TemporaryDirectory() as out:
        for scene in SCENES:
            for index, (name, kwargs) in enumerate(CONFIGURATIONS.items()):
                results = [render(os.path.abspath(c), scene, kwargs, os.path.join(out, side, scene, str(index)), args)
                           for side, c in (("a", args.checkout_a), ("b", args.checkout_b))]
                (rays_a, files_a), (rays_b, files_b) = results
                differs = [f for f in files_a if f not in files_b or not filecmp.cmp(
                    os.path.join(out, "a", scene, str(index), f), os.path.join(out, "b", scene, str(index), f), shallow=False)]
                if rays_a != rays_b: differs.append(f"shadow rays/pixel {rays_a} vs {rays_b}")
                if files_a != files_b: differs.append(f"captures {files_a} vs {files_b}")
                same += not differs
                different += bool(differs)
                print(f"{scene:14s} {name:45s} {'same' if not differs else 'DIFFERENT: ' + ', '.join(differs)}", flush=True)
    print(f"ab_images: {same} configurations the same byte for byte, {different} different")
    return 1 if different else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
