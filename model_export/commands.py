"""The `sewingldm` subcommands of model_export: train, export and evaluate (registered by entry point)."""

from __future__ import annotations

import json


def cmd_train(args) -> int:
    if args.model != "ae":
        print(f"unknown model {args.model!r}")
        return 2
    from model_export.ae.train import TrainConfig, train

    train(TrainConfig.from_file(args.config))
    return 0


def cmd_export(args) -> int:
    from model_export.ae.export import export_autoencoder

    entry = export_autoencoder(args.ckpt, args.model_dir, args.version)
    print(f"exported {entry['name']} {entry['version']}: latent {entry['latent_shape']}, files "
          + ", ".join(f"{role} {item['path']} ({item['sha256'][:12]})" for role, item in entry["files"].items()))
    return 0


def cmd_evaluate(args) -> int:
    from model_export.ae.evaluate import evaluate_autoencoder, format_metrics
    from model_export.ae.export import write_metrics
    from model_export.data import find_samples, split_samples
    from service.inference.autoencoder import PatternAutoEncoderRuntime

    samples = find_samples(args.data)
    if args.split != "all":
        train, validation = split_samples(samples)
        samples = validation if args.split == "validation" else train
    if args.limit:
        samples = samples[: args.limit]
    runtime = PatternAutoEncoderRuntime(args.model_dir)
    result = evaluate_autoencoder(runtime, samples)
    print(f"evaluate ae ({args.split} of {args.data}): " + format_metrics(result["metrics"]))
    if result["failures"]:
        print(f"failed: {', '.join(result['failures'][:20])}{' ...' if len(result['failures']) > 20 else ''}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(result, handle, indent=2)
    if args.update_manifest:
        write_metrics(args.model_dir, {**result["metrics"], "split": args.split, "data": str(args.data)})
    return 0


def register(commands) -> None:
    from service.inference.models import MODEL_DIR

    p = commands.add_parser("train", help="train a model (torch)")
    p.add_argument("model", choices=["ae"])
    p.add_argument("--config", required=True)
    p.set_defaults(run=cmd_train)

    p = commands.add_parser("export", help="export a trained checkpoint to ONNX under service/models/")
    p.add_argument("model", choices=["ae"])
    p.add_argument("--ckpt", default="runs/ae/ckpt.pt")
    p.add_argument("--model-dir", default=str(MODEL_DIR))
    p.add_argument("--version", default="1.0.0")
    p.set_defaults(run=cmd_export)

    p = commands.add_parser("evaluate", help="evaluate a shipped model on a GarmentCodeData-layout folder")
    p.add_argument("model", choices=["ae"])
    p.add_argument("--data", required=True)
    p.add_argument("--split", choices=["all", "validation", "train"], default="all")
    p.add_argument("--limit", type=int, default=0)
    p.add_argument("--model-dir", default=str(MODEL_DIR))
    p.add_argument("--json", help="also write the metrics and failures to this file")
    p.add_argument("--update-manifest", action="store_true", help="record the metrics in the manifest")
    p.set_defaults(run=cmd_evaluate)
