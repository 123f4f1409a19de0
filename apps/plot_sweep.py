#!/usr/bin/python3
"""plot_sweep.py: a heatmap of one summary key of a sweep over two swept keys.

Usage:
  apps/plot_sweep.py DIR/sweep.csv [DIR2/sweep.csv ...] --x KEY --y KEY --value SUMMARY_KEY
                     [--out heatmap.png] [--label TEXT ...] [--where KEY=VALUE ...]
                     [--agg mean|min|max] [--vmin V] [--vmax V] [--title TEXT] [--quiet]

e.g. apps/plot_sweep.py out/sweep/sweep.csv --x terrain.width --y thrusters.max_force --value fell
Several sweep.csv files (e.g. the same grid under two controllers) are drawn side by
side, one panel each, titled by --label (one per file, in order; default: the file's
folder name).
Booleans (fell) are drawn as 0/1 (1 = true), empty cells (e.g. fall_time_s of a run that
walked) as blank. A cell whose runs all ended without a converged optimal plan (exit_code 4:
no walk) says "no plan"; a cell with runs that fell (exit_code 3) says so under its value. When the sweep has more swept keys than --x and --y, pick a slice with
--where KEY=VALUE or combine the runs of each cell with --agg (default mean; the title
says so). Runs with Debian's /usr/bin/python3 and python3-matplotlib. Exit codes: 0 ok,
1 could not write, 2 bad input, 4 matplotlib/numpy missing.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hrom_plot_common as common  # noqa: E402

PROG = "plot_sweep"
# Units of the config keys people sweep most (docs/config.md has them all); others: none shown.
KEY_UNITS = {
    "terrain.width": "m", "terrain.height": "m", "thrusters.max_force": "N", "gait.velocity": "m/s",
    "gait.swing_time": "s", "gait.pause_time": "s", "gait.step_height": "m", "gait.lateral_clearance": "m",
    "gait.stance_width": "m", "body.mass": "kg", "ground.stiffness": "N/m", "ground.damping": "N s/m",
    "ground.mu_coulomb": "-", "ground.mu_static": "-", "pd.lift_share": "-", "sim.duration": "s", "sim.dt": "s",
    "thrusters.torque_coefficient": "N m/N", "legs.nominal_length": "m", "legs.length_rate_max": "m/s",
}
SUMMARY_UNITS = {"fell": "1 = fell, 0 = walked", "exit_code": "-", "steps": "-", "feet_off_path": "-",
                 "thrust_saturated_fraction": "-", "realtime_factor": "-"}
META_COLUMNS = ("exit_code", "run")
FELL, NO_PLAN = "3", "4"  # apps/sweep's exit_code of a run that fell, of one without a converged plan


def unit_of_summary(key):
    if key in SUMMARY_UNITS:
        return SUMMARY_UNITS[key]
    for suffix, unit in (("_mps", "m/s"), ("_deg", "deg"), ("_m", "m"), ("_N", "N"), ("_s", "s")):
        if key.endswith(suffix):
            return unit
    return None


def label(key, unit):
    return "%s [%s]" % (key, unit) if unit else key


def parse_args(argv):
    p = argparse.ArgumentParser(prog="plot_sweep.py", description=__doc__.split("\n", 1)[1].strip(),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", nargs="+", help="sweep.csv written by apps/sweep (several: one panel each)")
    p.add_argument("--label", action="append", default=[], metavar="TEXT",
                   help="panel title of each CSV, in order (default: the CSV's folder name)")
    p.add_argument("--x", required=True, help="swept key on the x axis")
    p.add_argument("--y", required=True, help="swept key on the y axis")
    p.add_argument("--value", required=True, help="summary key drawn as colour, e.g. fell, distance_m")
    p.add_argument("--out", default="heatmap.png", help="output PNG (default: heatmap.png)")
    p.add_argument("--where", action="append", default=[], metavar="KEY=VALUE",
                   help="keep only the runs with this swept value (repeatable)")
    p.add_argument("--agg", choices=("mean", "min", "max"), default="mean",
                   help="how runs falling into one cell are combined (default: mean)")
    p.add_argument("--vmin", type=float, help="value at the bottom of the colour scale (default: the smallest)")
    p.add_argument("--vmax", type=float, help="value at the top of the colour scale (default: the largest)")
    p.add_argument("--title", help="figure title")
    p.add_argument("--quiet", "-q", action="store_true", help="no messages on stderr except errors")
    a = p.parse_args(argv)
    if not a.out.lower().endswith(".png"):
        p.error("--out: '%s' must end in .png" % a.out)
    if a.vmin is not None and a.vmax is not None and not a.vmin < a.vmax:
        p.error("--vmin %g is not below --vmax %g" % (a.vmin, a.vmax))
    if a.label and len(a.label) != len(a.csv):
        p.error("--label: %d given for %d CSV files; give one per file or none" % (len(a.label), len(a.csv)))
    return a


def to_number(text):
    t = text.strip().lower()
    if t == "true":
        return 1.0
    if t == "false":
        return 0.0
    if t in ("", "null", "none"):
        return math.nan
    return float(text)


def sort_values(vals):
    try:
        return sorted(vals, key=float)
    except ValueError:
        return sorted(vals)


class Table:
    """One sweep.csv reduced to a grid of cells over (--x, --y)."""


def load_table(path, args, np):
    """Read, check and grid one sweep.csv; raises common.InputError naming the file."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise common.InputError("%s: cannot read: %s" % (path, e.strerror or e))
    except UnicodeDecodeError as e:
        raise common.InputError("%s: not a text CSV (a byte that is not UTF-8 at offset %d)" % (path, e.start))
    except csv.Error as e:
        raise common.InputError("%s: not a CSV: %s" % (path, e))
    if not rows:
        raise common.InputError("%s: no data rows" % path)
    columns = list(rows[0].keys())
    for opt, key in (("--x", args.x), ("--y", args.y), ("--value", args.value)):
        if key not in columns:
            raise common.InputError("%s: %s: no column '%s'; the columns are: %s"
                                    % (path, opt, key, ", ".join(columns)))
    if args.x == args.y:
        raise common.InputError("--x and --y are both '%s'; give two different swept keys" % args.x)
    swept = columns[:columns.index("controller")] if "controller" in columns else [args.x, args.y]
    for w in args.where:
        k, sep, v = w.partition("=")
        if not sep or k not in columns:
            raise common.InputError("--where '%s': not KEY=VALUE with KEY a column of %s" % (w, path))
        rows = [r for r in rows if r[k] == v or (_float_eq(r[k], v))]
        if not rows:
            raise common.InputError("%s: --where '%s': no run has this value" % (path, w))
    try:
        vals = [to_number(r[args.value]) for r in rows]
    except ValueError:
        raise common.InputError("%s: --value %s: the column is not numeric or true/false (e.g. '%s')"
                                % (path, args.value, rows[0][args.value]))
    t = Table()
    t.xs, t.ys = sort_values({r[args.x] for r in rows}), sort_values({r[args.y] for r in rows})
    cells, codes = {}, {}
    for r, v in zip(rows, vals):
        cells.setdefault((r[args.x], r[args.y]), []).append(v)
        codes.setdefault((r[args.x], r[args.y]), set()).add((r.get("exit_code") or "").strip())
    agg = {"mean": np.nanmean, "min": np.nanmin, "max": np.nanmax}[args.agg]
    t.grid = np.full((len(t.ys), len(t.xs)), np.nan)
    t.count = np.zeros((len(t.ys), len(t.xs)), dtype=int)
    t.codes = {(t.ys.index(y), t.xs.index(x)): c for (x, y), c in codes.items()}
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN cells stay NaN
        for (x, y), v in cells.items():
            t.grid[t.ys.index(y), t.xs.index(x)] = agg(np.array(v))
            t.count[t.ys.index(y), t.xs.index(x)] = len(v)
    t.combined = t.count.max() > 1
    t.others = [k for k in swept if k not in (args.x, args.y)]
    present = [r[args.value].strip().lower() for r in rows if r[args.value].strip()]
    t.is_bool = args.value == "fell" or bool(present) and all(v in ("true", "false") for v in present)
    return t


def draw_panel(fig, ax, t, args, np, plt, panel_title):
    """One heatmap of table t on ax."""
    from matplotlib import colors
    grid, count, xs, ys, is_bool, combined = t.grid, t.count, t.xs, t.ys, t.is_bool, t.combined
    if is_bool and not combined:
        cmap = colors.ListedColormap(["#4daf4a", "#e41a1c"])
        cmap.set_bad("0.85")
        ax.imshow(grid, origin="lower", cmap=cmap, vmin=0, vmax=1, aspect="auto")
    else:
        cmap = plt.get_cmap("RdYlGn_r" if is_bool else "viridis").copy()
        cmap.set_bad("0.85")
        im = ax.imshow(grid, origin="lower", cmap=cmap, aspect="auto",
                       vmin=0 if is_bool else args.vmin, vmax=1 if is_bool else args.vmax)
        cb = fig.colorbar(im, ax=ax)
        what = ("fraction of runs with %s = true" % args.value) if is_bool else args.value
        cb.set_label(label(what if not combined or is_bool else "%s of %s" % (args.agg, args.value),
                           None if is_bool else unit_of_summary(args.value)))
    finite = grid[np.isfinite(grid)]
    # The colour scale's ends, for the text colour: dark cells get white text.
    lo = args.vmin if args.vmin is not None else (finite.min() if finite.size else 0.0)
    hi = args.vmax if args.vmax is not None else (finite.max() if finite.size else 0.0)
    span = hi - lo
    for iy in range(len(ys)):
        for ix in range(len(xs)):
            v = grid[iy, ix]
            codes = t.codes.get((iy, ix), set())
            if count[iy, ix] == 0:
                text = "no run"
            elif codes == {NO_PLAN}:
                text = "no plan"
            elif not np.isfinite(v):
                text = "none"
            elif is_bool and not combined:
                text = "fell" if (args.value == "fell" and v > 0.5) else ("walked" if args.value == "fell" else
                                                                           ("true" if v > 0.5 else "false"))
            else:
                text = "%.3g" % v
            if FELL in codes and args.value != "fell" and np.isfinite(v):
                text += "\nfell"
            if combined and count[iy, ix] > 0:
                text += "\n(n=%d)" % count[iy, ix]
            dark = is_bool or (finite.size and span > 0 and (v - lo) / span < 0.45)
            ax.text(ix, iy, text, ha="center", va="center", fontsize=9,
                    color="white" if dark and np.isfinite(v) else "black")
    ax.set_xticks(range(len(xs)))
    ax.set_xticklabels(xs)
    ax.set_yticks(range(len(ys)))
    ax.set_yticklabels(ys)
    ax.grid(False)
    ax.set_xlabel(label(args.x, KEY_UNITS.get(args.x)))
    ax.set_ylabel(label(args.y, KEY_UNITS.get(args.y)))
    sub = []
    if args.where:
        sub.append("where " + ", ".join(args.where))
    if combined:
        sub.append("%s over %s" % (args.agg, ", ".join(k for k in t.others if k not in
                                                         [w.partition("=")[0] for w in args.where]) or "repeats"))
    ax.set_title(panel_title + ("\n(" + "; ".join(sub) + ")" if sub else ""))


def main(argv):
    args = parse_args(argv)
    np, plt = common.require_matplotlib(PROG)
    try:
        tables = [load_table(path, args, np) for path in args.csv]
    except common.InputError as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return common.EXIT_BAD_INPUT

    n = len(tables)
    nx = max(len(t.xs) for t in tables)
    ny = max(len(t.ys) for t in tables)
    fig, axes = plt.subplots(1, n, squeeze=False,
                             figsize=(n * max(6.0, 1.1 * nx + 3.5) - (n - 1) * 2.0, max(4.5, 0.7 * ny + 3.0)))
    unit = unit_of_summary(args.value)
    is_bool = all(t.is_bool for t in tables)
    title = args.title or "Sweep: %s%s over %s and %s" % (
        args.value, " [%s]" % unit if unit and not is_bool else "", args.x, args.y)
    for k, (t, ax) in enumerate(zip(tables, axes[0])):
        if n == 1:
            panel_title = title
        else:
            panel_title = args.label[k] if args.label else os.path.basename(os.path.dirname(os.path.abspath(args.csv[k])))
        draw_panel(fig, ax, t, args, np, plt, panel_title)
    if n > 1:
        fig.suptitle(title)
    if is_bool and not any(t.combined for t in tables):
        from matplotlib.patches import Patch
        name = "fell" if args.value == "fell" else args.value
        axes[0][-1].legend(handles=[Patch(color="#4daf4a", label="%s = false (0)" % name),
                                    Patch(color="#e41a1c", label="%s = true (1)" % name)],
                           loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    fig.tight_layout()
    try:
        common.ensure_dir(os.path.dirname(os.path.abspath(args.out)))
        common.save(fig, args.out, plt, args.quiet, PROG)
    except (OSError, common.InputError) as e:
        sys.stderr.write("%s: error: cannot write %s: %s\n" % (PROG, args.out, e))
        return common.EXIT_FAILURE
    return common.EXIT_OK


def _float_eq(a, b):
    try:
        return float(a) == float(b)
    except ValueError:
        return False


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
