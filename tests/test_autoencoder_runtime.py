"""The committed auto-encoder through onnxruntime: manifest, codes, decoding, reconstruction."""


import numpy as np
import pytest

from conftest import GARMENTCODEDATA, needs_shared_data
from service.cli import main
from service.inference.autoencoder import LatentShapeError, PatternAutoEncoderRuntime
from service.inference.models import MODEL_DIR, read_manifest, sha256_of
from service.pattern.spec import load_specification
from service.pattern.validation import validate_specification


@pytest.fixture(scope="module")
def runtime():
    return PatternAutoEncoderRuntime()


def test_the_manifest_names_files_that_match_their_sha256():
    entry = read_manifest()["models"]["pattern-autoencoder"]
    for item in entry["files"].values():
        assert sha256_of(MODEL_DIR / item["path"]) == item["sha256"]
        assert (MODEL_DIR / item["path"]).stat().st_size < 60e6
    assert entry["latent_shape"] == [312, 6] and entry["levels"] == 2
    assert {"panel_acc", "edge_acc", "panel_l2_cm", "stitch_acc", "failure_rate"} <= set(entry["metrics"])


def test_codes_lie_on_the_grid_and_have_the_latent_shape(runtime, skirt_spec):
    codes = runtime.encode_latent(skirt_spec)
    assert codes.shape == runtime.latent_shape
    assert set(np.unique(codes).tolist()) <= {-1.0, -0.5, 0.0, 0.5, 1.0}


def test_decoding_is_deterministic_and_returns_a_pattern_or_its_problems(runtime, skirt_spec):
    codes = runtime.encode_latent(skirt_spec)
    first, second = runtime.decode_latent(codes), runtime.decode_latent(codes)
    assert (first.specification is None) == (second.specification is None)
    if first.specification is not None:
        assert first.specification.model_dump() == second.specification.model_dump()
    assert first.valid or first.problems


@pytest.mark.parametrize("latent", [np.zeros((3, 6)), np.full((312, 6), np.nan)])
def test_a_wrong_latent_is_refused(runtime, latent):
    with pytest.raises(LatentShapeError):
        runtime.decode_latent(latent)


@needs_shared_data
def test_reconstruct_writes_only_valid_patterns_and_counts_the_rest(tmp_path, capsys):
    source = tmp_path / "in"
    for folder in sorted(GARMENTCODEDATA.iterdir())[:12]:
        (source / folder.name).mkdir(parents=True)
        name = f"{folder.name}_specification.json"
        (source / folder.name / name).write_bytes((folder / name).read_bytes())
    code = main(["reconstruct", str(source), "--out", str(tmp_path / "out")])
    summary = capsys.readouterr().out.strip().splitlines()[-1]
    written = sorted((tmp_path / "out").glob("*_specification.json"))
    assert f"12 patterns, {len(written)} written" in summary
    assert code == (0 if len(written) == 12 else 1)
    for path in written:
        assert validate_specification(load_specification(path)) == []


def test_the_installed_autoencoder_records_the_latent_of_an_empty_slot(runtime):
    """What a sampler holds a slot read as empty at (`sewingldm export empty-slot`): one code per value on the grid."""
    assert runtime.empty_slot_latent is not None, "run sewingldm export empty-slot"
    assert runtime.empty_slot_latent.shape == runtime.latent_shape
    np.testing.assert_array_equal(runtime.empty_slot_latent, runtime.quantize(runtime.empty_slot_latent))


@needs_shared_data
def test_the_empty_slot_export_writes_the_mode_of_the_empty_slots_codes_into_the_entry(tmp_path):
    import shutil

    pytest.importorskip("torch")
    from model_export.ae.export import empty_slot_latent, export_empty_slot
    from model_export.data import find_samples, split_samples

    models = tmp_path / "models"
    models.mkdir()
    for path in [MODEL_DIR / "manifest.json", *MODEL_DIR.glob("ae_*")]:
        shutil.copy(path, models / path.name)
    entry = export_empty_slot(models, GARMENTCODEDATA, patterns=6)
    assert entry["empty_slot_latent"]["patterns"] == 6
    written = PatternAutoEncoderRuntime(models).empty_slot_latent
    train, _ = split_samples(find_samples(GARMENTCODEDATA))
    expected, _ = empty_slot_latent(PatternAutoEncoderRuntime(models, reference=True), train[:6])
    np.testing.assert_array_equal(written, expected)
    installed = read_manifest()["models"]["pattern-autoencoder"]
    assert {k: v for k, v in entry.items() if k != "empty_slot_latent"} == {k: v for k, v in installed.items() if k != "empty_slot_latent"}


def test_reconstruct_refuses_a_negative_search_naming_the_option(tmp_path, capsys):
    assert main(["reconstruct", str(tmp_path), "--out", str(tmp_path / "out"), "--search-steps", "-1"]) == 2
    assert "--search-steps -1: search steps must be 0 or more" in capsys.readouterr().err
    assert main(["reconstruct", str(tmp_path), "--out", str(tmp_path / "out"), "--search-steps", "0", "--rounding-steps", "-5"]) == 2
    assert "--rounding-steps -5: rounding steps must be 0 or more" in capsys.readouterr().err
    assert main(["reconstruct", str(tmp_path), "--out", str(tmp_path / "out"), "--search-steps", "5", "--move-steps", "-2"]) == 2
    assert "--search-steps 5, --move-steps -2: move steps must be 0 or more" in capsys.readouterr().err


@needs_shared_data
@pytest.mark.parametrize("rounding, moves", [(60, 0), (0, 40)])
def test_the_rounding_and_the_moves_decode_real_patterns_as_close_or_closer_than_the_search(runtime, rounding, moves):
    """`encode_and_decode(spec, search, rounding, moves)` keeps the rounding's and the moves' codes only where they
    decode closer (by `ReconstructionScores.rank`), so a pattern never comes back further from itself than with the
    search alone."""
    from service.pattern.metrics import ReconstructionScores

    for folder in sorted(GARMENTCODEDATA.iterdir())[:2]:
        spec = load_specification(folder / f"{folder.name}_specification.json")
        ranks = []
        for extra in ((0, 0), (rounding, moves)):
            _, decoded = runtime.encode_and_decode(spec, 10, *extra)
            scores = ReconstructionScores()
            scores.add(spec, decoded.specification, decoded.valid)
            ranks.append(scores.rank())
        assert ranks[1] >= ranks[0]


@needs_shared_data
def test_the_moves_lower_the_search_loss_of_a_real_pattern(runtime):
    from service.inference import code_search
    from service.pattern import representation as rep

    folder = sorted(GARMENTCODEDATA.iterdir())[0]
    features = rep.encode_pattern(load_specification(folder / f"{folder.name}_specification.json")).edge_features
    gradient = runtime.loss_gradient(features)
    searched, losses, _ = code_search.search_codes(gradient, runtime.encode_features(features[None])[0], runtime.levels, 20)
    moved = runtime.move_codes(features, searched, 30)
    assert gradient(moved)[1] < min(losses)
    np.testing.assert_array_equal(moved, runtime.quantize(moved))
    assert np.abs(moved - searched).sum() <= 30 * 0.5  # at most one level a scored move


@needs_shared_data
def test_the_code_search_decodes_real_patterns_as_close_or_closer_than_the_encoders_codes(runtime):
    from service.pattern.metrics import ReconstructionScores

    closer = 0
    for folder in sorted(GARMENTCODEDATA.iterdir())[:4]:
        spec = load_specification(folder / f"{folder.name}_specification.json")
        ranks, l2 = [], []
        for steps in (0, 20):
            codes, decoded = runtime.encode_and_decode(spec, steps)
            np.testing.assert_array_equal(codes, runtime.encode_latent(spec, steps))  # the same codes either way
            scores = ReconstructionScores()
            scores.add(spec, decoded.specification, decoded.valid)
            ranks.append(scores.rank())
            l2.append(scores.summary()["panel_l2_cm"])
        assert ranks[1] >= ranks[0], folder.name
        closer += l2[1] < l2[0]
    assert closer >= 2  # the search finds closer codes for most patterns, not only equal ones


def test_panel_l2_reports_the_median_beside_the_mean_and_merges_per_panel():
    from conftest import make_skirt_document
    from service.pattern.metrics import ReconstructionScores
    from service.pattern.spec import parse_specification

    reference = parse_specification(make_skirt_document())
    moved = make_skirt_document()
    moved["pattern"]["panels"]["skirt_front"]["vertices"][1][0] += 40.0  # one panel drawn badly
    far, near = ReconstructionScores(), ReconstructionScores()
    far.add(reference, parse_specification(moved), True)
    near.add(reference, reference, True)
    far.merge(near)
    summary = far.summary()
    assert len(far.panel_l2s) == 4 and summary["panel_l2_median_cm"] == 0.0  # three of four panels exact
    assert summary["panel_l2_cm"] == pytest.approx(sum(far.panel_l2s) / 4) and summary["panel_l2_cm"] > 1.0
