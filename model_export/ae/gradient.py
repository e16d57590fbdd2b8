"""The decoder's gradient as an ONNX graph: what lets the service search for better codes without torch.

The encoder is one forward pass that has to guess, for a pattern it never saw, the codes its decoder draws most
precisely; on validation patterns it guesses far worse than on training ones (training loss 0.31, validation 1.35,
session 26). Gradient steps on the codes against the decoder's own error close most of that gap: the codes of 32
validation patterns, refined for 200 steps, decoded with Panel L2 0.82 cm instead of 1.81. The service runs those
steps in numpy (`service/inference/code_search.py`); this module gives it the one thing it cannot compute without
torch, the gradient of the reconstruction loss with respect to the codes:

    (codes (1, T, d), target (1, R, 29) standardized) -> (d loss / d codes (1, T, d), loss (1,))

The graph is traced from torch's autograd (forward and backward, decomposed into plain ops) by `make_fx` and
exported by torch.onnx's dynamo exporter; attention runs in its math form, whose backward those ops can express.
The batch is 1: the service refines one pattern at a time, and a fixed shape keeps the trace exact.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from model_export.ae.losses import autoencoder_losses
from model_export.ae.model import PatternAutoEncoder
from model_export.ae.train import loss_scales
from service.pattern import representation as rep
from service.pattern.representation import MAX_EDGES, NUM_FEATURES, NUM_SLOTS
from service.pattern.standardization import FeatureStatistics

GRADIENT_FILE = "ae_decoder_gradient.onnx"
# The training losses as the installed decoder was fine-tuned with them (1.2.0: rec, loop, stitch, flags, vertex,
# placement), with the stitch term in another form: it asks both sides of a stitch for the same tag, which needs the
# pairs as a second input; here each stitched edge's tag is pulled to its own true tag (the two sides' true tags are
# the same), at the stitch term's weight.
REFINEMENT_LOSS_WEIGHTS = (5.0, 1.0, 0.0, 1.0, 5.0, 10.0)
TAG_WEIGHT = 3.0


def refinement_loss(model: PatternAutoEncoder, stats: FeatureStatistics):
    """loss(codes (1, T, d), target (1, R, 29), *decoder parameters) -> (loss, loss): the decoder's reconstruction
    loss of `target` from `codes`, twice (a value to differentiate and one to return beside the gradient)."""
    scales = loss_scales(stats)
    no_pairs = torch.full((1, 1, 2), -1, dtype=torch.long)
    names = [name for name, _ in model.decoder.named_parameters()]

    def loss(codes, target, *parameters):
        pred = torch.func.functional_call(model.decoder, dict(zip(names, parameters)), (codes,))  # (1, R, 29)
        value = autoencoder_losses(pred, target, no_pairs, weights=REFINEMENT_LOSS_WEIGHTS, **scales)["loss"]
        value = value + TAG_WEIGHT * tag_loss(pred, target)
        return value, value.reshape(1)

    return loss


def tag_loss(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Mean squared distance (standardized) of the stitched edges' predicted tags (B, R, 3) to their true ones."""
    stitched = ((target[..., rep.EDGE_MASK] > 0) & (target[..., rep.STITCH_MASK] > 0)).float()  # (B, R)
    distance = ((pred[..., rep.STITCH_TAG] - target[..., rep.STITCH_TAG]) ** 2).sum(-1)  # (B, R)
    return (distance * stitched).sum() / stitched.sum().clamp(min=1.0)


class DecoderGradient(torch.nn.Module):
    """The traced gradient graph with the decoder's weights as buffers: (codes, target) -> (gradient, loss)."""

    def __init__(self, model: PatternAutoEncoder, stats: FeatureStatistics):
        super().__init__()
        from torch.fx.experimental.proxy_tensor import make_fx
        from torch.nn.attention import SDPBackend, sdpa_kernel

        parameters = [p.detach().clone() for p in model.decoder.parameters()]
        for k, parameter in enumerate(parameters):
            self.register_buffer(f"parameter_{k}", parameter)
        gradient = torch.func.grad(refinement_loss(model, stats), has_aux=True)  # d loss / d codes, and the loss
        codes = torch.zeros(1, model.cfg.latent_tokens, model.cfg.latent_dim)
        target = torch.zeros(1, NUM_SLOTS * MAX_EDGES, NUM_FEATURES)
        with sdpa_kernel(SDPBackend.MATH):
            self.graph_module = make_fx(gradient)(codes, target, *parameters)
        self.count = len(parameters)

    def forward(self, codes: torch.Tensor, target: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        parameters = [getattr(self, f"parameter_{k}") for k in range(self.count)]
        return self.graph_module(codes, target, *parameters)  # (1, T, d), (1,)


def export_gradient(model: PatternAutoEncoder, stats: FeatureStatistics, path: str | Path) -> dict:
    """Write the gradient graph of `model`'s decoder to `path` (one file, weights inside) and return its parity with
    torch's autograd on a pattern-like input: {"gradient_max_abs", "loss_max_abs"}."""
    import onnx
    import onnxruntime as ort

    model = model.eval()
    module = DecoderGradient(model, stats)
    codes = torch.zeros(1, model.cfg.latent_tokens, model.cfg.latent_dim)
    target = torch.zeros(1, NUM_SLOTS * MAX_EDGES, NUM_FEATURES)
    program = torch.onnx.export(module, (codes, target), dynamo=True, input_names=["codes", "target"],
                                output_names=["gradient", "loss"], verbose=False)
    path = Path(path)
    onnx.save(program.model_proto, str(path), save_as_external_data=False)

    rng = np.random.default_rng(0)
    codes = np.round(np.tanh(rng.standard_normal(codes.shape)) * model.cfg.levels) / model.cfg.levels
    target = rng.standard_normal(target.shape) * 0.5
    target[..., :] *= (rng.random((1, NUM_SLOTS * MAX_EDGES, 1)) < 0.2)  # sparse rows, as a pattern's are
    codes_t = torch.tensor(codes, dtype=torch.float32)
    target_t = torch.tensor(target, dtype=torch.float32)
    loss_fn = refinement_loss(model, stats)
    expected_gradient, (expected_loss,) = torch.func.grad(loss_fn, has_aux=True)(
        codes_t, target_t, *[p.detach() for p in model.decoder.parameters()])
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    got_gradient, got_loss = session.run(None, {"codes": codes_t.numpy(), "target": target_t.numpy()})
    return {"gradient_max_abs": float(np.abs(got_gradient - expected_gradient.numpy()).max()),
            "loss_max_abs": float(np.abs(got_loss - expected_loss.detach().numpy()).max())}
