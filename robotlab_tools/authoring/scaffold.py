"""New chapters and assignments, made whole: every part a unit has, agreeing with its manifest.

    python -m robotlab_tools.authoring.scaffold chapter NN name "Title"
    python -m robotlab_tools.authoring.scaffold assignment name --chapter NN [--title "Title"]

(``python3 course.py new-chapter`` and ``new-assignment``.) A chapter gets its text twin in the
course's skeleton (motivation, learning goals, sections, a worked example with a figure,
check-yourself questions, practice, key takeaways, pitfalls, references; every cell with its
slide decision), its manifest, its questions module and its section of the figure gallery;
then it, the start page (its contents table) and its neighbours (their navigation) are
executed. An assignment gets its source twin in the course's shape (set-up cell; a task that
asks for a function, with a visible check and hidden tests; a conceptual prediction checked by
its hash, on per-student numbers; a written answer graded by hand, with a model answer and a
rubric), its manifest, its answers.py, its row in the README's table, and
robotlab/course/variants.json is written again.

What is made passes every check of :mod:`robotlab_tools.authoring.units` and the content
tests; what the author must still write is marked ``✎`` (``units.TO_WRITE``), and
``python3 course.py units`` lists each such line (the content tier fails on them, so nothing
marked reaches a student).
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from pathlib import Path

from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from robotlab.course import manifests
from robotlab_tools import ROOT
from robotlab_tools.authoring import execute, twins, units

NAME = re.compile(r"[a-z0-9]+(-[a-z0-9]+)*")
KERNELSPEC = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
W = units.TO_WRITE


def slide(kind: str) -> dict:
    return {"slideshow": {"slide_type": kind}}


def markdown(kind: str, text: str):
    return new_markdown_cell(text.strip(), metadata=slide(kind))


def code(kind: str, text: str, **metadata):
    return new_code_cell(text.strip(), metadata={**slide(kind), **metadata})


def write_twin(nb, twin: Path) -> None:
    """Write ``nb`` as the text twin ``twin`` (as jupytext writes it)."""
    import jupytext

    nb.metadata["kernelspec"] = KERNELSPEC
    jupytext.write(nb, twin, fmt=twins.TWIN_FORMAT)


def refuse(message: str) -> None:
    raise SystemExit(f"not made: {message}")


# --- a chapter ----------------------------------------------------------------------------------

def chapter_notebook(number: str, title: str):
    n = int(number)
    return new_notebook(cells=[
        markdown("slide", f"""
# {number} – {title}

*Report section {W} the sections this chapter follows*

{W} The motivation: the question this chapter answers, and where a robot needs the answer (a
paragraph a reader who has not seen the report follows).
"""),
        markdown("subslide", f"""
**Learning goals.** After this chapter you can
1. {W} a goal, as something the reader can do;
2. {W} another.
"""),
        code("skip", f"from robotlab.course.notebook import *\n\nchapter({n})"),
        markdown("slide", f"""
## 1. {W} The first idea

{W} One idea a section: what the report says, the derivation in sympy (robotlab computes it,
the chapter shows it), the result read aloud.
"""),
        markdown("slide", f"""
## 2. Worked example

{W} An example with numbers a reader can check by hand; the picture below is a placeholder:
draw what the example computes, and say what to look for in it.
"""),
        code("fragment", 'arm = rl.report_arm()\nq = [0.5, 0.7, -0.5, 2.0, 0.8]\n'
                         'plotting.plot_postures(arm, [q], ["a posture"])\nplt.show()',
             figure="example"),
        markdown("slide", f"""
## Check yourself

{W} Two to four questions (robotlab/course/questions/ch{number}.py), each after the idea it
checks.
"""),
        code("fragment", f'quiz.ask("{number}.1")'),
        code("fragment", f'quiz.answer("{number}.1", None)'),
        code("fragment", f'quiz.ask("{number}.2")'),
        code("fragment", f'quiz.answer("{number}.2", None)'),
        markdown("slide", f"""
## Practice

{W} What to try: a widget to move, a number to change and what to expect, and the chapter's
assignment, if it has one.
"""),
        markdown("slide", f"""
## Key takeaways

- {W} what a reader must remember, a line each.
"""),
        markdown("subslide", f"""
## Common pitfalls

- **{W} A pitfall.** {W} What goes wrong, and how to avoid it.
"""),
        markdown("slide", f"""
## References

{W} The books and papers this chapter follows, e.g. [Craig, ch. 3]; see the
[references](references.ipynb). Back to the [contents](00-start-here.ipynb).
"""),
    ])


def chapter_manifest(number: str, title: str) -> str:
    return f'''# Chapter {number} as a unit: its entry in the navigation and the contents table, its
# questions and its figures (robotlab.course.manifests reads it; `python3 course.py units`
# checks it against the chapter).
title = "{title}"
report = "{W} the report's sections, e.g. 2.3, Figures 2–4"
topic = "{W} what the chapter covers, in a line"
# the check-yourself questions, in reading order (robotlab/course/questions/ch{number}.py)
questions = ["{number}.1", "{number}.2"]

# The figures in reading order (figure k is Figure {number}.k); each id is the `figure` of the
# code cell that draws it (in the cell's metadata), title and caption say what it shows.

[[figures]]
id = "example"
title = "{W} the worked example"
caption = "{W} what the figure shows, in a line"
'''


def questions_module(number: str, title: str) -> str:
    return f'''"""Chapter {number} ({title}): {W} what its questions check, in a line."""

from __future__ import annotations

from robotlab.course.quiz import Choice, Number, Option


def _tool_x() -> float:
    from robotlab import report_arm

    return float(report_arm().fk([0, 0, 0, 0, 0])[0, 3])


QUESTIONS = (
    Choice("{number}.1", "{W} A question about the chapter's first idea, with one right "
           "option.", (
               Option("{W} A wrong option a reader might pick.",
                      "{W} Why it is wrong: what a reader who picks it has missed."),
               Option("{W} The right option.", "{W} Why it is so, in a sentence or two.",
                      right=True),
           )),
    Number("{number}.2", "{W} A question answered by a number; for now: where is the tool of "
           "the report's arm along X0 in the zero posture?",
           value=7.0, unit="m", tolerance=0.01, computed=_tool_x,
           why="{W} How the number follows: L1 + L2 - L4 - L5 = 8 + 8 - 5 - 4 = 7.",
           hint="{W} A hint that leads to the number without giving it",
           mistakes=((25.0, "{W} Why a known wrong number is wrong: 8 + 8 + 5 + 4 forgets "
                            "the fixed θ4 = 180°."),)),
)
'''


def add_gallery_section(label: str, figures: list[tuple[str, str]]) -> Path:
    """The chapter's section of notebooks/figures.md, in the order of the chapters."""
    gallery = ROOT / units.GALLERY
    text = gallery.read_text(encoding="utf-8")
    rows = "\n".join(f"| {title} | {caption} |" for title, caption in figures)
    section = f"## {label}\n\n| figure | what it shows |\n|---|---|\n{rows}\n"
    later = [m.start() for m in re.finditer(r"^## (\d\d) ", text, flags=re.MULTILINE)
             if m[1] > label[:2]]
    if later:
        text = text[:later[0]] + section + "\n" + text[later[0]:]
    else:
        text = text.rstrip("\n") + "\n\n" + section
    gallery.write_text(text, encoding="utf-8")
    return gallery


def new_chapter(number: str, name: str, title: str) -> list[Path]:
    """Make chapter ``number`` (``notebooks/NN-name``) titled ``title``; the files written."""
    if not re.fullmatch(r"\d\d", number):
        refuse(f"the chapter number must have two digits, like 07 (got {number!r})")
    if not NAME.fullmatch(name):
        refuse(f"the name must be lowercase words joined by '-', like dynamics (got {name!r})")
    if not title.strip() or '"' in title:
        refuse(f"the title must be a few words without quotes (got {title!r})")
    taken = {c.number: c.name for c in manifests.chapters(ROOT)}
    if number in taken:
        refuse(f"chapter {number} exists ({taken[number]})")
    stem = f"{number}-{name}"
    folder = ROOT / "notebooks"
    questions = ROOT / "robotlab" / "course" / "questions" / f"ch{number}.py"
    for path in (folder / f"{stem}.md", folder / f"{stem}.toml", questions):
        if path.exists():
            refuse(f"{path.relative_to(ROOT)} exists")
    write_twin(chapter_notebook(number, title), folder / f"{stem}.md")
    (folder / f"{stem}.toml").write_text(chapter_manifest(number, title), encoding="utf-8")
    questions.write_text(questions_module(number, title), encoding="utf-8")
    this = manifests.chapter(int(number), ROOT)
    gallery = add_gallery_section(this.label, [(f.title, f.caption) for f in this.figures])
    chapters = manifests.chapters(ROOT)
    index = chapters.index(this)
    rerun = [this.twin, gallery.with_suffix(".md"), chapters[0].twin,
             *(chapters[i].twin for i in (index - 1, index + 1) if 0 < i < len(chapters))]
    for path in dict.fromkeys(rerun):
        seconds = execute.execute(path)
        print(f"executed {path.relative_to(ROOT)} ({seconds:.1f} s)", flush=True)
    return [this.twin, this.notebook, this.manifest, questions, gallery]


# --- an assignment ------------------------------------------------------------------------------

def nbgrader(grade_id: str, *, solution: bool, points: int | None = None,
             locked: bool = False) -> dict:
    meta = {"grade": points is not None, "grade_id": grade_id, "locked": locked,
            "schema_version": 3, "solution": solution, "task": False}
    if points is not None:
        meta["points"] = points
    return {"nbgrader": meta}


def assignment_notebook(chapter: manifests.Chapter, title: str, variant: str,
                        hashes: list[str]):
    number, n = chapter.number, int(chapter.number)
    hashes_text = "\n".join(f'    "{h}",' for h in hashes)
    return new_notebook(cells=[
        new_markdown_cell(f"""
# Exercise {n} – {title} (report section {W} the sections)

Three tasks, 9 points: 6 graded automatically, 3 (task 3) by your instructor. Each answer cell
is followed by a check that says *right* or *not right yet* with a hint; the grader runs these
and more (hidden) checks. Keep the names the tasks ask for.

Your numbers depend on your student id (the grader uses the same id): the cell below prints
it. If it says the id is not set, start JupyterLab as
`ROBOTLAB_STUDENT_ID=<your id> python3 course.py lab`.

Background: notebook **{number} – {chapter.title}**, {W} what of it the tasks use.
""".strip()),
        new_code_cell("""
import numpy as np

import robotlab as rl
from robotlab.course import exercises as ex

arm = rl.report_arm()  # L1 = L2 = 8, L4 = 5, L5 = 4
print("Exercise numbers for student", ex.student_id())
""".strip()),
        new_markdown_cell(f"""
## Task 1 (4 points): {W} a function the chapter derives

{W} What to write, for now: `tool_x(q)` returning the X0 coordinate of the report's arm's tool
for any posture q = (θ1, θ2, θ3, d4, θ5) (any posture is checked).
""".strip()),
        new_code_cell("""
def tool_x(q):
    ### BEGIN SOLUTION
    return float(arm.fk(q)[0, 3])
    ### END SOLUTION
""".strip(), metadata=nbgrader("function", solution=True)),
        new_code_cell(f"""
assert "tool_x" in globals(), "define a function tool_x(q)"
ex.check("Task 1, the zero posture", ex.close(tool_x([0, 0, 0, 0, 0]), 7.0),
         hint="{W} a hint that leads to the answer without giving it")
### BEGIN HIDDEN TESTS
rng = np.random.default_rng(1)
for q in rng.uniform([-3, -3, -3, 0, -3], [3, 3, 3, 5, 3], size=(25, 5)):
    assert ex.close(tool_x(q), arm.fk(q)[0, 3]), f"wrong at q = {{q}}"
### END HIDDEN TESTS
""".strip(), metadata=nbgrader("test-function", solution=False, points=4, locked=True)),
        new_markdown_cell(f"""
## Task 2 (2 points): predict {W} what a student works out by hand

{W} The question, for now: the report's arm at your θ1 (printed below), every other joint 0.
Where is the tool along X0? Write `predicted_x` in metres, a number worked out by hand; the
check rounds it to 0.0001 m and, like every check of a number, takes 3 different answers at
most: decide before you check.
""".strip()),
        new_code_cell(f"""
theta1_predict = ex.variant("{variant}")
print(f"your posture: θ1 = {{theta1_predict}}°, the other joints 0")
""".strip()),
        new_code_cell("""
### BEGIN SOLUTION
predicted_x = 7 * np.cos(np.radians(theta1_predict))  # the stretched arm, 8 + 8 - 5 - 4 long
### END SOLUTION
""".strip(), metadata=nbgrader("predict", solution=True)),
        new_code_cell(f"""
assert "predicted_x" in globals(), "define predicted_x = <X0 in m>"
answer_hashes = [  # one salted hash of the rounded answer per variant of the task
{hashes_text}
]
ex.check_answer("Task 2", "{variant}", predicted_x, answer_hashes, decimals=4,
                hint="{W} a hint for the prediction")
### BEGIN HIDDEN TESTS
q_predict = [np.radians(theta1_predict), 0, 0, 0, 0]
assert ex.close(predicted_x, arm.fk(q_predict)[0, 3], atol=1e-3), "not where the tool is"
### END HIDDEN TESTS
""".strip(), metadata=nbgrader("test-predict", solution=False, points=2, locked=True)),
        new_markdown_cell(f"""
## Task 3 (3 points, graded by hand): {W} a question answered in words

*Graded by hand: write in the cell below, in your own words.* {W} The question, in three to
six sentences.
""".strip()),
        new_markdown_cell(f"""
### BEGIN SOLUTION
**Model answer.** {W} What a full answer says.

**Rubric** (instructors):
- 1 point: {W} the first thing a full answer names.
- 1 point: {W} the second.
- 1 point: {W} the third.
### END SOLUTION
""".strip(), metadata=nbgrader("explain", solution=True, points=3)),
    ])


def assignment_manifest(name: str, number: str, title: str, variant: str) -> str:
    return f"""# The assignment {name} as a unit (its fields: robotlab/course/manifests.py): its
# tasks, each by its answer cell's grade_id, with the names it asks for and the known wrong
# answers its check must meet with a hint (the hint's start), and the numbers each student
# gets. The grader's tables, the README's and the tests read it; `python3 course.py units`
# checks it against the source. A task more: copy a task's cells in the source (new grade
# ids), then its [[tasks]] here.
title = '{title}'
chapter = '{number}'

[[tasks]]
id = 'function'
points = 4
names = ['tool_x']

[[tasks.wrong]]
answer = '''
def tool_x(q):
    return 0.0'''
hint = '{W} a hint that leads to the answer without giving it'

[[tasks]]
id = 'predict'
points = 2
names = ['predicted_x']
concept = true

[[tasks.wrong]]
answer = 'predicted_x = 8.0'
hint = '{W} a hint for the prediction'

[[tasks]]
id = 'explain'
points = 3
graded = 'hand'

[variants.{variant}]
about = 'task 2: theta1 in deg, the other joints 0 ({W} the numbers each student gets)'
values = [0, 30, 60, 120, 150, 180, -60, -120]
answer = 'tool_x'
decimals = 4
span = 'tool_x_span'
"""


ANSWERS = f'''"""The answers of this assignment's hashed checks, one a variant, computed from the
variant's numbers by robotlab (never from the source's solution), and the range a guesser
would sweep; assignment.toml names the functions, tests/content/test_exercises.py hashes them."""

from __future__ import annotations

import numpy as np

import robotlab as rl


def tool_x(theta1_deg):
    """Task 2: X0 of the tool ({W} the answer the check hashes)."""
    return rl.report_arm().fk([np.radians(theta1_deg), 0, 0, 0, 0])[0, 3]


def tool_x_span(variants) -> list[float]:
    """X0 lies within 7 m of the base: a guesser sweeps 14 m ({W} the range)."""
    return [14]
'''


def add_readme_row(name: str, number: str, assignment: manifests.Assignment) -> Path:
    """The assignment's row in the README's table of assignments (after the last row)."""
    readme = ROOT / "README.md"
    text = readme.read_text(encoding="utf-8")
    rows = list(re.finditer(r"^\| `[\w-]+` \| \d\d \|.*\n", text, flags=re.MULTILINE))
    if not rows:
        refuse("README.md has no table of assignments (| assignment | chapter | ...)")
    marks = "; ".join(f"{k} {W} task {k} ({t.points}{', manual' * (t.graded == 'hand')})"
                      for k, t in enumerate(assignment.tasks, start=1))
    manual = assignment.total_points - assignment.auto_points
    row = (f"| `{name}` | {number} | {marks} | {assignment.auto_points} auto + {manual} "
           "manual |\n")
    readme.write_text(text[:rows[-1].end()] + row + text[rows[-1].end():], encoding="utf-8")
    return readme


def new_assignment(name: str, number: str, title: str | None = None) -> list[Path]:
    """Make assignment ``name`` of chapter ``number`` (``course/source/<name>/``)."""
    from robotlab.course import exercises

    if not NAME.fullmatch(name):
        refuse(f"the name must be lowercase words joined by '-', like dynamics (got {name!r})")
    if not re.fullmatch(r"\d\d", number):
        refuse(f"the chapter number must have two digits, like 07 (got {number!r})")
    try:
        chapter = manifests.chapter(int(number), ROOT)
    except ValueError as error:
        refuse(str(error))
    title = title or chapter.title
    if "'" in title:
        refuse(f"the title must not hold a single quote (got {title!r})")
    folder = ROOT / "course" / "source" / name
    if folder.exists():
        refuse(f"{folder.relative_to(ROOT)} exists")
    variant = f"{name}-predict"
    if variant in exercises.VARIANTS:
        refuse(f"a variant {variant!r} exists already")
    folder.mkdir(parents=True)
    (folder / manifests.ASSIGNMENT_MANIFEST).write_text(
        assignment_manifest(name, chapter.number, title, variant), encoding="utf-8")
    (folder / "answers.py").write_text(ANSWERS, encoding="utf-8")
    assignment = manifests.assignment_from(folder / manifests.ASSIGNMENT_MANIFEST)
    units.write_variants(ROOT)
    exercises = importlib.reload(exercises)  # the new variants
    (table,) = [v for v in assignment.variants if v.name == variant]
    hashes = exercises.answer_hashes(variant, units.variant_answers(assignment, table),
                                     table.decimals)
    write_twin(assignment_notebook(chapter, title, variant, hashes), assignment.twin)
    execute.execute(assignment.twin)  # the source's notebook (an assignment is not run)
    readme = add_readme_row(name, chapter.number, assignment)
    return [assignment.twin, assignment.notebook, assignment.manifest, assignment.answers,
            ROOT / units.VARIANTS_FILE, readme]


def main(args: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    kinds = parser.add_subparsers(dest="kind", required=True)
    chapter = kinds.add_parser("chapter", help="a new chapter: NN name Title")
    chapter.add_argument("number", help="two digits, e.g. 07")
    chapter.add_argument("name", help="the file name's words, e.g. dynamics")
    chapter.add_argument("title", help='the title, e.g. "Dynamics"')
    assignment = kinds.add_parser("assignment", help="a new assignment: name --chapter NN")
    assignment.add_argument("name", help="the folder's name, e.g. dynamics")
    assignment.add_argument("--chapter", required=True, help="the chapter it practises, NN")
    assignment.add_argument("--title", help="default: the chapter's title")
    options = parser.parse_args(args)
    if options.kind == "chapter":
        made = new_chapter(options.number, options.name, options.title)
    else:
        made = new_assignment(options.name, options.chapter, options.title)
    print("made:\n" + "\n".join(f"  {p.relative_to(ROOT)}" for p in made))
    left = [line for line in units.to_write(ROOT)
            if any(line.startswith(str(p.relative_to(ROOT)) + ":") for p in made)]
    print(f"\nStill to write ({len(left)} lines marked {W}; `python3 course.py units` lists "
          "them until none is left):\n" + "\n".join(left))


if __name__ == "__main__":
    main(sys.argv[1:])
