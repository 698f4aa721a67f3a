"""`mode=detector`: throughput of the pseudo-labelling detector (GroundingDINO) in images/s.

Nothing is downloaded: without `pseudo_labels.model` (a local weights dir) the network is built with
random weights at the architecture `arch`: `swin-t` is IDEA-Research/grounding-dino-tiny's (the
defaults of HF's GroundingDinoConfig: Swin-T, 6 + 6 layers, 900 queries, BERT-base text encoder),
`tiny` the toy the tests build. Random weights do the same work as trained ones. Timed is the job's
own step, `GroundingDinoRois.detect_images` (resize, normalise, forward, top-k on the device), per
dtype and samples per forward. Also reported: the FLOPs of one image (torch's FlopCounterMode counts
matmuls, convolutions and attention, not grid_sample) for the arithmetic of docs/pseudo_labels.md,
and the rate at which one DataLoader worker decodes and resizes camera JPEGs, to size the workers.
"""

from __future__ import annotations

import io
import tempfile
import time
from functools import partial
from pathlib import Path

import numpy as np
import torch
from PIL import Image

from uad.benchmarks.timing import summarize
from uad.data.batch import normalize_images
from uad.labels.grounding_dino import GroundingDinoRois

VOCAB = ["[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", ".", "vehicle", "pedes", "##trian", "barrier", "car"]


def build_grounding_dino(root: Path, arch: str = "tiny", seed: int = 0) -> Path:
    """Save a GroundingDINO with random weights and its processor (a word-piece vocab of the prompt
    words) to `root`: `tiny` is a few-thousand-parameter toy, `swin-t` grounding-dino-tiny's size."""
    from transformers import (
        BertConfig,
        BertTokenizer,
        GroundingDinoConfig,
        GroundingDinoForObjectDetection,
        GroundingDinoImageProcessor,
        GroundingDinoProcessor,
        SwinConfig,
    )

    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    (root / "vocab.txt").write_text("\n".join(VOCAB) + "\n")
    if arch == "tiny":
        size = {"shortest_edge": 48, "longest_edge": 80}
        swin = SwinConfig(
            embed_dim=8, depths=[1, 1, 1, 1], num_heads=[1, 1, 1, 1], window_size=4, out_indices=[2, 3, 4]
        )
        bert = BertConfig(
            vocab_size=len(VOCAB),
            hidden_size=16,
            num_hidden_layers=1,
            num_attention_heads=1,
            intermediate_size=16,
            max_position_embeddings=32,
        )
        config = GroundingDinoConfig(
            backbone_config=swin,
            text_config=bert,
            d_model=32,  # GroupNorm(32, d_model) in the input projection
            encoder_layers=1,
            decoder_layers=2,  # the box heads of decoder layers > 0 are tied to layer 0
            encoder_ffn_dim=32,
            decoder_ffn_dim=32,
            encoder_attention_heads=2,  # the text enhancer uses half of them
            decoder_attention_heads=2,
            encoder_n_points=1,
            decoder_n_points=1,
            num_queries=12,
            max_text_len=32,
        )
    elif arch == "swin-t":
        size = {"shortest_edge": 800, "longest_edge": 1333}  # the checkpoint's processor
        config = GroundingDinoConfig()
    else:
        raise ValueError(f"arch={arch!r} must be tiny or swin-t")
    processor = GroundingDinoProcessor(
        image_processor=GroundingDinoImageProcessor(size=size),
        tokenizer=BertTokenizer(str(root / "vocab.txt")),
    )
    torch.manual_seed(seed)
    GroundingDinoForObjectDetection(config).save_pretrained(root)
    processor.save_pretrained(root)
    return root


def time_calls(fn, iterations: int, warmup: int, device: torch.device) -> dict:
    laps = []
    for i in range(warmup + iterations):
        if device.type == "cuda":
            torch.cuda.synchronize(device)
        start = time.perf_counter()
        fn()
        if device.type == "cuda":
            torch.cuda.synchronize(device)
        if i >= warmup:
            laps.append(time.perf_counter() - start)
    return summarize(laps)


def flops_per_image(detector: GroundingDinoRois, image: torch.Tensor) -> float:
    from torch.utils.flop_counter import FlopCounterMode

    with FlopCounterMode(display=False) as counter:
        detector.detect_images(image[None, None])  # (1, 1, 3, H, W)
    return float(counter.get_total_flops())


def jpeg_decode_rate(image_size, source_size=(900, 1600), count: int = 12, seed: int = 0) -> dict:
    """Images/s one worker decodes + resizes: smooth noise at nuScenes' native size, JPEG quality 90."""
    gen = torch.Generator().manual_seed(seed)
    low = torch.rand(1, 3, source_size[0] // 16, source_size[1] // 16, generator=gen)
    rgb = torch.nn.functional.interpolate(low, size=source_size, mode="bilinear")[0]
    rgb = (rgb + 0.05 * torch.rand(rgb.shape, generator=gen)).clamp(0, 1)
    buffer = io.BytesIO()
    Image.fromarray((rgb.permute(1, 2, 0).numpy() * 255).astype(np.uint8)).save(buffer, "JPEG", quality=90)
    data = buffer.getvalue()
    height, width = image_size
    start = time.perf_counter()
    for _ in range(count):  # what uad.data.nuscenes.images.load_images does per camera
        with Image.open(io.BytesIO(data)) as image:
            image.draft("RGB", (width, height))
            array = np.asarray(image.convert("RGB").resize((width, height), Image.BILINEAR))
        normalize_images(torch.from_numpy(array.copy()).permute(2, 0, 1).float() / 255.0)
    seconds = time.perf_counter() - start
    return {"images_per_s": count / seconds, "jpeg_kb": len(data) / 1024}


def detector_throughput(opts, device: torch.device, iterations: int, warmup: int) -> dict:
    height, width = (int(s) for s in opts.image_size)
    with tempfile.TemporaryDirectory() as tmp:
        model = str(opts.model) if opts.get("model") else str(build_grounding_dino(Path(tmp), opts.arch))
        rows, flops = [], None
        for dtype in opts.dtypes:
            detector = GroundingDinoRois(model=model, min_score=0.2, device=str(device), dtype=str(dtype))
            detector.load(device)
            gen = torch.Generator().manual_seed(0)
            for samples in opts.batches:
                rgb = torch.rand(int(samples), int(opts.cameras), 3, height, width, generator=gen)
                images = normalize_images(rgb).to(device)  # (S, Ncam, 3, H, W)
                timed = time_calls(partial(detector.detect_images, images), iterations, warmup, device)
                count = int(samples) * int(opts.cameras)
                rows.append(
                    {
                        "dtype": detector.compute_dtype(device),
                        "samples": int(samples),
                        "images": count,
                        "seconds": timed,
                        "images_per_s": count / timed["median"],
                    }
                )
            if flops is None:
                flops = flops_per_image(detector, images[0, 0])
    input_size = detector._processor.image_processor.size
    return {
        "arch": opts.arch if not opts.get("model") else str(opts.model),
        "image_size": [height, width],
        "processor_size": {
            "shortest_edge": input_size.shortest_edge,
            "longest_edge": input_size.longest_edge,
        },
        "gflops_per_image": flops / 1e9,
        "rows": rows,
        "jpeg": jpeg_decode_rate((height, width)),
    }


def detector_table(result: dict, name: str) -> str:
    size = result["processor_size"]
    lines = [
        f"**{name}: GroundingDINO {result['arch']}, camera images {result['image_size'][0]}x"
        f"{result['image_size'][1]} (resized to shortest edge {size['shortest_edge']}, longest "
        f"{size['longest_edge']}), {result['gflops_per_image']:.1f} GFLOPs / image counted**",
        "",
        "| dtype | samples / forward | images / forward | s / forward, median [IQR] | images / s |",
        "|---|---:|---:|---:|---:|",
    ]
    for row in result["rows"]:
        s = row["seconds"]
        lines.append(
            f"| {row['dtype']} | {row['samples']} | {row['images']} | {s['median']:.3f} "
            f"[{s['p25']:.3f}, {s['p75']:.3f}] | {row['images_per_s']:.3g} |"
        )
    jpeg = result["jpeg"]
    lines.append(
        f"| JPEG decode + resize, 1 worker ({jpeg['jpeg_kb']:.0f} kB files) | | | | {jpeg['images_per_s']:.1f} |"
    )
    return "\n".join(lines)
