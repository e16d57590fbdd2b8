"""Search for the codes that the decoder turns back into a pattern most precisely (numpy; no torch).

The encoder's codes are a guess made in one pass. Given the pattern itself, as /encode and reconstruction are, the
codes can be improved against the decoder's own error: Adam steps on the pre-quantization latent z, through the
rounding straight (codes = round(n tanh z) / n; d codes / d z taken as d tanh z / d z), with the decoder's gradient
from its ONNX graph (written by `sewingldm export ae`). Every step's codes are scored on the way (the gradient graph
returns the loss too), and the best codes seen are kept: the encoder's own codes are the first scored, so a search
never returns worse codes than the encoder by that loss.

`round_in_stages` is the slower, closer search: the decoder gives a pattern back to about 0.3 cm from codes left off the
grid (Panel L2 on validation [0:30]: 0.35 cm with auto-encoder 1.3.1, against 1.02 cm for the 50-step search), so it
first optimises the codes off the grid, then puts them on it a share at a time, the values nearest it first, each stage
optimising the values still free against those already rounded (docs/results.md, session 34).

`descend_by_moves` finishes a search on the grid itself: Adam on z steps every value at once through a rounding that
hides most of each step, and stalls where no step of the whole latent lowers the loss, though moving one value by one
level still would. It tries such moves one at a time, in the order the gradient ranks them, and keeps each that lowers
the loss (validation [0:60], 1.6.1: Panel L2 0.676 cm after 200 search steps, 0.612 with 400 moves; session 36).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .autoencoder import quantize_latent

# `sewingldm reconstruct` and `sewingldm evaluate ae`, unless asked otherwise: this many steps, then `default_move_steps`
# moves. Validation [30:90], 1.6.1, Panel L2: 200 steps and 400 moves 0.601 cm, 400 and 400 0.572, 400 and 800 0.571,
# 800 and 400 0.537 (2.1, 2.9, 3.2 and 4.4 s a pattern on two cores); the whole split: 50 steps alone 0.759 cm
# (session 35), 50 and 100 moves 0.688, 200 and 400 0.592, 400 and 400 0.552 (session 36). /encode searches only when asked
# (`search_steps`, `move_steps`): each step or move costs about 4 ms, and /encode answers within 10 ms without them.
OFFLINE_SEARCH_STEPS = 400
MAX_SEARCH_STEPS = 200  # /encode's bounds, with MAX_MOVE_STEPS: about 2.6 s of a request at most
MOVES_PER_SEARCH_STEP = 2  # up to MAX_MOVE_STEPS: beyond it the moves stall in a local minimum (400 and 800 above)
MAX_MOVE_STEPS = 400
LEARNING_RATE = 0.05  # on z; a code moves one level after a few steps of a steady gradient
BETAS = (0.9, 0.999)
EPSILON = 1e-8
BOUND = 1.0 - 1e-6  # |tanh z| below 1, so that z = atanh(bounded) is finite
# round_in_stages: a quarter of its steps off the grid, then this many stages. Validation [0:30], 1.3.1, Panel L2: 390
# steps in 30 stages 0.777 cm, against 1.023 for 50 steps of search_codes and 0.837 for 390; the whole validation split,
# 390 rounding steps beside the 50 search steps: 0.705 cm against 0.813 (docs/results.md, session 34).
ROUNDING_STAGES = 30
FREE_SHARE = 0.25
ROUNDING_LEARNING_RATE = 0.01  # on the codes themselves: a fiftieth of a grid step a step

# Candidates kept along a search, every this many steps, for `closest_codes` to judge by the decoded pattern: its loss
# and Panel L2 part (validation split, 1.6.1, 200 steps: 0.669 cm keeping the best after 100 and after 200 steps,
# 0.653 keeping the best after every 25; session 36).
KEEP_EVERY = 25
# descend_by_moves: moves tried from one point, in the gradient's order, before it is taken for a local minimum.
# Validation [0:30], 1.6.1, 200 search steps then 400 moves, Panel L2: 0.707 cm trying 16, 0.676 trying 64, 0.675 trying
# 256 (at 1.1 times the time of 64).
MOVE_CANDIDATES = 64

# gradient(codes (T, d) float32) -> (d loss / d codes (T, d), loss)
GradientFn = Callable[[np.ndarray], tuple[np.ndarray, float]]


def default_move_steps(search_steps: int) -> int:
    """The moves of `descend_by_moves` that the offline commands take after a search of `search_steps` steps, unless
    told otherwise: MOVES_PER_SEARCH_STEP a step up to MAX_MOVE_STEPS, so a search of 0 steps stays the encoder's
    codes."""
    return min(MOVES_PER_SEARCH_STEP * max(search_steps, 0), MAX_MOVE_STEPS)


def move_steps_for(search_steps: int, given: int | None) -> int:
    """The moves an offline command takes: those it was given (`--move-steps`), else `default_move_steps`."""
    return default_move_steps(search_steps) if given is None else given


def kept_steps(steps: int) -> tuple[int, ...]:
    """The steps of a search of `steps` after which its best codes are kept as candidates: every KEEP_EVERY, or half
    of them for a search shorter than twice that (50 steps: 25, as before session 36)."""
    if steps >= 2 * KEEP_EVERY:
        return tuple(range(KEEP_EVERY, steps, KEEP_EVERY))
    return (steps // 2,)


def quantize(z: np.ndarray, levels: int) -> np.ndarray:
    """round(n tanh z) / n: the codes of a pre-quantization latent (T, d), the runtime's FSQ rounding of tanh z."""
    return quantize_latent(np.tanh(z), levels).astype(np.float32)


class Adam:
    """Adam's update of one array of parameters (Kingma & Ba 2015), float64."""

    def __init__(self, shape: tuple[int, ...], learning_rate: float):
        self.learning_rate = learning_rate
        self.first, self.second = np.zeros(shape), np.zeros(shape)  # the moment estimates
        self.count = 0

    def step(self, grad: np.ndarray) -> np.ndarray:
        """The gradient -> the step to subtract from the parameters."""
        self.count += 1
        self.first = BETAS[0] * self.first + (1 - BETAS[0]) * grad
        self.second = BETAS[1] * self.second + (1 - BETAS[1]) * grad ** 2
        corrected_first = self.first / (1 - BETAS[0] ** self.count)
        corrected_second = self.second / (1 - BETAS[1] ** self.count)
        return self.learning_rate * corrected_first / (np.sqrt(corrected_second) + EPSILON)


def search_codes(gradient: GradientFn, bounded: np.ndarray, levels: int, steps: int,
                 learning_rate: float = LEARNING_RATE, keep_at: tuple[int, ...] = ()) -> tuple[np.ndarray, list[float], list[np.ndarray]]:
    """Start at the encoder's bounded latent (T, d) in [-1, 1] and take `steps` Adam steps. Returns the codes of least
    loss among the steps + 1 scored, the loss of each scored step (the first is the encoder's), and for each step k
    of `keep_at` the codes of least loss among the first k + 1 scored (candidates that a caller can judge otherwise)."""
    def one_of_one(codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # (1, T, d) -> (1, T, d), (1,)
        grad, loss = gradient(codes[0])
        return np.asarray(grad)[None], np.array([loss], dtype=np.float64)

    codes, losses, kept = search_batch(one_of_one, np.asarray(bounded)[None], levels, steps, learning_rate, keep_at)
    return codes[0], [float(loss) for loss in losses[:, 0]], [k[0] for k in kept]


def search_batch(gradient: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]], bounded: np.ndarray, levels: int,
                 steps: int, learning_rate: float = LEARNING_RATE, keep_at: tuple[int, ...] = (),
                 held: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
    """`search_codes` for a batch of patterns, each searched as if alone: bounded latents (B, T, d) and a gradient
    (codes (B, T, d) -> (d loss_b / d codes_b (B, T, d), loss_b (B,))). `held` (B, T) marks latent tokens kept where
    the encoder put them. Returns each pattern's least-loss codes (B, T, d), the losses of every scored step
    (steps + 1, B), and for each step k of `keep_at` the least-loss codes (B, T, d) among the first k + 1 scored."""
    z = np.arctanh(np.clip(np.asarray(bounded, dtype=np.float64), -BOUND, BOUND))  # (B, T, d)
    adam = Adam(z.shape, learning_rate)
    best_codes, best_loss, losses, kept = None, None, [], {}
    for step in range(steps + 1):
        codes = quantize(z, levels)  # (B, T, d)
        grad_codes, loss = gradient(codes)
        loss = np.asarray(loss, dtype=np.float64)  # (B,)
        losses.append(loss)
        if best_codes is None:
            best_codes, best_loss = codes.copy(), loss.copy()
        else:
            better = loss < best_loss  # (B,)
            best_codes[better], best_loss[better] = codes[better], loss[better]
        if step in keep_at:
            kept[step] = best_codes.copy()
        if step == steps:
            break
        grad_z = np.asarray(grad_codes, dtype=np.float64) * (1.0 - np.tanh(z) ** 2)  # straight through the rounding
        if held is not None:
            grad_z = np.where(held[..., None], 0.0, grad_z)  # no gradient, so Adam never moves them
        z = z - adam.step(grad_z)
    return best_codes, np.stack(losses), [kept.get(k, best_codes) for k in keep_at]


class CodeDescent:
    """Adam on codes (T, d) themselves, off the grid within [-1, 1]; values marked `frozen` stay where they are."""

    def __init__(self, gradient: GradientFn, codes: np.ndarray, learning_rate: float = ROUNDING_LEARNING_RATE):
        self.gradient = gradient
        self.codes = np.clip(np.asarray(codes, dtype=np.float64), -1.0, 1.0)  # (T, d)
        self.frozen = np.zeros(self.codes.shape, dtype=bool)
        self.adam = Adam(self.codes.shape, learning_rate)

    def steps(self, count: int) -> None:
        for _ in range(count):
            grad, _ = self.gradient(self.codes.astype(np.float32))
            step = self.adam.step(np.where(self.frozen, 0.0, np.asarray(grad, dtype=np.float64)))
            self.codes = np.where(self.frozen, self.codes, np.clip(self.codes - step, -1.0, 1.0))

    def round_nearest(self, share: float, levels: int) -> None:
        """Put the free values nearest the grid on it, and freeze them, until `share` of all values are on it."""
        grid = quantize_latent(self.codes, levels)
        gap = np.where(self.frozen, np.inf, np.abs(self.codes - grid)).ravel()
        wanted = int(round(share * self.codes.size)) - int(self.frozen.sum())
        if wanted > 0:
            self.frozen.flat[np.argsort(gap, kind="stable")[:wanted]] = True
        self.codes = np.where(self.frozen, grid, self.codes)


def round_in_stages(gradient: GradientFn, bounded: np.ndarray, levels: int, steps: int) -> np.ndarray:
    """Start at the encoder's bounded latent (T, d) and take about FREE_SHARE of `steps` Adam steps on the codes off
    the grid; then in each of ROUNDING_STAGES stages round another 1/ROUNDING_STAGES of the values (those nearest the
    grid) and spend an equal share of the other steps on the values still free. Returns codes (T, d) on the grid."""
    descent = CodeDescent(gradient, bounded)
    stage_steps = int((1.0 - FREE_SHARE) * steps) // (ROUNDING_STAGES - 1)
    descent.steps(steps - stage_steps * (ROUNDING_STAGES - 1))  # 390 steps: 100 free, then 10 a stage
    for stage in range(1, ROUNDING_STAGES + 1):
        descent.round_nearest(stage / ROUNDING_STAGES, levels)
        if stage < ROUNDING_STAGES:
            descent.steps(stage_steps)
    return quantize_latent(descent.codes, levels).astype(np.float32)


def descend_by_moves(gradient: GradientFn, codes: np.ndarray, levels: int, evaluations: int,
                     candidates: int = MOVE_CANDIDATES) -> tuple[np.ndarray, float]:
    """Greedy descent on the code grid from codes (T, d): move one value by one level (1 / levels) at a time, the
    moves the gradient predicts to lower the loss most (g * move most negative) tried first, and keep the first that
    does lower it. Stops after `evaluations` scored moves, or where none of the `candidates` best-ranked moves lowers
    the loss. Returns the codes (T, d), on the grid and never of more loss than the start, and their loss."""
    step = 1.0 / levels
    codes = quantize_latent(np.asarray(codes, dtype=np.float64), levels)  # (T, d), on the grid
    grad, loss = gradient(codes.astype(np.float32))
    scored = 0
    while scored < evaluations:
        grad = np.asarray(grad, dtype=np.float64)  # (T, d)
        move = np.where(grad > 0, -step, step)  # (T, d): each value's move downhill
        gain = np.where(np.abs(codes + move) <= 1.0 + 1e-9, grad * move, np.inf).ravel()  # predicted change
        for index in np.argsort(gain, kind="stable")[:candidates]:
            if gain[index] >= 0 or scored >= evaluations:
                return codes.astype(np.float32), float(loss)
            moved = codes.copy()
            moved.flat[index] += move.flat[index]
            moved_grad, moved_loss = gradient(moved.astype(np.float32))
            scored += 1
            if moved_loss < loss:
                codes, grad, loss = moved, moved_grad, moved_loss
                break
        else:
            break  # a local minimum among the best-ranked moves
    return codes.astype(np.float32), float(loss)
