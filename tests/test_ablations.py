"""Ablation multiruns: every table's jobs compose to exactly its rows; make_tables lays a sweep out."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest
import yaml
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import OmegaConf

from train_helpers import REPO, TINY, run_script
from uad import CONFIG_DIR
from uad.ablations import TABLES, table_of
from uad.open_loop import MODEL_ROW, Evaluation

CONF = Path(CONFIG_DIR)
# keys that follow a row's value by interpolation or by the row's config-group choice
GROUP_NODES = {"model": ("model",), "detector": ("detector",)}


def _make_tables():
    spec = importlib.util.spec_from_file_location("make_tables", REPO / "scripts" / "make_tables.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["make_tables"] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def _flat(node, prefix="") -> dict:
    if isinstance(node, dict):
        out = {}
        for k, v in node.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out or {prefix[:-1]: {}}
    return {prefix[:-1]: node}


def _compose(overrides):
    cfg = compose("train", overrides=overrides, return_hydra_config=True)
    choices = dict(cfg.hydra.runtime.choices)
    sweep = dict(cfg.hydra.sweeper.params)
    plain = OmegaConf.to_container(cfg, resolve=False)
    del plain["hydra"]
    return cfg, choices, sweep, _flat(plain)


@pytest.mark.parametrize("name", list(TABLES))
def test_ablation_file_sweeps_exactly_the_tables_rows(name):
    table = table_of(name)
    text = (CONF / "ablation" / f"{name}.yaml").read_text()
    assert text.startswith("# @package _global_\n")
    assert f"python train.py -m ablation={name}" in text  # the command that runs it
    params = yaml.safe_load(text)["hydra"]["sweeper"]["params"]
    # every row at three seeds by default (a `seed=` override on the command line replaces the list)
    assert params == {f"+rows/{name}": ",".join(r.key for r in table.rows), "seed": "1,2,3"}
    assert table.reference in [r.key for r in table.rows]
    files = sorted(p.stem for p in (CONF / "rows" / name).glob("*.yaml"))
    assert files == sorted(r.key for r in table.rows)
    for row in table.rows:
        assert len(row.cells) == len(table.header), (name, row.key)


@pytest.mark.slow
@pytest.mark.parametrize("experiment", [None, "synthetic", "driving_contact"])
def test_every_job_composes_to_its_row(experiment):
    """Compose each job as the sweep would; the values that differ from the table's base are the row's."""
    extra = [f"experiment={experiment}"] if experiment else []
    GlobalHydra.instance().clear()
    counts = {}
    with initialize_config_dir(CONFIG_DIR, version_base="1.3"):
        for name, table in TABLES.items():
            _, base_choices, _, base = _compose([f"ablation={name}", *extra])
            assert base_choices["experiment"] == (experiment or "uad_base")
            jobs = {}
            for row in table.rows:
                cfg, choices, _, flat = _compose([f"ablation={name}", f"+rows/{name}={row.key}", *extra])
                for key, value in row.values.items():
                    got = OmegaConf.select(cfg, key)
                    got = OmegaConf.to_container(got) if OmegaConf.is_config(got) else got
                    assert got == value, f"{name}/{row.key}: {key}={got!r}, the table says {value!r}"
                for group, option in row.groups.items():
                    assert choices[group] == option, f"{name}/{row.key}: {group}={choices[group]}"
                allowed = [k for k in row.values] + [n for g in row.groups for n in GROUP_NODES[g]]
                changed = {k for k in set(flat) | set(base) if flat.get(k, "?") != base.get(k, "?")}
                stray = sorted(
                    k for k in changed if not any(k == a or k.startswith(a + ".") for a in allowed)
                )
                assert not stray, f"{name}/{row.key} changes keys outside its row: {stray}"
                jobs[row.key] = {k: flat.get(k) for k in changed}
            assert len({json.dumps(v, sort_keys=True, default=str) for v in jobs.values()}) == len(table.rows)
            counts[name] = len(jobs)
    assert counts == {
        "main": 3, "losses": 6, "dreaming": 4, "direction": 3, "angular": 2, "scenes": 2,
        "partition_angle": 6, "delta": 5, "backbone": 6, "gt_boxes": 4, "roi": 6, "resolution": 3,
        "detection_head": 2,
    }  # fmt: skip


def _metrics(l2: float, col: float) -> dict:
    """A metrics.json row: every protocol, horizon and command with the given numbers."""
    row = {}
    for prefix in ("", "straight/", "left/", "right/"):
        for proto in ("noavg", "temavg", "bevplanner"):
            for s in ("1s", "2s", "3s", "avg"):
                row[f"{prefix}{proto}/l2_{s}"] = l2
                row[f"{prefix}{proto}/col_{s}"] = col + (proto == "bevplanner")
                if proto == "bevplanner":
                    row[f"{prefix}{proto}/int_{s}"] = 0.5
            row[f"{prefix}{proto}/n"] = 10.0
    return row


def _report(model: dict, same: dict, ego_status: bool = False) -> dict:
    """A metrics.json as uad.open_loop writes it: the model row and its same-input baseline's row."""
    name, title = ("ego_state_mlp", "Ego-state MLP") if ego_status else ("ego_motion_mlp", "Ego-motion MLP")
    reads = ("ego_motion", "command", "ego_status") if ego_status else ("ego_motion", "command")
    rows = {MODEL_ROW: model, title: same}
    return Evaluation(rows, "ego" if ego_status else "strict", reads, name, {name: title}).to_json()


def _job(root: Path, num: int, override: str, metrics: dict | None, error: str = "") -> None:
    job = root / str(num)
    (job / ".hydra").mkdir(parents=True)
    (job / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump([override, "experiment=synthetic"]))
    if metrics is not None:
        (job / "metrics.json").write_text(json.dumps(metrics))
    if error:
        (job / "error.txt").write_text(f"Traceback (most recent call last):\n{error}\n")


def test_make_tables_marks_failed_and_missing_rows(tmp_path):
    mt = _make_tables()
    _job(tmp_path, 0, "+rows/losses=imi", _report(_metrics(3.25, 0.5), _metrics(9.0, 2.0)))
    _job(tmp_path, 1, "+rows/losses=all", None, "RuntimeError: loss is nan at step 7")
    path = mt.main([str(tmp_path)])
    md = path.read_text()
    lines = {
        ln.split("|")[1].strip(): ln for ln in md.splitlines() if ln.startswith("| ") and "---" not in ln
    }
    assert [k for k in lines if k.isdigit()] == [
        "1",
        "2",
        "3",
        "4",
        "5",
        "6",
    ]  # the paper's six rows, in order
    assert "3.25" in lines["1"] and "failed" not in lines["1"]
    # the row's same-input baseline in three trailing columns (name, Avg L2, Avg collision), then its seeds
    assert lines["1"].rstrip().endswith("| Ego-motion MLP | 9.00 | 2.00 | 1 |")
    assert lines["6"].count("failed") == 8 + 3 and lines["2"].count("missing") == 8 + 3
    assert "9.00" in lines["Ego-motion MLP"]  # --baseline: the baseline rows themselves
    assert "RuntimeError: loss is nan at step 7" in md
    tex = (tmp_path / "tables.tex").read_text()
    assert r"\label{tab:ablate-loss}" in tex and "failed" in tex and r"\checkmark" in tex


def test_make_tables_main_and_command_layouts(tmp_path):
    mt = _make_tables()
    _job(tmp_path / "main", 0, "+rows/main=uad", {MODEL_ROW: _metrics(1.5, 0.25)})
    _job(tmp_path / "main", 1, "+rows/main=uad_ego", {MODEL_ROW: _metrics(0.75, 0.25)})
    md = mt.main([str(tmp_path / "main"), "--fps", "none"]).read_text()
    assert "UAD-Tiny (Ours) | None | missing" in md and "UAD‡ (Ours) | None | 1.50" in md
    ego = next(ln for ln in md.splitlines() if ln.startswith("| UAD‡⋄"))
    assert (
        ego.split("|")[3].strip() == "0.75" and ego.split("|")[7].strip() == "1.25"
    )  # BEV-Planner collision
    assert ego.rstrip().endswith("| - | - | - | 1 | - |")  # a metrics.json from before the baselines package
    # the ego-status row is compared with the ego-state MLP, in its block's columns (TemAvg L2, BEV-Planner col)
    _job(tmp_path / "main2", 0, "+rows/main=uad", _report(_metrics(1.5, 0.25), _metrics(2.0, 0.5)))
    _job(
        tmp_path / "main2", 1, "+rows/main=uad_ego", _report(_metrics(0.75, 0.25), _metrics(0.5, 0.75), True)
    )
    md = mt.main([str(tmp_path / "main2"), "--fps", "none"]).read_text()
    rows = [ln for ln in md.splitlines() if ln.startswith(("| UAD (Ours)", "| UAD‡⋄"))]
    assert rows[0].rstrip().endswith("| Ego-motion MLP | 2.00 | 0.50 | 1 | - |")
    assert rows[1].rstrip().endswith("| Ego-state MLP | 0.50 | 1.75 | 1 | - |")
    # every baseline row of a finished job follows each block, unless --no-baseline
    assert sum(ln.startswith("| Ego-motion MLP |") for ln in md.splitlines()) == 3
    md = mt.main([str(tmp_path / "main2"), "--fps", "none", "--no-baseline"]).read_text()
    assert not any(ln.startswith("| Ego-motion MLP |") for ln in md.splitlines())
    _job(tmp_path / "scenes", 0, "+rows/scenes=uad", {MODEL_ROW: _metrics(0.9, 0.2)})
    md = mt.main([str(tmp_path / "scenes")]).read_text()
    assert "go straight (10 samples)" in md and "| UAD* (Ours) | missing |" in md
    _job(tmp_path / "scenes2", 0, "+rows/scenes=uad", _report(_metrics(0.9, 0.2), _metrics(1.25, 0.5)))
    md = mt.main([str(tmp_path / "scenes2")]).read_text()
    assert "| UAD (Ours): Ego-motion MLP (same inputs) | 1.25 | 0.50 |" in md
    assert r"\label{tab:ablate-dirsample}" in (tmp_path / "scenes" / "tables.tex").read_text()


def test_make_tables_errors_name_the_problem(tmp_path):
    mt = _make_tables()
    with pytest.raises(SystemExit, match="is not a directory"):
        mt.main([str(tmp_path / "nope")])
    with pytest.raises(SystemExit, match=r"no job dir .*\+rows/<table>=<row>"):
        mt.main([str(tmp_path)])
    _job(tmp_path, 0, "+rows/losses=imi", None)
    _job(tmp_path, 1, "+rows/delta=delta_0_5", None)
    with pytest.raises(SystemExit, match=r"mixes tables \['delta', 'losses'\]"):
        mt.main([str(tmp_path)])
    _job(tmp_path / "bad", 0, "+rows/losses=typo", None)
    with pytest.raises(KeyError, match="table 'losses' has no row 'typo'"):
        mt.main([str(tmp_path / "bad")])


# a smaller step than TINY's: one batch of one sample per split
SMALLER = ["data.batch_size=1", "trainer.limit_train_batches=1", "trainer.limit_val_batches=1",
           "callbacks.visualization=null", "logger=csv"]  # fmt: skip


@pytest.mark.slow
def test_tiny_losses_sweep_end_to_end(tmp_path):
    """Two jobs of the losses table train, evaluate and come back as rows 1 and 6 of Tab. 3."""
    sweep = tmp_path / "multirun"
    args = ["train.py", "-m", "ablation=losses", "experiment=synthetic", "+rows/losses=imi,all", "seed=1"]
    logs = f"paths.log_dir={tmp_path / 'logs'}"  # run reuse looks only at this test's runs
    # two training jobs in a row: a loaded 2-core machine needs more than run_script's 10 minutes
    proc = run_script([*args, *TINY, *SMALLER, logs, f"hydra.sweep.dir={sweep}"], cwd=REPO, timeout=1500)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = [yaml.safe_load((sweep / n / ".hydra" / "overrides.yaml").read_text())[0] for n in ("0", "1")]
    assert rows == ["+rows/losses=imi", "+rows/losses=all"]
    md = _make_tables().main([str(sweep), "--out", str(tmp_path / "out")]).read_text()
    lines = [ln for ln in md.splitlines() if ln.startswith("| ")]
    first, last = (
        next(ln for ln in lines if ln.startswith("| 1 ")),
        next(ln for ln in lines if ln.startswith("| 6 ")),
    )
    keys = [f"noavg/{q}_{s}" for q in ("l2", "col") for s in ("1s", "2s", "3s", "avg")]
    for line, job in ((first, "0"), (last, "1")):
        cells = [c.strip() for c in line.strip("|").split("|")][6:]
        evaluation = Evaluation.from_json(json.loads((sweep / job / "metrics.json").read_text()))
        ours, same = evaluation.rows[MODEL_ROW], evaluation.rows[evaluation.same_input_row]
        assert evaluation.same_input_row == "Ego-state MLP"  # the synthetic model's (diamond inputs)
        # each cell is its job's metrics.json value in its own column, then the same-input baseline's
        expected = [f"{ours[k]:.2f}" for k in keys] + ["Ego-state MLP"]
        expected += [f"{same[k]:.2f}" for k in ("noavg/l2_avg", "noavg/col_avg")] + ["1"]
        assert cells == expected, line
        assert ours["noavg/l2_avg"] > 0.01 and ours["noavg/l2_avg"] != same["noavg/l2_avg"], line
    assert sum("missing" in ln for ln in lines) == 4 + 4  # rows 2-5 in the table and in the job list
    assert (tmp_path / "out" / "tables.tex").is_file()


@pytest.mark.slow
def test_failed_jobs_do_not_stop_the_sweep(tmp_path):
    """Backbone rows whose weight files are absent fail; the sweep runs both and the cells say so."""
    sweep = tmp_path / "multirun"
    rows = "+rows/backbone=r50_imagenet,r101_coco"
    args = [
        "train.py",
        "-m",
        "ablation=backbone",
        "experiment=synthetic",
        rows,
        "seed=1",
        f"model.backbone.weights_dir={tmp_path}",
    ]
    # the rows' own pretrained=imagenet must stand: TINY's random-init override is left out
    tiny = [o for o in TINY if not o.startswith("model.backbone.pretrained=")]
    logs = f"paths.log_dir={tmp_path / 'logs'}"
    proc = run_script([*args, *tiny, *SMALLER, logs, f"hydra.sweep.dir={sweep}"], cwd=REPO)
    assert proc.returncode != 0  # Hydra re-raises the first failure after the last job
    for n in ("0", "1"):
        assert "backbone weights not found" in (sweep / n / "error.txt").read_text()
    md = _make_tables().main([str(sweep), "--fps", "none"]).read_text()
    cells = {ln.split("|")[1].strip(): ln for ln in md.splitlines() if ln.startswith("| ")}
    assert cells["2"].count("failed") == 8 + 3 and cells["5"].count("failed") == 8 + 3
    assert cells["1"].count("missing") == 8 + 3
    assert md.count("FileNotFoundError: backbone weights not found") == 2


@pytest.mark.slow
def test_make_tables_measures_fps_from_the_jobs_model_config(tmp_path):
    model = OmegaConf.load(CONF / "model" / "uad_synthetic.yaml")
    tiny = {
        k.split("=")[0][len("model.") :]: yaml.safe_load(k.split("=")[1])
        for k in TINY
        if k.startswith("model.")
    }
    for key, value in tiny.items():
        OmegaConf.update(model, key, value)
    _job(tmp_path, 0, "+rows/partition_angle=theta_30", {MODEL_ROW: _metrics(1.0, 0.5)})
    OmegaConf.save(OmegaConf.create({"model": model}), tmp_path / "0" / "config_resolved.yaml")
    md = _make_tables().main([str(tmp_path), "--device", "cpu", "--fps-iters", "1"]).read_text()
    row = next(ln for ln in md.splitlines() if ln.startswith("| 6 | 30°"))
    assert float(row.strip("|").split("|")[-1]) > 0 and "FPS: measured" in md
    assert next(ln for ln in md.splitlines() if ln.startswith("| 1 | 1°")).rstrip().endswith("| - |")


@pytest.mark.slow
def test_seed_sweep_collects_into_mean_std_and_the_next_table_reuses_it(tmp_path, monkeypatch):
    """Two seeds of Tab. 3's full method train and collect into one mean ± std cell; their per-sample
    files reproduce metrics.json on the same val samples; Tab. 4's full method (the same resolved
    config) then reuses both runs instead of training."""
    from uad.ablations.seeds import MeanStd
    from uad.metrics import per_sample

    common = [*TINY, *SMALLER, "baseline=[mean_trajectory]", f"paths.log_dir={tmp_path / 'logs'}", "seed=1,2"]
    first, second = tmp_path / "losses", tmp_path / "dreaming"
    args = ["train.py", "-m", "ablation=losses", "experiment=synthetic", "+rows/losses=all"]
    proc = run_script([*args, *common, f"hydra.sweep.dir={first}"], cwd=REPO)
    assert proc.returncode == 0, proc.stderr[-3000:]
    reports = [json.loads((first / n / "metrics.json").read_text())["rows"] for n in ("0", "1")]
    samples = [per_sample.load(first / n / "per_sample.npz") for n in ("0", "1")]
    assert samples[0]["token"].tolist() == samples[1]["token"].tolist()  # the same val samples
    for report, data in zip(reports, samples):
        for name, title in (("model", MODEL_ROW), ("mean_trajectory", "Mean trajectory")):
            for metric in ("l2", "col"):
                values = per_sample.sample_values(data["rows"][name], metric)
                assert values.mean() == pytest.approx(report[title][f"noavg/{metric}_avg"], abs=1e-5)
    l2 = MeanStd([r[MODEL_ROW]["noavg/l2_avg"] for r in reports])
    assert l2.std > 0  # two seeds, two models
    md = _make_tables().main([str(first), "--bootstrap", "200"]).read_text()
    row = next(ln for ln in md.splitlines() if ln.startswith("| 6 "))
    assert f"| {l2:.2f} ± {l2.std:.2f} |" in row and row.rstrip().endswith("| 2 |")  # cell, 2 seeds
    drm = [json.loads((first / n / "train_terms.json").read_text())["mean_last_n"]["drm"] for n in ("0", "1")]
    assert all(v > 0 for v in drm)

    args = ["train.py", "-m", "ablation=dreaming", "experiment=synthetic", "+rows/dreaming=both"]
    proc = run_script([*args, *common, f"hydra.sweep.dir={second}"], cwd=REPO)
    assert proc.returncode == 0, proc.stderr[-3000:]
    for n in ("0", "1"):
        note = json.loads((second / n / "reused.json").read_text())
        assert note["source"] == str((first / n).resolve()) and not (second / n / "checkpoints").exists()
        assert (second / n / "metrics.json").read_text() == (first / n / "metrics.json").read_text()
    md = _make_tables().main([str(second), "--bootstrap", "200"]).read_text()
    row = next(ln for ln in md.splitlines() if ln.startswith("| 4 "))
    cell = MeanStd(drm)
    assert f"| {l2:.2f} ± {l2.std:.2f} |" in row and f"| {cell:.2e} ± {cell.std:.1e} |" in row
    assert md.count("ok, reused from") == 2
    monkeypatch.chdir(tmp_path)  # a twin under the working directory is named by its relative path
    md = _make_tables().main([str(second), "--bootstrap", "200", "--fps", "none"]).read_text()
    assert "| 0 | ok, reused from losses/0 |" in md and "| 1 | ok, reused from losses/1 |" in md


def _drive(root: Path, num: int, row: str, seed: int, routes: list[tuple[str, float, int, list]]) -> None:
    """A driven job: metrics.json and one route JSON per (name, ds, collisions, passages)."""
    job = root / str(num)
    (job / ".hydra").mkdir(parents=True)
    (job / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump([f"+rows/losses={row}", f"seed={seed}"]))
    (job / "metrics.json").write_text(json.dumps(_report(_metrics(1.0 + num, 0.5), _metrics(2.0, 1.0))))
    folder = job / "cl_val" / "closed_loop" / "uad"
    folder.mkdir(parents=True)
    (folder.parent / "summary.json").write_text("{}")
    for name, ds, collisions, passages in routes:
        route = {"route": name, "ds": ds, "rc": 100.0, "penalty": ds / 100, "outside_share": 0.0}
        route["length_m"] = 250.0
        route["infractions"] = [{"kind": "collision_vehicle"}] * collisions + [{"kind": "red_light"}]
        route["junctions"] = [{"command": c, "outcome": o} for c, o in passages]
        (folder / f"{name}.json").write_text(json.dumps(route))


def test_closed_loop_collection_pairs_routes_and_passages(tmp_path):
    """Routes pair by name, passages by (route, index) among those both rows reached; collisions per
    route km count collision infractions only; an L2 claim reads as DS with the sign turned."""
    from uad.ablations.driven import closed_loop_claim, find_drives, seed_values
    from uad.ablations.driven_layout import render_closed_loop
    from uad.ablations.jobs import find_jobs

    sweep = tmp_path / "multirun"
    turns = [("left", "in_lane"), ("left", "collided"), ("right", "not_reached")]
    for seed in (1, 2):
        _drive(sweep, 2 * seed, "all", seed, [("r0", 60.0, 0, turns), ("r1", 40.0, 1, [])])
        _drive(
            sweep,
            2 * seed + 1,
            "imi",
            seed,
            [("r0", 50.0, 2, [("left", "in_lane")] * 2), ("r1", 20.0, 1, [])],
        )
    table, jobs = find_jobs(sweep)
    drives = find_drives(jobs, "cl_val")
    assert set(drives) == {"all", "imi"} and find_drives(jobs, "cl_other") == {}
    keys, col = seed_values(drives["imi"], "col_km")[1]
    assert list(keys) == ["r0", "r1"] and list(col) == [8.0, 4.0]  # 2 and 1 collisions over 0.25 km
    keys, left = seed_values(drives["all"], "turn_left")[2]
    assert list(keys) == ["r0#0", "r0#1"] and list(left) == [1.0, 0.0]
    assert len(seed_values(drives["all"], "turn_right")[1][0]) == 0  # not reached: not a passage
    assert closed_loop_claim(table.claims[0]) == ("ds", 1)
    assert closed_loop_claim(table.claims[1]) == ("col_km", -1)
    scenes = table_of("scenes").claims[0]
    assert closed_loop_claim(scenes) == ("turn_left", 1)
    rows, md, tex = render_closed_loop(table, jobs, drives, n_boot=200)
    row6 = next(ln for ln in rows.splitlines() if ln.startswith("| 6 |"))
    assert "| 2 | 50.00 ± 0.00 |" in row6 and "50 % of 4" in row6, row6  # DS per seed (60 + 40) / 2
    paired = next(ln for ln in md.splitlines() if ln.startswith("| 1 (imi) | 2 |"))
    # per route -10 and -20 DS, +8 and 0 collisions per km; left passages: +0 and +1 driven in lane
    assert "| -15.00 [-20.00, -10.00] | +4.00 [+0.00, +8.00] | - | +0.50 [+0.00, +1.00] | - |" in paired, (
        paired
    )
    assert "All five terms (UAD) lower Avg L2" in md and "**reproduced**" in md
    assert r"\begin{tabular}" in tex


def test_closed_loop_collection_errors_name_the_tag_and_the_override(tmp_path):
    sweep = tmp_path / "multirun"
    _drive(sweep, 0, "all", 1, [("r0", 60.0, 0, [])])
    with pytest.raises(SystemExit, match="driven under 'cl_long'.*drive_ablation.py"):
        _make_tables().main([str(sweep), "--closed-loop", "cl_long"])
    spec = importlib.util.spec_from_file_location("drive_ablation", REPO / "scripts" / "drive_ablation.py")
    drive = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(drive)
    with pytest.raises(SystemExit, match="override 'ckpt_path=x' is set per job"):
        drive.main([str(sweep), "--tag", "cl_val", "ckpt_path=x"])
    with pytest.raises(SystemExit, match="--tag 'a/b' must be a plain folder name"):
        drive.main([str(sweep), "--tag", "a/b"])
    assert drive.main([str(sweep), "--tag", "cl_val"]) == 0  # driven already: nothing to run


def test_the_sweep_dir_resolves_before_any_job_runs():
    """Hydra's sweeper resolves `hydra.sweep.dir` before it sets the Hydra config a job's `${hydra:...}`
    reads, so the documented `python train.py -m ablation=<table> experiment=...` must not go through it."""
    GlobalHydra.instance().clear()
    with initialize_config_dir(CONFIG_DIR, version_base="1.3"):
        for name in TABLES:
            cfg = compose(
                "train", overrides=[f"ablation={name}", "experiment=synthetic"], return_hydra_config=True
            )
            sweep = OmegaConf.select(cfg, "hydra.sweep.dir")  # resolved here, with no Hydra config set
            assert f"/train/ablation-{name}-synthetic/multiruns/" in sweep, sweep
        plain = compose("train", overrides=["experiment=synthetic"], return_hydra_config=True)
        assert "/train/synthetic/multiruns/" in OmegaConf.select(plain, "hydra.sweep.dir")
