"""The sketch reader: a small CNN that reads a garment's attributes off a preprocessed sketch (onnxruntime).

A drawing alone tells the generator little that it can follow (issue 8: sketch-only generation read 18% of
people's flats right), while a caption it follows well. So for a sketch given without a prompt, the pipeline
asks the reader what the garment is (kind, top and bottom type, sleeves, collar or hood, lengths, strapless)
and writes that as the prompt, beside the sketch itself. The reader is trained on drawings of the draped
training garments (the reader's training code); its heads and their classes are defined here, once, for the
training labels and for reading the model's output.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..conditions.attributes import (
    BOTTOM_LENGTHS, BOTTOMS, COLLARS, KINDS, NONE, SLEEVE_LENGTHS, TOP_LENGTHS, TOPS, GarmentAttributes,
)

SKETCH_READER = "sketch-reader"
# The slot reader: the same network read as which of the 39 panel slots the drawn garment fills (its gores, tiers,
# cuffs, collar), which no prompt states. The sampler keeps a slot empty where the reader is this sure that the
# drawing does not show it (`PatternGenerator`), and no other.
SLOT_READER = "sketch-slot-reader"
EMPTY_SLOT_BELOW = 0.05
# A draw that leaves empty a slot the reader is this sure the drawing shows is redrawn (`PatternGenerator.generate`).
FILLED_SLOT_ABOVE = 0.95
IGNORE = -1  # a label that does not apply (no sleeve length without a top): no loss, no reading

# head -> its classes, in the order of the model's logits (the heads' logits are concatenated in this order)
READER_HEADS: dict[str, tuple] = {
    "kind": KINDS,
    "top": (NONE,) + TOPS,
    "bottom": (NONE,) + BOTTOMS,
    "sleeve_length": SLEEVE_LENGTHS,
    "collar": (NONE,) + COLLARS,
    "top_length": TOP_LENGTHS,
    "bottom_length": BOTTOM_LENGTHS,
    "strapless": (False, True),
}
HEAD_SIZES: tuple[int, ...] = tuple(len(classes) for classes in READER_HEADS.values())
NUM_LOGITS = sum(HEAD_SIZES)
# The classes of the parts that may be absent (`_absent_or_best`), as indices into their heads.
NO_BOTTOM = READER_HEADS["bottom"].index(NONE)
SKIRTS = [i for i, c in enumerate(READER_HEADS["bottom"]) if c not in (NONE, "pants")]
SLEEVELESS = SLEEVE_LENGTHS.index("sleeveless")
SLEEVED = [i for i in range(len(SLEEVE_LENGTHS)) if i != SLEEVELESS]


def reader_labels(attributes: Mapping[str, Any]) -> np.ndarray:
    """A garment's attributes (a `GarmentAttributes` as a dict) -> one class index per head, IGNORE where the
    field is unknown or does not apply. (len(READER_HEADS),) int64."""
    labels = np.full(len(READER_HEADS), IGNORE, dtype=np.int64)
    has_top = attributes.get("top") not in (None, NONE)
    for h, (head, classes) in enumerate(READER_HEADS.items()):
        value = attributes.get(head)
        if head in ("sleeve_length", "top_length", "strapless") and not has_top:
            continue
        if head == "bottom_length" and attributes.get("bottom") in (None, NONE):
            continue
        if head == "collar" and has_top and value is None:
            value = NONE
        if value in classes:
            labels[h] = classes.index(value)
    return labels


def split_logits(logits: np.ndarray) -> dict[str, np.ndarray]:
    """(..., NUM_LOGITS) -> head -> (..., classes)."""
    bounds = np.cumsum((0,) + HEAD_SIZES)
    return {head: logits[..., bounds[h]:bounds[h + 1]] for h, head in enumerate(READER_HEADS)}


def _softmax(x: np.ndarray) -> np.ndarray:
    e = np.exp(x - x.max(axis=-1, keepdims=True))
    return e / e.sum(axis=-1, keepdims=True)


@dataclass(frozen=True)
class SketchReading:
    """What the reader sees in one drawing: the attributes, and each head's probability of its answer."""

    attributes: GarmentAttributes
    confidence: dict[str, float]


def _absent_or_best(probs: np.ndarray, absent: int, present: list[int]) -> int:
    """A part that is there or not, and if there, which kind: `absent` where its probability is at least that of
    all the `present` classes together, else the likeliest of them. Whether a drawing has sleeves is asked of the
    whole mass of the sleeved classes: a short sleeve read as short 0.36, elbow 0.07, 3/4 0.06, long 0.03 is a
    sleeve (0.53), even where "sleeveless" (0.47) is the likeliest single class. (On the reader's validation
    drawings, sleeves or not read right 96.4% of the time this way, 95.7% by the argmax; session 13.)"""
    if probs[absent] >= sum(probs[i] for i in present):
        return absent
    return max(present, key=lambda i: probs[i])


def reading_from_logits(logits: np.ndarray) -> SketchReading:
    """(NUM_LOGITS,) -> a consistent reading: the kind decides which parts exist, the parts their details.

    The heads are read jointly rather than one by one, so that the reading is a garment GarmentCode can make:
    a kind of "top" has a top and no bottom, a skirt no sleeves, and so on.
    """
    probs = {head: _softmax(values) for head, values in split_logits(np.asarray(logits, dtype=np.float64)).items()}
    best = {head: int(np.argmax(p)) for head, p in probs.items()}
    kind = KINDS[best["kind"]]
    fields: dict[str, Any] = {"kind": kind}
    has_top = kind in ("top", "dress", "jumpsuit")
    top_classes, bottom_classes = READER_HEADS["top"], READER_HEADS["bottom"]
    if has_top:
        fields["top"] = top_classes[1 + int(np.argmax(probs["top"][1:]))]
    else:
        fields["top"] = NONE
    if kind in ("pants", "jumpsuit"):
        fields["bottom"] = "pants"
    elif kind == "skirt":
        fields["bottom"] = bottom_classes[max(SKIRTS, key=lambda i: probs["bottom"][i])]
    elif kind == "dress":
        # A dress is a top with a skirt, or a long top alone (GarmentCode's shirt dress): the bottom head says which.
        fields["bottom"] = bottom_classes[_absent_or_best(probs["bottom"], NO_BOTTOM, SKIRTS)]
    else:
        fields["bottom"] = NONE
    if has_top:
        best["sleeve_length"] = _absent_or_best(probs["sleeve_length"], SLEEVELESS, SLEEVED)
        sleeve = SLEEVE_LENGTHS[best["sleeve_length"]]
        collar = READER_HEADS["collar"][best["collar"]]
        strapless = bool(READER_HEADS["strapless"][best["strapless"]])
        if strapless:
            sleeve, collar = "sleeveless", NONE
        top_length = TOP_LENGTHS[best["top_length"]]
        if kind == "dress" and fields["bottom"] == NONE and top_length not in ("knee length", "maxi length"):
            top_length = "knee length"  # a dress without a skirt is a long shirt
        if kind == "top" and top_length in ("knee length", "maxi length"):
            top_length = "hip length"
        fields.update(sleeve_length=sleeve, left_sleeve_length=sleeve, collar=collar, hood=collar == "hood",
                      strapless=strapless, left_strapless=strapless, top_length=top_length)
    if fields["bottom"] != NONE:
        fields["bottom_length"] = BOTTOM_LENGTHS[best["bottom_length"]]
        if fields["bottom"] == "pants" and fields["bottom_length"] == "mini":
            fields["bottom_length"] = "short"  # pants have no "mini"
    confidence = {head: float(probs[head][best[head]]) for head in READER_HEADS}
    return SketchReading(GarmentAttributes(**fields), confidence)


class _ReaderSession:
    """onnxruntime session of one committed reader network (`name`'s manifest entry): sketches -> logits."""

    name = ""

    def __init__(self, model_dir, threads: int | None = None):
        import onnxruntime as ort

        from .models import model_entry, session_options

        self.entry = model_entry(self.name, model_dir)
        path = Path(model_dir) / self.entry["files"]["reader"]["path"]
        self.session = ort.InferenceSession(str(path), session_options(threads), providers=["CPUExecutionProvider"])

    def logits(self, sketches: np.ndarray) -> np.ndarray:
        """(B, 128, 128) drawings of one view, or (B, V, 128, 128) of V views, float32, ink 1 -> (B, outputs): the
        heads' logits, or one per slot."""
        sketches = np.asarray(sketches, dtype=np.float32)
        return self.session.run(None, {"sketch": sketches[:, None] if sketches.ndim == 3 else sketches})[0]


class SketchReaderRuntime(_ReaderSession):
    """The committed sketch reader: sketches (B, 128, 128) -> readings."""

    name = SKETCH_READER

    def read(self, sketch: np.ndarray) -> SketchReading:
        """One preprocessed sketch (128, 128) -> what it shows."""
        return reading_from_logits(self.logits(sketch[None])[0])


def filled_probabilities(logits: np.ndarray) -> np.ndarray:
    """The slot reader's logits (..., 39) -> the probability that the drawn garment fills each slot."""
    return 1.0 / (1.0 + np.exp(-np.asarray(logits, dtype=np.float64)))


class SlotReaderRuntime(_ReaderSession):
    """The committed slot reader: which of the 39 panel slots a drawing fills."""

    name = SLOT_READER

    def __init__(self, model_dir, threads: int | None = None):
        super().__init__(model_dir, threads)
        self.views = int(self.entry["model_config"].get("views", 1))  # 2: it reads the back drawing too

    def filled(self, front: np.ndarray, back: np.ndarray | None = None) -> np.ndarray:
        """One preprocessed front drawing (128, 128), and its back where the request has one -> (39,) the probability
        that the garment fills each slot. A two-view reader reads a missing back as blank, as it was trained to."""
        views = [front] if self.views == 1 else [front, np.zeros_like(front) if back is None else back]
        return filled_probabilities(self.logits(np.stack(views)[None])[0])  # (1, V, 128, 128) -> (39,)

    def sure_slots(self, front: np.ndarray, back: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """A request's drawings -> ((39,) bool the slots they surely leave empty, (39,) bool those they surely show filled)."""
        filled = self.filled(front, back)
        return filled < EMPTY_SLOT_BELOW, filled > FILLED_SLOT_ABOVE
