"""nefsim: spiking neural networks in the Neural Engineering Framework, on a C++ engine.

Describe a model with :class:`Network` (or read a YAML model file with :func:`load`), then run
it with :class:`Simulator` or :func:`run`::

    import nefsim
    net = nefsim.Network(seed=0)
    stim = net.node("stim", output=lambda t: [0.5])
    a = net.ensemble("a", 100, 1)
    net.connect(stim, a)
    p = net.probe("a", a, synapse=0.01)
    with nefsim.Simulator(net) as sim:
        sim.run(1.0)
    sim.data[p]          # samples x values, a NumPy array

Everything here calls the library that ``nefsim run`` calls, so the numbers are its numbers and
the errors its errors (:class:`ValidationError` names the object and field,
:class:`ModelFileError` the file, line and column).
"""

import os
import shutil
import types
import warnings

from . import _nefsim

# OpenBLAS loaded now, before NumPy is, runs the kernels nefsim chooses for this CPU, so that
# decoders have the nefsim executable's bits (NumPy then shares it). Imported after NumPy,
# nefsim shares NumPy's choice, which can differ in the last bits.
if not _nefsim.blas_kernels_chosen():
    warnings.warn(
        f"NumPy loaded OpenBLAS before nefsim, with its {_nefsim.blas_kernels()} kernels: "
        "decoders may differ from the nefsim executable's in the last bits (import nefsim "
        "before numpy for the same bits)", RuntimeWarning, stacklevel=2)
from ._nefsim import (  # noqa: F401  (the package's API)
    Alpha,
    BCM,
    BuildError,
    Choice,
    Connection,
    Design,
    Distribution,
    Ensemble,
    Error,
    Expression,
    Gaussian,
    LinearFilter,
    LinSpace,
    Lowpass,
    Metric,
    ModelFile,
    ModelFileError,
    Network,
    NeuronType,
    Node,
    NodeModel,
    NodeModelStepper,
    Oja,
    PES,
    Piecewise,
    PresentInput,
    RandomSparse,
    Probe,
    Report,
    Samples,
    SimulationError,
    Solver,
    Synapse,
    Triangle,
    Uniform,
    UniformHypersphere,
    ValidationError,
    Voja,
    WhiteNoise,
    WhiteSignal,
    blas_kernels,
    blas_kernels_chosen,
    design,
    expr,
    function_names,
    load,
    map,
    neuron_types,
    node_models,
    run,
    solvers,
)

__version__ = "0.1.0"


def _neuron(name, doc):
    def make(**params):
        return NeuronType(name, **params)

    make.__doc__ = doc
    return make


LIF = _neuron("lif", "Leaky integrate-and-fire: tau_rc, tau_ref, min_voltage, amplitude.")
LIFRate = _neuron("lif_rate", "The LIF neuron's rate: tau_rc, tau_ref, amplitude.")
RectifiedLinear = _neuron("rectified_linear", "A rectified linear rate: amplitude.")
SpikingRectifiedLinear = _neuron("spiking_rectified_linear", "Spiking rectified linear: amplitude.")
AdaptiveLIF = _neuron("adaptive_lif", "LIF with adaptation: tau_n, inc_n, tau_rc, tau_ref, ...")
AdaptiveLIFRate = _neuron("adaptive_lif_rate", "The adaptive LIF's rate: tau_n, inc_n, ...")
Sigmoid = _neuron("sigmoid", "A sigmoid rate, up to 1 / tau_ref: tau_ref.")
Tanh = _neuron("tanh", "A tanh rate, from -1 / tau_ref to 1 / tau_ref: tau_ref.")
Izhikevich = _neuron(
    "izhikevich", "Izhikevich's neuron: tau_recovery, coupling, reset_voltage, reset_recovery."
)


def _rates_to_spikes(name, doc):
    def make(base, **params):
        return NeuronType(name, base=base, **params)

    make.__doc__ = doc
    return make


RegularSpiking = _rates_to_spikes(
    "regular_spiking", "A rate type's rates as regularly spaced spikes: (base, amplitude=1)."
)
StochasticSpiking = _rates_to_spikes(
    "stochastic_spiking", "A rate type's rates as stochastically rounded spikes: (base, amplitude)."
)
PoissonSpiking = _rates_to_spikes(
    "poisson_spiking", "A rate type's rates as Poisson spikes: (base, amplitude=1)."
)


def LstsqL2(reg=0.1):
    """Least squares with L2 regularization, as Nengo's LstsqL2 (reg relative to max rate)."""
    return Solver("lstsq_l2", reg=reg)


def Lstsq(rcond=0.01):
    """Unregularized least squares (a pseudo-inverse with cut-off rcond)."""
    return Solver("lstsq", rcond=rcond)


def LstsqL2nz(reg=0.1):
    """Nengo's LstsqL2nz: L2 regularization per neuron, reg * max|A| scaled by the square root
    of the fraction of eval points where the neuron is active."""
    return Solver("lstsq_l2nz", reg=reg)


def Nnls():
    """Non-negative least squares (Nengo's Nnls), by Lawson and Hanson's active-set method."""
    return Solver("nnls")


def NnlsL2(reg=0.1):
    """Nengo's NnlsL2: non-negative least squares on the L2-regularized normal equations, the
    targets clipped at zero."""
    return Solver("nnls_l2", reg=reg)


def NnlsL2nz(reg=0.1):
    """Nengo's NnlsL2nz: NnlsL2 with LstsqL2nz's per-neuron regularization."""
    return Solver("nnls_l2nz", reg=reg)


def LstsqDrop(drop=0.25, solver1=None, solver2=None):
    """Nengo's LstsqDrop: decoders from solver1 (default LstsqL2(reg=0.001)), the fraction
    `drop` of them nearest zero set to zero, the rest solved again by solver2 (default
    LstsqL2(reg=0.1)). As a model file's {lstsq_drop: {drop, reg1, reg2}} when both are
    LstsqL2."""
    return _nefsim._lstsq_drop(float(drop), LstsqL2(0.001) if solver1 is None else solver1,
                               LstsqL2(0.1) if solver2 is None else solver2)


def lqr(plant, Q, R, **params):
    """The LQR gains -K designed on the plant node named `plant` when the model is built, as
    ``transform: {lqr: {plant, Q, R}}`` in a model file."""
    return Design("lqr", plant=plant, Q=Q, R=R, **params)


class _Data:
    """``sim.data[probe]``: a probe's samples x values so far (a NumPy array, fresh after each
    run); ``sim.data[ensemble]``: its built parameters (encoders, gain, bias, ...)."""

    def __init__(self, sim):
        self._sim = sim
        self._cache = {}

    def __getitem__(self, key):
        if isinstance(key, Ensemble):
            return types.SimpleNamespace(**self._sim.ensemble(key.name))
        name = key.name if isinstance(key, Probe) else key
        steps = self._sim.n_steps
        hit = self._cache.get(name)
        if hit is None or hit[0] != steps:
            hit = (steps, self._sim.probe(name))
            self._cache[name] = hit
        return hit[1]

    def __contains__(self, key):
        return (key.name if isinstance(key, Probe) else key) in self._sim.probes

    def __iter__(self):
        return iter(self._sim.probes)

    def __len__(self):
        return len(self._sim.probes)


class Simulator(_nefsim.Simulator):
    """A Network (or a model file from :func:`load`) built and compiled on a backend:
    ``reference``, ``loihi`` or ``loihi_float`` (with ``chip``, a chip profile's name or file).

    ``seed`` replaces the network's; ``dt`` a model file's. Run it with :meth:`run` (seconds)
    or :meth:`run_steps`, read ``data``, and :meth:`report` for summary.json's content. Runs
    release the GIL; Ctrl-C stops a long one between pieces of 5000 steps.
    """

    def __init__(self, model, dt=None, seed=None, backend="reference", chip="",
                 decoder_cache="", tdp=65.0):
        super().__init__(model, dt=dt, seed=seed, backend=backend, chip=chip,
                         decoder_cache=decoder_cache, tdp=tdp)
        self.data = _Data(self)

    def trange(self):
        """The times of the steps run so far: dt, 2 dt, ..., as Nengo's trange()."""
        import numpy as np

        return self.dt * np.arange(1, self.n_steps + 1)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _executable():
    """The nefsim executable beside this package: the build tree's bin/, an install's bin/,
    else NEFSIM_EXECUTABLE or PATH."""
    if os.environ.get("NEFSIM_EXECUTABLE"):
        return os.environ["NEFSIM_EXECUTABLE"]
    here = os.path.dirname(os.path.abspath(__file__))
    for up in (("..", "..", "bin"), ("..", "..", "..", "..", "bin")):
        path = os.path.normpath(os.path.join(here, *up, "nefsim"))
        if os.access(path, os.X_OK):
            return path
    found = shutil.which("nefsim")
    if not found:
        raise Error("nefsim.sweep: cannot find the nefsim executable (set NEFSIM_EXECUTABLE)")
    return found


def sweep(spec, out, jobs=1, keep_runs=False, timeout=None, restart=False, executable=None):
    """Runs a sweep spec's rows into `out`, as ``nefsim sweep SPEC --out OUT``: each row a child
    process, the tables results.csv, results.md and results.json, and a folder that resumes
    when run into again. Returns counts of rows finished, failed and kept; the table is
    ``json.load(open(out + '/results.json'))``."""
    result = _nefsim._sweep(spec, out, jobs, keep_runs, timeout, restart,
                            executable or _executable())
    result["out"] = out
    return result
