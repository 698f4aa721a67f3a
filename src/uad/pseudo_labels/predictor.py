"""The ROI detector as a Lightning `predict_step`: Lightning places the network on each rank's device
and splits the pending samples between ranks without repeating any (predict uses an unrepeated
distributed sampler); a batch of S samples is one forward over S * Ncam images on that device."""

from __future__ import annotations

import lightning as L
import torch


class RoiPredictor(L.LightningModule):
    def __init__(self, detector, pending_digest: int):
        super().__init__()
        self.detector = detector
        self.net = detector.load(torch.device("cpu"))  # a submodule: moved to the rank's device
        self.pending_digest = pending_digest

    def on_predict_start(self) -> None:
        # ranks that computed different pending lists would split different datasets: refuse
        digests = self.all_gather(torch.tensor(self.pending_digest, device=self.device)).reshape(-1)
        if (digests != digests[0]).any():
            raise RuntimeError(
                f"pseudo-labelling ranks disagree on the pending samples ({digests.tolist()}): another "
                f"job wrote into the cache while this one started; rerun it"
            )

    def predict_step(self, batch: dict, batch_idx: int) -> list[dict]:
        images = batch["images"]  # (S, Ncam, 3, H, W) on the device
        out = []
        for rois, token, (height, width) in zip(
            self.detector.detect_images(images), batch["token"], batch["image_size"]
        ):
            scale = torch.tensor([width, height, width, height], dtype=torch.float32)
            rois = {k: v.cpu() for k, v in rois.items()}
            rois["boxes"] = rois["boxes"].float() / scale  # normalised: serves any training resolution
            out.append({"token": token, "image_size": (height, width), "num_cams": images.shape[1], **rois})
        return out
