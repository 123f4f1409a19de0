#!/usr/bin/python3
"""compare_walks.py: several hrom-walk CSVs overlaid in one figure: roll, pitch, and the
EDF forces (total, largest of the four, and each EDF), with the max_force limit drawn.

Usage:
  apps/compare_walks.py A.csv B.csv [...] [--labels "no thrust" "PD"] [--out compare.png]
                        [--max-force N] [--title TEXT] [--quiet]

A run that ends before the longest one (it fell, or was shorter) is marked with an x at
its last sample. Runs with Debian's /usr/bin/python3 and python3-matplotlib. Exit codes:
0 ok, 1 could not write, 2 bad input, 4 matplotlib/numpy missing.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hrom_plot_common as common  # noqa: E402

PROG = "compare_walks"
DEG = 180.0 / math.pi
RUN_COLORS = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:pink",
              "tab:olive", "tab:cyan", "tab:gray")
RUN_STYLES = ("-", "--", "-.", ":")


def parse_args(argv):
    p = argparse.ArgumentParser(prog="compare_walks.py", description=__doc__.split("\n", 1)[1].strip(),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", nargs="+", help="walk CSVs written by hrom-walk --output")
    p.add_argument("--labels", nargs="+", help="one legend label per CSV (default: the file names)")
    p.add_argument("--out", default="compare.png", help="output PNG (default: compare.png)")
    p.add_argument("--max-force", type=float, default=19.6,
                   help="EDF force limit drawn [N] (config thrusters.max_force; default 19.6)")
    p.add_argument("--title", help="figure title")
    p.add_argument("--quiet", "-q", action="store_true", help="no messages on stderr except errors")
    a = p.parse_args(argv)
    if a.labels is not None and len(a.labels) != len(a.csv):
        p.error("--labels: %d label(s) for %d CSV file(s); give one label per CSV" % (len(a.labels), len(a.csv)))
    if not math.isfinite(a.max_force) or a.max_force <= 0:
        p.error("--max-force: %g is not allowed: must be a number > 0 [N]" % a.max_force)
    if not a.out.lower().endswith(".png"):
        p.error("--out: '%s' must end in .png" % a.out)
    return a


def default_label(path):
    stem = os.path.splitext(os.path.basename(path))[0]
    if stem in ("walk", "run"):  # out/pd/walk.csv -> "pd"
        parent = os.path.basename(os.path.dirname(os.path.abspath(path)))
        return parent or stem
    return stem


def main(argv):
    args = parse_args(argv)
    np, plt = common.require_matplotlib(PROG)
    from matplotlib.lines import Line2D
    needed = ["t", "roll", "pitch"] + ["thrust_" + leg for leg in common.LEGS]
    labels = args.labels or [default_label(p) for p in args.csv]
    try:
        runs = [common.read_csv_columns(p, np, required=needed) for p in args.csv]
        out_dir = os.path.dirname(os.path.abspath(args.out))
        common.ensure_dir(out_dir)
    except common.InputError as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return common.EXIT_BAD_INPUT

    t_end = max(float(r["t"][-1]) for r in runs)
    fig = plt.figure(figsize=(14, 13))
    gs = fig.add_gridspec(4, 2, height_ratios=[1, 1, 0.85, 0.85])
    ax_roll, ax_pitch = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])
    ax_total, ax_peak = fig.add_subplot(gs[1, 0]), fig.add_subplot(gs[1, 1])
    ax_edf = [fig.add_subplot(gs[2 + i // 2, i % 2]) for i in range(4)]
    handles = []
    peak_all = 0.0
    for k, (r, label) in enumerate(zip(runs, labels)):
        style = dict(color=RUN_COLORS[k % len(RUN_COLORS)], ls=RUN_STYLES[(k // len(RUN_COLORS)) % 4], lw=1.5)
        t = r["t"]
        thrust = np.stack([r["thrust_" + leg] for leg in common.LEGS], axis=1)
        series = [(ax_roll, r["roll"] * DEG), (ax_pitch, r["pitch"] * DEG),
                  (ax_total, thrust.sum(axis=1)), (ax_peak, thrust.max(axis=1))]
        series += [(ax_edf[i], thrust[:, i]) for i in range(4)]
        ended_early = float(t[-1]) < t_end - 1e-9
        for ax, y in series:
            ax.plot(t, y, **style)
            if ended_early:
                ax.plot([t[-1]], [y[-1]], marker="x", ms=9, mew=2, color=style["color"], ls="")
        peak_all = max(peak_all, float(np.nanmax(thrust)))
        text = label + (" (ends at t = %.2f s)" % t[-1] if ended_early else "")
        handles.append(Line2D([], [], label=text, **style))
    limit_style = dict(color="k", ls="--", lw=1.2)
    for ax in [ax_peak] + ax_edf:
        ax.axhline(args.max_force, **limit_style)
        ax.set_ylim(-0.05 * args.max_force, max(args.max_force, peak_all) * 1.1)
        ax.set_ylabel("thrust T [N]")
    ax_total.axhline(4 * args.max_force, **limit_style)
    ax_total.set_ylim(-0.2 * args.max_force, max(4 * args.max_force, 4 * peak_all) * 1.1)
    ax_total.set_ylabel("total thrust [N]")
    for ax in (ax_roll, ax_pitch):
        ax.axhline(0.0, color="0.5", lw=0.8)
    ax_roll.set_title("Roll angle")
    ax_roll.set_ylabel("roll [deg]")
    ax_pitch.set_title("Pitch angle")
    ax_pitch.set_ylabel("pitch [deg]")
    ax_total.set_title("Total EDF force (sum of the four), limit 4 x max_force = %.3g N" % (4 * args.max_force))
    ax_peak.set_title("Largest of the four EDF forces, limit max_force = %.3g N" % args.max_force)
    for i, leg in enumerate(common.LEGS):
        ax_edf[i].set_title("EDF %s force" % leg)
    for ax in fig.axes:
        ax.set_xlabel("time t [s]")
        ax.set_xlim(0.0, t_end)
    handles.append(Line2D([], [], label="EDF force limit (max_force = %.3g N; total: 4 x)" % args.max_force,
                          **limit_style))
    if any(float(r["t"][-1]) < t_end - 1e-9 for r in runs):
        handles.append(Line2D([], [], color="k", marker="x", ls="", ms=8, mew=2,
                              label="last sample of a run that ended early (fell)"))
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 3), fontsize=10)
    fig.suptitle(args.title or ("Walk comparison: " + " vs ".join(labels)), fontsize=13)
    rows = (len(handles) + 2) // 3
    fig.tight_layout(rect=[0, 0.025 + 0.022 * rows, 1, 0.97])
    try:
        common.save(fig, args.out, plt, args.quiet, PROG)
    except OSError as e:
        sys.stderr.write("%s: error: cannot write %s: %s\n" % (PROG, args.out, e.strerror or e))
        return common.EXIT_FAILURE
    return common.EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
