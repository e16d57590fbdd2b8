"""The `sewingldm` command line: pattern tools of the runtime, plus the commands that packages add.

Runtime commands live here (numpy only). Training and evaluation commands are contributed by
`model_export` through the `sewingldm.commands` entry-point group, so the runtime never imports torch.
"""

from __future__ import annotations

import argparse
import sys
from importlib.metadata import entry_points
from pathlib import Path


from .inference.code_search import OFFLINE_SEARCH_STEPS, move_steps_for
from .pattern.compare import compare_patterns
from .pattern.render import VIEWS, render_png, render_svg
from .pattern.representation import RepresentationError, decode_pattern, encode_pattern
from .pattern.spec import SpecificationError, dump_specification, load_specification, pattern_id, specification_files
from .pattern.validation import validate_specification


def cmd_validate(args) -> int:
    invalid = 0
    for name in args.files:
        try:
            problems = [str(p) for p in validate_specification(load_specification(name))]
        except SpecificationError as error:
            problems = [f"{where}: {what}" for where, what in error.problems]
        if problems:
            invalid += 1
            print(f"{name}: INVALID")
            for problem in problems:
                print(f"  {problem}")
        elif not args.quiet:
            print(f"{name}: valid")
    print(f"{len(args.files)} patterns, {len(args.files) - invalid} valid, {invalid} invalid")
    return 1 if invalid else 0


def cmd_render(args) -> int:
    try:
        spec = load_specification(args.file)
    except SpecificationError as error:
        print(f"{args.file}: {error}", file=sys.stderr)
        return 1
    out = Path(args.out)
    if out.suffix.lower() == ".svg":
        out.write_text(render_svg(spec, args.view, args.width), encoding="utf-8")
    elif out.suffix.lower() == ".png":
        out.write_bytes(render_png(spec, args.view, args.width))
    else:
        print(f"--out must end in .svg or .png, not {out.suffix!r}", file=sys.stderr)
        return 2
    print(f"wrote {out} ({args.view} view)")
    return 0


def cmd_roundtrip(args) -> int:
    from tqdm import tqdm

    files = specification_files(Path(args.dir))
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    exact = failed = 0
    worst_vertex = worst_curvature = 0.0
    for path in tqdm(files, desc="roundtrip", unit="pattern", disable=not sys.stderr.isatty()):
        try:
            spec = load_specification(path)
            decoded = decode_pattern(encode_pattern(spec, max_edges=None))
        except (SpecificationError, RepresentationError) as error:
            failed += 1
            print(f"{path}: cannot encode: {error}", file=sys.stderr)
            continue
        dump_specification(decoded, out_dir / f"{pattern_id(path)}_specification.json")
        diff = compare_patterns(spec, decoded)
        worst_vertex = max(worst_vertex, diff.vertex_error_cm, diff.world_error_cm)
        worst_curvature = max(worst_curvature, diff.curvature_error)
        if diff.exact:
            exact += 1
        else:
            print(f"{path}: not exact: {diff}", file=sys.stderr)
    print(f"roundtrip: {len(files)} patterns, {exact} exact, {failed} failed to encode, "
          f"worst vertex error {worst_vertex:.3g} cm, worst curvature error {worst_curvature:.3g}")
    return 0 if exact == len(files) else 1


def cmd_reconstruct(args) -> int:
    from tqdm import tqdm

    from .inference.autoencoder import PatternAutoEncoderRuntime
    from .inference.models import ModelUnavailable

    try:
        runtime = PatternAutoEncoderRuntime(args.model_dir) if args.model_dir else PatternAutoEncoderRuntime()
    except ModelUnavailable as error:
        print(f"cannot load the auto-encoder: {error}", file=sys.stderr)
        return 2
    move_steps = move_steps_for(args.search_steps, args.move_steps)
    try:
        runtime.check_search(args.search_steps, args.rounding_steps, move_steps)
    except (ValueError, ModelUnavailable) as error:
        print(f"{search_options(args.search_steps, args.rounding_steps, move_steps)}: {error}", file=sys.stderr)
        return 2
    files = specification_files(Path(args.dir))
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = invalid = failed = 0
    for path in tqdm(files, desc="reconstruct", unit="pattern", disable=not sys.stderr.isatty()):
        try:
            decoded = runtime.reconstruct(load_specification(path), args.search_steps, args.rounding_steps, move_steps)
        except (SpecificationError, RepresentationError) as error:
            failed += 1
            print(f"{path}: cannot encode: {error}", file=sys.stderr)
            continue
        if not decoded.valid:
            invalid += 1
            print(f"{path}: the reconstruction is not a valid pattern: " + "; ".join(map(str, decoded.problems)), file=sys.stderr)
            continue
        dump_specification(decoded.specification, out_dir / f"{pattern_id(path)}_specification.json")
        written += 1
    print(f"reconstruct: {len(files)} patterns, {written} written, {invalid} invalid reconstructions, {failed} failed to encode")
    return 0 if written == len(files) else 1


def search_options(search_steps: int, rounding_steps: int, move_steps: int = 0) -> str:
    """The code-search options a command ran with: what an error about them, or a summary of its figures, names."""
    given = [f"--search-steps {search_steps}"] if search_steps or not (rounding_steps or move_steps) else []
    given += [f"--rounding-steps {rounding_steps}"] if rounding_steps else []
    return ", ".join(given + ([f"--move-steps {move_steps}"] if move_steps else []))


def cmd_install(args) -> int:
    from .inference.install import InstallError, install_models
    from .inference.models import MODEL_DIR

    model_dir = Path(args.model_dir) if args.model_dir else MODEL_DIR
    try:
        report = install_models(args.names, args.source, model_dir)
    except InstallError as error:
        print(f"install: {error}; nothing was installed", file=sys.stderr)
        return 2
    except OSError as error:  # a copy that failed (a full disk): the staged copies are removed, the manifest untouched
        print(f"install stopped: {error}; the manifest is unchanged", file=sys.stderr)
        return 1
    for name, (before, now) in report.versions.items():
        print(f"installed {name} {now} from {args.source} into {model_dir}" + (f" (was {before})" if before else " (new)"))
    print(f"install: {len(report.copied)} files copied, {len(report.unchanged)} unchanged, {len(report.removed)} removed"
          + "".join(f"\n  copied {p}" for p in report.copied) + "".join(f"\n  removed {p}" for p in report.removed))
    return 0


def cmd_serve(args) -> int:
    from .api.server import main as serve  # FastAPI and uvicorn load only for this command

    return serve()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sewingldm", description="SewingLDM sewing-pattern tools")
    commands = parser.add_subparsers(dest="command", required=True)

    p = commands.add_parser("validate", help="validate specification JSON files (exit 1 when any is invalid)")
    p.add_argument("files", nargs="+")
    p.add_argument("--quiet", action="store_true", help="print only the invalid files")
    p.set_defaults(run=cmd_validate)

    p = commands.add_parser("render", help="render a pattern to SVG or PNG")
    p.add_argument("file")
    p.add_argument("--out", required=True, help="X.svg or X.png")
    p.add_argument("--view", choices=VIEWS, default="flat")
    p.add_argument("--width", type=int, default=800, help="picture width in pixels")
    p.set_defaults(run=cmd_render)

    p = commands.add_parser("roundtrip", help="encode every *_specification.json under DIR to the tensor and back")
    p.add_argument("dir")
    p.add_argument("--out", required=True)
    p.set_defaults(run=cmd_roundtrip)

    p = commands.add_parser("reconstruct", help="encode and decode every *_specification.json under DIR with the auto-encoder (onnxruntime)")
    p.add_argument("dir")
    p.add_argument("--out", required=True)
    p.add_argument("--model-dir", default=None, help="a folder with manifest.json (default: the installed models)")
    p.add_argument("--search-steps", type=int, default=OFFLINE_SEARCH_STEPS,
                   help="steps of the code search that improves the encoder's codes of each pattern against the decoder "
                        "(0: the encoder's codes, about 4 ms; each step about 4 ms on 2 cores; on the validation split, "
                        "the default's 400 steps and 400 moves: Panel L2 0.55 cm, 2.8 s a pattern; 50 steps and 100 moves: "
                        "0.69 cm, 0.6 s)")
    p.add_argument("--move-steps", type=int, default=None,
                   help="moves of one code value by one level, tried in the order the decoder's gradient ranks them and "
                        "kept where they lower the loss, after the search (default: 2 a search step, at most 400; about 4 ms each)")
    p.add_argument("--rounding-steps", type=int, default=0,
                   help="steps of the closer, slower search that optimises the codes off the grid and rounds them in stages, "
                        "its codes kept where they decode closer (0: none; 390, with the 50 search steps: Panel L2 on the "
                        "validation split 0.705 cm against 0.813; about 10 s a pattern on 2 cores)")
    p.set_defaults(run=cmd_reconstruct)

    p = commands.add_parser("install", help="install models from a candidate folder into the served one: their files "
                            "and manifest entries, checked first (sha256, a shared latent space)")
    p.add_argument("names", nargs="+", metavar="NAME", help="manifest names, e.g. pattern-autoencoder pattern-diffusion")
    p.add_argument("--from", dest="source", required=True, metavar="DIR", help="the folder with the candidates' manifest.json")
    p.add_argument("--model-dir", default=None, help="the folder to install into (default: the installed models)")
    p.set_defaults(run=cmd_install)

    p = commands.add_parser("serve", help="serve the HTTP API (HOST, PORT, WORKERS, MAX_CONCURRENCY, ORT_THREADS from the environment)")
    p.set_defaults(run=cmd_serve)

    for entry in entry_points(group="sewingldm.commands"):
        entry.load()(commands)  # each plugin adds its own subcommands
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
