"""Reuse a finished run whose resolved config equals this job's, instead of training it again.

Why: the full method is a row of almost every ablation table (Tab. 3's row 6, Tab. 4's row 4, θ = 4°,
δ = 1.2 m, ...). With `reuse.enabled` (on in every `conf/ablation/*.yaml` through its base) a sweep job
first looks for a twin: a finished run with the same fingerprint. If there is one, the job copies its
results (`REUSED_FILES`) into its own directory, writes `reused.json` naming the source, and trains
nothing; `scripts/make_tables.py` shows the cell as usual and says "reused from" in its job list.

Fingerprint: sha256 of the job's resolved config (`config_resolved.yaml`) without what cannot change a
result: `COSMETIC` top-level keys (paths, names, tags, loggers, the reuse switch, ckpt_path: a resumed
run ends where an uninterrupted one does; drive: settings written after the fit for its drives, which
a reused job's drives take from its twin's run), display-only callbacks and trainer flags, and the job's own
output directory inside any value. The model node is normalised through `UADConfig` to the values
that differ from its defaults (a row that spells out a default, e.g. `detection_head.enabled: false`,
equals a config without it, and a field added to the code later with a default does not change the
fingerprint of old runs); so is the dataset node, against its `_target_` class's constructor
defaults (`data.dataset.rig: nuscenes` spelt out equals a config from before the key existed). The
seed is part of it: each seed is its own run. Code is not: a twin trained at another git commit is
reused unless `reuse.same_code=true`; both commits are recorded in `reused.json`. The machine is: by
default (`reuse.same_machine=true`) only a run on the same CPU (model name, family, model and
stepping: `uad.benchmarks.machine.cpu_model`) is a twin, since training is not bit-reproducible
across CPUs.

Index: `<reuse.index_dir>/<fingerprint>.json` (default `${paths.log_dir}/run_index`), written when a run
has finished its evaluation; an entry whose run directory no longer holds metrics.json is ignored.
A key not in the index is also looked for by recomputing every indexed run's fingerprint from its
`config_resolved.yaml` with the current code (an index written by older code still finds its twins).
Only the launching process looks up twins (DDP child ranks never do, so all ranks agree).
"""

from __future__ import annotations

import hashlib
import inspect
import json
import os
import shutil
import subprocess
import time
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

COSMETIC = ("hydra", "paths", "run_name", "task_name", "tags", "logger", "reuse", "ckpt_path", "drive")
DISPLAY_CALLBACKS = ("rich_progress_bar", "visualization", "learning_rate_monitor")
DISPLAY_TRAINER = ("enable_progress_bar", "log_every_n_steps", "default_root_dir")
REUSED_FILES = ("metrics.json", "per_sample.npz", "tables.md", "train_terms.json", "objectness_pr_roc.png")
OUTPUT = "<output_dir>"


def fingerprint_config(cfg: DictConfig | dict, output_dir: str | Path) -> dict:
    """The part of a resolved train config that decides the run's results (see the module doc)."""
    from uad.model.config import UADConfig

    d = (
        OmegaConf.to_container(cfg, resolve=True)
        if isinstance(cfg, DictConfig)
        else json.loads(json.dumps(cfg))
    )
    for key in COSMETIC:
        d.pop(key, None)
    for key in DISPLAY_CALLBACKS:
        (d.get("callbacks") or {}).pop(key, None)
    for key in DISPLAY_TRAINER:
        (d.get("trainer") or {}).pop(key, None)
    if isinstance(d.get("model"), dict):
        d["model"] = _non_default(UADConfig.from_dict(d["model"]).to_dict(), UADConfig().to_dict())
    dataset = (d.get("data") or {}).get("dataset")
    if isinstance(dataset, dict) and "_target_" in dataset:
        d["data"]["dataset"] = _non_default(dataset, _constructor_defaults(dataset["_target_"]))
    return _replace(d, str(Path(output_dir)), OUTPUT)


def _constructor_defaults(target: str) -> dict:
    """{argument: default} of a config node's `_target_` class, tuples as lists (as YAML has them), so a
    dataset key that spells out its default, or one added later with a default, leaves the fingerprint."""
    from hydra.utils import get_class

    try:
        params = inspect.signature(get_class(target)).parameters.values()
    except (ImportError, ValueError, TypeError):
        return {}
    return {
        p.name: json.loads(json.dumps(p.default, default=str))
        for p in params
        if p.default is not inspect.Parameter.empty
    }


def _non_default(values: dict, defaults: dict) -> dict:
    """The entries of `values` that differ from `defaults`, recursively (nested dicts)."""
    out = {}
    for k, v in values.items():
        base = defaults.get(k)
        if isinstance(v, dict) and isinstance(base, dict):
            v = _non_default(v, base)
            if v:
                out[k] = v
        elif k not in defaults or v != base:
            out[k] = v
    return out


def fingerprint(cfg: DictConfig | dict, output_dir: str | Path) -> str:
    text = json.dumps(fingerprint_config(cfg, output_dir), sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _replace(node, old: str, new: str):
    if isinstance(node, dict):
        return {k: _replace(v, old, new) for k, v in node.items()}
    if isinstance(node, list):
        return [_replace(v, old, new) for v in node]
    return node.replace(old, new) if isinstance(node, str) else node


def git_commit() -> str:
    from uad import CONFIG_DIR

    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(CONFIG_DIR).parent,
            capture_output=True,
            text=True,
            timeout=10,
        )
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def is_launching_process() -> bool:
    """False in the child ranks Lightning starts for DDP (they inherit LOCAL_RANK > 0)."""
    return int(os.environ.get("LOCAL_RANK", "0")) == 0 and int(os.environ.get("NODE_RANK", "0")) == 0


def find_twin(
    index_dir: str | Path, key: str, same_code: bool = False, same_machine: bool = True
) -> Path | None:
    """The run directory of a finished run with fingerprint `key`, or None. With `same_machine` only a
    run on this CPU model is a twin (training is not bit-reproducible across CPUs; an index entry
    that names no CPU is from another machine)."""
    from uad.run_record import cpu_model

    entry = Path(index_dir) / f"{key}.json"
    records = [json.loads(entry.read_text())] if entry.is_file() else _recomputed(index_dir, key)
    for record in records:
        run_dir = Path(record["run_dir"])
        if not (run_dir / "metrics.json").is_file():
            continue  # stale: the run was moved or deleted
        if same_code and record.get("commit") != git_commit():
            continue
        if same_machine and record.get("cpu") != cpu_model():
            continue
        return run_dir
    return None


def _recomputed(index_dir: str | Path, key: str) -> list[dict]:
    """Index records whose run's config_resolved.yaml has fingerprint `key` under the current code.

    A run whose config the current code cannot read (a model key added by newer code, or removed
    since) is no twin of any run this code trains: it is skipped, not an error for the new run."""
    found = []
    for entry in sorted(Path(index_dir).glob("*.json")):
        record = json.loads(entry.read_text())
        config = Path(record["run_dir"]) / "config_resolved.yaml"
        if not config.is_file():
            continue
        try:
            twin = fingerprint(OmegaConf.load(config), record["run_dir"]) == key
        except (ValueError, TypeError):
            continue
        if twin:
            found.append(record)
    return found


def record_run(index_dir: str | Path, key: str, run_dir: str | Path) -> None:
    """Register a finished run (after its metrics.json is written); atomic, the newest run wins."""
    index_dir, run_dir = Path(index_dir), Path(run_dir).resolve()
    index_dir.mkdir(parents=True, exist_ok=True)
    from uad.run_record import cpu_model

    record = {
        "fingerprint": key,
        "run_dir": str(run_dir),
        "commit": git_commit(),
        "cpu": cpu_model(),
        "finished": time.time(),
    }
    (run_dir / "run_key.json").write_text(json.dumps(record, indent=2))
    tmp = index_dir / f".{key}.{os.getpid()}.tmp"
    tmp.write_text(json.dumps(record, indent=2))
    os.replace(tmp, index_dir / f"{key}.json")


def adopt(source: str | Path, output_dir: str | Path, key: str) -> dict:
    """Copy the twin's results into output_dir, write reused.json; returns the twin's metrics.json."""
    source, output_dir = Path(source), Path(output_dir)
    output_dir.mkdir(parents=True, exist_ok=True)
    for name in REUSED_FILES:
        if (source / name).is_file():
            shutil.copy2(source / name, output_dir / name)
    origin = json.loads((source / "run_key.json").read_text()) if (source / "run_key.json").is_file() else {}
    note = {
        "source": str(source),
        "fingerprint": key,
        "source_commit": origin.get("commit"),
        "commit": git_commit(),
    }
    (output_dir / "reused.json").write_text(json.dumps(note, indent=2))
    return json.loads((output_dir / "metrics.json").read_text())
