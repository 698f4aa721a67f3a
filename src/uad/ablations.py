"""The paper's ablation tables as data: which sweep job is which row, and what the row sets.

`conf/ablation/<table>.yaml` sweeps `+rows/<table>` over the row keys below, in this order, and each
`conf/rows/<table>/<key>.yaml` holds exactly the row's values. `scripts/make_tables.py` reads these
specs to lay a multirun out like the paper; `tests/test_ablations.py` composes every job and checks it
against `values` (dotted config keys the row sets) and `groups` (config groups the row selects).
Everything a row does not name comes from the experiment (`uad_base` by default).
"""

from __future__ import annotations

from dataclasses import dataclass, field

YES, NO = "✓", "-"
ROTATIONS = [90, 180, 270]


@dataclass(frozen=True)
class Row:
    key: str  # conf/rows/<table>/<key>.yaml, the sweep value of +rows/<table>
    name: str  # the row's label in the first column
    cells: tuple[str, ...] = ()  # descriptor cells after the label, one per Table.header entry
    values: dict = field(default_factory=dict)  # dotted config key -> value this row sets
    groups: dict = field(default_factory=dict)  # config group -> option this row selects


@dataclass(frozen=True)
class Table:
    name: str  # conf/ablation/<name>.yaml
    caption: str  # the paper's caption (shortened)
    label: str  # the paper's LaTeX label
    rows: tuple[Row, ...]
    header: tuple[str, ...] = ()  # descriptor column titles
    row_header: str = "#"
    fps: bool = False  # the paper reports FPS
    layout: str = "protocol"  # protocol (NoAvg, one block) | command (Tab. 7) | main (Tab. 1 blocks)

    def row(self, key: str) -> Row:
        for row in self.rows:
            if row.key == key:
                return row
        raise KeyError(f"table {self.name!r} has no row {key!r} (rows: {[r.key for r in self.rows]})")


def _check(flag: bool) -> str:
    return YES if flag else NO


def _losses() -> tuple[Row, ...]:
    weights = {"spat": 2.0, "drm": 0.1, "dir": 2.0, "cons": 1.0}
    combos = (("imi", ()), ("spat", ("spat",)), ("drm", ("drm",)), ("dir", ("dir",)), ("cons", ("cons",)))
    combos += (("all", tuple(weights)),)
    rows = []
    for i, (key, on) in enumerate(combos, start=1):
        values = {f"model.loss.{k}": (w if k in on else 0.0) for k, w in weights.items()}
        values["model.loss.imi"] = 1.0
        rows.append(Row(key, str(i), tuple(_check(k in on) for k in weights) + (YES,), values))
    return tuple(rows)


def _dreaming() -> tuple[Row, ...]:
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
            (_check(cu), _check(w > 0)),
            {"model.decoder.circular_update": cu, "model.loss.drm": w},
        )
        for i, (key, cu, w) in enumerate(combos, start=1)
    )


def _direction() -> tuple[Row, ...]:
    combos = (("none", [], 0.0), ("augment", ROTATIONS, 0.0), ("augment_consistency", ROTATIONS, 1.0))
    return tuple(
        Row(
            key,
            str(i),
            (_check(bool(rot)), _check(c > 0)),
            {"model.augment.rotations": rot, "model.loss.cons": c},
        )
        for i, (key, rot, c) in enumerate(combos, start=1)
    )


def _backbone() -> tuple[Row, ...]:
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
        rows.append(Row(f"{bb.replace('resnet', 'r')}_{pre}", str(i), (_res(bb), names[pre]), values))
    return tuple(rows)


def _res(backbone: str) -> str:
    return backbone.replace("resnet", "Res")


def _gt_boxes() -> tuple[Row, ...]:
    rows = []
    for bb in ("resnet50", "resnet101"):
        short = bb.replace("resnet", "r")
        rows.append(Row(f"{short}_pseudo", "", (_res(bb), "Pseudo"), {"model.backbone.name": bb}))
        rows.append(
            Row(f"{short}_gt", "", (_res(bb), "GT"), {"model.backbone.name": bb}, {"detector": "gt2d"})
        )
    return tuple(Row(r.key, str(i), r.cells, r.values, r.groups) for i, r in enumerate(rows, start=1))


def _roi() -> tuple[Row, ...]:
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
            (f"{c:.2f}", "{" + ",".join(p) + "}", _check(rf)),
            {"labels.conf_threshold": c, "labels.prompts": p, "labels.rule_filter": rf},
        )
        for i, (key, c, p, rf) in enumerate(combos, start=1)
    )


_TINY = {"model.backbone.name": "resnet50", "model.image_size": [360, 640], "model.bev_size": 100}
_BASE = {"model.image_size": [900, 1600], "model.bev_size": 200}

TABLES: dict[str, Table] = {
    t.name: t
    for t in (
        Table(
            "main",
            "Open-loop planning in nuScenes (Tab. 1, our rows); ‡ TemAvg, ⋄ ego status + BEV-Planner collision",
            "tab:sota",
            (
                Row(
                    "uad_tiny",
                    "UAD-Tiny (Ours)",
                    ("None",),
                    {**_TINY, "model.encoder.layers": 3},
                    {"model": "uad_tiny"},
                ),
                Row("uad", "UAD (Ours)", ("None",), {"model.use_ego_status": False}),
                Row("uad_ego", "UAD‡⋄ (Ours)", ("None",), {"model.use_ego_status": True}),
            ),
            header=("Tasks with 3D annotation",),
            row_header="Method",
            fps=True,
            layout="main",
        ),
        Table(
            "losses",
            "Ablation on the loss functions (Tab. 3)",
            "tab:ablate-loss",
            _losses(),
            header=("L_spat", "L_drm", "L_dir", "L_cons", "L_imi"),
        ),
        Table(
            "dreaming",
            "Ablation on the dreaming decoder (Tab. 4)",
            "tab:ablate-decoder",
            _dreaming(),
            header=("Circular Update", "Dreaming Loss"),
        ),
        Table(
            "direction",
            "Ablation on direction-aware learning (Tab. 5)",
            "tab:ablate-dap",
            _direction(),
            header=("Directional Augment", "Directional Consistency"),
        ),
        Table(
            "angular",
            "Ablation on the angular design (Tab. 6)",
            "tab:ablate-angular",
            (
                Row("none", "1", (NO,), {"model.angular": False}),
                Row("angular", "2", (YES,), {"model.angular": True}),
            ),
            header=("Angular Design",),
        ),
        Table(
            "scenes",
            "Performance per driving command (Tab. 7); * = without direction-aware learning",
            "tab:ablate-dirsample",
            (
                Row("uad_star", "UAD* (Ours)", (), {"model.augment.rotations": [], "model.loss.cons": 0.0}),
                Row("uad", "UAD (Ours)", (), {"model.augment.rotations": ROTATIONS, "model.loss.cons": 1.0}),
            ),
            row_header="Method",
            layout="command",
        ),
        Table(
            "partition_angle",
            "Ablation on the partition angle",
            "tab:ablate-partition",
            tuple(
                Row(f"theta_{t}", str(i), (f"{t}°",), {"model.theta": float(t)})
                for i, t in enumerate((1, 2, 4, 8, 15, 30), start=1)
            ),
            header=("Partition Angle",),
            fps=True,
        ),
        Table(
            "delta",
            "Ablation on the direction threshold",
            "tab:ablate-direction",
            tuple(
                Row(f"delta_{d.replace('.', '_')}", str(i), (d,), {"model.delta": float(d)})
                for i, d in enumerate(("0.5", "0.8", "1.2", "1.5", "2.0"), start=1)
            ),
            header=("Threshold (m)",),
        ),
        Table(
            "backbone",
            "Ablation on backbones and pre-trained weights",
            "tab:ablate-backbone",
            _backbone(),
            header=("Backbone", "Pretrained Weight"),
            fps=True,
        ),
        Table(
            "gt_boxes",
            "Ablation on 2D object boxes in pretext label generation",
            "tab:ablate-backbone-pseudo",
            _gt_boxes(),
            header=("Backbone", "2D Object Box"),
            fps=True,
        ),
        Table(
            "roi",
            "Ablation on the settings of ROI generation",
            "tab:ablate-pseudo",
            _roi(),
            header=("Conf. Thresh", "Prompt Words", "Rule Filter"),
        ),
        Table(
            "resolution",
            "Backbones, image sizes and BEV resolutions",
            "tab:ablate-bev",
            (
                Row(
                    "r50_640x360",
                    "4",
                    ("R50", "640×360", "100×100"),
                    {**_TINY, "model.encoder.layers": 3},
                    {"model": "uad_tiny"},
                ),
                Row(
                    "r50_1600x900",
                    "5",
                    ("R50", "1600×900", "200×200"),
                    {**_BASE, "model.backbone.name": "resnet50"},
                    {"model": "uad_base"},
                ),
                Row(
                    "r101_1600x900",
                    "6",
                    ("R101", "1600×900", "200×200"),
                    {**_BASE, "model.backbone.name": "resnet101"},
                    {"model": "uad_base"},
                ),
            ),
            header=("Backbone", "Image Size", "BEV Resolution"),
            fps=True,
        ),
    )
}


def table_of(name: str) -> Table:
    if name not in TABLES:
        raise KeyError(f"unknown ablation table {name!r} (known: {sorted(TABLES)})")
    return TABLES[name]
