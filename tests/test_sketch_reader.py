"""The sketch reader: its labels and readings, the prompt written from a reading, training, export and parity."""

import dataclasses

import numpy as np
import pytest

from service.conditions.attributes import NONE, GarmentAttributes, contradictions, defining_properties
from service.conditions.captions import prompt_attributes, spec_sheet
from service.inference.sketch_reader import (
    HEAD_SIZES, IGNORE, NUM_LOGITS, READER_HEADS, reader_labels, reading_from_logits, split_logits,
)

GARMENTS = {
    "hoodie": GarmentAttributes(kind="top", top="shirt", bottom=NONE, sleeve_length="long", left_sleeve_length="long",
                                collar="hood", hood=True, top_length="hip length", strapless=False, left_strapless=False),
    "tank top": GarmentAttributes(kind="top", top="fitted shirt", bottom=NONE, sleeve_length="sleeveless", left_sleeve_length="sleeveless",
                                  collar=NONE, hood=False, top_length="waist length", strapless=False, left_strapless=False),
    "strapless dress": GarmentAttributes(kind="dress", top="fitted shirt", bottom="circle skirt", sleeve_length="sleeveless",
                                         left_sleeve_length="sleeveless", collar=NONE, hood=False, top_length="waist length",
                                         strapless=True, left_strapless=True, bottom_length="knee length"),
    "shirt dress": GarmentAttributes(kind="dress", top="shirt", bottom=NONE, sleeve_length="short", left_sleeve_length="short",
                                     collar="lapel", hood=False, top_length="knee length", strapless=False, left_strapless=False),
    "pencil skirt": GarmentAttributes(kind="skirt", top=NONE, bottom="pencil skirt", bottom_length="knee length"),
    "shorts": GarmentAttributes(kind="pants", top=NONE, bottom="pants", bottom_length="short"),
    "jumpsuit": GarmentAttributes(kind="jumpsuit", top="shirt", bottom="pants", sleeve_length="short", left_sleeve_length="short",
                                  collar=NONE, hood=False, top_length="waist length", strapless=False, left_strapless=False,
                                  bottom_length="ankle length"),
}


def one_hot_logits(labels: np.ndarray) -> np.ndarray:
    logits = np.zeros(NUM_LOGITS)
    for (head, classes), label in zip(split_logits(np.arange(NUM_LOGITS)).items(), labels):
        if label != IGNORE:
            logits[classes[label]] = 10.0
    return logits


def test_heads_cover_the_logits():
    assert sum(HEAD_SIZES) == NUM_LOGITS and list(split_logits(np.zeros(NUM_LOGITS))) == list(READER_HEADS)


@pytest.mark.parametrize("name", GARMENTS)
def test_labels_read_back_as_the_same_garment(name):
    attributes = GARMENTS[name]
    labels = reader_labels(dataclasses.asdict(attributes))
    reading = reading_from_logits(one_hot_logits(labels)).attributes
    assert defining_properties(reading) == defining_properties(attributes)
    assert {k: v for k, v in reading.known().items() if k in attributes.known()} == {
        k: v for k, v in attributes.known().items() if k in reading.known()}


def _logits_with(labels: np.ndarray, head: str, probabilities: dict) -> np.ndarray:
    """One-hot logits of `labels`, with `head`'s logits set so that its softmax is `probabilities` (class -> p)."""
    logits = one_hot_logits(labels)
    positions = split_logits(np.arange(NUM_LOGITS))[head]
    classes = READER_HEADS[head]
    logits[positions] = np.log([probabilities.get(c, 1e-9) for c in classes])
    return logits


def test_sleeves_are_read_from_the_mass_of_all_sleeved_classes_not_the_likeliest_one():
    labels = reader_labels(dataclasses.asdict(GARMENTS["hoodie"]))
    split = {"sleeveless": 0.47, "short": 0.36, "elbow length": 0.07, "three quarter": 0.06, "long": 0.04}
    assert reading_from_logits(_logits_with(labels, "sleeve_length", split)).attributes.sleeve_length == "short"
    bare = {"sleeveless": 0.55, "short": 0.2, "elbow length": 0.1, "three quarter": 0.1, "long": 0.05}
    assert reading_from_logits(_logits_with(labels, "sleeve_length", bare)).attributes.sleeve_length == "sleeveless"


def test_a_dress_has_a_skirt_when_the_skirt_classes_together_outweigh_none():
    labels = reader_labels(dataclasses.asdict(GARMENTS["strapless dress"]))
    skirts = [c for c in READER_HEADS["bottom"] if c not in (NONE, "pants")]
    spread = {NONE: 0.4, "pants": 0.1, **{c: 0.5 / len(skirts) for c in skirts}}
    assert reading_from_logits(_logits_with(labels, "bottom", spread)).attributes.bottom in skirts
    alone = {NONE: 0.6, "pants": 0.05, **{c: 0.35 / len(skirts) for c in skirts}}
    assert reading_from_logits(_logits_with(labels, "bottom", alone)).attributes.bottom == NONE


def test_labels_that_do_not_apply_are_ignored():
    labels = dict(zip(READER_HEADS, reader_labels(dataclasses.asdict(GARMENTS["pencil skirt"]))))
    assert labels["sleeve_length"] == labels["top_length"] == labels["strapless"] == IGNORE
    assert labels["kind"] != IGNORE and labels["bottom_length"] != IGNORE


@pytest.mark.parametrize("seed", range(40))
def test_any_output_reads_as_a_garment_whose_caption_asks_for_it(seed):
    """Random logits: the reading is consistent (a top has no bottom, a skirt no sleeves), and the prompt written
    from it is read by the prompt reader as the same garment, so the redraw check enforces what was seen."""
    reading = reading_from_logits(np.random.default_rng(seed).normal(0, 3, NUM_LOGITS)).attributes
    props = defining_properties(reading)
    if reading.kind in ("skirt", "pants"):
        assert not props["sleeves"] and not props["hood"] and props["bottom"] == reading.kind
    if reading.kind == "top":
        assert props["bottom"] == NONE
    if reading.strapless:
        assert not props["sleeves"] and not props["hood"]
    caption = spec_sheet(reading)
    assert contradictions(prompt_attributes(caption), reading) == [], caption


def test_contradictions_name_what_differs():
    asked = prompt_attributes("a hoodie with long sleeves")
    assert contradictions(asked, GARMENTS["hoodie"]) == []
    assert contradictions(asked, dataclasses.replace(GARMENTS["hoodie"], hood=False, collar=NONE)) == ["hood"]
    assert set(contradictions(asked, GARMENTS["pencil skirt"])) == {"kind", "sleeves", "hood", "bottom"}


@pytest.fixture(scope="module")
def small_reader_set(tmp_path_factory):
    """Labelled drawings of ten real samples (read in place, written to a temporary folder)."""
    import shutil

    from conftest import GARMENTCODEDATA

    if not GARMENTCODEDATA.is_dir():
        pytest.skip("the real GarmentCodeData samples (../shared/data/garmentcodedata) are not on this machine")
    pytest.importorskip("torch")
    from model_export.reader.data import build_reader_set

    src = tmp_path_factory.mktemp("src")
    for folder in sorted(p for p in GARMENTCODEDATA.iterdir() if p.is_dir())[:10]:
        shutil.copytree(folder, src / folder.name)
    out = tmp_path_factory.mktemp("reader_set")
    summary = build_reader_set(src, out, variants=2, seed=0)
    return src, out, summary


def test_the_reader_set_is_labelled_drawings_and_deterministic(small_reader_set, tmp_path):
    from model_export.reader.data import build_reader_set, load_reader_set

    src, out, summary = small_reader_set
    data = load_reader_set(out)
    assert summary["samples"] == 10 and data["sketches"].shape == (10, 3, 128, 128) and data["sketches"].dtype == np.uint8
    assert data["labels"].shape == (10, len(READER_HEADS)) and (data["labels"][:, 0] != IGNORE).all()  # every kind known
    assert (data["sketches"].reshape(30, -1).max(axis=1) > 0).all()
    build_reader_set(src, tmp_path, variants=2, seed=0)
    np.testing.assert_array_equal(load_reader_set(tmp_path)["sketches"], data["sketches"])


def test_reader_training_resumes_and_exports_an_onnx_reader_that_matches_torch(small_reader_set, tmp_path):
    from model_export.reader.export import export_reader
    from model_export.reader.train import TrainConfig, train
    from service.inference.sketch_reader import SKETCH_READER, SketchReaderRuntime

    _, out, _ = small_reader_set
    cfg = TrainConfig(data_dirs=(str(out),), out_dir=str(tmp_path / "run"), batch_size=4, max_steps=3, eval_interval=2, threads=1,
                      model_overrides={"channels": (4, 4, 8, 8, 8), "hidden": 16})
    first = train(cfg)
    assert first["step"] == 3 and 0.0 <= first["metrics"]["coarse_all_four"] <= 1.0
    cfg.max_steps = 5
    assert train(cfg)["step"] == 5  # resumed from the checkpoint at step 3
    (tmp_path / "models").mkdir()
    entry = export_reader([tmp_path / "run" / "ckpt.pt"], tmp_path / "models")
    assert entry["name"] == SKETCH_READER and entry["parity_max_abs"] < 1e-4 and entry["members"] == 1
    sketches = (np.random.default_rng(0).random((4, 128, 128)) > 0.9).astype(np.float32)
    single = SketchReaderRuntime(tmp_path / "models")
    reading = single.read(sketches[0])
    assert reading.attributes.kind is not None and set(reading.confidence) == set(READER_HEADS)
    # An ensemble of a reader with itself reads as the reader does (the mean of equal log-probabilities).
    (tmp_path / "pair").mkdir()
    pair = export_reader([tmp_path / "run" / "ckpt.pt"] * 2, tmp_path / "pair")
    assert pair["members"] == 2 and pair["parity_max_abs"] < 1e-4
    doubled = SketchReaderRuntime(tmp_path / "pair")
    for sketch in sketches:
        assert doubled.read(sketch).attributes == single.read(sketch).attributes
    # The installed pair keeps its members beside a new one: one file of three, the mean of all their log-probabilities.
    merged = export_reader([tmp_path / "run" / "ckpt.pt"], tmp_path / "pair", version="1.1.0", keep_installed=True)
    assert merged["members"] == 3 and merged["parity_max_abs"] < 1e-4 and len(merged["training"]) == 3
    tripled = SketchReaderRuntime(tmp_path / "pair")
    logits = tripled.logits(sketches)  # (4, heads' classes): a mean of equal log-probabilities is that log-probability
    np.testing.assert_allclose(logits, doubled.logits(sketches), atol=1e-5)
    for sketch in sketches:
        assert tripled.read(sketch).attributes == single.read(sketch).attributes
    with pytest.raises(ValueError, match="ensemble"):  # a single reader's file holds logits, not log-probabilities
        export_reader([tmp_path / "run" / "ckpt.pt"], tmp_path / "models", keep_installed=True)


def test_the_slot_reader_learns_filled_slots_and_exports(small_reader_set, tmp_path):
    from model_export.data import find_samples
    from model_export.reader.export import export_slot_reader
    from model_export.reader.train import TrainConfig, slot_metrics, train
    from service.inference.sketch_reader import SLOT_READER, SlotReaderRuntime
    from service.pattern.panel_slots import NUM_SLOTS, occupied_slots
    from model_export.reader.data import load_reader_set

    src, out, _ = small_reader_set
    data = load_reader_set(out)
    expected = np.stack([occupied_slots(s.load_pattern().pattern.panels) for s in find_samples(src)])
    np.testing.assert_array_equal(data["slots"], expected)  # (10, 39): the panels each drawing shows
    # The figures count what they say: a perfect reading, then one that calls a filled slot surely empty.
    sure = np.where(expected, 9.0, -9.0)
    perfect = slot_metrics(sure, expected)
    assert perfect["set_exact"] == perfect["count_right"] == perfect["sure_empty_all_right"] == perfect["sure_empty_precision"] == 1.0
    wrong = sure.copy()
    wrong[0, np.nonzero(expected[0])[0][0]] = -9.0
    assert slot_metrics(wrong, expected)["sure_empty_all_right"] == pytest.approx(0.9)

    cfg = TrainConfig(data_dirs=(str(out),), out_dir=str(tmp_path / "run"), batch_size=4, max_steps=3, eval_interval=3, threads=1,
                      labels="slots", model_overrides={"channels": (4, 4, 8, 8, 8), "hidden": 16})
    result = train(cfg)
    assert result["step"] == 3 and 0.0 <= result["metrics"]["set_exact"] <= 1.0
    models = tmp_path / "models"
    models.mkdir()
    entry = export_slot_reader(tmp_path / "run" / "ckpt.pt", models)
    assert entry["name"] == SLOT_READER and entry["parity_max_abs"] < 1e-4
    reader = SlotReaderRuntime(models)
    filled = reader.filled((np.random.default_rng(0).random((128, 128)) > 0.9).astype(np.float32))
    assert filled.shape == (NUM_SLOTS,) and ((filled > 0) & (filled < 1)).all()
    with pytest.raises(ValueError, match="not a slot reader"):  # an attribute reader's checkpoint
        attributes = TrainConfig(data_dirs=(str(out),), out_dir=str(tmp_path / "attr"), batch_size=4, max_steps=1, eval_interval=1,
                                 threads=1, model_overrides={"channels": (4, 4, 8, 8, 8), "hidden": 16})
        train(attributes)
        export_slot_reader(tmp_path / "attr" / "ckpt.pt", models)


def test_a_two_view_slot_reader_reads_the_back_and_a_front_alone(small_reader_set, tmp_path):
    from model_export.reader.data import build_reader_set, load_reader_set
    from model_export.reader.export import export_slot_reader
    from model_export.reader.train import TrainConfig, train
    from service.inference.sketch_reader import SlotReaderRuntime
    from service.pattern.panel_slots import NUM_SLOTS

    src, out, _ = small_reader_set
    both = tmp_path / "both"
    summary = build_reader_set(src, both, variants=2, seed=0, back=True, clean=1)
    data, fronts = load_reader_set(both), load_reader_set(out)
    # 2 random styles, 1 clean line drawing, 1 laid flat; front and back
    assert summary["back"] and data["back_sketches"].shape == data["sketches"].shape == (10, 4, 128, 128)
    assert (data["back_sketches"].reshape(40, -1).max(axis=1) > 0).all()  # every back drawing has ink
    assert not np.array_equal(data["back_sketches"], data["sketches"])
    np.testing.assert_array_equal(data["slots"], fronts["slots"])
    tiny = {"channels": (4, 4, 8, 8, 8), "hidden": 16, "views": 2}
    with pytest.raises(ValueError, match="--back"):  # front-only sets cannot train it
        train(TrainConfig(data_dirs=(str(out),), out_dir=str(tmp_path / "no"), batch_size=4, max_steps=1, labels="slots", model_overrides=tiny))
    with pytest.raises(ValueError, match="views"):  # the attribute reader reads the front only
        train(TrainConfig(data_dirs=(str(both),), out_dir=str(tmp_path / "no"), batch_size=4, max_steps=1, model_overrides=tiny))
    cfg = TrainConfig(data_dirs=(str(both),), out_dir=str(tmp_path / "run"), batch_size=4, max_steps=3, eval_interval=3, threads=1,
                      labels="slots", model_overrides=tiny)
    result = train(cfg)
    assert result["step"] == 3 and 0.0 <= result["metrics"]["front_only_set_exact"] <= 1.0
    # A run started from those weights, with batches balanced by the bottom's type as well, begins where they are.
    tuned = dataclasses.replace(cfg, out_dir=str(tmp_path / "tuned"), init_from=str(tmp_path / "run" / "ckpt.pt"), max_steps=1,
                                eval_interval=1, balance_bottom_types=True, learning_rate=0.0, min_learning_rate=0.0)
    assert train(tuned)["step"] == 1
    import torch
    before = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)["model"]
    after = torch.load(tmp_path / "tuned" / "ckpt.pt", weights_only=False)["model"]
    conv = next(k for k in before if k.endswith("weight") and before[k].dim() == 4)
    torch.testing.assert_close(after[conv], before[conv])  # a zero rate: the weights it started from, unchanged
    models = tmp_path / "models"
    models.mkdir()
    entry = export_slot_reader(tmp_path / "run" / "ckpt.pt", models)
    assert entry["model_config"]["views"] == 2 and entry["parity_max_abs"] < 1e-4
    reader = SlotReaderRuntime(models)
    front, back = data["sketches"][0, 0] / 255.0, data["back_sketches"][0, 0] / 255.0
    with_back, front_only = reader.filled(front, back), reader.filled(front)
    assert with_back.shape == front_only.shape == (NUM_SLOTS,)
    assert not np.allclose(with_back, front_only)  # the back is read
    np.testing.assert_array_equal(front_only, reader.filled(front, np.zeros_like(front)))  # a missing back reads as blank
