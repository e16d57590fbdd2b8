"""The pattern auto-encoder (one file, the whole model), DiT-style.

Input: the standardized pattern tensor (B, 39 * 37, 29). Each slot's 37 edge rows are flattened and
embedded into one panel token; a transformer mixes the 39 panel tokens; each token is projected to
`groups` latent vectors of `latent_dim` values, bounded and quantized by FSQ:
    z_hat = round(n * tanh(z)) / n      (n = 2: values in {-1, -0.5, 0, 0.5, 1}, straight-through gradient)
The latent is (B, 39 * groups, latent_dim). The decoder mirrors the encoder and predicts, per edge, the 19
standardized continuous values and 10 logits for the binary flags.
Panel tokens (not edge tokens) keep a forward pass near 0.2 GFLOP, which a 2-core CPU trains in hours.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import torch
import torch.nn as nn

NUM_SLOTS, MAX_EDGES, NUM_FEATURES = 39, 37, 29


@dataclass
class AutoEncoderConfig:
    """Sizes of the auto-encoder; `latent_tokens x latent_dim` is the latent shape."""

    width: int = 256
    depth: int = 3  # transformer blocks in the encoder, and again in the decoder
    heads: int = 4
    edge_hidden: int = 512
    groups: int = 8  # latent vectors per slot
    latent_dim: int = 6
    levels: int = 2  # n of the FSQ: 2n + 1 values per latent dimension

    @property
    def latent_tokens(self) -> int:
        return NUM_SLOTS * self.groups

    def to_dict(self) -> dict:
        return asdict(self)


def fsq(z: torch.Tensor, levels: int) -> torch.Tensor:
    """Bound and quantize: round(n * tanh(z)) / n with a straight-through gradient."""
    bounded = torch.tanh(z)
    quantized = torch.round(bounded * levels) / levels
    return bounded + (quantized - bounded).detach()


#################################################################################
#                                  Blocks                                       #
#################################################################################


class Block(nn.Module):
    """Pre-norm transformer block over the panel tokens."""

    def __init__(self, width: int, heads: int):
        super().__init__()
        self.norm1 = nn.LayerNorm(width)
        self.attn = nn.MultiheadAttention(width, heads, batch_first=True)
        self.norm2 = nn.LayerNorm(width)
        self.mlp = nn.Sequential(nn.Linear(width, 4 * width), nn.GELU(), nn.Linear(4 * width, width))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        h = self.norm1(x)  # (B, S, D)
        x = x + self.attn(h, h, h, need_weights=False)[0]  # (B, S, D)
        return x + self.mlp(self.norm2(x))  # (B, S, D)


class Encoder(nn.Module):
    """Edge rows of each slot -> panel tokens -> transformer -> pre-quantization latent."""

    def __init__(self, cfg: AutoEncoderConfig):
        super().__init__()
        self.cfg = cfg
        self.panel_embed = nn.Sequential(
            nn.Linear(MAX_EDGES * NUM_FEATURES, cfg.edge_hidden), nn.GELU(), nn.Linear(cfg.edge_hidden, cfg.width)
        )
        self.slot_embed = nn.Parameter(torch.zeros(1, NUM_SLOTS, cfg.width))
        self.blocks = nn.ModuleList([Block(cfg.width, cfg.heads) for _ in range(cfg.depth)])
        self.norm = nn.LayerNorm(cfg.width)
        self.to_latent = nn.Linear(cfg.width, cfg.groups * cfg.latent_dim)

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        b = features.shape[0]
        x = features.reshape(b, NUM_SLOTS, MAX_EDGES * NUM_FEATURES)  # (B, 39, 1073)
        x = self.panel_embed(x) + self.slot_embed  # (B, 39, D)
        for block in self.blocks:
            x = block(x)  # (B, 39, D)
        z = self.to_latent(self.norm(x))  # (B, 39, G * d)
        return z.reshape(b, NUM_SLOTS * self.cfg.groups, self.cfg.latent_dim)  # (B, 39 G, d)


class Decoder(nn.Module):
    """Quantized latent -> panel tokens -> transformer -> edge rows (continuous values and flag logits)."""

    def __init__(self, cfg: AutoEncoderConfig):
        super().__init__()
        self.cfg = cfg
        self.from_latent = nn.Linear(cfg.groups * cfg.latent_dim, cfg.width)
        self.slot_embed = nn.Parameter(torch.zeros(1, NUM_SLOTS, cfg.width))
        self.blocks = nn.ModuleList([Block(cfg.width, cfg.heads) for _ in range(cfg.depth)])
        self.norm = nn.LayerNorm(cfg.width)
        self.to_edges = nn.Sequential(
            nn.Linear(cfg.width, cfg.edge_hidden), nn.GELU(), nn.Linear(cfg.edge_hidden, MAX_EDGES * NUM_FEATURES)
        )

    def forward(self, latent: torch.Tensor) -> torch.Tensor:
        b = latent.shape[0]
        x = latent.reshape(b, NUM_SLOTS, self.cfg.groups * self.cfg.latent_dim)  # (B, 39, G * d)
        x = self.from_latent(x) + self.slot_embed  # (B, 39, D)
        for block in self.blocks:
            x = block(x)  # (B, 39, D)
        out = self.to_edges(self.norm(x))  # (B, 39, 1073)
        return out.reshape(b, NUM_SLOTS * MAX_EDGES, NUM_FEATURES)  # (B, 1443, 29)


class PatternAutoEncoder(nn.Module):
    """Encoder, FSQ and decoder."""

    def __init__(self, cfg: AutoEncoderConfig):
        super().__init__()
        self.cfg = cfg
        self.encoder = Encoder(cfg)
        self.decoder = Decoder(cfg)
        self.initialize_weights()

    def initialize_weights(self):
        for module in self.modules():
            if isinstance(module, nn.Linear):
                nn.init.xavier_uniform_(module.weight)
                nn.init.zeros_(module.bias)
        nn.init.normal_(self.encoder.slot_embed, std=0.02)
        nn.init.normal_(self.decoder.slot_embed, std=0.02)
        # A small last layer: the decoder starts near the all-zero (mean) pattern instead of large noise.
        nn.init.normal_(self.decoder.to_edges[-1].weight, std=1e-3)

    def quantize(self, z: torch.Tensor) -> torch.Tensor:
        return fsq(z, self.cfg.levels)

    def forward(self, features: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        z_hat = self.quantize(self.encoder(features))  # (B, 39 G, d)
        return self.decoder(z_hat), z_hat  # (B, 1443, 29), (B, 39 G, d)


#################################################################################
#                                  Sizes                                        #
#################################################################################


def AE_S() -> AutoEncoderConfig:
    return AutoEncoderConfig(width=256, depth=3, heads=4, edge_hidden=512, groups=8, latent_dim=6)


def AE_Tiny() -> AutoEncoderConfig:
    """For tests of the training code only."""
    return AutoEncoderConfig(width=32, depth=1, heads=2, edge_hidden=32, groups=2, latent_dim=6)


CONFIGS = {"AE-S": AE_S, "AE-Tiny": AE_Tiny}
