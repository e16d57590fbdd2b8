"""The `sewingldm` subcommands of model_export: train, export, evaluate and dataset (registered by entry point)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from service.inference.pipeline import DEFAULT_GUIDANCE, DEFAULT_STEPS


def selected_samples(args) -> list:
    """The samples of `--data` on the chosen `--split` side, the first `--limit` of them."""
    from model_export.data import find_samples, split_samples

    samples = find_samples(args.data)
    if args.split != "all":
        train, validation = split_samples(samples)
        samples = validation if args.split == "validation" else train
    return samples[: args.limit] if args.limit else samples


def trainer(model: str):
    """(config class, train function) of `sewingldm train MODEL`: ae, reader, fusion or diffusion."""
    if model == "ae":
        from model_export.ae.train import TrainConfig, train
    elif model == "reader":
        from model_export.reader.train import TrainConfig, train
    elif model == "fusion":
        from model_export.diffusion.pretrain_fusion import FusionPretrainConfig as TrainConfig
        from model_export.diffusion.pretrain_fusion import pretrain_fusion as train
    else:
        from model_export.diffusion.train import TrainConfig, train
    return TrainConfig, train


def cmd_train(args) -> int:
    TrainConfig, train = trainer(args.model)
    cfg = TrainConfig.from_file(args.config)
    if args.threads:
        cfg.threads = args.threads
    result = train(cfg)
    return 3 if isinstance(result, dict) and result.get("stopped") else 0


def cmd_dataset_build(args) -> int:
    from model_export.dataset import build_dataset

    index = build_dataset(args.src, args.out, seed=args.seed, limit=args.limit)
    print(
        f"dataset build: {len(index['ids'])} samples ({sum(index['validation'])} validation), {len(index['skipped'])} skipped, "
        f"{index['seconds']:.1f} s wall = {index['samples_per_second']:.1f} samples/s; {index['cpu_seconds']:.1f} CPU s = "
        f"{index['samples_per_cpu_second']:.1f} samples per CPU second (one process, one core); into {args.out}"
    )
    return 0


def cmd_dataset_reader(args) -> int:
    from model_export.reader.data import build_reader_set

    summary = build_reader_set(args.src, args.out, variants=args.variants, seed=args.seed, limit=args.limit, back=args.back,
                               clean=args.clean)
    print(f"reader set: {summary['samples']} samples x {summary['variants']} drawings ({summary['validation']} validation), "
          f"{len(summary['skipped'])} skipped, {summary['seconds']:.1f} s = {summary['drawings_per_second']:.1f} drawings/s; into {args.out}")
    return 0


def cmd_dataset_drawn(args) -> int:
    from model_export.diffusion.drawn_codes import build_drawn_codes

    conditions = tuple(c.strip() for c in args.conditions.split(",") if c.strip())
    build_drawn_codes(args.src, args.out, conditions, seed=args.seed, limit=args.limit, model_dir=args.model_dir)
    return 0


def cmd_dataset_searched(args) -> int:
    from model_export.ae.searched_codes import build_searched_codes

    build_searched_codes(args.src, args.out, steps=args.steps, limit=args.limit, model_dir=args.model_dir,
                         batch_size=args.batch_size)
    return 0


def cmd_evaluate_generate(args) -> int:
    from model_export.diffusion.evaluate import CONDITIONS, evaluate_generation, format_generation_metrics, record_generation_metrics
    from service.inference.pipeline import PatternGenerator

    conditions = tuple(c.strip() for c in args.conditions.split(",") if c.strip())
    unknown = [c for c in conditions if c not in CONDITIONS]
    if unknown or not conditions:
        print(f"--conditions takes a comma-separated subset of {','.join(CONDITIONS)}, not {args.conditions!r}")
        return 2
    if args.update_manifest and args.no_grade:
        print("--no-grade measures a configuration the service does not serve: it is not recorded in the manifest")
        return 2
    samples = selected_samples(args)
    generator = PatternGenerator(args.model_dir, read_sketches=not args.bare, check_attributes=not args.bare, prompt_slots=not args.bare,
                                 draw_as_asked=not args.bare,
                                 grade_bodies=not (args.bare or args.no_grade))
    result = evaluate_generation(generator, samples, conditions, args.steps, args.guidance, args.diversity_seeds)
    print(f"evaluate generate ({','.join(conditions)}; {args.split} of {args.data}; {args.steps} steps, guidance {args.guidance}"
          f"{'; bare denoiser' if args.bare else '; not graded' if args.no_grade and generator.denoiser.entry.get('body_grading') else ''}): "
          + format_generation_metrics(result["metrics"], result["attributes"]))
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(result, handle, indent=2)
    if args.update_manifest:
        record_generation_metrics(args.model_dir, conditions, result, split=args.split, data=args.data, steps=args.steps,
                                  guidance=args.guidance, bare=args.bare)
    return 0


def cmd_export(args) -> int:
    version = args.version or "1.0.0"
    if args.model == "text":
        from model_export.text.export import export_text_encoder

        entry = export_text_encoder(args.model_dir, version)
        print(f"exported {entry['name']} {entry['version']}: {entry['metrics']}")
        return 0
    if args.model == "reader":
        from model_export.reader.export import export_reader

        entry = export_reader((args.ckpt or "runs/reader/ckpt.pt").split(","), args.model_dir, version,
                              keep_installed=args.keep_installed)
        validation = ", ".join(f"{m['validation'].get('coarse_all_four', float('nan')):.3f}" for m in entry["training"])
        print(f"exported {entry['name']} {entry['version']} ({entry['members']} member(s), {entry['parameters']:,} parameters): "
              f"parity torch vs onnx {entry['parity_max_abs']:.2e}; validation all four of each member {validation}")
        return 0
    if args.model == "slot-reader":
        from model_export.reader.export import export_slot_reader

        entry = export_slot_reader(args.ckpt or "runs/slot_reader2/ckpt.pt", args.model_dir, version)
        validation = entry["training"]["validation"]
        print(f"exported {entry['name']} {entry['version']} ({entry['parameters']:,} parameters): parity torch vs onnx "
              f"{entry['parity_max_abs']:.2e}; validation set exact {validation.get('set_exact', float('nan')):.3f}, "
              f"sure-empty all right {validation.get('sure_empty_all_right', float('nan')):.3f}")
        return 0
    if args.model == "empty-slot":
        from model_export.ae.export import export_empty_slot

        entry = export_empty_slot(args.model_dir, args.data or "../shared/data/garmentcodedata")
        print(f"recorded the empty slot's latent of {entry['name']} {entry['version']} from "
              f"{entry['empty_slot_latent']['patterns']} training patterns of {entry['empty_slot_latent']['data']}")
        return 0
    if args.model == "diffusion":
        from model_export.diffusion.export import export_diffusion, split_installed
        from service.inference.pipeline import DIFFUSION as DIFFUSION_NAME

        if args.recover_to:
            from model_export.diffusion.recover import recover_checkpoint

            info = recover_checkpoint(args.model_dir, args.recover_to)
            source = info["recovered_from"]
            print(f"rebuilt {DIFFUSION_NAME} {source['version']} from {source['model_dir']} into {args.recover_to}: "
                  f"sampler gap torch vs the installed graphs {source['sampler_gap']:.2e}")
            return 0
        if args.split_installed:
            entry = split_installed(args.model_dir, args.version)  # None keeps the installed version
            print(f"split {entry['name']} {entry['version']} into context and step graphs: sampler parity whole vs split "
                  f"{entry['split_parity_max_abs']:.2e}; GFLOP context {entry['flops']['context'] / 1e9:.3f}, step {entry['flops']['step'] / 1e9:.3f}")
            return 0
        entry = export_diffusion(args.ckpt or "runs/dit_cond/ckpt.pt", args.model_dir, version)
        print(f"exported {entry['name']} {entry['version']} (conditions {','.join(entry['conditions'])}): "
              f"sampler parity torch vs onnx {entry['parity_max_abs']:.2e}")
        return 0
    from model_export.ae.export import export_autoencoder, export_decoder_gradient, export_empty_slot, requantize

    if args.requantize:
        entry = requantize(args.model_dir)
    elif args.gradient:
        entry = export_decoder_gradient(args.model_dir)
        print(f"decoder gradient parity torch vs onnx: {entry['code_search']['parity']}")
    else:
        entry = export_autoencoder(args.ckpt or "runs/ae/ckpt.pt", args.model_dir, version)
        if "empty_slot_latent" not in entry:  # a new latent space (a fine-tune of one half keeps its parent's slot)
            if Path(args.data).is_dir():
                entry = export_empty_slot(args.model_dir, args.data)
            else:
                print(f"no data at {args.data}: the entry has no empty-slot latent; run sewingldm export empty-slot --data DIR")
    print(f"exported {entry['name']} {entry['version']}: latent {entry['latent_shape']}, files "
          + ", ".join(f"{role} {item['path']} ({item['sha256'][:12]})" for role, item in entry["files"].items()))
    return 0


def metrics_key(search_steps: int, rounding_steps: int, move_steps: int) -> str:
    """The manifest key of an auto-encoder evaluation's figures: `metrics` for the offline commands' default search,
    else `metrics_search_steps_N`, with `_rounding_steps_R` for a rounding and `_move_steps_M` for moves other than
    the default for N steps."""
    from service.inference.code_search import OFFLINE_SEARCH_STEPS, default_move_steps

    if (search_steps, rounding_steps, move_steps) == (OFFLINE_SEARCH_STEPS, 0, default_move_steps(OFFLINE_SEARCH_STEPS)):
        return "metrics"
    key = f"metrics_search_steps_{search_steps}"
    key += f"_rounding_steps_{rounding_steps}" if rounding_steps else ""
    return key + (f"_move_steps_{move_steps}" if move_steps != default_move_steps(search_steps) else "")


def cmd_evaluate(args) -> int:
    if args.model == "generate":
        return cmd_evaluate_generate(args)
    from model_export.ae.evaluate import evaluate_autoencoder, format_metrics
    from model_export.ae.export import write_metrics
    from service.inference.autoencoder import PatternAutoEncoderRuntime

    from service.cli import search_options
    from service.inference.code_search import OFFLINE_SEARCH_STEPS, move_steps_for
    from service.inference.models import ModelUnavailable

    samples = selected_samples(args)
    runtime = PatternAutoEncoderRuntime(args.model_dir)
    steps = OFFLINE_SEARCH_STEPS if args.search_steps is None else args.search_steps
    moves = move_steps_for(steps, args.move_steps)
    options = search_options(steps, args.rounding_steps, moves)
    try:
        runtime.check_search(steps, args.rounding_steps, moves)
    except (ValueError, ModelUnavailable) as error:
        print(f"{options}: {error}", file=sys.stderr)
        return 2
    result = evaluate_autoencoder(runtime, samples, search_steps=steps, rounding_steps=args.rounding_steps, move_steps=moves)
    result["metrics"].update(search_steps=float(steps), move_steps=float(moves))
    if args.rounding_steps:
        result["metrics"]["rounding_steps"] = float(args.rounding_steps)
    print(f"evaluate ae ({args.split} of {args.data}; {options}): " + format_metrics(result["metrics"]))
    if result["failures"]:
        print(f"failed: {', '.join(result['failures'][:20])}{' ...' if len(result['failures']) > 20 else ''}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(result, handle, indent=2)
    if args.update_manifest:  # the default search's figures are the entry's `metrics`, any other's beside them
        key = metrics_key(steps, args.rounding_steps, moves)
        write_metrics(args.model_dir, {**result["metrics"], "split": args.split, "data": str(args.data)}, key)
    return 0


def cmd_engine(args) -> int:
    from tqdm import tqdm

    from model_export.engine import fidelity, sample

    if args.action == "compare":
        with tqdm(desc="engine compare", unit="sample") as bar:
            kinds = fidelity.compare_with_real(args.data, args.limit, progress=bar)
        rows = {name: k.row() for name, k in sorted(kinds.items(), key=lambda kv: -kv[1].samples)}
        for name, r in rows.items():
            print(f"{name:40s} {r['samples']:5d} samples, {r['built']:5d} built, {r['same_topology']:5d} same panels and "
                  f"edge counts ({r['same_topology_share']:.1%}), Panel L2 {r['panel_l2_cm']:.3f} cm, Stitch Acc {r['stitch_acc']:.1%}")
        total = fidelity.totals(kinds)
        print(f"engine compare: {total['samples']} samples, {total['built']} built ({total['unsupported']} without a "
              f"program yet, {total['rejected']} rejected), same panels and edge counts in {total['same_topology_share']:.1%}, "
              f"Panel L2 {total['panel_l2_cm']:.3f} cm, Stitch Acc {total['stitch_acc']:.1%}")
        if args.json:
            Path(args.json).write_text(json.dumps({"kinds": rows, "total": total}, indent=2))
        return 0
    out = Path(args.out)
    if args.designs:
        designs = len([p for p in Path(args.designs).iterdir() if p.is_dir()])
        total = (min(designs, args.limit) if args.limit else designs) * max(args.bodies, 1)
        with tqdm(total=total, desc="engine sample", unit="garment") as bar:
            report = sample.remake_designs(Path(args.designs), out, bodies=args.bodies, seed=args.seed, progress=bar,
                                           limit=args.limit, variant=args.variant)
    else:
        with tqdm(total=args.n, desc="engine sample", unit="garment") as bar:
            report = sample.sample_garments(args.n, args.seed, out, Path(args.space), max(args.bodies, 1), progress=bar,
                                            mean_body=args.mean_body)
    print(report.summary())
    return 0


def register(commands) -> None:
    from service.inference.models import MODEL_DIR

    p = commands.add_parser("train", help="train a model (torch)")
    p.add_argument("model", choices=["ae", "diffusion", "fusion", "reader"],
                   help="fusion: step 2's sketch-body fusion pretrained on sketch -> latent, for a step 2's fusion_from")
    p.add_argument("--config", required=True)
    p.add_argument("--threads", type=int, default=0, help="torch threads (overrides the config)")
    p.set_defaults(run=cmd_train)

    p = commands.add_parser("export", help="export a trained checkpoint to ONNX under service/models/")
    p.add_argument("model", choices=["ae", "diffusion", "text", "reader", "slot-reader", "empty-slot"],
                   help="empty-slot: no checkpoint; records the installed auto-encoder's empty-slot latent in its entry")
    p.add_argument("--ckpt", default="", help="the checkpoint (default runs/ae/ckpt.pt, runs/dit_cond/ckpt.pt, runs/reader/ckpt.pt or "
                                               "runs/slot_reader2/ckpt.pt; reader: several, comma-separated, export as one ensemble)")
    p.add_argument("--data", default="../shared/data/garmentcodedata",
                   help="empty-slot: the GarmentCodeData-layout folder whose training patterns give the empty slot's latent")
    p.add_argument("--model-dir", default=str(MODEL_DIR))
    p.add_argument("--version", default=None, help="the exported version (default 1.0.0; --split-installed: the installed one)")
    p.add_argument("--gradient", action="store_true",
                   help="ae: write the installed decoder's gradient graph (the code search's), without a checkpoint")
    p.add_argument("--requantize", action="store_true",
                   help="ae: quantize the installed float encoder and decoder to int8 again, without a checkpoint")
    p.add_argument("--split-installed", action="store_true",
                   help="diffusion: split the installed whole-graph denoiser into its context and step graphs, without a checkpoint")
    p.add_argument("--recover-to", default="", metavar="PATH",
                   help="diffusion: rebuild a training checkpoint of the installed denoiser at PATH from its ONNX files "
                        "(a lost runs/ checkpoint; step 2 continues from it as init_from)")
    p.add_argument("--keep-installed", action="store_true",
                   help="reader: the installed reader's members (an ensemble) join the new ones in one file")
    p.set_defaults(run=cmd_export)

    p = commands.add_parser("evaluate", help="evaluate a shipped model on a GarmentCodeData-layout folder")
    p.add_argument("model", choices=["ae", "generate"])
    p.add_argument("--data", required=True)
    p.add_argument("--conditions", default="text", help="generate: comma-separated subset of text,sketch,body")
    p.add_argument("--steps", type=int, default=DEFAULT_STEPS, help="generate: sampler steps")
    p.add_argument("--guidance", type=float, default=DEFAULT_GUIDANCE, help="generate: classifier-free guidance scale")
    p.add_argument("--diversity-seeds", type=int, default=3, help="generate: seeds per sample for diversity")
    p.add_argument("--split", choices=["all", "validation", "train"], default="all")
    p.add_argument("--limit", type=int, default=0)
    p.add_argument("--model-dir", default=str(MODEL_DIR))
    p.add_argument("--json", help="also write the metrics and failures to this file")
    p.add_argument("--update-manifest", action="store_true", help="record the metrics in the manifest")
    p.add_argument("--bare", action="store_true", help="generate: the denoiser alone, without the sketch reader, the redraws and the body grading")
    p.add_argument("--search-steps", type=int, default=None,
                   help="ae: steps of the code search per pattern, as /encode takes them (default: sewingldm reconstruct's, 400; 0: the encoder's codes)")
    p.add_argument("--move-steps", type=int, default=None,
                   help="ae: moves of one code value after the search, as sewingldm reconstruct takes them (default: 2 a search step, at most 400)")
    p.add_argument("--rounding-steps", type=int, default=0,
                   help="ae: steps of the rounding in stages per pattern, as sewingldm reconstruct takes them (0: none)")
    p.add_argument("--no-grade", action="store_true", help="generate: the draws not graded to the sample's body (the rest as served)")
    p.set_defaults(run=cmd_evaluate)

    p = commands.add_parser("dataset", help="build the conditioned training set")
    sub = p.add_subparsers(dest="action", required=True)
    b = sub.add_parser("build", help="tensors, captions, sketches and body vectors of a GarmentCodeData-layout folder")
    b.add_argument("--src", required=True)
    b.add_argument("--out", required=True)
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--limit", type=int, default=0)
    b.set_defaults(run=cmd_dataset_build)
    r = sub.add_parser("reader", help="the sketch reader's labelled drawings of a GarmentCodeData-layout folder")
    r.add_argument("--src", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--variants", type=int, default=4, help="drawings per sample")
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--limit", type=int, default=0)
    r.add_argument("--clean", type=int, default=0, help="more drawings per sample in clean line art, every seam drawn (the slot reader)")
    r.add_argument("--back", action="store_true", help="also draw each garment's back in the same style (the two-view slot reader)")
    r.set_defaults(run=cmd_dataset_reader)
    d = sub.add_parser("drawn", help="the installed generator's draws of the training samples beside their patterns (a decoder for drawn codes)")
    d.add_argument("--src", required=True)
    d.add_argument("--out", required=True, help="an .npz file; a rerun continues it")
    d.add_argument("--conditions", default="text,sketch,body", help="comma-separated subset of text,sketch,body")
    d.add_argument("--seed", type=int, default=0, help="the noise seed of every draw")
    d.add_argument("--limit", type=int, default=0)
    d.add_argument("--model-dir", default=None)
    d.set_defaults(run=cmd_dataset_drawn)
    c = sub.add_parser("searched", help="the code search's codes of the auto-encoder's training patterns beside them (a decoder for searched codes)")
    c.add_argument("--src", required=True, action="append", help="a GarmentCodeData-layout folder; repeat for more")
    c.add_argument("--out", required=True, help="an .npz file; a rerun continues it")
    c.add_argument("--steps", type=int, default=50, help="search steps a pattern")
    c.add_argument("--limit", type=int, default=0, help="only the first N training patterns")
    c.add_argument("--batch-size", type=int, default=64)
    c.add_argument("--model-dir", default="service/models")
    c.set_defaults(run=cmd_dataset_searched)

    from model_export.engine.sample import DEFAULT_SPACE
    from model_export.engine.variants import VARIANTS

    p = commands.add_parser("engine", help="the garment engine: sample garments on sampled bodies, compare with real ones")
    sub = p.add_subparsers(dest="action", required=True)
    s = sub.add_parser("sample", help="write valid garments in the GarmentCodeData layout")
    s.add_argument("--n", type=int, default=100, help="garments to write (random designs)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--out", required=True)
    s.add_argument("--designs", help="re-make the designs of this GarmentCodeData-layout folder instead")
    s.add_argument("--bodies", type=int, default=0, help="sampled bodies per design (0 with --designs: each design's own body)")
    s.add_argument("--space", default=str(DEFAULT_SPACE), help="GarmentCode's design space (design_params/default.yaml)")
    s.add_argument("--limit", type=int, default=0, help="with --designs: only the first N designs (by id)")
    s.add_argument("--mean-body", action="store_true", help="random designs on the mean body, where all of "
                   "GarmentCodeData's shared samples are (instead of sampled bodies)")
    s.add_argument("--variant", choices=sorted(VARIANTS), help="with --designs: re-make this edit of each design "
                   "(hooded-top: the upper garment alone, sleeved, with a hood)")
    s.set_defaults(run=cmd_engine)
    c = sub.add_parser("compare", help="re-make real samples from their design and body files and compare")
    c.add_argument("--data", required=True)
    c.add_argument("--limit", type=int, default=0)
    c.add_argument("--json", help="also write the figures to this file")
    c.set_defaults(run=cmd_engine)
