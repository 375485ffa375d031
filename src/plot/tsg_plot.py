#!/usr/bin/python3
"""The figures of Tensegrity's mechanics lab, drawn with matplotlib from the jobs' JSON.

    tsg_plot.py KIND INPUT.json OUTPUT.png|OUTPUT.svg [--parameter NAME]

KIND is one of PLOTS (bend, creep, sweep, stability, fit, thermal_dt, profiles); each is one
function here that takes the job's JSON document (src/lab/lab_jobs.cpp, or the report's and
`tsg thermal`'s own) and returns a matplotlib Figure. `tsg ... --plot FILE` and
`tsg report validation` run this script (src/app/plot.h); it can also be run by hand on a
document written with --json.

Conventions, the same in every plot:
- SI on the bottom and left axes (nm, um, ms, N m^2, N/m), the simulation units (particle
  diameters, cycles, EI_sim) on the top and right ones, when the job's units give SI
  ("unit_scales": lengths when real_length, times when real_time, rigidities and stiffnesses
  when both);
- measured data as markers above (zorder DATA_Z), fits and equations as lines beneath (FIT_Z);
  a residual panel where the difference is too small to see in the main one;
- power laws on log-log axes with the fitted line and its exponent in the legend;
- integer parameters on integer ticks;
- colours from Okabe and Ito's colour-blind-safe palette, a distinct one per series.
"""

import json
import math
import os
import sys

NO_MATPLOTLIB = 4  # exit status when matplotlib is missing (src/app/plot.cpp knows it)

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.legend_handler import HandlerTuple
    from matplotlib.ticker import (FuncFormatter, LogLocator, MaxNLocator, NullFormatter,
                                   NullLocator)
except ImportError as e:  # a python without matplotlib: tsg names the package for status 4
    sys.stderr.write(f"tsg_plot: {e}: install Debian's package python3-matplotlib\n")
    sys.exit(NO_MATPLOTLIB)

# Okabe & Ito's (2008) colour-blind-safe palette, black first, with a brown in place of its yellow
# (too pale on white).
COLOURS = ["#000000", "#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9",
           "#8C564B"]
MARKERS = ["o", "s", "^", "v", "D", "P", "X", "*"]
DATA_Z, FIT_Z = 3, 2
INTEGER_PARAMETERS = {"n_sections", "section_length", "bridge"}
# The swept parameters in the study's order (measure/sweep.h: object_parameters; a test checks it).
PARAMETERS = ["k_pp", "k_aa", "k_ap", "anchor_distance", "n_sections", "section_length",
              "bridge"]
# The simulation unit of each swept parameter and its SI kind.
PARAMETER_UNITS = {"k_pp": "stiffness", "k_aa": "stiffness", "k_ap": "stiffness",
                   "anchor_distance": "length"}


class Scales:
    """SI beside the simulation units, from a document's "units" and "unit_scales"."""

    def __init__(self, doc):
        s = doc.get("unit_scales") or {}
        self.name = doc.get("units", "simulation")
        self.diameter_m = s.get("diameter_m", 1.0)
        self.mass_kg = s.get("mass_kg", 1.0)
        self.cycle_s = s.get("cycle_s", 1.0)
        self.length = bool(s.get("real_length", False))
        self.time = bool(s.get("real_time", False))

    def factor(self, kind):
        """SI per simulation unit of a kind, or None where these units give no SI."""
        if kind == "length":
            return self.diameter_m if self.length else None
        if kind == "time":
            return self.cycle_s if self.time else None
        if not (self.length and self.time):
            return None
        m, d, t = self.mass_kg, self.diameter_m, self.cycle_s
        return {"rigidity": m * d ** 3 / t ** 2, "stiffness": m / t ** 2,
                "force": m * d / t ** 2}[kind]


SI_UNIT = {"length": "m", "time": "s", "rigidity": "N m²", "stiffness": "N/m", "force": "N"}
PREFIXES = [(1e-12, "p"), (1e-9, "n"), (1e-6, "µ"), (1e-3, "m"), (1.0, "")]


def si_display(kind, largest_si):
    """(scale, unit label): values in SI divided by scale read well in the unit label."""
    unit = SI_UNIT[kind]
    if kind in ("length", "time", "stiffness"):
        chosen = PREFIXES[0]
        for p in PREFIXES:
            if abs(largest_si) >= p[0]:
                chosen = p
        return chosen[0], chosen[1] + unit
    exponent = 3 * math.floor(math.log10(abs(largest_si)) / 3) if largest_si else 0
    if exponent == 0:
        return 1.0, unit
    return 10.0 ** exponent, f"10$^{{{exponent}}}$ {unit}"


class Axis:
    """One axis quantity: plotted in SI (display units) when there is SI, else simulation units.

    to_plot(values in simulation units) gives what is drawn; the other unit is on a secondary
    axis (top or right)."""

    def __init__(self, scales, kind, sim_label, quantity, largest_sim):
        self.sim_label, self.quantity = sim_label, quantity
        # simulation units in thousands or millions where they run that high (10^5 cycles)
        self.sim_scale = 10.0 ** (3 * math.floor(math.log10(largest_sim) / 3)) \
            if largest_sim >= 1e4 else 1.0
        f = scales.factor(kind) if kind else None
        self.si = f is not None and largest_sim != 0
        if self.si:
            self.scale, unit = si_display(kind, f * largest_sim)
            self.k = f / self.scale
            self.label = f"{quantity} ({unit})"
        else:
            self.k = 1.0
            self.label = f"{quantity} ({sim_label})" if sim_label else quantity

    def to_plot(self, values):
        return [v * self.k for v in values]

    def secondary(self, ax, which):
        """The simulation units on the top (which = "x") or right ("y") axis."""
        if not self.si:
            return None
        k = self.k * self.sim_scale
        functions = (lambda v: v / k, lambda v: v * k)
        sec = (ax.secondary_xaxis("top", functions=functions) if which == "x"
               else ax.secondary_yaxis("right", functions=functions))
        unit = self.sim_label
        if self.sim_scale != 1:
            unit = f"10$^{{{round(math.log10(self.sim_scale))}}}$ {unit}"
        (sec.set_xlabel if which == "x" else sec.set_ylabel)(f"{self.quantity} ({unit})",
                                                             color="0.35")
        sec.tick_params(colors="0.35")
        parent = ax.xaxis if which == "x" else ax.yaxis
        if parent.get_scale() == "log":
            # The secondary axis takes its parent's scale when first drawn, which resets its
            # ticks; take it now (matplotlib 3.6's SecondaryAxis), then make them plain.
            sec._set_scale()
            _plain_ticks(sec.xaxis if which == "x" else sec.yaxis)
        return sec


def _plain_ticks(axis, integer=False):
    """Ticks that read as plain numbers: integers only for an integer parameter, else 1, 2, 3, 5
    per decade on a log axis (never 2x10^0)."""
    if integer:
        axis.set_major_locator(MaxNLocator(integer=True))
        axis.set_minor_locator(NullLocator())
    elif axis.get_scale() in ("log", "functionlog"):
        axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 3.0, 5.0)))
        axis.set_minor_formatter(NullFormatter())
    else:
        return
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))


def _sci(value, digits=3):
    """1.12 × 10⁻²⁷ (mathtext) rather than 1.12e-27."""
    mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
    return f"{mantissa} × 10$^{{{int(exponent)}}}$"


def _legend(ax, handles, labels, **kw):
    return ax.legend(handles, labels, handler_map={tuple: HandlerTuple(ndivide=1)},
                     fontsize="small", **kw)


def _figure(residual=False, width=7.0, height=4.8):
    if residual:
        fig, (ax, res) = plt.subplots(2, 1, sharex=True, figsize=(width, height + 1.4),
                                      gridspec_kw={"height_ratios": [3, 1], "hspace": 0.08},
                                      constrained_layout=True)
        res.axhline(0, color="0.6", lw=0.8, zorder=FIT_Z)
        return fig, ax, res
    fig, ax = plt.subplots(figsize=(width, height), constrained_layout=True)
    return fig, ax, None


def bend(doc):
    """The cantilever's profile (particles) against Eq. 28 (a line), and their difference."""
    s = Scales(doc)
    x, y, beam = doc["x"], doc["y"], doc["y_eq28"]
    length = doc["length"]
    ax_x = Axis(s, "length", "diameters", "x along the filament", length)
    ax_y = Axis(s, "length", "diameters", "deflection y", max(map(abs, y)))
    fig, ax, res = _figure(residual=True)
    fit_line, = ax.plot(ax_x.to_plot(x), ax_y.to_plot(beam), color=COLOURS[1], lw=1.6,
                        zorder=FIT_Z)
    data, = ax.plot(ax_x.to_plot(x), ax_y.to_plot(y), ls="none", marker="o", ms=4,
                    mfc="none", color=COLOURS[0], zorder=DATA_Z)
    ei = f"EI_sim {doc['ei_sim']:.4g}"
    if s.factor("rigidity"):
        ei += f" = {_sci(doc['ei_si'])} N m²"
    _legend(ax, [data, fit_line], ["particles (measured)", f"Eq. 28 with the measured EI ({ei})"],
            loc="upper left")
    ax.set_ylabel(ax_y.label)
    ax.set_title(f"Cantilever profile ({doc['method']} bend), y(L) = "
                 f"{100 * doc['deflection_end'] / length:.2f} % of L")
    ax_x.secondary(ax, "x")
    ax_y.secondary(ax, "y")
    y_end = doc["deflection_end"]
    res.plot(ax_x.to_plot(x), [100 * (a - b) / y_end for a, b in zip(y, beam)], ls="none",
             marker="o", ms=3, mfc="none", color=COLOURS[0], zorder=DATA_Z)
    res.set_ylabel("y − Eq. 28\n(% of y(L))")
    res.set_xlabel(ax_x.label)
    return fig


def creep(doc):
    """Load, hold, release: the end deflection (markers) over both Kelvin-Voigt fits (a line)."""
    s = Scales(doc)
    cycle, y, fit = doc["cycle"], doc["deflection"], doc["fit"]
    ax_t = Axis(s, "time", "cycles", "time", max(cycle))
    ax_y = Axis(s, "length", "diameters", "end deflection y(L)", max(map(abs, y)))
    fig, ax, res = _figure(residual=True)
    t = ax_t.to_plot(cycle)
    fit_line, = ax.plot(t, ax_y.to_plot(fit), color=COLOURS[2], lw=1.6, zorder=FIT_Z)
    every = max(1, len(t) // 150)
    data, = ax.plot(t[::every], ax_y.to_plot(y)[::every], ls="none", marker="o", ms=3,
                    mfc="none", color=COLOURS[1], zorder=DATA_Z)
    release = ax.axvline(ax_t.to_plot([doc["release_cycle"]])[0], color="0.5", ls=":",
                         zorder=1)
    tau = lambda key: (f"{doc[key]:.0f} cycles" + (f" = {doc[key + '_s'] * 1e3:.3g} ms"
                                                    if s.time else ""))
    _legend(ax, [data, fit_line, release], ["simulation", "Kelvin–Voigt fits", "release"],
            loc="upper right")
    ax.set_ylabel(ax_y.label)
    ax.set_title("Creep and recovery of the end deflection\n"
                 f"load τ = {tau('tau_load')} (R² {doc['r2_load']:.4f}), "
                 f"recovery τ = {tau('tau_recovery')} (R² {doc['r2_recovery']:.4f})",
                 fontsize="medium")
    ax_t.secondary(ax, "x")
    ax_y.secondary(ax, "y")
    res.plot(t[::every], [ax_y.k * (a - b) for a, b in zip(y, fit)][::every], ls="none",
             marker="o", ms=2, mfc="none", color=COLOURS[1], zorder=DATA_Z)
    res.axvline(ax_t.to_plot([doc["release_cycle"]])[0], color="0.5", ls=":", zorder=1)
    res.set_ylabel("simulation − fit\n(" + ax_y.label.split("(")[-1])
    res.set_xlabel(ax_t.label)
    return fig


def _series_style(series):
    """A colour, marker and marker size per series, fixed by which parameter it modified
    (defaults: black), so that a series keeps its look in every panel of the study. The
    markers are hollow and shrink along the list, so that series that coincide (k_pp changes
    nothing) show as nested markers instead of hiding each other."""
    modified = series["modified"]
    k = 0 if not modified else 1 + PARAMETERS.index(modified.split("=")[0])
    return k, COLOURS[k], MARKERS[k], 9.0 - 0.6 * k


def _offset(b, xs):
    """ + 0.0528, − 0.3, or nothing when the offset is negligible against the range."""
    if abs(b) < 1e-6 * max(abs(v) for v in xs):
        return ""
    return f" {'−' if b < 0 else '+'} {abs(b):.3g}"


def _trend_label(x):
    """What a series shows, for its legend entry."""
    trend = x["trend"]
    if trend == "power":
        return f"EI ∝ x$^{{{x['power']['exponent']:.2f}}}$ (R² {x['power']['r2']:.4f})"
    if trend == "linear":
        return f"EI ∝ x{_offset(x['linear']['offset'], x['x'])} (R² {x['linear']['r2']:.4f})"
    if trend == "no effect":
        return f"no effect (spread {100 * x['spread']:.2g} %)"
    return "no linear or power trend"


def sweep_panel(ax, doc, parameter):
    """EI against one parameter: every series of the study that varied it, each with the
    trend it shows (fits beneath the points). Returns the legend's handles, names and labels."""
    s = Scales(doc)
    threshold = doc.get("no_effect_spread", 0.01)
    series = [x for x in doc["series"] if x["parameter"] == parameter]
    if not series:
        raise SystemExit(f"tsg_plot: the sweep has no series for '{parameter}'")
    series.sort(key=lambda x: _series_style(x)[0])
    defaults = next((x for x in series if not x["modified"]), series[0])
    integer = parameter in INTEGER_PARAMETERS
    sim_unit = "" if integer else ("diameters" if parameter == "anchor_distance"
                                   else "simulation units")
    ax_x = Axis(s, PARAMETER_UNITS.get(parameter), sim_unit, parameter,
                max(max(x["x"]) for x in series))
    ax_y = Axis(s, "rigidity", "EI_sim", "EI", max(max(x["ei_sim"]) for x in series))
    handles, names, labels = [], [], []
    for x in series:
        k, colour, marker, size = _series_style(x)
        px, py = ax_x.to_plot(x["x"]), ax_y.to_plot(x["ei_sim"])
        trend = x["trend"]
        line = None
        if trend == "power":
            c, e = x["power"]["coefficient"], x["power"]["exponent"]
            line, = ax.plot(px, [ax_y.k * c * v ** e for v in x["x"]], color=colour, lw=1.2,
                            zorder=FIT_Z)
        elif trend == "linear":
            a, b = x["linear"]["slope"], x["linear"]["offset"]
            line, = ax.plot(px, [ax_y.k * a * (v + b) for v in x["x"]], color=colour, lw=1.2,
                            zorder=FIT_Z)
        elif trend != "no effect":  # no trend claimed: the points joined, faintly
            line, = ax.plot(px, py, color=colour, lw=0.8, ls="--", alpha=0.6, zorder=FIT_Z)
        points, = ax.plot(px, py, ls="none", marker=marker, ms=size, color=colour, mfc="none",
                          mew=1.2, zorder=DATA_Z + 0.01 * k)
        handles.append((line, points) if line is not None else points)
        names.append(x["modified"] or "defaults")
        labels.append(f"{names[-1]}: {_trend_label(x)}")
    if defaults["trend"] == "power":
        ax.set_xscale("log")
        ax.set_yscale("log")
    _plain_ticks(ax.xaxis, integer=integer)
    _plain_ticks(ax.yaxis)
    if all(x["trend"] == "no effect" for x in series):
        worst = max(x["spread"] for x in series)
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.25 * (hi - lo))  # room for the note above the points
        ax.text(0.5, 0.97, f"no effect: EI changes by at most {100 * worst:.2g} % "
                f"(below {100 * threshold:.0f} %) over this range", transform=ax.transAxes,
                ha="center", va="top", fontsize="small",
                bbox={"boxstyle": "round", "fc": "white", "ec": "0.6"}, zorder=5)
    ax.set_xlabel(ax_x.label)
    ax.set_ylabel(ax_y.label)
    ax_x.secondary(ax, "x")
    ax_y.secondary(ax, "y")
    return handles, names, labels


def sweep(doc, parameter=None):
    """The parameter study: one parameter's panel with every series' trend in the legend, or
    all of them with one legend of the series and the trend at the defaults in each title."""
    if parameter:
        fig, ax, _ = _figure(width=10.5, height=5.2)
        handles, _, labels = sweep_panel(ax, doc, parameter)
        _legend(ax, handles, labels, loc="upper left", bbox_to_anchor=(1.13, 1.0))
        ax.set_title(f"EI against {parameter} (static solve)")
        return fig
    names = [p for p in PARAMETERS if any(x["parameter"] == p for x in doc["series"])]
    columns = 2
    rows = (len(names) + 1 + columns - 1) // columns  # a cell for the legend
    fig, axes = plt.subplots(rows, columns, figsize=(13, 4.3 * rows), constrained_layout=True)
    legend = {}
    for ax, name in zip(axes.flat, names):
        handles, series_names, _ = sweep_panel(ax, doc, name)
        for h, n in zip(handles, series_names):
            legend.setdefault(n, h[-1] if isinstance(h, tuple) else h)
        defaults = next(x for x in doc["series"] if x["parameter"] == name and not x["modified"])
        ax.set_title(f"{name}: {_trend_label(defaults)} at the defaults", fontsize="medium")
    spare = list(axes.flat)[len(names):]
    for ax in spare:
        ax.set_axis_off()
    order = sorted(legend, key=lambda n: 0 if n == "defaults"
                   else 1 + PARAMETERS.index(n.split("=")[0]))
    spare[0].legend([legend[n] for n in order], order, loc="center", title="series",
                    fontsize="medium")
    fig.suptitle("Parameter study (static solve; the thesis's Fig. 24): markers measured, "
                 "lines the trend fitted")
    return fig


STABILITY_STYLE = {"stable": (COLOURS[3], "o"), "vibrating": (COLOURS[2], "^"),
                   "break": (COLOURS[4], "X")}


def stability(doc):
    """The stability map: each run's class (markers) and the predicted limit (a line)."""
    s = Scales(doc)
    kaa, kap, cells = doc["k_aa"], doc["k_ap"], doc["cells"]
    ax_a = Axis(s, "stiffness", "simulation units", "k_aa", max(kaa))
    ax_p = Axis(s, "stiffness", "simulation units", "k_ap", max(kap))
    fig, ax, _ = _figure(width=7.0, height=5.6)
    ratio = [[0.0] * len(kaa) for _ in kap]
    for c in cells:
        ratio[kap.index(c["k_ap"])][kaa.index(c["k_aa"])] = c["stiffest_mode"] / c["limit"]
    handles, labels = [], []
    flat = [r for row in ratio for r in row]
    if len(kaa) > 1 and len(kap) > 1 and min(flat) < 1 < max(flat):
        ax.contour(ax_a.to_plot(kaa), ax_p.to_plot(kap), ratio, levels=[1.0], colors=[COLOURS[1]],
                   linewidths=1.6, zorder=FIT_Z)
        handles.append(plt.Line2D([], [], color=COLOURS[1], lw=1.6))
        labels.append("predicted limit: stiffest mode = 2 (2 − d) / (1 − d)")
    for name in STABILITY_STYLE:
        chosen = [c for c in cells if c["observed"] == name]
        if not chosen:
            continue
        colour, marker = STABILITY_STYLE[name]
        h = ax.scatter(ax_a.to_plot([c["k_aa"] for c in chosen]),
                       ax_p.to_plot([c["k_ap"] for c in chosen]), marker=marker, s=70,
                       color=colour, edgecolors="white", linewidths=0.6, zorder=DATA_Z)
        handles.append(h)
        labels.append(f"observed {name}")
    wrong = [c for c in cells if c["disagrees"]]
    if wrong:
        h = ax.scatter(ax_a.to_plot([c["k_aa"] for c in wrong]),
                       ax_p.to_plot([c["k_ap"] for c in wrong]), marker="o", s=190,
                       facecolors="none", edgecolors="0.3", linewidths=1.0, zorder=DATA_Z)
        handles.append(h)
        labels.append("prediction disagrees")
    ax.set_xscale("log")
    ax.set_yscale("log")
    for values, axis, set_lim in ((ax_a.to_plot(kaa), ax.xaxis, ax.set_xlim),
                                  (ax_p.to_plot(kap), ax.yaxis, ax.set_ylim)):
        set_lim(min(values) / 1.3, max(values) * 1.3)  # no marker cut by the frame
        _plain_ticks(axis)
    ax.set_xlabel(ax_a.label)
    ax.set_ylabel(ax_p.label)
    ax_a.secondary(ax, "x")
    ax_p.secondary(ax, "y")
    ax.set_title(f"Stability map: pushed {doc['cycles']} cycles, then released "
                 f"(drag {doc['drag']:g}); {doc['disagreements']} disagreements")
    _legend(ax, handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    return fig


def fit(doc):
    """Eq. 31's fitted form against the measured EI (log-log), fitted and held-out points."""
    points = doc["points"]
    fig, ax, res = _figure(residual=True, width=6.5, height=5.2)
    measured = [p["ei_sim"] for p in points]
    lo, hi = min(measured) / 1.3, max(measured) * 1.3
    diagonal = [lo * (hi / lo) ** (i / 50) for i in range(51)]
    ideal, = ax.plot(diagonal, diagonal, color="0.5", lw=1.0, zorder=FIT_Z)
    handles, labels = [ideal], ["predicted = measured"]
    for held, colour, marker, name in ((False, COLOURS[1], "o", "fitted"),
                                       (True, COLOURS[4], "D", "held out")):
        chosen = [p for p in points if p["held_out"] == held]
        h, = ax.plot([p["ei_sim"] for p in chosen], [p["predicted"] for p in chosen],
                     ls="none", marker=marker, ms=4, color=colour, mfc="none", zorder=DATA_Z)
        res.plot([p["ei_sim"] for p in chosen],
                 [100 * (p["predicted"] / p["ei_sim"] - 1) for p in chosen], ls="none",
                 marker=marker, ms=3, color=colour, mfc="none", zorder=DATA_Z)
        handles.append(h)
        labels.append(f"{name} ({len(chosen)} points)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    _plain_ticks(ax.xaxis)
    _plain_ticks(ax.yaxis)
    c = doc["c"]
    ax.set_title("Eq. 31: EI_sim = c0 (k_aa + c1) k_ap a$^{c2}$ (n + c3) l$^{c4}$ (b + c5)\n"
                 f"c2 = {c[2]:.2f}, c4 = {c[4]:.2f}; held out: mean error "
                 f"{100 * doc['held_out_mean_error']:.1f} %", fontsize="medium")
    ax.set_ylabel("EI_sim of the fitted form")
    res.set_ylabel("predicted / measured\n− 1 (%)")
    res.set_xlabel("EI_sim measured (static solve)")
    _legend(ax, handles, labels, loc="upper left")
    return fig


def thermal_dt(doc):
    """The clamped end's <y^2> against the time step, for theta = 1/2 and 1 (log dt)."""
    study = doc["dt_study"]
    fig, ax, _ = _figure()
    handles, labels = [], []
    thetas = sorted({e["implicitness"] for e in study})
    first = doc.get("dt_first_mode")
    if first:
        line, = ax.plot(first["dt_over_tau1"], first["ratio"], color=COLOURS[2], lw=1.4,
                        zorder=FIT_Z)
        handles.append(line)
        labels.append("θ = 1, first mode alone: 1 / (1 + dt / (2 τ₁))")
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":", zorder=1)
    for k, theta in enumerate(thetas):
        chosen = [e for e in study if e["implicitness"] == theta]
        h, = ax.plot([e["dt_over_tau1"] for e in chosen], [e["ratio"] for e in chosen],
                     ls="none", marker=MARKERS[k], ms=7, color=COLOURS[1 + 3 * k],
                     mec="white", zorder=DATA_Z)
        handles.append(h)
        labels.append(f"θ = {'1/2' if theta == 0.5 else f'{theta:g}'} (measured)")
    ax.set_xscale("log")
    _plain_ticks(ax.xaxis)
    ax.set_xlabel("time step dt / τ₁")
    ax.set_ylabel("⟨y²⟩ / (kT × compliance)")
    tau1 = study[0].get("tau1_s")
    if tau1:
        scale, unit = si_display("time", tau1 * max(e["dt_over_tau1"] for e in study))
        sec = ax.secondary_xaxis("top", functions=(lambda a: a * tau1 / scale,
                                                   lambda t: t * scale / tau1))
        sec.set_xlabel(f"time step dt ({unit}; τ₁ = {tau1 / scale:.3g} {unit})", color="0.35")
        sec.tick_params(colors="0.35")
        sec._set_scale()  # as in Axis.secondary: the parent's log scale now, then plain ticks
        _plain_ticks(sec.xaxis)
    ax.set_title("Clamped end fluctuation against the time step (3 × 5 particles)")
    _legend(ax, handles, labels, loc="lower left")
    return fig


def profiles(doc):
    """The validation report's profiles, each normalised by its length and end deflection,
    against Eq. 28 (dimensionless, so one curve for all)."""
    fig, ax, res = _figure(residual=True)
    beam = doc["beam"]
    line, = ax.plot(beam["x"], beam["y"], color="0.3", lw=1.6, zorder=FIT_Z)
    handles, labels = [line], ["Eq. 28: y / y(L) = (x / L)² (3 − x / L) / 2"]

    def eq28(u):  # the beam curve at u, by linear interpolation of the drawn one
        xs, ys = beam["x"], beam["y"]
        for i in range(1, len(xs)):
            if u <= xs[i]:
                w = (u - xs[i - 1]) / (xs[i] - xs[i - 1])
                return ys[i - 1] + w * (ys[i] - ys[i - 1])
        return ys[-1]

    for k, p in enumerate(doc["profiles"]):
        u = [x / p["length"] for x in p["x"]]
        v = [y / p["deflection_end"] for y in p["y"]]
        colour = COLOURS[1 + k]
        # every third particle, staggered between the objects, so that the curve beneath shows;
        # the residual panel has them all
        n = len(doc["profiles"])
        h, = ax.plot(u[k::n], v[k::n], ls="none", marker=MARKERS[1 + k], ms=5, color=colour,
                     mfc="none", zorder=DATA_Z)
        res.plot(u, [100 * (b - eq28(a)) for a, b in zip(u, v)], ls="none",
                 marker=MARKERS[1 + k], ms=4, color=colour, mfc="none", zorder=DATA_Z)
        handles.append(h)
        labels.append(f"{p['name']} (k_aa = k_ap = {p['k']:g}, EI_sim {p['ei_sim']:.4g})")
    ax.set_ylabel("deflection y / y(L)")
    ax.set_title("Profiles normalised by L and y(L), against Eq. 28 (dynamic bend)")
    res.set_ylabel("difference\n(% of y(L))")
    res.set_xlabel("x / L")
    _legend(ax, handles, labels, loc="upper left")
    return fig


PLOTS = {"bend": bend, "creep": creep, "sweep": sweep, "stability": stability, "fit": fit,
         "thermal_dt": thermal_dt, "profiles": profiles}


def draw(kind, doc, **options):
    """The Figure of a kind from a document (the tests inspect it)."""
    if kind not in PLOTS:
        raise SystemExit(f"tsg_plot: unknown plot '{kind}' (known: {', '.join(PLOTS)})")
    return PLOTS[kind](doc, **options)


def save(fig, path):
    """PNG or SVG by the suffix, written under a temporary name and renamed."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in (".png", ".svg"):
        raise SystemExit(f"tsg_plot: {path}: the figure must end in .png or .svg")
    tmp = f"{path}.tmp-{os.getpid()}{suffix}"
    try:
        fig.savefig(tmp, format=suffix[1:], dpi=150)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def main(argv):
    args = argv[1:]
    options = {}
    if "--parameter" in args:
        i = args.index("--parameter")
        if i + 1 >= len(args):
            raise SystemExit("tsg_plot: --parameter needs a name")
        options["parameter"] = args[i + 1]
        del args[i:i + 2]
    if len(args) != 3:
        raise SystemExit(__doc__.split("\n\n")[1])
    kind, source, figure = args
    try:
        with open(source, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        raise SystemExit(f"tsg_plot: {source}: {e}")
    try:
        fig = draw(kind, doc, **options)
    except KeyError as e:
        raise SystemExit(f"tsg_plot: {source}: no key {e} for the plot '{kind}'")
    save(fig, figure)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
