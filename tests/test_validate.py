"""cfdemrun validate: every case against its reference and band, one report, failures first."""
import re

import pandas as pd
import pytest
from click.testing import CliRunner

from cfdemrun.cli import main
from cfdemrun.engines.cfdem import solver_path
from cfdemrun.studies import validate as v

from small_scenes import needs_liggghts


QUICK = [case.name for case in v.REGISTRY if case.quick]
# The quick cases that run on two ranks: the others (hindered settling's three suspensions the most
# costly, 2 of the 4.5 min) run on one, beside the suite's other worker.
TWO_RANKS = ["dry_collapse", "submerged_conservation", "impulse_wave"]
needs_engines = [needs_liggghts, pytest.mark.engine, pytest.mark.skipif(
    not solver_path().exists(), reason="build/bin/cfdemSolverVOF missing (scripts/build_solver.sh)")]


def with_engines(test):
    for mark in needs_engines:
        test = mark(test)
    return test


@pytest.fixture(scope="module")
def quick_out(tmp_path_factory):
    return tmp_path_factory.mktemp("quick")


def _validate_quick(out, cases) -> tuple[list[str], str]:
    """validate --quick on these cases, merged into the report of the others."""
    cases_args = [a for c in cases for a in ("--case", c)]
    res = CliRunner().invoke(main, ["validate", "--quick", "--out", str(out), *cases_args])
    assert res.exit_code == 0, res.output
    return cases, res.output


@pytest.fixture(scope="module")
def one_rank_cases(quick_out):
    return _validate_quick(quick_out, [c for c in QUICK if c not in TWO_RANKS])


@pytest.fixture(scope="module")
def two_rank_cases(quick_out):
    return _validate_quick(quick_out, TWO_RANKS)


@pytest.mark.parametrize("cases", [
    pytest.param("one_rank_cases", marks=needs_engines),
    pytest.param("two_rank_cases", marks=[*needs_engines, pytest.mark.cores(2)]),
])
def test_the_quick_cases_pass(cases, request):
    names, output = request.getfixturevalue(cases)
    for name in names:  # each case's own line: "  NAME: N of N checks pass (T s)"
        assert re.search(rf"^  {name}: (\d+) of \1 checks pass", output, re.M), output


@pytest.mark.cores(2)
@with_engines
def test_quick_validation_passes_every_case_and_writes_the_report(quick_out, one_rank_cases, two_rank_cases):
    table = pd.read_csv(quick_out / "results.csv")
    assert set(table["case"]) == {case.name for case in v.REGISTRY if case.quick} and table["passed"].all()
    # a suspension settles hindered: slower the denser, with Richardson-Zaki's exponent
    hindered = table[table["case"] == "hindered_settling"]
    speeds = hindered[hindered["quantity"].str.startswith("settling speed")]["measured"]
    assert len(speeds) == 3 and speeds.is_monotonic_decreasing
    n = hindered[hindered["quantity"].str.startswith("Richardson-Zaki")].iloc[0]
    assert n["low"] < n["measured"] < n["high"]
    # the DEM contact law against Hertz: restitution as set, contact time as the theory's
    contact = table[table["case"] == "dem_contact"].set_index("quantity")
    assert contact.loc["restitution", "measured"] == pytest.approx(0.9, rel=0.03)
    report = (quick_out / "report.md").read_text()
    assert f"{len(table)} of {len(table)} checks pass" in report and "commit" in report
    assert ("run by --full only: dry_slide, heap_at_rest, fluidisation, dambreak_lobovsky, submerged_collapse, submerged_slide, static_bed, loose_dense, impulse_slide" in report
            and "hindered_settling: PASS (4/4)" in report)
    assert "still_water: PASS (3/3)" in report
    for figure in table["figure"].dropna():
        assert (quick_out / figure).exists(), figure
    assert "<table" in (quick_out / "report.html").read_text()


def test_a_failed_check_is_shown_first_and_red_and_fails_the_command(tmp_path, monkeypatch):
    def fake(out, quick):
        return [v.Check("fake", "inside", 1.0, 1.0, 0.9, 1.1, "-", "a formula"),
                v.Check("fake", "outside", 2.0, 1.0, 0.9, 1.1, "-", "a formula"),
                v.Check("fake", "known", 3.0, 1.0, 0.9, 1.1, "-", "a formula", known_failure="issue 99")]

    monkeypatch.setattr(v, "REGISTRY", [v.Case("fake", "a case that fails", fake)])
    res = CliRunner().invoke(main, ["validate", "--out", str(tmp_path)])
    assert res.exit_code == 1, res.output
    table = pd.read_csv(tmp_path / "results.csv", keep_default_na=False)
    assert list(table["quantity"]) == ["known", "outside", "inside"]  # known failures, failures, passes
    html = (tmp_path / "report.html").read_text()
    assert html.count("color:red") == 2 and "known: issue 99" in html
    monkeypatch.setattr(v, "REGISTRY", [v.Case("fake", "only a known failure", lambda out, quick: [fake(out, quick)[2]])])
    assert CliRunner().invoke(main, ["validate", "--out", str(tmp_path / "k")]).exit_code == 0  # reported, not failed


def test_one_case_run_again_replaces_its_rows_and_keeps_the_others_with_the_run_that_made_them(tmp_path, monkeypatch):
    measured = {"a": 1.0, "b": 1.0}

    def case(name):
        return lambda out, quick: [v.Check(name, "x", measured[name], 1.0, 0.9, 1.1, "-", "a formula")]

    monkeypatch.setattr(v, "REGISTRY", [v.Case("a", "first", case("a")), v.Case("b", "second", case("b")),
                                        v.Case("c", "costly", case("a"), quick=False)])
    monkeypatch.setattr(v, "run_stamp", lambda quick: "--quick, day 1, commit one, here")
    assert CliRunner().invoke(main, ["validate", "--out", str(tmp_path)]).exit_code == 0
    measured.update(a=5.0, b=2.0)  # a would fail now: it is not run again, b is
    monkeypatch.setattr(v, "run_stamp", lambda quick: "--quick, day 2, commit two, here")
    res = CliRunner().invoke(main, ["validate", "--out", str(tmp_path), "--case", "b"])
    assert res.exit_code == 1, res.output  # b's own failure, not a's
    table = pd.read_csv(tmp_path / "results.csv").set_index("case")
    assert table.loc["a", "measured"] == 1.0 and table.loc["a", "run"].startswith("--quick, day 1")
    assert table.loc["b", "measured"] == 2.0 and table.loc["b", "run"].startswith("--quick, day 2")
    report = (tmp_path / "report.md").read_text()
    assert "- --quick, day 1, commit one, here: a" in report and "- --quick, day 2, commit two, here: b" in report
    assert "run by --full only: c" in report


def test_an_unknown_case_or_a_full_only_one_in_quick_is_refused_in_one_line_each(tmp_path):
    res = CliRunner().invoke(main, ["validate", "--out", str(tmp_path), "--case", "nonesuch", "--case", "dry_slide"])
    assert res.exit_code == 2
    lines = res.output.strip().splitlines()
    assert len(lines) == 2 and "unknown case 'nonesuch'; the cases: dem_contact, " in lines[0]
    assert "dry_slide is run by --full only" in lines[1]
    assert not (tmp_path / "results.csv").exists()
