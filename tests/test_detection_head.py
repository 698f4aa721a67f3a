"""The optional 3D detection head of Tab. 8: off = not built, shapes, targets, decoding, a toy overfit."""

import math

import pytest
import torch

from uad.classes import CLASSES, GROUPS
from uad.data.batch import MODEL_INPUT_KEYS
from uad.geometry import BevGrid
from uad.model import TERMS, UAD
from uad.model.config import DetectionHeadConfig
from uad.model.detection_head import BOX_CODE, DetectionHead, gaussian_radius
from uad.model.example_batch import example_batch, toy_config
from uad.model.losses import detection_loss

GRID = BevGrid(20, 51.2)  # toy_config's grid: 5.12 m cells


@pytest.fixture(autouse=True)
def one_thread():
    """Small tensors: one thread (two spin against each other on a busy 2-core machine)."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def _boxes(*rows) -> dict:
    """gt_boxes_3d of one sample: rows (x, y, z, l, w, h, yaw, fine class name)."""
    return {
        "boxes": torch.tensor([r[:7] for r in rows], dtype=torch.float32).reshape(-1, 7),
        "label": torch.tensor([CLASSES.index(r[7]) for r in rows], dtype=torch.long),
        "instance": torch.arange(len(rows)),
    }


def _batch():
    b = example_batch(batch_size=2, queue=1, image_hw=(64, 112), bev_size=20, seed=0)
    b["gt_boxes_3d"] = [
        _boxes(
            (3.0, 12.0, -1.0, 4.5, 1.9, 1.6, 0.3, "car"),
            (-20.0, -8.0, -1.2, 0.6, 0.6, 1.7, 0.0, "pedestrian"),
        ),
        _boxes((30.0, 30.0, -1.0, 10.0, 2.5, 3.0, -1.2, "bus"), (80.0, 0.0, 0.0, 4.0, 2.0, 1.5, 0.0, "car")),
    ]
    return b


def test_off_by_default_is_not_built_and_adds_no_term():
    torch.manual_seed(0)
    model = UAD(toy_config()).train()
    assert model.detection is None and not any("detection" in n for n, _ in model.named_parameters())
    b = _batch()
    out = model(b)
    assert not any(k.startswith("det_") for k in out)
    _, terms = model.loss(b, out)
    assert set(terms) == set(TERMS)


def test_head_shapes_inference_without_gt_keys_and_missing_labels_named():
    torch.manual_seed(0)
    model = UAD(toy_config(detection_head={"enabled": True}))
    inputs = {k: v for k, v in _batch().items() if k in MODEL_INPUT_KEYS}
    with torch.no_grad():
        out = model.eval()(inputs)  # inference reads no 3D label
    assert out["det_heatmap"].shape == (2, len(GROUPS), 20, 20)
    assert out["det_box"].shape == (2, len(BOX_CODE), 20, 20)
    model.train()
    b = _batch()
    del b["gt_boxes_3d"]
    with pytest.raises(KeyError, match="detection_head.enabled=true trains on 3D labels.*'gt_boxes_3d'"):
        model.loss(b, model(b))


def test_targets_put_a_unit_peak_and_the_box_code_at_each_centre_cell():
    head = DetectionHead(DetectionHeadConfig(enabled=True), 8, GRID)
    t = head.targets([_batch()["gt_boxes_3d"][0], _batch()["gt_boxes_3d"][1]])
    # sample 0: car at (3, 12) -> column floor((3 + 51.2) / 5.12) = 10, row floor(63.2 / 5.12) = 12
    car, ped = GROUPS.index("vehicle"), GROUPS.index("pedestrian")
    assert t["heatmap"][0, car, 12, 10] == 1 and t["heatmap"][0, ped, 8, 6] == 1
    assert t["heatmap"][0].eq(1).sum() == 2 and t["heatmap"][0, GROUPS.index("barrier")].sum() == 0
    # sample 1: the car 80 m away is off the grid; M = 2 (the most in-grid boxes of any sample)
    assert t["mask"].tolist() == [[True, True], [True, False]] and t["index"][0, 0] == 12 * 20 + 10
    code = t["box"][0, 0]
    assert code[0].item() == pytest.approx(54.2 / 5.12 - 10.5, abs=1e-5)  # dx in cells
    assert code[1].item() == pytest.approx(63.2 / 5.12 - 12.5, abs=1e-5)  # dy
    assert code[3].item() == pytest.approx(math.log(4.5), abs=1e-6)
    assert code[6:].tolist() == pytest.approx([math.sin(0.3), math.cos(0.3)], abs=1e-6)
    # the Gaussian falls off around the peak: the car is 0.88 x 0.37 cells -> radius max(0, 1) = 1
    assert 0 < t["heatmap"][0, car, 12, 11] < 1 and t["heatmap"][0, car, 12, 12] == 0
    # CenterNet's radius for a 10 x 10 box at 0.1 overlap, against its closed form
    r = gaussian_radius(torch.tensor([10.0]), torch.tensor([10.0]))
    r1 = (20 + math.sqrt(400 - 4 * 100 * 0.9 / 1.1)) / 2  # 14.26
    r2 = (40 + math.sqrt(1600 - 16 * 90)) / 2  # 26.32
    r3 = (-4 + math.sqrt(16 + 4 * 0.4 * 90)) / 2  # 4.32: the smallest
    assert r.item() == pytest.approx(min(r1, r2, r3), rel=1e-5) and r3 < r1


def test_decode_recovers_the_boxes_of_perfect_outputs():
    head = DetectionHead(DetectionHeadConfig(enabled=True), 8, GRID)
    gt = _batch()["gt_boxes_3d"][0]
    t = head.targets([gt])
    box = torch.zeros(1, len(BOX_CODE), 20 * 20)
    box[0, :, t["index"][0]] = t["box"][0].T
    out = {"det_heatmap": torch.logit(t["heatmap"].clamp(1e-4, 1 - 1e-4)), "det_box": box.view(1, -1, 20, 20)}
    found = head.decode(out, threshold=0.9)[0]
    assert sorted(found["group"].tolist()) == [0, 1]
    order = found["group"].argsort()
    assert torch.allclose(found["boxes"][order], gt["boxes"], atol=1e-4)


def test_toy_overfit_lowers_the_detection_loss():
    """The head alone on fixed BEV features of two samples: L_det falls by 5x and the decoded boxes land
    in the GT centre cells."""
    torch.manual_seed(0)
    head = DetectionHead(DetectionHeadConfig(enabled=True), 16, GRID)
    bev = torch.randn(2, 16, 20, 20)
    gt = _batch()["gt_boxes_3d"]
    targets = head.targets(gt)
    optimiser = torch.optim.Adam(head.parameters(), lr=1e-2)
    history = []
    for _ in range(150):
        out = head(bev)
        loss = detection_loss(out["det_heatmap"], out["det_box"], targets, head.cfg.box_weight)
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        history.append(float(loss.detach()))
    assert history[-1] < history[0] / 5, history[::25]
    found = head.decode(head(bev), top_k=2, threshold=0.5)
    assert torch.allclose(found[1]["boxes"][0, :2], gt[1]["boxes"][0, :2], atol=GRID.cell_size / 2)


def test_detection_loss_reaches_the_bev_encoder_with_its_weight():
    torch.manual_seed(0)
    model = UAD(toy_config(detection_head={"enabled": True, "weight": 0.5})).train()
    b = _batch()
    out = model(b)
    total, terms = model.loss(b, out)
    assert set(terms) == {*TERMS, "det"} and terms["det"] > 0
    for k in TERMS:
        setattr(model.config.loss, k, 0.0)
    total, _ = model.loss(b, out)
    assert torch.isclose(total, 0.5 * terms["det"])
    grad = torch.autograd.grad(total, model.bev_encoder.queries)[0]
    assert grad.abs().sum() > 0  # L_det trains F_b itself, not only the head
