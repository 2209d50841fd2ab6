"""The recurrent controller of section 3.3.5 (Figure 5).

20 inputs (8 IR, 8 light, the 4 previous hidden activations), H = 4 sigmoid hidden neurons,
4 sigmoid motor outputs. A hidden neuron is one 24-gene genotype (Figure 2): 20 input weights
then 4 output weights. No biases: the genotype has none. The per-robot kernel is compiled
once and shared by the batch world, the pymunk world and the ROS nodes.
"""

from __future__ import annotations


import numba
import numpy as np

from gacc_ros.jit import exp, fdiv, kernel, lane_exp

N_SENSORS = 16
N_OUTPUTS = 4
GENES_PER_NEURON = 24  # 20 input + 4 output weights


@numba.njit(cache=True, inline="always")
def _sigmoid(x):
    return 1.0 / (1.0 + exp(-x))  # libm's exp, as math.exp, without numba's wrappers


@numba.njit(cache=True, inline="always")
def _lane_sigmoid(x):
    """The same logistic in kernel 2 (world/versions.py): jit.lane_exp, within an ulp of libm's
    exp, and an unguarded division (1 + e is never 0), so that the lanes below run in SIMD."""
    return fdiv(1.0, 1.0 + lane_exp(-x))


@numba.njit(cache=True, inline="always")
def sigmoid(x, lanes):
    """The logistic of kernel 1 (lanes False) or kernel 2 (True)."""
    return _lane_sigmoid(x) if lanes else _sigmoid(x)


@numba.njit(cache=True, inline="always")
def forward(W, w, X, x, H, h, hcol, O, o, NH, nh, nhcol, lanes=False):
    """The network of robot rows without array views (which cost reference counting in the
    hot loop): weights W[w] (4, 24), sensors X[x, :16], hidden H[h, hcol:hcol+4] -> outputs
    O[o, :4], new hidden NH[nh, nhcol:nhcol+4] (may be the same cells as the old hidden).
    lanes: kernel 2's logistic (sigmoid).

    The four neurons are summed side by side (independent chains run in parallel on the CPU),
    each still over its inputs in order, so the result is the plain sequential sum.
    """
    a0 = a1 = a2 = a3 = 0.0
    for i in range(N_SENSORS):
        v = X[x, i]
        a0 += W[w, 0, i] * v
        a1 += W[w, 1, i] * v
        a2 += W[w, 2, i] * v
        a3 += W[w, 3, i] * v
    for i in range(4):
        v = H[h, hcol + i]
        a0 += W[w, 0, N_SENSORS + i] * v
        a1 += W[w, 1, N_SENSORS + i] * v
        a2 += W[w, 2, N_SENSORS + i] * v
        a3 += W[w, 3, N_SENSORS + i] * v
    h0, h1, h2, h3 = sigmoid(a0, lanes), sigmoid(a1, lanes), sigmoid(a2, lanes), sigmoid(a3, lanes)
    NH[nh, nhcol], NH[nh, nhcol + 1], NH[nh, nhcol + 2], NH[nh, nhcol + 3] = h0, h1, h2, h3
    for k in range(N_OUTPUTS):
        acc = W[w, 0, 20 + k] * h0
        acc += W[w, 1, 20 + k] * h1
        acc += W[w, 2, 20 + k] * h2
        acc += W[w, 3, 20 + k] * h3
        O[o, k] = sigmoid(acc, lanes)


@kernel
def forward_robot_minor(Wt, xin, hid, out, lanes=False):
    """The same network for all n robots of a world at once, the robot index innermost so that
    the multiply-adds run across robots in SIMD lanes: weights Wt (24, 4, n) with
    Wt[g, k, r] = robot r's gene g of neuron k, inputs xin (20, n) (16 sensors, then the 4
    previous hidden activations) -> new hidden hid (4, n), outputs out (4, n).

    Each robot still gets exactly forward's operations in forward's order: neuron k's sum
    starts at 0.0 and adds input 0, 1, ..., 19; output k's starts with hidden neuron 0's term.
    Kernel 1's exponentials stay scalar (libm's exp, as in forward), so the results are bit for
    bit forward's; kernel 2's (lanes) run in SIMD lanes too, bit for bit forward's with lanes.
    """
    n = xin.shape[1]
    for k in range(4):
        for r in range(n):
            hid[k, r] = 0.0
    for i in range(N_SENSORS + 4):
        for k in range(4):
            for r in range(n):
                hid[k, r] += Wt[i, k, r] * xin[i, r]
    _logistic(hid, lanes)
    for k in range(N_OUTPUTS):
        for r in range(n):
            acc = Wt[20 + k, 0, r] * hid[0, r]
            acc += Wt[20 + k, 1, r] * hid[1, r]
            acc += Wt[20 + k, 2, r] * hid[2, r]
            acc += Wt[20 + k, 3, r] * hid[3, r]
            out[k, r] = acc
    _logistic(out, lanes)


@numba.njit(cache=True, inline="always")
def _logistic(a, lanes):
    """a (4, n) in place through the logistic; a loop for each kernel, so that kernel 2's is
    one SIMD loop."""
    if lanes:
        for k in range(a.shape[0]):
            for r in range(a.shape[1]):
                a[k, r] = _lane_sigmoid(a[k, r])
    else:
        for k in range(a.shape[0]):
            for r in range(a.shape[1]):
                a[k, r] = _sigmoid(a[k, r])


def robot_minor(weights: np.ndarray) -> np.ndarray:
    """Team weights (..., n, 4, 24) in forward_robot_minor's layout (..., 24, 4, n)."""
    weights = np.asarray(weights, dtype=np.float64)
    return np.ascontiguousarray(np.swapaxes(weights, -1, -3))


@numba.njit(cache=True)
def robot_step(weights, sensors, hidden, out_outputs, out_hidden, kernel=1):
    """One robot: weights (4, 24), sensors (16,), hidden (4,) -> writes outputs (4,), hidden (4,);
    kernel: the world kernel's version (world/versions.py), whose logistic it computes."""
    forward(weights.reshape((1, 4, 24)), 0, sensors.reshape((1, N_SENSORS)), 0, hidden.reshape((1, 4)), 0, 0,
            out_outputs.reshape((1, N_OUTPUTS)), 0, out_hidden.reshape((1, 4)), 0, 0, kernel > 1)


@numba.njit(cache=True)
def _batch_step(weights, sensors, hidden, outputs, new_hidden, lanes):
    for b in range(weights.shape[0]):
        forward(weights, b, sensors, b, hidden, b, 0, outputs, b, new_hidden, b, 0, lanes)


def step(weights: np.ndarray, sensors: np.ndarray, hidden: np.ndarray, kernel: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Batch-first forward pass.

    weights (B, H, 24), sensors (B, 16) in [0, 1], hidden (B, H) -> outputs (B, 4), hidden (B, H).
    The recurrent inputs 16-19 are the previous hidden activations, so H must be 4 (Table 1).
    kernel: the world kernel's version (world/versions.py), whose logistic it computes.
    """
    weights = np.ascontiguousarray(weights, dtype=np.float64)
    sensors = np.ascontiguousarray(sensors, dtype=np.float64)
    hidden = np.ascontiguousarray(hidden, dtype=np.float64)
    if weights.ndim != 3 or weights.shape[1:] != (4, GENES_PER_NEURON):
        raise ValueError(f"weights must be (B, 4, 24), got {weights.shape}")
    if sensors.shape != (weights.shape[0], N_SENSORS) or hidden.shape != (weights.shape[0], 4):
        raise ValueError(f"sensors (B, 16) and hidden (B, 4) expected, got {sensors.shape}, {hidden.shape}")
    outputs = np.empty((weights.shape[0], N_OUTPUTS))
    new_hidden = np.empty_like(hidden)
    _batch_step(weights, sensors, hidden, outputs, new_hidden, kernel > 1)
    return outputs, new_hidden


def from_ccga(genotype: np.ndarray) -> np.ndarray:
    """A CCGA whole-network genotype (..., 96) as controller weights (..., 4, 24)."""
    genotype = np.asarray(genotype, dtype=np.float64)
    return genotype.reshape(genotype.shape[:-1] + (4, GENES_PER_NEURON))


def to_ccga(weights: np.ndarray) -> np.ndarray:
    """Controller weights (..., 4, 24) as a 96-gene CCGA genotype (..., 96)."""
    weights = np.asarray(weights, dtype=np.float64)
    return weights.reshape(weights.shape[:-2] + (4 * GENES_PER_NEURON,))
