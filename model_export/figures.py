"""Pictures for the docs, made from built data and shipped models.

    python -m model_export.figures dataset --dataset runs/dataset --out docs/dataset_grid.png
    python -m model_export.figures generate --out docs/generated_grid.png [--prompts FILE]
    python -m model_export.figures engine --data ../shared/data/garmentcodedata --out docs/engine_grid.png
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


ENGINE_DESIGNS = ["rand_05PQL1BU0S", "rand_080HTM498A", "rand_3M2ONX1D40", "rand_0CPIL3JGXE", "rand_0BC49T2K2O",
                  "rand_0ST16BRT1M", "rand_04IMMO8WDD"]
# fitted top with sleeves and a turtle neck, hooded top over a skirt, sleeveless shirt, pencil skirt,
# pants with a fitted band, tiered skirt, godet skirt


def engine_grid(data_dir: str | Path, out: str | Path, scale_px_per_cm: float = 1.6) -> None:
    """Real designs (rows) made by the engine on four sampled bodies (columns: the 3rd/97th percentiles of height
    and of hips over height: short, tall, slim, broad), drawn
    from the front at one scale over a body proxy (a rectangle from the floor to the body's height)."""
    from PIL import Image, ImageDraw

    from model_export.data import read_design_values
    from model_export.engine.component import ImpossibleDesign
    from model_export.engine.garment import build_pattern, complete_body
    from model_export.engine.sample import design_kind
    from service.conditions.body import sample_bodies
    from service.conditions.sketch import projected_views
    from service.pattern.spec import parse_specification

    pool = sample_bodies(1000, seed=11)

    def at(share: float, key) -> dict:  # the body at that share of the pool, ordered by `key`
        return sorted(pool, key=key)[int(share * (len(pool) - 1))]

    bodies = {
        "short": at(0.03, lambda b: b["height"]),
        "tall": at(0.97, lambda b: b["height"]),
        "slim": at(0.03, lambda b: b["hips"] / b["height"]),
        "broad": at(0.97, lambda b: b["hips"] / b["height"]),
    }
    cell_w, cell_h, label_h = int(150 * scale_px_per_cm), int(215 * scale_px_per_cm), 34
    sheet = Image.new("RGB", (cell_w * len(bodies), (cell_h + label_h) * len(ENGINE_DESIGNS)), "white")
    draw = ImageDraw.Draw(sheet)
    for row, sample_id in enumerate(ENGINE_DESIGNS):
        design = read_design_values(Path(data_dir) / sample_id / f"{sample_id}_design_params.yaml")
        for col, (kind, body) in enumerate(bodies.items()):
            x0, y0 = col * cell_w, row * (cell_h + label_h)
            full = complete_body(body)
            to_px = lambda p: (x0 + cell_w / 2 + p[0] * scale_px_per_cm, y0 + label_h + cell_h - p[1] * scale_px_per_cm)  # noqa: E731
            draw.rectangle([to_px((-full["hips"] / (2 * np.pi), full["height"])), to_px((full["hips"] / (2 * np.pi), 0))],
                           outline=(210, 210, 210))
            try:
                spec = parse_specification(build_pattern(design, body))
            except ImpossibleDesign as error:  # shown, as the engine reports it
                draw.text((x0 + 4, y0 + label_h + cell_h / 2), "\n".join(textwrap.wrap(f"rejected: {error}", 30)), fill=(160, 0, 0))
                continue
            for panel in projected_views(spec)["front"]:
                draw.polygon([to_px(p) for p in panel.outline], fill=(235, 242, 255), outline=(20, 40, 120))
            draw.text((x0 + 4, y0 + 4), f"{design_kind(design)}\n{kind}: {full['height']:.0f} cm tall, hips {full['hips']:.0f} cm",
                      fill="black")
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    sheet.save(out)


DRAPE_SAMPLES = ["rand_04ANOD2PBA", "rand_023FMIGQK0", "rand_0ST16BRT1M", "rand_04IMMO8WDD", "rand_0BC49T2K2O",
                 "rand_1328ERLDIC", "rand_0VETSMXGD4", "rand_1GRF3I4SCU", "rand_0O9URARTRE", "rand_0734NLMRN9",
                 "rand_194LO8IL86", "rand_1CD3YYRON6"]


def drape_grid(data_dir: str | Path, out: str | Path, tile_px: int = 160) -> None:
    """For a dozen real garments: the flat-panel projection, then the drape as clean line art (front), pencil,
    photo edge map, fashion flat, two random styles, and the back: each as the model sees it (after preprocess_sketch)."""
    from PIL import Image, ImageDraw

    from service.conditions.sketch import StrokeStyle, draw_sketch, preprocess_sketch, random_style
    from service.pattern.spec import load_specification

    columns = ["flat panels", "drape: line", "pencil", "edge map", "fashion flat", "random", "random", "back: line"]
    label_h = 18
    sheet = Image.new("L", (tile_px * len(columns), label_h + tile_px * len(DRAPE_SAMPLES)), 255)
    draw = ImageDraw.Draw(sheet)
    for c, name in enumerate(columns):
        draw.text((c * tile_px + 4, 3), name, fill=0)
    for r, sample_id in enumerate(DRAPE_SAMPLES):
        spec = load_specification(Path(data_dir) / sample_id / f"{sample_id}_specification.json")
        rng = np.random.default_rng(r)
        images = [draw_sketch(spec, "front", StrokeStyle(width_px=2.5), flat=True),
                  draw_sketch(spec, "front", StrokeStyle(width_px=2.5)),
                  draw_sketch(spec, "front", StrokeStyle(look="pencil", width_px=2.5), rng),
                  draw_sketch(spec, "front", StrokeStyle(look="edges", width_px=1.5), rng),
                  draw_sketch(spec, "front", StrokeStyle(look="flat", width_px=2.5, symmetric=True, seam_share=0.4), rng),
                  draw_sketch(spec, "front", random_style(rng), rng),
                  draw_sketch(spec, "front", random_style(rng), rng),
                  draw_sketch(spec, "back", StrokeStyle(width_px=2.5))]
        for c, image in enumerate(images):
            ink = preprocess_sketch(image)  # (128, 128), what the model sees
            tile = Image.fromarray(np.round(255 - 255 * ink).astype(np.uint8), "L").resize((tile_px, tile_px))
            sheet.paste(tile, (c * tile_px, label_h + r * tile_px))
        draw.text((4, label_h + r * tile_px + 2), sample_id, fill=0)
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    sheet.save(out)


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
    e = sub.add_parser("engine")
    e.add_argument("--data", default="../shared/data/garmentcodedata")
    e.add_argument("--out", default="docs/engine_grid.png")
    r = sub.add_parser("drape")
    r.add_argument("--data", default="../shared/data/garmentcodedata")
    r.add_argument("--out", default="docs/drape_grid.png")
    args = parser.parse_args()
    if args.figure == "drape":
        drape_grid(args.data, args.out)
    elif args.figure == "dataset":
        dataset_grid(args.dataset, args.out)
    elif args.figure == "engine":
        engine_grid(args.data, args.out)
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
