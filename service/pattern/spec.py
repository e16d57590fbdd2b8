"""The GarmentCode specification JSON (`*_specification.json`) as typed pydantic models.

This is the boundary of the pattern format: everything that reads or writes pattern JSON goes
through `Specification`. Units are centimetres (`properties.units_in_meter == 100`); curvature control
points are relative to their edge (`properties.curvature_coords == "relative"`), see `curves.py`.

Numbers are accepted as they come (NaN and inf included) so that `validation.py` can report them with
their location instead of failing at parse time; unknown keys are kept, so a file is written back as read.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError

Point2 = tuple[float, float]
Vector3 = tuple[float, float, float]


class _Model(BaseModel):
    model_config = ConfigDict(extra="allow", ser_json_inf_nan="constants")


class QuadraticCurvature(_Model):
    """One Bezier control point, relative to the edge: (fraction along start->end, fraction of length along the left normal)."""

    type: Literal["quadratic"]
    params: tuple[Point2]


class CubicCurvature(_Model):
    """Two Bezier control points in the same relative coordinates as the quadratic one."""

    type: Literal["cubic"]
    params: tuple[Point2, Point2]


class CircleCurvature(_Model):
    """A circular arc: [radius in cm, large_arc flag, right flag (the arc bulges to the right of start->end)]."""

    type: Literal["circle"]
    params: tuple[float, Annotated[int, Field(ge=0, le=1)], Annotated[int, Field(ge=0, le=1)]]


Curvature = Annotated[Union[QuadraticCurvature, CubicCurvature, CircleCurvature], Field(discriminator="type")]


class Edge(_Model):
    """An edge between two vertices of its panel; straight when it has no curvature."""

    endpoints: tuple[int, int]
    curvature: Curvature | None = None
    label: str | None = None


class Panel(_Model):
    """A flat piece of fabric: a closed loop of edges in the panel's 2D frame, placed in 3D by rotation and translation."""

    translation: Vector3
    rotation: Vector3  # Euler angles in degrees, R = Rz @ Ry @ Rx (see placement.py)
    vertices: list[Point2]
    edges: list[Edge]
    label: str | None = None


class StitchSide(_Model):
    """One side of a stitch: an edge of a panel."""

    panel: str
    edge: int


Stitch = Union[tuple[StitchSide, StitchSide], tuple[StitchSide, StitchSide, Literal["right_wrong"]]]


class Pattern(_Model):
    """Panels by name, the stitches that join their edges, and GarmentCode's panel order."""

    panels: dict[str, Panel]
    stitches: list[Stitch] = Field(default_factory=list)
    panel_order: list[str] = Field(default_factory=list)


def _default_properties() -> dict[str, Any]:
    return {
        "curvature_coords": "relative",
        "normalize_panel_translation": False,
        "normalized_edge_loops": True,
        "units_in_meter": 100,
    }


class Specification(_Model):
    """A whole `*_specification.json` document."""

    pattern: Pattern
    parameters: dict[str, Any] = Field(default_factory=dict)
    parameter_order: list[Any] = Field(default_factory=list)
    properties: dict[str, Any] = Field(default_factory=_default_properties)


def stitch_is_right_wrong(stitch: Stitch) -> bool:
    """GarmentCode marks a stitch that joins the right side of one edge to the wrong side of the other with a third element."""
    return len(stitch) == 3


class SpecificationError(ValueError):
    """A document that is not a GarmentCode specification; `problems` holds (where, what) pairs."""

    def __init__(self, problems: list[tuple[str, str]]):
        self.problems = problems
        super().__init__("; ".join(f"{where}: {what}" for where, what in problems))


def _problems_from_pydantic(error: ValidationError) -> list[tuple[str, str]]:
    problems = []
    for item in error.errors(include_url=False):
        where = ".".join(str(part) for part in item["loc"]) or "(document)"
        problems.append((where, item["msg"]))
    return problems


def parse_specification(document: Any) -> Specification:
    """Parse a decoded JSON value into a `Specification`, or raise `SpecificationError` listing what is wrong."""
    try:
        return Specification.model_validate(document)
    except ValidationError as error:
        raise SpecificationError(_problems_from_pydantic(error)) from None


def load_specification(path: str | Path) -> Specification:
    """Read a `*_specification.json` file."""
    try:
        document = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise SpecificationError([("(file)", f"cannot read JSON: {error}")]) from None
    return parse_specification(document)


def specification_to_dict(spec: Specification) -> dict[str, Any]:
    """The JSON-ready dict of a specification; absent optional fields (curvature, labels) stay absent."""
    return spec.model_dump(mode="json", exclude_none=True)


def specification_json(spec: Specification) -> bytes:
    """The compact JSON of `specification_to_dict`, written by pydantic's serializer (a third of json.dumps' time)."""
    return spec.model_dump_json(exclude_none=True).encode("utf-8")


def dump_specification(spec: Specification, path: str | Path) -> None:
    """Write a specification as indented JSON, as GarmentCode does."""
    Path(path).write_text(json.dumps(specification_to_dict(spec), indent=2) + "\n", encoding="utf-8")


def specification_files(root: str | Path) -> list[Path]:
    """Every `*_specification.json` under a folder (or the file itself), sorted by path."""
    root = Path(root)
    if root.is_file():
        return [root]
    return sorted(root.rglob("*_specification.json"))


def pattern_id(path: str | Path) -> str:
    """`<id>` of `<id>_specification.json` (the folder name for a bare `specification.json`)."""
    path = Path(path)
    stem = path.name[: -len("_specification.json")] if path.name.endswith("_specification.json") else path.stem
    return stem or path.parent.name
