#!/usr/bin/python3
"""Workflow test: lint the Snakefile, run the test case end to end into a scratch folder,
check what it produced, then check by dry runs that single stages rerun as documented
(docs/workflows.md, "Rerun triggers"); and run a coupled case (solver: couple) end to end.

Usage: test_workflow.py BUILD_DIR SCRATCH_DIR
"""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import yaml

PROJECT = Path(__file__).resolve().parents[2]
SNAKEFILE = PROJECT / "workflows" / "Snakefile"
CONFIG = PROJECT / "workflows" / "config" / "test.yaml"
# The one lint we accept: shard's tools come from Debian packages and its own build, not
# from conda environments or containers.
ACCEPTED_LINT = "Specify a conda environment or container"

failures = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        failures.append(message)


def snakemake(scratch, build, *args, config=CONFIG, capture=True):
    cmd = ["snakemake", "-s", str(SNAKEFILE), "--directory", str(scratch), "--configfile", str(config),
           "--config", f"build_dir={build}", "--cores", "2", *args]
    result = subprocess.run(cmd, capture_output=capture, text=True)
    if result.returncode != 0:
        print(" ".join(cmd))
        print(result.stdout[-4000:] if result.stdout else "", result.stderr[-4000:] if result.stderr else "")
    return result


def planned_jobs(result):
    """Rule -> count from the 'Job stats' table of a dry run."""
    jobs = {}
    for line in (result.stdout + result.stderr).splitlines():
        m = re.match(r"^(\w+)\s+(\d+)(\s+\d+\s+\d+)?\s*$", line.strip())
        if m and m.group(1) not in ("total", "count", "job", "all"):
            jobs[m.group(1)] = int(m.group(2))
    return jobs


def lint():
    result = subprocess.run(["snakemake", "-s", str(SNAKEFILE), "--lint", "json"], capture_output=True, text=True,
                            cwd=PROJECT / "workflows")
    report = json.loads(result.stdout)
    found = []
    for scope in ("snakefiles", "rules"):
        for entry in report.get(scope, []):
            where = json.dumps(entry["for"])
            found += [f"{where}: {item['title']}" for item in entry["lints"] if ACCEPTED_LINT not in item["title"]]
    check(not found, "snakemake --lint: no lints but the accepted conda/container one" + ("".join(
        "\n      " + f for f in found)))


def outputs(scratch):
    results = scratch / "results" / "test" / "coarse"
    for name in ("model.h5", "impact.h5", "fragments.h5", "fragments.csv"):
        check((results / name).is_file(), f"{name} produced")
    check((scratch / "results/test/runs/coarse/plate.h5").is_file(), "plate.h5 produced")
    check((scratch / "results/test/stats.h5").is_file(), "stats.h5 produced")
    report = scratch / "results/test/report/report.md"
    check(report.is_file() and (scratch / "results/test/report/cumulative.png").is_file(), "report and figure produced")
    breakup = results / "breakup"
    check(all((breakup / n).is_file() for n in ("breakup.md", "breakup.json", "state_bodies.png", "state_mass.png")),
          "breakup report, numbers and pictures produced")
    if (breakup / "breakup.json").is_file() and report.is_file():
        numbers = json.loads((breakup / "breakup.json").read_text())
        masses = {b["body"]: b["mass"] for b in numbers["bodies"]}
        # The Exp 20 sphere, 6.35 mm of Al 2017-T4 (2790 kg/m^3): 0.3725 g; the lattice ball
        # holds it within the discretizer's few per cent at 0.5 mm.
        check(abs(masses.get("projectile", 0) - 0.3725e-3) < 0.05 * 0.3725e-3,
              f"breakup: projectile mass {masses.get('projectile', 0) * 1e3:.4f} g (sphere 0.3725 g)")
        cloud = numbers["cloud"]
        check(int(cloud.get("defined", 0)) == 1 and 0.8 < cloud["leading_edge_velocity"] / cloud["impact_speed"] < 1.6,
              "breakup: the debris cloud's leading edge is within 0.8-1.6 v0 (1D shock theory: about 1 v0 for "
              "Al on Al, docs/dem.md)")
        check("Breakup of `coarse`" in report.read_text(), "the case report carries the breakup section")
    plate_report = scratch / "results/test/runs/coarse/plate_report"
    check((plate_report / "plate.md").is_file() and (plate_report / "damage.png").is_file(),
          "witness-plate report and damage map produced")
    if report.is_file():
        check("Witness plate of `coarse`" in report.read_text(), "the case report carries the witness plate")

    with h5py.File(results / "model.h5") as model, h5py.File(results / "fragments.h5") as frag:
        particle_mass = model["/particles/mass"][()].sum()
        fragment_mass = frag["/fragments/mass"][()].sum()
        n_fragments = frag["/fragments/mass"].shape[0]
        n_particles = model["/particles/mass"].shape[0]
        # Mass is only regrouped from particles into fragments: equal to round-off (1e-12 relative).
        check(abs(fragment_mass - particle_mass) <= 1e-12 * particle_mass,
              f"mass balance particles {particle_mass:.6e} kg = fragments {fragment_mass:.6e} kg")
        # A 5 km/s impact shatters the bumper and sphere into many pieces, but never into more
        # pieces than particles and never into a single piece.
        check(1 < n_fragments <= n_particles, f"{n_fragments} fragments from {n_particles} particles")
        stage = frag.attrs["stage"]
        check(stage == "fragments", f"fragments.h5 stage attribute is '{stage}'")
        parents = list(frag.attrs["parents"])
        check(len(parents) == 1 and "impact.h5" in str(parents[0]), "fragments.h5 records impact.h5 as its parent")
    with h5py.File(results / "impact.h5") as impact:
        command = str(impact.attrs.get("command", ""))
        # The impact options of the case config reach the tool and are recorded with the result.
        check("--t-end '4 us'" in command, f"impact.h5 records the command with the case's options: {command}")
    with h5py.File(scratch / "results/test/stats.h5") as stats:
        group = stats[list(k for k in stats.keys() if isinstance(stats[k], h5py.Group) and "cumulative" in stats[k])[0]] \
            if "cumulative" not in stats else stats
        count = group["cumulative/count"][()]
        check(np.all(np.diff(count) <= 0), "cumulative count N(>=Lc) is non-increasing")


def changed_config(scratch, stage, key, value):
    """The test case with one stage option changed, as a config file in the scratch folder."""
    case = yaml.safe_load(CONFIG.read_text())
    case[stage][key] = value
    path = scratch / f"changed-{stage}.yaml"
    path.write_text(yaml.safe_dump(case, sort_keys=False))
    return path


def reruns(scratch, build):
    jobs = planned_jobs(snakemake(scratch, build, "-n", "--forcerun", "stats"))
    check(set(jobs) == {"stats", "report"}, f"--forcerun stats reruns stats and report only: {sorted(jobs)}")
    jobs = planned_jobs(snakemake(scratch, build, "-n", config=changed_config(scratch, "impact", "t_end", "3 us")))
    check({"impact", "fragments", "stats", "report", "plate"} <= set(jobs) and "discretize" not in jobs,
          f"a changed impact option reruns impact and what follows, nothing upstream: {sorted(jobs)}")
    jobs = planned_jobs(snakemake(scratch, build, "-n", config=changed_config(scratch, "plate", "t_end", "3 us")))
    check(set(jobs) == {"plate", "plate_report", "report"},
          f"a changed plate option reruns the plate, its report and the case report only: {sorted(jobs)}")


def coupled_case(scratch, build):
    """The coupled solver as a workflow stage (solver: couple): the wave of seed Fig. 4 through
    the FEM-DEM interface (config/wave.yaml), end to end, and its tracer report against the 1D
    wave (first arrival x / c_L and the plateau of the 20 m/s load; within 5 %, the bound of the
    FEM wave-bar test: the front spreads over a few elements and particles)."""
    wave = scratch / "wave"
    run = snakemake(wave, build, "--quiet", config=PROJECT / "workflows" / "config" / "wave.yaml")
    check(run.returncode == 0, "the coupled wave case (solver: couple) runs end to end")
    if run.returncode != 0:
        return
    result = wave / "results" / "wave" / "default"
    with h5py.File(result / "couple.h5", "r") as f:
        check(f.attrs["stage"] == "coupled" and f["/run"].attrs["ranks"] == 1, "couple.h5 is shard-couple's output")
    report = (result / "report" / "tracers.md").read_text()
    row = re.search(r"\| probe \| [\d.]+ \| ([\d.]+) / ([\d.]+) \| ([\d.]+) \|", report)
    check(row is not None, "the tracer report tabulates the probe")
    if row:
        measured, analytic, plateau = (float(g) for g in row.groups())
        check(abs(measured / analytic - 1) < 0.05, f"first arrival {measured} us against x / c_L = {analytic} us")
        check(abs(plateau / 20.0 - 1) < 0.05, f"plateau {plateau} m/s against the 20 m/s load")


def main():
    build, scratch = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    shutil.rmtree(scratch, ignore_errors=True)
    scratch.mkdir(parents=True)
    lint()
    run = snakemake(scratch, build, "--quiet")
    check(run.returncode == 0, "the test case runs end to end")
    if run.returncode == 0:
        outputs(scratch)
        reruns(scratch, build)
    coupled_case(scratch, build)
    print(f"workflow: {'all checks passed' if not failures else f'{len(failures)} check(s) failed'}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
