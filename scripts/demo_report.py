#!/usr/bin/env python3
"""Assembles out/demo/report.md from the run directories and tamale-post's JSON (no analysis of its own).

    demo_report.py OUT WALL_S FIG_S [RUNS_S]

RUNS_S: the wall time of the pool of runs (scripts/demo runs them DEMO_JOBS at a time); each run's own wall time
comes from its run.json and is listed in the report.

Works with whatever runs scripts/demo made: the short demo (bending and torsion impulses at 0 and 20,000 rpm) or the full study
(DEMO_FULL=1: bending and torsion impulses at 0, 10,000, 20,000 rpm and both hourglass forms). A table whose runs are
missing is left out; a mode an analysis did not find is "n/a".
"""
import json
import sys
from pathlib import Path

out = Path(sys.argv[1])
wall_s, fig_s = sys.argv[2], sys.argv[3]
runs_s = sys.argv[4] if len(sys.argv) > 4 else None
PAPER_T2 = {0: (1110, 10, 2590, 30), 10000: (1160, 31, 2610, 35), 20000: (1310, 13, 2670, 21)}
PAPER_T3 = {"leading_edge": 0.0059, "midchord": 0.0036, "trailing_edge": 0.0008}
PAPER_ZETA_V = {"bending": 0.00207, "torsion": 0.0210}  # 20,000 rpm


def load(p):
    return json.loads(Path(p).read_text())


def fmt(x, spec=".4g"):
    return "n/a" if x is None else format(x, spec)


def run_dir(name):
    d = out / name
    return d if (d / "run.json").exists() else None


def mode_of(name, mode):
    """The mode `mode` of run `name` from modes_NAME.json, or None."""
    f = out / f"modes_{name}.json"
    if not f.exists():
        return None
    j = load(f)
    for r in j.get("runs", [j]):
        for m in r.get("modes", []):
            if m.get("name") == mode:
                return m
    return None


def first_run(*names):
    for n in names:
        if run_dir(n):
            return n
    return None


vacuum = sorted(p.name for p in out.glob("vacuum_*") if (p / "run.json").exists())
lines = ["# tamale demo: the reference blade in vacuum and the steady passage flow", ""]
if vacuum:
    first = load(out / vacuum[0] / "run.json")
    timing = f"total wall time {wall_s} s"
    if runs_s is not None:
        timing += f" (the runs {runs_s} s, the analysis and figures {fig_s} s)"
    else:
        timing += f" (the analysis and figures {fig_s} s)"
    lines += [f"tamale {first['version']}; case `{first['case_file']}` (sha256 `{first['case_sha256'][:16]}…`); "
              f"mesh {first['mesh']['elements']} hexahedra, {first['mesh']['nodes']} nodes; {timing}.", ""]
    def end_ms(v):
        e = load(out / v / "run.json").get("parameters", {}).get("time", {}).get("end_s")
        return f" ({float(e) * 1e3:g} ms)" if e is not None else ""
    lines += [f"Blade runs: {', '.join(f'`{v}`{end_ms(v)}' for v in vacuum)}. `DEMO_FULL=1 scripts/demo` runs the "
              "whole vacuum study (10,000 rpm too, the combined impulse with both hourglass forms, 12 ms records, the "
              "default relaxation tolerance).", ""]

# Table 2: a speed's bending frequency from its bending-impulse run if there is one, else from the combined impulse;
# torsion likewise.
rows = []
for rpm in (0, 10000, 20000):
    b_run = first_run(f"vacuum_bending_{rpm}rpm", f"vacuum_both_{rpm}rpm")
    t_run = first_run(f"vacuum_torsion_{rpm}rpm", f"vacuum_both_{rpm}rpm")
    if b_run or t_run:
        rows.append((rpm, b_run, t_run))
if rows:
    lines += ["## Table 2: natural frequencies (tamale-post modes: mean spacing of the filtered peaks and troughs)", "",
              "| rpm | bending [Hz] | std [Hz] | paper [Hz] | torsion [Hz] | std [Hz] | paper [Hz] | runs |",
              "|---|---|---|---|---|---|---|---|"]
    for rpm, b_run, t_run in rows:
        b = mode_of(b_run, "bending") if b_run else None
        t = mode_of(t_run, "torsion") if t_run else None
        pb, psb, pt, pst = PAPER_T2[rpm]
        used = ", ".join(sorted({f"`{r}`" for r in (b_run, t_run) if r}))
        lines.append(f"| {rpm} | {fmt(b and b['frequency_hz'], '.1f')} | {fmt(b and b['frequency_std_hz'], '.1f')} "
                     f"| {pb} ± {psb} | {fmt(t and t['frequency_hz'], '.1f')} | {fmt(t and t['frequency_std_hz'], '.1f')} "
                     f"| {pt} ± {pst} | {used} |")
    lines.append("")

steady_run = first_run("vacuum_bending_20000rpm", "vacuum_both_20000rpm", "vacuum_torsion_20000rpm")
if steady_run:
    steady = load(out / steady_run / "run.json")
    lines += ["## Table 3 (vacuum column): steady tip displacement normal to the chord at 20,000 rpm", "",
              "| position | tamale [cm] | paper [cm] |", "|---|---|---|"]
    for k, v in steady.get("steady_tip_normal_displacement_m", {}).items():
        lines.append(f"| {k.replace('_', ' ')} | {v * 100:.4f} | {PAPER_T3.get(k, '-')} |")
    rx = steady.get("relax")
    if rx:
        lines += ["", f"Dynamic relaxation (`{steady_run}`): {'converged' if rx['converged'] else 'NOT converged'} after "
                  f"{rx['stops']} kinetic-energy stops, {rx['steps']} steps, {rx['time_s'] * 1e3:.2f} ms simulated "
                  f"(peak ratio {rx['final_peak_ratio']:.2e}, force residual {rx['residual']:.2e} of the centripetal "
                  f"load, tolerance {rx['residual_tolerance']:g})."]
    lines.append("")

# ζ_v at 20,000 rpm: each hourglass form's combined-impulse run, else (viscous) the single-mode runs.
zeta_rows = []
for label, runs in (("viscous, eq. (15), Q_hg = 0.10",
                     {"bending": first_run("vacuum_both_20000rpm", "vacuum_bending_20000rpm"),
                      "torsion": first_run("vacuum_both_20000rpm", "vacuum_torsion_20000rpm")}),
                    ("stiffness (bending-calibrated), Q = 0.10",
                     {"bending": first_run("vacuum_both_20000rpm_stiffness"),
                      "torsion": first_run("vacuum_both_20000rpm_stiffness")})):
    if any(runs.values()):
        zeta_rows.append((label, runs))
if zeta_rows:
    lines += ["## In-vacuum damping ζ_v at 20,000 rpm" + (" for both hourglass forms" if len(zeta_rows) > 1 else ""), "",
              "| hourglass | mode | run | frequency [Hz] | ζ_v (envelope, paper's method) | ± | ζ_v (matrix pencil) | ± "
              "| paper ζ_v |", "|---|---|---|---|---|---|---|---|---|"]
    for label, runs in zeta_rows:
        for name, paper in PAPER_ZETA_V.items():
            m = mode_of(runs[name], name) if runs[name] else None
            if m:
                lines.append(f"| {label} | {name} | `{runs[name]}` | {m['frequency_hz']:.1f} | {fmt(m['zeta'])} "
                             f"| {fmt(m.get('zeta_uncertainty'))} | {fmt(m.get('zeta_alt'))} "
                             f"| {fmt(m.get('zeta_alt_uncertainty'))} | {paper} |")
    lines.append("")

passage = out / "passage_steady" / "run.json"
if passage.exists():
    pj = load(passage)
    avg = pj["time_average"]
    lines += ["## Steady design-point flow through one passage (rigid blade, `steady.toml`)", "",
              f"{pj['mesh']['elements']} air hexahedra, {pj['steps']} steps to t = {pj['t_end_s'] * 1e3:.1f} ms in "
              f"{pj['wall_time_s']:.0f} s on {pj['threads']} threads; converged by the residual criterion: "
              f"{'yes' if pj['converged'] else 'no'}. Means over {avg['from_s'] * 1e3:.2f}-{avg['to_s'] * 1e3:.2f} ms "
              f"(run.json time_average), range in brackets:", "",
              "| | tamale | paper |", "|---|---|---|"]

    def row(label, key, paper, spec):
        a = avg.get(key)
        if a:
            lines.append(f"| {label} | {format(a['mean'], spec)} ({format(a['min'], spec)}-{format(a['max'], spec)}) "
                         f"| {paper} |")

    row("mass flow in [kg/s]", "mdot_in", "5.234", ".4f")
    row("mass flow out [kg/s]", "mdot_out", "5.225", ".4f")
    row("inflow total pressure [Pa]", "pt_in", "1.020e5", ".0f")
    row("outflow total pressure [Pa]", "pt_out", "1.354e5", ".0f")
    row("total-pressure ratio", "pt_ratio", "1.33", ".3f")
    row("exit static pressure [Pa]", "p_exit", "1.227e5", ".0f")
    row("isentropic efficiency", "efficiency", "-", ".3f")
    pidx = out / "figures-passage" / "index.md"
    if pidx.exists():
        lines += ["", "### Passage figures", "", pidx.read_text().replace("](", "](figures-passage/")]
    lines.append("")

pair = out / "damping_pair.json"
if pair.exists():
    dj = load(pair)
    fj = load(out / "pair_flow" / "run.json")
    vj = load(out / "pair_vacuum" / "run.json")
    lines += ["## The blade in flow: one coarse pair (`flow.toml`, 4 span x 8 chord blade, coarse passage)", "",
              "The same bending impulse (1 N: the paper's amplitude regime) in vacuum and in the design-point flow; the "
              "in-flow run held the blade while its flow settled, relaxed it in the flow, then impulsed it. Coarse: "
              "a first look at the method, not the paper's numbers (`scripts/paper` runs those).", "",
              "| | vacuum | in flow |", "|---|---|---|"]
    tv = vj.get("steady_tip_normal_displacement_m", {})
    tf = fj.get("steady_tip_normal_displacement_m", {})
    for k in ("leading_edge", "midchord", "trailing_edge"):
        if k in tv and k in tf:
            lines.append(f"| relaxed tip displacement, {k.replace('_', ' ')} [cm] | {tv[k] * 100:.4f} | {tf[k] * 100:.4f} |")
    for m in dj.get("modes", []):
        def v(key):
            x, u = m.get(key), m.get(key + "_uncertainty")
            return "n/a" if x is None else (f"{x:.4g} ± {u:.2g}" if u is not None else f"{x:.4g}")
        lines += [f"| {m['name']}: ζ (paper's method) | {v('zeta_vacuum')} | {v('zeta_flow')} |",
                  f"| {m['name']}: ζ_a = ζ_tot − ζ_v (eq. 22) | | {v('zeta_aero')} |",
                  f"| {m['name']}: ζ_a, matrix pencil | | {v('zeta_aero_alt')} |",
                  f"| {m['name']}: ζ_a, energy the air takes (interface work) | | {v('zeta_aero_interface_work')} |"]
    lines += ["", f"In-flow run: {fj['mesh']['elements']} hexahedra (blade and air), {fj['steps']} steps after the "
              f"impulse, {fj['wall_time_s']:.0f} s wall. Figures 7-13 of the pair: `figures-flow/`.", ""]

timed = [(d.name, load(d / "run.json")) for d in sorted(out.iterdir()) if (d / "run.json").exists()]
if timed:
    lines += ["## Wall time of each run", "",
              "One thread each, DEMO_JOBS at a time, longest first (scripts/demo).", "",
              "| run | case | elements | wall time [s] |", "|---|---|---|---|"]
    for name, j in sorted(timed, key=lambda t: -float(t[1].get("wall_time_s", 0))):
        lines.append(f"| {name} | {Path(j.get('case_file', '')).name} | {j.get('mesh', {}).get('elements', 'n/a')} | "
                     f"{fmt(j.get('wall_time_s'), '.1f')} |")
    lines.append("")

md = sorted(out.glob("modes_*.md"))
if md:
    lines += ["## Full tamale-post tables", ""]
    for f in md:
        lines += [f"### {f.name}", "", f.read_text(), ""]
idx = out / "figures" / "index.md"
if idx.exists():
    lines += ["## Figures", "", idx.read_text().replace("](", "](figures/")]
print("\n".join(lines))
