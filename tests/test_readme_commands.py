"""Every command of README.md's command table, run the way a user runs it, at toy size.

Each test starts the real script in a subprocess from the repo root (`python <script> ...`), shrunk by
Hydra overrides or flags only (tiny scene counts, `limit=`, few `iterations`, output in tmp dirs), and
checks the exit code and what the command is for: the files it writes and the table it prints. The
nuScenes commands run on the fixture the tests write (tests/nuscenes_fixture.py), the GroundingDINO
command on the tiny GroundingDINO of tests/test_labels_cache.py. Where another module already runs the
exact command, the table names that test instead of running it twice. The CARLA commands need a CARLA
server: the leaderboard's tests check the script's setup checks and the evaluator command it builds (a
dry run), and load the agent file by path as the evaluator does; the collection's print its config,
refuse a bad value and fail fast without a server (its pure parts: tests/test_carla_collect.py).

| README command | test |
|---|---|
| `make train` | test_make_targets_run_the_documented_commands, test_train_synthetic_trains_evaluates_and_prints_tables |
| `make test` | test_make_targets_run_the_documented_commands |
| `python train.py experiment=uad_base trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes` | test_train_uad_base_ddp_on_the_nuscenes_fixture |
| `python train.py -m ablation=losses [experiment=synthetic]` | tests/test_ablations.py::test_tiny_losses_sweep_end_to_end |
| `python scripts/make_tables.py <multirun dir>` | test_make_tables_collects_a_multirun |
| `python scripts/drive_ablation.py <multirun dir> --tag <tag> [routes=…]` | test_drive_ablation_drives_each_job_and_make_tables_collects_the_drives |
| `python scripts/make_tables.py <multirun dir> --closed-loop <tag>` | test_drive_ablation_drives_each_job_and_make_tables_collects_the_drives |
| `python eval.py ckpt_path=<ckpt or run dir or last> [data=…]` | test_eval_last_checkpoint_reproduces_the_train_time_metrics, test_train_on_town_raw_logs_with_cached_grounding_dino_rois |
| `python scripts/pseudo_labels.py data=nuscenes detector=grounding_dino data.dataset.root=…` | test_pseudo_labels_grounding_dino_on_the_nuscenes_fixture |
| `python scripts/export_raw_log.py town --out /data/raw_logs/town [--rig stp3]` | test_export_raw_log_from_the_town |
| `python scripts/export_raw_log.py nuscenes --root /data/nuscenes --version v1.0-mini --out /data/raw_logs/nus` | test_export_raw_log_from_nuscenes |
| `python scripts/pseudo_labels.py data=raw_log data.dataset.root=/data/raw_logs/town cache_dir=/data/roi/town` | test_train_on_town_raw_logs_with_cached_grounding_dino_rois |
| `python train.py data=raw_log data.dataset.root=/data/raw_logs/town detector=cached detector.cache_dir=/data/roi/town` | test_train_on_town_raw_logs_with_cached_grounding_dino_rois |
| `python scripts/prepare_nuscenes.py --root /data/nuscenes --version v1.0-trainval` | test_prepare_nuscenes_writes_the_index |
| `python train.py experiment=synthetic data.dataset.rig=stp3` | tests/test_rigs.py::test_four_camera_synthetic_experiment_trains_and_evaluates |
| `python scripts/preview.py data=synthetic out=preview.png` | test_preview_writes_a_png |
| `python scripts/benchmark.py mode=latency model=uad_tiny` | test_benchmark_latency_uad_tiny |
| `python scripts/data_stats.py --split val` | test_data_stats_prints_the_split_statistics |
| `python scripts/label_quality.py` | test_label_quality_prints_the_table |
| `python scripts/baseline_budget.py` | test_baseline_budget_prints_the_table |
| `python scripts/closed_loop.py ckpt_path=<run dir or ckpt> [agent=<agent or list>]` | test_closed_loop_drives_a_toy_run_dir, tests/test_closed_loop_app.py::test_script_config_writes_table_route_json_and_animation |
| `python train.py experiment=driving` | tests/test_driven_data.py::test_driving_experiment_trains_on_recovery_drives |
| `python train.py experiment=driving_target` | tests/test_driven_data.py::test_driving_experiment_trains_on_recovery_drives |
| `python train.py experiment=driving_path` | tests/test_driven_data.py::test_driving_experiment_trains_on_recovery_drives, tests/test_train.py::test_driving_path_experiment_is_the_recipe_its_records_ran |
| `python train.py experiment=driving_crossers` | tests/test_driven_data.py::test_driving_experiment_trains_on_recovery_drives |
| `python train.py experiment=driving_contact` | tests/test_driven_data.py::test_driving_experiment_trains_on_recovery_drives |
| `python scripts/ground_contact_check.py [--run <run dir>]` | tests/test_driven_data.py::test_driving_experiment_trains_on_recovery_drives |
| `python scripts/ground_contact_check.py --run <run dir> --batches 80 --calibrate 0.05` | tests/test_driven_data.py::test_driving_experiment_trains_on_recovery_drives |
| `python scripts/drive_settings.py <run dir> [--stop-calibration 0.05] [--release 20 4]` | tests/test_driven_data.py::test_driving_experiment_trains_on_recovery_drives |
| `python scripts/aggregate.py [recipe=driving] [init_ckpt=<run dir>]` | tests/test_driven_data.py::test_aggregation_loop_runs_at_toy_size_through_its_command |
| `python scripts/data_stats.py --split train --recovery 48` | tests/test_driven_data.py::test_data_stats_shows_how_far_recovery_samples_lie_from_the_lane |
| `python scripts/records_table.py docs/results/records/<table>.yaml` | tests/test_records_table.py::test_there_are_manifests_and_the_command_prints_them |
| `python scripts/closed_loop_compare.py --a <run dirs, seeds 1..n> --b <run dirs, same seeds>` | tests/test_closed_loop_compare.py::test_script_prints_the_table |
| `python scripts/plan_head_units.py <run dir> [<run dir> ...]` | test_plan_head_units_reads_a_toy_run_dir |
| `python scripts/residual_probe.py <run dir>` | test_residual_probe_reads_a_toy_run_dir |
| `python scripts/collision_approach.py <closed-loop run dir> [...]` | tests/test_collision_approach.py::test_script_counts_the_collisions_of_the_runs |
| `python scripts/carla_collect.py out=/data/carla_logs [town=Town05 episodes=10]` | test_carla_collect_prints_its_config_and_names_a_missing_server, tests/test_carla_collect.py::test_callback_readings_become_a_raw_log_the_data_source_reads |
| `scripts/carla_town05.sh <ckpt or run dir> short` | tests/test_carla_parts.py::test_town05_script_checks_its_setup_and_builds_the_leaderboard_command, tests/test_carla_agent.py::test_the_leaderboard_loads_the_agent_file_by_path |

`test_every_readme_command_has_a_test` fails when the README lists a command this table does not
name, when the table names a test that does not exist, or when none of a row's tests (with the
fixtures it asks for) names the command's script.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import socket
import subprocess
from pathlib import Path

import pytest
import yaml
from PIL import Image

import test_labels_cache
from train_helpers import REPO, TINY, TINY_EVAL, run_script
from uad.metrics import per_sample
from uad.open_loop import MODEL_ROW, read_metrics

tiny_gdino = test_labels_cache.tiny_gdino  # the module fixture: a GroundingDINO built offline, reused

# the toy model of train_helpers.TINY without its data/trainer part, for scripts that only build a model
TOY_MODEL = [o for o in TINY if o.startswith("model.")]
# one train and one val batch of one sample: what a command needs to show it trains and evaluates
ONE_STEP = [
    "data.batch_size=1",
    "trainer.limit_train_batches=1",
    "trainer.limit_val_batches=1",
    "callbacks.visualization=null",
    "logger=csv",
    "baseline=[mean_trajectory]",
]
NUSCENES = ["data=nuscenes", "data.dataset.version=v1.0-mini", "data.num_workers=0"]


def ok(proc: subprocess.CompletedProcess) -> str:
    """stdout + stderr of a command that must have exited 0 (its log tail in the failure message)."""
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, log[-4000:]
    return log


def readme_commands() -> list[str]:
    """The backticked commands in the first column of README.md's `## Commands` table."""
    text = (REPO / "README.md").read_text()
    section = text.split("\n## Commands", 1)[1].split("\n## ", 1)[0]
    rows = [ln for ln in section.splitlines() if ln.startswith("|")][2:]  # skip header and separator
    return [cmd for row in rows for cmd in re.findall(r"`([^`]+)`", row.split("|")[1])]


def documented_tests() -> dict[str, list[str]]:
    """README command -> test names, from the table in this module's docstring."""
    rows = [ln for ln in __doc__.splitlines() if ln.startswith("| `")]
    table = {}
    for row in rows:
        command, tests = (cell.strip() for cell in row.strip("|").split("|"))
        table[command.strip("`")] = [t.strip() for t in tests.split(",")]
    return table


def test_every_readme_command_has_a_test():
    commands, table = readme_commands(), documented_tests()
    assert len(commands) >= 12, commands  # the parser still finds the table
    untested = [c for c in commands if c not in table]
    assert not untested, f"README commands without a test in {Path(__file__).name}'s table: {untested}"
    for command, tests in table.items():
        sources = [_test_source(name, command) for name in tests]
        script = _script_of(command)
        assert any(script in src for src in sources), f"{command}: none of {tests} runs {script}"


def _script_of(command: str) -> str:
    """What a test that runs `command` must name: the script's file name, or make's target."""
    if command.startswith("make "):
        return f'"{command.split()[1]}"'
    return next(Path(tok).name for tok in command.split() if tok.endswith((".py", ".sh")))


def _test_source(name: str, command: str) -> str:
    """The source of a test (this module's or `path::func`) and of the fixtures of its arguments that are
    defined in the same file or in conftest.py."""
    import ast

    path, _, func = name.rpartition("::")
    file = REPO / path if path else Path(__file__)
    text = file.read_text()
    defs = {}  # function name -> its source text
    for source in ((REPO / "tests" / "conftest.py").read_text(), text):
        for node in ast.parse(source).body:
            if isinstance(node, ast.FunctionDef):
                defs[node.name] = (node, ast.get_source_segment(source, node))
    assert func in defs and f"def {func}(" in text, f"{command}: {name} does not exist"
    node, source = defs[func]
    return "\n".join([source, *(defs[a.arg][1] for a in node.args.args if a.arg in defs)])


def make_dry_run(*args: str) -> str:
    """What `make -n <args>` would run (nothing runs); free of a calling make's MAKEFLAGS (CI's make test)."""
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    return ok(subprocess.run(["make", "-n", *args], cwd=REPO, env=env, capture_output=True, text=True))


def test_make_targets_run_the_documented_commands():
    """`make train` runs `train.py experiment=synthetic` (the toy run below), `make test` runs pytest."""
    assert ".venv/bin/python train.py experiment=synthetic seed=7" in make_dry_run("train", "ARGS=seed=7")
    assert ".venv/bin/python -m pytest -q" in make_dry_run("test", "ARGS=-q")
    assert "make test" in (REPO / ".ci" / "run").read_text()  # what CI runs


@pytest.fixture(scope="module")
def synthetic_run(tmp_path_factory):
    """`python train.py experiment=synthetic` (what `make train` runs) at toy size, in the default layout
    <paths.log_dir>/train/synthetic/runs/<timestamp>: (log dir, run dir, printed log)."""
    logs = tmp_path_factory.mktemp("readme") / "logs"
    proc = run_script(["train.py", "experiment=synthetic", *TINY, *ONE_STEP, f"paths.log_dir={logs}"], REPO)
    log = ok(proc)
    (run_dir,) = (logs / "train" / "synthetic" / "runs").iterdir()
    return logs, run_dir, log


@pytest.mark.slow
def test_train_synthetic_trains_evaluates_and_prints_tables(synthetic_run):
    _, run_dir, log = synthetic_run
    evaluation = read_metrics(run_dir / "metrics.json")
    baseline = evaluation.baselines["mean_trajectory"]
    assert "NoAvg" in log and f"| {MODEL_ROW} |" in log and f"| {baseline} |" in log  # the printed tables
    assert (run_dir / "checkpoints" / "last.ckpt").is_file() and (run_dir / "tables.md").is_file()
    ours = evaluation.rows[MODEL_ROW]
    assert ours["noavg/n"] == 1  # one val batch of one sample
    # the printed NoAvg row is metrics.json's, and that is the sample's own L2 (per_sample.npz), which an
    # untrained plan cannot bring to 0
    l2 = per_sample.sample_values(per_sample.load(run_dir / "per_sample.npz")["rows"]["model"], "l2")
    assert len(l2) == 1 and ours["noavg/l2_avg"] == pytest.approx(float(l2[0]), rel=1e-6) and l2[0] > 0.01
    noavg = log.split("### NoAvg", 1)[1]
    row = next(ln for ln in noavg.splitlines() if ln.startswith(f"| {MODEL_ROW} |"))
    assert row.split("|")[5].strip() == f"{ours['noavg/l2_avg']:.2f}", row  # the "L2 (m) Avg" cell
    # its run record keeps the model's row and each baseline's by name, as the README's tables read them
    record = json.loads((run_dir / "record.json").read_text())["metrics"]
    assert record["eval/noavg/l2_avg"] == ours["noavg/l2_avg"]
    assert record["eval/baseline/mean_trajectory/noavg/l2_avg"] == evaluation.rows[baseline]["noavg/l2_avg"]


@pytest.mark.slow
def test_closed_loop_drives_a_toy_run_dir(synthetic_run, tmp_path):
    """`python scripts/closed_loop.py ckpt_path=<run dir>`: the run's checkpoint and config drive a short
    route beside a baseline; the summary, the route files and the run record are written."""
    _, run_dir, _ = synthetic_run
    out = tmp_path / "cl"
    short = ["routes=smoke", "route_sets.smoke.count=1", "route_sets.smoke.length=60", "animate=false"]
    short += ["sim.score.timeout_per_metre=0.1", "baselines_fit.num_scenes=1"]
    proc = run_script(
        [
            "scripts/closed_loop.py",
            f"ckpt_path={run_dir}",
            "agent=[uad,constant_velocity]",
            *short,
            f"hydra.run.dir={out}",
        ],
        REPO,
    )
    log = ok(proc)
    table = (out / "closed_loop" / "summary.md").read_text()
    assert "| UAD (ours) |" in table and "| Constant velocity |" in table, table
    summary = json.loads((out / "closed_loop" / "summary.json").read_text())
    assert set(summary) == {"uad", "constant_velocity"} and 0.0 <= summary["uad"]["ds"] <= 100.0
    (route,) = (out / "closed_loop" / "uad").glob("*.json")
    assert json.loads(route.read_text())["ticks"], "the checkpoint planned no tick"
    record = json.loads((out / "closed_loop" / "record.json").read_text())
    assert record["kind"] == "closed_loop" and str(run_dir) in log


@pytest.mark.slow
def test_plan_head_units_reads_a_toy_run_dir(synthetic_run):
    """`python scripts/plan_head_units.py <run dir>`: the run's checkpoint and val batch give a table
    row; `make train`'s recipe has no plan prior nor braking mode, so their cells are "n/a", not numbers."""
    _, run_dir, _ = synthetic_run
    log = ok(run_script(["scripts/plan_head_units.py", str(run_dir), "--batches", "1"], REPO))
    (row,) = [line for line in log.splitlines() if line.startswith(f"| {run_dir} |")]
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[1:4] == ["relu", "–", "1"], row  # activation, prior, samples (one val sample)
    assert 0 <= float(cells[4].rstrip("%")) <= 100 and cells[5:] == ["n/a"] * 4, row


@pytest.mark.slow
def test_residual_probe_reads_a_toy_run_dir(synthetic_run):
    """`python scripts/residual_probe.py <run dir>`: the run's train and val batches give one R² row per
    feature set (at toy size the numbers mean nothing; that they are computed is the check)."""
    _, run_dir, _ = synthetic_run
    args = ["scripts/residual_probe.py", str(run_dir), "--train-batches", "4", "--val-batches", "1"]
    log = ok(run_script(args, REPO))
    rows = [line for line in log.splitlines() if line.startswith("| ") and "R²" not in line]
    assert [r.split("|")[1].strip() for r in rows] == [
        "ego inputs",
        "ego queries q",
        "sector objectness",
        "F_b along the prior's plan",
        "all",
        "M along the prior's plan (labels)",
    ]
    assert all(len(r.strip("|").split("|")) == 7 for r in rows), rows


@pytest.mark.slow
def test_eval_last_checkpoint_reproduces_the_train_time_metrics(synthetic_run, tmp_path):
    logs, run_dir, _ = synthetic_run
    out = tmp_path / "eval"
    args = ["eval.py", "experiment=synthetic", "ckpt_path=last", *TINY_EVAL, *ONE_STEP[:3], "baseline=[]"]
    ok(run_script([*args, f"paths.log_dir={logs}", f"hydra.run.dir={out}"], REPO))
    ours = read_metrics(out / "metrics.json").rows[MODEL_ROW]
    trained = read_metrics(run_dir / "metrics.json").rows[MODEL_ROW]
    for key in ("noavg/l2_avg", "noavg/col_avg", "temavg/l2_avg"):  # same checkpoint, same samples
        assert ours[key] == pytest.approx(trained[key], rel=1e-5, abs=1e-6), key
    assert "NoAvg" in (out / "tables.md").read_text() and (out / "objectness_pr_roc.png").is_file()


@pytest.mark.slow
def test_make_tables_collects_a_multirun(synthetic_run, tmp_path):
    """A sweep dir whose job 0 is the toy run as row 6 of the losses table (`+rows/losses=all`); the
    real two-job sweep is tests/test_ablations.py::test_tiny_losses_sweep_end_to_end."""
    _, run_dir, _ = synthetic_run
    sweep = tmp_path / "multirun"
    job = sweep / "0"
    (job / ".hydra").mkdir(parents=True)
    for name in ("metrics.json", "config_resolved.yaml"):
        shutil.copy(run_dir / name, job / name)
    (job / ".hydra" / "overrides.yaml").write_text(
        yaml.safe_dump(["+rows/losses=all", "experiment=synthetic"])
    )
    log = ok(run_script(["scripts/make_tables.py", str(sweep), "--fps-iters", "1"], REPO))
    md = (sweep / "tables.md").read_text()
    row6 = next(ln for ln in md.splitlines() if ln.startswith("| 6 "))
    l2 = read_metrics(job / "metrics.json").rows[MODEL_ROW]["noavg/l2_avg"]
    assert f"{l2:.2f}" in row6 and "failed" not in row6 and "missing" not in row6
    assert sum(ln.startswith(("| 1 ", "| 2 ")) and "missing" in ln for ln in md.splitlines()) == 2
    assert (
        sweep / "tables.tex"
    ).is_file() and "Ablation on the loss functions (Tab. 3)" in log  # printed too


@pytest.mark.slow
def test_drive_ablation_drives_each_job_and_make_tables_collects_the_drives(synthetic_run, tmp_path):
    """A losses sweep of two jobs: row 6 a copy of the toy run, row 1 a job that reused it (so both rows
    are one checkpoint, driven once into the twin's run dir). `drive_ablation.py` drives it on a short
    route, a second call drives nothing, and `make_tables.py --closed-loop` lays the drives out: each
    row's DS is its route JSON's, the paired difference of one checkpoint against itself is 0 and every
    claim reads inconclusive."""
    _, run_dir, _ = synthetic_run
    sweep = tmp_path / "multirun"
    full, reused = sweep / "0", sweep / "1"
    shutil.copytree(run_dir, full, ignore=shutil.ignore_patterns("tensorboard", "cl*"))
    (reused / ".hydra").mkdir(parents=True)
    for name in ("metrics.json", "per_sample.npz"):
        shutil.copy(run_dir / name, reused / name)
    (reused / "reused.json").write_text(json.dumps({"source": str(full)}))
    seed = yaml.safe_load((run_dir / "config_resolved.yaml").read_text())["seed"]
    for job, row in ((full, "all"), (reused, "imi")):
        (job / ".hydra").mkdir(exist_ok=True)
        (job / ".hydra" / "overrides.yaml").write_text(
            yaml.safe_dump([f"+rows/losses={row}", f"seed={seed}"])
        )
    short = ["routes=smoke", "route_sets.smoke.count=1", "route_sets.smoke.length=60", "animate=false"]
    drive = ["scripts/drive_ablation.py", str(sweep), "--tag", "cl_smoke", *short]
    log = ok(run_script([*drive, "sim.score.timeout_per_metre=0.1"], REPO))
    assert log.count("driving ->") == 1 and log.count(": driven (") == 1, log
    assert ok(run_script([*drive, "sim.score.timeout_per_metre=0.1"], REPO)).count(": driven (") == 2
    assert not (reused / "cl_smoke").exists()
    record = json.loads((full / "cl_smoke" / "closed_loop" / "record.json").read_text())
    assert str(full) in record["command"] and f"seed={seed}" in record["command"], record["command"]
    ok(run_script(["scripts/make_tables.py", str(sweep), "--closed-loop", "cl_smoke"], REPO))
    md = (sweep / "tables_cl_smoke.md").read_text()
    (route,) = (full / "cl_smoke" / "closed_loop" / "uad").glob("*.json")
    ds = json.loads(route.read_text())["ds"]
    table = md.split("### Paired")[0].splitlines()
    for row in (next(ln for ln in table if ln.startswith(f"| {n} |")) for n in (1, 6)):
        assert f"| 1 | {ds:.2f} |" in row, md  # one seed driven, its one route's DS
    assert sum("not driven" in ln for ln in table) == 4  # rows 2-5
    paired = next(ln for ln in md.splitlines() if ln.startswith("| 1 (imi) | 1 |"))
    assert "+0.00 [+0.00, +0.00]" in paired, paired
    # rows 1 and 6 decide two claims (L2 read as DS, collision as collisions per km); the rest lack a row
    closed = "closed loop 0 reproduced, 0 contradicted, 2 inconclusive, 6 not measured"
    assert f"Claims: {closed};" in md, md
    assert (sweep / "tables_cl_smoke.tex").is_file()
    # the stop's calibration (drive.yaml) needs a ground-contact head: the toy model has none
    calibrated = run_script(["scripts/drive_settings.py", str(full), "--stop-calibration", "0.05"], REPO)
    log = calibrated.stdout + calibrated.stderr
    assert calibrated.returncode != 0 and "drive.stop_calibration=0.05: checkpoint" in log, log[-2000:]
    assert "has no ground-contact head" in log and not (full / "drive.yaml").exists()


@pytest.mark.slow
def test_train_uad_base_ddp_on_the_nuscenes_fixture(nuscenes_root, tmp_path):
    """The paper's model on nuScenes under `trainer=ddp`: 2 CPU ranks instead of 8 GPUs, toy sizes,
    random init (no weight file), GT 2D boxes for ROIs (the GroundingDINO cache needs a full split)."""
    out = tmp_path / "run"
    args = ["train.py", "experiment=uad_base", "trainer=ddp", "trainer.devices=2", "trainer.accelerator=cpu"]
    toy = [*TOY_MODEL, "model.backbone.pretrained=none", "model.encoder.layers=1", "detector=gt2d"]
    trainer = [
        "trainer.max_epochs=1",
        "trainer.enable_progress_bar=false",
        "callbacks.rich_progress_bar=null",
    ]
    cli = [*args, f"data.dataset.root={nuscenes_root}", *NUSCENES, *toy, *trainer, *ONE_STEP]
    log = ok(run_script([*cli, f"paths.log_dir={tmp_path / 'logs'}", f"hydra.run.dir={out}"], REPO))
    assert "Starting with 2 processes" in log and f"| {MODEL_ROW} |" in log
    ours = read_metrics(out / "metrics.json").rows[MODEL_ROW]
    assert ours["noavg/n"] == 2  # one val batch of one sample on each of the 2 ranks
    saved = yaml.safe_load((out / "config_resolved.yaml").read_text())
    assert saved["data"]["dataset"]["root"] == str(nuscenes_root) and saved["trainer"]["strategy"] == "ddp"


@pytest.mark.slow
def test_pseudo_labels_grounding_dino_on_the_nuscenes_fixture(nuscenes_root, tiny_gdino, tmp_path):
    cache = tmp_path / "cache"
    args = [
        "scripts/pseudo_labels.py",
        "data=nuscenes",
        "detector=grounding_dino",
        f"data.dataset.root={nuscenes_root}",
    ]
    toy = ["data.dataset.version=v1.0-mini", f"detector.model={tiny_gdino}", "detector.device=cpu", "limit=2"]
    # the cache stores normalised boxes, so the detector may see the fixture's native 90x160
    toy += ["detector.min_score=0.0", "model.image_size=[90,160]", f"cache_dir={cache}"]
    log = ok(run_script([*args, *toy, f"hydra.run.dir={tmp_path / 'run'}"], REPO))
    assert "ROIs / image" in log
    assert len(list((cache / "shards").glob("*.json"))) == 1 and (cache / "manifest.json").is_file()


@pytest.fixture(scope="module")
def town_raw_logs(tmp_path_factory):
    """`scripts/export_raw_log.py town` at toy size: (logs folder, printed log)."""
    out = tmp_path_factory.mktemp("raw_logs") / "town"
    args = [
        "--out",
        str(out),
        "--split",
        "val",
        "--scenes",
        "0",
        "--keyframes",
        "6",
        "--image-size",
        "64",
        "112",
    ]
    return out, ok(run_script(["scripts/export_raw_log.py", "town", *args], REPO))


@pytest.mark.slow
def test_export_raw_log_from_the_town(town_raw_logs):
    out, log = town_raw_logs
    assert f"wrote {out / 'town-val-0000'} (36 frames)" in log  # 6 keyframes x 6 cameras
    log_dir = out / "town-val-0000"
    assert {p.name for p in log_dir.iterdir()} == {"calibration.json", "ego_poses.csv", "can.csv", "cameras"}
    assert len((log_dir / "ego_poses.csv").read_text().splitlines()) == 1 + 226  # 10 Hz over the scene


@pytest.mark.slow
def test_export_raw_log_from_nuscenes(nuscenes_root, tmp_path):
    args = ["nuscenes", "--root", str(nuscenes_root), "--version", "v1.0-mini", "--out", str(tmp_path)]
    log = ok(run_script(["scripts/export_raw_log.py", *args, "--scenes", "scene-0061"], REPO))
    assert f"wrote {tmp_path / 'scene-0061'} (48 frames)" in log and "1 log(s)" in log  # 8 keyframes x 6
    jpgs = sorted((tmp_path / "scene-0061" / "cameras" / "CAM_FRONT").iterdir())
    original = sorted((nuscenes_root / "samples" / "CAM_FRONT").glob("scene-0061-*"))
    assert [p.read_bytes() for p in jpgs] == [p.read_bytes() for p in original]  # copied byte for byte


@pytest.mark.slow
def test_train_on_town_raw_logs_with_cached_grounding_dino_rois(town_raw_logs, tiny_gdino, tmp_path):
    """town -> raw log -> GroundingDINO ROI cache -> train and evaluate, with no label on the way; then
    `eval.py data=raw_log` on the run: no ground truth, so collision and intersection read n/a."""
    out, _ = town_raw_logs
    cache = tmp_path / "roi"
    data = ["data=raw_log", f"data.dataset.root={out}", "data.num_workers=0"]
    detect = [
        "detector=grounding_dino",
        f"detector.model={tiny_gdino}",
        "detector.device=cpu",
        "detector.min_score=0.0",
    ]
    args = ["scripts/pseudo_labels.py", *data, *detect, "model.image_size=[64,112]", f"cache_dir={cache}"]
    log = ok(run_script([*args, f"hydra.run.dir={tmp_path / 'labels'}"], REPO))
    shards = [json.loads(p.read_text()) for p in (cache / "shards").glob("*.json")]
    assert "ROIs / image" in log and sum(m["counts"]["samples"] for m in shards) == 6
    toy = [o for o in TINY if not o.startswith("data.dataset.num_scenes")]
    run = tmp_path / "train"
    args = ["train.py", *data, "detector=cached", f"detector.cache_dir={cache}", *toy, *ONE_STEP]
    # the tiny detector's scores are low; a threshold of 0 keeps its ROIs, so M and L_spat get work
    log = ok(run_script([*args, "labels.conf_threshold=0.0", f"hydra.run.dir={run}"], REPO))
    ours = read_metrics(run / "metrics.json").rows[MODEL_ROW]
    assert "NoAvg" in log and ours["noavg/n"] == 1 and ours["noavg/l2_avg"] > 0
    saved = yaml.safe_load((run / "config_resolved.yaml").read_text())
    assert saved["data"]["dataset"]["_target_"] == "uad.data.raw_log.RawLogDataset"
    print(f"raw-log toy run: L2 avg {ours['noavg/l2_avg']:.3f} m on {int(ours['noavg/n'])} val sample")
    # `eval.py data=raw_log`: a raw log has no occupancy or road boundary, so collision and intersection
    # are null in metrics.json and n/a in every printed table, never 0.00; L2 is measured
    toy_eval = [o for o in TINY_EVAL if not o.startswith("data.dataset.num_scenes")]
    args = ["eval.py", *data, "detector=cached", f"detector.cache_dir={cache}", f"ckpt_path={run}", *toy_eval]
    args += [*ONE_STEP[:3], "baseline=[mean_trajectory,ego_state_mlp]", "labels.conf_threshold=0.0"]
    args += [f"hydra.run.dir={tmp_path / 'eval'}"]
    log = ok(run_script(args, REPO))
    evaluation = read_metrics(tmp_path / "eval" / "metrics.json")
    rows = evaluation.rows
    # its run record holds the model's row and the same-input baseline's, n/a (null) kept as null
    record = json.loads((tmp_path / "eval" / "record.json").read_text())
    assert record["kind"] == "eval" and evaluation.same_input_row is not None
    same = rows[evaluation.same_input_row]
    assert record["metrics"]["noavg/l2_avg"] == rows[MODEL_ROW]["noavg/l2_avg"]
    assert record["metrics"]["same_input_baseline/noavg/l2_avg"] == same["noavg/l2_avg"]
    assert record["metrics"]["same_input_baseline/noavg/col_avg"] is None
    # ... and every evaluated baseline's row by name (the README's tables quote them from records)
    for name, title in evaluation.baselines.items():
        assert record["metrics"][f"baseline/{name}/noavg/l2_avg"] == rows[title]["noavg/l2_avg"], name
    assert sorted(evaluation.baselines) == ["ego_state_mlp", "mean_trajectory"]
    for title, metrics in rows.items():
        needs_gt = [k for k in metrics if k.split("/")[-1].startswith(("col", "int_"))]
        # the commands the one val sample does not have read NaN ("-"), as on every source
        assert metrics["noavg/l2_avg"] > 0 and metrics["noavg/col_avg"] is None, title
        assert [k for k in needs_gt if metrics[k] is not None and not math.isnan(metrics[k])] == [], title
    printed = [ln for ln in log.splitlines() if ln.startswith((f"| {MODEL_ROW} |", "| Mean trajectory |"))]
    protocol_rows = [ln for ln in printed if ln.count("|") == 14]  # name, 4 L2, 4 collision, 4 intersection
    assert len(protocol_rows) == 2 * 3, printed  # both rows in the three protocol tables
    for line in protocol_rows:
        cells = [c.strip() for c in line.strip("|").split("|")][1:]
        assert cells[4:] == ["n/a"] * 8 and all(c[0].isdigit() for c in cells[:4]), line
    print("eval.py data=raw_log, NoAvg:", protocol_rows[0])


@pytest.mark.slow
def test_prepare_nuscenes_writes_the_index(nuscenes_root, tmp_path):
    out = tmp_path / "index.npz"
    args = ["--root", str(nuscenes_root), "--version", "v1.0-mini", "--out", str(out), "--quiet"]
    log = ok(run_script(["scripts/prepare_nuscenes.py", *args], REPO))
    assert f"wrote {out}" in log and "22 keyframes" in log and out.stat().st_size > 0


@pytest.mark.slow
def test_preview_writes_a_png(tmp_path):
    out = tmp_path / "preview.png"
    ok(run_script(["scripts/preview.py", "data=synthetic", f"out={out}"], REPO))
    with Image.open(out) as png:
        assert png.width > 400 and png.height > 200  # six camera panels and the BEV panel
    four = tmp_path / "preview_stp3.png"  # the ST-P3 rig: four camera panels
    log = ok(
        run_script(["scripts/preview.py", "data=synthetic", "data.dataset.rig=stp3", f"out={four}"], REPO)
    )
    assert f"wrote {four}" in log and four.is_file()


@pytest.mark.slow
def test_benchmark_latency_uad_tiny(tmp_path):
    out = tmp_path / "latency.json"
    toy = [
        *TOY_MODEL,
        "model.backbone.pretrained=none",
        "model.encoder.layers=1",
        "iterations=2",
        "threads=1",
    ]
    log = ok(run_script(["scripts/benchmark.py", "mode=latency", "model=uad_tiny", *toy, f"out={out}"], REPO))
    assert "| Angular Partition |" in log and f"wrote {out}" in log
    (entry,) = json.loads(out.read_text())["entries"]
    assert entry["image_size"] == [64, 112] and entry["fps"] > 0


@pytest.mark.slow
def test_data_stats_prints_the_split_statistics():
    log = ok(run_script(["scripts/data_stats.py", "--split", "val", "--scenes", "1"], REPO))
    assert "straight" in log.lower() and "speed limited by" in log


@pytest.mark.slow
def test_label_quality_prints_the_table(tmp_path):
    """Used to fail at once: data=synthetic reads ${model.image_size}, which the config lacked."""
    args = ["scripts/label_quality.py", "limit=2", "misses=true", f"hydra.run.dir={tmp_path}"]
    log = ok(run_script(args, REPO))
    assert "Label quality, val split, 2 samples, BEV 32x32" in log  # the model's grid (uad_synthetic)
    assert log.count("| gt2d |") == 2 and log.count("| simulated |") == 6
    assert "Why gt2d without the rule filter misses" in log and "| between cell centres |" in log


@pytest.mark.slow
def test_baseline_budget_prints_the_table():
    args = ["--budgets", "5x2,20x4", "--names", "ego_state_mlp", "--scenes", "1,1"]
    result = run_script(["scripts/baseline_budget.py", *args], REPO)
    assert result.returncode == 0, result.stderr[-3000:]
    assert (
        "| Ego-state MLP | 5 x 2 | 10 |" in result.stdout
        and "| Ego-state MLP | 20 x 4 | 80 |" in result.stdout
    )


@pytest.mark.slow
def test_carla_collect_prints_its_config_and_names_a_missing_server(tmp_path):
    """No CARLA server here: the command prints its config, refuses a bad value before connecting, and
    without a server fails within its timeout naming host:port, leaving nothing under out."""
    log = ok(
        run_script(["scripts/carla_collect.py", "out=/data/carla_logs", "town=Town03", "--cfg", "job"], REPO)
    )
    config = yaml.safe_load(log)
    assert config["out"] == "/data/carla_logs" and config["town"] == "Town03" and config["rig"] == "stp3"
    bad = run_script(["scripts/carla_collect.py", f"out={tmp_path / 'logs'}", "episodes=0"], REPO)
    assert bad.returncode == 1 and "CARLA collect config: episodes must be >= 1, got 0" in bad.stderr
    pytest.importorskip("carla", reason="the server check needs the `carla` client package")
    with socket.socket() as probe:  # a port nothing listens on
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    args = [f"out={tmp_path / 'logs'}", f"port={port}", "tm_port=1", "timeout=1", "episodes=2"]
    result = run_script(["scripts/carla_collect.py", *args], REPO, timeout=60)
    assert result.returncode == 1, result.stdout + result.stderr
    assert f"no CARLA server answered at 127.0.0.1:{port} within 1 s" in result.stderr
    assert not (tmp_path / "logs").exists()
