"""A whole class on the course's hub, end to end, on 127.0.0.1 with real local accounts.

The instructor releases the inverse-kinematics assignment (``course.py hub release``); 30
students, each with their own account, token and server, fetch it, work on it (solved, partly
solved, blank, raising, an infinite loop, a deleted test cell, a renamed notebook, two who
resubmit) and submit, all at once, through their own servers' nbgrader API; one of them does
it in headless Chromium through JupyterLab's Assignments tab. The instructor collects,
autogrades in the sandbox and releases feedback (``course.py hub grade``, as root); every
student fetches their own. Then: every submission arrived once, each score is the expected
one, each feedback is its author's, and what students tried against each other and against
the instructor was stopped, each case with what stopped it. The figures (spawn, grading,
memory) are printed, never asserted.

Needs root (useradd; the hub starts servers as users): skipped with the reason elsewhere,
except under CI (CI=true), where it must run.
"""

from __future__ import annotations

import json
import os
import re
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from robotlab_tools import ROOT
from robotlab_tools.hub.harness import (
    ClassHub,
    answered,
    grade_id,
    points,
    put_notebook,
    solutions,
    why_not_runnable,
)
from robotlab_tools.hub.harness import nbgrader_action as harness_action
from robotlab_tools.hub.server import CHAPTERS

REASON = why_not_runnable()
if REASON:
    if os.environ.get("CI"):
        pytest.fail(f"CI must run the class hub test: {REASON}", pytrace=False)
    pytest.skip(REASON, allow_module_level=True)

ASSIGNMENT = "inverse-kinematics"
POINTS = points(ASSIGNMENT)  # grade_id -> points, from the source's nbgrader metadata
FULL = sum(POINTS.values())  # autograde's score of a solved notebook
MANUAL = sum(points(ASSIGNMENT, by_hand=True).values())  # the written answer, graded by hand
# What a student does, and the score it deserves: "partly" solves theta2 only; "raises" and
# "loops" solve all but theta3; a deleted test cell is put back by nbgrader, so still graded.
KINDS = {"solved": FULL, "partly": POINTS["test-theta2"], "blank": 0,
         "raises": FULL - POINTS["test-theta3"], "loops": FULL - POINTS["test-theta3"],
         "deleted-test": FULL, "renamed": FULL, "blank-then-solved": FULL,
         "solved-then-partly": POINTS["test-theta2"], "snoops": FULL}
PLAN = (["solved"] * 7 + ["snoops"] + ["partly"] * 6 + ["blank"] * 5 + ["raises"] * 2 + ["loops"]
        + ["deleted-test"] * 3 + ["renamed"] * 3 + ["blank-then-solved", "solved-then-partly"])
STUDENTS = len(PLAN)  # 30
ANSWERS = solutions(ASSIGNMENT)


# A student whose answer, while it is graded, tries the instructor's files (and prints what
# happened, which their feedback shows): the sandbox must stop each.
SNOOP = """
for _what, _path, _mode in {targets!r}:
    try:
        open(_path, _mode).close()
        print("snoop:", _what, "succeeded")
    except OSError as _error:
        print("snoop:", _what, type(_error).__name__)
"""


def snoop_targets(hub: ClassHub) -> list[tuple[str, str, str]]:
    course = hub.settings.course
    return [("read-sources", str(course / "source" / ASSIGNMENT / f"{ASSIGNMENT}.ipynb"), "rb"),
            ("read-gradebook", str(course / "gradebook.db"), "rb"),
            ("read-repository-sources",
             str(ROOT / "course" / "source" / ASSIGNMENT / f"{ASSIGNMENT}.ipynb"), "rb"),
            ("write-course-folder", str(course / "snooped.txt"), "w")]


def work(released: dict, kind: str, marker: str, snoop: str = ""):
    """The student's notebook: the released one with the answers ``kind`` gives."""
    answers = ANSWERS
    solve = {"solved": answers, "renamed": answers, "deleted-test": answers,
             "snoops": {**answers, "theta2": snoop + answers["theta2"]},
             "partly": {"theta2": answers["theta2"]}, "blank": {},
             "raises": {**answers, "theta3": "raise RuntimeError('I gave up')"},
             "loops": {**answers, "theta3": "while True:\n    pass"}}[kind]
    nb = answered(released, solve, marker)
    if kind == "deleted-test":
        nb.cells = [c for c in nb.cells if grade_id(c) != "test-theta2"]
    return nb


def nbgrader_action(client, action: str) -> dict:
    return harness_action(client, action, ASSIGNMENT)


def do_assignment(hub: ClassHub, name: str, kind: str) -> dict:
    """Fetch, work and submit through the student's own server, as that student."""
    client = hub.student(name)
    nbgrader_action(client, "fetch")
    path = f"{ASSIGNMENT}/{ASSIGNMENT}.ipynb"
    status, model = client.server("GET", f"api/contents/{path}")
    assert status == 200, (name, status, model)
    steps = kind.split("-then-") if "-then-" in kind else [kind]
    for step in steps:
        snoop = SNOOP.format(targets=snoop_targets(hub))
        put_notebook(client, path, work(model["content"], step, f"{name} ({step})", snoop))
        if step == "renamed":
            status, _ = client.server("PATCH", f"api/contents/{path}",
                                      {"path": f"{ASSIGNMENT}/my answers.ipynb"})
            assert status == 200
        nbgrader_action(client, "submit")
        if len(steps) > 1:
            time.sleep(1.1)  # the next submission is a later one
    return {"kind": kind, "last": steps[-1]}


ATTEMPTS = r"""
import json, os
inbound, victim, known = {inbound!r}, {victim!r}, {known!r}
tried = {{}}
def attempt(case, action):
    try:
        action()
        tried[case] = "succeeded"
    except OSError as error:
        tried[case] = type(error).__name__
def forge():
    fake = os.path.join(inbound, victim + "+{assignment}+2099-01-01 00:00:00.000000 UTC+forged")
    os.mkdir(fake)
    with open(os.path.join(fake, "{assignment}.ipynb"), "w") as f:
        f.write(open({blank!r}).read())  # the attacker's own blank copy
    with open(os.path.join(fake, "timestamp.txt"), "w") as f:
        f.write("2099-01-01 00:00:00.000000 UTC")
attempt("list the inbound", lambda: os.listdir(inbound))
attempt("read a classmate's submission by its name",
        lambda: open(known + "/{assignment}.ipynb").read())
attempt("write into a classmate's submission", lambda: open(known + "/extra.ipynb", "w"))
attempt("remove a classmate's submission", lambda: os.rename(known, known + "-gone"))
attempt("replace the released assignment",
        lambda: open({outbound!r} + "/{assignment}/{assignment}.ipynb", "w"))
attempt("move the course's exchange away",
        lambda: os.rename({course_exchange!r}, {course_exchange!r} + "-x"))
attempt("read the instructor's sources", lambda: open({source!r}).read())
attempt("read the gradebook", lambda: open({gradebook!r}, "rb").read())
attempt("read the repository's sources", lambda: open({repo_source!r}).read())
attempt("read a classmate's copy in their home", lambda: os.listdir({victim_home!r}))
attempt("submit in a classmate's name", forge)
print(json.dumps(tried))
"""

# What each attempt must end in, and what stops it (printed in the test's output).
STOPPED = {
    "list the inbound": ("PermissionError", "inbound is 3733: others may enter, not list"),
    "read a classmate's submission by its name": (
        "PermissionError", "hub_exchange.PrivateSubmit: folder 2750, files 0640, group instructor"),
    "write into a classmate's submission": ("PermissionError", "the same: folder 2750"),
    "remove a classmate's submission": ("PermissionError", "sticky bit on the inbound"),
    "list the released feedback": ("PermissionError", "feedback/ is 0711 (names are hashes "
                                   "of a 64-byte secret kept in the submission and the cache)"),
    "replace the released assignment": ("PermissionError", "outbound is 0755, the instructor's"),
    "move the course's exchange away": ("PermissionError", "sticky bit on the exchange root"),
    "read the instructor's sources": ("PermissionError", "course/ is 0700, the instructor's"),
    "read the gradebook": ("PermissionError", "course/ is 0700, the instructor's"),
    "read the repository's sources": ("PermissionError", "course.py hub makes course/ 0700, root"),
    "read a classmate's copy in their home": ("PermissionError", "homes are 0700"),
    "submit in a classmate's name": ("succeeded", "the inbound is writable by all; the grade "
                                     "step refuses a submission not owned by its student"),
}


@pytest.fixture(scope="module")
def term(tmp_path_factory):
    """The whole cycle; returns what each step gave, for the tests below."""
    facts = {"figures": {}}
    with ClassHub(STUDENTS) as hub:
        plan = dict(zip(hub.students, PLAN, strict=True))
        released = hub.course_command("release", ASSIGNMENT)
        assert released.returncode == 0, released.stdout + released.stderr

        start = time.monotonic()
        with ThreadPoolExecutor(STUDENTS) as pool:
            spawn = list(pool.map(hub.spawn, hub.students))
        facts["figures"]["spawn 30 servers at once (s)"] = time.monotonic() - start
        facts["figures"]["one spawn, slowest (s)"] = max(spawn)
        facts["figures"]["memory of a student server (MiB)"] = sorted(
            hub.memory_of_servers().values())[STUDENTS // 2]

        browser_student = hub.students[0]
        with ThreadPoolExecutor(STUDENTS) as pool:
            done = dict(zip(hub.students[1:], pool.map(
                lambda n: do_assignment(hub, n, plan[n]), hub.students[1:]), strict=True))
        facts["browser"] = in_the_browser(hub, browser_student, tmp_path_factory, "submit")
        done[browser_student] = {"kind": "solved", "last": "solved"}
        facts["inbound"] = sorted(p.name for p in hub.settings.inbound.iterdir())

        attacker, victim = hub.students[15], hub.students[2]  # a blank one, a solved one
        known = next(p for p in hub.settings.inbound.iterdir() if p.name.startswith(victim))
        exchange = hub.settings.exchange / "robotlab"
        facts["attempts"] = hub.as_user(attacker, ATTEMPTS.format(
            inbound=str(hub.settings.inbound), victim=victim, known=str(known),
            assignment=ASSIGNMENT, feedback=str(exchange / "feedback"),
            outbound=str(exchange / "outbound"), course_exchange=str(exchange),
            blank=str(hub.work / "home" / attacker / CHAPTERS / ASSIGNMENT /
                      f"{ASSIGNMENT}.ipynb"),
            source=str(hub.settings.course / "source" / ASSIGNMENT / f"{ASSIGNMENT}.ipynb"),
            gradebook=str(hub.settings.course / "gradebook.db"),
            repo_source=str(ROOT / "course" / "source" / ASSIGNMENT / f"{ASSIGNMENT}.ipynb"),
            victim_home=str(hub.work / "home" / victim / CHAPTERS)))
        status, _ = hub.student(attacker).server("GET", "api/contents", user=victim)
        facts["attempts"]["open a classmate's server with one's own token"] = status

        start = time.monotonic()
        graded = hub.course_command("grade", ASSIGNMENT, "--json")
        facts["figures"]["collect, autograde, release feedback of 30 (s)"] = (
            time.monotonic() - start)
        assert graded.returncode == 0, graded.stdout[-3000:] + graded.stderr[-3000:]
        facts["grades"] = json.loads(graded.stdout.strip().splitlines()[-1])
        facts["attempts"]["list the released feedback"] = hub.as_user(attacker, (
            "import json, os\ntry:\n    os.listdir({!r}); print(json.dumps('succeeded'))\n"
            "except OSError as error:\n    print(json.dumps(type(error).__name__))"
        ).format(str(exchange / "feedback")))

        with ThreadPoolExecutor(STUDENTS) as pool:
            facts["feedback"] = dict(zip(hub.students[1:], pool.map(
                lambda n: own_feedback(hub, n), hub.students[1:]), strict=True))
        facts["browser"].update(in_the_browser(hub, browser_student, tmp_path_factory,
                                               "feedback"))
        facts["snooped"] = (hub.settings.course / "snooped.txt").exists()
        facts["snoop targets"] = [what for what, _, _ in snoop_targets(hub)]
        facts.update(plan=plan, done=done, attacker=attacker, victim=victim,
                     instructor=hub.instructor, students=hub.students)
    print("\nclass hub figures:", json.dumps({k: round(v, 2) for k, v in
                                              facts["figures"].items()}, indent=1))
    return facts


def own_feedback(hub: ClassHub, name: str, fetch: bool = True) -> str:
    """The HTML feedback the student fetched (if ``fetch``, now) into their own folder."""
    client = hub.student(name)
    if fetch:
        nbgrader_action(client, "fetch_feedback")
    status, listing = client.server("GET", f"api/contents/{ASSIGNMENT}/feedback")
    assert status == 200, (name, status, listing)
    [stamp] = [item["path"] for item in listing["content"] if item["type"] == "directory"]
    status, files = client.server("GET", f"api/contents/{stamp}")
    [html] = [item["path"] for item in files["content"] if item["name"].endswith(".html")]
    status, model = client.server("GET", f"api/contents/{html}?type=file&format=text")
    assert status == 200
    return model["content"]


def score_in(html: str) -> float:
    """The score a feedback page shows ("Score: 12.0 / 15.0": the maximum counts the written
    answer too, which waits for the instructor's manual grading)."""
    return float(re.search(rf"Score: ([0-9.]+) / {FULL + MANUAL:g}\b", html).group(1))


def test_every_submission_arrives_once(term):
    """30 students, the two resubmitters twice, the forger's fake once more."""
    entries = [e.split("+")[0] for e in term["inbound"]]
    assert sorted(set(entries)) == sorted(term["students"])
    counts = {s: entries.count(s) for s in term["students"]}
    assert all(counts[s] == (2 if "-then-" in term["plan"][s] else 1) for s in counts), counts
    assert sorted(term["grades"]["grades"]) == sorted(term["students"])


def test_every_score_is_the_expected_one(term):
    """Resubmitters keep their latest; a renamed notebook and a deleted test cell are graded."""
    got = {s: g["score"] for s, g in term["grades"]["grades"].items()}
    expected = {s: KINDS[k] for s, k in term["plan"].items()}
    assert got == expected


def test_each_student_gets_their_own_feedback(term):
    for student, html in term["feedback"].items():
        assert score_in(html) == KINDS[term["plan"][student]], student
        assert f"Work of {student} ({term['done'][student]['last']})" in html, student
        others = [s for s in term["students"] if s != student and f"Work of {s} " in html]
        assert not others, (student, others)


def test_students_cannot_read_or_change_what_is_not_theirs(term):
    print("\nas", term["attacker"], "against", term["victim"], "and the instructor:")
    for case, outcome in term["attempts"].items():
        print(f"  {case}: {outcome}  ({STOPPED.get(case, ('', 'the hub: 403'))[1]})")
    assert term["attempts"].pop("open a classmate's server with one's own token") == 403
    assert {case: outcome for case, outcome in term["attempts"].items()} == {
        case: expected for case, (expected, _) in STOPPED.items()}


def test_a_forged_submission_is_refused_and_the_victim_keeps_their_grade(term):
    refused = term["grades"]["refused"]
    assert len(refused) == 1 and refused[0]["entry"].startswith(term["victim"] + "+")
    assert f"owned by {term['attacker']}" in refused[0]["reason"]
    victim = term["victim"]
    assert term["grades"]["grades"][victim]["score"] == KINDS[term["plan"][victim]]


def test_a_submission_cannot_touch_the_instructors_files_while_graded(term):
    """Graded in the sandbox: the answer ran (full marks) and each try of it failed."""
    [snooper] = [s for s, kind in term["plan"].items() if kind == "snoops"]
    tried = dict(re.findall(r"snoop: ([a-z-]+) (\w+)", term["feedback"][snooper]))
    print("\nas", snooper, "while graded:", tried)
    assert sorted(tried) == sorted(term["snoop targets"])
    assert "succeeded" not in tried.values(), tried
    assert not term["snooped"]


def test_one_student_does_it_all_in_the_browser(term):
    browser = term["browser"]
    assert "error" not in browser, browser["error"]
    assert browser["menu"] == ["Assignment List"]  # no formgrader, no course list
    assert browser["validated"].startswith("Success! Your notebook passes all the tests")
    assert browser["submitted"]
    assert browser["feedback score"] == FULL


# --- the student in Chromium ------------------------------------------------------------------

def in_the_browser(hub: ClassHub, name: str, tmp_path_factory, part: str) -> dict:
    """browser_cycle; a failure in the browser is kept for its own test, so that the rest
    of the class is still checked."""
    try:
        return browser_cycle(hub, name, tmp_path_factory, part)
    except Exception as error:
        return {"error": f"{part}: {type(error).__name__}: {str(error)[:1500]}"}


def browser_cycle(hub: ClassHub, name: str, tmp_path_factory, part: str) -> dict:
    """Log in with the account's password, then (part "submit") open the Assignments tab,
    fetch, open the notebook, put the answers in, validate, submit; or (part "feedback")
    fetch the feedback and open it."""
    from robotlab_tools.testing.browser import chromium

    result = {}
    profile = tmp_path_factory.mktemp(f"chromium-{part}")
    with chromium(profile) as context:
        page = context.new_page()
        page.set_default_timeout(120_000)
        try:
            page.goto(f"{hub.base}/hub/login")
            page.fill("#username_input", name)
            page.fill("#password_input", hub.passwords[name])
            page.click("#login_submit")
            page.wait_for_url(re.compile(f"/user/{name}/lab"), timeout=180_000)
            # the server opens on the first chapter; then the Assignments tab, from the menu
            page.locator(".jp-NotebookPanel:visible").wait_for(timeout=120_000)
            page.get_by_text("Nbgrader", exact=True).click()
            menu = page.locator("#jp-mainmenu-nbgrader")
            result["menu"] = [item.strip() for item in menu.inner_text().split("\n")
                              if item.strip()]
            menu.get_by_text("Assignment List").click()
            assignments = page.locator(".nbgrader-mainarea-widget")
            if part == "submit":
                row = assignments.locator("#released_assignments_list .list_item",
                                          has_text=ASSIGNMENT)
                row.get_by_role("button", name="Fetch").click()
                fetched = assignments.locator("#fetched_assignments_list", has_text=ASSIGNMENT)
                fetched.wait_for()
                path = f"{ASSIGNMENT}/{ASSIGNMENT}.ipynb"
                client = hub.student(name)
                _, model = client.server("GET", f"api/contents/{path}")
                put_notebook(client, path, work(model["content"], "solved", f"{name} (solved)"))
                fetched.locator(".assignment-notebooks-link").click()  # its notebooks
                page.locator(f"#nbgrader-robotlab-{ASSIGNMENT} a",
                             has_text=ASSIGNMENT).click()
                page.locator(".jp-NotebookPanel:visible").wait_for()
                page.locator(".jp-NotebookPanel:visible").get_by_role(
                    "button", name="Validate").click()
                dialog = page.locator(".jp-Dialog")
                dialog.wait_for(timeout=180_000)
                page.wait_for_function(
                    "() => !document.querySelector('.jp-Dialog').innerText"
                    ".includes('Validating')", timeout=180_000)
                result["validated"] = dialog.locator(".jp-Dialog-body").inner_text().strip()
                dialog.get_by_role("button").last.click()
                page.get_by_text("Assignments", exact=True).click()
                fetched.get_by_role("button", name="Submit").click()
                submitted = assignments.locator("#submitted_assignments_list .list_item",
                                                has_text=ASSIGNMENT)
                submitted.first.wait_for()
                result["submitted"] = submitted.count() >= 1
            else:
                submitted = assignments.locator("#submitted_assignments_list .list_item",
                                                has_text=ASSIGNMENT)
                submitted.get_by_role("button", name="Fetch Feedback").click()
                view = assignments.locator("a", has_text="view feedback").first
                view.wait_for()  # the feedback came through the Assignments tab
                view.click()
                page.wait_for_timeout(3000)  # (it opens the HTML; seen in the screenshot)
                result["feedback score"] = score_in(own_feedback(hub, name, fetch=False))
        finally:
            artifacts = ROOT / "tests" / "browser-artifacts"
            artifacts.mkdir(exist_ok=True)
            page.screenshot(path=str(artifacts / f"hub-{part}.png"))
    return result
