"""Pictures for the docs, made from built data and shipped models.

    python -m model_export.figures dataset --dataset runs/dataset --out docs/dataset_grid.png
    python -m model_export.figures generate --out docs/generated_grid.png [--prompts FILE]
"""

from __future__ import annotations

import argparse
import textwrap
from pathlib import Path

import numpy as np


def _pick_diverse(attributes: list[dict], n: int) -> list[int]:
    """Up to n rows with distinct (kind, top, bottom) where possible, in a fixed order."""
    chosen, seen = [], set()
    for i, a in enumerate(attributes):
        key = (a.get("kind"), a.get("top"), a.get("bottom"))
        if key not in seen:
            seen.add(key)
            chosen.append(i)
        if len(chosen) == n:
            return chosen
    return chosen + [i for i in range(len(attributes)) if i not in chosen][: n - len(chosen)]


def dataset_grid(dataset_dir: str | Path, out: str | Path, n: int = 12) -> None:
    """A dozen garments: clean and styled front/back sketches beside two of their captions."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from model_export.dataset import load_dataset

    data = load_dataset(dataset_dir)
    rows = _pick_diverse(data["attributes"], n)
    fig, axes = plt.subplots(len(rows), 5, figsize=(15, 2.6 * len(rows)), gridspec_kw={"width_ratios": [1, 1, 1, 1, 2.6]})
    titles = ["front, clean", "back, clean", "front, styled", "back, styled", "captions (2 of 8)"]
    for r, i in enumerate(rows):
        sketches = data["sketches"][i]  # (2 views, V, S, S)
        pictures = [sketches[0, 0], sketches[1, 0], sketches[0, -1], sketches[1, -1]]
        for c, picture in enumerate(pictures):
            axes[r, c].imshow(255 - picture, cmap="gray", vmin=0, vmax=255)
            axes[r, c].set_xticks([])
            axes[r, c].set_yticks([])
            if r == 0:
                axes[r, c].set_title(titles[c], fontsize=9)
        captions = data["captions"][i]
        text = data["index"]["ids"][i] + "\n" + "\n".join(textwrap.fill(t, 70) for t in (captions[0], captions[1]))
        axes[r, 4].text(0.0, 0.5, text, fontsize=8, va="center", ha="left", wrap=True)
        axes[r, 4].axis("off")
        if r == 0:
            axes[r, 4].set_title(titles[4], fontsize=9)
    fig.tight_layout()
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=80)
    plt.close(fig)


def generated_grid(out: str | Path, prompts: list[str], seed: int = 0, steps: int = 12, guidance: float = 3.0) -> None:
    """Each prompt beside the front view and the flat panels of the pattern generated from it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from service.inference.pipeline import GenerationFailed, GenerationRequest, PatternGenerator
    from service.pattern.render import render_image

    generator = PatternGenerator()
    fig, axes = plt.subplots(len(prompts), 3, figsize=(12, 3.2 * len(prompts)), gridspec_kw={"width_ratios": [1.6, 1, 1.6]})
    axes = np.atleast_2d(axes)
    for r, prompt in enumerate(prompts):
        axes[r, 0].text(0.0, 0.5, textwrap.fill(prompt, 40), fontsize=10, va="center")
        axes[r, 0].axis("off")
        try:
            spec = generator.generate(GenerationRequest(prompt=prompt, seed=seed, steps=steps, guidance=guidance))[0]
            axes[r, 1].imshow(render_image(spec, "front", 300))
            axes[r, 2].imshow(render_image(spec, "flat", 450))
        except GenerationFailed as error:
            axes[r, 1].text(0.5, 0.5, str(error), ha="center", fontsize=8, wrap=True)
        for c in (1, 2):
            axes[r, c].set_xticks([])
            axes[r, c].set_yticks([])
    fig.tight_layout()
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=80)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="figure", required=True)
    d = sub.add_parser("dataset")
    d.add_argument("--dataset", default="runs/dataset")
    d.add_argument("--out", default="docs/dataset_grid.png")
    g = sub.add_parser("generate")
    g.add_argument("--out", default="docs/generated_grid.png")
    g.add_argument("--prompts", help="a text file with one prompt per line")
    g.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if args.figure == "dataset":
        dataset_grid(args.dataset, args.out)
    else:
        prompts = Path(args.prompts).read_text().splitlines() if args.prompts else DEFAULT_PROMPTS
        generated_grid(args.out, [p for p in prompts if p.strip()], seed=args.seed)


DEFAULT_PROMPTS = [
    "a short-sleeved fitted t-shirt",
    "long trousers with a straight waistband",
    "a knee-length circle skirt",
    "a hoodie with long sleeves",
    "a strapless top with a full-length skirt",
    "a sleeveless shirt dress with a lapel collar",
    "a tiered mini skirt",
    "a pencil skirt that reaches the knee with a fitted waistband",
]

if __name__ == "__main__":
    main()
