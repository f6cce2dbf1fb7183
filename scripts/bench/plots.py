"""PNG plots of a scripts/bench/run.py result (matplotlib, headless); report.py calls plot_all."""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

from summary import fit_exponent, sweep  # noqa: E402

# The comparison that matters drawn strong, the ablations thin and grey-ish.
STYLE = {"Full": ("black", "-", 2.2), "None": ("tab:red", ":", 2.0), "VisCache": ("tab:blue", "-", 2.2),
         "VisCache+sel": ("tab:cyan", "--", 2.0), "fixed_probability": ("tab:orange", "-.", 2.0),
         # the competing rules of the hard suite
         "Reuse": ("tab:green", "-", 1.6), "Reuse+discard": ("tab:olive", "-", 1.4), "NEE++": ("tab:purple", "-", 1.6),
         "VisCache+cand": ("tab:brown", "-", 1.6)}
ABLATION = ("0.6", "-", 0.9)
DPI = 110


def style(config):
    return STYLE.get(config, ABLATION)


def _short(v):
    """Tick text: 4096, 65k, 1.2M rather than 10^3-style exponents."""
    if v >= 1e6:
        return f"{v / 1e6:.3g}M"
    if v >= 1e4:
        return f"{v / 1e3:.3g}k"
    return f"{v:.0f}" if v >= 100 else f"{v:.3g}"


def _plain_log_axes(ax, xticks=None):
    """Log axes labelled with plain numbers; minor ticks labelled too when an axis spans less
    than about a decade (else it would show one label or none). xticks: label these values."""
    from matplotlib.ticker import FuncFormatter, NullFormatter
    label = FuncFormatter(lambda v, _: _short(v))
    axes = [(ax.yaxis, ax.get_ylim())]
    if xticks is not None:
        ax.set_xticks(sorted(set(xticks)))
        ax.xaxis.set_major_formatter(label)
        ax.xaxis.set_minor_formatter(NullFormatter())
    else:
        axes.append((ax.xaxis, ax.get_xlim()))
    for axis, (lo, hi) in axes:
        axis.set_major_formatter(label)
        span = hi / lo if lo > 0 else float("inf")
        digits = "123456789" if span < 3 else "2357" if span < 15 else ""
        axis.set_minor_formatter(FuncFormatter(lambda v, _, d=digits: _short(v) if f"{v:.1e}"[0] in d else "")
                                 if digits else NullFormatter())


def _grid(n):
    cols = 2 if n > 1 else 1
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6.4 * cols, 4.4 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def _legend(fig, axes):
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="lower center", ncol=min(6, len(labels)), fontsize=9, frameon=False)


def _save(fig, path, bottom=0.14):
    fig.tight_layout(rect=(0, bottom, 1, 1))
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def relmse_curves(res, path, x_kind):
    """relMSE after n frames against the time (x_kind 'time') or shadow rays per pixel ('rays')
    those n frames cost; an animated scene has one point per configuration (its last frame)."""
    scenes = res.settings["scenes"]
    fig, axes = _grid(len(scenes))
    for ax, scene in zip(axes, scenes):
        for config in res.config_names:
            if not res.has(scene, config):
                continue
            per_frame = res.ms(scene, config) / 1000.0 if x_kind == "time" else res.rays(scene, config)
            curve = res.rel_curve(scene, config)
            if scene in res.animated:
                curve = {res.frames: curve[res.frames]}
            color, line, width = style(config)
            xs = [n * per_frame for n in curve]
            main = config in STYLE
            ax.plot(xs, list(curve.values()), color=color, linestyle=line, linewidth=width, zorder=3 if main else 1,
                    marker="o" if len(xs) == 1 else None, label=config if main else "ablation presets")
        ax.set_xscale("log")
        ax.set_yscale("log")
        _plain_log_axes(ax)
        ax.grid(True, which="both", alpha=0.3)
        ax.set_title(scene + (" (animated: last frame only)" if scene in res.animated else ""))
        ax.set_xlabel("accumulated render time (s)" if x_kind == "time" else "accumulated shadow rays per pixel")
        ax.set_ylabel("relMSE vs reference")
    _legend(fig, axes)
    return _save(fig, path, bottom=0.08 if len(scenes) > 2 else 0.14)


def ray_savings(res, path):
    """Shadow-ray savings against Full per scene, total and final-shading rays."""
    scenes = res.settings["scenes"]
    configs = [c for c in ("VisCache", "VisCache+sel", "fixed_probability") if c in res.config_names]
    fig, ax = plt.subplots(figsize=(8.5, 4.6))
    width = 0.8 / (2 * len(configs))
    for i, config in enumerate(configs):
        for j, stage in enumerate(("", "final")):
            values = [100.0 * (1.0 - res.rays(s, config, stage) / res.rays(s, "Full", stage)) for s in scenes]
            xs = [k + (2 * i + j - len(configs) + 0.5) * width for k in range(len(scenes))]
            color = style(config)[0]
            bars = ax.bar(xs, values, width, color=color, alpha=1.0 if stage else 0.55,
                          label=f"{config}: {'final shading rays' if stage else 'all shadow rays'}")
            ax.bar_label(bars, fmt="%.0f", fontsize=7, padding=1)
    ax.set_xticks(range(len(scenes)), scenes)
    ax.set_ylabel("shadow rays saved vs Full (%)")
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_ylim(min(0, ax.get_ylim()[0]), 105)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=len(configs), frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def ablations(res, path):
    """Every configuration's equal-time relMSE ratio against Full, per scene (below 1: better
    than Full for the same render time), and its shadow rays per pixel relative to Full."""
    import numpy as np
    scenes = res.settings["scenes"]
    configs = [c for c in res.config_names if c != "Full"]
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 0.42 * len(configs) * len(scenes) / 2 + 2.2), sharey=True)
    height = 0.8 / len(scenes)
    colors = plt.get_cmap("tab10")
    for ax, metric, label in [(axes[0], "time", "equal-time relMSE ratio vs Full (log; < 1 is better)"),
                              (axes[1], "rays", "shadow rays per pixel / Full's")]:
        for j, scene in enumerate(scenes):
            values = [res.equal_time_ratio(scene, c) if metric == "time" else res.rays(scene, c) / res.rays(scene, "Full")
                      for c in configs]
            ys = np.arange(len(configs)) + (j - (len(scenes) - 1) / 2) * height
            # relMSE bars start at 1 (parity with Full), so their direction says better or worse.
            base = 1.0 if metric == "time" else 0.0
            ax.barh(ys, [v - base for v in values], height, left=base, color=colors(j), label=scene)
        ax.axvline(1.0, color="black", linewidth=1)
        ax.set_xlabel(label)
        ax.grid(True, axis="x", alpha=0.3)
    axes[0].set_xscale("log")
    _plain_log_axes(axes[0])
    axes[0].set_yticks(range(len(configs)), configs)
    axes[0].invert_yaxis()
    axes[1].set_xlim(0.0, 1.1)
    fig.legend(*axes[1].get_legend_handles_labels(), loc="upper center", ncol=len(scenes), fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _display(rgb):
    """Radiance to display: clamp to [0, 1] and gamma 2.2 (exposure 0, the graphs' ToneMapper setting)."""
    import numpy as np
    return np.clip(np.nan_to_num(rgb), 0.0, 1.0) ** (1.0 / 2.2)


def image_grid(res, path, read_rgb, root):
    """Per scene: reference, Full, VisCache, None after the same render time (an animated scene:
    the same frames), a centre crop (half the width and height, nearest-neighbour pixels)."""
    grid = res.data["grid"]
    scenes = [s for s in res.settings["scenes"] if any(g["scene"] == s for g in grid)]
    columns = ["reference", "Full", "VisCache", "None"]
    fig, axes = plt.subplots(len(scenes), len(columns), figsize=(2.9 * len(columns), 3.2 * len(scenes)), squeeze=False)
    for row, scene in enumerate(scenes):
        entries = {g["config"]: g for g in grid if g["scene"] == scene}
        any_entry = next(iter(entries.values()))
        images = {"reference": (read_rgb(os.path.join(root, any_entry["reference"])), "reference")}
        for config, g in entries.items():
            images[config] = (read_rgb(os.path.join(root, g["image"])),
                              f"{config}: {g['frames']} frame{'s' if g['frames'] != 1 else ''}\nrelMSE {g['relMSE']:.3f}")
        for col, name in enumerate(columns):
            ax = axes[row][col]
            ax.set_xticks([])
            ax.set_yticks([])
            if name not in images:
                ax.set_visible(False)
                continue
            rgb, caption = images[name]
            h, w, _ = rgb.shape
            crop = rgb[h // 4:h - h // 4, w // 4:w - w // 4]
            ax.imshow(_display(crop), interpolation="nearest")
            ax.set_title(caption, fontsize=9)
            if col == 0:
                budget = (f"{any_entry['budgetMs'] / 1000.0:.2f} s budget" if any_entry.get("equalTime", True)
                          else "equal frames (animated)")
                ax.set_ylabel(f"{scene}\n{budget}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


SWEEPS = [("pixels", "pixels (width × height)"), ("lights", "lights (Pillars variants)"),
          ("triangles", "triangles (City variants)")]


def scaling(res, path):
    """ms/frame against pixels, lights and triangles with fitted exponents, and cache memory
    against pixels."""
    data = res.data
    present = [(s, label) for s, label in SWEEPS if any(r["sweep"] == s for r in data["scaling"])]
    fig, axes = _grid(len(present) + 1)
    configs = list(dict.fromkeys(r["config"] for r in data["scaling"] if r["sweep"] != "capacity"))
    for ax, (name, label) in zip(axes, present):
        for config in configs:
            points = sweep(data, name, config, "frameMs")
            if not points:
                continue
            xs, ys = zip(*points)
            k = fit_exponent(xs, ys)
            color, line, width = style(config)
            ax.plot(xs, ys, color=color, linestyle=line, linewidth=width, marker="o",
                    label=f"{config}: ms ∝ {name}^{k:.2f}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        _plain_log_axes(ax, [p[0] for c in configs for p in sweep(data, name, c, "frameMs")])
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel(label)
        ax.set_ylabel("host ms per frame")
        ax.legend(fontsize=8)
    ax = axes[-1]
    points = sweep(data, "pixels", "VisCache", "vc.tableBytes")
    if points:
        xs, ys = zip(*points)
        ax.plot(xs, [y / 2 ** 20 for y in ys], color=style("VisCache")[0], marker="o",
                label=f"VisCache table: bytes ∝ pixels^{fit_exponent(xs, ys):.2f}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        _plain_log_axes(ax, xs)
        ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_xlabel("pixels (width × height)")
    ax.set_ylabel("cache memory (MiB)")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def capacity(res, path):
    """Occupancy, probe length and traced rays against the table's capacity."""
    data = res.data
    occupancy = sweep(data, "capacity", "VisCache", "vc.occupancy")
    probes = sweep(data, "capacity", "VisCache", "vc.probeSlotsPerLookup")
    rays = sweep(data, "capacity", "VisCache", "shadowRaysPerPixel")
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.9))
    for ax, points, label, fmt in [(axes[0], occupancy, "occupancy (live entries / capacity)", "%"),
                                   (axes[1], probes, "bucket slots probed per lookup", ""),
                                   (axes[2], rays, "shadow rays per pixel", "")]:
        ax.set_xscale("log", base=2)
        if points:
            xs, ys = zip(*points)
            ax.plot(xs, [100 * y for y in ys] if fmt else ys, color=style("VisCache")[0], marker="o")
            _plain_log_axes(ax, xs)
            ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())  # a linear axis
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel("table capacity (entries, 8 bytes each)")
        ax.set_ylabel(label + (" (%)" if fmt else ""))
    fig.suptitle(f"VisCache table size, Pillars {res.settings['width']}×{res.settings['height']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_all(res, directory, read_rgb, root):
    """Writes every plot the data allows; returns {name: path}."""
    os.makedirs(directory, exist_ok=True)
    out = {
        "relmse_vs_time": relmse_curves(res, os.path.join(directory, "relmse_vs_time.png"), "time"),
        "relmse_vs_rays": relmse_curves(res, os.path.join(directory, "relmse_vs_rays.png"), "rays"),
        "ray_savings": ray_savings(res, os.path.join(directory, "ray_savings.png")),
        "ablations": ablations(res, os.path.join(directory, "ablations.png")),
    }
    if res.data["grid"]:
        out["image_grid"] = image_grid(res, os.path.join(directory, "image_grid.png"), read_rgb, root)
    if res.data["scaling"]:
        out["scaling"] = scaling(res, os.path.join(directory, "scaling.png"))
        if any(r["sweep"] == "capacity" for r in res.data["scaling"]):
            out["capacity"] = capacity(res, os.path.join(directory, "capacity.png"))
    return out


def hard_tradeoff(scenes, measures, biased, path):
    """Speed against error on the hard scenes: per scene, each configuration's ms/frame ratio
    against unbiased Full (x) and its equal-frame relMSE ratio (y), both with their 95 %
    intervals; a configuration whose bias the section detects is drawn hollow. Lower left of
    (1, 1) is faster and no noisier than Full; the equal-time ratio combines the two."""
    cols = min(2, len(scenes))
    rows = math.ceil(len(scenes) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.2 * rows), squeeze=False)
    for ax, scene in zip(axes.flat, scenes):
        for m in measures[scene]:
            if m["msRatio"] is None or m["equalFrame"] is None:
                continue
            (x, x_lo, x_hi), (y, y_lo, y_hi) = m["msRatio"][:3], m["equalFrame"][:3]
            color, _, width = style(m["config"])
            hollow = (scene, m["config"]) in biased
            ax.errorbar([x], [y], xerr=[[x - x_lo], [x_hi - x]], yerr=[[y - y_lo], [y_hi - y]], fmt="o",
                        color=color, mfc="white" if hollow else color, ms=6, lw=min(width, 1.4), capsize=2)
            ax.annotate(m["config"], (x, y), textcoords="offset points", xytext=(4, 3), fontsize=7)
        ax.plot([1.0], [1.0], marker="s", color="black", ms=6)
        ax.annotate("Full", (1.0, 1.0), textcoords="offset points", xytext=(4, -9), fontsize=7)
        ax.axhline(1.0, color="0.7", lw=0.8, ls="--")
        ax.axvline(1.0, color="0.7", lw=0.8, ls="--")
        ax.set_yscale("log")
        ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator([0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 0.85, 1.0, 1.2, 1.5, 2, 3, 5]))
        ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%.2g"))
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title(scene, fontsize=10)
        ax.set_xlabel("ms/frame ÷ unbiased Full")
        ax.set_ylabel("equal-frame relMSE ÷ unbiased Full")
        ax.grid(True, which="major", alpha=0.3)
    for ax in list(axes.flat)[len(scenes):]:
        ax.axis("off")
    fig.suptitle("Hard scenes: speed against error (hollow: bias detected)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path
