"""A garment part made of panels (a skirt, a waistband): its seams, its outer interfaces, its placement."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .interfaces import Interface, Seam
from .panel import PanelDraft


class UnsupportedDesign(ValueError):
    """A design this engine has no program for yet (reported and counted, never emitted)."""


class ImpossibleDesign(ValueError):
    """A design whose numbers give no sewable pattern on this body (rejected and counted)."""


def lerp(a: float, b: float, factor: float) -> float:
    return a + (b - a) * factor


def rise_measurements(body: dict, rise: float) -> tuple[float, float, float]:
    """(waist, hip depth, back waist) at a waistline lowered by `rise` (1: natural waist, 0: hip line)."""
    return (lerp(body["hips"], body["waist"], rise), rise * body["hips_line"],
            lerp(body["hip_back_width"], body["waist_back_width"], rise))


@dataclass
class Component:
    panels: list[PanelDraft]
    interfaces: dict[str, Interface] = field(default_factory=dict)  # "top", "bottom": where other parts attach
    seams: list[Seam] = field(default_factory=list)
    rise: float = 1.0  # where its waist sits (1: natural waist, 0: hip line); bands above follow it
    length: float | None = None  # top to hem (cm), where it is not its first panel's height

    def vertical_length(self) -> float:
        """How long the part is, as GarmentCode measures it: `length`, or the height of its first panel."""
        if self.length is not None:
            return self.length
        return self.panels[0].height()

    def sew(self, first: Interface, second: Interface) -> None:
        self.seams.append(Seam(first, second))

    def translate_by(self, delta) -> None:
        for panel in self.panels:
            panel.translate_by(delta)

    def pivot_3d(self) -> np.ndarray:
        """The middle of the top of the part's bounding box."""
        lo, hi = self.bbox_3d()
        return np.array([(lo[0] + hi[0]) / 2, hi[1], (lo[2] + hi[2]) / 2])

    def rotate_by(self, rotation: np.ndarray) -> None:
        """Turn the whole part about its pivot, keeping its panels where they are relative to each other."""
        pivot = self.pivot_3d()
        for panel in self.panels:
            offset = panel.translation - pivot
            panel.rotate_by(rotation)
            panel.translate_by(rotation @ offset - offset)

    def bbox_3d(self) -> tuple[np.ndarray, np.ndarray]:
        boxes = [p.bbox_3d() for p in self.panels]
        return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)

    def place_by_interface(self, own: Interface, other: Interface, gap: float, align_left: bool = False,
                           align_top: bool = False) -> None:
        """Move the part so that the centre of `own` sits `gap` cm from the centre of `other`, on the side where
        `own` lies from the part's centre (a skirt's top: above it). `align_left` / `align_top`: line up the
        interfaces' leftmost points (largest x) / tops instead of their centres along that axis."""
        lo, hi = self.bbox_3d()
        own_lo, own_hi = own.bbox()
        other_lo, other_hi = other.bbox()
        own_point, other_point = (own_lo + own_hi) / 2, (other_lo + other_hi) / 2
        direction = own_point - (lo + hi) / 2
        if align_left:
            own_point[0], other_point[0] = own_hi[0], other_hi[0]
        if align_top:
            own_point[1], other_point[1] = own_hi[1], other_hi[1]
        self.translate_by(other_point - (own_point + gap * direction / np.linalg.norm(direction)))

    def place_below(self, other: "Component", gap: float) -> None:
        self.translate_by([0, other.bbox_3d()[0][1] - self.bbox_3d()[1][1] - gap, 0])

    def mirror(self) -> "Component":
        for panel in self.panels:
            panel.mirror()
        return self


def front_back(front: PanelDraft, back: PanelDraft, rise: float = 1.0, top: Interface | None = None) -> Component:
    """The usual two-panel part: front and back sewn at both sides; its top and bottom run through the front,
    then the back (`top` overrides the top's order), and `bottom_b` is the back's bottom alone."""
    part = Component([front, back], rise=rise)
    part.sew(front.interfaces["right"], back.interfaces["right"])
    part.sew(front.interfaces["left"], back.interfaces["left"])
    part.interfaces = {
        "top": top or Interface.joined(front.interfaces["top"], back.interfaces["top"]),
        "bottom": Interface.joined(front.interfaces["bottom"], back.interfaces["bottom"]),
        "bottom_b": Interface.joined(back.interfaces["bottom"]),
    }
    return part
