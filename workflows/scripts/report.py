#!/usr/bin/env python3
"""Fragment-size distribution report from a shard-stats output (docs/statistics.md).

Draws the cumulative distribution N(>= L_c) on log-log axes with the NASA breakup model line,
the experiment and the resolution limit marked, the A/M and delta-v distributions beside the
model's densities, and writes a Markdown report with the table of counts, the fitted slope, the
mass balance and the provenance (parents and SHA-256 from the HDF5 headers).

Run by Snakemake through `script:` (input: stats.h5; output: markdown, figure; params: title),
or by hand:  python3 report.py stats.h5 -o report_dir [--title TEXT]
"""

import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from runinfo import step_bounds  # noqa: E402

MM = 1e3  # the size axis is drawn in millimetres
SSBM_SLOPE = -1.71  # N(L_c) = 0.1 M^0.75 L_c^-1.71 (Johnson et al. 2001)
STYLE = {
    "font.size": 10,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "savefig.dpi": 200,
}


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def header(attrs):
    """Root attributes of a shard file as plain Python values."""
    out = {}
    for key in ("stage", "tool", "tool_version", "created_utc", "format_version", "command"):
        if key in attrs:
            out[key] = text(attrs[key])
    parents = attrs.get("parents", [])
    out["parents"] = [] if isinstance(parents, h5py.Empty) else [text(p) for p in np.atleast_1d(parents)]
    return out


def read_stats(path):
    """Everything the report needs from stats.h5, one dict per run in file order."""
    runs = []
    with h5py.File(path, "r") as f:
        if text(f.attrs.get("format", "")) != "shard":
            raise SystemExit(f"{path}: not a shard file")
        if "runs" not in f:
            raise SystemExit(f"{path}: missing group '/runs' (not an output of shard-stats?)")
        info = header(f.attrs)
        order = [text(x) for x in f["runs"].attrs.get("order", list(f["runs"].keys()))]
        for label in order:
            g = f["runs"][label]
            run = {"label": label, "attrs": {k: g.attrs[k] for k in g.attrs}}
            for group in ("cumulative", "ssbm", "area_to_mass", "delta_v", "table"):
                run[group] = {k: np.asarray(g[group][k]) for k in g[group]}
                run[group + "_attrs"] = {k: g[group].attrs[k] for k in g[group].attrs}
            run["fit"] = {k: g["fit"].attrs[k] for k in g["fit"].attrs}
            runs.append(run)
        experiment = None
        if "experiment" in f:
            experiment = {
                "lc": np.asarray(f["experiment/lc"]),
                "count": np.asarray(f["experiment/count"]),
                "file": text(f["experiment"].attrs.get("file", "")),
            }
    return info, runs, experiment


def fragments_provenance(run):
    """Header of the run's fragments file, when it is still where stats.h5 says."""
    path = text(run["attrs"].get("file", ""))
    if not path or not os.path.exists(path):
        return None
    try:
        with h5py.File(path, "r") as f:
            return header(f.attrs)
    except OSError:
        return None


def solver_cost(run):
    """What the run cost: the /run group of the solver output the fragments came from
    (their recorded parent), when it is still there. Carries the accuracy-versus-time table."""
    prov = fragments_provenance(run)
    if not prov or not prov["parents"]:
        return None
    path = prov["parents"][0].rpartition(" ")[0]
    try:
        with h5py.File(path, "r") as f:
            attrs = f["run"].attrs
            effects = [text(n) for n in np.atleast_1d(attrs.get("effects", []))]
            seconds = [float(x) for x in np.atleast_1d(attrs.get("effect_seconds", []))]
            return {"particles": f["particles/position"].shape[0] if "particles/position" in f else 0,
                    "effects": list(zip(effects, seconds)),
                    "steps": int(attrs["steps"]), "wall": float(attrs["wall_seconds"]), "bounds": step_bounds(attrs),
                    "ranks": int(attrs["ranks"]), "rate": float(attrs["particle_steps_per_second"]),
                    "peak": float(attrs["peak_resident_bytes"]) if "peak_resident_bytes" in attrs else None}
    except (OSError, KeyError):
        return None


def distinct(values, rel=1e-9):
    out = []
    for v in values:
        if not any(abs(v - w) <= rel * max(abs(v), abs(w)) for w in out):
            out.append(v)
    return out


def plain_log_ticks(axis, limits):
    """Log axis labelled 0.5, 1, 2, 5, 10 ... instead of powers of ten; the 2 and 5 minor
    ticks are labelled only when the axis spans less than two decades."""
    def label(value, _pos):
        return f"{value:g}"

    def minor_label(value, _pos):
        mantissa = round(value / 10 ** np.floor(np.log10(value)), 6)
        return f"{value:g}" if mantissa in (2.0, 5.0) else ""

    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(label))
    if np.log10(limits[1] / limits[0]) < 2:
        axis.set_minor_formatter(matplotlib.ticker.FuncFormatter(minor_label))
    else:
        axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def plot_cumulative(runs, experiment, path):
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    many = len(runs) > 1
    for k, run in enumerate(runs):
        c = run["cumulative"]
        if len(c["lc"]) == 0:
            continue
        label = f"simulation ({run['label']})" if many else "simulation"
        # N(>= L) is left-continuous: count[k] holds on (lc[k-1], lc[k]].
        ax.step(c["lc"] * MM, c["count"], where="pre", color=colors[k % len(colors)], lw=1.5, label=label)
    # One SSBM line per distinct M (runs of one case share it).
    masses = distinct([float(r["ssbm_attrs"]["M"]) for r in runs])
    for k, M in enumerate(masses):
        run = next(r for r in runs if abs(float(r["ssbm_attrs"]["M"]) - M) <= 1e-9 * M)
        s = run["ssbm"]
        kind = "catastrophic" if int(run["ssbm_attrs"]["catastrophic"]) else "non-catastrophic"
        unit = "kg" if kind == "catastrophic" else "kg (km/s)$^2$"
        label = f"NASA SSBM, {kind}, $M$ = {M:.3g} {unit}"
        ax.plot(s["lc"] * MM, s["count"], color="k", ls=["--", "-.", ":"][k % 3], lw=1.2, label=label)
    if experiment is not None:
        ax.plot(experiment["lc"] * MM, experiment["count"], "o", mfc="none", mec="k", ms=5, label="experiment")
    limits = distinct([float(r["attrs"]["resolution_lc"]) for r in runs if float(r["attrs"]["resolution_lc"]) > 0])
    for k, lim in enumerate(limits):
        label = "resolution limit" if k == 0 else None
        ax.axvline(lim * MM, color="0.45", ls=":", lw=1.0, label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("characteristic length $L_c$ (mm)")
    ax.set_ylabel(r"cumulative number of fragments $N(\geq L_c)$")
    lcs = np.concatenate([r["cumulative"]["lc"] for r in runs if len(r["cumulative"]["lc"])] or [np.array([1e-3, 1e-1])])
    counts = np.concatenate([r["cumulative"]["count"] for r in runs if len(r["cumulative"]["count"])] or [np.array([1, 10])])
    xlim = (0.5 * min(lcs.min(), min(limits) if limits else lcs.min()) * MM, 2 * lcs.max() * MM)
    ax.set_xlim(*xlim)
    plain_log_ticks(ax.xaxis, xlim)
    ax.set_ylim(0.7, 3 * counts.max())
    ax.legend(frameon=False, loc="lower left")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_density(runs, group, xlabel, path):
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    many = len(runs) > 1
    drawn = False
    for k, run in enumerate(runs):
        h = run[group]
        color = colors[k % len(colors)]
        suffix = f" ({run['label']})" if many else ""
        if len(h["count"]):
            name = f"simulation ({run['label']})" if many else "simulation, resolved fragments"
            ax.stairs(h["density"], h["edges"], color=color, lw=1.5, label=name)
            drawn = True
        if len(h["ssbm_density"]):
            ax.plot(h["ssbm_log10"], h["ssbm_density"], color=color if many else "k", ls="--", lw=1.2,
                    label="NASA SSBM" + suffix)

    if not drawn:
        ax.text(0.5, 0.5, "no resolved fragments", transform=ax.transAxes, ha="center", va="center")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("probability density (per decade)")
    ax.set_ylim(bottom=0)
    if drawn:
        # Above the axes, so it never covers a bar.
        ax.legend(frameon=False, loc="lower left", bbox_to_anchor=(0, 1.01, 1, 0.2), mode="expand", ncol=2)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def fmt(x, digits=3):
    return f"{x:.{digits}g}"


def markdown(stats_path, info, runs, experiment, title, figures):
    lines = [f"# {title}", ""]
    lines += [f"![Cumulative fragment distribution]({figures['cumulative']})", ""]
    lines += ["| | " + " | ".join(r["label"] for r in runs) + " |", "|---|" + "---|" * len(runs)]

    def row(name, values):
        lines.append(f"| {name} | " + " | ".join(values) + " |")

    row("fragments (all)", [str(int(r["attrs"]["fragments"])) for r in runs])
    row("resolved fragments (≥ %d particles)" % int(runs[0]["attrs"]["min_particles"]) if runs else "resolved",
        [str(int(r["attrs"]["resolved"])) for r in runs])
    for k, lc in enumerate(runs[0]["table"]["lc"] if runs else []):
        row(f"N(≥ {lc * 1e3:g} mm): simulation / SSBM",
            [f"{int(r['table']['count'][k])} / {fmt(r['table']['ssbm_count'][k], 4)}" for r in runs])
    row("resolution limit L_c (mm)", [fmt(float(r["attrs"]["resolution_lc"]) * 1e3) for r in runs])

    def slope(r):
        fit = r["fit"]
        if not int(fit["valid"]):
            return "no fit (fewer than two resolved sizes)"
        return (f"{float(fit['slope']):.2f} ± {float(fit['slope_error']):.2f} "
                f"(n = {int(fit['n'])}, L_c {fmt(float(fit['lc_min']) * 1e3)}–{fmt(float(fit['lc_max']) * 1e3)} mm)")

    row(f"slope of N(L_c), maximum likelihood (SSBM {SSBM_SLOPE})", [slope(r) for r in runs])
    row("slope, least squares on log N", [f"{float(r['fit']['lsq_slope']):.2f}" if int(r["fit"]["valid"]) else "–" for r in runs])
    row("particle mass (g)", [fmt(float(r["attrs"]["particle_mass"]) * 1e3, 6) for r in runs])
    row("fragment mass (g)", [fmt(float(r["attrs"]["fragment_mass"]) * 1e3, 6) for r in runs])
    row("mass balance (fragments − particles) / particles", [f"{float(r['attrs']['mass_balance']):.1e}" for r in runs])
    row("largest fragment (g)", [fmt(float(r["attrs"]["largest_fragment_mass"]) * 1e3) for r in runs])
    row("EMR (J/g)", [fmt(float(r["ssbm_attrs"]["emr"])) for r in runs])
    row("breakup", ["catastrophic" if int(r["ssbm_attrs"]["catastrophic"]) else "non-catastrophic" for r in runs])
    row("projectile / target mass (g)", [f"{fmt(float(r['ssbm_attrs']['projectile_mass']) * 1e3)} / "
                                         f"{fmt(float(r['ssbm_attrs']['target_mass']) * 1e3)}" for r in runs])
    row("impact speed (km/s)", [fmt(float(r["ssbm_attrs"]["impact_speed"]) / 1e3) for r in runs])
    row("masses and speed from", [text(r["ssbm_attrs"]["collision_source"]) for r in runs])
    costs = [solver_cost(r) for r in runs]
    if any(costs):
        row("solver: particles, steps, ranks", [f"{c['particles']}, {c['steps']}, {c['ranks']}" if c else "–"
                                                 for c in costs])
        row("solver wall time (s)", [fmt(c["wall"]) if c else "–" for c in costs])
        row("solver time step set by", [c["bounds"] if c else "–" for c in costs])
        row("solver particle-steps per second", [fmt(c["rate"]) if c else "–" for c in costs])
        row("solver peak memory (MB)", [fmt(c["peak"] / 1e6) if c and c["peak"] else "–" for c in costs])
        row("solver time by effect (s)", [", ".join(f"{n} {t:.0f}" if t >= 10 else f"{n} {t:.1f}" for n, t in c["effects"])
                                          if c and c["effects"] else "–" for c in costs])
    lines.append("")
    lines += [f"![Area-to-mass distribution]({figures['area_to_mass']})", "",
              f"![Delta-v distribution]({figures['delta_v']})", ""]
    lines += ["## Provenance", "",
              f"`{stats_path}` written by {info.get('tool', '?')} {info.get('tool_version', '')} "
              f"at {info.get('created_utc', '?')} from:", ""]
    for p in info["parents"]:
        path, _, digest = p.rpartition(" ")
        lines.append(f"- `{path}` (SHA-256 `{digest}`)")
    for r in runs:
        prov = fragments_provenance(r)
        if prov:
            source = " from" if prov["parents"] else " (no recorded parents)"
            lines.append(f"- run `{r['label']}`: {prov.get('tool', '?')} {prov.get('tool_version', '')} "
                         f"at {prov.get('created_utc', '?')}{source}")
            if "command" in prov:
                lines.append(f"  - command: `{prov['command']}`")
            for p in prov["parents"]:
                path, _, digest = p.rpartition(" ")
                lines.append(f"  - `{path}` (SHA-256 `{digest}`)")
    if experiment is not None:
        lines.append(f"- experiment: `{experiment['file']}`")
    lines.append("")
    return "\n".join(lines)


def configuration_section(config):
    """The workflow case that produced the report, as it was when the report was made."""
    import yaml  # Debian's python3-yaml, which Snakemake itself uses

    text = yaml.safe_dump(config, sort_keys=False, default_flow_style=False).rstrip()
    return "\n".join(["## Workflow configuration", "", "```yaml", text, "```", ""])


def appended_sections(paths, report, heading=None):
    """Sections written by the per-model and per-run scripts (scripts/breakup.py,
    scripts/plate.py), their figure links made relative to the report; `heading(path)`, when
    given, titles each."""
    out = []
    for path in paths:
        here = os.path.relpath(os.path.dirname(path), os.path.dirname(report))
        with open(path, encoding="utf-8") as f:
            body = f.read().replace("](", f"]({here}/")
        out += ([heading(path), ""] if heading else []) + [body]
    return "\n".join(out)


def breakup_heading(path):
    return f"# Breakup of `{os.path.basename(os.path.dirname(os.path.dirname(path)))}`"


def make_report(stats_path, out_dir, title, figure=None, report=None, config=None, breakups=(), plates=(),
                studies=()):
    os.makedirs(out_dir, exist_ok=True)
    info, runs, experiment = read_stats(stats_path)
    figure = figure or os.path.join(out_dir, "cumulative.png")
    report = report or os.path.join(out_dir, "report.md")
    plt.rcParams.update(STYLE)
    files = {
        "cumulative": figure,
        "area_to_mass": os.path.join(os.path.dirname(figure), "area_to_mass.png"),
        "delta_v": os.path.join(os.path.dirname(figure), "delta_v.png"),
    }
    plot_cumulative(runs, experiment, files["cumulative"])
    plot_density(runs, "area_to_mass", "area-to-mass ratio $\\log_{10}(A/M$ / m$^2$ kg$^{-1})$", files["area_to_mass"])
    plot_density(runs, "delta_v", "velocity change $\\log_{10}(\\Delta v$ / m s$^{-1})$", files["delta_v"])
    relative = {k: os.path.relpath(v, os.path.dirname(report)) for k, v in files.items()}
    with open(report, "w", encoding="utf-8") as out:
        out.write(markdown(stats_path, info, runs, experiment, title, relative))
        if breakups:
            out.write("\n" + appended_sections(breakups, report, breakup_heading))
        if plates:
            out.write("\n# Witness plates\n\n" + appended_sections(plates, report))
        if studies:
            out.write("\n# What accuracy costs in time\n\n" + appended_sections(studies, report))
        if config:
            out.write("\n" + configuration_section(config))
    return report


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("stats", help="stats.h5 written by shard-stats")
    parser.add_argument("-o", "--output", required=True, help="directory for report.md and the figures")
    parser.add_argument("--title", default="Fragment-size distribution", help="the report's heading")
    args = parser.parse_args(argv)
    print(make_report(args.stats, args.output, args.title))


if __name__ == "__main__":
    if "snakemake" in globals():
        sm = globals()["snakemake"]
        log = sm.log[0] if len(sm.log) else None
        if log:
            sys.stderr = sys.stdout = open(log, "w", encoding="utf-8")
        make_report(sm.input.stats, os.path.dirname(sm.output.markdown) or ".",
                    sm.params.get("title", "Fragment-size distribution") if hasattr(sm.params, "get")
                    else getattr(sm.params, "title", "Fragment-size distribution"),
                    figure=sm.output.figure, report=sm.output.markdown, config=dict(sm.config),
                    breakups=list(sm.input.breakup), plates=list(sm.input.plates), studies=list(sm.input.studies))
    else:
        main()
