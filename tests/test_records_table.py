"""Results tables in the docs are what `scripts/records_table.py` prints from the committed
records (docs/results/records/), and its manifests name their problems."""

import json
import runpy

import pytest

from train_helpers import REPO, run_script

RECORDS = REPO / "docs" / "results" / "records"
script = runpy.run_path(str(REPO / "scripts" / "records_table.py"))


def quoted_docs() -> str:
    return "\n".join(p.read_text() for p in [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))])


def each_manifest_fails(tmp_path, cases: dict, read) -> None:
    """Each manifest text of `cases` makes `read` raise an error that matches its message."""
    for i, (text, message) in enumerate(cases.items()):
        manifest = tmp_path / f"m{i}.yaml"
        manifest.write_text(text)
        with pytest.raises((KeyError, FileNotFoundError, ValueError), match=message):
            read(manifest)


@pytest.mark.parametrize("manifest", sorted(RECORDS.glob("*.yaml")), ids=lambda p: p.stem)
def test_the_docs_quote_each_manifest_as_the_command_prints_it(manifest):
    name = manifest.relative_to(REPO).as_posix()
    block = f"<!-- records: {name} -->\n{script['render'](manifest)}\n"
    assert block in quoted_docs(), (
        f"no doc quotes {name} as `python scripts/records_table.py {name}` prints it"
    )


def test_there_are_manifests_and_the_command_prints_them():
    manifests = sorted(RECORDS.glob("*.yaml"))
    assert RECORDS / "driving_val.yaml" in manifests
    proc = run_script(["scripts/records_table.py", "docs/results/records/driving_val.yaml"], REPO)
    assert proc.returncode == 0, proc.stderr
    assert "<!-- records: docs/results/records/driving_val.yaml -->\n| agent | DS | RC |" in proc.stdout


def test_bad_manifests_are_named(tmp_path):
    record = {"kind": "closed_loop", "metrics": {"expert": {}}}
    (tmp_path / "r.json").write_text(json.dumps(record))
    cases = {
        "rows:\n  - {name: a, agent: uad}\n": r"row 0 lacks \['record'\]",
        "rows:\n  - {name: a, agent: uad, record: /nowhere.json}\n": r"row 'a': no record /nowhere.json",
        f"rows:\n  - {{name: a, agent: uad, record: {tmp_path / 'r.json'}}}\n": "no closed-loop record of agent 'uad'",
        "rows: []\n": "no rows",
    }
    each_manifest_fails(tmp_path, cases, script["load_rows"])


def _record(path, agent, ds_per_route, km=1.0, pedestrians=1):
    """A closed-loop record of one agent whose routes score `ds_per_route` ({route: DS})."""
    per_route = {name: {"ds": ds, "rc": 100.0, "penalty": ds / 100.0} for name, ds in ds_per_route.items()}
    ds = sum(ds_per_route.values()) / len(ds_per_route)
    summary = {
        "ds": ds, "rc": 100.0, "penalty": ds / 100.0, "outside_share": 0.1, "km": km,
        "counts": {"collision_pedestrian": pedestrians, "collision_vehicle": 0, "collision_static": 0},
        "ends": {"completed": len(per_route), "blocked": 0, "timeout": 0, "route_deviation": 0},
        "per_route": per_route,
    }  # fmt: skip
    path.write_text(json.dumps({"kind": "closed_loop", "metrics": {agent: summary}}))
    return str(path)


def test_a_manifest_over_seeds_gives_mean_std_and_the_paired_interval(tmp_path):
    uad = [_record(tmp_path / f"uad{k}.json", "uad", {"r1": 40.0 + 10 * k, "r2": 60.0}) for k in (1, 2)]
    cv = _record(tmp_path / "cv.json", "constant_velocity", {"r1": 20.0, "r2": 30.0})
    manifest = tmp_path / "m.yaml"
    manifest.write_text(
        f"rows:\n  - {{name: UAD, agent: uad, records: [{uad[0]}, {uad[1]}]}}\n"
        f"  - {{name: CV, agent: constant_velocity, records: [{cv}, {cv}]}}\n"
        "compare:\n  - {a: UAD, b: CV}\n"
    )
    text = script["render"](manifest)
    # UAD seeds: route means 55 and 60 -> 57.5 ± 3.5; pedestrians pooled: 2 over 2 km
    assert (
        "| UAD | 2 | 55.0 / 60.0 | **57.5 ± 3.5** | 100.0 ± 0.0 | 0.57 ± 0.04 | 10.0 ± 0.0 % | 1.00 |" in text
    )
    assert "| CV | 2 | 25.0 / 25.0 | **25.0 ± 0.0** |" in text
    # per seed: (30 + 30) / 2 = 30 and (40 + 30) / 2 = 35; their mean 32.5
    assert "- UAD − CV: DS +32.50 [" in text and "(per seed +30.00, +35.00)" in text


def test_a_seeds_manifest_sums_junction_passages_when_every_record_scores_them(tmp_path):
    from uad.closed_loop.junctions import turn_counts

    left_in, left_out = {"command": "left", "outcome": "in_lane"}, {"command": "left", "outcome": "left_lane"}
    right_hit = {"command": "right", "outcome": "collided"}
    paths = [_record(tmp_path / f"uad{k}.json", "uad", {"r1": 50.0}) for k in (1, 2)]
    for path, passages in zip(paths, [[left_in, right_hit], [left_in, left_out]]):
        data = json.loads(open(path).read())
        data["metrics"]["uad"]["turns"] = turn_counts([passages])
        open(path, "w").write(json.dumps(data))
    manifest = tmp_path / "m.yaml"
    manifest.write_text(f"rows:\n  - {{name: UAD, agent: uad, records: [{paths[0]}, {paths[1]}]}}\n")
    text = script["render"](manifest)
    assert (
        "| agent | right: in lane / reached | left: in lane / reached | straight: in lane / reached |" in text
    )
    assert "| UAD | 0 / 1 (0 %) | 2 / 3 (67 %) | 0 / 0 | 1 | 1 |" in text
    plain = tmp_path / "plain.json"
    manifest.write_text(
        f"rows:\n  - {{name: UAD, agent: uad, records: [{paths[0]}, {_record(plain, 'uad', {'r1': 5.0})}]}}\n"
    )
    assert "Junction passages" not in script["render"](manifest)  # a record from before the turn score


def test_bad_seed_manifests_are_named(tmp_path):
    a = _record(tmp_path / "a.json", "uad", {"r1": 50.0})
    other_routes = _record(tmp_path / "b.json", "uad", {"x9": 50.0})
    cases = {
        f"rows:\n  - {{name: a, agent: uad, records: [{a}]}}\n  - {{name: b, agent: uad, record: {a}}}\n": "not both",
        f"rows:\n  - {{name: a, agent: uad, records: [{a}]}}\ncompare:\n  - {{a: a, b: zz}}\n": "'zz', which is no row",
        f"rows:\n  - {{name: a, agent: uad, records: [{a}, {a}]}}\n  - {{name: b, agent: uad, records: [{a}, {other_routes}]}}\n"
        "compare:\n  - {a: a, b: b}\n": "share routes on 1 of their 2 seeds",
    }
    each_manifest_fails(tmp_path, cases, script["render"])


def _train_record(path, l2_avg, col_avg, kind="train", prefix="eval/noavg"):
    metrics = {f"{prefix}/l2_{h}": l2_avg * f for h, f in (("1s", 0.5), ("2s", 1.0), ("3s", 1.5))}
    metrics |= {f"{prefix}/col_{h}": col_avg for h in ("1s", "2s", "3s")}
    metrics |= {f"{prefix}/l2_avg": l2_avg, f"{prefix}/col_avg": col_avg}
    path.write_text(json.dumps({"kind": kind, "metrics": metrics}))
    return str(path)


def test_an_open_loop_manifest_gives_each_horizon_over_seeds_and_n_a_for_null(tmp_path):
    runs = [_train_record(tmp_path / f"t{k}.json", 1.0 + 0.2 * k, 0.5) for k in (0, 1)]
    raw_log = _train_record(tmp_path / "raw.json", 2.0, None, kind="eval")
    manifest = tmp_path / "m.yaml"
    manifest.write_text(
        f"kind: open_loop\nrows:\n  - {{name: UAD, records: [{runs[0]}, {runs[1]}]}}\n"
        f"  - {{name: raw log, records: [{raw_log}]}}\n"
    )
    text = script["render"](manifest)
    # L2 Avg 1.0 and 1.2: 1.10 ± 0.14; L2 1 s is half of it
    assert (
        "| UAD | 2 | 1.00 / 1.20 | 0.55 ± 0.07 | 1.10 ± 0.14 | 1.65 ± 0.21 | 1.10 ± 0.14 | 0.50 ± 0.00 |"
        in text
    )
    assert (
        "| raw log | 1 | 2.00 | 1.00 ± 0.00 | 2.00 ± 0.00 | 3.00 ± 0.00 | 2.00 ± 0.00 | n/a | n/a | n/a | n/a |"
        in text
    )


def test_bad_open_loop_manifests_are_named(tmp_path):
    run = _train_record(tmp_path / "t.json", 1.0, 0.5)
    closed = tmp_path / "c.json"
    closed.write_text(json.dumps({"kind": "closed_loop", "metrics": {}}))
    cases = {
        f"kind: open_loop\nrows:\n  - {{name: a, records: [{run}], metrics: eval/left/noavg}}\n": "has no eval/left/noavg/l2_1s",
        f"kind: open_loop\nrows:\n  - {{name: a, records: [{closed}]}}\n": "is no train or eval record",
        f"kind: open_loop\ncolumns: [l2_9s]\nrows:\n  - {{name: a, records: [{run}]}}\n": r"columns \['l2_9s'\]",
        "kind: open_loop\nrows:\n  - {name: a}\n": r"row 0 lacks \['records'\]",
        "kind: closed_lop\nrows: []\n": "kind='closed_lop' must be",
    }
    each_manifest_fails(tmp_path, cases, script["render"])


def test_a_rank_correlation_manifest_pairs_open_and_closed_loop_records(tmp_path):
    rows = []
    for k, (l2, col, ds) in enumerate(
        [(0.8, 0.3, 60.0), (0.9, 0.5, 50.0), (1.0, 0.4, 40.0), (1.1, 0.6, 45.0)]
    ):
        _train_record(tmp_path / f"t{k}.json", l2, col)
        closed = _record(tmp_path / f"c{k}.json", "uad", {"r1": ds})
        rows.append(f"  - {{name: ck{k}, open_loop: {tmp_path / f't{k}.json'}, closed_loop: {closed}}}")
    manifest = tmp_path / "m.yaml"
    manifest.write_text("kind: rank_correlation\nrows:\n" + "\n".join(rows) + "\n")
    text = script["render"](manifest)
    assert "| ck0 | 0.80 | 0.30 | 60.0 |" in text and "| ck3 | 1.10 | 0.60 | 45.0 |" in text
    # ranks of L2 1 2 3 4 against DS 4 3 1 2: rho = 1 - 6 * (9 + 1 + 4 + 4) / 60 = -0.8
    assert "- open-loop L2 Avg: -0.80 [" in text and "(n = 4)" in text
    cases = {
        "kind: rank_correlation\nrows:\n  - {name: a, open_loop: x.json}\n": r"row 0 lacks \['closed_loop'\]",
        f"kind: rank_correlation\nrows:\n  - {{name: a, open_loop: {tmp_path / 't0.json'}, metrics: eval/avg, closed_loop: x}}\n":
            "has no eval/avg/l2_avg",
        "kind: rank_correlation\nrows: []\n": "no rows",
    }  # fmt: skip
    each_manifest_fails(tmp_path, cases, script["render"])
