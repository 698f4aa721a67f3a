"""Closed-loop tables in the docs are what `scripts/closed_loop_records.py` prints from the committed
records (docs/results/records/), and its manifests name their problems."""

import json
import runpy

import pytest

from train_helpers import REPO, run_script

RECORDS = REPO / "docs" / "results" / "records"
script = runpy.run_path(str(REPO / "scripts" / "closed_loop_records.py"))


def quoted_docs() -> str:
    return "\n".join(p.read_text() for p in [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))])


@pytest.mark.parametrize("manifest", sorted(RECORDS.glob("*.yaml")), ids=lambda p: p.stem)
def test_the_docs_quote_each_manifest_as_the_command_prints_it(manifest):
    name = manifest.relative_to(REPO).as_posix()
    block = f"<!-- records: {name} -->\n{script['render'](manifest)}\n"
    assert block in quoted_docs(), (
        f"no doc quotes {name} as `python scripts/closed_loop_records.py {name}` prints it"
    )


def test_there_are_manifests_and_the_command_prints_them():
    manifests = sorted(RECORDS.glob("*.yaml"))
    assert manifests
    proc = run_script(["scripts/closed_loop_records.py", str(manifests[0].relative_to(REPO))], REPO)
    assert proc.returncode == 0, proc.stderr
    assert "| agent | DS | RC |" in proc.stdout


def test_bad_manifests_are_named(tmp_path):
    record = {"kind": "closed_loop", "metrics": {"expert": {}}}
    (tmp_path / "r.json").write_text(json.dumps(record))
    cases = {
        "rows:\n  - {name: a, agent: uad}\n": r"row 0 lacks \['record'\]",
        "rows:\n  - {name: a, agent: uad, record: /nowhere.json}\n": r"row 'a': no record /nowhere.json",
        f"rows:\n  - {{name: a, agent: uad, record: {tmp_path / 'r.json'}}}\n": "no closed-loop record of agent 'uad'",
        "rows: []\n": "no rows",
    }
    for i, (text, message) in enumerate(cases.items()):
        manifest = tmp_path / f"m{i}.yaml"
        manifest.write_text(text)
        with pytest.raises((KeyError, FileNotFoundError, ValueError), match=message):
            script["load_rows"](manifest)
