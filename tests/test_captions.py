"""Captions and prompts: varied, deterministic paraphrases that never say what their garment is not."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from conftest import GARMENTCODEDATA, needs_shared_data

from model_export.data import find_samples
from service.conditions import attributes as vocabulary
from service.conditions.attributes import NONE, GarmentAttributes, design_attributes
from service.conditions.captions import (
    COLLAR_WORDS,
    CUFF_WORDS,
    HEM_POSITIONS,
    NECKLINE_WORDS,
    PAPER_SHIRT,
    SKIRT_LENGTH_WORDS,
    SKIRT_NOUNS,
    SLEEVE_LENGTH_WORDS,
    TOP_LENGTH_WORDS,
    TOP_NOUNS,
    WAISTBAND_WIDTH_WORDS,
    WAISTBAND_WORDS,
    caption_variants,
    describe,
    prompt_attributes,
)

SEEDS = range(16)
TOKENIZER = Path(__file__).resolve().parents[1] / "service" / "models" / "text_tokenizer.json"


@pytest.fixture(scope="module")
def garments() -> list[tuple[str, GarmentAttributes]]:
    return [(s.sample_id, design_attributes(s.load_design())) for s in find_samples(GARMENTCODEDATA)]


@pytest.fixture(scope="module")
def captioned(garments) -> list[tuple[str, GarmentAttributes, list[str]]]:
    """Every real garment with its captions for 16 seeds and its 8 variants of seed 0."""
    return [(i, a, [describe(a, s) for s in SEEDS] + caption_variants(a, 0, 8)) for i, a in garments]


def rich_garment() -> GarmentAttributes:
    return GarmentAttributes(kind="dress", top="fitted shirt", bottom="pencil skirt", waistband="fitted",
                             waistband_width="narrow", top_length="waist length", bottom_length="mid calf",
                             sleeve_length="long", left_sleeve_length="long", sleeve_cuffs="band", left_sleeve_cuffs="band",
                             collar=NONE, hood=False, neckline="V", left_neckline="V", back_neckline="round",
                             strapless=False, left_strapless=False, asymmetric=False, slit=True)


# ---------------------------------------------------------------------------------------------------------
# Real data
# ---------------------------------------------------------------------------------------------------------


@needs_shared_data
def test_garments_have_at_least_8_distinct_phrasings_over_16_seeds_on_average(garments):
    distinct = [len({describe(a, s) for s in SEEDS}) for _, a in garments]
    print(f"\ndistinct captions over 16 seeds: mean {np.mean(distinct):.2f}, min {min(distinct)} ({len(garments)} garments)")
    assert np.mean(distinct) >= 8


@needs_shared_data
def test_a_captions_prompt_reading_never_contradicts_its_garment(captioned):
    contradictions = []
    for sample_id, a, captions in captioned:
        truth = a.known()
        for caption in captions:
            for name, value in prompt_attributes(caption).known().items():
                if truth.get(name) != value:  # also a field the garment does not have
                    contradictions.append((sample_id, name, truth.get(name), value, caption))
    assert not contradictions, contradictions[:5]


def _other_phrases(table: dict, own: set, template: str) -> list[str]:
    """Regexes of the table's words for every value the garment does not have."""
    return [template.format(re.escape(w.lower()).replace(r"\-", "[ -]").replace(r"\ ", "[ -]"))
            for value, words in table.items() if value not in own for w in words]


def _mentions(text: str, patterns: list[str]) -> list[str]:
    return [p for p in patterns if re.search(p, text)]


@needs_shared_data
def test_captions_never_name_another_value_of_an_attribute(captioned):
    """Parse-free: e.g. a sleeveless garment never yields 'long sleeves', a circle skirt never 'pencil skirt'."""
    wrong = []
    for sample_id, a, captions in captioned:
        sleeves = {a.sleeve_length, a.left_sleeve_length}
        necklines = {a.neckline, a.left_neckline, a.back_neckline}
        forbidden = _other_phrases(SLEEVE_LENGTH_WORDS, sleeves, r"\b{}[ -](?:length[ -])?sleeve")
        forbidden += _other_phrases(NECKLINE_WORDS, necklines, r"\b{}[ -](?:front |back )?neck")
        forbidden += _other_phrases(WAISTBAND_WORDS, {a.waistband}, r"\b{} waistband")
        forbidden += _other_phrases(HEM_POSITIONS, {a.bottom_length}, r"\b{}\b")
        if sleeves <= {"sleeveless", None}:
            forbidden.append(r"sleeve[sd]?\b(?<!no sleeve)(?<!no sleeves)(?!: none)")
        if "sleeveless" not in sleeves:
            forbidden.append(r"sleeveless|no sleeve")
        if not (a.strapless or a.left_strapless):
            forbidden.append(r"strapless")
        if not a.slit:
            forbidden.append(r"(?<!no )\b(slit|split)")
        if not a.hood:
            forbidden.append(r"\bhood")
        for caption in captions:
            text = caption.lower()
            for own in SKIRT_NOUNS.get(a.bottom, ()) + COLLAR_WORDS.get(a.collar, ()):
                text = text.replace(own.lower(), " ")  # 'asymmetric circle skirt' holds 'circle skirt'
            found = _mentions(text, forbidden + _other_phrases(SKIRT_NOUNS, {a.bottom}, r"\b{}\b")
                              + _other_phrases(COLLAR_WORDS, {a.collar}, r"\b{}\b"))
            if found:
                wrong.append((sample_id, found, caption))
    assert not wrong, wrong[:5]


@needs_shared_data
def test_every_caption_fits_the_text_encoders_128_word_pieces(captioned):
    pytest.importorskip("tokenizers")
    from service.inference.text_encoder import TEXT_TOKENS, load_tokenizer

    tokenizer = load_tokenizer(TOKENIZER, max_tokens=1024)
    longest = max(len(tokenizer.encode(c).ids) for _, _, captions in captioned for c in captions)
    print(f"\nlongest caption: {longest} word pieces")
    assert longest <= TEXT_TOKENS


# ---------------------------------------------------------------------------------------------------------
# Hand-made
# ---------------------------------------------------------------------------------------------------------


def test_every_attribute_value_has_words():
    assert set(TOP_NOUNS) == set(vocabulary.TOPS)
    assert set(SKIRT_NOUNS) | {"pants"} == set(vocabulary.BOTTOMS)
    assert set(SKIRT_LENGTH_WORDS) == set(HEM_POSITIONS) == set(vocabulary.BOTTOM_LENGTHS)
    assert set(TOP_LENGTH_WORDS) == set(vocabulary.TOP_LENGTHS) == set(PAPER_SHIRT) | {"waist length"}
    assert set(SLEEVE_LENGTH_WORDS) | {"sleeveless"} == set(vocabulary.SLEEVE_LENGTHS)
    assert set(CUFF_WORDS) == set(vocabulary.CUFFS) and set(COLLAR_WORDS) == set(vocabulary.COLLARS)
    assert set(NECKLINE_WORDS) == set(vocabulary.NECKLINES)
    assert set(WAISTBAND_WORDS) == set(vocabulary.WAISTBANDS) and set(WAISTBAND_WIDTH_WORDS) == set(vocabulary.WAISTBAND_WIDTHS)


def test_describe_is_fixed_by_its_seed_and_varies_with_it():
    a = rich_garment()
    assert describe(a, 3) == describe(a, 3)
    assert len({describe(a, s) for s in SEEDS}) >= 12


def test_caption_variants_open_with_the_papers_form_then_distinct_paraphrases():
    a = rich_garment()
    variants = caption_variants(a, 11, 8)
    assert variants == caption_variants(a, 11, 8) and len(variants) == 8 == len(set(variants))
    assert variants[0] == ("Upper garment: fitted shirt, long sleeve, band cuffs, front V neckline and back round neckline; "
                           "Waistband: narrow fitted waistband; Lower garment: midi length pencil skirt with slit.")
    assert caption_variants(GarmentAttributes(kind="skirt", top=NONE, bottom="straight skirt"), 0, 30)[29]  # repeats when few


def test_a_sleeveless_garment_never_yields_sleeve_lengths():
    a = GarmentAttributes(kind="top", top="shirt", bottom=NONE, top_length="cropped", sleeve_length="sleeveless",
                          left_sleeve_length="sleeveless", collar=NONE, neckline="square", left_neckline="square")
    for s in range(200):
        text = describe(a, s).lower()
        assert not re.search(r"\b(short|long|elbow|three-quarter|3/4|half|full)[ -](length[ -])?sleeve", text), text


def test_unknown_attributes_are_never_mentioned():
    a = GarmentAttributes(kind="skirt", bottom_length="mini")
    for s in SEEDS:
        text = describe(a, s).lower()
        assert "skirt" in text and not re.search(r"waistband|slit|sleeve|pencil|circle|neckline", text), text
        assert prompt_attributes(text).bottom_length == "mini"
    assert describe(GarmentAttributes(), 0)


@pytest.mark.parametrize("prompt, expected", [
    ("A cute mini skirt", {"kind": "skirt", "top": NONE, "bottom_length": "mini"}),
    ("knee-length pencil skirt with a slit", {"bottom": "pencil skirt", "bottom_length": "knee length", "slit": True}),
    ("a long-sleeved V-neck tee with a hood", {"kind": "top", "top": "shirt", "sleeve_length": "long", "neckline": "V",
                                               "collar": "hood", "hood": True}),
    ("A fitted top with a high-low skirt and a wide straight waistband",
     {"kind": "dress", "top": "fitted shirt", "bottom": "asymmetric circle skirt", "waistband": "straight",
      "waistband_width": "wide"}),
    ("capri trousers with banded cuffs", {"kind": "pants", "bottom": "pants", "bottom_length": "mid calf", "pant_cuffs": "band"}),
    ("a strapless dress, no waistband, midi tiered skirt",
     {"kind": "dress", "strapless": True, "waistband": NONE, "bottom": "multi-level skirt", "bottom_length": "mid calf"}),
    ("Upper garment: asymmetrical fitted shirt, right: long sleeve, front square neckline; left: strapless; "
     "Lower garment: ankle length circle skirt with slit",
     {"asymmetric": True, "sleeve_length": "long", "neckline": "square", "left_strapless": True,
      "bottom": "circle skirt", "bottom_length": "ankle length", "slit": True}),
    ("a jumpsuit with three-quarter sleeves and full-length trousers",
     {"kind": "jumpsuit", "bottom": "pants", "sleeve_length": "three quarter", "bottom_length": "ankle length"}),
])
def test_prompts_are_read_by_keywords_and_synonyms(prompt, expected):
    read = prompt_attributes(prompt).known()
    assert {k: read.get(k) for k in expected} == expected


def test_a_prompt_says_nothing_it_does_not_state():
    assert prompt_attributes("something nice for summer").known() == {}
    assert "sleeve_length" not in prompt_attributes("a long skirt").known()  # 'long' alone names no length
