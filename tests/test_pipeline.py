"""The generation pipeline on the committed models: redraws of the wrong garment, and sketches read into prompts."""

import dataclasses
import json
import re

import numpy as np
import pytest

from service.conditions.attributes import contradictions, pattern_attributes
from service.conditions.captions import prompt_attributes
from service.inference import pipeline as pipeline_module
from service.inference.models import MODEL_DIR, ModelUnavailable
from service.inference.pipeline import GenerationRequest, PatternGenerator
from service.pattern.spec import parse_specification, specification_to_dict


@pytest.fixture(scope="module")
def generators():
    try:
        return PatternGenerator(threads=1), PatternGenerator(threads=1, read_sketches=False, check_attributes=False, prompt_slots=False,
                                                            draw_as_asked=False)
    except ModelUnavailable as error:
        pytest.skip(f"the generator is not installed: {error}")


def spec_bytes(spec) -> str:
    return json.dumps(specification_to_dict(spec), sort_keys=True)


def counted_draws(generator, monkeypatch) -> list[int]:
    """The attempt number of each round of draws `generator` samples from now on, as a list that fills as it goes."""
    attempts = []
    original = generator.sample_latents

    def counting(feeds, request, indices, tries, guidance, empty=None):
        attempts.append(tries[0])
        return original(feeds, request, indices, tries, guidance, empty)

    monkeypatch.setattr(generator, "sample_latents", counting)
    return attempts


def test_a_draw_that_is_not_the_garment_asked_for_is_redrawn(generators):
    checked, bare = generators
    # A prompt the denoiser alone still gets wrong in some draws (generator 1.4.0 draws "A loose hip-length shirt
    # with long sleeves and a hood", this test's prompt until session 17, right at all four seeds).
    prompt = "a hoodie"
    asked = prompt_attributes(prompt)
    assert asked.hood is True
    misses = {"checked": [], "bare": []}
    for seed in range(4):
        for name, generator in (("checked", checked), ("bare", bare)):
            spec = generator.generate(GenerationRequest(prompt=prompt, seed=seed, steps=6))[0]
            misses[name].append(contradictions(asked, pattern_attributes(spec)))
        if not misses["bare"][-1]:  # a first draw that is right is kept: the same pattern either way
            a = checked.generate(GenerationRequest(prompt=prompt, seed=seed, steps=6))[0]
            b = bare.generate(GenerationRequest(prompt=prompt, seed=seed, steps=6))[0]
            assert spec_bytes(a) == spec_bytes(b)
    assert any(misses["bare"]), "the model alone got every draw right: this prompt no longer tests the redraw"
    assert sum(map(len, misses["checked"])) < sum(map(len, misses["bare"]))


def test_a_sketch_without_a_prompt_is_read_into_a_prompt(generators):
    checked, bare = generators
    if checked.sketch_reader is None:
        pytest.skip("no sketch reader is installed")
    from service.conditions.sketch import StrokeStyle, draw_sketch, preprocess_sketch
    from conftest import make_skirt_document

    sketch = preprocess_sketch(draw_sketch(parse_specification(make_skirt_document()), "front", StrokeStyle(width_px=3)))
    prompt, asked = checked.resolve_prompt(GenerationRequest(sketch_front=sketch))
    assert prompt and asked is not None and asked.kind is not None
    assert bare.resolve_prompt(GenerationRequest(sketch_front=sketch)) == ("", None)
    spec = checked.generate(GenerationRequest(sketch_front=sketch, seed=1, steps=6))[0]
    assert pattern_attributes(spec).kind is not None
    assert (MODEL_DIR / checked.sketch_reader.entry["files"]["reader"]["path"]).exists()
    assert np.isfinite(checked.sketch_reader.logits(sketch[None])).all()


def test_redraws_from_the_third_on_follow_the_conditions_more_strongly():
    from service.inference.pipeline import MAX_GUIDANCE, attempt_guidance

    assert [attempt_guidance(3.0, k) for k in range(6)] == [3.0, 3.0, 4.5, 6.0, 6.0, 6.0]
    assert attempt_guidance(0.0, 5) == 0.0 and attempt_guidance(MAX_GUIDANCE, 4) == MAX_GUIDANCE


def test_late_redraws_follow_the_prompt_without_the_sketch(generators, monkeypatch):
    from service.conditions.sketch import StrokeStyle, draw_sketch, preprocess_sketch
    from service.inference.pipeline import MAX_GENERATION_ATTEMPTS, TEXT_ONLY_FROM_ATTEMPT
    from conftest import make_skirt_document

    checked, _ = generators
    sketch = preprocess_sketch(draw_sketch(parse_specification(make_skirt_document()), "front", StrokeStyle(width_px=3)))
    seen = []  # (attempt, whether the sketch conditions it)
    original = checked.sample_latents

    def spy(feeds, request, indices, attempts, guidance, empty=None):
        seen.append((attempts[0], float(feeds[0]["sketch_present"][0])))
        return original(feeds, request, indices, attempts, guidance, empty)

    monkeypatch.setattr(checked, "sample_latents", spy)
    # Every draw is counted as not the garment asked for, so all attempts run whatever the installed generator draws.
    monkeypatch.setattr(pipeline_module, "_asked_misses", lambda requested, spec, lengths, named_parts=False: (1, 0))
    checked.generate(GenerationRequest(prompt="a hip-length shirt with long sleeves and a hood", sketch_front=sketch, seed=0, steps=4))
    assert [a for a, _ in seen] == list(range(len(seen))) and len(seen) > TEXT_ONLY_FROM_ATTEMPT
    assert all(present == (1.0 if attempt < TEXT_ONLY_FROM_ATTEMPT else 0.0) for attempt, present in seen)
    assert len(seen) == MAX_GENERATION_ATTEMPTS


def test_the_parts_a_prompt_names_are_checked_but_not_those_the_sketch_reader_reads(generators, monkeypatch):
    from service.conditions.sketch import StrokeStyle, draw_sketch, preprocess_sketch
    from conftest import make_skirt_document

    checked, _ = generators
    named = []
    original = pipeline_module._asked_misses

    def spy(requested, spec, lengths, named_parts=False):
        named.append(named_parts)
        return original(requested, spec, lengths, named_parts)

    monkeypatch.setattr(pipeline_module, "_asked_misses", spy)
    checked.generate(GenerationRequest(prompt="a knee-length skirt with a straight waistband", seed=0, steps=4))
    assert named and all(named)
    if checked.sketch_reader is None:
        return
    named.clear()
    sketch = preprocess_sketch(draw_sketch(parse_specification(make_skirt_document()), "front", StrokeStyle(width_px=3)))
    checked.generate(GenerationRequest(sketch_front=sketch, seed=0, steps=4))
    assert named and not any(named)


def test_a_draw_with_another_waistband_than_the_prompt_names_is_redrawn(generators, monkeypatch):
    from service.conditions import attributes
    from service.inference.pipeline import NAMED_PART_DRAWS

    checked, _ = generators
    read = attributes.pattern_attributes

    def fitted_band(spec, lengths=None, decoded=False):  # every draw read as the skirt asked for, on a fitted band
        return dataclasses.replace(read(spec, lengths, decoded=decoded), kind="skirt", bottom="straight skirt", waistband="fitted")

    monkeypatch.setattr(attributes, "pattern_attributes", fitted_band)
    monkeypatch.setattr(checked, "sure_slots", lambda request: None)
    attempts = counted_draws(checked, monkeypatch)
    checked.generate(GenerationRequest(prompt="a straight skirt with a straight waistband", seed=0, steps=4))
    assert attempts == list(range(NAMED_PART_DRAWS))  # the band is never the one named: redrawn, to the named parts' limit
    attempts.clear()
    checked.generate(GenerationRequest(prompt="a straight skirt with a fitted waistband", seed=0, steps=4))
    assert attempts == [0]


class LinearDenoiser:
    """v = W x + the feeds' condition value, so that each pass's prediction differs and guidance can be checked by hand."""

    def __init__(self):
        self.weight = np.random.default_rng(0).standard_normal((6, 6)) * 0.1
        self.batches = []

    def prepare(self, feeds):
        self.batches.append(len(feeds["c"]))
        return feeds

    def __call__(self, x, t, prepared):
        return (x @ self.weight + prepared["c"][:, None, None] * (t[:, None, None] / 1000.0)).astype(np.float32)


def test_composed_guidance_adds_a_text_only_pass_and_equals_plain_guidance_at_the_same_scale():
    from service.inference.pipeline import guided_sample

    noise = np.random.default_rng(1).standard_normal((2, 3, 6))
    conditional, unconditional, text_only = ({"c": np.full(2, value)} for value in (1.0, 0.0, 0.4))
    denoiser = LinearDenoiser()
    plain = guided_sample(denoiser, noise, conditional, unconditional, 6, 3.0)
    same = guided_sample(denoiser, noise, conditional, unconditional, 6, 3.0, text_only=text_only, sketch_guidance=3.0)
    stronger = guided_sample(denoiser, noise, conditional, unconditional, 6, 3.0, text_only=text_only, sketch_guidance=7.0)
    assert denoiser.batches == [4, 6, 6]  # two passes, then three
    np.testing.assert_allclose(same, plain, atol=1e-6)  # v_u + g (v_t - v_u) + g (v_c - v_t) = v_u + g (v_c - v_u)
    assert np.abs(stronger - plain).max() > 1e-3


def test_known_slot_tokens_are_held_at_their_value_and_the_rest_sampled_around_them():
    from service.inference.pipeline import guided_sample

    noise = np.random.default_rng(2).standard_normal((2, 3, 6))
    conditional, unconditional = {"c": np.full(2, 1.0)}, {"c": np.full(2, 0.0)}
    known = np.array([[True, False, False], [False, False, True]])  # (B, slots)
    known_x0 = np.random.default_rng(3).uniform(-0.5, 0.5, (2, 3, 6))
    plain = guided_sample(LinearDenoiser(), noise, conditional, unconditional, 6, 3.0)
    held = guided_sample(LinearDenoiser(), noise, conditional, unconditional, 6, 3.0, known_x0=known_x0, known=known)
    np.testing.assert_allclose(held[known], known_x0[known], atol=1e-12)  # the last step lands on the given x0
    np.testing.assert_array_equal(held[~known], plain[~known])  # this denoiser reads each token alone: the rest as before
    nothing = guided_sample(LinearDenoiser(), noise, conditional, unconditional, 6, 3.0, known_x0=known_x0, known=np.zeros_like(known))
    np.testing.assert_array_equal(nothing, plain)


def skirt_empty_slot(autoencoder) -> np.ndarray:
    """The installed auto-encoder's empty slot as a test can make it: the code of each upper slot over one skirt, whose
    upper slots are all empty (`empty_slot_latent`)."""
    from model_export.ae.export import empty_slot_latent
    from conftest import make_skirt_document

    class Skirt:
        @staticmethod
        def load_pattern():
            return parse_specification(make_skirt_document())

    return empty_slot_latent(autoencoder, [Skirt()])[0]


class FixedSlotReading:
    """A slot reader whose reading the test fixes."""

    def __init__(self, empty, filled):
        self.empty, self.filled = empty, filled

    def sure_slots(self, front, back=None):
        self.read = (front, back)  # the drawings it was given
        return self.empty, self.filled


def test_the_slots_a_sketch_leaves_empty_stay_empty(generators, monkeypatch):
    from service.conditions.sketch import StrokeStyle, draw_sketch, preprocess_sketch
    from service.pattern.panel_slots import FIRST_BOTTOM_SLOT, occupied_slots
    from conftest import make_skirt_document

    pytest.importorskip("torch")
    checked, bare = generators
    if "sketch" not in checked.denoiser.conditions:
        pytest.skip("the installed generator takes no sketch")
    assert bare.slot_reader is None  # the bare model fills every slot as its denoiser does
    sketch = preprocess_sketch(draw_sketch(parse_specification(make_skirt_document()), "front", StrokeStyle(width_px=3)))
    upper = np.arange(39) < FIRST_BOTTOM_SLOT  # a skirt's drawing: no sleeves, bodice, collar or hood
    request = GenerationRequest(prompt="a maxi dress with long sleeves", sketch_front=sketch, seed=0, steps=6)
    free = [d for d in checked.first_draws(request) if d.specification is not None]
    assert free and occupied_slots(free[0].specification.pattern.panels)[upper].any()  # the prompt's bodice, unheld
    monkeypatch.setattr(checked, "slot_reader", FixedSlotReading(upper, np.zeros(39, dtype=bool)))
    monkeypatch.setattr(checked, "prompt_slots", False)  # the prompt's words fix slots too: here the sketch alone
    monkeypatch.setattr(checked, "empty_latent", skirt_empty_slot(checked.autoencoder))
    np.testing.assert_array_equal(checked.empty_slots(request), upper)
    held = []  # the slots each attempt of generate() holds empty
    original = checked.sample_latents

    def spy(feeds, request, indices, attempts, guidance, empty=None):
        held.append(empty)
        return original(feeds, request, indices, attempts, guidance, empty)

    monkeypatch.setattr(checked, "sample_latents", spy)
    spec = checked.generate(request)[0]
    assert held and all(np.array_equal(e, upper) for e in held) and not occupied_slots(spec.pattern.panels)[upper].any()
    monkeypatch.undo()
    monkeypatch.setattr(checked, "slot_reader", FixedSlotReading(upper, np.zeros(39, dtype=bool)))
    monkeypatch.setattr(checked, "prompt_slots", False)
    monkeypatch.setattr(checked, "empty_latent", skirt_empty_slot(checked.autoencoder))
    draws = [d for d in checked.first_draws(request) if d.specification is not None]
    assert draws  # the prompt asks for a bodice the sketch shows empty: the sketch's empty slots win, the skirt stays
    for draw in draws:
        filled = occupied_slots(draw.specification.pattern.panels)
        assert filled.any() and not filled[upper].any()
    assert checked.empty_slots(GenerationRequest(prompt="a skirt")) is None  # no sketch: nothing is held
    back = sketch[:, ::-1].copy()
    checked.empty_slots(dataclasses.replace(request, sketch_back=back))
    assert checked.slot_reader.read[0] is sketch and checked.slot_reader.read[1] is back  # a two-view reader sees the back


def test_a_draw_that_leaves_empty_a_slot_the_sketch_surely_fills_is_redrawn(generators, monkeypatch):
    from service.inference.pipeline import MAX_GENERATION_ATTEMPTS
    from service.pattern.panel_slots import SLOT_OF_NAME

    checked, _ = generators
    if "sketch" not in checked.denoiser.conditions:
        pytest.skip("the installed generator takes no sketch")
    hood = np.zeros(39, dtype=bool)
    hood[[SLOT_OF_NAME["left_hood"], SLOT_OF_NAME["right_hood"]]] = True  # a reading no skirt can satisfy
    monkeypatch.setattr(checked, "sure_slots", lambda request: (np.zeros(39, dtype=bool), hood))
    attempts = counted_draws(checked, monkeypatch)
    spec = checked.generate(GenerationRequest(prompt="a knee-length pencil skirt", seed=0, steps=4))[0]
    assert attempts == list(range(MAX_GENERATION_ATTEMPTS))  # every draw missed the hood: all were drawn
    assert not {"left_hood", "right_hood"} & set(spec.pattern.panels)  # and the best of them is still returned


def test_only_a_sketch_without_a_prompt_leads_the_guidance(generators, monkeypatch):
    from service.conditions.sketch import StrokeStyle, draw_sketch, preprocess_sketch
    from service.inference.pipeline import SKETCH_LED_SKETCH_GUIDANCE
    from conftest import make_skirt_document

    checked, _ = generators
    if "sketch" not in checked.denoiser.conditions:
        pytest.skip("the installed generator takes no sketch")
    sketch = preprocess_sketch(draw_sketch(parse_specification(make_skirt_document()), "front", StrokeStyle(width_px=3)))
    calls = []  # (passes, sketch guidance) of each sampling
    original = pipeline_module.guided_sample

    def spy(denoiser, noise, conditional, unconditional, steps, guidance, clip_x0=None, text_only=None, sketch_guidance=None, **known):
        calls.append((2 if text_only is None else 3, sketch_guidance and sketch_guidance / guidance))
        return original(denoiser, noise, conditional, unconditional, steps, guidance, clip_x0, text_only, sketch_guidance, **known)

    monkeypatch.setattr(pipeline_module, "guided_sample", spy)
    checked.first_draws(GenerationRequest(sketch_front=sketch, seed=0, steps=2))
    checked.first_draws(GenerationRequest(prompt="a knee-length skirt", sketch_front=sketch, seed=0, steps=2))
    checked.first_draws(GenerationRequest(prompt="a knee-length skirt", seed=0, steps=2))
    assert calls == [(3, pytest.approx(SKETCH_LED_SKETCH_GUIDANCE)), (2, None), (2, None)]
    bare = generators[1]  # no sketch reader: no prompt to compose with, so plain guidance
    bare.first_draws(GenerationRequest(sketch_front=sketch, seed=0, steps=2))
    assert calls[-1] == (2, None)


def test_the_feeds_without_the_sketch_are_those_of_the_request_without_it(generators):
    from dataclasses import replace

    from service.conditions.sketch import StrokeStyle, draw_sketch, preprocess_sketch
    from service.inference.pipeline import without_sketch
    from conftest import make_skirt_document

    checked, _ = generators
    sketch = preprocess_sketch(draw_sketch(parse_specification(make_skirt_document()), "front", StrokeStyle(width_px=3)))
    request = GenerationRequest(prompt="a knee-length skirt", sketch_front=sketch, body={"height": 180.0}, seed=0, steps=4)
    derived, encoded = without_sketch(checked.condition_feeds(request)), checked.condition_feeds(replace(request, sketch_front=None))
    for got, expected in zip(derived, encoded):
        assert got.keys() == expected.keys()
        for key in expected:
            np.testing.assert_array_equal(got[key], expected[key])


def test_the_generator_refuses_an_autoencoder_of_another_latent_space(generators):
    from service.inference.pipeline import check_latent_space

    generator = generators[1]
    check_latent_space(generator.denoiser, generator.autoencoder)  # the installed pair: the same latent space
    assert generator.denoiser.token_shape == (39, 48)

    class OtherEncoder:  # the installed auto-encoder with another encoder file: another latent space
        name, version, latent_shape = "pattern-autoencoder", "9.9.9", generator.autoencoder.latent_shape
        entry = {"version": "9.9.9", "latent_shape": list(generator.autoencoder.latent_shape),
                 "files": {**generator.autoencoder.entry["files"], "encoder_float": {"path": "x.onnx", "sha256": "0" * 64}}}

    trained_on = generator.denoiser.latent_space["autoencoder_version"]  # the auto-encoder whose encoder made its codes
    with pytest.raises(ModelUnavailable, match=f"trained on the codes of pattern-autoencoder {re.escape(trained_on)}, not of the installed 9.9.9"):
        check_latent_space(generator.denoiser, OtherEncoder)

    class WiderLatent(OtherEncoder):  # a latent the denoiser's slot tokens cannot hold
        latent_shape = (624, 6)

    with pytest.raises(ModelUnavailable, match=r"slot tokens \[39, 48\], which do not hold the latent \[624, 6\]"):
        check_latent_space(generator.denoiser, WiderLatent)


def test_the_slots_a_prompt_fixes_are_held_and_win_over_the_sketchs(generators, monkeypatch):
    from service.pattern.panel_slots import FIRST_BOTTOM_SLOT, SLOT_OF_NAME, occupied_slots

    checked, bare = generators
    if checked.empty_latent is None:
        pytest.skip("the installed auto-encoder records no empty slot (sewingldm export empty-slot)")
    sleeves = [SLOT_OF_NAME[n] for n in ("right_sleeve_f", "right_sleeve_b", "left_sleeve_f", "left_sleeve_b")]
    hood = [SLOT_OF_NAME[n] for n in ("left_hood", "right_hood")]
    request = GenerationRequest(prompt="a sleeveless top with a hood", seed=0, steps=6)
    empty, filled = checked.sure_slots(request)
    assert empty[sleeves].all() and empty[FIRST_BOTTOM_SLOT:].all() and filled[hood].all()
    assert bare.sure_slots(request) is None  # the bare model holds nothing
    for spec in checked.generate(dataclasses.replace(request, num_samples=2)):
        drawn = occupied_slots(spec.pattern.panels)
        assert not drawn[sleeves].any() and not drawn[FIRST_BOTTOM_SLOT:].any()
    # A sketch read as showing sleeves and a skirt but no hood: the prompt's words win where the two disagree.
    read_empty, read_filled = np.zeros(39, dtype=bool), np.zeros(39, dtype=bool)
    read_empty[hood] = True
    read_filled[sleeves] = read_filled[FIRST_BOTTOM_SLOT] = True
    read_empty[SLOT_OF_NAME["wb_front"]] = True  # the prompt says nothing of a waistband: the drawing's reading stands
    monkeypatch.setattr(checked, "slot_reader", FixedSlotReading(read_empty, read_filled))
    sketched = dataclasses.replace(request, sketch_front=np.zeros((128, 128), dtype=np.float32))
    empty, filled = checked.sure_slots(sketched)
    assert empty[sleeves].all() and not filled[sleeves].any() and filled[hood].all() and not empty[hood].any()
    assert empty[FIRST_BOTTOM_SLOT:].all() and empty[SLOT_OF_NAME["wb_front"]] and not (empty & filled).any()


def test_the_installed_denoiser_reads_its_conditions_once_per_request(generators):
    """The installed export is split: the step graph, called at every sampler step, takes no condition input
    itself, only what the context graph made of them; and the prepared tensors give the same v at each call."""
    denoiser = generators[1].denoiser
    assert denoiser.context is not None and set(denoiser.entry["files"]) == {"context", "denoiser"}
    assert not {"text_features", "text_mask", "sketch", "sketch_present", "body"} & set(denoiser.step_inputs)
    assert denoiser.entry["flops"]["context"] > 0 and denoiser.entry["flops"]["step"] > 0
    conditional, unconditional = generators[1].condition_feeds(GenerationRequest(prompt="a knee-length skirt"))
    feeds = {k: np.concatenate([conditional[k], unconditional[k]]) for k in conditional}
    prepared = denoiser.prepare(feeds)
    x = np.random.default_rng(0).standard_normal((2, *denoiser.token_shape)).astype(np.float32)
    t = np.array([500, 500])
    first, again = denoiser(x, t, prepared), denoiser(x, t, prepared)
    np.testing.assert_array_equal(first, again)
    assert np.abs(first[0] - first[1]).max() > 1e-3  # the prompt and the empty prompt still differ


def test_patterns_are_graded_to_the_body_asked_for(generators, monkeypatch):
    from service.pattern.geometry import labelled_length

    checked, _ = generators
    if not checked.grades_bodies:
        pytest.skip("the installed denoiser is not graded to the body (no body_grading in its manifest entry)")
    prompt = "a knee-length pencil skirt with a straight waistband"
    waists = {}
    draws = counted_draws(checked, monkeypatch)
    for waist in (65.0, 105.0):
        for grade in (True, False):
            # Seed 1: through auto-encoder 1.3.0, seed 0's first draw folds its skirt front (0.5 cm^2) when graded to a
            # waist above the mean body's and is redrawn, which is right, but then graded and drawn are two draws.
            spec = checked.generate(GenerationRequest(prompt=prompt, body={"waist": waist}, seed=1, steps=6, grade=grade))[0]
            waists[waist, grade] = labelled_length(spec, "lower_interface")
    assert draws == [0, 0, 0, 0], "each pattern is its request's first draw, so graded and drawn are the same draw"
    # The denoiser draws much the same skirt for both bodies; grading scales each draw's waist to its body's.
    graded_ratio = waists[105.0, True] / waists[65.0, True]
    drawn_ratio = waists[105.0, False] / waists[65.0, False]
    assert graded_ratio / drawn_ratio == pytest.approx(105.0 / 65.0, rel=0.03)


def test_the_mean_body_given_is_no_grading_at_all(generators):
    from service.conditions.body import complete_measurements

    checked, _ = generators
    request = dict(prompt="a circle skirt with a waistband", seed=3, steps=6)
    given = checked.generate(GenerationRequest(body=complete_measurements({}), **request))[0]
    drawn = checked.generate(GenerationRequest(body=complete_measurements({}), grade=False, **request))[0]
    assert spec_bytes(given) == spec_bytes(drawn)


def test_a_draw_in_pieces_is_redrawn_and_never_returned_in_pieces(generators, monkeypatch):
    from conftest import make_skirt_document, with_loose_cuff
    from service.pattern.geometry import garment_pieces
    from service.pattern.postprocess import REJOINED, DecodedPattern, in_one_piece

    _, bare = generators
    in_pieces = parse_specification(with_loose_cuff(make_skirt_document()))
    whole = parse_specification(make_skirt_document())
    draws = []

    def decode_latent(latent):  # the first draw falls apart (and is decoded as its main piece), the next comes whole
        draws.append(latent)
        return in_one_piece(DecodedPattern(in_pieces if len(draws) == 1 else whole))

    monkeypatch.setattr(bare.autoencoder, "decode_latent", decode_latent)
    spec = bare.generate(GenerationRequest(prompt="a skirt", seed=0, steps=2))[0]
    assert len(draws) == 2 and spec_bytes(spec) == spec_bytes(whole)
    draws.clear()
    sewn = DecodedPattern(whole, repairs=[f"{REJOINED} (1 pairings changed)"])  # whole only once decoding sewed it back
    monkeypatch.setattr(bare.autoencoder, "decode_latent",
                        lambda latent: draws.append(latent) or (sewn if len(draws) == 1 else DecodedPattern(whole)))
    bare.generate(GenerationRequest(prompt="a skirt", seed=0, steps=2))
    assert len(draws) == 2  # redrawn as well
    draws.clear()
    monkeypatch.setattr(bare.autoencoder, "decode_latent", lambda latent: draws.append(latent) or in_one_piece(DecodedPattern(in_pieces)))
    spec = bare.generate(GenerationRequest(prompt="a skirt", seed=0, steps=2))[0]  # every draw falls apart: the garment is kept
    assert len(draws) == pipeline_module.MAX_GENERATION_ATTEMPTS
    assert len(garment_pieces(spec)) == 1 and set(spec.pattern.panels) == {"skirt_front", "skirt_back"}


def test_the_first_draws_are_what_generate_starts_from(generators):
    _, bare = generators
    for seed in range(6):
        request = GenerationRequest(prompt="a straight skirt with a waistband", seed=seed, steps=4, num_samples=2)
        draws = bare.first_draws(request)
        assert len(draws) == 2
        whole = [d.valid and not d.apart for d in draws]
        if all(whole):  # nothing for generate to redraw: it returns these very patterns
            served = bare.generate(request)
            assert [spec_bytes(s) for s in served] == [spec_bytes(d.specification) for d in draws]
            return
    pytest.fail("no seed gave two whole, valid first draws")


def test_the_neckline_a_prompt_names_is_the_one_drawn(generators):
    """The denoiser draws a V where a round neckline is asked for (seed 0, guidance 3: the draw this test was written
    on); the pipeline draws it round."""
    checked, bare = generators
    request = GenerationRequest(prompt="a fitted top with long sleeves and a round neckline", seed=0, steps=12, guidance=3.0)
    assert prompt_attributes(request.prompt).neckline == "round"
    drawn = pattern_attributes(checked.generate(request)[0], decoded=True)
    assert drawn.neckline == drawn.left_neckline == "round"
    # What makes this a check of the drawing, not of the denoiser: unshaped, the same draw is not round. (A generator
    # that draws it round itself makes this line fail: then pick a prompt whose neckline it misses.)
    assert pattern_attributes(bare.generate(request)[0], decoded=True).neckline != "round"


def test_the_lengths_a_prompt_names_are_the_ones_drawn(generators):
    """Unfitted, seed 0 draws this skirt mid calf and these sleeves short and three-quarter (at guidance 3); the pipeline
    moves the hem and the sleeve ends into the asked classes."""
    checked, bare = generators
    for prompt, fields in (("a knee-length pencil skirt with a wide waistband", {"bottom_length": "knee length", "waistband_width": "wide"}),
                           ("a fitted shirt with elbow-length sleeves", {"sleeve_length": "elbow length", "left_sleeve_length": "elbow length"})):
        request = GenerationRequest(prompt=prompt, seed=0, steps=12, guidance=3.0)
        drawn, unfitted = (pattern_attributes(g.generate(request)[0], decoded=True) for g in (checked, bare))
        assert {k: getattr(drawn, k) for k in fields} == fields
        assert {k: getattr(unfitted, k) for k in fields} != fields  # (as in the neckline test: what makes it a check)


def test_a_sketch_alone_is_drawn_to_the_lengths_its_reader_reads_and_nothing_else(generators):
    from service.conditions.attributes import GarmentAttributes
    from service.inference.pipeline import SKETCH_READ_LENGTHS

    checked, bare = generators
    read = GarmentAttributes(kind="dress", bottom="circle skirt", bottom_length="knee length", sleeve_length="short",
                             left_sleeve_length="short", top_length="waist length", neckline="V")
    sketch = np.zeros((128, 128), dtype=np.float32)
    drawn = checked.drawn_as_asked(GenerationRequest(sketch_front=sketch), read)
    assert drawn.known() == {"bottom_length": "knee length", "sleeve_length": "short", "left_sleeve_length": "short",
                             "top_length": "waist length"} and set(drawn.known()) == set(SKETCH_READ_LENGTHS)
    worded = GenerationRequest(prompt="a knee-length circle skirt dress with a V neckline", sketch_front=sketch)
    assert checked.drawn_as_asked(worded, read) is read  # a prompt's words are drawn whole
    assert bare.drawn_as_asked(worded, read) is None and checked.drawn_as_asked(worded, None) is None


def test_a_panel_set_no_garment_has_counts_as_a_miss(skirt_document):
    from service.inference.pipeline import _slot_misses

    from service.pattern.panel_slots import occupied_slots

    whole = parse_specification(skirt_document)
    assert _slot_misses(None, whole, makeable=True) == 0  # a skirt's front and back
    both = occupied_slots(whole.pattern.panels)
    del skirt_document["pattern"]["panels"]["skirt_back"]
    skirt_document["pattern"]["stitches"], skirt_document["pattern"]["panel_order"] = [], ["skirt_front"]
    front = parse_specification(skirt_document)
    assert _slot_misses(None, front, makeable=True) == 1  # a skirt's front alone
    assert _slot_misses(None, front, makeable=False) == 0  # the bare model does not check it
    assert _slot_misses(both, front, makeable=True) == 2  # and the back, which the sketch surely fills, left empty


def test_a_draw_whose_panel_set_no_garment_has_is_redrawn(generators, monkeypatch):
    from service.inference.pipeline import MAX_GENERATION_ATTEMPTS
    from service.pattern import panel_slots

    checked, bare = generators
    monkeypatch.setattr(panel_slots, "makeable_slots", lambda occupied: False)  # every draw reads as one
    request = GenerationRequest(prompt="a knee-length pencil skirt", seed=0, steps=4)
    attempts = counted_draws(checked, monkeypatch)
    assert checked.generate(request)
    assert attempts == list(range(MAX_GENERATION_ATTEMPTS))  # all were drawn, and the best is still returned
    attempts_bare = counted_draws(bare, monkeypatch)
    bare.generate(request)
    assert attempts_bare == [0]  # the bare model checks no request: the denoiser's valid first draw is kept


def test_given_noise_is_what_the_sampler_starts_from(generators):
    """`sample_latents(noise=)` (benchmarks/draw_selection.py draws from other streams): the pipeline's own streams given
    as noise give its own latents, and other noise other latents."""
    _, bare = generators
    request = GenerationRequest(prompt="a pleated skirt", seed=3, steps=3)
    feeds = bare.condition_feeds(request)
    own = bare.sample_latents(feeds, request, [0, 1], [0, 0], request.guidance)
    streams = np.stack([pipeline_module.initial_noise(3, i, 0, bare.denoiser.token_shape) for i in (0, 1)])
    np.testing.assert_array_equal(bare.sample_latents(feeds, request, [0, 1], [0, 0], request.guidance, noise=streams), own)
    other = bare.sample_latents(feeds, request, [0, 1], [0, 0], request.guidance, noise=streams[::-1].copy())
    # The two draws differ in about 1% of their codes (the denoiser's draws of one prompt are alike), while a row's
    # place in the batch could move at most a value lying on a rounding boundary.
    apart = (own[0] != own[1]).mean()
    assert apart > 0.005
    assert (other[0] != own[1]).mean() < apart / 4 and (other[0] != own[0]).mean() > apart / 2
