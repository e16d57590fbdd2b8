"""Benchmark: generation of one pattern on this machine's CPU cores, as the service runs it.

    python benchmarks/generate_speed.py [--steps 12] [--guidance 2.5] [--repeats 20] [--threads T] [--sketch | --sketch-only] [--body]

Prints, median and p90 over the prompts: the text encoder, the whole sampler (all steps, guidance batched; with
`--sketch-only`, the sketch read into a prompt and the guidance composed: three passes),
the decoder with repair and validation, and end to end (with `--body`: on sampled bodies, so graded to them where
the installed denoiser is); plus the denoiser's FLOPs: the context graph (once per
request, for both guidance passes), each step's call, and the whole pattern.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from service.conditions.body import sample_bodies  # noqa: E402
from service.inference.pipeline import DEFAULT_GUIDANCE, DEFAULT_STEPS, GenerationRequest, PatternGenerator  # noqa: E402

PROMPTS = [
    "a fitted t-shirt with short sleeves",
    "long pants with a straight waistband",
    "a knee-length circle skirt",
    "hooded top with long sleeves and a pencil skirt",
    "strapless top with a full-length godet skirt",
]


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=DEFAULT_STEPS)
    parser.add_argument("--guidance", type=float, default=DEFAULT_GUIDANCE)
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--sketch", action="store_true", help="also give a sketch (exercises the fusion inputs)")
    parser.add_argument("--body", action="store_true", help="also give a sampled body (every measurement)")
    parser.add_argument("--sketch-only", action="store_true", help="the sketch without a prompt (read by the sketch reader; "
                        "composed guidance, three passes a step)")
    args = parser.parse_args()
    generator = PatternGenerator(threads=args.threads)
    sketch = None
    if args.sketch or args.sketch_only:
        sketch = np.zeros((128, 128), dtype=np.float32)
        sketch[20:108, 30] = sketch[20:108, 98] = sketch[20, 30:98] = sketch[108, 30:98] = 1.0
    bodies = sample_bodies(args.repeats, seed=2) if args.body else [{}] * args.repeats
    text_ms, sampler_ms, decode_ms, total_ms = [], [], [], []
    generator.generate(GenerationRequest(prompt=PROMPTS[0], steps=args.steps, guidance=args.guidance))  # warm up
    for k in range(args.repeats):
        request = GenerationRequest(prompt=None if args.sketch_only else PROMPTS[k % len(PROMPTS)], sketch_front=sketch, body=bodies[k], seed=k, steps=args.steps, guidance=args.guidance)
        t0 = time.perf_counter()
        conditional, unconditional = generator.condition_feeds(request)
        t1 = time.perf_counter()
        latent = generator.sample_latents((conditional, unconditional), request, [0], [0], args.guidance)[0]  # (39 G, d)
        t2 = time.perf_counter()
        generator.autoencoder.decode_latent(latent)
        t3 = time.perf_counter()
        generator.generate(request)
        t4 = time.perf_counter()
        text_ms.append((t1 - t0) * 1e3)
        sampler_ms.append((t2 - t1) * 1e3)
        decode_ms.append((t3 - t2) * 1e3)
        total_ms.append((t4 - t3) * 1e3)
    flops = generator.denoiser.entry["flops"]  # {"context": once per request and pass, "step": per call and pass}
    passes = 3 if generator.sketch_led(request, conditional) else 2  # a sketch-led draw adds the text-only pass
    per_pattern = passes * flops["context"] + passes * args.steps * flops["step"]
    for name, values in (("text encoder", text_ms), ("sampler", sampler_ms), ("decode+repair", decode_ms), ("generate() end to end", total_ms)):
        print(f"{name:>22}: median {statistics.median(values):7.1f} ms, p90 {percentile(values, 90):7.1f} ms")
    print(
        f"summary: {args.steps} steps x {passes} (guidance) = {passes * args.steps} denoiser evaluations, {flops['step'] / 1e9:.2f} GFLOP per call "
        f"after a context of {flops['context'] / 1e9:.2f} GFLOP x {passes}, {per_pattern / 1e9:.1f} GFLOP per pattern; sampler median {statistics.median(sampler_ms) / 1e3:.3f} s, "
        f"end to end median {statistics.median(total_ms) / 1e3:.3f} s"
    )


if __name__ == "__main__":
    main()
