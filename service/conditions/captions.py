"""Captions of garments and the reading of prompts: `describe`, `caption_variants`, `prompt_attributes`.

The paper annotated each garment from its design parameters and had GPT-4 rewrite the text (supplementary,
"Dataset Annotation Details"). We cannot, so a seeded paraphrase layer stands in for the rewrite: several
registers (the paper's own "Upper garment: ...; Lower garment: ..." form, casual, a spec sheet, a tailor's
notes), synonyms, orderings, and partial captions that mention only some attributes. Every phrase comes from the tables below,
which map an attribute value to the words that may say it; `prompt_attributes` reads the same tables (plus a
few words users write), keyword by keyword, so that a prompt can be scored against a generated pattern and
a caption never reads back as something its garment is not.

Captions say nothing that their attributes do not: an unknown (None) attribute is never mentioned.
"""

from __future__ import annotations

import random
import re
from collections.abc import Callable, Sequence

from .attributes import NONE, GarmentAttributes, garment_kind

# ---------------------------------------------------------------------------------------------------------
# Words for each attribute value (the first is the plainest)
# ---------------------------------------------------------------------------------------------------------

TOP_NOUNS = {  # nouns that state the top's type; "top", "shirt" and "bodice" alone do not
    "shirt": ("loose shirt", "t-shirt", "tee", "loose top", "boxy top", "relaxed shirt"),
    "fitted shirt": ("fitted shirt", "fitted top", "fitted blouse", "tailored top", "close-fitting top"),
}
BODICE_WORDS = {"shirt": ("loose", "relaxed", "boxy"), "fitted shirt": ("fitted", "darted", "close-fitting")}
NEUTRAL_TOP_NOUNS = ("top", "shirt", "blouse")
SKIRT_NOUNS = {
    "straight skirt": ("straight skirt", "gathered skirt", "two-panel skirt"),
    "pencil skirt": ("pencil skirt", "slim pencil skirt", "sheath skirt"),
    "circle skirt": ("circle skirt", "flared circle skirt", "swing circle skirt"),
    "asymmetric circle skirt": ("asymmetric circle skirt", "high-low skirt", "high-low circle skirt"),
    "godet skirt": ("godet skirt", "skirt with godets", "godet-flared skirt"),
    "multi-level skirt": ("tiered skirt", "multi-level skirt", "multi-tiered skirt"),
    "paneled skirt": ("paneled skirt", "gored skirt", "multi-panel skirt"),
}
PANTS_NOUNS = ("pants", "trousers", "slacks")
# Pants whose noun says their length (the paper's "short" pants are shorts)
PANTS_BY_LENGTH = {
    "short": ("shorts", "short shorts"),
    "above knee": ("above-the-knee shorts", "above-knee shorts"),
    "knee length": ("knee-length shorts", "bermuda shorts", "knee-length pants"),
    "below knee": ("below-the-knee pants", "below-knee trousers"),
    "mid calf": ("capri pants", "capris", "mid-calf pants"),
    "high ankle": ("cropped pants", "ankle-grazing trousers", "high-ankle pants"),
    "ankle length": ("full-length pants", "long trousers", "full-length trousers"),
}
DRESS_NOUNS = ("dress", "frock", "gown")
JUMPSUIT_NOUNS = ("jumpsuit", "one-piece jumpsuit", "playsuit")

SKIRT_LENGTH_WORDS = {
    "mini": ("mini", "micro-mini", "very short"),
    "short": ("short",),
    "above knee": ("above-the-knee", "above-knee", "mid-thigh"),
    "knee length": ("knee-length",),
    "below knee": ("below-the-knee", "below-knee"),
    "mid calf": ("midi", "mid-calf", "calf-length"),
    "high ankle": ("tea-length", "high-ankle", "lower-calf"),
    "ankle length": ("ankle-length", "maxi", "floor-grazing"),
}
TOP_LENGTH_WORDS = {
    "waist length": ("waist-length",),
    "cropped": ("cropped", "crop"),
    "hip length": ("hip-length", "regular-length"),
    "tunic length": ("tunic-length", "longline"),
    "knee length": ("knee-length",),
    "maxi length": ("maxi", "ankle-length"),
}
SLEEVE_LENGTH_WORDS = {
    "short": ("short",),
    "elbow length": ("elbow-length", "half"),
    "three quarter": ("three-quarter", "3/4", "three-quarter-length"),
    "long": ("long", "full-length"),
}
CUFF_WORDS = {
    "band": ("banded cuffs", "band cuffs", "cuff bands"),
    "flared": ("flared cuffs", "bell cuffs", "ruffled cuffs"),
    "band and flare": ("banded flared cuffs", "band-and-flare cuffs"),
}
COLLAR_WORDS = {
    "turtleneck": ("turtleneck", "turtleneck collar", "roll neck"),
    "lapel": ("lapel collar", "lapels", "notched lapel collar"),
    "hood": ("hood", "attached hood"),
}
NECKLINE_WORDS = {
    "round": ("round", "crew"),
    "scoop": ("scoop",),
    "wavy": ("wavy",),
    "curved": ("curved", "u-shaped"),
    "V": ("V", "v-shaped"),
    "square": ("square",),
    "trapezoid": ("trapezoid", "trapeze"),
}
WAISTBAND_WORDS = {"straight": ("straight", "flat"), "fitted": ("fitted", "contoured", "curved")}
WAISTBAND_WIDTH_WORDS = {"narrow": ("narrow", "thin"), "regular": ("regular", "medium"), "wide": ("wide", "broad")}
HEM_POSITIONS = {  # where a skirt's or pants' hem falls on the body, for the tailor's notes
    "mini": ("hem high on the thigh",),
    "short": ("hem at the upper thigh",),
    "above knee": ("hem at mid-thigh", "hem above the knee"),
    "knee length": ("hem at the knee",),
    "below knee": ("hem just below the knee",),
    "mid calf": ("hem at mid-calf",),
    "high ankle": ("hem above the ankle", "hem at the lower calf"),
    "ankle length": ("hem at the ankle",),
}
SLIT_WORDS = ("a slit", "a split", "a slit at the hem", "a cut-out slit")
CASUAL_OPENERS = ("", "", "cute", "simple", "elegant", "everyday", "chic", "classic", "pretty", "minimal")

# The paper's own words (its "shirt length" ranges name the top by its length)
PAPER_SHIRT = {"cropped": "short shirt", "hip length": "shirt", "tunic length": "long shirt",
               "knee length": "knee length shirt dress", "maxi length": "long shirt dress"}
PAPER_SLEEVE = {"short": "short sleeve", "elbow length": "elbow length sleeve", "three quarter": "three quarter sleeve",
                "long": "long sleeve"}
PAPER_LENGTH = {"mini": "mini", "short": "short", "above knee": "above knee length", "knee length": "knee length",
                "below knee": "below knee length", "mid calf": "midi length", "high ankle": "high ankle length",
                "ankle length": "ankle length"}
PAPER_PANTS_LENGTH = {**PAPER_LENGTH, "mid calf": "mid calf length", "ankle length": "full length"}
PAPER_CUFFS = {"band": "band cuffs", "flared": "flared cuffs", "band and flare": "band and flare cuffs"}


# ---------------------------------------------------------------------------------------------------------
# Phrases
# ---------------------------------------------------------------------------------------------------------


def _article(phrase: str) -> str:
    return ("an " if phrase[:1].lower() in "aeiou" and not phrase.lower().startswith("u-") else "a ") + phrase


def _bare(phrase: str) -> str:
    """The phrase without its leading article."""
    return re.sub(r"^(a|an) ", "", phrase)


def _join(items: Sequence[str]) -> str:
    items = [i for i in items if i]
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _is_shirt_dress(a: GarmentAttributes) -> bool:
    return a.kind == "dress" and a.bottom == NONE


def _sleeve_phrase(length: str | None, cuffs: str | None, rng: random.Random, plural: bool = True) -> str:
    """'long sleeves with banded cuffs', 'no sleeves'... ('' when unknown)."""
    if length is None:
        return ""
    if length == "sleeveless":
        return rng.choice(("no sleeves", "no sleeves at all")) if plural else "no sleeve"
    phrase = f"{rng.choice(SLEEVE_LENGTH_WORDS[length])} sleeve{'s' if plural else ''}"
    if cuffs not in (None, NONE):
        phrase += f" with {rng.choice(CUFF_WORDS[cuffs])}"
    return phrase


def _neckline_phrases(a: GarmentAttributes, rng: random.Random) -> list[str]:
    """Front and back necklines of a symmetric top: ['a V neckline'], ['a square front neckline', 'a round back neckline']."""
    front = a.neckline if a.collar not in ("turtleneck", "hood") else None  # those collars make their own neckline
    back = a.back_neckline if a.collar == NONE and rng.random() < 0.5 else None
    if front is None:
        return [_article(f"{rng.choice(NECKLINE_WORDS[back])} back neckline")] if back else []
    if back is None:
        return [_article(f"{rng.choice(NECKLINE_WORDS[front])} neckline")]
    if back == front and rng.random() < 0.5:
        return [_article(f"{rng.choice(NECKLINE_WORDS[front])} neckline front and back")]
    return [_article(f"{rng.choice(NECKLINE_WORDS[front])} front neckline"),
            _article(f"{rng.choice(NECKLINE_WORDS[back])} back neckline")]


def _collar_phrase(a: GarmentAttributes, rng: random.Random) -> str:
    if a.collar in (None, NONE):
        return ""
    phrase = rng.choice(COLLAR_WORDS[a.collar])
    return phrase if phrase.endswith("s") else _article(phrase)


def _waistband_phrase(a: GarmentAttributes, rng: random.Random) -> str:
    if a.waistband in (None, NONE):
        return ""
    words = [rng.choice(WAISTBAND_WIDTH_WORDS[a.waistband_width])] if a.waistband_width and rng.random() < 0.7 else []
    words.append(rng.choice(WAISTBAND_WORDS[a.waistband]))
    return _article(" ".join(words) + " waistband")


def _bottom_noun(a: GarmentAttributes, rng: random.Random, with_length: bool = True) -> str:
    """'knee-length pencil skirt', 'capri pants', 'skirt'..."""
    if a.bottom == "pants":
        if with_length and a.bottom_length is not None and rng.random() < 0.7:
            return rng.choice(PANTS_BY_LENGTH[a.bottom_length])
        noun = rng.choice(PANTS_NOUNS)
        if with_length and a.bottom_length == "ankle length":
            noun = f"{rng.choice(('full-length', 'long'))} {noun}"
        return noun
    noun = rng.choice(SKIRT_NOUNS[a.bottom]) if a.bottom in SKIRT_NOUNS else "skirt"
    if with_length and a.bottom_length is not None:
        noun = f"{rng.choice(SKIRT_LENGTH_WORDS[a.bottom_length])} {noun}"
    return noun


def _top_noun(a: GarmentAttributes, rng: random.Random, with_length: bool = True) -> str:
    """'cropped t-shirt', 'fitted top', 'asymmetric fitted blouse', 'strapless fitted top'..."""
    noun = rng.choice(TOP_NOUNS[a.top]) if a.top in TOP_NOUNS else rng.choice(NEUTRAL_TOP_NOUNS)
    words = []
    if a.asymmetric:
        words.append(rng.choice(("asymmetric", "asymmetrical")))
    elif a.strapless:
        words.append("strapless")
    if with_length and a.top_length is not None and a.top_length in TOP_LENGTH_WORDS and not _is_shirt_dress(a):
        words.append(rng.choice(TOP_LENGTH_WORDS[a.top_length]))
    return " ".join(words + [noun])


def _side_clause(a: GarmentAttributes, side: str, rng: random.Random) -> str:
    """What one half of an asymmetric top has: 'strapless', 'long sleeve with band cuffs, a V neckline'."""
    left = side == "left"
    strapless = a.left_strapless if left else a.strapless
    if strapless:
        return "strapless"
    length = a.left_sleeve_length if left else a.sleeve_length
    cuffs = a.left_sleeve_cuffs if left else a.sleeve_cuffs
    neckline = a.left_neckline if left else a.neckline
    items = [_sleeve_phrase(length, cuffs, rng, plural=False)]
    if neckline is not None:
        items.append(_article(f"{rng.choice(NECKLINE_WORDS[neckline])} neckline"))
    return ", ".join(i for i in items if i)


def _top_features(a: GarmentAttributes, rng: random.Random) -> list[str]:
    """'with ...' items of the top: sleeves, necklines, collar (sides of an asymmetric top are separate clauses)."""
    if a.top in (None, NONE):
        return []
    items = [_collar_phrase(a, rng)]
    if not a.asymmetric:
        if not a.strapless and a.sleeve_length != "sleeveless":
            items.append(_sleeve_phrase(a.sleeve_length, a.sleeve_cuffs, rng))
        items += _neckline_phrases(a, rng)
    return [i for i in items if i]


def _bottom_features(a: GarmentAttributes, rng: random.Random) -> list[str]:
    items = [_waistband_phrase(a, rng)]
    if a.slit:
        items.append(rng.choice(SLIT_WORDS))
    if a.bottom == "pants" and a.pant_cuffs not in (None, NONE):
        items.append(f"{rng.choice(CUFF_WORDS[a.pant_cuffs])} on the legs")
    return [i for i in items if i]


def _asymmetric_sides(a: GarmentAttributes, rng: random.Random) -> str:
    """'right side: long sleeve, a V neckline; left side: strapless' ('' for a symmetric top)."""
    if not a.asymmetric:
        return ""
    return "; ".join(f"{side} side: {_side_clause(a, side, rng)}" for side in ("right", "left"))


# ---------------------------------------------------------------------------------------------------------
# Registers
# ---------------------------------------------------------------------------------------------------------


def _core_noun(a: GarmentAttributes, rng: random.Random) -> str:
    """The garment itself: 'knee-length dress with a fitted bodice and a circle skirt', 'mini pencil skirt'..."""
    kind = a.kind or (garment_kind(a.top, a.bottom, a.top_length) if a.top and a.bottom else None)
    if kind == "dress" and a.bottom == NONE:  # a long shirt worn as a dress
        length = {"knee length": "knee-length", "maxi length": rng.choice(("maxi", "ankle-length"))}.get(a.top_length, "")
        adjective = rng.choice(("asymmetric", "asymmetrical")) if a.asymmetric else "loose" if rng.random() < 0.3 else ""
        return " ".join(w for w in (adjective, length, "shirt dress") if w)
    if kind in ("dress", "jumpsuit"):
        noun = rng.choice(DRESS_NOUNS if kind == "dress" else JUMPSUIT_NOUNS)
        if kind == "dress" and a.bottom_length is not None and rng.random() < 0.6:
            noun = f"{rng.choice(SKIRT_LENGTH_WORDS[a.bottom_length])} {noun}"
            bottom = _bottom_noun(a, rng, with_length=False)
        else:
            bottom = _bottom_noun(a, rng)
        bodice = _bodice(a, rng)
        return f"{noun} with {bodice} and {_article(bottom) if a.bottom != 'pants' else bottom}"
    if kind == "top":
        return _top_noun(a, rng)
    if kind in ("skirt", "pants"):
        return _bottom_noun(a, rng)
    return "garment"


def _bodice(a: GarmentAttributes, rng: random.Random) -> str:
    """The top part of a dress or jumpsuit: 'a fitted bodice', 'an asymmetric loose top'."""
    words = []
    if a.asymmetric:
        words.append(rng.choice(("asymmetric", "asymmetrical")))
    elif a.strapless:
        words.append("strapless")
    if a.top in BODICE_WORDS:
        words.append(rng.choice(BODICE_WORDS[a.top]))
    words.append(rng.choice(("bodice", "top")))
    return _article(" ".join(words))


def _casual(a: GarmentAttributes, rng: random.Random, keep: Callable[[], bool] = lambda: True) -> str:
    """'A chic knee-length dress with a fitted bodice and a circle skirt, long sleeves and a V neckline.'"""
    core = _core_noun(a, rng)
    features = [f for f in _top_features(a, rng) + _bottom_features(a, rng) if keep()]
    rng.shuffle(features)
    opener = rng.choice(CASUAL_OPENERS)
    if a.sleeve_length == "sleeveless" and not a.asymmetric and not a.strapless and keep():
        if rng.random() < 0.6:
            opener = f"{opener} sleeveless"
        else:
            features.append("no sleeves")
    text = f"{opener} {core}".strip()
    text = rng.choice(("a pair of ", "")) + text if a.kind == "pants" else _article(text)  # pants nouns are plural
    if features:
        text += rng.choice((", with ", " with ", ", featuring ", "; it has ", ", plus ")) + _join(features)
    sides = _asymmetric_sides(a, rng) if keep() else ""
    if sides:
        text += f" ({sides})"
    text = text[0].upper() + text[1:]
    return text + rng.choice((".", "", "."))


def _partial(a: GarmentAttributes, rng: random.Random) -> str:
    """A casual caption that keeps each feature with probability one half."""
    return _casual(a, rng, keep=lambda: rng.random() < 0.5)


def _tailor(a: GarmentAttributes, rng: random.Random) -> str:
    """A tailor's notes: 'Fitted bodice, long sleeves, banded cuffs, V neckline; circle skirt, hem at mid-thigh, wide
    fitted waistband.'"""
    parts = []
    if a.top not in (None, NONE):
        if _is_shirt_dress(a):
            top = _core_noun(a, rng)
        elif a.kind in ("dress", "jumpsuit"):
            top = _bare(_bodice(a, rng))
        else:
            top = _top_noun(a, rng)
        notes = [top]
        if a.asymmetric:
            notes.append(_asymmetric_sides(a, rng))
        else:
            if not a.strapless and a.sleeve_length is not None:
                notes.append("sleeveless" if a.sleeve_length == "sleeveless" else _sleeve_phrase(a.sleeve_length, None, rng))
                if a.sleeve_cuffs not in (None, NONE) and a.sleeve_length != "sleeveless":
                    notes.append(rng.choice(CUFF_WORDS[a.sleeve_cuffs]))
            notes += [_bare(n) for n in _neckline_phrases(a, rng)]
        collar = _collar_phrase(a, rng)
        if collar:
            notes.append(_bare(collar))
        parts.append(", ".join(notes))
    if a.bottom not in (None, NONE):
        notes = [_bottom_noun(a, rng, with_length=False) if a.bottom != "pants" else rng.choice(PANTS_NOUNS)]
        if a.bottom_length is not None:
            notes.append(rng.choice(HEM_POSITIONS[a.bottom_length]))
        if a.bottom == "pants" and a.pant_cuffs not in (None, NONE):
            notes.append(rng.choice(CUFF_WORDS[a.pant_cuffs]))
        if a.slit:
            notes.append(rng.choice(("slit", "with a slit")))
        parts.append(", ".join(notes))
    band = _waistband_phrase(a, rng)
    if band:
        parts.append(_bare(band))
    text = "; ".join(parts)
    return text[0].upper() + text[1:] + "."


def _technical(a: GarmentAttributes, rng: random.Random) -> str:
    """A spec sheet: 'Top: fitted shirt, waist length. Sleeves: long, banded cuffs. Neckline: V. ...'"""
    lines = []
    if a.top not in (None, NONE):
        top = {"shirt": rng.choice(("loose shirt", "relaxed shirt")), "fitted shirt": "fitted shirt"}.get(a.top, "shirt")
        if a.asymmetric:
            top = f"asymmetric {top}"
        if a.top_length is not None:
            top += f", {a.top_length}"
        lines.append(f"{rng.choice(('Top', 'Bodice', 'Upper'))}: {top}")
        if a.asymmetric:
            lines.append(_asymmetric_sides(a, rng).replace("right side", "Right side").replace("; left side", ". Left side"))
        else:
            if a.strapless:
                lines.append("Strapless")
            elif a.sleeve_length is not None:
                if a.sleeve_length == "sleeveless":
                    lines.append("Sleeves: none")
                else:
                    sleeve = SLEEVE_LENGTH_WORDS[a.sleeve_length][0]
                    if a.sleeve_cuffs not in (None, NONE):
                        sleeve += f", {CUFF_WORDS[a.sleeve_cuffs][0]}"
                    lines.append(f"Sleeves: {sleeve}")
            if a.neckline is not None and a.collar not in ("turtleneck", "hood"):
                neck = f"Neckline: {NECKLINE_WORDS[a.neckline][0]} front"
                if a.back_neckline is not None and a.collar == NONE:
                    neck += f", {NECKLINE_WORDS[a.back_neckline][0]} back"
                lines.append(neck)
        if a.collar is not None:
            lines.append(f"Collar: {'none' if a.collar == NONE else COLLAR_WORDS[a.collar][0]}")
    if a.waistband is not None and (a.waistband != NONE or rng.random() < 0.5):
        band = "none" if a.waistband == NONE else WAISTBAND_WORDS[a.waistband][0]
        if a.waistband_width and a.waistband != NONE:
            band += f", {WAISTBAND_WIDTH_WORDS[a.waistband_width][0]}"
        lines.append(f"Waistband: {band}")
    if a.bottom not in (None, NONE):
        noun = "pants" if a.bottom == "pants" else SKIRT_NOUNS[a.bottom][0]
        if a.bottom_length is not None:
            noun += f", {(PAPER_PANTS_LENGTH if a.bottom == 'pants' else PAPER_LENGTH)[a.bottom_length]}"
        if a.slit is not None:
            noun += ", with a slit" if a.slit else ", no slit"
        if a.bottom == "pants" and a.pant_cuffs not in (None, NONE):
            noun += f", {CUFF_WORDS[a.pant_cuffs][0]}"
        lines.append(f"{rng.choice(('Bottom', 'Lower'))}: {noun}")
    kind = {"dress": "Dress. ", "jumpsuit": "Jumpsuit. "}.get(a.kind or "", "")
    if _is_shirt_dress(a):
        kind = "Shirt dress. "
    return kind + ". ".join(lines) + "."


def _paper_side(a: GarmentAttributes, side: str) -> str:
    """One half of an asymmetric top in the paper's words: 'long sleeve, band cuffs, front V neckline', 'strapless'."""
    left = side == "left"
    if a.left_strapless if left else a.strapless:
        return "strapless"
    length, cuffs = (a.left_sleeve_length, a.left_sleeve_cuffs) if left else (a.sleeve_length, a.sleeve_cuffs)
    neckline = a.left_neckline if left else a.neckline
    items = ["sleeveless" if length == "sleeveless" else PAPER_SLEEVE.get(length, "")]
    if cuffs not in (None, NONE) and length != "sleeveless":
        items.append(PAPER_CUFFS[cuffs])
    if neckline is not None:
        items.append(f"front {NECKLINE_WORDS[neckline][0]} neckline")
    return ", ".join(i for i in items if i)


def _canonical(a: GarmentAttributes, rng: random.Random) -> str:
    """The paper's form: 'Upper garment: fitted shirt, long sleeve, band cuffs, front V neckline and back round
    neckline; Lower garment: knee length pencil skirt with slit.'"""
    parts = []
    if a.top not in (None, NONE):
        if a.top == "fitted shirt":
            shirt = "fitted shirt"
        else:
            shirt = PAPER_SHIRT.get(a.top_length, "shirt") if a.top_length else "shirt"
        if a.strapless and not a.asymmetric:
            shirt = f"strapless {shirt}"
        items = [("asymmetrical " if a.asymmetric else "") + shirt]
        if a.collar not in (None, NONE):
            items.append(COLLAR_WORDS[a.collar][0])
        if a.asymmetric:
            items.append("; ".join(f"{side}: {_paper_side(a, side)}" for side in ("right", "left")))
        else:
            if not a.strapless and a.sleeve_length is not None:
                items.append("sleeveless" if a.sleeve_length == "sleeveless" else PAPER_SLEEVE[a.sleeve_length])
                if a.sleeve_cuffs not in (None, NONE):
                    items.append(PAPER_CUFFS[a.sleeve_cuffs])
            necks = []
            if a.neckline is not None and a.collar not in ("turtleneck", "hood"):
                necks.append(f"front {NECKLINE_WORDS[a.neckline][0]} neckline")
            if a.back_neckline is not None and a.collar == NONE:
                necks.append(f"back {NECKLINE_WORDS[a.back_neckline][0]} neckline")
            if necks:
                items.append(" and ".join(necks))
        parts.append("Upper garment: " + ", ".join(items))
    if a.waistband not in (None, NONE):
        width = {"narrow": "narrow ", "wide": "wide ", "regular": ""}.get(a.waistband_width or "regular", "")
        parts.append(f"Waistband: {width}{a.waistband} waistband")
    if a.bottom not in (None, NONE):
        words = PAPER_PANTS_LENGTH if a.bottom == "pants" else PAPER_LENGTH
        bottom = (f"{words[a.bottom_length]} " if a.bottom_length else "") + a.bottom
        if a.slit:
            bottom += " with slit"
        if a.bottom == "pants" and a.pant_cuffs not in (None, NONE):
            bottom += f" with {PAPER_CUFFS[a.pant_cuffs]}"
        parts.append(f"Lower garment: {bottom}")
    return "; ".join(parts) + "."


REGISTERS: tuple[tuple[Callable[[GarmentAttributes, random.Random], str], float], ...] = (
    (_canonical, 0.12), (_casual, 0.35), (_partial, 0.23), (_technical, 0.15), (_tailor, 0.15),
)


def describe(attributes: GarmentAttributes, seed: int) -> str:
    """One caption of a garment, fixed by the seed: a register, its words and order drawn from `random.Random(seed)`."""
    rng = random.Random(seed)
    register = rng.choices([r for r, _ in REGISTERS], weights=[w for _, w in REGISTERS])[0]
    if attributes.top is None or attributes.bottom is None:
        register = _partial if register is _partial else _casual  # the structured registers list the parts a garment has
    return re.sub(r"\s+", " ", register(attributes, rng)).strip()


def spec_sheet(attributes: GarmentAttributes, seed: int = 0) -> str:
    """The spec-sheet caption of a garment ('Shirt dress. Top: loose shirt, knee length. Sleeves: short. ...'): the
    register that states every part and length it knows, so a prompt written from a reading loses nothing."""
    return re.sub(r"\s+", " ", _technical(attributes, random.Random(seed))).strip()


def caption_variants(attributes: GarmentAttributes, seed: int, n: int) -> list[str]:
    """n captions of a garment, fixed by the seed: the paper's form first, then distinct paraphrases.

    Repeats only where the garment has fewer than n phrasings (a plain skirt has few).
    """
    rng = random.Random(seed)
    complete = attributes.top is not None and attributes.bottom is not None
    captions = [_canonical(attributes, rng) if complete else describe(attributes, seed)][:n]
    tries = 0
    while len(captions) < n and tries < 20 * n:
        tries += 1
        text = describe(attributes, rng.randrange(2**31))
        if text not in captions:
            captions.append(text)
    distinct = len(captions)
    return captions + [captions[k % distinct] for k in range(n - distinct)]


# ---------------------------------------------------------------------------------------------------------
# Reading prompts
# ---------------------------------------------------------------------------------------------------------

# Words users write beside the tables' own (never generated, so they cannot make a caption contradict itself)
_USER_SLEEVES = {"short": ("cap",), "long": ("full",)}
_USER_SKIRT_LENGTHS = {"ankle length": ("floor-length",)}
_USER_SKIRTS = {"circle skirt": ("skater skirt",), "asymmetric circle skirt": ("hi-lo skirt", "asymmetrical circle skirt"),
                "multi-level skirt": ("layered tiered skirt",)}
_USER_PANTS_LENGTHS = {"short": ("hot pants",), "mid calf": ("capri",), "ankle length": ("full length", "long")}
_SIDE_FIELDS = ("sleeve_length", "sleeve_cuffs", "neckline", "strapless")


def _alternatives(words) -> str:
    """A regex alternation of phrases, longest first, with a space and a hyphen interchangeable."""
    ordered = sorted(set(words), key=len, reverse=True)
    return "|".join(re.escape(w.lower()).replace(r"\ ", "[ -]").replace(r"\-", "[ -]") for w in ordered)


def _lookup(table: dict[str, Sequence[str]], *extra: dict[str, Sequence[str]]) -> dict[str, str]:
    """phrase (normalised) -> value."""
    out: dict[str, str] = {}
    for t in (table, *extra):
        for value, words in t.items():
            for w in words:
                out.setdefault(_normal(w), value)
    return out


def _normal(phrase: str) -> str:
    return re.sub(r"[ -]+", " ", phrase.lower()).strip()


_SKIRT_LENGTH_OF = _lookup(SKIRT_LENGTH_WORDS, {v: (w,) for v, w in PAPER_LENGTH.items()}, _USER_SKIRT_LENGTHS)
_TOP_LENGTH_OF = _lookup(TOP_LENGTH_WORDS)
_SLEEVE_OF = _lookup(SLEEVE_LENGTH_WORDS, _USER_SLEEVES)
_CUFF_OF = _lookup(CUFF_WORDS, {v: (w,) for v, w in PAPER_CUFFS.items()})
_COLLAR_OF = _lookup(COLLAR_WORDS, {"turtleneck": ("turtle neck", "polo neck", "funnel neck"), "hood": ("hooded", "hoodie")})
_NECKLINE_OF = _lookup(NECKLINE_WORDS)
_WAISTBAND_OF = _lookup(WAISTBAND_WORDS)
_WIDTH_OF = _lookup(WAISTBAND_WIDTH_WORDS)
_SKIRT_OF = _lookup(SKIRT_NOUNS, _USER_SKIRTS)
_PANTS_OF = _lookup(PANTS_BY_LENGTH)
_PANTS_LENGTH_OF = _lookup({**{v: SKIRT_LENGTH_WORDS[v] for v in SKIRT_LENGTH_WORDS if v not in ("mini", "ankle length")},
                            "ankle length": ("ankle-length", "full-length")},
                           {v: (w,) for v, w in PAPER_PANTS_LENGTH.items() if v != "mini"}, _USER_PANTS_LENGTHS)
_TOP_TYPE_OF = _lookup(TOP_NOUNS)
_HEM_OF = _lookup(HEM_POSITIONS)

_SLEEVE_WORD = r"sleeve[sd]?"
_PANTS_WORD = r"pants|trousers|slacks|shorts|capris|jeans|leggings|legs"
_TOP_WORD = r"shirt|top|tee|t[ -]shirt|blouse|bodice|tunic|sweater|sweatshirt|tank|camisole|hoodie"


class _Reading:
    """Fields read so far from a prompt: the first reading of a field wins; a side's reading wins over a general one."""

    def __init__(self):
        self.fields: dict[str, object] = {}
        self.nouns: set[str] = set()  # "top", "skirt", "pants", "dress", "jumpsuit", "shirt dress" seen

    def set(self, name: str, value, side: str | None = None) -> None:
        """Record a field; a side field read outside a side's clause holds for both halves."""
        if name not in _SIDE_FIELDS:
            self.fields.setdefault(name, value)
        elif side is not None:
            self.fields[name if side == "right" else f"left_{name}"] = value
        else:
            self.fields.setdefault(name, value)
            self.fields.setdefault(f"left_{name}", value)


def _cuff_owner(text: str, start: int, end: int) -> str | None:
    """Whether a cuff phrase belongs to the sleeves or the pant legs: 'on the legs', else the nearest noun before it."""
    if re.match(r"\s*(on|at) the (legs|ankles|hems of the legs)", text[end:]):
        return "pant_cuffs"
    before = text[:start]
    sleeve = max((m.end() for m in re.finditer(_SLEEVE_WORD, before)), default=-1)
    legs = max((m.end() for m in re.finditer(rf"\b({_PANTS_WORD})\b", before)), default=-1)
    if sleeve < 0 and legs < 0:
        return None
    return "sleeve_cuffs" if sleeve > legs else "pant_cuffs"


# Readers take (match, reading, side, the stretch's text before blanking) and record what the match states.
_Reader = Callable[[re.Match, _Reading, "str | None", str], None]


def _states(name: str, value) -> _Reader:
    """A reader that records one fixed value (a side's own when read in its clause)."""
    return lambda m, r, side, text: r.set(name, value, side)


def _read_value(name: str, table: dict[str, str], group: str, sided: bool = False) -> _Reader:
    """A reader that looks the match's group up in a phrase table; nothing when the group did not match."""
    def read(m: re.Match, r: _Reading, side: str | None, text: str) -> None:
        if m[group]:
            r.set(name, table[_normal(m[group])], side if sided else None)
    return read


def _both(*readers: _Reader) -> _Reader:
    def read(m: re.Match, r: _Reading, side: str | None, text: str) -> None:
        for reader in readers:
            reader(m, r, side, text)
    return read


def _noun(kind: str) -> _Reader:
    return lambda m, r, side, text: r.nouns.add(kind)


def _read_collar(m: re.Match, r: _Reading, side: str | None, text: str) -> None:
    r.set("collar", _COLLAR_OF[_normal(m["c"])])
    if _normal(m["c"]) == "hoodie":
        r.nouns.add("top")


def _read_cuffs(m: re.Match, r: _Reading, side: str | None, text: str) -> None:
    owner = _cuff_owner(text, m.start(), m.end())
    if owner is not None:
        r.set(owner, _CUFF_OF[_normal(m["c"])], side if owner == "sleeve_cuffs" else None)


def _read_neckline(m: re.Match, r: _Reading, side: str | None, text: str) -> None:
    shape = _NECKLINE_OF[_normal(m["n"])]
    back = "back" in (m["pos"], m["at"])
    if back or m["both"]:
        r.set("back_neckline", shape)
    if not back:
        r.set("neckline", shape, side)


def _read_shirt_dress(m: re.Match, r: _Reading, side: str | None, text: str) -> None:
    r.nouns.add("shirt dress")
    if m["l"]:
        r.set("top_length", "knee length" if _normal(m["l"]) == "knee length" else "maxi length")


def _read_skirt(m: re.Match, r: _Reading, side: str | None, text: str) -> None:
    r.nouns.add("skirt")
    if _normal(m["s"]) in _SKIRT_OF:
        r.set("bottom", _SKIRT_OF[_normal(m["s"])])
    if m["l"]:
        r.set("bottom_length", _SKIRT_LENGTH_OF[_normal(m["l"])])


def _read_top(m: re.Match, r: _Reading, side: str | None, text: str) -> None:
    r.nouns.add("top")
    noun = _normal(m["n"])
    if noun in _TOP_TYPE_OF:
        r.set("top", _TOP_TYPE_OF[noun])
    elif m["mod"]:
        r.set("top", "shirt" if _normal(m["mod"]) in ("loose", "relaxed", "boxy") else "fitted shirt")
    length = _normal(m["l"]) if m["l"] else {"crop top": "cropped", "tunic": "tunic length"}.get(noun)
    if length in ("short", "long") and not noun.endswith("shirt"):
        return  # only the paper's "short shirt" and "long shirt" name a top's length with these words
    if length:
        r.set("top_length", {"short": "cropped", "long": "tunic length"}.get(length) or _TOP_LENGTH_OF[length])


# Rules in order; patterns see lower-case text, and each match is blanked out before the next rule, so that a
# word is read once ("fitted waistband" never makes a fitted top, "long sleeves" never a long skirt)
_GAP = r"(?:[a-z/'-]+[ ]){0,2}?"  # up to two other words between a modifier and its noun
_CUFF = rf"(?P<c>{_alternatives(_CUFF_OF)})"
_RULES: list[tuple[str, _Reader]] = [
    # absent parts
    (r"\b(sleeveless|no sleeves?( at all)?|without sleeves|sleeves?: none)\b", _states("sleeve_length", "sleeveless")),
    (r"\b(no waistband|without a waistband|waistband: none)\b", _states("waistband", NONE)),
    (r"\b(collarless|no collar|collar: none)\b", _states("collar", NONE)),
    (r"\b(no hood|without a hood|hoodless)\b", _states("hood", False)),
    (r"\b(no slit|without a slit|no split)\b", _states("slit", False)),
    # collars, before necklines ("turtleneck", "roll neck")
    (rf"\b(?P<c>{_alternatives(_COLLAR_OF)})\b", _read_collar),
    # sleeves with the cuffs that end them, then other cuffs by the nearest sleeve or pant leg
    (rf"\b(?P<l>{_alternatives(_SLEEVE_OF)})[ -](?:length[ -])?(?:{_SLEEVE_WORD})\b(?: with {_CUFF})?",
     _both(_read_value("sleeve_length", _SLEEVE_OF, "l", sided=True), _read_value("sleeve_cuffs", _CUFF_OF, "c", sided=True))),
    (rf"\bsleeves?: (?P<l>{_alternatives(_SLEEVE_OF)})(?:, {_CUFF})?",
     _both(_read_value("sleeve_length", _SLEEVE_OF, "l", sided=True), _read_value("sleeve_cuffs", _CUFF_OF, "c", sided=True))),
    (rf"\b{_CUFF}\b", _read_cuffs),
    # necklines: "a V neckline", "a round back neckline", "front square neckline", "Neckline: V front, round back"
    (rf"\b(?:(?P<pos>front|back) )?(?P<n>{_alternatives(_NECKLINE_OF)})[ -](?:(?P<at>front|back) )?(?:neckline|neck)\b"
     r"(?P<both> front and back)?", _read_neckline),
    (rf"\bneckline: (?P<f>{_alternatives(_NECKLINE_OF)}) front(?:, (?P<b>{_alternatives(_NECKLINE_OF)}) back)?",
     _both(_read_value("neckline", _NECKLINE_OF, "f", sided=True), _read_value("back_neckline", _NECKLINE_OF, "b"))),
    # waistband: "Waistband: straight, narrow", "a wide fitted waistband"
    (rf"\bwaistband: (?P<k>{_alternatives(_WAISTBAND_OF)})(?:, (?P<w>{_alternatives(_WIDTH_OF)}))?",
     _both(_read_value("waistband", _WAISTBAND_OF, "k"), _read_value("waistband_width", _WIDTH_OF, "w"))),
    (rf"\b(?:(?P<w>{_alternatives(_WIDTH_OF)}) )?(?:(?P<k>{_alternatives(_WAISTBAND_OF)}) )?waistband\b",
     _both(_read_value("waistband", _WAISTBAND_OF, "k"), _read_value("waistband_width", _WIDTH_OF, "w"))),
    (rf"\b(?P<h>{_alternatives(_HEM_OF)})\b", _read_value("bottom_length", _HEM_OF, "h")),
    (r"\bstrapless\b", _states("strapless", True)),
    (r"\b(slits?|split)\b", _states("slit", True)),
    # garments, longest names first; a length word just before its noun is the garment's length
    (r"\b(jumpsuit|playsuit|romper|catsuit)\b", _noun("jumpsuit")),
    (r"\b(?:(?P<l>knee[ -]length|maxi|ankle[ -]length|long)[ -])?(?:loose[ -]|asymmetric(?:al)?[ -])*shirt[ -]?dress\b",
     _read_shirt_dress),
    (rf"\b(?:(?P<l>{_alternatives(_SKIRT_LENGTH_OF)})[ -]{_GAP})?(?:dress|gown|frock|sundress)\b",
     _both(_noun("dress"), _read_value("bottom_length", _SKIRT_LENGTH_OF, "l"))),
    (rf"\b(?:(?P<l>{_alternatives(_SKIRT_LENGTH_OF)})[ -]{_GAP})?(?P<s>{_alternatives(_SKIRT_OF)}|skirt)\b", _read_skirt),
    (rf"\b(?P<p>{_alternatives(_PANTS_OF)})\b", _both(_noun("pants"), _read_value("bottom_length", _PANTS_OF, "p"))),
    (rf"\b(?:(?P<l>{_alternatives(_PANTS_LENGTH_OF)})[ -]{_GAP})?(?:{_PANTS_WORD.replace('|legs', '')})\b",
     _both(_noun("pants"), _read_value("bottom_length", _PANTS_LENGTH_OF, "l"))),
    # tops: "asymmetric fitted blouse", "cropped t-shirt", "short shirt" (the paper's cropped), "fitted bodice"
    (rf"\basymmetric(?:al)?(?=[ -]{_GAP}(?:{_TOP_WORD})\b)", _states("asymmetric", True)),
    (r"\bone[ -]shoulder\b", _states("asymmetric", True)),
    (rf"\b(?:(?P<l>{_alternatives(_TOP_LENGTH_OF)}|short|long)[ -]{_GAP})?(?P<n>{_alternatives(_TOP_TYPE_OF)}|crop top|"
     rf"(?P<mod>fitted|darted|close[ -]fitting|tailored|loose|relaxed|boxy)[ -](?:{_TOP_WORD})|{_TOP_WORD})\b", _read_top),
]
_COMPILED = [(re.compile(pattern), reader) for pattern, reader in _RULES]
_KEYED_LENGTH = re.compile(r"\b(?P<key>top|bodice|upper(?: garment)?|bottom|lower(?: garment)?):(?P<body>[^.;]*)")


def _read(text: str, reading: _Reading, side: str | None) -> None:
    """Apply every rule to a stretch of prompt, blanking out what each reads (readers see the original text)."""
    original = text
    for pattern, reader in _COMPILED:
        for match in list(pattern.finditer(text)):
            reader(match, reading, side, original)
        text = pattern.sub(lambda mm: " |" + " " * max(0, len(mm.group(0)) - 2), text)  # keeps offsets


def _split_sides(text: str) -> tuple[str, dict[str, list[str]]]:
    """The general text and each side's clauses ('right side: ...;', 'left: ...)'), which name what that half has."""
    sides: dict[str, list[str]] = {"right": [], "left": []}
    general = text
    for m in re.finditer(r"\b(?P<side>right|left)(?: side)?:(?P<body>[^;.)]*)", text):
        sides[m["side"]].append(m["body"])
        general = general.replace(m.group(0), " | ")
    return general, sides


_TOP_LENGTH_KEYED = re.compile(r"\b(waist|hip|tunic|knee|maxi) length\b|\bcropped\b")
_PANTS_IN = re.compile(rf"\b({_PANTS_WORD})\b")
_PANTS_LENGTH_KEYED = re.compile(rf"\b({_alternatives(_PANTS_LENGTH_OF)})\b")
_SKIRT_LENGTH_KEYED = re.compile(rf"\b({_alternatives(_SKIRT_LENGTH_OF)})\b")


def _read_keyed_lengths(text: str, reading: _Reading) -> None:
    """Spec-sheet lengths that follow their part's key: 'Top: loose shirt, hip length', 'Bottom: pants, full length'."""
    for m in _KEYED_LENGTH.finditer(text):
        body = _normal(m["body"])
        if m["key"].startswith(("top", "bodice", "upper")):
            found = _TOP_LENGTH_KEYED.search(body)
            if found:
                reading.set("top_length", "cropped" if found.group(0) == "cropped" else f"{found.group(1)} length")
            continue
        pants = _PANTS_IN.search(body) is not None
        found = (_PANTS_LENGTH_KEYED if pants else _SKIRT_LENGTH_KEYED).search(body)
        if found:
            reading.set("bottom_length", (_PANTS_LENGTH_OF if pants else _SKIRT_LENGTH_OF)[_normal(found.group(1))])


def _settle_kind(reading: _Reading, text: str) -> None:
    """What the garment is, from the nouns read: a top with a bottom is one garment (a dress or a jumpsuit)."""
    fields, nouns = reading.fields, reading.nouns
    if "upper garment:" in text:
        nouns.add("top")
    if "lower garment:" in text and not nouns & {"skirt", "pants"}:
        nouns.add("skirt")
    if "jumpsuit" in nouns:
        fields.setdefault("kind", "jumpsuit")
        fields.setdefault("bottom", "pants")
    elif "shirt dress" in nouns and not nouns & {"skirt", "pants"}:
        fields.update(kind="dress", bottom=NONE)  # a long shirt worn as a dress: no bottom
        fields.setdefault("top", "shirt")
    elif "dress" in nouns:
        fields.setdefault("kind", "dress")
    elif nouns & {"skirt", "pants"}:
        pants = "pants" in nouns and "skirt" not in nouns
        if "top" in nouns:
            fields.setdefault("kind", "jumpsuit" if pants else "dress")
        else:
            fields.setdefault("kind", "pants" if pants else "skirt")
            fields.setdefault("top", NONE)
        if pants:
            fields.setdefault("bottom", "pants")
    elif "top" in nouns:
        fields.setdefault("kind", "top")
        fields.setdefault("bottom", NONE)


def prompt_attributes(text: str) -> GarmentAttributes:
    """The attributes a prompt states, by keyword rules over the caption tables' words and their synonyms."""
    lowered = " " + re.sub(r"[\u2010-\u2015]", "-", text.lower()) + " "
    reading = _Reading()
    _read_keyed_lengths(lowered, reading)
    general, sides = _split_sides(lowered)
    for side, clauses in sides.items():
        for clause in clauses:
            _read(clause, reading, side)
    _read(general, reading, None)
    _settle_kind(reading, lowered)
    fields = reading.fields
    if sides["right"] or sides["left"]:
        fields.setdefault("asymmetric", True)
    if "collar" in fields:
        fields.setdefault("hood", fields["collar"] == "hood")
    if fields.get("bottom") == "pants":
        fields.pop("slit", None)  # slits are a skirt's
    return GarmentAttributes(**{k: v for k, v in fields.items() if v is not None})
