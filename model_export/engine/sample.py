"""Sampling garments: designs from GarmentCode's design space, bodies from the joint body model, written in the
GarmentCodeData layout (`<id>/<id>_specification.json`, `_design_params.yaml`, `_body_measurements.yaml`).

A design draw follows the space's own description: a parameter keeps its default with its `default_prob`,
otherwise takes a uniform draw of its `range` (floats uniform, ints inclusive, selections and booleans by
choice). Draws the engine cannot make into a valid pattern are counted by reason, never written.
"""

from __future__ import annotations

import copy
import itertools
import json
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import yaml

from service.conditions.body import complete_measurements, sample_bodies

from ..data import load_yaml, read_design_values
from .component import ImpossibleDesign, UnsupportedDesign
from .garment import build_pattern, complete_body
from .variants import VARIANTS

# libyaml's dumper where PyYAML has it: the design file of ~900 lines is most of a sample's writing time.
YAML_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
DEFAULT_SPACE = Path(__file__).resolve().parents[3] / "shared" / "data" / "garmentcode" / "design_params" / "default.yaml"


def leaves(tree: dict, prefix: tuple = ()) -> Iterator[tuple[tuple, dict]]:
    """(path, parameter) of every parameter (a dict with a "v") of a design tree."""
    for key, node in tree.items():
        if isinstance(node, dict):
            if "v" in node:
                yield prefix + (key,), node
            else:
                yield from leaves(node, prefix + (key,))


def sample_design(space: dict, rng: np.random.Generator) -> dict:
    """A design tree like the space's, each parameter's `v` drawn as the module docstring says."""
    design = copy.deepcopy(space)
    for _, parameter in leaves(design["design"]):
        if rng.random() < parameter.get("default_prob", 0.0) or "range" not in parameter:
            continue
        options, kind = parameter["range"], parameter.get("type", "float")
        if kind == "float":
            parameter["v"] = float(rng.uniform(options[0], options[1]))
        elif kind == "int":
            parameter["v"] = int(rng.integers(options[0], options[1] + 1))
        elif kind in ("select", "select_null", "bool"):
            parameter["v"] = options[int(rng.integers(len(options)))] if kind != "bool" else bool(rng.integers(2))
        # other types (file names) keep their default
    return design


def body_stream(seed: int, batch: int = 1024) -> Iterator[dict]:
    """An endless, reproducible stream of sampled bodies."""
    for chunk in range(1 << 30):
        yield from sample_bodies(batch, seed * 1_000_003 + chunk)


@dataclass
class SampleReport:
    written: int = 0
    rejected: Counter = field(default_factory=Counter)  # reason -> count
    seconds: float = 0.0  # spent building patterns (not writing files)

    def summary(self) -> str:
        rate = self.written / self.seconds if self.seconds else 0.0
        reasons = ", ".join(f"{n} {why}" for why, n in self.rejected.most_common(6))
        return (f"engine: {self.written} garments written, {sum(self.rejected.values())} draws rejected"
                f"{' (' + reasons + ')' if reasons else ''}; {rate:.1f} valid garments per second of building")


def _reason(error: Exception) -> str:
    text = str(error)
    return f"{'unsupported' if isinstance(error, UnsupportedDesign) else 'impossible'}: {text.split(':')[0][:60]}"


def make_garment(design: dict, body: dict, report: SampleReport) -> dict | None:
    started = time.perf_counter()
    try:
        spec = build_pattern(design, body)
    except (UnsupportedDesign, ImpossibleDesign) as error:
        report.rejected[_reason(error)] += 1
        spec = None
    report.seconds += time.perf_counter() - started
    if spec is not None:
        report.written += 1
    return spec


def write_sample(out_dir: Path, sample_id: str, spec: dict, design: dict, body: dict) -> None:
    folder = Path(out_dir) / sample_id
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{sample_id}_specification.json").write_text(json.dumps(spec, indent=1))
    (folder / f"{sample_id}_design_params.yaml").write_text(yaml.dump(design, Dumper=YAML_DUMPER, sort_keys=False))
    (folder / f"{sample_id}_body_measurements.yaml").write_text(
        yaml.dump({"body": complete_body(body)}, Dumper=YAML_DUMPER, sort_keys=False))


def sample_garments(n: int, seed: int, out_dir: Path, space_path: Path = DEFAULT_SPACE, bodies_per_design: int = 1,
                    max_draws_per_garment: int = 50, progress=None, mean_body: bool = False) -> SampleReport:
    """`n` valid garments from random designs, each design on `bodies_per_design` sampled bodies, or with
    `mean_body` once on the mean body (where all of GarmentCodeData's shared samples are)."""
    if not Path(space_path).exists():
        raise FileNotFoundError(f"design space {space_path} not found: pass --space (GarmentCode's design_params/default.yaml)")
    if mean_body and bodies_per_design != 1:
        raise ValueError("the mean body is one body: bodies_per_design must be 1 with mean_body")
    space = load_yaml(space_path)
    rng = np.random.default_rng(seed)
    report, draw = SampleReport(), 0
    bodies = itertools.repeat(complete_measurements({})) if mean_body else body_stream(seed + 1)
    while report.written < n and draw < n * max_draws_per_garment:
        design = sample_design(space, rng)
        for k in range(bodies_per_design):
            if report.written >= n:
                break
            body = next(bodies)
            spec = make_garment(design, body, report)
            if spec is not None:
                write_sample(out_dir, f"eng_{seed}_{draw:06d}_{k}", spec, design, body)
                if progress is not None:
                    progress.update(1)
        draw += 1
    return report


def remake_designs(designs_dir: Path, out_dir: Path, bodies: int = 0, seed: int = 0, progress=None,
                   limit: int = 0, variant: str | None = None) -> SampleReport:
    """Every design of a GarmentCodeData-layout folder on its own body, or (bodies > 0) on that many sampled ones;
    with `variant` (a name of `variants.VARIANTS`), that edit of each design it applies to, the others skipped."""
    report = SampleReport()
    folders = sorted(p for p in Path(designs_dir).iterdir() if (p / f"{p.name}_design_params.yaml").exists())
    folders = folders[:limit] if limit else folders
    edit = VARIANTS[variant] if variant else None
    suffix = f"_{variant.replace('-', '_')}" if variant else ""
    sampled = body_stream(seed) if bodies else None
    for folder in folders:
        design = read_design_values(folder / f"{folder.name}_design_params.yaml")
        if edit is not None and (design := edit(design)) is None:
            if progress is not None:
                progress.update(max(bodies, 1))
            continue
        if sampled is None:
            pairs = [(folder.name + suffix, load_yaml(folder / f"{folder.name}_body_measurements.yaml")["body"])]
        else:
            pairs = [(f"{folder.name}{suffix}_b{k}", next(sampled)) for k in range(bodies)]
        for sample_id, body in pairs:
            spec = make_garment(design, body, report)
            if spec is not None:
                write_sample(out_dir, sample_id, spec, design, body)
            if progress is not None:
                progress.update(1)
    return report


def design_kind(design: dict[str, Any]) -> str:
    """A garment type name for reports: upper / waistband / bottom, those present."""
    meta = design.get("design", design)["meta"]
    value = lambda node: node["v"] if isinstance(node, dict) else node  # noqa: E731
    return " + ".join(str(value(meta[k])) for k in ("upper", "wb", "bottom") if value(meta[k]))
