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
import torch.nn.functional as F

from service.pattern.representation import EDGE_MASK, MAX_EDGES, NUM_FEATURES, NUM_SLOTS


@dataclass
class AutoEncoderConfig:
    """Sizes of the auto-encoder; `latent_tokens x latent_dim` is the latent shape."""

    width: int = 256
    depth: int = 3  # transformer blocks in the encoder, and in the decoder unless `decoder_depth` says otherwise
    # > 0: the decoder's own block count. Session 30 found the depth-3 decoder short of its own training patterns
    # (Panel L2 0.67 cm there even with 50 search steps), so a decoder may be grown past the encoder it reads.
    decoder_depth: int = 0
    # Residual MLP blocks in the decoder's output head, between its two layers (`HeadBlock`). The head maps each
    # 256-wide panel token to the panel's 37 x 29 edge values through one 512-wide hidden layer; session 31 grew it
    # by two blocks (capacity per panel, where six transformer blocks add it across panels) and gained as little.
    head_depth: int = 0
    heads: int = 4
    edge_hidden: int = 512
    groups: int = 8  # latent vectors per slot
    # > 0: a latent grown by `grow_latent`; each slot's first `base_groups` groups are those it started with (the base
    # codes, which `freeze_base_codes` keeps as they were), the rest were added.
    base_groups: int = 0
    latent_dim: int = 6
    levels: int = 2  # n of the FSQ: 2n + 1 values per latent dimension

    @property
    def latent_tokens(self) -> int:
        return NUM_SLOTS * self.groups

    @property
    def decoder_blocks(self) -> int:
        return self.decoder_depth or self.depth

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


class SelfAttention(nn.Module):
    """Multi-head self-attention over a fixed number of tokens, with nn.MultiheadAttention's parameters (its
    checkpoints load as they are). Reshapes use the constant sizes, so the ONNX graph holds no shape
    arithmetic: nn.MultiheadAttention's export spent 374 of the decoder's 520 nodes on it and 11% of its int8 time."""

    def __init__(self, width: int, heads: int, tokens: int):
        super().__init__()
        self.width, self.heads, self.tokens = width, heads, tokens
        self.in_proj_weight = nn.Parameter(torch.empty(3 * width, width))
        self.in_proj_bias = nn.Parameter(torch.zeros(3 * width))
        self.out_proj = nn.Linear(width, width)
        nn.init.xavier_uniform_(self.in_proj_weight)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        s, d, h = self.tokens, self.width, self.heads
        qkv = F.linear(x, self.in_proj_weight, self.in_proj_bias)  # (B, S, 3D)
        q, k, v = qkv.reshape(-1, s, 3, h, d // h).permute(2, 0, 3, 1, 4).unbind(0)  # (B, h, S, D/h) each
        out = F.scaled_dot_product_attention(q, k, v, scale=(d // h) ** -0.5)  # (B, h, S, D/h)
        return self.out_proj(out.transpose(1, 2).reshape(-1, s, d))  # (B, S, D)


class Block(nn.Module):
    """Pre-norm transformer block over the panel tokens."""

    def __init__(self, width: int, heads: int):
        super().__init__()
        self.norm1 = nn.LayerNorm(width)
        self.attn = SelfAttention(width, heads, NUM_SLOTS)
        self.norm2 = nn.LayerNorm(width)
        self.mlp = nn.Sequential(nn.Linear(width, 4 * width), nn.GELU(), nn.Linear(4 * width, width))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = x + self.attn(self.norm1(x))  # (B, S, D)
        return x + self.mlp(self.norm2(x))  # (B, S, D)


class HeadBlock(nn.Module):
    """Pre-norm residual MLP over a panel's hidden edge features: (B, 39, H) -> (B, 39, H), H = edge_hidden."""

    def __init__(self, hidden: int):
        super().__init__()
        self.norm = nn.LayerNorm(hidden)
        self.fc1 = nn.Linear(hidden, 2 * hidden)
        self.fc2 = nn.Linear(2 * hidden, hidden)

    def forward(self, h: torch.Tensor) -> torch.Tensor:
        return h + self.fc2(F.gelu(self.fc1(self.norm(h))))  # (B, 39, H)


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
        x = features.reshape(-1, NUM_SLOTS, MAX_EDGES * NUM_FEATURES)  # (B, 39, 1073)
        x = self.panel_embed(x) + self.slot_embed  # (B, 39, D)
        for block in self.blocks:
            x = block(x)  # (B, 39, D)
        z = self.to_latent(self.norm(x))  # (B, 39, G * d)
        return z.reshape(-1, NUM_SLOTS * self.cfg.groups, self.cfg.latent_dim)  # (B, 39 G, d)


class Decoder(nn.Module):
    """Quantized latent -> panel tokens -> transformer -> edge rows (continuous values and flag logits)."""

    def __init__(self, cfg: AutoEncoderConfig):
        super().__init__()
        self.cfg = cfg
        self.from_latent = nn.Linear(cfg.groups * cfg.latent_dim, cfg.width)
        self.slot_embed = nn.Parameter(torch.zeros(1, NUM_SLOTS, cfg.width))
        self.blocks = nn.ModuleList([Block(cfg.width, cfg.heads) for _ in range(cfg.decoder_blocks)])
        self.norm = nn.LayerNorm(cfg.width)
        # Head blocks sit inside the Sequential, between its layers: parameters are listed in the order they run,
        # which `load_onnx_weights` relies on, and a head without blocks keeps the names of 1.x's files.
        self.to_edges = nn.Sequential(
            nn.Linear(cfg.width, cfg.edge_hidden), nn.GELU(),
            *[HeadBlock(cfg.edge_hidden) for _ in range(cfg.head_depth)],
            nn.Linear(cfg.edge_hidden, MAX_EDGES * NUM_FEATURES),
        )

    def forward(self, latent: torch.Tensor) -> torch.Tensor:
        x = latent.reshape(-1, NUM_SLOTS, self.cfg.groups * self.cfg.latent_dim)  # (B, 39, G * d)
        x = self.from_latent(x) + self.slot_embed  # (B, 39, D)
        for block in self.blocks:
            x = block(x)  # (B, 39, D)
        out = self.to_edges(self.norm(x))  # (B, 39, 1073)
        return out.reshape(-1, NUM_SLOTS * MAX_EDGES, NUM_FEATURES)  # (B, 1443, 29)


def zero_residual_outputs(*layers: nn.Linear) -> None:
    """Zero the last layers of residual branches, so that a new block starts as the identity."""
    for layer in layers:
        nn.init.zeros_(layer.weight)
        nn.init.zeros_(layer.bias)


def identity_block(width: int, heads: int) -> Block:
    """A block whose residual branches start at zero (their output projections zeroed): the identity until trained."""
    block = Block(width, heads)
    zero_residual_outputs(block.attn.out_proj, block.mlp[-1])
    return block


def identity_head_block(hidden: int) -> HeadBlock:
    """A head block whose residual branch starts at zero: the identity until trained."""
    block = HeadBlock(hidden)
    zero_residual_outputs(block.fc2)
    return block


def grow_decoder(model: "PatternAutoEncoder", depth: int = 0, head_depth: int = 0) -> None:
    """Append identity blocks to the decoder until it has `depth` transformer blocks and `head_depth` head blocks
    (0: leave that part as it is): the grown decoder decodes every code exactly as before, and training starts from
    there. The encoder, and so every code, is untouched."""
    cfg = model.cfg
    if depth and depth < cfg.decoder_blocks:
        raise ValueError(f"a decoder of {cfg.decoder_blocks} blocks cannot grow to {depth}")
    if head_depth and head_depth < cfg.head_depth:
        raise ValueError(f"a head of {cfg.head_depth} blocks cannot grow to {head_depth}")
    for _ in range(max(0, depth - cfg.decoder_blocks)):
        model.decoder.blocks.append(identity_block(cfg.width, cfg.heads))
    if depth:
        cfg.decoder_depth = depth
    if head_depth > cfg.head_depth:
        layers = list(model.decoder.to_edges)
        added = [identity_head_block(cfg.edge_hidden) for _ in range(head_depth - cfg.head_depth)]
        model.decoder.to_edges = nn.Sequential(*layers[:-1], *added, layers[-1])  # new blocks before the last layer
        cfg.head_depth = head_depth


def grow_latent(model: "PatternAutoEncoder", groups: int) -> None:
    """Give every slot `groups` latent vectors instead of `cfg.groups`; the old ones become the base codes
    (`base_groups`). Session 31 found the codes, not the decoder, limiting Panel L2: 48 values of 5 levels a slot.
    The new groups follow the old ones in each slot's block of the latent. The decoder reads them through zero
    weights, so it decodes every pattern exactly as before; the encoder writes them through fresh weights (not zero:
    codes that all round to 0 would give the decoder's new weights no gradient)."""
    cfg = model.cfg
    if groups <= cfg.groups:
        raise ValueError(f"a latent of {cfg.groups} groups a slot cannot grow to {groups}")
    old, new = cfg.groups * cfg.latent_dim, groups * cfg.latent_dim
    to_latent, from_latent = model.encoder.to_latent, model.decoder.from_latent
    grown_to = nn.Linear(cfg.width, new)
    nn.init.xavier_uniform_(grown_to.weight)
    nn.init.zeros_(grown_to.bias)
    grown_from = nn.Linear(new, cfg.width)
    nn.init.zeros_(grown_from.weight)
    with torch.no_grad():
        grown_to.weight[:old] = to_latent.weight  # (G'd, D): the old codes' rows first
        grown_to.bias[:old] = to_latent.bias
        grown_from.weight[:, :old] = from_latent.weight  # (D, G'd): the new codes' columns zero
        grown_from.bias.copy_(from_latent.bias)
    model.encoder.to_latent, model.decoder.from_latent = grown_to, grown_from
    cfg.base_groups = cfg.base_groups or cfg.groups
    cfg.groups = groups


def filled_slot_tokens(features: torch.Tensor, groups: int) -> torch.Tensor:
    """Standardized (or raw) patterns (B, 1443, 29) -> (B, 39 G) bool: the latent tokens of the slots a panel fills (a
    slot's G tokens are consecutive; the edge mask standardizes to +-1, so > 0 reads it either way)."""
    filled = (features[..., EDGE_MASK] > 0).reshape(len(features), NUM_SLOTS, -1).any(-1)  # (B, 39)
    return filled.repeat_interleave(groups, dim=1)  # (B, 39 G)


def extra_group_mask(cfg: AutoEncoderConfig) -> torch.Tensor:
    """(39 G, 1) float: 1 on the latent's tokens past each slot's base groups, 0 on the base codes."""
    extra = torch.zeros(NUM_SLOTS, cfg.groups, 1)
    extra[:, cfg.base_groups or cfg.groups:] = 1.0
    return extra.reshape(NUM_SLOTS * cfg.groups, 1)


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

    def forward(self, features: torch.Tensor, extra_kept: torch.Tensor | None = None,
                code_moves: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """`extra_kept` (B,) float, for a grown latent: 0 zeroes that pattern's extra groups (past its base codes)
        before decoding, 1 keeps them; None keeps all. `code_moves` (B, 39 G, d): signed levels by which the codes are
        moved before decoding (`move_codes`), so that the decoder learns the codes a denoiser draws, which miss the
        encoder's by a level or more; the returned codes are the encoder's."""
        z_hat = self.quantize(self.encoder(features))  # (B, 39 G, d)
        if extra_kept is not None:
            extra = extra_group_mask(self.cfg)  # (39 G, 1)
            z_hat = z_hat * (1.0 - extra * (1.0 - extra_kept[:, None, None]))  # (B, 39 G, d)
        decoded_codes = z_hat if code_moves is None else move_codes(z_hat, self.cfg.levels, code_moves)
        return self.decoder(decoded_codes), z_hat  # (B, 1443, 29), (B, 39 G, d)


def move_codes(z_hat: torch.Tensor, levels: int, moves: torch.Tensor) -> torch.Tensor:
    """Codes (B, T, d) on the grid {-1, ..., 1} moved by `moves` (B, T, d) signed whole levels, staying on the grid: a
    move past a bound goes the other way instead (then stops at the bound). The gradient passes straight through to
    z_hat, as FSQ's rounding does."""
    level = torch.round(z_hat.detach() * levels)  # (B, T, d) in -n..n
    moved = level + moves
    moved = torch.where(moved.abs() > levels, level - moves, moved).clamp(-levels, levels)  # (B, T, d)
    return z_hat + (moved / levels - z_hat).detach()


#################################################################################
#                                  Sizes                                        #
#################################################################################


def AE_S() -> AutoEncoderConfig:
    return AutoEncoderConfig(width=256, depth=3, heads=4, edge_hidden=512, groups=8, latent_dim=6)


def AE_Tiny() -> AutoEncoderConfig:
    """For tests of the training code only."""
    return AutoEncoderConfig(width=32, depth=1, heads=2, edge_hidden=32, groups=2, latent_dim=6)


CONFIGS = {"AE-S": AE_S, "AE-Tiny": AE_Tiny}
