#!/usr/bin/python3
"""Soak run: many frames of the VisCache render graph (scripts/graphs/ReSTIRDI_VisCache.py) on
an animated scene, checking after every frame what a long experiment must be able to rely on.

    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/soak.py                  # 10,000 frames, Orbit, 64x64
    PYTHONPATH=build/release/bin /usr/bin/python3 scripts/soak.py --frames 300 --report-every 100

Checked every frame (any failure stops the run and exits 1, naming the frame):
  - no NaN/Inf: an ErrorMeasure pass added to the graph counts, on the GPU, the pixels whose
    RGB is not finite in ReSTIRDI.color (this frame's estimate) or AccumulatePass.output (the
    running mean); its `nonFinite` statistic must stay 0;
  - the counters agree: VisCache misses + sum of hitsLevel* + rejectedNonFinite == lookups;
    the final-visibility queries, traced + skipped, are at most one per pixel and at most
    lookups (the RIS selection looks the cache up too); traced == ReSTIRDI's
    shadowRays.final; the occupied entries (claims minus entries the decay sweep cleared,
    summed since the table was created; an eviction reuses its slot) stay in 0..tableEntries.
Checked at the end: resident memory (VmRSS of this process, which holds the whole lavapipe
device) grew by at most --max-rss-growth-mib after the warm-up frames.

Printed every --report-every frames: RSS, peak RSS (VmHWM), table occupancy, frame time.
The summary line at the end is what docs/ROBUSTNESS.md quotes.
"""
import argparse
import importlib.util
import os
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
GRAPH_SCRIPT = os.path.join(ROOT, "scripts", "graphs", "ReSTIRDI_VisCache.py")


class SoakFailure(Exception):
    pass


def occupied_entries(cache):
    """Occupied table entries from the VisCache counters: a claim fills an empty slot, an eviction
    reuses one, the decay sweep and a merge of a key's second copy empty them."""
    return cache["total.claims"] - cache["total.decayCleared"] - cache.get("total.duplicatesMerged", 0)


def memory_kib():
    """(VmRSS, VmHWM) of this process in KiB, from /proc/self/status."""
    values = {}
    with open("/proc/self/status") as status:
        for line in status:
            key, _, rest = line.partition(":")
            if key in ("VmRSS", "VmHWM"):
                values[key] = int(rest.split()[0])
    return values["VmRSS"], values["VmHWM"]


def load_graph_function():
    """render_graph_ReSTIRDI_VisCache from the graph script itself (the one definition of the graph)."""
    spec = importlib.util.spec_from_file_location("viscache_soak_graph", GRAPH_SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.render_graph_ReSTIRDI_VisCache


def build_graph(preset):
    g = load_graph_function()(preset, cache={"statistics": True, "fallback": False})  # the invariants read the counters
    # Both ends are measured: a NaN in either the frame's estimate or the running mean is a pixel
    # of ErrorMeasure's nonFinite count. Marking its output keeps the pass from being culled.
    g.create_pass("FiniteCheck", "ErrorMeasure", {})
    g.add_edge("ReSTIRDI.color", "FiniteCheck.source")
    g.add_edge("AccumulatePass.output", "FiniteCheck.reference")
    g.mark_output("FiniteCheck.error")
    return g


def check_frame(frame, passes, pixels):
    """The per-frame invariants; returns the table occupancy (occupied entries / entries)."""
    cache, restir = passes["VisCache"], passes["ReSTIRDI"]
    non_finite = passes["FiniteCheck"]["nonFinite"]
    if non_finite != 0:
        raise SoakFailure(f"frame {frame}: {int(non_finite)} pixel(s) with NaN/Inf in ReSTIRDI.color or "
                          f"AccumulatePass.output")
    lookups, traced, skipped = cache["lookups"], cache["traced"], cache["skipped"]
    if lookups == 0:
        raise SoakFailure(f"frame {frame}: VisCache answered no lookups (the cache is not in use)")
    # Every lookup (RIS selection and final visibility alike) ends at a level, in a miss, or is
    # refused as non-finite.
    hits = sum(value for name, value in cache.items() if name.startswith("hitsLevel"))
    if cache["misses"] + hits + cache["rejectedNonFinite"] != lookups:
        raise SoakFailure(f"frame {frame}: VisCache misses {cache['misses']:.0f} + level hits {hits:.0f} + rejected "
                          f"{cache['rejectedNonFinite']:.0f} != lookups {lookups:.0f}")
    # Each final-visibility query is traced or skipped, once per pixel at most, and is one of the
    # lookups; the traced ones are exactly the final-stage shadow rays ReSTIRDI counts itself.
    queries = traced + skipped
    if queries > min(lookups, pixels):
        raise SoakFailure(f"frame {frame}: VisCache traced {traced:.0f} + skipped {skipped:.0f} = {queries:.0f} "
                          f"final queries, more than lookups {lookups:.0f} or pixels {pixels}")
    if traced != restir["shadowRays.final"]:
        raise SoakFailure(f"frame {frame}: VisCache traced {traced:.0f} but ReSTIRDI counted "
                          f"{restir['shadowRays.final']:.0f} final shadow rays")
    occupied = occupied_entries(cache)
    if not 0 <= occupied <= cache["tableEntries"]:
        raise SoakFailure(f"frame {frame}: VisCache counters imply {occupied:.0f} occupied entries in a table of "
                          f"{cache['tableEntries']:.0f}")
    return occupied / cache["tableEntries"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=10000, help="frames to render (default 10000)")
    parser.add_argument("--scene", default=os.path.join(ROOT, "Scenes", "Orbit.gltf"),
                        help="glTF scene (default Scenes/Orbit.gltf, animated)")
    parser.add_argument("--size", type=int, default=64, help="frame width and height (default 64)")
    parser.add_argument("--preset", default="default", help="VisCache preset of the graph script (default 'default')")
    parser.add_argument("--report-every", type=int, default=1000, help="frames between progress lines (default 1000)")
    parser.add_argument("--warmup", type=int, default=None,
                        help="frames before the RSS baseline is taken (default: a tenth of --frames, at least 1)")
    parser.add_argument("--max-rss-growth-mib", type=float, default=32.0,
                        help="largest allowed RSS growth after the warm-up, MiB (default 32)")
    parser.add_argument("--validation", action="store_true", help="enable the Vulkan validation layer")
    args = parser.parse_args()
    if args.frames < 2 or args.size < 1 or args.report_every < 1:
        parser.error("--frames must be at least 2, --size and --report-every at least 1")
    warmup = args.warmup if args.warmup is not None else max(1, args.frames // 10)
    if not 1 <= warmup < args.frames:
        parser.error(f"--warmup must be in 1..{args.frames - 1}")
    if not os.path.isfile(args.scene):
        parser.error(f"--scene: no file '{args.scene}'")

    import falcor
    start = time.monotonic()
    m = falcor.Mogwai(width=args.size, height=args.size, validation=args.validation)
    m.load_scene(args.scene)
    m.add_graph(build_graph(args.preset))
    print(f"soak: {args.frames} frames of {os.path.basename(GRAPH_SCRIPT)} (preset {args.preset}) on "
          f"{os.path.relpath(args.scene, ROOT)} at {args.size}x{args.size}", flush=True)

    baseline_rss = None
    max_occupancy = 0.0
    last_report = time.monotonic()
    try:
        for frame in range(args.frames):
            m.render_frame()
            passes = m.stats["passes"]
            occupancy = check_frame(frame, passes, args.size * args.size)
            max_occupancy = max(max_occupancy, occupancy)
            if frame + 1 == warmup:
                baseline_rss = memory_kib()[0]
            if (frame + 1) % args.report_every == 0 or frame + 1 == args.frames:
                rss, peak = memory_kib()
                now = time.monotonic()
                frames_since = (frame % args.report_every) + 1
                print(f"frame {frame + 1:>6}: RSS {rss / 1024:7.1f} MiB  peak {peak / 1024:7.1f} MiB  "
                      f"occupancy {occupancy:.4f} ({occupied_entries(passes['VisCache']):.0f}"
                      f"/{passes['VisCache']['tableEntries']:.0f})  traced "
                      f"{passes['VisCache']['traced']:.0f}/{passes['VisCache']['traced'] + passes['VisCache']['skipped']:.0f} "
                      f"final queries  "
                      f"{(now - last_report) * 1000 / frames_since:.1f} ms/frame", flush=True)
                last_report = now
    except SoakFailure as failure:
        print(f"soak: FAILED: {failure}", file=sys.stderr)
        return 1

    rss, peak = memory_kib()
    growth_mib = (rss - baseline_rss) / 1024
    total = m.stats["passes"]["VisCache"]
    # VISCACHE_VALIDATION=1 (as ctest sets it) turns the layer on without --validation.
    validation = m.device.validation_message_count if m.device.validation_enabled else None
    print(f"soak: frames={args.frames} wall={time.monotonic() - start:.1f}s maxRSS={peak / 1024:.1f}MiB "
          f"RSSgrowthAfterWarmup={growth_mib:+.1f}MiB (warm-up {warmup} frames) maxOccupancy={max_occupancy:.4f} "
          f"tableEntries={total['tableEntries']:.0f} nonFinite=0 counterMismatches=0 "
          f"rejectedNonFinite={total['total.rejectedNonFinite']:.0f} lookups={total['total.lookups']:.0f}"
          + (f" validationMessages={validation}" if validation is not None else ""), flush=True)
    if growth_mib > args.max_rss_growth_mib:
        print(f"soak: FAILED: resident memory grew by {growth_mib:.1f} MiB after the warm-up "
              f"(limit {args.max_rss_growth_mib} MiB)", file=sys.stderr)
        return 1
    if validation:
        print(f"soak: FAILED: the validation layer reported {validation} message(s): "
              f"{m.device.validation_messages[:3]}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
