"""The latent diffusion transformer (PixArt-alpha style DiT) over the auto-encoder's latent.

The auto-encoder's latent (39 G, d) is 39 panel slots x G groups x d values (1.x: 312 x 6, G = 8); the DiT's
tokens are the 39 slots, each the S = G d values of its slot (`slot_values`, 48 for 1.x), so attention runs over
panels (a cheap sequence: the sampler must run in well under a second on two CPU cores).

    x (B, 39, S) noisy latent, t (B,) timestep, text (B, L, 384) token features + mask (B, L)
    [step 2] sketch (B, 2, 128, 128) front/back, sketch_present (B,), body (B, 26) normalized measurements
    -> v (B, 39, S)

Step 1 (text): adaLN-single timestep modulation, self-attention over slots, cross-attention to the text tokens.
Step 2 (sketch + body): embedders and a light fusion transformer make F_bs (B, 39, D), which is normalized to
the mean and spread of the latent features F_z after block 0 and added as a residual (the paper's eq. 4).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import torch
import torch.nn as nn
import torch.nn.functional as F

from service.conditions.sketch import SKETCH_SIZE
from service.pattern.representation import NUM_SLOTS

TEXT_WIDTH = 384
BODY_VALUES = 26
SKETCH_VIEWS = 2
FUSION_SHAPE = ("fusion_depth", "sketch_channels", "sketch_blocks")  # the DiTConfig fields that shape the fusion


@dataclass
class DiTConfig:
    width: int = 256
    depth: int = 6
    heads: int = 4
    mlp_ratio: float = 4.0
    fusion_depth: int = 2  # the light transformer that fuses sketch and body tokens
    sketch_channels: int = 32
    # 3x3 residual conv blocks after each of the sketch CNN's first two stages. Without them (0, generators up to
    # 1.7.0) the CNN is three patchifying convolutions: a line's neighbours are seen only through the fusion's attention.
    sketch_blocks: int = 0
    with_conditions: bool = False  # step 2 modules present
    slot_values: int = 48  # values per slot token: the auto-encoder's groups x latent_dim (1.x: 8 x 6)
    # A zero-initialised linear layer between eq. 4's normalization and the addition, so that step 2 starts
    # from step 1's function and grows the residual where it helps. Without it (generators 1.3.0-1.5.0), the
    # residual is as large as F_z from the first step on, and training made it the same for every sketch and
    # body: the sketch lowered validation v-MSE by 0.0002 of 0.0607 (session 19, docs/results.md).
    residual_projection: bool = False

    def to_dict(self) -> dict:
        return asdict(self)


def DiT_S() -> DiTConfig:
    return DiTConfig(width=256, depth=6, heads=4)


def DiT_Tiny() -> DiTConfig:
    return DiTConfig(width=32, depth=2, heads=2, fusion_depth=1, sketch_channels=4)


CONFIGS = {"DiT-S": DiT_S, "DiT-Tiny": DiT_Tiny}


# ----------------------------------------------------------------------------------------------------------
# Embedders
# ----------------------------------------------------------------------------------------------------------

def timestep_embedding(t: torch.Tensor, dim: int, max_period: float = 10000.0) -> torch.Tensor:
    """Sinusoidal features of (B,) timesteps -> (B, dim)."""
    half = dim // 2
    freqs = torch.exp(-math.log(max_period) * torch.arange(half, dtype=torch.float32, device=t.device) / half)
    args = t.float()[:, None] * freqs[None]  # (B, half)
    return torch.cat([torch.cos(args), torch.sin(args)], dim=-1)  # (B, dim)


class TimestepEmbedder(nn.Module):
    """Timestep -> (B, D) through sinusoidal features and an MLP."""

    def __init__(self, width: int, frequency_dim: int = 256):
        super().__init__()
        self.frequency_dim = frequency_dim
        self.mlp = nn.Sequential(nn.Linear(frequency_dim, width), nn.SiLU(), nn.Linear(width, width))

    def forward(self, t: torch.Tensor) -> torch.Tensor:
        return self.mlp(timestep_embedding(t, self.frequency_dim))  # (B, D)


class ConvBlock(nn.Module):
    """A residual block of two 3x3 convolutions at one resolution of the sketch CNN: (N, C, H, W) -> (N, C, H, W)."""

    def __init__(self, channels: int):
        super().__init__()
        self.conv1 = nn.Conv2d(channels, channels, 3, padding=1)
        self.conv2 = nn.Conv2d(channels, channels, 3, padding=1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x + self.conv2(F.gelu(self.conv1(x)))  # (N, C, H, W)


class SketchEmbedder(nn.Module):
    """Front and back sketches (B, 2, S, S) -> tokens (B, 2 * (S/16)^2, D): a small strided CNN per view."""

    def __init__(self, width: int, channels: int, blocks: int = 0):
        super().__init__()
        c = channels
        self.cnn = nn.Sequential(
            nn.Conv2d(1, c, 4, stride=4), nn.GELU(),  # (S/4)
            *(ConvBlock(c) for _ in range(blocks)),  # (S/4)
            nn.Conv2d(c, 2 * c, 2, stride=2), nn.GELU(),  # (S/8)
            *(ConvBlock(2 * c) for _ in range(blocks)),  # (S/8)
            nn.Conv2d(2 * c, width, 2, stride=2),  # (S/16)
        )
        tokens = (SKETCH_SIZE // 16) ** 2
        self.pos = nn.Parameter(torch.zeros(1, SKETCH_VIEWS, tokens, width))

    def forward(self, sketch: torch.Tensor) -> torch.Tensor:
        b, v, s, _ = sketch.shape
        x = self.cnn(sketch.reshape(b * v, 1, s, s))  # (B*2, D, S/16, S/16)
        x = x.flatten(2).transpose(1, 2).reshape(b, v, -1, x.shape[1])  # (B, 2, n, D)
        return (x + self.pos).reshape(b, -1, x.shape[-1])  # (B, 2n, D)


# ----------------------------------------------------------------------------------------------------------
# Blocks
# ----------------------------------------------------------------------------------------------------------

class Attention(nn.Module):
    """Multi-head attention; queries from x, keys and values from `context` (self-attention without it)."""

    def __init__(self, width: int, heads: int, context_width: int | None = None):
        super().__init__()
        self.heads = heads
        self.q = nn.Linear(width, width)
        self.kv = nn.Linear(context_width or width, 2 * width)
        self.proj = nn.Linear(width, width)  # the output layer step 2 fine-tunes

    def forward(self, x: torch.Tensor, context: torch.Tensor | None = None, mask: torch.Tensor | None = None) -> torch.Tensor:
        b, n, d = x.shape
        context = x if context is None else context
        h = self.heads
        q = self.q(x).reshape(b, n, h, d // h).transpose(1, 2)  # (B, h, N, d/h)
        k, v = self.kv(context).reshape(b, context.shape[1], 2, h, d // h).permute(2, 0, 3, 1, 4).unbind(0)  # (B, h, L, d/h) each
        bias = None if mask is None else mask[:, None, None, :]  # (B, 1, 1, L) True = attend
        out = F.scaled_dot_product_attention(q, k, v, attn_mask=bias)  # (B, h, N, d/h)
        return self.proj(out.transpose(1, 2).reshape(b, n, d))  # (B, N, D)


def modulate(x: torch.Tensor, shift: torch.Tensor, scale: torch.Tensor) -> torch.Tensor:
    return x * (1 + scale) + shift


class DiTBlock(nn.Module):
    """adaLN-single block: modulated self-attention and MLP, plain cross-attention to the text in between."""

    def __init__(self, cfg: DiTConfig):
        super().__init__()
        d = cfg.width
        self.norm1 = nn.LayerNorm(d, elementwise_affine=False, eps=1e-6)
        self.attn = Attention(d, cfg.heads)
        self.norm_cross = nn.LayerNorm(d, eps=1e-6)
        self.cross_attn = Attention(d, cfg.heads, context_width=d)
        self.norm2 = nn.LayerNorm(d, elementwise_affine=False, eps=1e-6)
        hidden = int(d * cfg.mlp_ratio)
        self.mlp = nn.Sequential(nn.Linear(d, hidden), nn.GELU(approximate="tanh"), nn.Linear(hidden, d))
        # PixArt's per-block table added to the shared timestep modulation.
        self.scale_shift_table = nn.Parameter(torch.randn(6, d) / d**0.5)

    def forward(self, x: torch.Tensor, t_mod: torch.Tensor, text: torch.Tensor, text_mask: torch.Tensor) -> torch.Tensor:
        shift_msa, scale_msa, gate_msa, shift_mlp, scale_mlp, gate_mlp = (
            self.scale_shift_table[None] + t_mod.reshape(x.shape[0], 6, -1)
        ).chunk(6, dim=1)  # each (B, 1, D)
        x = x + gate_msa * self.attn(modulate(self.norm1(x), shift_msa, scale_msa))  # (B, 39, D)
        x = x + self.cross_attn(self.norm_cross(x), text, text_mask)  # (B, 39, D)
        x = x + gate_mlp * self.mlp(modulate(self.norm2(x), shift_mlp, scale_mlp))  # (B, 39, D)
        return x


class FusionBlock(nn.Module):
    """A pre-norm transformer block (self-attention and MLP) of the light sketch-body fusion transformer."""

    def __init__(self, width: int, heads: int):
        super().__init__()
        self.norm1 = nn.LayerNorm(width)
        self.attn = Attention(width, heads)
        self.norm2 = nn.LayerNorm(width)
        self.mlp = nn.Sequential(nn.Linear(width, 2 * width), nn.GELU(), nn.Linear(2 * width, width))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = x + self.attn(self.norm1(x))
        return x + self.mlp(self.norm2(x))


class SketchBodyFusion(nn.Module):
    """Sketch tokens and a body token, fused by self-attention, read out by 39 slot queries -> F_bs (B, 39, D)."""

    def __init__(self, cfg: DiTConfig):
        super().__init__()
        d = cfg.width
        self.sketch = SketchEmbedder(d, cfg.sketch_channels, cfg.sketch_blocks)
        self.null_sketch = nn.Parameter(torch.zeros(1, 1, d))  # stands for every sketch token when none is given
        self.body = nn.Sequential(nn.Linear(BODY_VALUES, d), nn.SiLU(), nn.Linear(d, d))
        self.blocks = nn.ModuleList(FusionBlock(d, cfg.heads) for _ in range(cfg.fusion_depth))
        self.queries = nn.Parameter(torch.randn(1, NUM_SLOTS, d) * 0.02)
        self.readout = Attention(d, cfg.heads)
        self.residual = nn.Linear(d, d) if cfg.residual_projection else None  # zero-initialised by PatternDiT

    def forward(self, sketch: torch.Tensor, sketch_present: torch.Tensor, body: torch.Tensor) -> torch.Tensor:
        tokens = self.sketch(sketch)  # (B, 2n, D)
        present = sketch_present.reshape(-1, 1, 1).to(tokens.dtype)  # (B, 1, 1)
        tokens = present * tokens + (1 - present) * self.null_sketch  # (B, 2n, D)
        x = torch.cat([tokens, self.body(body)[:, None]], dim=1)  # (B, 2n + 1, D)
        for block in self.blocks:
            x = block(x)
        queries = self.queries.expand(x.shape[0], -1, -1)  # (B, 39, D)
        return self.readout(queries, context=x)  # (B, 39, D)


def normalized_residual(f_bs: torch.Tensor, f_z: torch.Tensor, projection: nn.Module | None = None, eps: float = 1e-6) -> torch.Tensor:
    """The paper's eq. 4: F_bs moved to the mean and spread of F_z, added to F_z. Statistics per sample.
    `projection` (DiTConfig.residual_projection) maps the normalized F_bs before it is added.

    (The paper prints (F_bs - mu_bs) * sigma_bs / (sigma_z + eps); we read it as the normalization its text
    describes: (F_bs - mu_bs) / (sigma_bs + eps) * sigma_z + mu_z.)
    """
    mu_bs, sigma_bs = f_bs.mean(dim=(1, 2), keepdim=True), f_bs.std(dim=(1, 2), keepdim=True)  # (B, 1, 1)
    mu_z, sigma_z = f_z.mean(dim=(1, 2), keepdim=True), f_z.std(dim=(1, 2), keepdim=True)  # (B, 1, 1)
    residual = (f_bs - mu_bs) / (sigma_bs + eps) * sigma_z + mu_z  # (B, 39, D)
    if projection is not None:
        residual = projection(residual)  # (B, 39, D)
    return residual + f_z  # (B, 39, D)


# ----------------------------------------------------------------------------------------------------------
# The model
# ----------------------------------------------------------------------------------------------------------

class PatternDiT(nn.Module):
    """v-prediction denoiser over the 39 slot tokens of the pattern latent."""

    def __init__(self, cfg: DiTConfig):
        super().__init__()
        self.cfg = cfg
        d = cfg.width
        self.x_embedder = nn.Linear(cfg.slot_values, d)
        self.pos_embed = nn.Parameter(torch.zeros(1, NUM_SLOTS, d))
        self.t_embedder = TimestepEmbedder(d)
        self.t_block = nn.Sequential(nn.SiLU(), nn.Linear(d, 6 * d))  # adaLN-single: one modulation for all blocks
        self.y_embedder = nn.Sequential(nn.Linear(TEXT_WIDTH, d), nn.GELU(approximate="tanh"), nn.Linear(d, d))
        self.blocks = nn.ModuleList(DiTBlock(cfg) for _ in range(cfg.depth))
        self.final_norm = nn.LayerNorm(d, elementwise_affine=False, eps=1e-6)
        self.final_table = nn.Parameter(torch.randn(2, d) / d**0.5)
        self.final = nn.Linear(d, cfg.slot_values)
        self.fusion = SketchBodyFusion(cfg) if cfg.with_conditions else None
        self.initialize_weights()

    def initialize_weights(self) -> None:
        def basic(module):
            if isinstance(module, nn.Linear):
                nn.init.xavier_uniform_(module.weight)
                if module.bias is not None:
                    nn.init.zeros_(module.bias)

        self.apply(basic)
        nn.init.normal_(self.pos_embed, std=0.02)
        nn.init.normal_(self.t_embedder.mlp[0].weight, std=0.02)
        nn.init.normal_(self.t_embedder.mlp[2].weight, std=0.02)
        # Zero-initialised modulation and output (DiT): every block starts as the identity, the output at 0.
        nn.init.zeros_(self.t_block[1].weight)
        nn.init.zeros_(self.t_block[1].bias)
        nn.init.zeros_(self.final.weight)
        nn.init.zeros_(self.final.bias)
        if self.fusion is not None:
            self._initialize_fusion()

    def _initialize_fusion(self) -> None:
        nn.init.normal_(self.fusion.queries, std=0.02)
        if self.fusion.residual is not None:  # step 2 starts as step 1: the residual is 0
            nn.init.zeros_(self.fusion.residual.weight)
            nn.init.zeros_(self.fusion.residual.bias)

    def add_conditions(self) -> None:
        """Step 2: add the sketch-body fusion to a text-trained model."""
        self.cfg.with_conditions = True
        self.fusion = SketchBodyFusion(self.cfg)
        self._initialize_fusion()

    def step2_parameters(self) -> list[nn.Parameter]:
        """What step 2 trains: the new modules and the output layers of self- and cross-attention in every block."""
        params = list(self.fusion.parameters())
        for block in self.blocks:
            params += list(block.attn.proj.parameters()) + list(block.cross_attn.proj.parameters())
        return params

    def forward(
        self,
        x: torch.Tensor,
        t: torch.Tensor,
        text: torch.Tensor,
        text_mask: torch.Tensor,
        sketch: torch.Tensor | None = None,
        sketch_present: torch.Tensor | None = None,
        body: torch.Tensor | None = None,
    ) -> torch.Tensor:
        h = self.x_embedder(x) + self.pos_embed  # (B, 39, D)
        t_emb = self.t_embedder(t)  # (B, D)
        t_mod = self.t_block(t_emb)  # (B, 6D)
        y = self.y_embedder(text)  # (B, L, D)
        for index, block in enumerate(self.blocks):
            h = block(h, t_mod, y, text_mask)  # (B, 39, D)
            if index == 0 and self.fusion is not None:
                h = normalized_residual(self.fusion(sketch, sketch_present, body), h, self.fusion.residual)  # (B, 39, D)
        shift, scale = (self.final_table[None] + t_emb[:, None]).chunk(2, dim=1)  # (B, 1, D) each
        return self.final(modulate(self.final_norm(h), shift, scale))  # (B, 39, S)


def count_flops(cfg: DiTConfig, text_tokens: int = 32) -> dict[str, int]:
    """Multiply-adds x 2 for one pattern (matmuls and attention; norms ignored), split as the export splits the
    graph: `context`, what depends on the conditions alone (once per request: the text projection, every block's
    cross-attention keys and values, the sketch-body fusion), and `step`, each denoiser call's."""
    d, n, L = cfg.width, NUM_SLOTS, text_tokens
    hidden = int(d * cfg.mlp_ratio)
    per_block = n * (3 * d * d + d * d)  # self-attention q, kv, proj
    per_block += 2 * n * n * d  # scores and weighted sum
    per_block += n * 2 * d * d + 2 * n * L * d  # cross-attention q+proj, attention over the text
    per_block += n * 2 * d * hidden  # MLP
    step = cfg.depth * per_block + n * cfg.slot_values * d * 2 + d * 6 * d
    context = L * (TEXT_WIDTH * d + d * d) + cfg.depth * L * 2 * d * d  # text projection, keys and values
    if cfg.with_conditions:
        tokens = SKETCH_VIEWS * (SKETCH_SIZE // 16) ** 2 + 1
        c = cfg.sketch_channels
        s = SKETCH_SIZE
        cnn = SKETCH_VIEWS * ((s // 4) ** 2 * 16 * c + (s // 8) ** 2 * 4 * c * 2 * c + (s // 16) ** 2 * 4 * 2 * c * d)
        cnn += SKETCH_VIEWS * cfg.sketch_blocks * 2 * 9 * ((s // 4) ** 2 * c * c + (s // 8) ** 2 * (2 * c) ** 2)  # two 3x3 convs a block
        fusion = cfg.fusion_depth * (tokens * (4 * d * d + 4 * d * d) + 2 * tokens * tokens * d)
        context += cnn + fusion + n * 4 * d * d + 2 * n * tokens * d
        if cfg.residual_projection:
            step += n * d * d  # it maps the normalized residual, whose statistics are F_z's: every step
    return {"context": 2 * context, "step": 2 * step}
