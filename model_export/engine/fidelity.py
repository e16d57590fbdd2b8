"""How closely the engine reproduces real GarmentCodeData samples from their own design and body files.

Per garment type: how many samples the engine builds (the rest: no program yet, or rejected), how many come
out with the same panel names and the same edge count per panel, Panel L2 (cm, `service.pattern.metrics`) on
matched panels, Stitch Acc, and the largest curvature difference on matched edges.
"""

from __future__ import annotations

import json
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

from service.pattern.metrics import ReconstructionScores
from service.pattern.spec import parse_specification

from ..data import load_yaml, read_design_values
from .component import ImpossibleDesign, UnsupportedDesign
from .garment import build_pattern
from .sample import design_kind


@dataclass
class KindFidelity:
    samples: int = 0
    unsupported: int = 0
    rejected: int = 0
    same_topology: int = 0
    scores: ReconstructionScores = field(default_factory=ReconstructionScores)
    seconds: float = 0.0

    def row(self) -> dict:
        built = self.samples - self.unsupported - self.rejected
        s = self.scores.summary()
        return {"samples": self.samples, "built": built, "unsupported": self.unsupported, "rejected": self.rejected,
                "same_topology": self.same_topology, "same_topology_share": self.same_topology / max(self.samples, 1),
                "panel_l2_cm": s["panel_l2_cm"], "stitch_acc": s["stitch_acc"]}


def same_topology(real, ours) -> bool:
    a, b = real.pattern.panels, ours.pattern.panels
    return set(a) == set(b) and all(len(a[k].edges) == len(b[k].edges) for k in a)


def compare_with_real(data_dir: str | Path, limit: int = 0, progress=None) -> dict[str, KindFidelity]:
    import time

    kinds: dict[str, KindFidelity] = defaultdict(KindFidelity)
    folders = sorted(p for p in Path(data_dir).iterdir() if (p / f"{p.name}_specification.json").exists())
    for folder in folders[:limit] if limit else folders:
        design = read_design_values(folder / f"{folder.name}_design_params.yaml")
        body = load_yaml(folder / f"{folder.name}_body_measurements.yaml")
        kind = kinds[design_kind(design)]
        kind.samples += 1
        started = time.perf_counter()
        try:
            ours = build_pattern(design, body)
        except UnsupportedDesign:
            kind.unsupported += 1
            continue
        except ImpossibleDesign:
            kind.rejected += 1
            continue
        finally:
            kind.seconds += time.perf_counter() - started
            if progress is not None:
                progress.update(1)
        real = parse_specification(json.loads((folder / f"{folder.name}_specification.json").read_text()))
        mine = parse_specification(ours)
        kind.same_topology += same_topology(real, mine)
        kind.scores.add(real, mine, True, folder.name)
    return dict(kinds)


def totals(kinds: dict[str, KindFidelity]) -> dict:
    all_ = KindFidelity()
    for k in kinds.values():
        all_.samples += k.samples
        all_.unsupported += k.unsupported
        all_.rejected += k.rejected
        all_.same_topology += k.same_topology
        all_.scores.merge(k.scores)
    return all_.row()
