"""The validation's report: report.md and report.html of the checks' table (its order kept), with the
commit, the machine and the figures."""
from __future__ import annotations

import html
import os
import platform
import re
import subprocess
import time
from pathlib import Path

import pandas as pd

from .checks import CHECKOUT, Case


def _machine() -> str:
    return f"{platform.node()}, {platform.processor() or platform.machine()}, {os.cpu_count()} cores"


RUNS = ("cfdemrun", "case_templates", "solvers")


def _commit() -> str:
    """The checkout's commit, "-dirty" where what runs (the package, the templates, the solver) differs
    from it; the docs do not count."""
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=CHECKOUT, capture_output=True, text=True, check=True).stdout.strip()

    try:
        return git("rev-parse", "--short", "HEAD") + ("-dirty" if git("status", "--porcelain", "--untracked-files=no", *RUNS)
                                                      else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _fmt(x: float) -> str:
    return "nan" if x != x else f"{x:.4g}"


def run_stamp(quick: bool) -> str:
    """What made a row: the mode, when, the commit, the machine."""
    return (f"{'--quick' if quick else '--full'}, {time.strftime('%Y-%m-%d %H:%M')}, commit {_commit()}, "
            f"{_machine()}")


def earlier_rows(out: Path, cases: set[str]) -> pd.DataFrame:
    """The rows of these cases in out's results.csv, each with the run that made it; a table
    written before rows carried it has its run in report.md's first line."""
    path = out / "results.csv"
    if not path.exists():
        return pd.DataFrame()
    texts = ("unit", "source", "figure", "known_failure")
    table = pd.read_csv(path, dtype=dict.fromkeys(texts, str))
    table[list(texts)] = table[list(texts)].fillna("")
    if "run" not in table:
        report = out / "report.md"
        head = re.search(r"cfdemrun validate (--\w+): .*?checks pass; ([^;\n]+)",
                         report.read_text() if report.exists() else "")
        table["run"] = f"{head[1]}, {head[2]}" if head else "unknown"
    return table[table["case"].isin(cases)]


def _write_reports(out: Path, table: pd.DataFrame, missing: list[Case]) -> None:
    """missing: the registry's cases without a row (run by --full only, or not yet run into out)."""
    passing = f"{int(table['passed'].sum())} of {len(table)} checks pass"
    runs = sorted(set(table["run"]), key=lambda run: run.split(", ")[1:2])  # by date
    if len(runs) == 1:
        mode, when = runs[0].split(", ", 1)
        head = f"cfdemrun validate {mode}: {passing}; {when}"
    else:  # assembled from runs of some cases each (validate --case)
        head = f"cfdemrun validate: {passing}; the cases as last run:\n" + "".join(
            f"\n- {run}: " + ", ".join(dict.fromkeys(table.loc[table["run"] == run, "case"])) for run in runs)
    if missing and all(run.startswith("--quick") for run in runs):
        head += "\n\nrun by --full only: " + ", ".join(case.name for case in missing)
    elif missing:
        head += "\n\nnot run into this report yet: " + ", ".join(case.name for case in missing)
    cases = [f"{c}: {'PASS' if g['passed'].all() else 'FAIL'} ({int(g['passed'].sum())}/{len(g)})"
             for c, g in table.groupby("case", sort=False)]
    head += "\n\n" + " | ".join(cases)
    rows = ["| | case | quantity | measured | reference | band | unit |", "|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        mark = "PASS" if r.passed else ("FAIL (known: " + r.known_failure + ")" if r.known_failure else "FAIL")
        rows.append(f"| {mark} | {r.case} | {r.quantity} | {_fmt(r.measured)} | {_fmt(r.reference)} | "
                    f"{_fmt(r.low)} - {_fmt(r.high)} | {r.unit} |")
    figures = list(dict.fromkeys(f for f in table["figure"] if f))
    md = [f"# Validation\n\n{head}\n", *rows, "", "## References", ""]
    md += [f"- {r.case}, {r.quantity}: {r.source}" for r in table.itertuples()]
    md += ["", "## Figures", ""] + [f"![{f}]({f})" for f in figures]
    (out / "report.md").write_text("\n".join(md) + "\n")
    cells = "".join(
        f"<tr style='color:{'black' if r.passed else 'red'}'><td>{'PASS' if r.passed else 'FAIL'}"
        f"{html.escape(' (known: ' + r.known_failure + ')') if r.known_failure else ''}</td><td>{html.escape(r.case)}</td>"
        f"<td>{html.escape(r.quantity)}</td><td>{_fmt(r.measured)}</td><td>{_fmt(r.reference)}</td>"
        f"<td>{_fmt(r.low)} - {_fmt(r.high)}</td><td>{html.escape(r.unit)}</td></tr>" for r in table.itertuples())
    imgs = "".join(f"<figure><img src='{html.escape(f)}' width='640'><figcaption>{html.escape(f)}</figcaption></figure>"
                   for f in figures)
    (out / "report.html").write_text(
        f"<!doctype html><html><head><meta charset='utf-8'><title>cfdemrun validation</title></head><body>"
        f"<h1>Validation</h1><p>{html.escape(head).replace(chr(10) * 2, '</p><p>').replace(chr(10), '<br>')}</p><table border='1' cellpadding='4'>"
        f"<tr><th></th><th>case</th><th>quantity</th><th>measured</th><th>reference</th><th>band</th><th>unit</th></tr>"
        f"{cells}</table>{imgs}</body></html>\n")
