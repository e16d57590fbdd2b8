"""Canonical panel slots: the SewingLDM panel order (paper, supplementary) from the upper body down.

Each slot is one row block of the pattern tensor. The upper slots hold one GarmentCode panel name each;
a bottom slot holds one name per bottom family (pants, plain / circle / pencil skirts, tiered skirts,
godet skirts, many-panel skirts), because a pattern has at most one bottom. The paper's listing numbers
two slots "29"; both are kept, which makes 39 slots.

Decoding a tensor gives slots, not names, so the bottom family is read back from the geometry of the
panels in the bottom slots (see `bottom_family`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

UPPER_SLOTS: tuple[str, ...] = (
    "right_sleeve_b", "right_sleeve_f", "right_ftorso", "right_btorso",
    "left_ftorso", "left_btorso", "left_sleeve_f", "left_sleeve_b",
    "left_collar_back", "left_collar_front", "right_collar_front", "right_collar_back",
    "sl_right_cuff_f", "sl_right_cuff_b", "sl_right_cuff_skirt_f", "sl_right_cuff_skirt_b",
    "sl_left_cuff_skirt_f", "sl_left_cuff_skirt_b", "sl_left_cuff_f", "sl_left_cuff_b",
    "left_hood", "right_hood", "wb_back", "wb_front",
)

PANTS, SKIRT, LEVELS, GODET, MANY_PANELS = "pants", "skirt", "levels", "godet", "many_panels"
BOTTOM_FAMILIES = (PANTS, SKIRT, LEVELS, GODET, MANY_PANELS)
NUM_BOTTOM_SLOTS = 15


def _bottom_names(family: str) -> list[str | None]:
    """The GarmentCode panel name of each bottom slot for one family (None: the family never uses it)."""
    names: list[str | None] = [None] * NUM_BOTTOM_SLOTS
    if family == PANTS:
        names[:12] = [
            "pant_f_l", "pant_b_l", "pant_f_r", "pant_b_r",
            "pant_r_cuff_skirt_f", "pant_r_cuff_skirt_b", "pant_l_cuff_skirt_f", "pant_l_cuff_skirt_b",
            "pant_l_cuff_f", "pant_l_cuff_b", "pant_r_cuff_f", "pant_r_cuff_b",
        ]
    elif family == MANY_PANELS:
        names = [f"skirt_panel_{k}" for k in range(NUM_BOTTOM_SLOTS)]
    else:
        names[0], names[1] = "skirt_front", "skirt_back"
        if family in (LEVELS, GODET):
            prefix, count = ("skirt", 5) if family == LEVELS else ("ins_skirt", 6)
            for k in range(count):
                names[2 + 2 * k] = f"{prefix}_front_{k}"
                names[3 + 2 * k] = f"{prefix}_back_{k}"
    return names


BOTTOM_SLOT_NAMES: dict[str, list[str | None]] = {family: _bottom_names(family) for family in BOTTOM_FAMILIES}
NUM_SLOTS = len(UPPER_SLOTS) + NUM_BOTTOM_SLOTS  # 39
FIRST_BOTTOM_SLOT = len(UPPER_SLOTS)

SLOT_OF_NAME: dict[str, int] = {name: slot for slot, name in enumerate(UPPER_SLOTS)}
FAMILY_OF_NAME: dict[str, str] = {}
for _family, _names in BOTTOM_SLOT_NAMES.items():
    for _k, _name in enumerate(_names):
        if _name is not None and _name not in FAMILY_OF_NAME:
            SLOT_OF_NAME[_name] = FIRST_BOTTOM_SLOT + _k
            FAMILY_OF_NAME[_name] = _family
# "skirt_front"/"skirt_back" open the skirt, tiered and godet families alike: they do not decide it.
for _name in ("skirt_front", "skirt_back"):
    FAMILY_OF_NAME.pop(_name)

ALL_PANEL_NAMES = frozenset(SLOT_OF_NAME)


def panel_label(name: str) -> str:
    """GarmentCode's panel label, fixed by the panel's name: 'arm', 'leg' or 'body'."""
    if "sleeve" in name or name.startswith("sl_"):
        return "arm"
    if name.startswith(("pant_", "skirt", "ins_skirt")):
        return "leg"
    return "body"


class PanelNameError(ValueError):
    """A panel name that has no slot, or two panels that would share one. `slot`: the slot whose panel has no
    name in its pattern's bottom family, where that is the error."""

    def __init__(self, message: str, slot: int | None = None):
        super().__init__(message)
        self.slot = slot


def slot_of(name: str) -> int:
    """The slot index of a GarmentCode panel name; a name outside the canonical order is an error."""
    try:
        return SLOT_OF_NAME[name]
    except KeyError:
        raise PanelNameError(f"panel name {name!r} is not one of the {len(ALL_PANEL_NAMES)} canonical panel names") from None


def occupied_slots(names) -> np.ndarray:
    """Which of the 39 slots a pattern with these panel names fills: (NUM_SLOTS,) bool."""
    occupied = np.zeros(NUM_SLOTS, dtype=bool)
    occupied[[slot_of(name) for name in names]] = True
    return occupied


# Panels GarmentCode cuts as one piece of a garment: both or neither (front and back of a sleeve, a cuff, a hood, a
# waistband), all four or none (the torso's halves, the collar's quarters).
_TOGETHER: tuple[tuple[int, ...], ...] = tuple(tuple(SLOT_OF_NAME[name] for name in group) for group in (
    ("right_sleeve_f", "right_sleeve_b"), ("left_sleeve_f", "left_sleeve_b"),
    ("sl_right_cuff_f", "sl_right_cuff_b"), ("sl_right_cuff_skirt_f", "sl_right_cuff_skirt_b"),
    ("sl_left_cuff_skirt_f", "sl_left_cuff_skirt_b"), ("sl_left_cuff_f", "sl_left_cuff_b"),
    ("left_hood", "right_hood"), ("wb_back", "wb_front"),
    ("right_ftorso", "right_btorso", "left_ftorso", "left_btorso"),
    ("left_collar_back", "left_collar_front", "right_collar_front", "right_collar_back"),
))
_TORSO = SLOT_OF_NAME["right_ftorso"]
_ON_TORSO = [SLOT_OF_NAME[name] for name in ("right_sleeve_f", "left_sleeve_f", "left_collar_front", "left_hood")]
# side -> (its sleeve's slot, its cuffs' slots): a cuff is sewn to the end of its own side's sleeve
_CUFFS_OF_SLEEVE = tuple((SLOT_OF_NAME[f"{side}_sleeve_f"], [SLOT_OF_NAME[n] for n in UPPER_SLOTS if n.startswith(f"sl_{side}_cuff")])
                         for side in ("right", "left"))
# The bottom's panels fill its slots from the first without a gap: a skirt's front and back, then its tiers' or
# godets' pairs, or the panels of a many-panel skirt. Never one or three of them (a front alone; a front, back and
# one half of a pair). Pants are the one bottom with a gap: both legs, then band cuffs without flared ones.
_BOTTOM_COUNTS = frozenset(range(NUM_BOTTOM_SLOTS + 1)) - {1, 3}
_PANTS_BAND_CUFFS = frozenset((0, 1, 2, 3, 8, 9, 10, 11))


def makeable_slots(occupied: np.ndarray) -> bool:
    """Whether a set of filled slots (39,) bool is one GarmentCode's design space makes: every shared sample's is
    (tests/test_panel_slots.py), and so are all 24,761 designs of the slot reader's sets and their mirror images. A
    denoiser draws the slots one by one and can leave a gap (twelve gores and a fourteenth, the front of a cuff
    without its back): such a pattern has a panel no garment of its kind has, so it is not the garment drawn
    (docs/results.md, session 29)."""
    occupied = np.asarray(occupied, dtype=bool)
    if any(occupied[list(group)].any() != occupied[list(group)].all() for group in _TOGETHER):
        return False
    if occupied[_ON_TORSO].any() and not occupied[_TORSO]:  # sleeves, a collar, a hood
        return False
    if any(occupied[cuffs].any() and not occupied[sleeve] for sleeve, cuffs in _CUFFS_OF_SLEEVE):
        return False
    bottom = occupied[FIRST_BOTTOM_SLOT:]
    count = int(bottom.sum())
    if bool(bottom[:count].all()) and count in _BOTTOM_COUNTS:
        return True
    return set(np.nonzero(bottom)[0].tolist()) == _PANTS_BAND_CUFFS


def _mirrored_slot(slot: int) -> int:
    """The slot of a panel's mirror image: left and right swap in the upper slots. A bottom slot keeps its index,
    since its mirror depends on the family (a pants leg's is the other leg, a skirt front's is itself), and the
    bottoms' slot sets are symmetric (both legs, both cuffs, every gore)."""
    if slot >= FIRST_BOTTOM_SLOT:
        return slot
    name = UPPER_SLOTS[slot]
    swapped = name.replace("right", "\0").replace("left", "right").replace("\0", "left")
    return SLOT_OF_NAME[swapped]


# slot -> the slot of its mirror image (a drawing flipped left to right shows these slots).
MIRRORED_SLOTS = np.array([_mirrored_slot(k) for k in range(NUM_SLOTS)], dtype=np.int64)


def pattern_bottom_family(names) -> str | None:
    """The bottom family a set of panel names belongs to (None without bottom); mixed families are an error."""
    families = {FAMILY_OF_NAME[n] for n in names if n in FAMILY_OF_NAME}
    if len(families) > 1:
        raise PanelNameError(f"panels of different bottoms in one pattern: {sorted(families)}")
    if families:
        return families.pop()
    return SKIRT if any(n in ("skirt_front", "skirt_back") for n in names) else None


@dataclass(frozen=True)
class SlotPlacement:
    """What the family decision needs of a decoded bottom panel."""

    rotation: np.ndarray  # (3, 3)
    center: np.ndarray  # (3,) world centre of the panel's bounding box, cm
    num_edges: int


def bottom_family(placements: dict[int, SlotPlacement]) -> str | None:
    """Read the bottom family back from the panels in the bottom slots (keys: bottom slot index 0..14).

    - two panels only: a plain skirt (front and back);
    - first two panels turned against each other about the vertical: panels around the body (many panels);
    - a triangle in the third slot: a godet insert;
    - first and third panels on opposite sides of the body's midline: the two legs of pants;
    - otherwise the third panel is a tier of a tiered skirt.
    """
    if not placements:
        return None
    slots = set(placements)
    if slots <= {0, 1}:
        return SKIRT
    first, second, third = placements.get(0), placements.get(1), placements.get(2)
    if first is not None and second is not None:
        relative = first.rotation.T @ second.rotation
        angle = np.degrees(np.arccos(np.clip((np.trace(relative) - 1) / 2, -1.0, 1.0)))
        if 10.0 < angle < 170.0:
            return MANY_PANELS
    if first is not None and third is not None:
        if third.num_edges == 3:
            return GODET
        x_first, x_third = first.center[0], third.center[0]
        if x_first * x_third < 0 and min(abs(x_first), abs(x_third)) > 2.0:
            return PANTS
        return LEVELS
    if slots & set(range(4, NUM_BOTTOM_SLOTS)) and not slots & {2, 3}:
        return PANTS  # cuffs without the third slot: only pants place panels there without it
    return LEVELS


def slot_names(occupied: list[int], family: str | None) -> dict[int, str]:
    """GarmentCode names of the occupied slots for a bottom family; a slot the family cannot hold is an error."""
    names = {}
    for slot in occupied:
        if slot < FIRST_BOTTOM_SLOT:
            names[slot] = UPPER_SLOTS[slot]
            continue
        name = BOTTOM_SLOT_NAMES[family or SKIRT][slot - FIRST_BOTTOM_SLOT]
        if name is None:
            raise PanelNameError(f"slot {slot} holds a panel, but a {family} bottom has no panel there", slot=slot)
        names[slot] = name
    return names
