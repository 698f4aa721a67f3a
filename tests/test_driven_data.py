"""Driven training data (DESIGN.md §11): recovery drives and aggregation rounds recorded in closed loop,
replayed exactly, rendered like clean samples and labelled with the expert's plan from the actual state."""

from __future__ import annotations

import hashlib
import json
import re

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from train_helpers import REPO
from uad.closed_loop import ClosedLoopConfig, run_route
from uad.closed_loop.agents import ExpertAgent
from uad.closed_loop.disturbance import DisturbanceConfig, Disturber
from uad.closed_loop.evaluate import evaluate_agents
from uad.closed_loop.recording import DriveRecording
from uad.closed_loop.recovery import RecoveryConfig, recovery_round, recovery_routes
from uad.closed_loop.routes import RouteSetConfig, RouteSpec, build_route_set
from uad.closed_loop.vehicle import Control
from uad.closed_loop.world import TownWorld
from uad.data.synthetic import SyntheticTownDataset
from uad.data.synthetic.driven import load_round, replay, save_round
from uad.data.synthetic.target_point import route_target, scene_target

SIZE = (64, 112)


def recovery(tmp_path, **overrides) -> dict:
    """A small recovery config: two 60 m drives on the train town, recorded into tmp_path."""
    return {"episodes": 2, "length": 60.0, "min_turns": 0, "workers": 1, "dir": str(tmp_path), **overrides}


class WatchedRecording(DriveRecording):
    """Also keeps what the live world looked like at every tick, to compare with the replay."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.seen, self.route_s = [], []

    def tick(self, world, step, plan, command, status):
        xy, yaw, _ = world.actor_state()
        self.seen.append((np.array(world.ego_pose), xy.copy(), yaw.copy()))
        self.route_s.append(world.tracker.s)
        return super().tick(world, step, plan, command, status)


def digest(sample: dict) -> str:
    h = hashlib.sha1()
    keys = ("images", "lidar2img", "ego_motion", "ego_status", "command", "gt_traj", "gt_traj_mask")
    for key in (*keys, "occupancy", "drivable_boundary"):
        h.update(sample[key].contiguous().numpy().tobytes())
    h.update(sample["gt_boxes_2d"]["boxes"].numpy().tobytes())
    return h.hexdigest()[:16]


def test_disturber_runs_each_kind_of_episode():
    """steer adds an offset, speed holds throttle or brake, stop brakes to a stand, holds, then caps
    the throttle while setting off; between episodes the controller's command passes unchanged."""
    base = Control(0.1, 0.5, 0.0)
    steer = Disturber(
        DisturbanceConfig(gap=(1, 1), weights={"steer": 1}, steer=(0.2, 0.2)), np.random.default_rng(0)
    )
    assert steer.apply(0.5, base, 5.0) == base
    out = steer.apply(1.0, base, 5.0)
    assert abs(abs(out.steer - base.steer) - 0.2) < 1e-12 and out.throttle == base.throttle
    stop = Disturber(
        DisturbanceConfig(
            gap=(1, 1), weights={"stop": 1}, stop_hold=(2, 2), start_throttle=(0.2, 0.2), start_time=(1, 1)
        ),
        np.random.default_rng(0),
    )
    assert stop.apply(1.0, base, 5.0) == Control(0.1, 0.0, 1.0)  # braking
    assert stop.apply(1.5, base, 0.0) == Control(0.1, 0.0, 1.0)  # a stand: the hold starts
    assert stop.apply(3.4, base, 0.0).brake == 1.0  # still holding
    assert stop.apply(3.6, base, 0.0) == Control(0.1, 0.2, 0.0)  # the capped start
    assert stop.apply(4.7, base, 1.0) == base  # over
    assert [e["kind"] for e in stop.events] == ["stop"]


def test_disturbance_config_names_bad_values():
    with pytest.raises(ValueError, match="weights must map"):
        DisturbanceConfig(weights={"swerve": 1.0})
    with pytest.raises(ValueError, match=r"steer_time must be \[low, high\]"):
        DisturbanceConfig(steer_time=(2.0, 1.0))
    with pytest.raises(ValueError, match="mix > 0 hands ticks to a teacher"):
        DriveRecording(mix=0.5)


@pytest.mark.slow
def test_replay_rebuilds_the_drive_and_the_label_is_the_experts_plan_from_the_disturbed_state():
    """A disturbed expert drive, replayed from its key: the same ego poses and actors at every tick;
    each tick's label is what the expert plans from that (off-lane, slowed) state."""
    spec = build_route_set(
        RouteSetConfig(town_seed=1001, count=1, length=70.0, first_index=1000, reserved_seeds=())
    )[0]
    cfg = DisturbanceConfig(gap=(0.5, 1.0), weights={"steer": 1, "stop": 1}, steer=(0.3, 0.3))
    recording = WatchedRecording(disturber=Disturber(cfg, np.random.default_rng(3)))
    result = run_route(ExpertAgent(), spec, ClosedLoopConfig(), recording=recording)
    episode = json.loads(json.dumps(recording.episode(result)))  # through JSON, as a round file stores it
    scene = replay(episode)
    assert len(scene.sample_keyframes) == len(episode["ticks"]) == len(recording.seen)
    for k, (pose, xy, yaw) in zip(scene.sample_keyframes, recording.seen):
        np.testing.assert_array_equal([scene.ego_xy[k, 0], scene.ego_xy[k, 1], scene.ego_yaw[k]], pose)
        np.testing.assert_array_equal(scene.actor_xy[k], xy)
        np.testing.assert_array_equal(scene.actor_yaw[k], yaw)
    # the disturbances took the car off the lane centre and to a stand
    world = TownWorld(spec.seed, spec.index)
    lateral = [
        world.route.path.points[np.argmin(((world.route.path.points - p[:2]) ** 2).sum(1))] - p[:2]
        for p, _, _ in recording.seen
    ]
    assert max(np.hypot(*np.array(lateral).T)) > 0.5
    speeds = scene.statuses[scene.sample_keyframes, 5]
    assert speeds.min() < 0.05 < speeds.max()
    # labels: the expert's plan from the replayed state at three ticks, one of them standing still
    standing = int(np.argmin(speeds))
    for t in sorted({1, standing, len(episode["ticks"]) - 2}):
        world = TownWorld(spec.seed, spec.index)
        for _ in range(episode["warmup_steps"]):
            world.step_as_expert()
        for x, y, yaw, speed in episode["poses"][: episode["ticks"][t]["step"]]:
            world.step()
            world.set_ego((x, y, yaw), speed)
        expert = ExpertAgent()
        expert.reset(world)
        np.testing.assert_allclose(episode["ticks"][t]["label"], expert.plan(None), atol=1e-3)
    plan = np.array(episode["ticks"][standing]["label"])
    assert np.linalg.norm(plan[-1]) > 1.0  # from a stand on its road, the expert sets off
    # the route's target point of a driven sample: the drive's own tracker arc length, the live pose
    for k, (pose, _, _), s in zip(scene.sample_keyframes, recording.seen, recording.route_s):
        assert scene.route_s[k] == s
        want = route_target(scene.route, s, tuple(pose), 20.0)
        torch.testing.assert_close(scene_target(scene, int(k), 20.0), want, atol=0, rtol=0)


@pytest.mark.slow
def test_recovery_samples_render_like_clean_ones_and_the_clean_splits_are_unchanged(tmp_path):
    """The train split gains the recovery ticks after its clean samples; a driven sample is a full
    sample whose label, command and status are the recorded ones; val, test and the clean train
    samples are bit-identical to those of a dataset without driven data."""
    rec = recovery(tmp_path)
    train = SyntheticTownDataset("train", image_size=SIZE, num_scenes={"train": 2}, recovery=rec)
    data = load_round(RecoveryConfig(**rec).path())
    ticks = [t for e in data["episodes"] for t in e["ticks"]]
    assert train.num_clean == 80 and len(train) == 80 + len(ticks)
    sample = train[80 + 5]
    clean = train[45]
    assert set(sample) == set(clean)
    assert sample["images"].shape == clean["images"].shape
    np.testing.assert_allclose(sample["gt_traj"].numpy(), ticks[5]["label"], atol=1e-6)
    assert int(sample["command"]) == ticks[5]["command"]
    np.testing.assert_allclose(sample["ego_status"].numpy(), ticks[5]["status"], atol=1e-6)
    assert sample["meta"]["token"].startswith("driven-")
    # the clean samples are those of a dataset without driven data: same images, labels and rasters.
    # (Golden digests of the commit before driven data held on one install and not on a fresh one: the
    # rendering's bytes follow the installed numpy / Pillow builds, so the test compares within one.)
    plain = SyntheticTownDataset("train", image_size=SIZE, num_scenes={"train": 2})
    assert len(plain) == 80 and digest(clean) == digest(plain[45])
    val = SyntheticTownDataset("val", image_size=SIZE, num_scenes={"val": 2}, recovery=rec)
    val_plain = SyntheticTownDataset("val", image_size=SIZE, num_scenes={"val": 2})
    assert len(val) == 80 and all(digest(val[i]) == digest(val_plain[i]) for i in (0, 77))


@pytest.mark.slow
def test_recovery_round_is_recorded_once_and_cached_samples_render_once(tmp_path):
    rec = recovery(tmp_path, episodes=1)
    path = recovery_round(RecoveryConfig(**rec))
    stamp = path.stat().st_mtime_ns
    assert recovery_round(RecoveryConfig(**rec)) == path and path.stat().st_mtime_ns == stamp
    assert RecoveryConfig(**{**rec, "seed": 1}).path() != path  # another config, another file
    cache = tmp_path / "cache"
    first = SyntheticTownDataset(
        "train", image_size=SIZE, num_scenes={"train": 1}, recovery=rec, cache_dir=str(cache)
    )
    a = first[40 + 3]
    files = sorted(cache.rglob("driven-*.pt"))
    assert len(files) == 1
    second = SyntheticTownDataset(
        "train", image_size=SIZE, num_scenes={"train": 1}, recovery=rec, cache_dir=str(cache)
    )
    b = second[40 + 3]
    assert second.timings["render"] == 0.0 and torch.equal(a["images"], b["images"])


def test_round_files_name_their_problems(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_round(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    with pytest.raises(ValueError, match="not valid JSON"):
        load_round(bad)
    old = save_round(tmp_path / "old.json", "recovery", [], {})
    old.write_text(old.read_text().replace('"version": 1', '"version": 0'))
    with pytest.raises(ValueError, match="has version 0"):
        load_round(old)
    torn = save_round(tmp_path / "torn.json", "aggregation", [{"seed": 1001}], {})
    with pytest.raises(KeyError, match="episode 0 lacks"):
        load_round(torn)
    with pytest.raises(ValueError, match="kind must be one of"):
        save_round(tmp_path / "x.json", "dagger", [], {})


@pytest.mark.slow
def test_parallel_rollouts_equal_serial_ones(tmp_path):
    """Routes in worker processes: the same results and files as one process."""
    routes = build_route_set(RouteSetConfig(town_seed=4004, count=2, length=60.0, min_turns=0))
    serial, a = evaluate_agents([ExpertAgent()], routes, out_dir=tmp_path / "a", log=lambda m: None)
    parallel, b = evaluate_agents(
        [ExpertAgent()], routes, out_dir=tmp_path / "b", log=lambda m: None, workers=2
    )
    for x, y in zip(a["expert"], b["expert"]):
        assert {k: v for k, v in x.to_dict().items() if k != "timing_s"} == {
            k: v for k, v in y.to_dict().items() if k != "timing_s"
        }
    for r in routes:
        ja = json.loads((tmp_path / "a" / "expert" / f"{r.name}.json").read_text())
        jb = json.loads((tmp_path / "b" / "expert" / f"{r.name}.json").read_text())
        assert {k: v for k, v in ja.items() if k != "timing_s"} == {
            k: v for k, v in jb.items() if k != "timing_s"
        }
    assert serial["expert"]["ds"] == parallel["expert"]["ds"]
    # recovery drives in two workers are the serial ones too
    rec = RecoveryConfig(**recovery(tmp_path / "r1"))
    two = RecoveryConfig(**{**recovery(tmp_path / "r2"), "workers": 2})
    assert load_round(recovery_round(rec))["episodes"] == load_round(recovery_round(two))["episodes"]
    assert [r.seed for r in recovery_routes(rec)] == [1001, 1001]


@pytest.mark.slow
@pytest.mark.parametrize("seed", [9101, 9102, 9103])
def test_the_expert_completes_routes_of_towns_no_set_uses(seed):
    """The teacher of every driven sample completes every route without an infraction (two routes
    per town seed, none of a route set's or split's seeds)."""
    for spec in build_route_set(RouteSetConfig(town_seed=seed, count=2, length=150.0)):
        result = run_route(ExpertAgent(), spec, ClosedLoopConfig())
        assert result.end == "completed" and result.score["ds"] == 100.0, (spec.name, result.infractions)


def test_route_specs_of_a_training_town_need_the_reserved_seeds_lifted():
    with pytest.raises(ValueError, match="data split seed"):
        RouteSetConfig(town_seed=1001)
    assert RouteSetConfig(town_seed=1001, reserved_seeds=()).town_seed == 1001
    assert isinstance(recovery_routes(RecoveryConfig(episodes=1, min_turns=0, length=60.0))[0], RouteSpec)


@pytest.mark.slow
def test_data_stats_shows_how_far_recovery_samples_lie_from_the_lane(tmp_path, capsys):
    import runpy

    stats = runpy.run_path(str(REPO / "scripts" / "data_stats.py"))
    stats["main"](["--split", "train", "--scenes", "1", "--recovery", "1", "--driven-dir", str(tmp_path)])
    out = capsys.readouterr().out
    rows = {
        line.split("|")[1].strip(): line
        for line in out.splitlines()
        if line.startswith("| clean") or line.startswith("| recovery")
    }
    assert set(rows) == {"clean", "recovery"}
    clean_max = float(rows["clean"].split("|")[3].split("/")[2])
    assert clean_max <= 0.05  # the clean expert is on its lane centre
    lateral_max = float(rows["recovery"].split("|")[3].split("/")[2])
    assert lateral_max > 0.3
    assert "## synthetic town, split `train` (40 samples)" in out


def test_aggregation_rounds_meet_the_recipes_route_crossers(tmp_path):
    """The on-policy drives have as many extra route crossers as the run's recovery drives (read from
    the run that wrote the checkpoint), unless `aggregation.crossers` says otherwise."""
    from uad.closed_loop.aggregation import AggregationConfig, round_crossers, round_routes

    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    ckpt = str(run / "checkpoints" / "last.ckpt")
    OmegaConf.save(
        {"data": {"dataset": {"recovery": {"episodes": 4, "crossers": 3}}}}, run / "config_resolved.yaml"
    )
    assert round_crossers(AggregationConfig(), ckpt) == 3
    assert round_crossers(AggregationConfig(crossers=0), ckpt) == 0
    OmegaConf.save({"data": {"dataset": {"recovery": None}}}, run / "config_resolved.yaml")
    assert round_crossers(AggregationConfig(), ckpt) == 0
    with pytest.raises(FileNotFoundError, match=r"other\.ckpt.*aggregation\.crossers"):
        round_crossers(AggregationConfig(), str(tmp_path / "bare" / "other.ckpt"))
    with pytest.raises(ValueError, match="crossers must be >= 0 or null, got -1"):
        AggregationConfig(crossers=-1)
    config = AggregationConfig(routes_per_round=2, route_length=60.0)
    plain, crossed = round_routes(config, 1), round_routes(config, 1, crossers=3)
    assert [s.name for s in crossed] == [s.name for s in plain]
    assert {s.crossers for s in plain} == {0} and {s.crossers for s in crossed} == {3}


@pytest.mark.slow
def test_aggregation_loop_runs_at_toy_size_through_its_command(tmp_path):
    """`python scripts/aggregate.py`: round 0 fits the toy recipe, round 1 drives it on a training
    route with the expert as teacher, writes the round file, fine-tunes from the weights with that
    round in the data, and each round is driven on the (shortened) val routes."""
    from train_helpers import TINY, run_script

    toy = [
        *TINY,
        "data.batch_size=1",
        "logger=csv",
        "baseline=[mean_trajectory]",
        "callbacks.visualization=null",
    ]
    quoted = "[" + ",".join(f'"{o}"' for o in toy) + "]"
    short = ["route_sets.val.count=1", "route_sets.val.length=60", "sim.score.timeout_per_metre=0.1"]
    out = tmp_path / "agg"
    command = [
        "scripts/aggregate.py",
        "recipe=synthetic",
        f"train_overrides={quoted}",
        "aggregation.rounds=1",
        "aggregation.mix=[0.5]",
        "aggregation.routes_per_round=1",
        "aggregation.route_length=60",
        "aggregation.finetune_steps=1",
        "aggregation.workers=1",
        "closed_loop_overrides=[" + ",".join(f'"{o}"' for o in short) + "]",
        f"hydra.run.dir={out}",
        f"paths.log_dir={tmp_path / 'logs'}",
    ]
    proc = run_script(command, REPO, timeout=1200)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    table = (out / "aggregation.md").read_text()
    assert table.count("\n") == 4  # header, rule, round 0, round 1
    result = json.loads((out / "aggregation.json").read_text())
    assert [r["round"] for r in result["rounds"]] == [0, 1]
    round_1 = load_round(out / "rounds" / "round_1.json")
    assert round_1["kind"] == "aggregation" and round_1["provenance"]["mix"] == 0.5
    assert result["rounds"][1]["samples_added"] == len(round_1["episodes"][0]["ticks"]) > 0
    assert round_1["episodes"][0]["seed"] == 1001  # a training town
    resolved = (out / "round_1" / "train" / "config_resolved.yaml").read_text()
    assert "round_1.json" in resolved and "init_from" in resolved
    # the same command again resumes: every fit, round file and val drive is read, none redone
    again = run_script(command, REPO, timeout=1200)
    log = again.stdout + again.stderr
    assert again.returncode == 0, log[-4000:]
    assert log.count("reading the finished fit") == 2 and "reading its drives from" in log
    assert log.count("reading the val drive") == 2 and "$ -m uad.train" not in log
    assert json.loads((out / "aggregation.json").read_text()) == result
    assert (out / "round_1" / "closed_loop" / "summary.json").is_file()


@pytest.mark.slow
@pytest.mark.parametrize("experiment", ["driving", "driving_path", "driving_crossers", "driving_contact"])
def test_driving_experiment_trains_on_recovery_drives(tmp_path, experiment):
    """`python train.py experiment=driving` (and `driving_path`, which is `driving_target` and its
    prior, `driving_crossers`, which is `driving_path` with more route crossers, and `driving_contact`,
    which adds the ground-contact head) at toy size: the recovery drives are recorded, rendered into the
    train split beside the clean samples, the frozen trunk's features are cached, and the run trains and
    evaluates. The target-point run is evaluated beside its same-input baseline and its checkpoint drives
    closed loop reading the route's target point; the contact run's head is scored by
    `scripts/ground_contact_check.py` and its checkpoint drives with the stop on."""
    from train_helpers import TINY, run_script

    toy = [o for o in TINY if not o.startswith("model.backbone")] + [
        "model.backbone.name=mobilenetv3_small_050",
        "model.backbone.pretrained=none",
        "data.dataset.recovery.episodes=1",
        "data.dataset.recovery.length=60",
        "data.dataset.recovery.min_turns=0",
        "data.dataset.recovery.workers=1",
        "trainer.limit_train_batches=null",
        "trainer.max_steps=3",
        "data.batch_size=16",
        "logger=csv",
        "baseline=[mean_trajectory]" if experiment == "driving" else "baseline=true",
        "callbacks.visualization=null",
    ]
    if experiment == "driving_contact":
        toy += ["drive.stop_calibration=0.01", "drive.calibration_batches=1"]
    proc = run_script(
        [
            "train.py",
            f"experiment={experiment}",
            *toy,
            f"paths.log_dir={tmp_path}",
            f"hydra.run.dir={tmp_path / 'run'}",
        ],
        REPO,
    )
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    (round_file,) = (tmp_path / "driven").glob("recovery-*.json")
    ticks = sum(len(e["ticks"]) for e in load_round(round_file)["episodes"])
    assert "recording 1 recovery drives on town seed 1001" in proc.stdout + proc.stderr
    assert len(list((tmp_path / "cache" / "synthetic").rglob("driven-*.pt"))) >= 1
    assert "NoAvg" in proc.stdout + proc.stderr and ticks > 0
    if experiment == "driving_crossers":  # the recovery drive and the clean scenes hold the crossers
        assert load_round(round_file)["episodes"][0]["crossers"] == 3
        assert len(list((tmp_path / "cache" / "synthetic").rglob("town-train-*-c3-*.pt"))) >= 1
    if experiment == "driving_contact":  # its drive settings by the rule, at toy size
        assert "drive settings: " in proc.stdout + proc.stderr
        run = tmp_path / "run"
        check = run_script(["scripts/ground_contact_check.py", "--run", str(run), "--batches", "1"], REPO)
        written = OmegaConf.to_container(OmegaConf.load(run / "drive.yaml"))  # the fit's
        (run / "drive.yaml").unlink()  # written again after the fact, with another release
        rewritten = run_script(["scripts/drive_settings.py", str(run), "--release", "2", "1"], REPO)
        return check_contact_run(tmp_path, check, written, rewritten)
    if experiment != "driving_path":
        return
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["same_input_baseline"] == "target_point_mlp", metrics["same_input_baseline"]
    assert "Target-point MLP" in metrics["rows"]
    short = ["routes=smoke", "route_sets.smoke.count=1", "route_sets.smoke.length=60", "animate=false"]
    out = tmp_path / "cl"
    proc = run_script(
        [
            "scripts/closed_loop.py",
            f"ckpt_path={tmp_path / 'run'}",
            "agent=[uad,target_point_mlp]",
            "baselines_fit.run=checkpoint",
            "sim.score.timeout_per_metre=0.1",
            *short,
            f"paths.log_dir={tmp_path}",
            f"hydra.run.dir={out}",
        ],
        REPO,
    )
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    for agent in ("uad", "target_point_mlp"):
        (route,) = (out / "closed_loop" / agent).glob("*.json")
        assert json.loads(route.read_text())["ticks"], f"{agent} planned no tick"


def check_calibration(proc, share: float) -> None:
    """`--calibrate <share>` printed the grid's table and chose its highest threshold whose share cut
    inside 1 s reaches `share`, or, where none does, said so and exited non-zero."""
    log = proc.stdout + proc.stderr
    early = {
        float(p): int(e) / 100
        for p, e in re.findall(r"^\| ([0-9.]+) \| \d+% \| (\d+)% \|", proc.stdout, re.M)
    }
    passing = [p for p, e in early.items() if e >= share]
    if proc.returncode == 0:
        assert len(early) == 19, proc.stdout[-2000:]  # the grid 0.05 ... 0.95
        assert f"calibrated stop threshold: {max(passing)} " in proc.stdout, proc.stdout[-2000:]
    else:
        assert not passing and "cuts 1% of the plans inside 1 s" in log, log[-2000:]


def check_contact_run(tmp_path, check, written: dict, rewritten) -> None:
    """`check` (`python scripts/ground_contact_check.py --run <run>`) scored the head; the fit wrote
    drive.yaml (`written`) by the rule `--calibrate` prints, and `rewritten` (`scripts/drive_settings.py
    <run> --release 2 1`) wrote it again; then `scripts/closed_loop.py ckpt_path=<run>` drives with the
    file's release and the command line's `+uad_model.ground_contact.stop_threshold`, as its record says."""
    from train_helpers import run_script

    run = tmp_path / "run"
    proc = check
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, log[-4000:]
    assert re.search(r"per cell and group: AP [0-9.]+, AUROC [0-9.]+", log), log[-2000:]
    assert re.search(r"\| 0\.5 \| \d+% \| \d+% \|", log), log[-2000:]  # a row per stop threshold
    calibrated = run_script(
        ["scripts/ground_contact_check.py", "--run", str(run), "--batches", "1", "--calibrate", "0.01"], REPO
    )
    check_calibration(calibrated, 0.01)
    # the fit's drive.yaml follows the same rule (the toy run: drive.stop_calibration=0.01 over 1 batch)
    chosen = re.search(r"calibrated stop threshold: ([0-9.]+)", calibrated.stdout)
    assert written.get("stop_threshold") == (float(chosen.group(1)) if chosen else None), written
    assert (
        written["stop_release"] == {"hold_ticks": 20, "creep_ticks": 4}
        and written["checkpoint"] == "last.ckpt"
    )
    assert json.loads((run / "record.json").read_text())["drive_settings"] == written
    assert rewritten.returncode == 0, (rewritten.stdout + rewritten.stderr)[-4000:]
    assert OmegaConf.to_container(OmegaConf.load(run / "drive.yaml")) == {
        **written,
        "stop_release": {"hold_ticks": 2, "creep_ticks": 1},
    }
    # a plain drive reads drive.yaml; a setting on its command line wins over the file's
    out = tmp_path / "cl_stop"
    short = ["routes=smoke", "route_sets.smoke.count=1", "route_sets.smoke.length=60", "animate=false"]
    command = ["scripts/closed_loop.py", f"ckpt_path={run}", "agent=[uad]", "sim.score.timeout_per_metre=0.1"]
    command += [*short, "+uad_model.ground_contact.stop_threshold=0.5", f"hydra.run.dir={out}"]
    proc = run_script(command, REPO)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    assert "the run's drive settings (" in proc.stdout + proc.stderr
    record = json.loads((out / "closed_loop" / "record.json").read_text())
    assert record["uad_model"] == {"ground_contact": {"stop_threshold": 0.5}}
    assert record["uad_stop_release"] == {"hold_ticks": 2, "creep_ticks": 1}
    (route,) = (out / "closed_loop" / "uad").glob("*.json")
    assert json.loads(route.read_text())["ticks"], "the checkpoint planned no tick"


@pytest.mark.slow
def test_baselines_fit_on_the_training_data_of_a_run(tmp_path):
    """`baselines_fit.run`: the same-input baselines see exactly the samples the run trained on."""
    from omegaconf import OmegaConf

    from uad.closed_loop.agents import fit_inputs

    rec = recovery(tmp_path, episodes=1)
    run = tmp_path / "run"
    run.mkdir()
    data = {
        "num_scenes": {"train": 1, "val": 1, "test": 1},
        "recovery": rec,
        "driven": [],
        "image_size": [64, 112],
    }
    OmegaConf.save({"data": {"dataset": data}}, run / "config_resolved.yaml")
    clean = fit_inputs("train", 1)
    same = fit_inputs("train", run_dir=run)
    ticks = sum(len(e["ticks"]) for e in load_round(RecoveryConfig(**rec).path())["episodes"])
    assert len(same["gt_traj"]) == len(clean["gt_traj"]) + ticks
    assert torch.equal(same["gt_traj"][: len(clean["gt_traj"])], clean["gt_traj"])
    with pytest.raises(FileNotFoundError, match="config_resolved.yaml does not exist"):
        fit_inputs("train", run_dir=tmp_path / "nowhere")


def test_driven_share_draws_the_rounds_that_often():
    """`data.driven_share`: the aggregation rounds get that share of the train draws, the rest is spread
    evenly over the other samples; the draws are a function of (seed, epoch)."""
    from uad.data.datamodule import EpochSeededSampler, UADDataModule

    class Kinds:
        def __len__(self):
            return 100

        def sample_kinds(self):
            return np.array(["clean"] * 60 + ["recovery"] * 30 + ["aggregation"] * 10)

    weights = UADDataModule(dataset=lambda **k: Kinds(), driven_share=0.5).train_weights(Kinds())
    assert float(weights[90:].sum()) == pytest.approx(0.5) and float(weights[0]) == pytest.approx(0.5 / 90)
    sampler = EpochSeededSampler(100, 3, weights)
    draws = list(sampler)
    assert len(draws) == 100 and draws == list(EpochSeededSampler(100, 3, weights))
    sampler.set_epoch(1)
    assert list(sampler) != draws
    many = torch.multinomial(weights, 20_000, True, generator=torch.Generator().manual_seed(0))
    assert float((many >= 90).double().mean()) == pytest.approx(0.5, abs=0.02)
    assert UADDataModule(dataset=lambda **k: Kinds()).train_weights(Kinds()) is None
    with pytest.raises(ValueError, match="driven_share must be in"):
        UADDataModule(dataset=lambda **k: Kinds(), driven_share=1.5)


@pytest.mark.slow
def test_the_agents_trunk_cache_changes_no_plan(tmp_path):
    """The UAD agent keeps the last ticks' trunk features (a history frame is the previous tick's
    current frame): the drive is the one without the cache, at about half the trunk's cost."""
    from train_helpers import tiny_checkpoint
    from uad.closed_loop.agents import UADAgent

    agent = UADAgent(tiny_checkpoint(tmp_path / "tiny.ckpt"))
    spec = build_route_set(RouteSetConfig(town_seed=4004, count=1, length=60.0, min_turns=0))[0]
    cached = run_route(agent, spec, ClosedLoopConfig())
    hits = agent.model.backbone.trunk_cache.hits
    agent.model.backbone.trunk_cache = None
    plain = run_route(agent, spec, ClosedLoopConfig())
    assert cached.ticks == plain.ticks and cached.score == plain.score
    assert hits >= 6 * (len(cached.ticks) - 1)  # every tick after the first finds its history frame
