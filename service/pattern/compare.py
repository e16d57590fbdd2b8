"""How far two specifications of the same pattern are apart: the measure of an exact round trip."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .placement import euler_to_matrix, panel_to_world
from .spec import Specification, stitch_is_right_wrong

VERTEX_TOLERANCE_CM = 1e-3
CURVATURE_TOLERANCE = 1e-4


@dataclass
class PatternDifference:
    """Worst deviations (cm for vertices, relative units / cm for curvature) and what differs by kind."""

    vertex_error_cm: float = 0.0  # panel-frame vertex coordinates as written in the JSON
    world_error_cm: float = 0.0  # the same vertices placed in 3D
    curvature_error: float = 0.0
    mismatches: list[str] = field(default_factory=list)  # names, edge counts, types, labels, stitches

    @property
    def exact(self) -> bool:
        return (
            not self.mismatches
            and self.vertex_error_cm <= VERTEX_TOLERANCE_CM
            and self.world_error_cm <= VERTEX_TOLERANCE_CM
            and self.curvature_error <= CURVATURE_TOLERANCE
        )


def _stitch_set(spec: Specification) -> set:
    return {
        (frozenset(((s[0].panel, s[0].edge), (s[1].panel, s[1].edge))), stitch_is_right_wrong(s))
        for s in spec.pattern.stitches
    }


def _curvature_values(edge) -> tuple[str, np.ndarray]:
    if edge.curvature is None:
        return "straight", np.zeros(0)
    return edge.curvature.type, np.asarray(edge.curvature.params, dtype=np.float64).ravel()


def compare_patterns(reference: Specification, candidate: Specification) -> PatternDifference:
    """Compare every panel, vertex, edge, curvature, label and stitch of `candidate` with `reference`."""
    diff = PatternDifference()
    ref_panels, cand_panels = reference.pattern.panels, candidate.pattern.panels
    if set(ref_panels) != set(cand_panels):
        diff.mismatches.append(f"panel names differ: {sorted(set(ref_panels) ^ set(cand_panels))}")
    for name in sorted(set(ref_panels) & set(cand_panels)):
        a, b = ref_panels[name], cand_panels[name]
        if a.label != b.label:
            diff.mismatches.append(f"{name}: panel label {a.label!r} != {b.label!r}")
        if len(a.edges) != len(b.edges) or len(a.vertices) != len(b.vertices):
            diff.mismatches.append(f"{name}: {len(a.edges)} edges / {len(a.vertices)} vertices became {len(b.edges)} / {len(b.vertices)}")
            continue
        va, vb = np.asarray(a.vertices, dtype=np.float64), np.asarray(b.vertices, dtype=np.float64)
        diff.vertex_error_cm = max(diff.vertex_error_cm, float(np.abs(va - vb).max()))
        wa = panel_to_world(va, euler_to_matrix(a.rotation), a.translation)
        wb = panel_to_world(vb, euler_to_matrix(b.rotation), b.translation)
        diff.world_error_cm = max(diff.world_error_cm, float(np.linalg.norm(wa - wb, axis=1).max()))
        for k, (ea, eb) in enumerate(zip(a.edges, b.edges)):
            if tuple(ea.endpoints) != tuple(eb.endpoints):
                diff.mismatches.append(f"{name} edge {k}: endpoints {ea.endpoints} != {eb.endpoints}")
            if ea.label != eb.label:
                diff.mismatches.append(f"{name} edge {k}: label {ea.label!r} != {eb.label!r}")
            (ta, pa), (tb, pb) = _curvature_values(ea), _curvature_values(eb)
            if ta != tb:
                diff.mismatches.append(f"{name} edge {k}: curvature {ta} != {tb}")
            elif ta == "circle" and tuple(pa[1:]) != tuple(pb[1:]):
                diff.mismatches.append(f"{name} edge {k}: circle flags {pa[1:]} != {pb[1:]}")
            elif len(pa):
                diff.curvature_error = max(diff.curvature_error, float(np.abs(pa - pb).max()))
    missing, extra = _stitch_set(reference) - _stitch_set(candidate), _stitch_set(candidate) - _stitch_set(reference)
    if missing or extra:
        diff.mismatches.append(f"stitches differ: {len(missing)} missing, {len(extra)} extra")
    return diff
