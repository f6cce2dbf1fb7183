#!/usr/bin/python3
"""Two builds side by side: the same scene and graph rendered by the mogwai of build A and of
build B, alternately (A B, B A, A B, ... so drift falls on both), --repeats times each, and the
ms/frame ratio B / A with its 95 % interval over the paired repeats. For changes that touch C++
as well as shaders, where one process cannot hold both versions:

    git worktree add /tmp/before <commit> && (cd /tmp/before && cmake -G Ninja -S . -B build/release \\
        -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 && ninja -C build/release)
    /usr/bin/python3 scripts/bench/ab_builds.py /tmp/before/build/release build/release \\
        -S results/scenes/hard/Foliage.gltf -s scripts/graphs/ReSTIRDI.py

Each run renders --frames frames after the runner's own warm-up and reports mogwai's mean
ms/frame (the stats line), which excludes scene loading and shader compilation."""
import argparse
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stats  # noqa: E402

STATS = re.compile(r"ms/frame=([0-9.]+)")


def render(build, args):
    command = [os.path.join(build, "bin", "mogwai"), "--headless", "-S", args.scene, "-s", args.script,
               "--frames", str(args.frames), "--width", str(args.size), "--height", str(args.size)]
    result = subprocess.run(command, capture_output=True, text=True)
    match = STATS.search(result.stdout)
    if result.returncode != 0 or not match:
        sys.exit(f"ab_builds: {' '.join(command)} failed (exit {result.returncode}):\n{result.stderr[-2000:]}")
    return float(match.group(1))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("build_a", help="build directory A (the baseline), holding bin/mogwai")
    parser.add_argument("build_b", help="build directory B")
    parser.add_argument("-S", "--scene", required=True)
    parser.add_argument("-s", "--script", required=True)
    parser.add_argument("--size", type=int, default=128)
    parser.add_argument("--frames", type=int, default=16)
    parser.add_argument("--repeats", type=int, default=6)
    args = parser.parse_args(argv)
    for build in (args.build_a, args.build_b):
        if not os.access(os.path.join(build, "bin", "mogwai"), os.X_OK):
            parser.error(f"{build}/bin/mogwai is missing or not executable")
    render(args.build_a, args), render(args.build_b, args)  # shader caches, page cache
    a, b = [], []
    for repeat in range(args.repeats):
        order = [("A", args.build_a), ("B", args.build_b)][:: 1 if repeat % 2 == 0 else -1]
        for name, build in order:
            (a if name == "A" else b).append(render(build, args))
        print(f"repeat {repeat + 1}: A {a[-1]:.2f} ms, B {b[-1]:.2f} ms", flush=True)
    ratio, low, high = stats.ratio_interval(b, a)
    print(f"{os.path.basename(args.scene)} {os.path.basename(args.script)} {args.size}x{args.size}: "
          f"A {sum(a) / len(a):.2f} ms/frame, B {sum(b) / len(b):.2f} ms/frame, B / A {ratio:.3f} [{low:.3f}, {high:.3f}] "
          f"(95 %, {args.repeats} paired repeats)")


if __name__ == "__main__":
    main(sys.argv[1:])
