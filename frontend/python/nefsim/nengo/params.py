"""Nengo's parameter objects (neuron types, synapses, solvers, transforms) as nefsim's: one
function per kind, each refusing with Unsupported what the engine does not run."""

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np

import nengo
from nengo.exceptions import BuildError

from .errors import Unsupported

# Nengo type -> (nefsim name, the parameters passed on by their Nengo names).
NEURONS = {
    nengo.LIF: ("lif", ("tau_rc", "tau_ref", "min_voltage", "amplitude")),
    nengo.LIFRate: ("lif_rate", ("tau_rc", "tau_ref", "amplitude")),
    nengo.AdaptiveLIF: ("adaptive_lif",
                        ("tau_n", "inc_n", "tau_rc", "tau_ref", "min_voltage", "amplitude")),
    nengo.AdaptiveLIFRate: ("adaptive_lif_rate", ("tau_n", "inc_n", "tau_rc", "tau_ref",
                                                  "amplitude")),
    nengo.RectifiedLinear: ("rectified_linear", ("amplitude",)),
    nengo.Sigmoid: ("sigmoid", ("tau_ref",)),
    nengo.Tanh: ("tanh", ("tau_ref",)),
    nengo.SpikingRectifiedLinear: ("spiking_rectified_linear", ("amplitude",)),
    nengo.Izhikevich: ("izhikevich", ("tau_recovery", "coupling", "reset_voltage",
                                      "reset_recovery")),
}

# Nengo's rate-to-spike wrappers (and their subclasses, such as the test suite's SpikingTanh:
# a RegularSpiking of a Tanh) -> nefsim's, which take the base type.
RATES_TO_SPIKES = (
    (nengo.RegularSpiking, "regular_spiking"),
    (nengo.StochasticSpiking, "stochastic_spiking"),
    (nengo.PoissonSpiking, "poisson_spiking"),
)


def neuron_type(neurons, obj):
    for nengo_type, name in RATES_TO_SPIKES:
        if isinstance(neurons, nengo_type):
            return nefsim.NeuronType(name, base=neuron_type(neurons.base_type, obj),
                                     amplitude=float(neurons.amplitude))
    t = type(neurons)
    if t not in NEURONS:
        raise Unsupported(obj, f"the neuron type {neurons}")
    name, names = NEURONS[t]
    return nefsim.NeuronType(name, **{p: float(getattr(neurons, p)) for p in names})


def synapse(syn, obj):
    """None, or Nengo's synapse as nefsim's; a time constant of 0 is a filter that passes its
    input through, a step late (Nengo's update), unlike None."""
    if syn is None:
        return None
    if type(syn) is nengo.Lowpass:
        return nefsim.Lowpass(float(syn.tau))
    if type(syn) is nengo.Alpha:
        return nefsim.Alpha(float(syn.tau))
    if type(syn) is nengo.synapses.Triangle:
        return nefsim.Triangle(float(syn.t))
    if type(syn) is nengo.LinearFilter:
        if syn.method != "zoh":
            raise Unsupported(obj, f"the {syn.method!r} discretisation of {syn}")
        return nefsim.LinearFilter(np.asarray(syn.num, dtype=float).tolist(),
                                   np.asarray(syn.den, dtype=float).tolist(), analog=syn.analog)
    raise Unsupported(obj, f"the synapse {syn}")


def solver(solv, obj):
    """Nengo's solver as nefsim's (its weights flag is the connection's: see connection)."""
    s = nengo.solvers
    t = type(solv)
    if t is s.LstsqL2:
        return nefsim.LstsqL2(reg=float(solv.reg))
    if t is s.Lstsq:
        return nefsim.Lstsq(rcond=float(solv.rcond))
    if t is s.LstsqL2nz:
        return nefsim.LstsqL2nz(reg=float(solv.reg))
    if t is s.Nnls:
        return nefsim.Nnls()
    if t in (s.NnlsL2, s.NnlsL2nz):
        return (nefsim.NnlsL2 if t is s.NnlsL2 else nefsim.NnlsL2nz)(reg=float(solv.reg))
    if t is s.LstsqDrop:
        return nefsim.LstsqDrop(drop=float(solv.drop), solver1=solver(solv.solver1, obj),
                                solver2=solver(solv.solver2, obj))
    raise Unsupported(obj, f"the solver {solv}")


def as_matrix(transform, size_out, size_in):
    """A number, a vector (a diagonal) or a matrix as the matrix it applies."""
    t = np.asarray(transform, dtype=float)
    if t.ndim == 2:
        return t
    return np.diag(np.broadcast_to(t, size_out)) if t.ndim == 1 else t * np.eye(size_out,
                                                                                  size_in)


def connection_solver(conn, n_neurons, size_mid, learning):
    """A decoded connection's solve as connect's keywords: a solver, or explicit decoders
    (NoSolver), and weights=True for Nengo's full-weight solvers into an ensemble (PES learns
    the decoders of a compositional one instead: the same weights, encoded alike)."""
    solv = conn.solver
    if type(solv) is nengo.solvers.NoSolver:
        # Its values are decoders; with weights, Nengo's full weights are the post's scaled
        # encoders times them, as nefsim's explicit decoders with weights=True.
        values = (np.zeros((n_neurons, size_mid)) if solv.values is None
                  else np.asarray(solv.values, dtype=float))
        kw = dict(decoders=values)
    else:
        kw = dict(solver=solver(solv, conn))
    if solv.weights:
        if not isinstance(conn.post_obj, nengo.Ensemble):
            raise Unsupported(conn, f"the full-weight solver {solv} into {conn.post_obj}")
        if not solv.compositional and not isinstance(conn.transform, (
                nengo.transforms.Dense, nengo.transforms.NoTransform)):
            raise BuildError("Non-compositional solvers only work with Dense transforms")
        if not learning:
            kw["weights"] = True
        elif not solv.compositional:
            raise Unsupported(conn, f"learning with the full-weight solver {solv}")
    return kw


class _Coo:
    """A sparse matrix by its coordinates, in the shape nefsim's transform takes (scipy's
    ``tocoo()``: row, col, data, shape), so that no scipy is needed."""

    def __init__(self, shape, row, col, data):
        self.shape, self.row, self.col, self.data = shape, row, col, data

    def tocoo(self):
        return self


def _convolution_matrix(t, kernel):
    """A Convolution or ConvolutionTranspose as the sparse matrix it applies: Nengo's own
    convolution step applied to each unit input, a column each (it is linear)."""
    from nengo.builder.signal import Signal
    from nengo.builder.transforms import ConvInc, ConvTransposeInc

    op_class = ConvTransposeInc if isinstance(t, nengo.transforms.ConvolutionTranspose) \
        else ConvInc
    w, x, y = Signal(kernel), Signal(shape=t.size_in), Signal(shape=t.size_out)
    signals = {w: kernel, x: np.zeros(t.size_in), y: np.zeros(t.size_out)}
    step = op_class(w, x, y, t).make_step(signals, dt=0.001, rng=None)
    rows, cols, data = [], [], []
    for j in range(t.size_in):
        signals[x][:] = 0
        signals[x][j] = 1
        signals[y][:] = 0
        step()
        (nz,) = np.nonzero(signals[y])
        rows.append(nz)
        cols.append(np.full(len(nz), j))
        data.append(signals[y][nz])
    return _Coo((t.size_out, t.size_in), np.concatenate(rows), np.concatenate(cols),
                np.concatenate(data))


def transform(conn, rng, decoded):
    """The connection's transform as nefsim takes it (a number, a matrix or a sparse one), and
    as Nengo's sim.data holds it (its sample: a matrix, a SparseMatrix, a kernel), sampled as
    Nengo samples it, from the connection's seed (after its eval points)."""
    t = conn.transform
    if isinstance(t, nengo.transforms.NoTransform):
        return 1.0, np.array(1.0)
    if type(t) is nengo.transforms.Dense:
        w = np.asarray(t.sample(rng=rng), dtype=float)
        return (float(w) if w.ndim == 0 else w), w
    if isinstance(t, (nengo.transforms.Sparse, nengo.transforms.Convolution,
                      nengo.transforms.ConvolutionTranspose)):
        kind = "sparse" if isinstance(t, nengo.transforms.Sparse) else "convolution"
        if decoded:  # as Nengo's builder refuses it
            raise BuildError(f"Applying a {kind} transform to a decoded connection is not "
                             "supported")
        w = t.sample(rng=rng)
        if kind == "convolution":
            if t.dimensions > 2:
                raise Unsupported(conn, f"the {t.dimensions}-D convolution {t}")
            return _convolution_matrix(t, np.asarray(w, dtype=float)), w
        if hasattr(w, "tocoo"):  # a scipy.sparse matrix
            return w, w
        indices = np.asarray(w.indices)  # a nengo.transforms.SparseMatrix
        return _Coo(w.shape, indices[:, 0], indices[:, 1], np.asarray(w.data, dtype=float)), w
    raise Unsupported(conn, f"the transform {t}")


def learning_rule(rule, conn):
    """One Nengo learning rule as nefsim's (nefsim checks where each may go: PES on a decoded
    or a neuron pre; BCM and Oja neuron to neuron; Voja on the post ensemble's encoders)."""
    if isinstance(rule, (dict, list, tuple)):
        raise Unsupported(conn, f"several learning rules on one connection ({rule})")
    t = type(rule)
    lr = float(rule.learning_rate)
    if t is nengo.PES:
        return nefsim.PES(learning_rate=lr, pre_synapse=synapse(rule.pre_synapse, conn))
    if t is nengo.BCM:
        return nefsim.BCM(learning_rate=lr, pre_synapse=synapse(rule.pre_synapse, conn),
                          post_synapse=synapse(rule.post_synapse, conn),
                          theta_synapse=synapse(rule.theta_synapse, conn))
    if t is nengo.Oja:
        return nefsim.Oja(learning_rate=lr, pre_synapse=synapse(rule.pre_synapse, conn),
                          post_synapse=synapse(rule.post_synapse, conn), beta=float(rule.beta))
    if t is nengo.Voja:
        return nefsim.Voja(learning_rate=lr, post_synapse=synapse(rule.post_synapse, conn))
    raise Unsupported(conn, f"the learning rule {rule}")
