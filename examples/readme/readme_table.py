#!/usr/bin/env python3
"""The README's "Measured: steady-state rheology" table, from the `densa collect` table of
examples/readme/readme_table.toml.

    readme_table.py TABLE.csv                 print the table and the sentence below it
    readme_table.py TABLE.csv --update FILE   replace them in FILE between the markers
    readme_table.py TABLE.csv --check FILE    exit 1 if FILE's text differs from TABLE's

The markers are the lines `<!-- readme_table: begin -->` and `<!-- readme_table: end -->`.
A quantity without data prints "n/a"; an error bar whose blocking reached no plateau (a lower
bound, `<q>_plateau` false) is marked "*"; a run that is not `done` is an error (exit 2).
"""
import argparse
import csv
import math
import sys

BEGIN = "<!-- readme_table: begin -->"
END = "<!-- readme_table: end -->"

NOTE = ("\n\\* the blocking analysis reached no plateau: the error bar is a lower bound "
        "([Error bars](#error-bars)).\n")

HEADER = ("| φ | μ_p | lubrication | activity (C_a, F_a, τ_p) | η_r | η_r^c | η_r^h | P | z | n_fc "
          "| μ | Θ_s |\n|---|---|---|---|---|---|---|---|---|---|---|---|")


def number(row, key):
    """The float in column key, NaN for an empty cell or a missing column."""
    text = row.get(key, "")
    return float(text) if text not in ("", None) else math.nan


def with_error(mean, err, lower_bound=False):
    """mean ± err with err to two significant digits and mean to the same decimal place; "*"
    after an error bar that is a lower bound."""
    if math.isnan(mean):
        return "n/a"
    if math.isnan(err) or err <= 1e-12 * abs(mean):   # a constant (rounding noise only)
        return f"{mean:.3g}"
    mark = "*" if lower_bound else ""
    place = 1 - int(math.floor(math.log10(abs(err))))
    if place <= 0:
        return f"{round(mean, place):.0f} ± {round(err, place):.0f}{mark}"
    return f"{mean:.{place}f} ± {err:.{place}f}{mark}"


def plain(mean, digits=3):
    """mean to `digits` significant digits, n/a without data."""
    if math.isnan(mean):
        return "n/a"
    return f"{mean:.{digits}g}"


def scientific(mean):
    """mean as 9.8e-4 (two significant digits), n/a without data."""
    if math.isnan(mean):
        return "n/a"
    return f"{mean:.1e}".replace("e-0", "e-").replace("e+0", "e")


def activity(row):
    ca = number(row, "active.fraction")
    if math.isnan(ca) or ca == 0.0:
        return "–"
    return f"{ca:g}, {number(row, 'active.force'):g}, {number(row, 'active.persistence'):g}"


def lubrication(row):
    return "on" if row.get("lubrication.enabled", "true").lower() in ("true", "1") else "off"


def table_row(row):
    q = {k: (number(row, f"{k}_mean"), number(row, f"{k}_err"),
             row.get(f"{k}_plateau", "") == "false")
         for k in ("eta_r", "eta_r_contact", "eta_r_hydro", "pressure", "z", "n_fc", "mu",
                   "theta_s")}
    cells = [f"{number(row, 'system.phi'):.2f}", f"{number(row, 'contact.friction'):g}",
             lubrication(row), activity(row), with_error(*q["eta_r"]),
             with_error(*q["eta_r_contact"]), with_error(*q["eta_r_hydro"]),
             scientific(q["pressure"][0]), plain(q["z"][0]), plain(q["n_fc"][0]),
             plain(q["mu"][0]), plain(q["theta_s"][0])]
    return "| " + " | ".join(cells) + " |"


def find(rows, phi, friction, lub, active):
    for row in rows:
        if (abs(number(row, "system.phi") - phi) < 1e-9
                and number(row, "contact.friction") == friction and lubrication(row) == lub
                and (activity(row) != "–") == active):
            return row
    return None


def comparison(rows):
    """The sentence under the table: the active φ = 0.56 state against the passive ones."""
    passive = find(rows, 0.56, 1.0, "on", False)
    act = find(rows, 0.56, 1.0, "on", True)
    low = find(rows, 0.49, 1.0, "on", False)
    if passive is None or act is None or low is None:
        return ""
    eta = [number(r, "eta_r_mean") for r in (passive, act, low)]
    nfc = [number(r, "n_fc_mean") for r in (passive, act)]
    return (f"The active suspension at φ = 0.56 ((C_a, F_a, τ_p) = ({activity(act)})) has "
            f"η_r = {eta[1]:.3g}, "
            f"{eta[0] / eta[1]:.2g} times less than the passive one ({eta[0]:.3g}), with "
            f"n_fc = {nfc[1]:.3g} frictional contacts per particle against {nfc[0]:.3g}; "
            "the passive "
            f"φ = 0.49 has η_r = {eta[2]:.3g}: the paper's Fig. 3(d)–(e) pair, drawn in "
            "`docs/figures/fig3de_side_by_side.png`.")


def render(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"readme_table.py: {path}: no runs")
    for row in rows:
        if row.get("status") != "done":
            print(f"readme_table.py: {path}: run {row.get('dir')} is '{row.get('status')}', "
                  "not done", file=sys.stderr)
            sys.exit(2)
    lines = [HEADER] + [table_row(r) for r in rows]
    sentence = comparison(rows)
    note = NOTE if any("*" in line for line in lines[1:]) else ""
    return "\n".join(lines) + "\n" + note + ("\n" + sentence + "\n" if sentence else "")


def splice(text, block, path):
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        print(f"readme_table.py: {path}: needs one '{BEGIN}' line and one '{END}' line after it",
              file=sys.stderr)
        sys.exit(2)
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return head + BEGIN + "\n" + block + END + tail


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table", help="densa collect table of examples/readme/readme_table.toml")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--update", metavar="FILE",
                       help="replace the block between the markers in FILE")
    group.add_argument("--check", metavar="FILE", help="exit 1 if FILE's block differs")
    args = parser.parse_args(argv)
    block = render(args.table)
    if args.update is None and args.check is None:
        sys.stdout.write(block)
        return 0
    path = args.update or args.check
    with open(path) as f:
        text = f.read()
    new = splice(text, block, path)
    if args.check:
        if new != text:
            print(f"readme_table.py: {path}'s table differs from {args.table}; regenerate it with "
                  f"examples/readme/readme_table.py {args.table} --update {path}", file=sys.stderr)
            return 1
        return 0
    with open(path, "w") as f:
        f.write(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
