"""Making a model's decoded tensor into a pattern that can be sewn, or saying why it cannot be.

A decoder predicts every edge row independently, so its output is only approximately a pattern:
loops do not quite close, a panel's edges disagree slightly on its placement, an arc's radius can be
shorter than half its chord, a stitched edge can lack a partner. `repair_edge_features` fixes these
in the tensor (raw units), and `decode_and_validate` decodes the result and validates it; whatever
stays invalid is reported, never returned as if fine.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import curves
from . import representation as rep
from .spec import Specification
from .validation import Problem, validate_specification

MAX_STITCH_TAG_DISTANCE_CM = 6.0  # two stitched edges further apart than this are not one stitch


@dataclass
class DecodedPattern:
    """A decoded pattern with what the repair changed and the problems validation still finds."""

    specification: Specification | None
    problems: list[Problem] = field(default_factory=list)
    repairs: list[str] = field(default_factory=list)

    @property
    def valid(self) -> bool:
        return self.specification is not None and not self.problems


def binarize(edge_features: np.ndarray) -> np.ndarray:
    """Binary columns to exactly -1 / +1 by sign (a model's logits or approximate flags)."""
    out = np.array(edge_features, dtype=np.float64, copy=True)
    out[..., rep.BINARY_COLUMNS] = np.where(out[..., rep.BINARY_COLUMNS] > 0, 1.0, -1.0)
    return out


def repair_edge_features(edge_features: np.ndarray, repairs: list[str] | None = None) -> np.ndarray:
    """(R, 29) raw features with -1/+1 flags -> the same pattern with closed loops, one placement per panel,
    feasible arcs and mutually paired stitches."""
    repairs = repairs if repairs is not None else []
    max_edges = edge_features.shape[0] // rep.NUM_SLOTS
    f = np.array(edge_features, dtype=np.float64, copy=True).reshape(rep.NUM_SLOTS, max_edges, rep.NUM_FEATURES)
    for slot in range(rep.NUM_SLOTS):
        real = f[slot, :, rep.EDGE_MASK] > 0  # (E,)
        count = int(real.sum())
        if count == 0:
            continue
        if count < 3:
            f[slot] = rep.empty_edge_features(max_edges)[slot]
            repairs.append(f"slot {slot}: dropped a panel of {count} edges")
            continue
        if not real[:count].all():  # edges after a gap: keep them, in order, as one loop
            order = np.concatenate([np.nonzero(real)[0], np.nonzero(~real)[0]])
            f[slot] = f[slot, order]
            repairs.append(f"slot {slot}: closed gaps in the edge sequence")
        rows = f[slot, :count]  # (N, 29) view
        rows[:, rep.ROTATION] = rows[:, rep.ROTATION].mean(axis=0)
        rows[:, rep.TRANSLATION] = rows[:, rep.TRANSLATION].mean(axis=0)
        vectors = rows[:, rep.EDGE_VECTOR]
        gap = vectors.sum(axis=0)  # (2,) cm; 0 for a closed loop
        lengths = np.linalg.norm(vectors, axis=1)
        if np.linalg.norm(gap) > 0 and lengths.sum() > 0:
            # Spread the closing error over the edges in proportion to their length.
            rows[:, rep.EDGE_VECTOR] = vectors - gap[None, :] * (lengths / lengths.sum())[:, None]
        circle = rep.edge_type_masks(rows)[curves.CIRCLE]
        half_chord = np.linalg.norm(rows[:, rep.EDGE_VECTOR], axis=1) / 2
        too_short = circle & (rows[:, rep.CIRCLE_RADIUS] < half_chord * (1 + 1e-6))
        if too_short.any():
            rows[too_short, rep.CIRCLE_RADIUS] = half_chord[too_short] * (1 + 1e-6)
            repairs.append(f"slot {slot}: lengthened {int(too_short.sum())} arc radii to half their chord")
    f = f.reshape(-1, rep.NUM_FEATURES)
    _pair_stitches(f, repairs)
    return f


def _pair_stitches(f: np.ndarray, repairs: list[str]) -> None:
    """Pair stitched edges mutually by their tags; give each pair one tag and one reverse flag; free the rest."""
    stitched = np.nonzero((f[:, rep.EDGE_MASK] > 0) & (f[:, rep.STITCH_MASK] > 0))[0]
    f[f[:, rep.EDGE_MASK] < 0, rep.STITCH_MASK] = -1.0
    paired = np.zeros(len(f), dtype=bool)
    for i, j in rep.pair_stitched_edges(f[stitched, rep.STITCH_TAG]):
        a, b = stitched[i], stitched[j]
        if np.linalg.norm(f[a, rep.STITCH_TAG] - f[b, rep.STITCH_TAG]) > MAX_STITCH_TAG_DISTANCE_CM:
            continue
        tag = (f[a, rep.STITCH_TAG] + f[b, rep.STITCH_TAG]) / 2
        reverse = 1.0 if f[a, rep.STITCH_REVERSE] + f[b, rep.STITCH_REVERSE] > 0 else -1.0
        f[[a, b], rep.STITCH_TAG] = tag
        f[[a, b], rep.STITCH_REVERSE] = reverse
        paired[[a, b]] = True
    unpaired = [int(k) for k in stitched if not paired[k]]
    if unpaired:
        f[unpaired, rep.STITCH_MASK] = -1.0
        repairs.append(f"freed {len(unpaired)} stitched edges without a partner")
    free = f[:, rep.STITCH_MASK] < 0
    f[free, rep.STITCH_TAG] = 0.0
    f[free, rep.STITCH_REVERSE] = -1.0


def decode_and_validate(edge_features: np.ndarray) -> DecodedPattern:
    """Raw (R, 29) features of a model (flags as logits or signs) -> repaired, decoded and validated pattern."""
    repairs: list[str] = []
    repaired = repair_edge_features(binarize(edge_features), repairs)
    if not (repaired[:, rep.EDGE_MASK] > 0).any():
        return DecodedPattern(None, [Problem("pattern", "the decoder produced no panel")], repairs)
    try:
        spec = rep.decode_pattern(repaired)
    except ValueError as error:  # a panel where its bottom family has no slot
        return DecodedPattern(None, [Problem("pattern.panels", str(error))], repairs)
    return DecodedPattern(spec, validate_specification(spec), repairs)
