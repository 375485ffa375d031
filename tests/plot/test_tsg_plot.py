"""The plotting script (src/plot/tsg_plot.py) on real job JSON: it writes PNG and SVG, and its
figures keep the conventions it promises, checked on the matplotlib Axes it builds.

ctest runs this with Debian's python3 and pytest (tests/CMakeLists.txt); TSG_BINARY is the tsg
that makes the documents, TSG_PLOT_DIR the folder of tsg_plot.py."""

import json
import os
import re
import subprocess
import sys

import pytest

sys.path.insert(0, os.environ.get("TSG_PLOT_DIR", os.path.join(os.path.dirname(__file__), "..",
                                                               "..", "src", "plot")))
import matplotlib  # noqa: E402  (in deps/debian.txt: required, never skipped)
import matplotlib.colors  # noqa: E402
import tsg_plot  # noqa: E402
from matplotlib.collections import PathCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

matplotlib.rcParams["figure.max_open_warning"] = 0  # the tests keep every figure to inspect
SMALL = ["--n-sections", "4", "--section-length", "5"]
JOBS = {
    "bend": ["bend", "--method", "static"] + SMALL,
    "creep": ["creep"] + SMALL,
    "sweep": ["sweep"],
    "stability": ["stability"] + SMALL + ["--kaa-values", "0.1,0.3", "--kap-values", "0.1,0.6"],
    "thermal_dt": ["thermal", "--quick", "--plot"],  # the figure's path follows
}


@pytest.fixture(scope="module")
def docs(tmp_path_factory):
    """One document per plot kind, from the tsg of this build."""
    binary = os.environ.get("TSG_BINARY")
    if not binary:
        pytest.fail("TSG_BINARY is not set (ctest sets it)")
    folder = tmp_path_factory.mktemp("docs")
    out = {}
    for kind, args in JOBS.items():
        file = folder / f"{kind}.json"
        if kind == "thermal_dt":
            args = args + [str(folder / "thermal.png")]
        subprocess.run([binary] + args + ["--json", str(file)], check=True,
                       capture_output=True)
        out[kind] = json.loads(file.read_text())
    fit = folder / "fit"
    subprocess.run([binary, "fit", "--out", str(fit)], check=True, capture_output=True)
    out["fit"] = json.loads((fit / "ei_fit.json").read_text())
    simulation = folder / "sweep_simulation.json"
    subprocess.run([binary, "sweep", "--units", "simulation", "--json", str(simulation)],
                   check=True, capture_output=True)
    out["sweep_simulation"] = json.loads(simulation.read_text())
    out["profiles"] = profiles_doc(out["bend"])
    return out


def profiles_doc(bend):
    """The report's profiles document, made of a real bend (the report writes the same keys)."""
    beam = [i / 50 for i in range(51)]
    return {"profiles": [{"name": "small", "k": 0.1, "ei_sim": bend["ei_sim"],
                          "length": bend["length"], "deflection_end": bend["deflection_end"],
                          "x": bend["x"], "y": bend["y"]}],
            "beam": {"x": beam, "y": [u * u * (3 - u) / 2 for u in beam]}}


@pytest.fixture(scope="module")
def figs(docs):
    """Every figure the script draws from these documents, by a name for the messages."""
    out = {kind: tsg_plot.draw(kind, docs[kind])
           for kind in ("bend", "creep", "stability", "fit", "thermal_dt", "profiles")}
    for p in tsg_plot.PARAMETERS:
        out[f"sweep {p}"] = tsg_plot.draw("sweep", docs["sweep"], parameter=p)
    out["sweep (all)"] = tsg_plot.draw("sweep", docs["sweep"])
    return out


def data_artists(ax):
    """Measured data: markers without a line, and scatter collections."""
    lines = [a for a in ax.get_lines() if a.get_linestyle() == "None" and a.get_marker() != "None"]
    return lines + [c for c in ax.collections if isinstance(c, PathCollection)]


def fit_lines(ax):
    """Fits and equations: solid lines without markers (reference lines are dotted)."""
    return [a for a in ax.get_lines() if a.get_linestyle() == "-" and a.get_marker() in
            ("None", "", None) and len(a.get_xdata()) > 2]


def main_axes(fig):
    return fig.axes[0]


def bottom_axes(fig):
    """The panel that carries the x label: the residual panel where there is one."""
    return fig.axes[-1]


def legend_texts(ax):
    legend = ax.get_legend()
    assert legend is not None
    return [t.get_text() for t in legend.get_texts()]


def test_every_kind_writes_png_and_svg(docs, tmp_path):
    for kind in tsg_plot.PLOTS:
        source = tmp_path / f"{kind}.json"
        source.write_text(json.dumps(docs[kind]))
        for suffix, start in ((".png", b"\x89PNG\r\n\x1a\n"), (".svg", b"<?xml")):
            figure = tmp_path / f"{kind}{suffix}"
            options = ["--parameter", "k_aa"] if kind == "sweep" else []
            assert tsg_plot.main(["tsg_plot.py", kind, str(source), str(figure)] + options) == 0
            assert figure.read_bytes().startswith(start), figure
    leftovers = [p.name for p in tmp_path.iterdir() if ".tmp-" in p.name]
    assert leftovers == []


def test_unknown_kind_and_suffix_are_refused(docs, tmp_path):
    source = tmp_path / "bend.json"
    source.write_text(json.dumps(docs["bend"]))
    with pytest.raises(SystemExit, match="unknown plot 'pie'"):
        tsg_plot.main(["tsg_plot.py", "pie", str(source), str(tmp_path / "a.png")])
    with pytest.raises(SystemExit, match=".png or .svg"):
        tsg_plot.main(["tsg_plot.py", "bend", str(source), str(tmp_path / "a.pdf")])


def test_power_laws_are_log_log_with_the_fitted_line_and_exponent(docs):
    for p in ("anchor_distance", "section_length"):
        series = [s for s in docs["sweep"]["series"] if s["parameter"] == p]
        assert all(s["trend"] == "power" for s in series if not s["modified"])
        ax = main_axes(tsg_plot.draw("sweep", docs["sweep"], parameter=p))
        assert (ax.get_xscale(), ax.get_yscale()) == ("log", "log"), p
        texts = legend_texts(ax)
        for s in series:
            if s["trend"] == "power":
                exponent = f"x$^{{{s['power']['exponent']:.2f}}}$"  # mathtext: x to the 1.90
                assert any(exponent in t for t in texts), (p, exponent, texts)
        assert len(fit_lines(ax)) == sum(s["trend"] == "power" for s in series), p


def test_the_study_sweeps_the_parameters_the_script_knows(docs):
    swept = list(dict.fromkeys(x["parameter"] for x in docs["sweep"]["series"]))
    assert swept == tsg_plot.PARAMETERS


def test_linear_trends_stay_on_linear_axes(docs):
    ax = main_axes(tsg_plot.draw("sweep", docs["sweep"], parameter="k_aa"))
    assert (ax.get_xscale(), ax.get_yscale()) == ("linear", "linear")


def test_integer_parameters_have_integer_ticks(docs):
    for p in sorted(tsg_plot.INTEGER_PARAMETERS):
        ax = main_axes(tsg_plot.draw("sweep", docs["sweep"], parameter=p))
        lo, hi = sorted(ax.get_xlim())
        ticks = [t for t in ax.get_xticks() if lo <= t <= hi]
        assert len(ticks) >= 2, (p, ticks)
        assert all(float(t).is_integer() for t in ticks), (p, ticks)
        assert len(ax.get_xticks(minor=True)) == 0, p  # no unlabelled 2.5s between them
        assert isinstance(ax.xaxis.get_major_locator(), MaxNLocator), p


def test_data_is_drawn_above_the_fits(figs):
    for name, fig in figs.items():
        for ax in fig.axes:
            data, fits = data_artists(ax), fit_lines(ax)
            if data and fits:
                assert min(a.get_zorder() for a in data) > max(a.get_zorder() for a in fits), \
                    (name, ax.get_title())


def colour(artist):
    if isinstance(artist, Line2D):
        return matplotlib.colors.to_hex(artist.get_color())
    faces = artist.get_facecolor()
    return matplotlib.colors.to_hex(faces[0] if len(faces) else artist.get_edgecolor()[0])


def test_each_series_has_its_own_colour(figs):
    for name, fig in figs.items():
        ax = main_axes(fig)
        colours = [colour(a) for a in data_artists(ax)]
        assert len(colours) == len(set(colours)), (name, colours)
        for line in fit_lines(ax):
            if name.startswith(("bend", "creep", "fit", "profiles")):
                assert matplotlib.colors.to_hex(line.get_color()) not in colours, name


def test_axes_carry_si_units_beside_the_simulation_units(figs):
    si = re.compile(r"\((p|n|µ|m)?(m|s)\)|N m²|N/m")
    checks = {"bend": ("x", "y"), "creep": ("x", "y"), "stability": ("x", "y")}
    for name, which in checks.items():
        ax = main_axes(figs[name])
        for axis in which:
            label = bottom_axes(figs[name]).get_xlabel() if axis == "x" else ax.get_ylabel()
            assert si.search(label), (name, axis, label)
    ax = main_axes(figs["sweep k_aa"])
    assert "N m²" in ax.get_ylabel() and "N/m" in ax.get_xlabel()
    # the simulation units on the secondary axes (child axes of the main one)
    secondary = [c for c in main_axes(figs["bend"]).child_axes]
    labels = [c.get_xlabel() + c.get_ylabel() for c in secondary]
    assert any("diameters" in t for t in labels), labels
    assert re.search(r"\((ns|µs|ms|s)\)", bottom_axes(figs["creep"]).get_xlabel())


def test_simulation_units_claim_no_si(docs):
    ax = main_axes(tsg_plot.draw("sweep", docs["sweep_simulation"], parameter="k_aa"))
    assert "N m²" not in ax.get_ylabel() and "EI_sim" in ax.get_ylabel()
    assert ax.child_axes == []


def test_a_parameter_without_effect_says_so_and_draws_no_trend(docs):
    series = [s for s in docs["sweep"]["series"] if s["parameter"] == "k_pp"]
    assert all(s["trend"] == "no effect" for s in series)
    ax = main_axes(tsg_plot.draw("sweep", docs["sweep"], parameter="k_pp"))
    assert any("no effect" in t.get_text() for t in ax.texts)
    assert fit_lines(ax) == []
    assert all("no effect" in t for t in legend_texts(ax))
    other = main_axes(tsg_plot.draw("sweep", docs["sweep"], parameter="k_aa"))
    assert not any("no effect" in t.get_text() for t in other.texts)


def test_residual_panels_show_the_difference(docs):
    fig = tsg_plot.draw("bend", docs["bend"])
    assert len([a for a in fig.axes if a.get_label() != "<colorbar>" and
                a not in fig.axes[0].child_axes]) == 2
    residual = fig.axes[1]
    (points,) = data_artists(residual)
    expected = [100 * (a - b) / docs["bend"]["deflection_end"]
                for a, b in zip(docs["bend"]["y"], docs["bend"]["y_eq28"])]
    assert list(points.get_ydata()) == pytest.approx(expected)
