"""Run the report's MATLAB listings in GNU Octave and store what they compute as test fixtures.

The listings are in ``robotlab_tools/report/listings/*.m``, transcribed character for character
from the report
(only the ``>>`` prompts of the section 2.3 session and the bold markup of the text conversion
are dropped; the one line that cannot run as printed is joined with ``...``, erratum ``3.M11``
of ``robotlab.course.errata``). Each chapter runs in its own Octave session, in the report's order:

- chapter 2: the session of section 2.3 (``ma_trans`` on the rows of Table 1, the two P0),
  the joint program (Figure 2) and the FK loop (Figure 3);
- chapter 3: the rectangle (Figure 5), the IK lines, Figure 6 and the round trip.

Results go to ``tests/fixtures/octave/``: ``report.npz`` (every array, complex values as real
and imaginary parts) and ``figures.json`` (every figure the code leaves behind: its axes,
their labels, and for each line its length and data ranges). Needs ``octave`` on the PATH
(Debian: ``apt-get install octave``).

    python3 robotlab_tools/report/octave.py            # regenerate the fixtures
    python3 robotlab_tools/report/octave.py --png DIR  # also print every figure to DIR as PNG

>>> sorted(LISTINGS)[:2]
['ma_trans.m', 'report_2_3_fk_path.m']
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
LISTING_DIR = HERE / "listings"
LISTINGS = {path.name: path for path in sorted(LISTING_DIR.glob("*.m"))}
FIXTURE_DIR = HERE.parent.parent / "tests" / "fixtures" / "octave"

# What each session saves: Octave expression -> fixture name. Complex arrays get _re/_im.
CHAPTER_2 = ("report_2_3_joint_program", "report_2_3_fk_path")
CHAPTER_3 = ("report_3_3_rectangle", "report_3_3_ik", "report_3_3_figure6",
             "report_3_3_round_trip")
SAVED_2 = {"T10": "T10", "T21": "T21", "T32": "T32", "T43": "T43", "T54": "T54",
           "P0_direction": "P0_direction", "P0_point": "P0_point", "fk_t": "t",
           "fk_theta1": "theta1", "fk_theta2": "theta2", "fk_theta3": "theta3", "fk_d4": "d4",
           "fk_theta5": "theta5", "fk_xx": "xx", "fk_zz": "zz"}
SAVED_3 = {"ik_t": "t", "ik_x": "x", "ik_y": "y", "ik_th1": "th1", "ik_th2": "th2",
           "ik_th3": "th3", "rt_xx": "xx", "rt_yy": "yy"}

# The session of section 2.3 is typed at the prompt: run it line by line and keep both P0.
SESSION = """
session = strsplit(fileread(fullfile('{listings}', 'report_2_3_session.m')), "\\n");
for line_number = 1:numel(session)
  if isempty(strtrim(session{{line_number}})), continue; end
  eval([session{{line_number}} ';']);
  if line_number == 7, P0_direction = P0; end
end
P0_point = P0;
"""

DUMP = """
function save_value(folder, name, value)
  dlmwrite(fullfile(folder, [name '_re.csv']), real(value), 'precision', '%.17g');
  if iscomplex(value)
    dlmwrite(fullfile(folder, [name '_im.csv']), imag(value), 'precision', '%.17g');
  end
end
"""

FIGURES = """
figures = struct('number', {{}}, 'axes', {{}});
for f = sort(get(0, 'children'))'
  axes_list = struct('position', {{}}, 'xlabel', {{}}, 'ylabel', {{}}, 'lines', {{}});
  for a = flipud(findobj(f, 'type', 'axes'))'
    lines = struct('n', {{}}, 'x_range', {{}}, 'y_range', {{}}, 'y_sum', {{}});
    for h = flipud(findobj(a, 'type', 'line'))'
      xd = get(h, 'xdata'); yd = get(h, 'ydata');
      lines(end + 1) = struct('n', numel(yd), 'x_range', [min(xd) max(xd)],
                              'y_range', [min(yd) max(yd)], 'y_sum', sum(yd));
    end
    axes_list(end + 1) = struct('position', get(a, 'position'),
                                'xlabel', get(get(a, 'xlabel'), 'string'),
                                'ylabel', get(get(a, 'ylabel'), 'string'), 'lines', lines);
  end
  figures(end + 1) = struct('number', f, 'axes', axes_list);
  if ~isempty('{png}')
    print(f, fullfile('{png}', sprintf('{prefix}_figure%d.png', f)), '-dpng');
  end
end
fid = fopen(fullfile('{out}', '{prefix}_figures.json'), 'w');
fputs(fid, jsonencode(figures)); fclose(fid);
"""


def octave_executable() -> str:
    """The ``octave`` program, or a clear error saying how to install it."""
    found = shutil.which("octave")
    if found is None:
        raise FileNotFoundError("octave: GNU Octave is not installed (apt-get install octave)")
    return found


def _session_script(prefix: str, body: str, saved: dict[str, str], out: Path,
                    png: str) -> str:
    saves = "\n".join(f"save_value('{out}', '{name}', {expr});" for name, expr in saved.items())
    return ("1;\n" + DUMP + "set(0, 'defaultfigurevisible', 'off');\n"
            f"addpath('{LISTING_DIR}');\n" + body + saves
            + FIGURES.format(listings=LISTING_DIR, png=png, prefix=prefix, out=out))


def run_octave(png_dir: Path | None = None) -> tuple[dict[str, np.ndarray], dict[str, list]]:
    """Run both chapters' listings in Octave: (arrays by fixture name, figures by chapter)."""
    octave = octave_executable()
    png = str(png_dir.resolve()) if png_dir else ""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        sessions = {
            "chapter2": _session_script(
                "chapter2", SESSION.format(listings=LISTING_DIR)
                + "".join(f"{name};\n" for name in CHAPTER_2), SAVED_2, out, png),
            "chapter3": _session_script(
                "chapter3", "".join(f"{name};\n" for name in CHAPTER_3), SAVED_3, out, png),
        }
        for name, script in sessions.items():
            path = out / f"{name}.m"
            path.write_text(script, encoding="utf-8")
            done = subprocess.run([octave, "--no-gui", "--norc", "--quiet", str(path)],
                                  cwd=out, capture_output=True, text=True, timeout=600)
            if done.returncode != 0 or "error:" in done.stderr:
                raise RuntimeError(f"octave failed on {name}:\n{done.stderr[-2000:]}")
        arrays = {}
        for name in (*SAVED_2, *SAVED_3):
            value = np.loadtxt(out / f"{name}_re.csv", delimiter=",", ndmin=2)
            imaginary = out / f"{name}_im.csv"
            if imaginary.exists():
                value = value + 1j * np.loadtxt(imaginary, delimiter=",", ndmin=2)
            arrays[name] = value.squeeze() if min(value.shape) == 1 else value
        figures = {name: _as_lists(json.loads((out / f"{name}_figures.json").read_text()))
                   for name in sessions}
    return arrays, figures


def _as_lists(figures) -> list[dict]:
    """jsonencode writes a one-element struct array as an object: make every level a list."""
    def listed(value):
        return value if isinstance(value, list) else [value]
    figures = listed(figures)
    for figure in figures:
        figure["axes"] = listed(figure["axes"])
        for axes in figure["axes"]:
            axes["lines"] = listed(axes["lines"])
    return figures


def write_fixtures(arrays: dict[str, np.ndarray], figures: dict[str, list],
                   folder: Path = FIXTURE_DIR) -> None:
    """``report.npz`` (complex arrays split into ``name_re``/``name_im``) and ``figures.json``."""
    folder.mkdir(parents=True, exist_ok=True)
    flat = {}
    for name, value in arrays.items():
        flat[f"{name}_re"] = np.real(value)
        if np.iscomplexobj(value):
            flat[f"{name}_im"] = np.imag(value)
    np.savez_compressed(folder / "report.npz", **flat)
    (folder / "figures.json").write_text(json.dumps(figures, indent=1) + "\n", encoding="utf-8")


def load_fixtures(folder: Path = FIXTURE_DIR) -> tuple[dict[str, np.ndarray], dict[str, list]]:
    """The stored fixtures, complex arrays put back together."""
    with np.load(folder / "report.npz") as data:
        stored = dict(data)
    arrays = {}
    for key, value in stored.items():
        name, part = key.rsplit("_", 1)
        if part == "re":
            arrays[name] = value + 1j * stored[f"{name}_im"] if f"{name}_im" in stored else value
    figures = json.loads((folder / "figures.json").read_text(encoding="utf-8"))
    return arrays, figures


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=FIXTURE_DIR, help="fixture folder")
    parser.add_argument("--png", type=Path, help="also print every figure to this folder")
    args = parser.parse_args(argv)
    if args.png:
        args.png.mkdir(parents=True, exist_ok=True)
    arrays, figures = run_octave(args.png)
    write_fixtures(arrays, figures, args.out)
    print(f"wrote {len(arrays)} arrays and the figures of 2 sessions to {args.out}")


if __name__ == "__main__":
    main()
