"""The audit of the report (robotlab.course.errata): every proof holds, and the audit items cover
every line of the listings (the transcriptions in robotlab_tools/report/listings/) and every
display formula.

The formula count per section is checked against the report's text where it is found
(``ROBOTLAB_REPORT`` or ``../shared/report/`` beside the repository or its worktree parent).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from robotlab.course import errata, errata_proofs
from robotlab_tools import ROOT

LISTING_DIR = ROOT / "robotlab_tools" / "report" / "listings"
ID = re.compile(r"^[1-4]\.[MGFT][1-9][0-9]*$")


def listing_lines(name: str) -> dict[int, str]:
    text = (LISTING_DIR / name).read_text(encoding="utf-8").split("\n")
    return {n: line for n, line in enumerate(text, 1) if line.strip()}


def normalized(text: str) -> str:
    return " ".join(text.split())


def report_text() -> str | None:
    candidates = [os.environ.get("ROBOTLAB_REPORT", "")]
    candidates += [str(base / "shared" / "report") for base in (ROOT.parent, ROOT.parent.parent)]
    for folder in filter(None, candidates):
        found = sorted(Path(folder).glob("*.txt")) if Path(folder).is_dir() else []
        if found:
            return found[0].read_text(encoding="utf-8")
    return None


@pytest.mark.parametrize("entry", [i for i in errata.AUDIT if i.proof], ids=lambda i: i.id)
def test_every_proof_holds(entry):
    evidence = entry.proof()
    assert isinstance(evidence, errata_proofs.Evidence)
    assert evidence.holds, f"{entry.id}: {evidence.summary}"


def test_every_mistake_has_a_proof_and_a_correction():
    for entry in errata.errata():
        assert entry.proof is not None, entry.id
        assert entry.correct and entry.why, entry.id


def test_ids_are_unique_and_say_where():
    ids = [i.id for i in errata.AUDIT]
    assert len(ids) == len(set(ids))
    assert all(ID.match(i) for i in ids), [i for i in ids if not ID.match(i)]
    assert {i.verdict for i in errata.AUDIT} <= set(errata.VERDICTS)
    for entry in errata.AUDIT:
        if entry.listing:
            assert entry.id[2] in "MG", entry.id
        if entry.formulas:
            assert entry.id[2] == "F" and entry.id[0] == entry.formulas[0][0], entry.id


def test_listings_are_the_transcriptions():
    assert set(errata.LISTINGS) == {path.name for path in LISTING_DIR.glob("*.m")}


@pytest.mark.parametrize("name", sorted(errata.LISTINGS))
def test_every_listing_line_is_audited(name):
    lines = listing_lines(name)
    covered = {n for entry in errata.AUDIT if entry.listing == name for n in entry.lines}
    assert covered == set(lines), (f"{name}: not audited {sorted(set(lines) - covered)}, "
                                   f"no such line {sorted(covered - set(lines))}")


def test_listing_quotes_are_the_listing():
    """Each code item quotes its own lines (pieces between '…' appear in them, verbatim up to
    whitespace)."""
    for entry in errata.AUDIT:
        if entry.listing:
            lines = listing_lines(entry.listing)
            text = normalized(" ".join(lines[n] for n in entry.lines))
            for piece in filter(None, (normalized(s) for s in entry.quote.split("…"))):
                assert piece in text, (entry.id, piece)


def test_the_syntax_proof_quotes_the_listing():
    lines = listing_lines("report_3_3_round_trip.m")
    printed = "\n".join(lines[n] for n in range(9, 15)).replace(" ...\n", "\n")
    assert printed == errata_proofs.ROUND_TRIP_T


def test_every_formula_is_audited():
    for section, count in errata.REPORT_FORMULAS.items():
        covered = [n for entry in errata.AUDIT if entry.formulas and entry.formulas[0] == section
                   for n in entry.formulas[1]]
        assert sorted(covered) == list(range(1, count + 1)), section


def test_formula_counts_are_the_reports():
    text = report_text()
    if text is None:
        pytest.skip("the report's text is not beside the repository")
    heads = {"2.3": "2.3. Obliczenia", "2.4": "2.4. Kolejne", "3.1": "3.1. Ogólna",
             "3.2": "3.2. Macierze", "3.3": "3.3. Obliczanie", "4": "4. Analiza statyczna "
             "manipulatora."}
    section, counts = None, {}
    for line in text.split("\n")[30:]:  # after the table of contents
        section = next((s for s, h in heads.items() if line.startswith(h)), section)
        counts[section] = counts.get(section, 0) + len(re.findall(r"\$\$.*?\$\$", line))
    assert {s: c for s, c in counts.items() if c} == errata.REPORT_FORMULAS


def test_tables_show_the_proofs(monkeypatch):
    table = errata.errata_table("3")
    page = table._repr_html_()
    assert all(f"<td style='text-align:left'>{i.id}</td>" in page for i in errata.errata("3"))
    assert "✗" not in page and page.count("✓") == len(errata.errata("3"))
    broken = errata_proofs.Evidence(False, "broken on purpose")
    entry = errata.item("3.M6")
    monkeypatch.setattr(errata, "AUDIT", tuple(
        i if i.id != "3.M6" else type(i)(**{**i.__dict__, "proof": lambda: broken})
        for i in errata.AUDIT))
    shown = errata.errata_table("3")._repr_html_()
    assert shown.count("✗ NOT PROVEN") == 1 and entry.id in shown
    assert "3.M6" in repr(errata.errata_table("3"))


def test_checked_table_and_lookup_errors():
    page = errata.checked_table("2")._repr_html_()
    assert "odd but correct" in page and "2.G3" in page
    with pytest.raises(KeyError, match=r"no audit item '9\.Z1'"):
        errata.item("9.Z1")
    with pytest.raises(ValueError, match=r"3\.M1 has no proof"):
        errata.prove("3.M1")


SHOWN_LISTING = re.compile(r"<code>robotlab_tools/report/listings/(?P<name>[\w.]+\.m)</code>"
                           r".*?```matlab\n(?P<body>.*?)\n```", re.S)


def test_listings_shown_in_the_chapters_are_the_transcriptions_line_for_line():
    """A chapter that shows a listing (a ```matlab block naming its file in
    robotlab_tools/report/listings/) shows it whole, with the line numbers the errata ids cite."""
    shown = []
    for twin in sorted((ROOT / "notebooks").glob("*.md")):
        for match in SHOWN_LISTING.finditer(twin.read_text(encoding="utf-8")):
            name = match["name"]
            expected = [f"{n:2d}  {line}".rstrip() for n, line in enumerate(
                (LISTING_DIR / name).read_text(encoding="utf-8").splitlines(), 1)]
            assert match["body"].split("\n") == expected, f"{twin.name}: {name}"
            shown.append(name)
    assert {"report_3_3_ik.m", "report_3_3_round_trip.m"} <= set(shown)
