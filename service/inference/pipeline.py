"""The generation pipeline: conditions -> diffusion sampler in latent space -> auto-encoder decoder -> pattern.

The HTTP route builds a `GenerationRequest` and calls `PatternGenerator.generate`; nothing here knows HTTP.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

# Limits the service enforces (the route validates against them; the pipeline re-checks).
MAX_PROMPT_CHARS = 1000
MAX_SAMPLES = 4
MIN_STEPS, MAX_STEPS, DEFAULT_STEPS = 1, 50, 12
# The default guidance: 2.5 since session 25. Against 3, over validation [30:268] and two seeds of each of text + sketch +
# body, text + body and a sketch alone, Panel L2 averaged 7.85 against 8.08 cm, lower in all four runs with a prompt,
# and Panel Acc, Stitch Acc and attribute accuracy held (68.7 / 63.1 / 85.9% against 68.8 / 63.0 / 85.8%); the sketch
# check stayed at 94% (docs/results.md, session 25).
MIN_GUIDANCE, MAX_GUIDANCE, DEFAULT_GUIDANCE = 0.0, 20.0, 2.5
MAX_SEED = 2**32 - 1


@dataclass
class GenerationRequest:
    """What to generate from. At least one of `prompt` and `sketch_front`.

    sketch_front / sketch_back: already preprocessed sketch arrays (see service.conditions.sketch).
    body: measurements in cm / degrees, any subset of the 26 GarmentCode names (already range-checked).
    """

    prompt: str | None = None
    sketch_front: np.ndarray | None = None
    sketch_back: np.ndarray | None = None
    body: dict[str, float] = field(default_factory=dict)
    seed: int = 0
    steps: int = DEFAULT_STEPS
    guidance: float = DEFAULT_GUIDANCE
    num_samples: int = 1
    grade: bool = True  # re-size to `body` by grading where the denoiser does not follow the body (BODY_GRADING)

    @property
    def user_prompt(self) -> str:
        """The prompt the user wrote, stripped; "" when there is none (a sketch alone: the sketch reader's is not this)."""
        return (self.prompt or "").strip()


class GenerationInputError(ValueError):
    """A request the generator cannot take; `field` names the offending input (reported as 422)."""

    def __init__(self, field_name: str, message: str):
        super().__init__(f"{field_name}: {message}")
        self.field = field_name
        self.message = message


DIFFUSION = "pattern-diffusion"
# A sample is redrawn (its next attempt's noise) while its decoded pattern is invalid after repair, or is not the
# garment asked for (`attributes.contradictions`: a skirt for "pants", no hood for "a hoodie"); after the last
# attempt the valid draw with the fewest contradictions is returned.
MAX_GENERATION_ATTEMPTS = 6
# From this attempt on, a request's sketch is left out (the denoiser was trained to work without it: sketches
# were dropped a quarter of the time) and the prompt alone is followed: a sketch whose draws keep missing the
# garment it shows pulls the denoiser off it, while the prompt, the user's or the sketch reader's, names it.
TEXT_ONLY_FROM_ATTEMPT = 3
# A sample whose best draw misses only parts the prompt names (`attributes.NAMED_PARTS`: a fitted band for "a straight
# waistband") gets this many draws at most; the wrong garment, up to MAX_GENERATION_ATTEMPTS. On validation [30:110],
# text + sketch + body, redrawing for them up to 6 draws took a request's mean time from 457 to 607 ms and its p90 from
# 991 to 1,504 ms; up to 3 draws, 453 and 979 ms, for about two thirds of the Stitch Acc and attribute accuracy gained
# (docs/results.md, session 25).
NAMED_PART_DRAWS = 3


def without_sketch(feeds: tuple[dict[str, np.ndarray], dict[str, np.ndarray]]) -> tuple[dict, dict]:
    """The condition feeds of the same request without its sketch: the conditional sketch inputs replaced by
    the unconditional ones (no drawing, not present), the encoded text and the body kept."""
    conditional, unconditional = feeds
    if "sketch" not in conditional:
        return feeds
    return {**conditional, "sketch": unconditional["sketch"], "sketch_present": unconditional["sketch_present"]}, unconditional


def attempt_guidance(guidance: float, attempt: int) -> float:
    """The guidance of a sample's attempt: as asked for the first two draws, then 1.5 and 2 times that. A draw
    that was not the garment asked for follows its conditions too weakly; stronger guidance follows them more
    (at the cost of variety, which a redraw no longer needs)."""
    return min(MAX_GUIDANCE, guidance * (1.0 + 0.5 * min(max(attempt - 1, 0), 2)))


# A denoiser whose manifest entry says `"body_grading": "from_mean_body"` draws patterns for the mean body whatever
# the body condition (measured: `benchmarks/body_response.py`, docs/results.md). Its draws are graded from the mean
# body to the request's body (`service.pattern.grading`), the way a pattern maker grades a size to a customer's.
BODY_GRADING = "from_mean_body"


class GenerationFailed(RuntimeError):
    """No valid pattern came out of the allowed attempts (never returned as a broken pattern)."""


class DenoiserSessions:
    """The denoiser's onnxruntime sessions behind the sampler's interface: `prepare(feeds)` once per batch of
    conditions, then `__call__(x, t, prepared)` at every step.

    An export holds two graphs, cut from the whole denoiser graph at export: the context graph computes, once per
    request, everything that depends on the conditions alone (the sketch-body fusion, the text's cross-attention
    keys and values, the attention mask); the step graph takes those tensors by name with the latent and the
    timestep. A single whole graph (no context file) is run as it is, with the conditions at every step.
    """

    def __init__(self, step_path: str | Path, context_path: str | Path | None = None, threads: int | None = None):
        import onnxruntime as ort

        from .models import session_options

        def session(path):
            return ort.InferenceSession(str(path), session_options(threads), providers=["CPUExecutionProvider"])

        self.step = session(step_path)
        self.context = None if context_path is None else session(context_path)
        self.step_inputs = [i.name for i in self.step.get_inputs()]
        self.token_shape = tuple(self.step.get_inputs()[0].shape[1:])  # (39, S): slots x values per slot
        if self.context is not None:
            self.context_inputs = [i.name for i in self.context.get_inputs()]
            self.context_outputs = [o.name for o in self.context.get_outputs()]

    def prepare(self, feeds: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The condition inputs of a batch -> what the step graph reads besides the latent and the timestep."""
        prepared = {k: v for k, v in feeds.items() if k in self.step_inputs}
        if self.context is not None:
            outputs = self.context.run(self.context_outputs, {k: feeds[k] for k in self.context_inputs})
            prepared.update(zip(self.context_outputs, outputs))
        return prepared

    def __call__(self, x: np.ndarray, t: np.ndarray, prepared: dict[str, np.ndarray]) -> np.ndarray:
        """x (B, 39, S), t (B,) -> v (B, 39, S); `prepared` from `prepare` over the same batch."""
        return self.step.run(None, {"latent": x.astype(np.float32), "timestep": t.astype(np.int64), **prepared})[0]


class DenoiserRuntime(DenoiserSessions):
    """The committed DiT denoiser (x_t, t, text, [sketch, body]) -> v, with its manifest entry."""

    def __init__(self, model_dir, threads: int | None = None):
        from .models import model_entry

        self.entry = model_entry(DIFFUSION, model_dir)
        files = self.entry["files"]
        context = files.get("context")
        super().__init__(Path(model_dir) / files["denoiser"]["path"],
                         None if context is None else Path(model_dir) / context["path"], threads)
        self.conditions = list(self.entry["conditions"])  # e.g. ["text"] or ["text", "sketch", "body"]
        self.latent_scale = float(self.entry["latent_scale"])
        self.clip_x0 = float(self.entry.get("clip_x0", 1.0)) / self.latent_scale
        # The auto-encoder whose codes the denoiser learned (exports before session 9 did not record it).
        self.latent_space = self.entry.get("latent_space")


def check_latent_space(denoiser: DenoiserRuntime, autoencoder) -> None:
    """A denoiser and an auto-encoder work together only in the latent space the denoiser was trained in (founded by
    the same encoder file, `entry_latent_space`), and where its slot tokens hold the decoder's latent. Anything else would
    decode noise, so it is refused at load, naming both."""
    from .autoencoder import reads_latent_space
    from .models import ModelUnavailable

    size = int(np.prod(denoiser.token_shape))
    if size != int(np.prod(autoencoder.latent_shape)):
        raise ModelUnavailable(f"{DIFFUSION} {denoiser.entry['version']} samples slot tokens {list(denoiser.token_shape)}, "
                               f"which do not hold the latent {list(autoencoder.latent_shape)} of {autoencoder.name} {autoencoder.version}")
    space = denoiser.latent_space
    if space is not None and not reads_latent_space(space, autoencoder.entry):
        raise ModelUnavailable(f"{DIFFUSION} {denoiser.entry['version']} was trained on the codes of {autoencoder.name} "
                               f"{space['autoencoder_version']}, not of the installed {autoencoder.version}: export both together")


def initial_noise(seed: int, sample: int, attempt: int, shape: tuple[int, int]) -> np.ndarray:
    """x_T of one sample, (39, S) float32: fixed by (seed, sample index, attempt)."""
    return np.random.default_rng([seed, sample, attempt]).standard_normal(shape).astype(np.float32)


def guided_sample(
    denoiser,
    noise: np.ndarray,
    conditional: dict[str, np.ndarray],
    unconditional: dict[str, np.ndarray],
    steps: int,
    guidance: float,
    clip_x0: float | None = None,
    text_only: dict[str, np.ndarray] | None = None,
    sketch_guidance: float | None = None,
    known_x0: np.ndarray | None = None,
    known: np.ndarray | None = None,
) -> np.ndarray:
    """DDIM with classifier-free guidance, conditional and unconditional passes batched in one call.

    noise (B, 39, S); condition dicts hold arrays of batch B. Returns x_0 (B, 39, S) in scaled latent units.
    `denoiser` is the ONNX sessions here (`DenoiserSessions`) and the torch model in the parity test: its
    `prepare(feeds)` runs once, on the conditions of all passes, and `denoiser(x, t, prepared) -> v` every step.

    With `text_only` (the conditional feeds without the sketch) and `sketch_guidance`, the guidance is composed
    (Liu et al. 2022, "Compositional Visual Generation"): v = v_u + guidance (v_text - v_u) + sketch_guidance
    (v_cond - v_text), a third pass a step. sketch_guidance = guidance is the two-pass sampler's result.

    known (B, 39) bool with known_x0 (B, 39, S): slot tokens whose clean value is given (the slots a sketch leaves
    empty), held there at every step (`DDIMScheduler.step`).
    """
    from .scheduler import DDIMScheduler

    scheduler = DDIMScheduler(steps, clip_x0=clip_x0)
    b = noise.shape[0]
    passes = [conditional, unconditional] if text_only is None else [conditional, unconditional, text_only]
    prepared = denoiser.prepare({k: np.concatenate([p[k] for p in passes]) for k in conditional})  # (2B or 3B, ...)
    x = noise.astype(np.float64)
    for index, t in enumerate(scheduler.timesteps):
        v = denoiser(np.concatenate([x] * len(passes)).astype(np.float32), np.full(len(passes) * b, t, dtype=np.int64),
                     prepared).astype(np.float64)  # (passes * B, 39, S)
        if text_only is None:
            v = v[b:] + guidance * (v[:b] - v[b:])  # (B, 39, S)
        else:
            v_cond, v_uncond, v_text = v[:b], v[b:2 * b], v[2 * b:]  # (B, 39, S) each
            v = v_uncond + guidance * (v_text - v_uncond) + sketch_guidance * (v_cond - v_text)
        x = scheduler.step(v, index, x, known_x0, None if known is None else known[..., None])
    return x


# A sketch without a prompt: the sketch reader's spec sheet names the garment, but only the sketch shows its panels.
# There the sketch's part of the guidance is this many times the text's (`guided_sample`, composed guidance). On
# validation [30:268] of the shared data, sketch only, 1.7.0, guidance 3: Panel Acc 48.3 / 51.3 / 55.5 / 55.5% at a
# sketch guidance of 3 / 5 / 7 / 9, Panel L2 8.42 / 8.59 / 8.91 / 9.15 cm (docs/results.md, session 21). With a
# prompt given, a stronger sketch guidance did not help (Panel Acc 79.0 / 79.0 / 76.5% at 3 / 5 / 7).
SKETCH_LED_SKETCH_GUIDANCE = 7.0 / 3.0
# The sketch reader's readings a sketch-only pattern is drawn to (`PatternGenerator.drawn_as_asked`).
SKETCH_READ_LENGTHS = ("bottom_length", "sleeve_length", "left_sleeve_length", "top_length")


def pad_tokens(features: np.ndarray, mask: np.ndarray, length: int) -> tuple[np.ndarray, np.ndarray]:
    """(B, L, D), (B, L) -> padded to `length` tokens (padding masked out)."""
    b, current, d = features.shape
    out = np.zeros((b, length, d), dtype=np.float32)
    out_mask = np.zeros((b, length), dtype=bool)
    out[:, :current], out_mask[:, :current] = features, mask
    return out, out_mask


class PatternGenerator:
    """Text / sketch / body -> valid GarmentCode patterns, through the committed ONNX models."""

    def __init__(self, model_dir=None, threads: int | None = None, autoencoder=None, read_sketches: bool = True,
                 check_attributes: bool = True, grade_bodies: bool = True, prompt_slots: bool = True,
                 draw_as_asked: bool = True):
        """read_sketches: a sketch without a prompt is read by the sketch reader (when installed) into a prompt;
        check_attributes: a draw that contradicts the asked-for garment, or whose panels no garment has together
        (`makeable_slots`), is redrawn; grade_bodies: draws of a denoiser that draws for the mean body are graded to
        the request's body (BODY_GRADING); prompt_slots: the panel slots the prompt's words fix are held
        (`sure_slots`); draw_as_asked: the necklines and lengths the prompt names, or without one the lengths the
        sketch reader reads, are drawn so (`drawn_as_asked`). All off: the bare model."""
        from ..conditions.body import complete_measurements
        from ..conditions.sketch import SKETCH_SIZE
        from .autoencoder import PatternAutoEncoderRuntime
        from .models import MODEL_DIR, ModelUnavailable
        from .sketch_reader import SketchReaderRuntime, SlotReaderRuntime
        from .text_encoder import TextEncoderRuntime

        model_dir = MODEL_DIR if model_dir is None else model_dir
        self.denoiser = DenoiserRuntime(model_dir, threads)
        # The service passes the auto-encoder it already loaded: one copy of it per worker.
        self.autoencoder = autoencoder if autoencoder is not None else PatternAutoEncoderRuntime(model_dir, threads)
        check_latent_space(self.denoiser, self.autoencoder)
        self.text_encoder = TextEncoderRuntime(model_dir, threads)
        self.sketch_size = SKETCH_SIZE
        self.sketch_reader = None
        if read_sketches and "sketch" in self.denoiser.conditions:
            try:
                self.sketch_reader = SketchReaderRuntime(model_dir, threads)
            except ModelUnavailable:
                pass  # sketches then condition the denoiser alone
        self.slot_reader = None
        if read_sketches and "sketch" in self.denoiser.conditions:
            try:
                self.slot_reader = SlotReaderRuntime(model_dir, threads)
            except ModelUnavailable:
                pass  # every slot is then the denoiser's to fill or leave
        # The latent a slot read as empty is held at: the auto-encoder's (None where its entry has none: no slot is held).
        self.empty_latent = self.autoencoder.empty_slot_latent
        self.prompt_slots = prompt_slots
        self.draw_as_asked = draw_as_asked
        self.check_attributes = check_attributes
        self.grades_bodies = grade_bodies and self.denoiser.entry.get("body_grading") == BODY_GRADING
        self.mean_body = complete_measurements({})  # the body a BODY_GRADING denoiser draws for

    def describe(self) -> list[dict]:
        entries = []
        parts = [(DIFFUSION, self.denoiser.entry), ("pattern-autoencoder", self.autoencoder.entry), ("text-encoder", self.text_encoder.entry)]
        for reader in (self.sketch_reader, self.slot_reader):
            if reader is not None:
                parts.append((reader.entry["name"], reader.entry))
        for name, entry in parts:
            entries.append({
                "name": name,
                "version": entry["version"],
                "files": {role: item["sha256"] for role, item in entry["files"].items()},
                "latent_shape": entry.get("latent_shape", self.autoencoder.entry["latent_shape"] if name == DIFFUSION else None),
                "conditions": entry.get("conditions", []),
            })
        return entries

    def resolve_prompt(self, request: GenerationRequest) -> tuple[str, object | None]:
        """(the prompt the text encoder gets, the garment asked for as `GarmentAttributes` or None).

        A given prompt is read by `captions.prompt_attributes`. A sketch without a prompt is read by the sketch
        reader, and its reading written as a spec-sheet caption (a form the generator was trained on), so that the garment
        drawn becomes a garment asked for in words the generator follows.
        """
        from ..conditions.captions import prompt_attributes, spec_sheet

        prompt = request.user_prompt
        if prompt:
            return prompt, prompt_attributes(prompt)
        if request.sketch_front is not None and self.sketch_reader is not None:
            attributes = self.sketch_reader.read(request.sketch_front).attributes
            return spec_sheet(attributes), attributes
        return "", None

    def condition_feeds(self, request: GenerationRequest, prompt: str | None = None) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """The denoiser's condition inputs for one sample (batch 1): (conditional, unconditional)."""
        from ..conditions.body import complete_measurements, normalize_body

        prompt = self.resolve_prompt(request)[0] if prompt is None else prompt
        features, mask = self.text_encoder.encode([prompt, ""])  # (2, L, 384), (2, L)
        conditional = {"text_features": features[:1], "text_mask": mask[:1]}
        unconditional = {"text_features": features[1:], "text_mask": mask[1:]}
        if "sketch" in self.denoiser.conditions:
            views = np.zeros((1, 2, self.sketch_size, self.sketch_size), dtype=np.float32)
            present = request.sketch_front is not None
            if present:
                views[0, 0] = request.sketch_front
                # One view given: the other view is the same drawing (a flat's back mostly mirrors its front).
                views[0, 1] = request.sketch_back if request.sketch_back is not None else request.sketch_front[:, ::-1]
            body = normalize_body(complete_measurements(request.body))[None].astype(np.float32)  # (1, 26)
            conditional.update(sketch=views, sketch_present=np.array([float(present)], dtype=np.float32), body=body)
            unconditional.update(sketch=np.zeros_like(views), sketch_present=np.zeros(1, dtype=np.float32), body=body)
        elif request.sketch_front is not None and not prompt:
            raise GenerationInputError("sketch", "the installed generator takes text only; give a prompt")
        return conditional, unconditional

    def generate(self, request: GenerationRequest) -> list:
        """`num_samples` valid patterns. A sample that decodes invalid, or that is not the garment asked for, is
        redrawn with its next attempt; the valid draw with the fewest contradictions is kept."""
        from ..conditions.attributes import BodyLengths
        from ..conditions.body import complete_measurements
        from ..conditions.lengths import fit_lengths
        from ..conditions.necklines import shape_necklines

        check_request(request)
        prompt, stated = self.resolve_prompt(request)
        as_asked = self.drawn_as_asked(request, stated)
        requested = stated if self.check_attributes else None
        body = complete_measurements(request.body)
        lengths = BodyLengths.from_measurements(body)
        graded_to = body if self.grades_bodies and request.grade and request.body else None
        best: list = [None] * request.num_samples  # (misses, of them named parts, spec) of each sample's best valid draw
        feeds = self.condition_feeds(request, prompt)  # the conditions are encoded once, whatever the attempts
        sure = self.sure_slots(request)  # read once, whatever the attempts
        empty = None if sure is None else sure[0]
        # A draw that leaves one of these empty misses a part of the sketch (a check, like the attributes').
        filled = None if sure is None or not self.check_attributes else sure[1]
        text_feeds = without_sketch(feeds) if prompt and requested is not None and request.sketch_front is not None else feeds
        named = bool(request.user_prompt)  # the prompt is the user's: the parts it names are checked too
        for attempt in range(MAX_GENERATION_ATTEMPTS):
            pending = [i for i, b in enumerate(best) if b is None or b[0] > b[1] or (b[0] > 0 and attempt < NAMED_PART_DRAWS)]
            if not pending:
                break
            # Noise is fixed by (seed, sample index, attempt): sample i keeps its own stream.
            latents = self.sample_latents(feeds if attempt < TEXT_ONLY_FROM_ATTEMPT else text_feeds, request, pending,
                                          [attempt] * len(pending), attempt_guidance(request.guidance, attempt), empty)
            for i, latent in zip(pending, latents):
                drawn = self._valid_pattern(latent, graded_to)
                if drawn is None:
                    continue
                spec, came_apart = drawn
                if as_asked is not None:
                    spec, _ = shape_necklines(spec, as_asked)
                    spec, _ = fit_lengths(spec, as_asked, lengths)
                misses, parts = draw_misses(requested, spec, lengths, came_apart, filled, named_parts=named,
                                            makeable=self.check_attributes)
                if best[i] is None or misses < best[i][0]:
                    best[i] = (misses, parts, spec)
        if any(b is None for b in best):
            raise GenerationFailed(f"no valid pattern in {MAX_GENERATION_ATTEMPTS} attempts for seed {request.seed}; try another seed")
        return [spec for _, _, spec in best]

    def first_draws(self, request: GenerationRequest) -> list:
        """The decoded first draw of each sample (`DecodedPattern`: repaired, validated and made one piece, its
        `apart` naming the panels that were not; not yet checked against the request or graded): what the denoiser
        itself gives, for benchmarks."""
        check_request(request)
        feeds = self.condition_feeds(request)
        indices = list(range(request.num_samples))
        latents = self.sample_latents(feeds, request, indices, [0] * len(indices), attempt_guidance(request.guidance, 0),
                                      self.empty_slots(request))
        return [self.autoencoder.decode_latent(latent) for latent in latents]

    def _valid_pattern(self, latent: np.ndarray, body: dict[str, float] | None):
        """(the decoded pattern of one latent, in one piece and graded to `body` when given; whether panels it had
        apart from the garment were sewn back or dropped to make it one piece), or None when it is not valid."""
        from ..pattern.grading import grade_pattern
        from ..pattern.validation import validate_specification

        decoded = self.autoencoder.decode_latent(latent)
        if not decoded.valid:
            return None
        # Sewn back or not, a draw that came apart is less often the garment asked for: on validation [30:130] with
        # 1.4.0, returning the sewn-back draws instead of redrawing them cost 3 points of Panel Acc (65 -> 62%).
        came_apart = bool(decoded.apart) or decoded.rejoined
        if body is None:
            return decoded.specification, came_apart
        graded = grade_pattern(decoded.specification, self.mean_body, body)
        return None if validate_specification(graded) else (graded, came_apart)

    def drawn_as_asked(self, request: GenerationRequest, stated):
        """What the returned pattern's necklines and lengths are drawn to (`shape_necklines`, `fit_lengths`), or None:
        with a prompt, what its words name; with a sketch alone, the lengths the sketch reader reads off it, which it
        reads better than the denoiser draws them (on validation [30:268]: bottom length 52% against 32%, sleeve
        length 80% against 75%, top length 92% against 89%; docs/results.md, session 24). The reader reads no
        neckline."""
        from ..conditions.attributes import GarmentAttributes

        if not self.draw_as_asked or stated is None:
            return None
        if request.user_prompt:
            return stated
        return GarmentAttributes(**{name: getattr(stated, name) for name in SKETCH_READ_LENGTHS})

    def sketch_led(self, request: GenerationRequest, conditional: dict[str, np.ndarray]) -> bool:
        """Whether a draw is led by the sketch: no prompt given but the sketch reader's, and the sketch in the feeds
        (not left out by a late redraw). Without a reader the text pass would be the unconditional one, and composing
        would only scale the guidance: that is not what was measured."""
        present = conditional.get("sketch_present")
        return (self.sketch_reader is not None and not request.user_prompt
                and present is not None and bool(present[0] > 0))

    def sure_slots(self, request: GenerationRequest) -> tuple[np.ndarray, np.ndarray] | None:
        """((39,) bool the slots the request surely leaves empty, (39,) bool those it surely fills), or None where
        nothing is sure. Two readings, joined: what the prompt's words fix (`attribute_slots`: "sleeveless" empties
        the sleeves, "banded cuffs" fills the bands), and the slot reader's reading of the sketch. A caption names
        about half of a garment's parts and no count of gores or tiers; the drawing shows them (docs/results.md,
        sessions 22 and 24). Where the two disagree the prompt wins: the user said it."""
        from ..conditions.attributes import attribute_slots
        from ..conditions.captions import prompt_attributes

        prompt = request.user_prompt
        stated = attribute_slots(prompt_attributes(prompt)) if prompt and self.prompt_slots else None
        drawn = None
        if self.slot_reader is not None and request.sketch_front is not None:
            drawn = self.slot_reader.sure_slots(request.sketch_front, request.sketch_back)
        if stated is None or drawn is None:
            return stated if drawn is None else drawn
        empty = (stated[0] | drawn[0]) & ~stated[1]
        return empty, (stated[1] | drawn[1]) & ~stated[0]

    def empty_slots(self, request: GenerationRequest) -> np.ndarray | None:
        """(39,) bool: the slots the request surely leaves empty (`sure_slots`: its prompt's words, its sketch), or None."""
        sure = self.sure_slots(request)
        return None if sure is None else sure[0]

    def sample_latents(self, feeds, request: GenerationRequest, indices: list[int], attempts: list[int], guidance: float,
                       empty: np.ndarray | None = None, noise: np.ndarray | None = None) -> np.ndarray:
        """Latents (n, 39 G, d) on the code grid for the given sample indices and their attempt numbers, from the
        condition feeds of `condition_feeds` (the sampler as `generate` runs it, before decoding). `empty` (39,) bool:
        slots held at the auto-encoder's empty-slot latent (`empty_slots`: those the request leaves empty), whether or
        not the attempt's feeds keep the sketch. `noise` (n, 39, S): x_T of each latent, where a benchmark draws from other
        streams than (seed, sample index, attempt)."""
        conditional, unconditional = feeds
        n = len(indices)
        repeat = lambda batch: {k: np.repeat(v, n, axis=0) for k, v in batch.items()}  # noqa: E731
        if noise is None:
            noise = np.stack([initial_noise(request.seed, i, a, self.denoiser.token_shape) for i, a in zip(indices, attempts)])  # (n, 39, S)
        composed = {}
        if self.sketch_led(request, conditional):
            composed = dict(text_only=repeat(without_sketch(feeds)[0]), sketch_guidance=SKETCH_LED_SKETCH_GUIDANCE * guidance)
        if empty is not None and empty.any() and self.empty_latent is not None:
            empty_x0 = self.empty_latent.reshape(self.denoiser.token_shape) / self.denoiser.latent_scale  # (39, S)
            composed.update(known_x0=np.repeat(empty_x0[None], n, axis=0), known=np.repeat(empty[None], n, axis=0))
        x0 = guided_sample(self.denoiser, noise, repeat(conditional), repeat(unconditional), request.steps, guidance,
                           self.denoiser.clip_x0, **composed)
        latent = (x0 * self.denoiser.latent_scale).reshape(n, *self.autoencoder.latent_shape)  # (n, 39 G, d)
        return self.autoencoder.quantize(np.clip(latent, -1.0, 1.0))


def draw_misses(requested, spec, lengths, came_apart: bool, filled: np.ndarray | None, named_parts: bool,
                makeable: bool) -> tuple[int, int]:
    """(how many misses a draw counts, and of them the parts the prompt names otherwise drawn): what `generate` ranks
    a sample's draws by, the fewest first. A draw whose panels came apart from the garment (sewn back or dropped)
    ranks below one that came whole, and so does one whose panel set no garment has (`makeable_slots`: a gap after the
    gores); with the asked-for garment's contradictions (`_asked_misses`) and the sketch's surely filled slots it
    leaves empty (`_slot_misses`)."""
    contradicted, parts = _asked_misses(requested, spec, lengths, named_parts=named_parts)
    return contradicted + parts + int(came_apart) + _slot_misses(filled, spec, makeable), parts


def _slot_misses(filled: np.ndarray | None, spec, makeable: bool) -> int:
    """How many of the slots a sketch surely fills (`SlotReaderRuntime.sure_slots`) the pattern leaves empty, plus,
    with `makeable`, 1 where its panels fill a set of slots GarmentCode's design space never makes
    (`makeable_slots`). Of the 40 wrong panel counts on validation [30:268] (t+s+b, session 28's models), 16 were such
    sets (docs/results.md, session 29)."""
    from ..pattern.panel_slots import makeable_slots, occupied_slots

    occupied = occupied_slots(spec.pattern.panels)  # (39,) bool
    left_empty = 0 if filled is None else int((filled & ~occupied).sum())
    return left_empty + int(makeable and not makeable_slots(occupied))


def _asked_misses(requested, spec, lengths, named_parts: bool = False) -> tuple[int, int]:
    """(how many defining properties of the asked-for garment the pattern contradicts, and with `named_parts` (the
    user's own prompt, not the sketch reader's reading) how many of the parts it names it draws otherwise:
    `attributes.parts_drawn_otherwise`, a fitted waistband for a straight one); (0, 0) when nothing was asked."""
    from ..conditions.attributes import DEFINING_PROPERTIES, NAMED_PARTS, contradictions, parts_drawn_otherwise, pattern_attributes

    if requested is None:
        return 0, 0
    try:
        found = pattern_attributes(spec, lengths, decoded=True)
    except Exception:  # noqa: BLE001 - the reading is rules over geometry; a pattern it cannot read is a miss, not a failed request
        return len(DEFINING_PROPERTIES), len(NAMED_PARTS) if named_parts else 0
    return len(contradictions(requested, found)), len(parts_drawn_otherwise(requested, found)) if named_parts else 0


def check_request(request: GenerationRequest) -> None:
    """The limits of a request (the HTTP layer checks them first; this guards direct callers)."""
    if not (request.prompt and request.prompt.strip()) and request.sketch_front is None:
        raise GenerationInputError("prompt", "give a prompt, a sketch, or both")
    if request.prompt is not None and len(request.prompt) > MAX_PROMPT_CHARS:
        raise GenerationInputError("prompt", f"at most {MAX_PROMPT_CHARS} characters, not {len(request.prompt)}")
    if not 1 <= request.num_samples <= MAX_SAMPLES:
        raise GenerationInputError("num_samples", f"must be in 1..{MAX_SAMPLES}")
    if not MIN_STEPS <= request.steps <= MAX_STEPS:
        raise GenerationInputError("steps", f"must be in {MIN_STEPS}..{MAX_STEPS}")
    if not (MIN_GUIDANCE <= request.guidance <= MAX_GUIDANCE) or not np.isfinite(request.guidance):
        raise GenerationInputError("guidance", f"must be in {MIN_GUIDANCE}..{MAX_GUIDANCE}")
    if not 0 <= request.seed <= MAX_SEED:
        raise GenerationInputError("seed", f"must be in 0..{MAX_SEED}")
