"""Shared fixtures: the real data in ../shared/data when present, and hand-made patterns that the tests build."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from service.pattern.spec import Specification, parse_specification

SHARED_DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"
GARMENTCODEDATA = SHARED_DATA / "garmentcodedata"
GARMENTCODE = SHARED_DATA / "garmentcode"
INSTALLED_MANIFEST = Path(__file__).resolve().parents[1] / "service" / "models" / "manifest.json"


def installed_version(name: str) -> str:
    """The version of a model as the committed manifest installs it: what the service must report serving."""
    return json.loads(INSTALLED_MANIFEST.read_text(encoding="utf-8"))["models"][name]["version"]

needs_shared_data = pytest.mark.skipif(
    not GARMENTCODEDATA.is_dir(), reason="the real GarmentCodeData samples (../shared/data/garmentcodedata) are not on this machine"
)


def shared_specification_files() -> list[Path]:
    return sorted(GARMENTCODEDATA.glob("*/*_specification.json")) if GARMENTCODEDATA.is_dir() else []


def _square_panel(x0: float, translation, curvature=None, label=None) -> dict:
    """A 20 cm square panel whose first vertex is off the origin (as GarmentCode's often are)."""
    edges = [{"endpoints": [0, 1]}, {"endpoints": [1, 2]}, {"endpoints": [2, 3]}, {"endpoints": [3, 0]}]
    if curvature is not None:
        edges[2]["curvature"] = curvature
    if label is not None:
        edges[0]["label"] = label
    return {
        "translation": list(translation),
        "rotation": [0.0, 0.0, 0.0],
        "vertices": [[x0, 0.25], [x0 + 20.0, 0.25], [x0 + 20.0, 20.25], [x0, 20.25]],
        "edges": edges,
        "label": "body",
    }


def make_skirt_document() -> dict:
    """A small two-panel skirt with every curve type, a label, a plain and a right_wrong stitch."""
    front = _square_panel(-0.4, [-10.0, 80.0, 15.0], {"type": "quadratic", "params": [[0.5, 0.1]]}, "lower_interface")
    back = _square_panel(0.0, [-10.0, 80.0, -15.0], {"type": "circle", "params": [14.0, 0, 1]})
    back["edges"][0]["curvature"] = {"type": "cubic", "params": [[0.3, -0.1], [0.7, 0.1]]}
    back["rotation"] = [0.0, 10.0, 0.0]
    for panel in (front, back):
        panel["label"] = "leg"
    return {
        "pattern": {
            "panels": {"skirt_front": front, "skirt_back": back},
            "stitches": [
                [{"panel": "skirt_front", "edge": 1}, {"panel": "skirt_back", "edge": 3}],
                [{"panel": "skirt_front", "edge": 3}, {"panel": "skirt_back", "edge": 1}, "right_wrong"],
            ],
            "panel_order": ["skirt_back", "skirt_front"],
        },
        "parameters": {},
        "parameter_order": [],
        "properties": {"curvature_coords": "relative", "normalize_panel_translation": False,
                       "normalized_edge_loops": True, "units_in_meter": 100},
    }


def with_loose_cuff(document: dict) -> dict:
    """`document` with a small cuff panel that no stitch joins to the rest: a garment in two pieces."""
    document["pattern"]["panels"]["sl_right_cuff_f"] = {
        "translation": [40.0, 100.0, 0.0], "rotation": [0.0, 0.0, 0.0], "label": "arm",
        "vertices": [[0.0, 0.0], [8.0, 0.0], [8.0, 5.0], [0.0, 5.0]],
        "edges": [{"endpoints": [k, (k + 1) % 4]} for k in range(4)]}
    document["pattern"]["panel_order"].append("sl_right_cuff_f")
    return document


@pytest.fixture
def skirt_document() -> dict:
    return copy.deepcopy(make_skirt_document())


@pytest.fixture
def skirt_spec() -> Specification:
    return parse_specification(make_skirt_document())


@pytest.fixture(scope="session")
def shared_specs() -> list[tuple[Path, Specification]]:
    files = shared_specification_files()
    if not files:
        pytest.skip("the real GarmentCodeData samples (../shared/data/garmentcodedata) are not on this machine")
    return [(f, parse_specification(json.loads(f.read_text()))) for f in files]
