#!/usr/bin/python3
"""What the V-buffer costs a lighting pass: ReSTIRDI fed by VBufferRT (every surface load
rebuilds the surface from the scene: a material evaluation with its texture reads) against
ReSTIRDI fed by GBufferRT's channels (image reads), both graphs in one process, alternated:

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/bench/vbuffer_cost.py Scenes/Pillars.gltf [--size 256]

Warm-up first (lavapipe compiles at the first dispatch), then --repeats repeats of --frames
frames each, the order flipped every repeat; prints both mean frame times and the ratio
VBufferRT / GBufferRT with a 95 % interval (t over the repeats' log ratios).
"""
import argparse
import math
import statistics

import falcor

GBUFFER_CHANNELS = ["posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"]
T95 = {2: 12.706, 3: 4.303, 4: 3.182, 5: 2.776, 6: 2.571, 7: 2.447, 8: 2.365, 9: 2.306, 10: 2.262}


def graph(name, vbuffer):
    g = falcor.RenderGraph(name)
    g.create_pass("Primary", "VBufferRT" if vbuffer else "GBufferRT", {})
    g.create_pass("ReSTIRDI", "ReSTIRDI", {})
    for channel in ["vbuffer"] if vbuffer else GBUFFER_CHANNELS:
        g.add_edge("Primary." + channel, "ReSTIRDI." + channel)
    g.add_edge("Primary.mvec", "ReSTIRDI.mvec")
    g.mark_output("ReSTIRDI.color")
    return g


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scene")
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--frames", type=int, default=16)
    parser.add_argument("--repeats", type=int, default=6, choices=sorted(T95))
    args = parser.parse_args()
    m = falcor.Mogwai(width=args.size, height=args.size)
    m.load_scene(args.scene)
    graphs = {"GBufferRT": graph("GBuffer", False), "VBufferRT": graph("VBuffer", True)}
    for g in graphs.values():
        m.add_graph(g)

    def mean_frame_ms(name, frames):
        m.setActiveGraph(graphs[name])
        times = []
        for _ in range(frames):
            m.render_frame()
            times.append(m.stats["frameMs"])
        return statistics.mean(times)

    for name in graphs:
        mean_frame_ms(name, 8)
    means = {name: [] for name in graphs}
    for repeat in range(args.repeats):
        for name in list(graphs) if repeat % 2 == 0 else list(graphs)[::-1]:
            means[name].append(mean_frame_ms(name, args.frames))
    logs = [math.log(v / g) for v, g in zip(means["VBufferRT"], means["GBufferRT"])]
    mu, half = statistics.mean(logs), T95[args.repeats] * statistics.stdev(logs) / math.sqrt(args.repeats)
    print(f"{args.scene} {args.size}x{args.size}: GBufferRT {statistics.mean(means['GBufferRT']):.2f} ms, "
          f"VBufferRT {statistics.mean(means['VBufferRT']):.2f} ms; VBufferRT / GBufferRT {math.exp(mu):.3f} "
          f"[{math.exp(mu - half):.3f}, {math.exp(mu + half):.3f}]")


if __name__ == "__main__":
    main()
