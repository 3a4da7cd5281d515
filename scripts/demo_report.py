#!/usr/bin/env python3
"""Assembles out/demo/report.md from the run directories and tamale-post's JSON (no analysis of its own)."""
import json
import sys
from pathlib import Path

out = Path(sys.argv[1])
wall_s, fig_s = sys.argv[2], sys.argv[3]
PAPER_T2 = {0: (1110, 10, 2590, 30), 10000: (1160, 31, 2610, 35), 20000: (1310, 13, 2670, 21)}
PAPER_T3 = {"leading_edge": 0.0059, "midchord": 0.0036, "trailing_edge": 0.0008}


def load(p):
    return json.loads(Path(p).read_text())


def mode(runs_json, run_index, name):
    runs = runs_json.get("runs", [runs_json])
    for m in runs[run_index]["modes"]:
        if m.get("name") == name:
            return m
    return None


def fmt(x, spec=".4g"):
    return "n/a" if x is None else format(x, spec)


bend, tors, hg = load(out / "modes_bending.json"), load(out / "modes_torsion.json"), load(out / "modes_hourglass.json")
lines = ["# tamale demo: the reference blade in vacuum and the steady passage flow", ""]
first = load(out / "vacuum_bending_0rpm" / "run.json")
lines += [f"tamale {first['version']}; case `{first['case_file']}` (sha256 `{first['case_sha256'][:16]}…`); "
          f"mesh {first['mesh']['elements']} hexahedra, {first['mesh']['nodes']} nodes; total wall time {wall_s} s "
          f"(figures {fig_s} s).", ""]
lines += ["## Table 2: natural frequencies (tamale-post modes: mean spacing of the filtered peaks and troughs)", "",
          "| rpm | bending [Hz] | std [Hz] | paper [Hz] | torsion [Hz] | std [Hz] | paper [Hz] |", "|---|---|---|---|---|---|---|"]
for i, rpm in enumerate((0, 10000, 20000)):
    b, t = mode(bend, i, "bending"), mode(tors, i, "torsion")
    pb, psb, pt, pst = PAPER_T2[rpm]
    lines.append(f"| {rpm} | {fmt(b and b['frequency_hz'], '.1f')} | {fmt(b and b['frequency_std_hz'], '.1f')} | {pb} ± {psb} "
                 f"| {fmt(t and t['frequency_hz'], '.1f')} | {fmt(t and t['frequency_std_hz'], '.1f')} | {pt} ± {pst} |")
lines += ["", "## Table 3 (vacuum column): steady tip displacement normal to the chord at 20,000 rpm", "",
          "| position | tamale [cm] | paper [cm] |", "|---|---|---|"]
steady = load(out / "vacuum_bending_20000rpm" / "run.json")
for k, v in steady["steady_tip_normal_displacement_m"].items():
    lines.append(f"| {k.replace('_', ' ')} | {v * 100:.4f} | {PAPER_T3[k]} |")
rx = steady["relax"]
lines += ["", f"Dynamic relaxation: {'converged' if rx['converged'] else 'NOT converged'} after {rx['stops']} kinetic-energy "
          f"stops, {rx['steps']} steps, {rx['time_s'] * 1e3:.2f} ms simulated (peak ratio {rx['final_peak_ratio']:.2e}).", ""]
lines += ["## In-vacuum damping ζ_v at 20,000 rpm (combined impulse) for both hourglass forms", "",
          "| hourglass | mode | frequency [Hz] | ζ_v (envelope, paper's method) | ± | ζ_v (matrix pencil) | ± | paper ζ_v |",
          "|---|---|---|---|---|---|---|---|"]
for i, label in enumerate(("viscous, eq. (15), Q_hg = 0.10", "stiffness (bending-calibrated), Q = 0.10")):
    for name, paper in (("bending", 0.00207), ("torsion", 0.0210)):
        m = mode(hg, i, name)
        if m:
            lines.append(f"| {label} | {name} | {m['frequency_hz']:.1f} | {fmt(m['zeta'])} | {fmt(m.get('zeta_uncertainty'))} "
                         f"| {fmt(m.get('zeta_alt'))} | {fmt(m.get('zeta_alt_uncertainty'))} | {paper} |")
passage = out / "passage_steady" / "run.json"
if passage.exists():
    pj = load(passage)
    avg = pj["time_average"]
    lines += ["", "## Steady design-point flow through one passage (rigid blade, `steady.toml`)", "",
              f"{pj['mesh']['elements']} air hexahedra, {pj['steps']} steps to t = {pj['t_end_s'] * 1e3:.1f} ms in "
              f"{pj['wall_time_s']:.0f} s on {pj['threads']} threads; converged by the residual criterion: "
              f"{'yes' if pj['converged'] else 'no'}. Means over {avg['from_s'] * 1e3:.2f}-{avg['to_s'] * 1e3:.2f} ms "
              f"(run.json time_average), range in brackets:", "",
              "| | tamale | paper |", "|---|---|---|"]
    def row(label, key, paper, spec):
        a = avg[key]
        lines.append(f"| {label} | {format(a['mean'], spec)} ({format(a['min'], spec)}-{format(a['max'], spec)}) | {paper} |")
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
lines += ["", "## Full tamale-post tables", ""]
for f in ("modes_bending.md", "modes_torsion.md", "modes_hourglass.md"):
    lines += [f"### {f}", "", (out / f).read_text(), ""]
idx = out / "figures" / "index.md"
if idx.exists():
    lines += ["## Figures", "", idx.read_text().replace("](", "](figures/")]
print("\n".join(lines))
