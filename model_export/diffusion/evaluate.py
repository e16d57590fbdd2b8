"""Evaluation of the shipped generator: `sewingldm evaluate generate --data DIR --conditions text[,sketch][,body]`.

For each sample, generate from its own conditions (a caption of its design, its clean front/back drawing, its
body) through the runtime pipeline and score the result against the sample's real pattern: the Table-2
metrics of the auto-encoder, the failure rate, attribute accuracy (attributes read back from the generated
geometry versus what was asked: the prompt's, as issue 5 defines it, and versus the design's whole description,
the stricter figure of sessions 1-10) and diversity across seeds (share of seed pairs whose patterns differ in
panel set, and the mean latent distance between seeds).
"""

from __future__ import annotations

import sys

import numpy as np
from tqdm import tqdm

from model_export.data import Sample
from model_export.dataset import CAPTIONS_PER_SAMPLE, sample_body, sample_design, sample_rng
from service.conditions.attributes import BodyLengths, GarmentAttributes, attribute_agreement, design_attributes, pattern_attributes
from service.conditions.body import complete_measurements
from service.conditions.captions import caption_variants, prompt_attributes
from service.conditions.sketch import clean_drawings
from service.inference.pipeline import GenerationFailed, GenerationRequest, PatternGenerator
from service.pattern.metrics import ReconstructionScores, format_table2

CONDITIONS = ("text", "sketch", "body")


def sample_request(sample: Sample, conditions: tuple[str, ...], seed: int, steps: int, guidance: float) -> tuple[GenerationRequest, object]:
    """The generation request made from a sample's own conditions, and the sample's design attributes."""
    spec = sample.load_pattern()
    attributes = design_attributes(sample_design(sample))
    prompt = None
    if "text" in conditions:
        captions = caption_variants(attributes, int(sample_rng(sample.sample_id, 1, "eval-caption").integers(2**31)), CAPTIONS_PER_SAMPLE)
        prompt = captions[int(sample_rng(sample.sample_id, 1, "eval-pick").integers(len(captions)))]
    front = back = None
    if "sketch" in conditions:
        drawings = clean_drawings(spec, sample_body(sample))
        front, back = drawings["front"], drawings["back"]
    body = sample_body(sample) if "body" in conditions else {}
    request = GenerationRequest(prompt=prompt, sketch_front=front, sketch_back=back, body=body, seed=seed, steps=steps, guidance=guidance)
    return request, attributes


def asked_attributes(request: GenerationRequest, design: GarmentAttributes) -> GarmentAttributes:
    """What a generation was asked for: the attributes its prompt states (a caption names about half of a
    design's; what it leaves out, the generator is free to choose), or without a prompt the design's own (a
    sketch shows the whole garment)."""
    return prompt_attributes(request.prompt) if request.prompt else design


def panel_set(spec) -> frozenset:
    return frozenset(spec.pattern.panels)


def evaluate_generation(
    generator: PatternGenerator,
    samples: list[Sample],
    conditions: tuple[str, ...],
    steps: int,
    guidance: float,
    diversity_seeds: int = 3,
    seed: int = 0,
) -> dict:
    scores = ReconstructionScores()
    agreement: dict[str, list[bool]] = {}  # per attribute, generated vs asked (`asked_attributes`)
    agreement_design: dict[str, list[bool]] = {}  # per attribute, generated vs the design's whole description
    differing_pairs, pairs, latent_distances, failed = 0, 0, [], []
    for sample in tqdm(samples, desc="evaluate generate", unit="pattern", disable=not sys.stderr.isatty()):
        request, attributes = sample_request(sample, conditions, seed=seed, steps=steps, guidance=guidance)
        try:
            generated = generator.generate(request)[0]
        except GenerationFailed:
            scores.add(sample.load_pattern(), None, False, sample.sample_id)
            failed.append(sample.sample_id)
            continue
        scores.add(sample.load_pattern(), generated, True, sample.sample_id)
        # Read on the request's body, as the pipeline's redraw check does: lengths are classed against the body.
        found = pattern_attributes(generated, BodyLengths.from_measurements(complete_measurements(request.body)), decoded=True)
        for name, same in attribute_agreement(found, asked_attributes(request, attributes)).items():
            agreement.setdefault(name, []).append(bool(same))
        for name, same in attribute_agreement(found, attributes).items():
            agreement_design.setdefault(name, []).append(bool(same))
        if diversity_seeds > 1:
            latents = [generator.autoencoder.encode_latent(generated)]
            sets = [panel_set(generated)]
            for other_seed in range(seed + 1, seed + diversity_seeds):
                request.seed = other_seed
                try:
                    other = generator.generate(request)[0]
                except GenerationFailed:
                    continue
                latents.append(generator.autoencoder.encode_latent(other))
                sets.append(panel_set(other))
            for a in range(len(sets)):
                for b in range(a + 1, len(sets)):
                    pairs += 1
                    differing_pairs += sets[a] != sets[b]
                    latent_distances.append(float(np.abs(latents[a] - latents[b]).mean()))
    metrics = scores.summary()
    metrics["attribute_accuracy"] = _mean_agreement(agreement)
    metrics["attribute_accuracy_design"] = _mean_agreement(agreement_design)
    metrics["diversity_panel_sets"] = differing_pairs / pairs if pairs else 0.0
    metrics["diversity_latent_l1"] = float(np.mean(latent_distances)) if latent_distances else 0.0
    return {"metrics": metrics, "attributes": _per_attribute(agreement), "attributes_design": _per_attribute(agreement_design),
            "failures": scores.failure_ids + failed}


def _per_attribute(agreement: dict[str, list[bool]]) -> dict[str, float]:
    """The share of patterns that agree, per attribute."""
    return {name: float(np.mean(values)) for name, values in agreement.items()}


def _mean_agreement(agreement: dict[str, list[bool]]) -> float:
    """The share of all (pattern, attribute) comparisons that agree (0 when none was made)."""
    values = [v for values in agreement.values() for v in values]
    return float(np.mean(values)) if values else 0.0


def record_generation_metrics(model_dir, conditions: tuple[str, ...], result: dict, *, split: str, data: str, steps: int,
                              guidance: float, bare: bool = False) -> None:
    """Write one evaluation (`evaluate_generation`'s result, or its JSON file read back) into the manifest's
    generator entry, keyed by its conditions: a candidate evaluated in its own folder is recorded when it ships
    without being evaluated again (the evaluation is seeded, so a rerun would give the same figures)."""
    from service.inference.models import read_manifest, write_manifest
    from service.inference.pipeline import DIFFUSION

    manifest = read_manifest(model_dir)
    metrics = manifest["models"][DIFFUSION].setdefault("metrics", {})
    metrics[",".join(conditions) + (" (bare)" if bare else "")] = {
        **result["metrics"], "attributes": result["attributes"], "attributes_design": result["attributes_design"],
        "split": split, "data": str(data), "steps": steps, "guidance": guidance}
    write_manifest(manifest, model_dir)


def format_generation_metrics(metrics: dict, attributes: dict) -> str:
    m = metrics
    text = (
        format_table2(m) + ", "
        f"attribute accuracy {100 * m['attribute_accuracy']:.1f}% (of the whole design {100 * m.get('attribute_accuracy_design', 0.0):.1f}%), diversity: {100 * m['diversity_panel_sets']:.0f}% of seed pairs "
        f"differ in panels, latent L1 {m['diversity_latent_l1']:.3f}"
    )
    if attributes:
        text += "\n  attributes asked for: " + ", ".join(f"{k} {100 * v:.1f}%" for k, v in sorted(attributes.items()))
    return text
