"""`grounding_dino` ROI source: the open-set detector of the paper (HF transformers GroundingDINO).

The text prompt is the prompt words joined GroundingDINO-style ("vehicle . pedestrian . barrier .").
A query's score for a word is the max of its sigmoid token logits over that word's own token span
(so "pedestrian", split into several word pieces, is one class), its label is the best word's group
and its score that word's score. All cameras of a batch of samples go through the model in one
forward, and the whole step (resize, normalise, forward, top-k) runs on the device the images are on:
the pseudo-labelling job (`uad.pseudo_labels`) hands it batches already on the rank's GPU.
`dtype` other than float32 runs the forward under autocast (weights stay float32, so softmax and
normalisation keep their precision); `auto` is bfloat16 on a CUDA device that supports it. The dtype
is part of `describe()`, hence of the cache version. Weights load lazily (in the process that
detects) from a local directory or a hub name; with `local_files_only=true` nothing is ever
downloaded. Boxes come back in pixels of the sample's resized image; everything above `min_score` is
returned so the cache can serve any threshold.
"""

from __future__ import annotations

import torch

from uad.classes import GROUPS
from uad.data.batch import denormalize_images
from uad.labels.filters import prompt_groups

DTYPES = ("auto", "float32", "bfloat16", "float16")


def build_prompt(words) -> tuple[str, list[tuple[int, int]]]:
    """Prompt text and the character span of every word in it."""
    text, spans = "", []
    for word in words:
        spans.append((len(text), len(text) + len(word)))
        text += f"{word} . "
    return text.strip(), spans


def token_spans(offsets, char_spans) -> list[list[int]]:
    """Token positions whose character offsets lie inside each word's span (special tokens excluded)."""
    out = []
    for start, end in char_spans:
        out.append([t for t, (s, e) in enumerate(offsets) if e > s and s >= start and e <= end])
    return out


class GroundingDinoRois:
    name = "grounding_dino"

    def __init__(
        self,
        model: str = "IDEA-Research/grounding-dino-tiny",
        prompts=GROUPS,
        min_score: float = 0.2,
        max_detections: int = 100,
        device: str = "auto",
        dtype: str = "auto",
        local_files_only: bool = True,
    ):
        self.words = [str(w).strip().lower() for w in prompts]
        prompt_groups(self.words)  # unknown words fail here, before any weights load
        if not 0.0 <= min_score <= 1.0:
            raise ValueError(f"grounding_dino: min_score must be in [0, 1], got {min_score}")
        self.model_name = str(model)
        self.min_score, self.max_detections = float(min_score), int(max_detections)
        if dtype not in DTYPES:
            raise ValueError(f"grounding_dino: dtype must be one of {sorted(DTYPES)}, got {dtype!r}")
        self.device_name, self.dtype, self.local_files_only = device, dtype, bool(local_files_only)
        self.text, self.char_spans = build_prompt(self.words)
        self._model = self._processor = self._spans = self._text = None

    def describe(self) -> dict:
        return {
            "name": self.name,
            "model": self.model_name,
            "prompt": self.text,
            "min_score": self.min_score,
            "max_detections": self.max_detections,
            "dtype": self.compute_dtype(self.device),
        }

    def __getstate__(self):
        return {**self.__dict__, "_model": None, "_processor": None, "_spans": None, "_text": None}

    def compute_dtype(self, device: torch.device) -> str:
        """The autocast dtype on `device` (`auto`: bfloat16 where CUDA supports it, else float32)."""
        if self.dtype != "auto":
            return self.dtype
        cuda_bf16 = device.type == "cuda" and torch.cuda.is_bf16_supported()
        return "bfloat16" if cuda_bf16 else "float32"

    @property
    def device(self) -> torch.device:
        if self.device_name == "auto":
            return torch.device("cuda" if torch.cuda.is_available() else "cpu")
        return torch.device(self.device_name)

    def load(self, device: torch.device | None = None) -> torch.nn.Module:
        """Load processor and weights onto `device` (default: the configured one); the network."""
        from transformers import AutoProcessor, GroundingDinoForObjectDetection

        kwargs = {"local_files_only": self.local_files_only}
        try:
            self._processor = AutoProcessor.from_pretrained(self.model_name, **kwargs)
            model = GroundingDinoForObjectDetection.from_pretrained(self.model_name, **kwargs)
        except OSError as err:
            raise OSError(
                f"grounding_dino: cannot load weights/processor from {self.model_name!r} "
                f"(local_files_only={self.local_files_only}): {err}"
            ) from err
        self._model = model.to(device or self.device).eval()
        enc = self._processor.tokenizer(self.text, return_offsets_mapping=True)
        self._spans = token_spans(enc["offset_mapping"], self.char_spans)
        empty = [w for w, s in zip(self.words, self._spans) if not s]
        if empty:
            raise ValueError(f"grounding_dino: prompt words {empty} map to no tokens of {self.model_name!r}")
        self._text = self._processor.tokenizer(self.text, return_tensors="pt")  # (1, L) each
        return self._model

    def __call__(self, sample: dict) -> dict:
        return self.detect_batch([sample])[0]

    def detect_batch(self, samples: list[dict]) -> list[dict]:
        """Raw ROIs of every sample (the current frame of each), on the configured device."""
        if self._model is None:
            self.load()
        images = torch.stack([s["images"][-1] for s in samples]).to(self.device)  # (S, Ncam, 3, H, W)
        return self.detect_images(images)

    @torch.no_grad()
    def detect_images(self, images: torch.Tensor) -> list[dict]:
        """Raw ROIs per sample of normalised images (S, Ncam, 3, H, W), all in one forward on their device."""
        if self._model is None:
            self.load(images.device)
        num_samples, num_cams = images.shape[:2]
        flat = denormalize_images(images.flatten(0, 1))  # (S*Ncam, 3, H, W) in [0, 1]
        height, width = flat.shape[-2:]
        inputs = self._processor.image_processor(
            images=flat, return_tensors="pt", do_rescale=False, device=flat.device
        )  # resized + normalised on the device: pixel_values (S*Ncam, 3, h, w), pixel_mask
        inputs = {k: v.to(flat.device) for k, v in inputs.items()}
        inputs.update({k: v.to(flat.device).expand(len(flat), -1) for k, v in self._text.items()})
        dtype = self.compute_dtype(flat.device)
        with torch.autocast(flat.device.type, dtype=getattr(torch, dtype), enabled=dtype != "float32"):
            out = self._model(**inputs)
        probs = out.logits.float().sigmoid()  # (S*Ncam, Q, max_text_len)
        per_word = torch.stack([probs[..., span].amax(-1) for span in self._spans], dim=-1)  # (S*Ncam, Q, P)
        score, word = per_word.max(-1)  # (S*Ncam, Q)
        cx, cy, w, h = out.pred_boxes.float().unbind(-1)  # normalised to the unpadded input image
        boxes = torch.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], -1)
        boxes = boxes.clamp(0, 1) * torch.tensor([width, height, width, height], device=boxes.device)
        groups = torch.tensor([GROUPS.index(x) for x in self.words], device=word.device)[word]
        shape = (num_samples, num_cams, -1)
        boxes, score, groups = boxes.view(*shape, 4), score.view(shape), groups.view(shape)
        return [self._select(boxes[i], score[i], groups[i]) for i in range(num_samples)]

    def _select(self, boxes, score, label) -> dict:
        """Keep each camera's top `max_detections` queries above `min_score`; boxes (Ncam, Q, 4)."""
        k = min(self.max_detections, score.shape[1])
        top, idx = score.topk(k, dim=1)  # (Ncam, k)
        cam = torch.arange(score.shape[0], device=score.device)[:, None].expand_as(idx)
        keep = top >= self.min_score
        return {
            "boxes": boxes.gather(1, idx[..., None].expand(-1, -1, 4))[keep].cpu(),
            "cam": cam[keep].cpu(),
            "score": top[keep].cpu(),
            "label": label.gather(1, idx)[keep].cpu(),
        }
