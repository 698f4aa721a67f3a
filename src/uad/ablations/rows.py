"""The rows of the ablation tables whose rows follow a pattern (loss weights, switch pairs, backbones...).

Each function returns the table's `Row`s in the paper's order; `uad.ablations.tables` assembles them.
"""

from __future__ import annotations

from uad.ablations.spec import NO, ROTATIONS, YES, Row, check


def losses() -> tuple[Row, ...]:
    weights = {"spat": 2.0, "drm": 0.1, "dir": 2.0, "cons": 1.0}
    combos = (("imi", ()), ("spat", ("spat",)), ("drm", ("drm",)), ("dir", ("dir",)), ("cons", ("cons",)))
    combos += (("all", tuple(weights)),)
    rows = []
    for i, (key, on) in enumerate(combos, start=1):
        values = {f"model.loss.{k}": (w if k in on else 0.0) for k, w in weights.items()}
        values["model.loss.imi"] = 1.0
        rows.append(Row(key, str(i), tuple(check(k in on) for k in weights) + (YES,), values))
    return tuple(rows)


def dreaming() -> tuple[Row, ...]:
    combos = (
        ("none", False, 0.0),
        ("circular", True, 0.0),
        ("dreaming_loss", False, 0.1),
        ("both", True, 0.1),
    )
    return tuple(
        Row(
            key,
            str(i),
            (check(cu), check(w > 0)),
            {"model.decoder.circular_update": cu, "model.loss.drm": w},
        )
        for i, (key, cu, w) in enumerate(combos, start=1)
    )


def direction() -> tuple[Row, ...]:
    combos = (("none", [], 0.0), ("augment", ROTATIONS, 0.0), ("augment_consistency", ROTATIONS, 1.0))
    return tuple(
        Row(
            key,
            str(i),
            (check(bool(rot)), check(c > 0)),
            {"model.augment.rotations": rot, "model.loss.cons": c},
        )
        for i, (key, rot, c) in enumerate(combos, start=1)
    )


def backbone() -> tuple[Row, ...]:
    rows = []
    combos = [("resnet50", p) for p in ("none", "imagenet")]
    combos += [("resnet101", p) for p in ("none", "imagenet", "coco", "nuimages")]
    names = {"none": "None", "imagenet": "ImageNet", "coco": "COCO", "nuimages": "NuImages"}
    for i, (bb, pre) in enumerate(combos, start=1):
        scratch = pre == "none"
        values = {
            "model.backbone.name": bb,
            "model.backbone.pretrained": pre,
            "model.backbone.frozen_stages": -1 if scratch else 1,
            "model.backbone.norm_eval": not scratch,
        }
        rows.append(Row(f"{bb.replace('resnet', 'r')}_{pre}", str(i), (res(bb), names[pre]), values))
    return tuple(rows)


def res(backbone: str) -> str:
    return backbone.replace("resnet", "Res")


def gt_boxes() -> tuple[Row, ...]:
    rows = []
    for bb in ("resnet50", "resnet101"):
        short = bb.replace("resnet", "r")
        rows.append(Row(f"{short}_pseudo", "", (res(bb), "Pseudo"), {"model.backbone.name": bb}))
        rows.append(
            Row(f"{short}_gt", "", (res(bb), "GT"), {"model.backbone.name": bb}, {"detector": "gt2d"})
        )
    return tuple(Row(r.key, str(i), r.cells, r.values, r.groups) for i, r in enumerate(rows, start=1))


def roi() -> tuple[Row, ...]:
    v, vp, vpb = ["vehicle"], ["vehicle", "pedestrian"], ["vehicle", "pedestrian", "barrier"]
    combos = (
        ("vehicle", 0.35, v, False),
        ("vehicle_pedestrian", 0.35, vp, False),
        ("all_prompts", 0.35, vpb, False),
        ("rule_filter", 0.35, vpb, True),
        ("conf_0_30", 0.30, vpb, True),
        ("conf_0_40", 0.40, vpb, True),
    )
    return tuple(
        Row(
            key,
            str(i),
            (f"{c:.2f}", "{" + ",".join(p) + "}", check(rf)),
            {"labels.conf_threshold": c, "labels.prompts": p, "labels.rule_filter": rf},
        )
        for i, (key, c, p, rf) in enumerate(combos, start=1)
    )


TINY = {"model.backbone.name": "resnet50", "model.image_size": [360, 640], "model.bev_size": 100}
BASE = {"model.image_size": [900, 1600], "model.bev_size": 200}


def detection_head() -> tuple[Row, ...]:
    """Tab. 8: without / with the 3D detection head (the second row trains with GT 3D boxes)."""
    return (
        Row("none", "1", (NO,), {"model.detection_head.enabled": False}),
        Row("head", "2", (YES,), {"model.detection_head.enabled": True}),
    )


def partition_angle() -> tuple[Row, ...]:
    return tuple(
        Row(f"theta_{t}", str(i), (f"{t}°",), {"model.theta": float(t)})
        for i, t in enumerate((1, 2, 4, 8, 15, 30), start=1)
    )


def delta() -> tuple[Row, ...]:
    return tuple(
        Row(f"delta_{d.replace('.', '_')}", str(i), (d,), {"model.delta": float(d)})
        for i, d in enumerate(("0.5", "0.8", "1.2", "1.5", "2.0"), start=1)
    )
