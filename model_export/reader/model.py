"""The sketch reader: five strided convolutions over the preprocessed sketch, one linear layer of all heads.

    sketch (B, V, 128, 128) -> conv stages -> (B, 192, 4, 4) -> flatten -> MLP -> logits (B, outputs)

The same network reads the garment's attributes (`outputs` = NUM_LOGITS, the heads' classes) or, as the slot
reader, which of the 39 panel slots the garment fills (`outputs` = NUM_SLOTS, one independent logit each).
V = `views` is 1 (the front drawing) or 2 (front and back as two channels, the back blank when none was given).

The flattened 4 x 4 map keeps where the ink is (a long skirt fills the square top to bottom, a top is wide),
which a global pooling would lose. About 47 M multiply-adds per drawing: well under a millisecond on a core.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn as nn

from service.conditions.sketch import SKETCH_SIZE
from service.inference.sketch_reader import HEAD_SIZES, NUM_LOGITS


@dataclass
class ReaderConfig:
    channels: tuple[int, ...] = (32, 64, 96, 128, 192)
    hidden: int = 256
    dropout: float = 0.2
    outputs: int = NUM_LOGITS
    views: int = 1  # input channels: the front drawing, or front and back


class SketchReader(nn.Module):
    def __init__(self, cfg: ReaderConfig | None = None):
        super().__init__()
        self.cfg = cfg = cfg or ReaderConfig()
        stages, c_in = [], cfg.views
        for k, c_out in enumerate(cfg.channels):
            kernel = 5 if k == 0 else 3
            stages += [nn.Conv2d(c_in, c_out, kernel, stride=2, padding=kernel // 2, bias=False), nn.BatchNorm2d(c_out), nn.GELU()]
            c_in = c_out
        self.features = nn.Sequential(*stages)
        side = SKETCH_SIZE // 2 ** len(cfg.channels)  # 4
        self.head = nn.Sequential(nn.Flatten(), nn.Dropout(cfg.dropout), nn.Linear(c_in * side * side, cfg.hidden), nn.GELU(),
                                  nn.Dropout(cfg.dropout), nn.Linear(cfg.hidden, cfg.outputs))

    def forward(self, sketch: torch.Tensor) -> torch.Tensor:
        """sketch (B, V, 128, 128), ink 1 -> logits (B, outputs): the heads' logits concatenated, or one per slot."""
        return self.head(self.features(sketch))  # (B, 192, 4, 4) -> (B, NUM_LOGITS)


class ReaderEnsemble(nn.Module):
    """Several readers as one: the mean of their log-probabilities, head by head (the readings of a reader vary
    between training seeds on drawings unlike its training data; their average varies less)."""

    def __init__(self, readers: list[SketchReader]):
        super().__init__()
        self.readers = nn.ModuleList(readers)

    def forward(self, sketch: torch.Tensor) -> torch.Tensor:
        """sketch (B, 1, 128, 128) -> (B, NUM_LOGITS) of mean per-head log-probabilities."""
        members = torch.stack([torch.cat([part.log_softmax(-1) for part in r(sketch).split(HEAD_SIZES, dim=-1)], dim=-1)
                               for r in self.readers])  # (K, B, NUM_LOGITS)
        return members.mean(0)
