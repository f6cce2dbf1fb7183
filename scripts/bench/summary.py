"""The numbers docs/RESULTS.md and its plots show, computed from scripts/bench/run.py's rows (one
definition, so a table and a plot of the same quantity cannot disagree).

Rules: ms means skip each run's first measured frame (it follows the restart's scene load,
which rebuilds pipelines) and average the rest over seeds; ray counts average every measured
frame; relMSE after n frames is the mean over seeds of the rows with frame = n. A Results holds
one ReSTIR mode of a run, so every ratio pairs configurations of the same scene and mode.
"""
import math
import statistics

Z95 = 1.96


def fmean(values):
    values = [float(v) for v in values if v != "" and v is not None]
    return statistics.fmean(values) if values else float("nan")


def run_modes(data):
    """The ReSTIR modes a run measured (a run without the mode column measured Spatiotemporal)."""
    return data["settings"].get("modes", ["Spatiotemporal"])


class Results:
    def __init__(self, data, mode=None):
        self.data = data
        self.settings = data["settings"]
        self.mode = mode or run_modes(data)[0]
        self.frames = self.settings["frames"]
        self.time_from = 2 if self.frames > 1 else 1
        self.animated = set(self.settings.get("animatedScenes", []))
        self.config_names = [c["name"] for c in self.settings["configs"]]
        self._rows = {}
        for r in data["frames"]:
            if r.get("mode", self.mode) != self.mode:
                continue
            self._rows.setdefault((r["scene"], r["config"]), []).append(r)
        self._tiles = {}
        for t in data["tiles"]:
            if t.get("mode", self.mode) != self.mode:
                continue
            self._tiles.setdefault((t["scene"], t["config"]), {})[(t["seed"], t["tile"])] = float(t["biasRel"])

    def rows(self, scene, config):
        return self._rows.get((scene, config), [])

    def has(self, scene, config):
        return (scene, config) in self._rows

    def mean(self, scene, config, key, timed=False):
        rows = self.rows(scene, config)
        if timed:
            rows = [r for r in rows if r["frame"] >= self.time_from]
        return fmean(r[key] for r in rows)

    def ms(self, scene, config):
        return self.mean(scene, config, "frameMs", timed=True)

    def rays(self, scene, config, stage=""):
        return self.mean(scene, config, f"shadowRays{'.' + stage if stage else ''}PerPixel")

    def rel_curve(self, scene, config):
        """relMSE after n frames, mean over seeds: {n: value}."""
        by_frame = {}
        for r in self.rows(scene, config):
            by_frame.setdefault(r["frame"], []).append(float(r["relMSE"]))
        return {n: statistics.fmean(v) for n, v in sorted(by_frame.items())}

    def rel_at(self, scene, config, n):
        """relMSE after a fractional n frames: log-log interpolation between the frames around it."""
        curve = self.rel_curve(scene, config)
        n = min(max(n, 1.0), float(self.frames))
        lo, hi = int(math.floor(n)), int(math.ceil(n))
        if lo == hi:
            return curve[lo]
        t = (math.log(n) - math.log(lo)) / (math.log(hi) - math.log(lo))
        return math.exp((1 - t) * math.log(curve[lo]) + t * math.log(curve[hi]))

    def equal_frame_ratio(self, scene, config, base="Full"):
        return self.rel_curve(scene, config)[self.frames] / self.rel_curve(scene, base)[self.frames]

    def equal_time_ratio(self, scene, config, base="Full"):
        """relMSE(config) / relMSE(base) after the same rendering time: the time the faster one
        takes for all measured frames; the slower one's relMSE is read at the fraction of its
        frames that fit (interpolated). For an animated scene only the last frame has its own
        reference, so there the slower one's relMSE is extrapolated as 1/frames (unbiased
        estimators; the ratio is then relMSE ratio x ms ratio)."""
        ms_c, ms_b = self.ms(scene, config), self.ms(scene, base)
        rel_c, rel_b = self.rel_curve(scene, config)[self.frames], self.rel_curve(scene, base)[self.frames]
        if scene in self.animated:
            return rel_c / rel_b * ms_c / ms_b
        if ms_c <= ms_b:
            return rel_c / self.rel_at(scene, base, self.frames * ms_c / ms_b)
        return self.rel_at(scene, config, self.frames * ms_b / ms_c) / rel_b

    def bias(self, scene, config, base=None):
        """Mean signed relative error of the image mean over tiles and seeds, with its 95 %
        interval; with base, of the paired difference config − base (same seed and tile: the
        reference's own error cancels). Returns (mean, half-width, samples)."""
        tiles = self._tiles.get((scene, config), {})
        if base:
            other = self._tiles.get((scene, base), {})
            values = [v - other[k] for k, v in tiles.items() if k in other]
        else:
            values = list(tiles.values())
        if len(values) < 2:
            return float("nan"), float("nan"), len(values)
        return statistics.fmean(values), Z95 * statistics.stdev(values) / math.sqrt(len(values)), len(values)

    def bias_verdict(self, scene, config, base="Full"):
        d, ci, _ = self.bias(scene, config, base)
        if not math.isfinite(ci):
            return "n/a"
        return "no added bias detected" if abs(d) <= ci else ("darker" if d < 0 else "brighter") + " than Full"


def fit_exponent(xs, ys):
    """Least-squares slope of log y against log x: y ∝ x^slope."""
    points = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(points) < 2:
        return float("nan")
    mx = statistics.fmean(p[0] for p in points)
    my = statistics.fmean(p[1] for p in points)
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx if sxx else float("nan")


def sweep(data, name, config, key):
    """(x, value) of one scaling sweep and configuration, in x order."""
    rows = sorted((r for r in data["scaling"] if r["sweep"] == name and r["config"] == config), key=lambda r: r["x"])
    return [(r["x"], float(r[key])) for r in rows if r[key] != ""]
