"""Each student's copy of the chapters on the hub (robotlab_tools.hub.server.sync_chapters): copied
at the first login, updated where the student did not edit it, never overwritten where they did."""

from __future__ import annotations

from datetime import date

from robotlab_tools import ROOT
from robotlab_tools.hub.server import sync_chapters


def test_first_login_copies_every_chapter(tmp_path):
    mine = tmp_path / "robotlab"
    done = sync_chapters(ROOT / "notebooks", mine)
    chapters = sorted(p.name for p in (ROOT / "notebooks").glob("*.ipynb"))
    assert done == [f"added {name}" for name in chapters]
    for name in chapters:
        assert (mine / name).read_bytes() == (ROOT / "notebooks" / name).read_bytes()
    assert sync_chapters(ROOT / "notebooks", mine) == []  # the next login: nothing to do


def test_an_update_never_overwrites_a_students_edits(tmp_path):
    course, mine = tmp_path / "course", tmp_path / "robotlab"
    course.mkdir()
    for name in ("01-a.ipynb", "02-b.ipynb"):
        (course / name).write_text(f"{name} version 1")
    sync_chapters(course, mine)
    (mine / "02-b.ipynb").write_text("my answers")  # the student edits chapter 2
    for name in ("01-a.ipynb", "02-b.ipynb"):
        (course / name).write_text(f"{name} version 2")  # the course corrects both
    (course / "03-c.ipynb").write_text("a new chapter")
    done = sync_chapters(course, mine, today=date(2027, 3, 1))
    assert done == ["updated 01-a.ipynb",
                    "kept your 02-b.ipynb; the new version is 02-b (updated 2027-03-01).ipynb",
                    "added 03-c.ipynb"]
    assert (mine / "01-a.ipynb").read_text() == "01-a.ipynb version 2"
    assert (mine / "02-b.ipynb").read_text() == "my answers"
    assert (mine / "02-b (updated 2027-03-01).ipynb").read_text() == "02-b.ipynb version 2"
    assert sync_chapters(course, mine) == []  # told once; the student's copy stays theirs
