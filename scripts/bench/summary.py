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
        # The relMSE a reference's own noise adds (runs with half references measure it): every
        # relMSE below has it subtracted unless a caller passes its own floor.
        self.floors = {scene: float(ref.get("relMSEFloor", 0.0)) for scene, ref in data.get("references", {}).items()}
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

    def rows(self, scene, config, seed=None):
        rows = self._rows.get((scene, config), [])
        return rows if seed is None else [r for r in rows if r["seed"] == seed]

    def seeds(self, scene, config):
        return sorted({r["seed"] for r in self.rows(scene, config)})

    def has(self, scene, config):
        return (scene, config) in self._rows

    def mean(self, scene, config, key, timed=False, seed=None):
        rows = self.rows(scene, config, seed)
        if timed:
            rows = [r for r in rows if r["frame"] >= self.time_from]
        return fmean(r[key] for r in rows)

    def ms(self, scene, config, seed=None):
        return self.mean(scene, config, "frameMs", timed=True, seed=seed)

    def rays(self, scene, config, stage=""):
        return self.mean(scene, config, f"shadowRays{'.' + stage if stage else ''}PerPixel")

    def rel_curve(self, scene, config, seed=None, floor=None):
        """relMSE after n frames, mean over seeds (or of one seed): {n: value}; `floor`, the
        reference's own contribution (stats.reference_noise_floor; default: the run's measured
        floor of the scene, 0 without half references), is subtracted."""
        if floor is None:
            floor = self.floors.get(scene, 0.0)
        by_frame = {}
        for r in self.rows(scene, config, seed):
            by_frame.setdefault(r["frame"], []).append(float(r["relMSE"]))
        return {n: statistics.fmean(v) - floor for n, v in sorted(by_frame.items())}

    def rel_at(self, scene, config, n, seed=None, floor=None):
        """relMSE after a fractional n frames: log-log interpolation between the frames around
        it (nan where the floor-corrected relMSE is not positive: no log to interpolate)."""
        curve = self.rel_curve(scene, config, seed, floor)
        n = min(max(n, 1.0), float(self.frames))
        lo, hi = int(math.floor(n)), int(math.ceil(n))
        if lo == hi:
            return curve[lo]
        if curve[lo] <= 0.0 or curve[hi] <= 0.0:
            return float("nan")
        t = (math.log(n) - math.log(lo)) / (math.log(hi) - math.log(lo))
        return math.exp((1 - t) * math.log(curve[lo]) + t * math.log(curve[hi]))

    def equal_frame_ratio(self, scene, config, base="Full"):
        return self.rel_curve(scene, config)[self.frames] / self.rel_curve(scene, base)[self.frames]

    def equal_time_ratio(self, scene, config, base="Full", seed=None, floor=None):
        """relMSE(config) / relMSE(base) after the same rendering time: the time the faster one
        takes for all measured frames; the slower one's relMSE is read at the fraction of its
        frames that fit (interpolated). For an animated scene only the last frame has its own
        reference, so there the slower one's relMSE is extrapolated as 1/frames (unbiased
        estimators; the ratio is then relMSE ratio x ms ratio)."""
        ms_c, ms_b = self.ms(scene, config, seed), self.ms(scene, base, seed)
        rel_c = self.rel_curve(scene, config, seed, floor)[self.frames]
        rel_b = self.rel_curve(scene, base, seed, floor)[self.frames]
        if scene in self.animated:
            return rel_c / rel_b * ms_c / ms_b
        if ms_c <= ms_b:
            return rel_c / self.rel_at(scene, base, self.frames * ms_c / ms_b, seed, floor)
        return self.rel_at(scene, config, self.frames * ms_b / ms_c, seed, floor) / rel_b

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

    def bias_p_value(self, scene, config, base="Full"):
        """Two-sided t test of the paired difference config − base over tiles × seeds."""
        import stats
        d, ci, n = self.bias(scene, config, base)
        if not math.isfinite(ci):
            return float("nan")
        se = ci / Z95
        return 1.0 if d == 0.0 else (0.0 if se == 0.0 else stats.t_two_sided_p(d / se, n - 1))

    def holm_rejections(self, base="Full"):
        """{(scene, config): rejected} for every bias test against base in this mode, Holm-
        corrected over all of them at 5 % (a report with 40 tests would otherwise flag two by
        chance)."""
        if getattr(self, "_holm", None) is None:
            import stats
            keys = sorted({k for k in self._tiles if k[1] != base and (k[0], base) in self._tiles})
            p = [self.bias_p_value(scene, config, base) for scene, config in keys]
            tested = [(k, v) for k, v in zip(keys, p) if math.isfinite(v)]
            rejected, _ = stats.holm([v for _, v in tested]) if tested else ([], [])
            self._holm = {k: r for (k, _), r in zip(tested, rejected)}
        return self._holm

    def bias_verdict(self, scene, config, base="Full"):
        d, ci, _ = self.bias(scene, config, base)
        if not math.isfinite(ci) or (scene, config) not in self.holm_rejections(base):
            return "n/a"
        if not self.holm_rejections(base)[(scene, config)]:
            return "no added bias detected"
        return ("darker" if d < 0 else "brighter") + " than Full"


def fit_exponent(xs, ys):
    """Least-squares slope of log y against log x: y ∝ x^slope."""
    points = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(points) < 2:
        return float("nan")
    mx = statistics.fmean(p[0] for p in points)
    my = statistics.fmean(p[1] for p in points)
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx if sxx else float("nan")


def sweep_repeats(data, name, config, key):
    """{x: [value of each repeat, in repeat order]} of one scaling sweep and configuration (a
    run from before repeats has one row per point: repeat 0)."""
    out = {}
    for r in sorted((r for r in data["scaling"] if r["sweep"] == name and r["config"] == config),
                    key=lambda r: (r["x"], r.get("repeat", 0))):
        if r[key] != "":
            out.setdefault(r["x"], []).append(float(r[key]))
    return out


def sweep(data, name, config, key):
    """(x, mean over repeats) of one scaling sweep and configuration, in x order."""
    return [(x, statistics.fmean(values)) for x, values in sorted(sweep_repeats(data, name, config, key).items())]


def sweep_ratio(data, name, config, base, key="frameMs"):
    """{x: (ratio, low, high)}: config / base per point, the geometric mean of the paired
    repeats' ratios and its 95 % interval (nan bounds with a single repeat)."""
    import stats
    a, b = sweep_repeats(data, name, config, key), sweep_repeats(data, name, base, key)
    out = {}
    for x in sorted(set(a) & set(b)):
        if len(a[x]) >= 2 and len(a[x]) == len(b[x]):
            out[x] = stats.ratio_interval(a[x], b[x])
        else:
            out[x] = (statistics.fmean(a[x]) / statistics.fmean(b[x]), float("nan"), float("nan"))
    return out
