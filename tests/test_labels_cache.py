"""ROI cache and the pseudo-label script with a tiny GroundingDINO built here (nothing downloaded)."""

import importlib.util
import os
import pickle
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir
from hydra.utils import instantiate

from uad.benchmarks.detector import build_grounding_dino
from uad.labels import PretextLabeler
from uad.labels.cache import RoiCache, RoiCacheError, cache_version
from uad.labels.cached import CachedRois
from uad.labels.grounding_dino import GroundingDinoRois, build_prompt, token_spans

ROOT = Path(__file__).resolve().parents[1]
DATA_YAML = """\
dataset:
  _target_: label_rig.RigDataset
  _partial_: true
  num_samples: 4
labeler: ${labels}
"""


@pytest.fixture(scope="module")
def tiny_gdino(tmp_path_factory) -> Path:
    """A GroundingDINO of a few thousand random weights with a word-piece vocab of the prompt words."""
    return build_grounding_dino(tmp_path_factory.mktemp("gdino"), "tiny")


def conf_dir(tmp_path: Path) -> Path:
    extra = tmp_path / "conf"
    (extra / "data").mkdir(parents=True)
    (extra / "data" / "rig.yaml").write_text(DATA_YAML)
    return extra


def overrides(model: Path, cache_dir: Path, extra: Path, *more) -> list[str]:
    return [
        "data=rig",
        f"detector.model={model}",
        "detector.min_score=0.0",
        "detector.device=cpu",
        "num_workers=0",
        f"cache_dir={cache_dir}",
        f"trainer.default_root_dir={cache_dir.parent / 'run'}",  # in-process compose has no hydra run dir
        f"hydra.searchpath=[file://{extra}]",
        *more,
    ]


def load_script():
    spec = importlib.util.spec_from_file_location("pseudo_labels", ROOT / "scripts" / "pseudo_labels.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_prompt_word_spans_cover_word_pieces(tiny_gdino):
    from transformers import AutoProcessor

    text, chars = build_prompt(["vehicle", "pedestrian", "barrier"])
    assert text == "vehicle . pedestrian . barrier ."
    tok = AutoProcessor.from_pretrained(tiny_gdino, local_files_only=True).tokenizer
    spans = token_spans(tok(text, return_offsets_mapping=True)["offset_mapping"], chars)
    assert spans == [[1], [3, 4], [6]]  # [CLS] vehicle . pedes ##trian . barrier . [SEP]


class FakeDetector(torch.nn.Module):
    """Stands in for the network: fixed logits per query so the span scoring can be checked exactly."""

    dtype = torch.float32

    def __init__(self, logits, boxes):
        super().__init__()
        self.logits, self.boxes = logits, boxes

    def forward(self, pixel_values, **kwargs):
        n = pixel_values.shape[0]
        return type(
            "Out", (), {"logits": self.logits.expand(n, -1, -1), "pred_boxes": self.boxes.expand(n, -1, -1)}
        )


def test_grounding_dino_scores_are_max_over_each_word_span(tiny_gdino):
    from label_rig import RigDataset

    det = GroundingDinoRois(model=str(tiny_gdino), min_score=0.3, device="cpu")
    det.load()
    logits = torch.full((1, 3, 32), -10.0)
    logits[0, 0, 4] = 2.0  # "##trian": a pedestrian through its second word piece
    logits[0, 1, [1, 6]] = torch.tensor([0.5, 1.0])  # vehicle vs barrier: barrier wins
    logits[0, 2, 1] = -2.0  # below min_score
    boxes = torch.tensor([[[0.5, 0.5, 0.2, 0.4], [0.25, 0.5, 0.1, 0.1], [0.5, 0.5, 0.1, 0.1]]])
    det._model = FakeDetector(logits, boxes)
    sample = RigDataset()[0]
    out = det(sample)
    assert out["cam"].tolist() == [c for c in range(6) for _ in range(2)]
    assert out["label"][:2].tolist() == [1, 2]  # pedestrian, barrier
    assert out["score"][:2] == pytest.approx(torch.sigmoid(torch.tensor([2.0, 1.0])).tolist())
    h, w = sample["meta"]["image_size"]
    assert out["boxes"][0].tolist() == pytest.approx([0.4 * w, 0.3 * h, 0.6 * w, 0.7 * h])


def test_grounding_dino_rejects_unknown_prompt_and_missing_weights(tmp_path):
    with pytest.raises(ValueError, match="unknown prompt word.*'bus'"):
        GroundingDinoRois(model="x", prompts=["vehicle", "bus"])
    det = GroundingDinoRois(model=str(tmp_path / "nothing"), device="cpu")
    with pytest.raises(OSError, match="grounding_dino: cannot load .*nothing"):
        det.load()


def entry(token, boxes, image_size, cam=(3,), score=(0.5,), label=(1,)) -> dict:
    """A cache entry as the pseudo-labelling job writes it: boxes normalised by the image size."""
    height, width = image_size
    return {
        "token": token,
        "image_size": image_size,
        "num_cams": 6,
        "boxes": torch.tensor(boxes, dtype=torch.float32).reshape(-1, 4) / torch.tensor([width, height] * 2),
        "cam": torch.tensor(cam),
        "score": torch.tensor(score),
        "label": torch.tensor(label),
    }


def test_cache_round_trip_is_normalised_and_errors_name_the_sample(tmp_path):
    cache = RoiCache.create(tmp_path / "c", {"name": "x", "k": 1})
    cache.write_shard("s0", [entry("scene-1/frame 7", [[10.0, 20.0, 40.0, 60.0]], (90, 160))], split="train")
    cache.refresh()
    assert cache.has("scene-1/frame 7") and not cache.has("other")
    half = RoiCache.open(tmp_path / "c").read("scene-1/frame 7", (45, 80))  # any training resolution
    assert half["boxes"].tolist() == [[5.0, 10.0, 20.0, 30.0]] and half["cam"].tolist() == [3]
    with pytest.raises(RoiCacheError, match="holds version .* Use another cache_dir"):
        RoiCache.create(tmp_path / "c", {"name": "x", "k": 2})
    with pytest.raises(RoiCacheError, match="stale ROI cache .* expected abc"):
        RoiCache.open(tmp_path / "c", version="abc")
    with pytest.raises(RoiCacheError, match="no ROI cache at .*missing"):
        CachedRois(str(tmp_path / "none"))({"meta": {"token": "t", "image_size": (9, 16)}})
    with pytest.raises(RoiCacheError, match="no entry for sample 'other'"):
        CachedRois(str(tmp_path / "c"))({"meta": {"token": "other", "image_size": (9, 16)}})
    assert cache_version({"name": "x", "k": 1}) == cache.version


@pytest.mark.slow
def test_pseudo_labels_script_runs_tiny_gdino_and_resumes(tiny_gdino, tmp_path):
    extra, cache_dir = conf_dir(tmp_path), tmp_path / "cache"
    env = {**os.environ, "PYTHONPATH": f"{ROOT / 'tests'}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    first = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "pseudo_labels.py"),
            *overrides(tiny_gdino, cache_dir, extra, "limit=2"),
        ],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert first.returncode == 0, first.stderr[-3000:]
    assert "ROIs / image" in first.stdout and "samples/s" in first.stderr
    assert len(RoiCache.open(cache_dir).index) == 2

    script = load_script()
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("pseudo_labels", overrides=overrides(tiny_gdino, cache_dir, extra, "batch_size=3"))
    stats = script.run(cfg)
    assert (stats["skipped"], stats["samples"], stats["images"]) == (2, 2, 12)
    assert (stats["in_cache"], stats["split_samples"]) == (4, 4) and len(RoiCache.open(cache_dir).index) == 4
    assert stats["rois"] == 12 * 12  # min_score 0: every query of every image is kept

    # the cache serves the labeler at another resolution, filters applied at load
    from label_rig import RigDataset

    labeler = PretextLabeler(CachedRois(str(cache_dir)), conf_threshold=0.0, rule_filter=False, bev_size=20)
    labelled = RigDataset(split="train", labeler=labeler)[3]
    assert labelled["rois"]["boxes"].shape == (72, 4) and labelled["bev_mask"].shape == (20, 20)

    # damage a shard: a re-run names its file (tests/test_pseudo_labels_job.py has every other case)
    manifest_path, _ = RoiCache.open(cache_dir).index["train/sample-001"]
    tensor_path = manifest_path.with_suffix(".pt")
    tensor_path.write_bytes(tensor_path.read_bytes()[:-10])
    with pytest.raises(RoiCacheError, match=f"truncated or overwritten ROI cache shard .*{tensor_path.name}"):
        script.run(cfg)


@pytest.mark.parametrize("detector", ["gt2d", "simulated", "grounding_dino", "cached"])
def test_detector_configs_compose_and_instantiate(detector, tmp_path):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("pseudo_labels", overrides=[f"detector={detector}", f"cache_dir={tmp_path}"])
        quality = compose("label_quality")
    source = instantiate(cfg.detector)
    assert callable(source) and source.name == detector
    assert cfg.labels is None and cfg.split == "train"
    assert sorted(quality.sources) == ["gt2d", "simulated"]
    labeler = PretextLabeler(source, prompts=["vehicle"], bev_size=10)
    assert pickle.loads(pickle.dumps(labeler)).roi_source.name == detector
