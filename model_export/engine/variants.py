"""Design variants: edits of a real design that make garments the real data holds few of.

GarmentCodeData has 2,761 designs but only 34 sleeved tops with a hood (hoodies); a sketch reader trained on
it reads a drawn hoodie as a hooded dress. A variant keeps everything else of the design (its bodice, sleeve
shape, lengths, neckline) and changes only what makes it the garment the data lacks.
"""

from __future__ import annotations

import copy
from typing import Any, Callable

HOOD = "Hood2Panels"  # GarmentCode's hood component (collar.component.style)


def _value(node: Any) -> Any:
    return node["v"] if isinstance(node, dict) and "v" in node else node


def _set(tree: dict, path: tuple[str, ...], value: Any) -> None:
    """Set a parameter's value (`v`) in a design tree of values or of full parameters."""
    node = tree
    for key in path[:-1]:
        node = node.setdefault(key, {})
    if isinstance(node.get(path[-1]), dict):
        node[path[-1]]["v"] = value
    else:
        node[path[-1]] = {"v": value}


def hooded_top(design: dict) -> dict | None:
    """The design's upper garment alone, with sleeves and a two-panel hood: a hoodie.
    None for a design without an upper garment."""
    values = design.get("design", design)
    if not _value(values["meta"].get("upper")):
        return None
    out = copy.deepcopy(design)
    tree = out.get("design", out)
    _set(tree, ("meta", "wb"), None)
    _set(tree, ("meta", "bottom"), None)
    _set(tree, ("sleeve", "sleeveless"), False)
    _set(tree, ("collar", "component", "style"), HOOD)
    return out


VARIANTS: dict[str, Callable[[dict], dict | None]] = {"hooded-top": hooded_top}
