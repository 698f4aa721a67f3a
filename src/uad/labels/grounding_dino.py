"""`grounding_dino` ROI source: the open-set detector of the paper (HF transformers GroundingDINO).

The text prompt is the prompt words joined GroundingDINO-style ("vehicle . pedestrian . barrier .").
A query's score for a word is the max of its sigmoid token logits over that word's own token span
(so "pedestrian", split into several word pieces, is one class), its label is the best word's group
and its score that word's score. All cameras of a batch of samples go through the model in one
forward. Weights load lazily (in the process that detects) from a local directory or a hub name;
with `local_files_only=true` nothing is ever downloaded. Boxes come back in pixels of the sample's
resized image; everything above `min_score` is returned so the cache can serve any threshold.
"""

from __future__ import annotations

import torch

from uad.classes import GROUPS
from uad.data.batch import denormalize_images
from uad.labels.filters import prompt_groups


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
        dtype: str = "float32",
        local_files_only: bool = True,
    ):
        self.words = [str(w).strip().lower() for w in prompts]
        prompt_groups(self.words)  # unknown words fail here, before any weights load
        if not 0.0 <= min_score <= 1.0:
            raise ValueError(f"grounding_dino: min_score must be in [0, 1], got {min_score}")
        self.model_name = str(model)
        self.min_score, self.max_detections = float(min_score), int(max_detections)
        self.device_name, self.dtype, self.local_files_only = device, dtype, bool(local_files_only)
        self.text, self.char_spans = build_prompt(self.words)
        self._model = self._processor = self._spans = None

    def describe(self) -> dict:
        return {
            "name": self.name,
            "model": self.model_name,
            "prompt": self.text,
            "min_score": self.min_score,
            "max_detections": self.max_detections,
        }

    def __getstate__(self):
        return {**self.__dict__, "_model": None, "_processor": None, "_spans": None}

    @property
    def device(self) -> torch.device:
        if self.device_name == "auto":
            return torch.device("cuda" if torch.cuda.is_available() else "cpu")
        return torch.device(self.device_name)

    def load(self):
        from transformers import AutoProcessor, GroundingDinoForObjectDetection

        kwargs = {"local_files_only": self.local_files_only}
        try:
            self._processor = AutoProcessor.from_pretrained(self.model_name, **kwargs)
            model = GroundingDinoForObjectDetection.from_pretrained(
                self.model_name, dtype=getattr(torch, self.dtype), **kwargs
            )
        except OSError as err:
            raise OSError(
                f"grounding_dino: cannot load weights/processor from {self.model_name!r} "
                f"(local_files_only={self.local_files_only}): {err}"
            ) from err
        self._model = model.to(self.device).eval()
        enc = self._processor.tokenizer(self.text, return_offsets_mapping=True)
        self._spans = token_spans(enc["offset_mapping"], self.char_spans)
        empty = [w for w, s in zip(self.words, self._spans) if not s]
        if empty:
            raise ValueError(f"grounding_dino: prompt words {empty} map to no tokens of {self.model_name!r}")

    def __call__(self, sample: dict) -> dict:
        return self.detect_batch([sample])[0]

    @torch.no_grad()
    def detect_batch(self, samples: list[dict]) -> list[dict]:
        """Raw ROIs of every sample; all cameras of all samples run in one forward."""
        if self._model is None:
            self.load()
        images = torch.cat([denormalize_images(s["images"][-1]) for s in samples])  # (S*Ncam, 3, H, W)
        num_cams = [s["images"].shape[1] for s in samples]
        height, width = images.shape[-2:]
        inputs = self._processor(
            images=list(images.cpu()), text=[self.text] * len(images), return_tensors="pt", do_rescale=False
        )
        inputs = {k: v.to(self.device) for k, v in inputs.items()}
        inputs["pixel_values"] = inputs["pixel_values"].to(self._model.dtype)
        out = self._model(**inputs)
        probs = out.logits.float().sigmoid()  # (S*Ncam, Q, max_text_len)
        per_word = torch.stack([probs[..., span].amax(-1) for span in self._spans], dim=-1)  # (S*Ncam, Q, P)
        score, word = per_word.max(-1)  # (S*Ncam, Q)
        cx, cy, w, h = out.pred_boxes.float().unbind(-1)  # normalised to the unpadded input image
        boxes = torch.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], -1)
        boxes = boxes.clamp(0, 1) * torch.tensor([width, height, width, height], device=boxes.device)
        groups = torch.tensor([GROUPS.index(x) for x in self.words], device=word.device)[word]
        results, start = [], 0
        for n in num_cams:
            results.append(
                self._select(boxes[start : start + n], score[start : start + n], groups[start : start + n])
            )
            start += n
        return results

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
