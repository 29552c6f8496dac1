"""The benchmark script runs and agrees with itself (a smoke run: no timing is asserted)."""

import importlib.util
import json

from robotlab_tools import ROOT

BENCH = ROOT / "benchmarks" / "run.py"


def test_benchmark_script_runs(tmp_path):
    spec = importlib.util.spec_from_file_location("bench_run", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    rows = module.main(["--repeat", "1", "--no-notebooks", "--no-browser",
                        "--json", str(tmp_path / "out.json")])
    saved = json.loads((tmp_path / "out.json").read_text())
    assert [r["case"] for r in saved["rows"]] == [r["case"] for r in rows]
    assert all(r["seconds"] > 0 for r in rows)
