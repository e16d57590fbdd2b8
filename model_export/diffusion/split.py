"""Split an exported denoiser graph into a per-request condition graph and a per-step graph.

The sampler calls the denoiser 2 x steps times for one request, but a large part of each call (the sketch-body
fusion, the text projection and every block's cross-attention keys and values, the attention mask) depends
only on the conditions, not on the noisy latent or the timestep. Here the ONNX graph itself is partitioned,
so the split holds for any exported denoiser, whatever its torch code, and computes exactly the same ops:

    context graph: (text_features, text_mask[, sketch, sketch_present, body]) -> the frontier tensors
    step graph:    (latent, timestep, frontier tensors) -> v

A node belongs to the step graph when any of its inputs depends on the latent or the timestep; to the
context graph when it depends on the conditions only; nodes over initializers alone are copied into whichever
graph needs them. The frontier is every condition-side tensor a step node reads.
"""

from __future__ import annotations

from pathlib import Path

import onnx
import onnx.shape_inference
import onnx.utils

STEP_INPUTS = ("latent", "timestep")


def frontier_tensors(graph: onnx.GraphProto, step_inputs: tuple[str, ...] = STEP_INPUTS) -> list[str]:
    """The condition-side tensors that step nodes read, in graph order (graph inputs among them too)."""
    missing = [name for name in step_inputs if name not in {i.name for i in graph.input}]
    if missing:
        raise ValueError(f"the graph has no input {missing}; its inputs are {[i.name for i in graph.input]}")
    on_step = set(step_inputs)
    on_conditions = {i.name for i in graph.input} - on_step
    frontier: dict[str, None] = {}  # ordered set
    for node in graph.node:  # ONNX nodes are stored in topological order
        inputs = [name for name in node.input if name]
        if any(name in on_step for name in inputs):
            on_step.update(node.output)
            frontier.update((name, None) for name in inputs if name in on_conditions)
        elif any(name in on_conditions for name in inputs):
            on_conditions.update(node.output)
    for output in graph.output:
        if output.name not in on_step:
            raise ValueError(f"the graph output {output.name!r} does not depend on {list(step_inputs)}")
    return list(frontier)


def split_denoiser(source: str | Path, context_path: str | Path, step_path: str | Path,
                   step_inputs: tuple[str, ...] = STEP_INPUTS) -> dict[str, list[str]]:
    """Write the context and step graphs of the denoiser at `source`; returns their input and output names."""
    model = onnx.shape_inference.infer_shapes(onnx.load(str(source)))
    graph = model.graph
    frontier = frontier_tensors(graph, step_inputs)
    graph_inputs = [i.name for i in graph.input]
    condition_inputs = [name for name in graph_inputs if name not in step_inputs]
    computed = [name for name in frontier if name not in graph_inputs]  # what the context graph outputs
    if not computed:
        raise ValueError("nothing in the graph depends on the conditions alone: there is no context to hoist")
    extractor = onnx.utils.Extractor(model)
    context = extractor.extract_model(condition_inputs, computed)
    step = extractor.extract_model(list(step_inputs) + frontier, [o.name for o in graph.output])
    # Condition inputs only the context graph reads are not inputs of the step graph (the extractor keeps the
    # requested inputs even when nothing reads them), and vice versa.
    for part in (context, step):
        used = {name for node in part.graph.node for name in node.input}
        keep = [i for i in part.graph.input if i.name in used or i.name in step_inputs]
        del part.graph.input[:]
        part.graph.input.extend(keep)
        onnx.checker.check_model(part)
    onnx.save(context, str(context_path))
    onnx.save(step, str(step_path))
    return {
        "context_inputs": [i.name for i in context.graph.input], "context_outputs": computed,
        "step_inputs": [i.name for i in step.graph.input], "step_outputs": [o.name for o in step.graph.output],
    }
