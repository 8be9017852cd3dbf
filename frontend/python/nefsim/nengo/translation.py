"""A nengo.Network as a nefsim Network, object for object (nengo-loihi's design). What Nengo
samples (seeds, eval points, encoders, gains and biases) is sampled by Nengo's own functions
from Nengo's own seeds, so an ensemble is the ensemble nengo.Simulator builds; nefsim then
solves the decoders and runs every step in C++."""

import collections

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np

import nengo
from nengo.builder.connection import get_eval_points
from nengo.builder.ensemble import BuiltEnsemble, gen_eval_points, get_gain_bias
from nengo.builder.network import seed_network
from nengo.dists import Distribution, get_samples
from nengo.exceptions import BuildError
from nengo.utils.numpy import is_array_like

from . import params
from .errors import Unsupported
from .node_model import NodeModel

_PROBE_ATTRS = {
    (nengo.Ensemble, "decoded_output"): "decoded",
    (nengo.ensemble.Neurons, "output"): "spikes",  # spikes (amplitude / dt), or rates
    (nengo.ensemble.Neurons, "voltage"): "voltage",
    (nengo.ensemble.Neurons, "input"): "current",  # J: bias, encoded and direct input
    (nengo.Node, "output"): "output",
}


def _seed(seed):
    return int(seed) % (2**63)


def _period_steps(process, dt):
    """The steps after which the process's output repeats, for those whose make_step says so
    (WhiteSignal indexes one period of samples by step; PresentInput cycles its inputs),
    else None."""
    if type(process) is nengo.processes.WhiteSignal:
        return 2 * int(np.ceil(process.period / dt / 2.0))
    if type(process) is nengo.processes.PresentInput:
        steps = len(process.inputs) * float(process.presentation_time) / dt
        if abs(steps - round(steps)) < 1e-9 and round(steps) > 0:
            return int(round(steps))
    return None


class Translation:
    """A nengo.Network as a nefsim Network, with the names each Nengo object got. `seeds` are
    Nengo's build seeds of an earlier translation (a reset keeps them: an unseeded network's
    are drawn at random); `process_seed` seeds the processes, as nengo.Simulator's seed does."""

    def __init__(self, network, dt, process_seed, seeds=None, initial_state=True):
        self.dt = dt
        # Nengo's initial neuron state; the chip's compartments start at 0 (as nengo-loihi's).
        self.with_initial_state = initial_state
        self.process_seed = process_seed
        if seeds is None:
            seeds, seeded = {}, {}
            seed_network(network, seeds=seeds, seeded=seeded)
        self.seeds = seeds
        self.net = nefsim.Network(seed=_seed(self.seeds[network]))
        self.built = {}  # ensemble -> BuiltEnsemble
        self.names = {}  # Nengo object -> nefsim object
        self.probes = {}  # nengo.Probe -> nefsim probe name
        self.subsampled = {}  # nengo.Probe -> its period in steps, not a whole number
        # nengo.Probe -> an unchanging value: an array, or a decoded connection (its weights,
        # read from the built model)
        self.constants = {}
        self.reshaped = {}  # nengo.Probe -> the shape of one sample, recorded flat
        self.connection_args = {}  # nengo.Connection -> (nefsim pre, connect's keywords)
        self.learned = {}  # nengo.Connection -> the nefsim connection, for learning ones
        self.voja = {}  # nengo.Ensemble -> the connection whose Voja learns its encoders
        self.connections = {}  # nengo.Connection -> (nefsim name, Nengo's transform)
        for ens in network.all_ensembles:
            self.ensemble(ens)
        # What something reads: a node nothing reads is a sink, whatever it returns.
        self.read = ({c.pre_obj for c in network.all_connections}
                     | {p.obj for p in network.all_probes})
        for node in network.all_nodes:
            self.node(node)
        self.inputs = {}  # nengo.Ensemble -> the node its decoded input passes through
        for probe in network.all_probes:
            if probe.attr == "input" and isinstance(probe.obj, nengo.Ensemble):
                self.input_node(probe.obj)
        for k, conn in enumerate(network.all_connections):
            self.connection(conn, f"conn{k}")
        for k, probe in enumerate(network.all_probes):
            self.probe(probe, f"probe{k}")

    def initial_state(self, ens):
        """The neurons' initial state as nengo.builder.neurons draws it (the neuron type's
        make_state, from the ensemble's seed + 1), so the spikes are nengo.Simulator's."""
        if not (self.with_initial_state or ens.neuron_type.initial_state):
            return {}  # the chip's own start (a user's initial_state goes on, to be refused)
        n = ens.n_neurons
        state = ens.neuron_type.make_state(n, rng=np.random.RandomState(self.seeds[ens] + 1))
        for key, init in state.items():  # nengo.builder.neurons' checks, with its messages
            if key in ("in", "out"):
                raise BuildError(f"State name '{key}' overlaps with existing signal name")
            if not (is_array_like(init) or isinstance(init, np.random.RandomState)):
                raise BuildError(f"State '{key}' is of type '{type(init).__name__}'. Only "
                                 "array-likes and RandomStates are currently supported.")
        # Arrays only: a stochastic type's RandomState is nefsim's own stream.
        return {k: np.asarray(v, dtype=float).ravel() for k, v in state.items()
                if is_array_like(v)}

    def direct(self, ens):
        """A Direct-mode ensemble is the value it is given: a passthrough node, whose
        connections compute their functions on it exactly, each step."""
        self.names[ens] = self.net.node(f"ens{len(self.built)}", size_in=ens.dimensions)
        eval_points = gen_eval_points(ens, ens.eval_points,
                                      rng=np.random.RandomState(self.seeds[ens]))
        self.built[ens] = BuiltEnsemble(
            eval_points=eval_points, encoders=np.identity(ens.dimensions), intercepts=None,
            max_rates=None, scaled_encoders=np.identity(ens.dimensions), gain=None, bias=None)

    def decoded(self, obj):
        """Whether obj's value is decoded from neurons (not a node, nor a Direct ensemble)."""
        return isinstance(obj, nengo.Ensemble) and not isinstance(obj.neuron_type, nengo.Direct)

    def ensemble(self, ens):
        if isinstance(ens.neuron_type, nengo.Direct):
            return self.direct(ens)
        # As nengo.builder.ensemble.build_ensemble draws them, in its order, from its seed.
        rng = np.random.RandomState(self.seeds[ens])
        eval_points = gen_eval_points(ens, ens.eval_points, rng=rng)
        if isinstance(ens.encoders, Distribution):
            encoders = get_samples(ens.encoders, ens.n_neurons, ens.dimensions, rng=rng)
        else:
            encoders = np.array(ens.encoders, dtype=float, ndmin=2)
        encoders = np.asarray(encoders, dtype=float)
        if ens.normalize_encoders:
            norms = np.linalg.norm(encoders, axis=1, keepdims=True)
            if np.any(norms == 0):
                raise BuildError(
                    f"NaNs detected in '{ens}' encoders. This usually means that you had "
                    "zero-length encoders that were normalized, resulting in NaNs. Ensure all "
                    "encoders have non-zero length, or set `normalize_encoders=False`.")
            encoders = encoders / norms
        elif not np.allclose(np.linalg.norm(encoders, axis=1), 1):
            raise Unsupported(ens, "normalize_encoders=False with encoders not of unit length")
        gain, bias, max_rates, intercepts = get_gain_bias(ens, rng)
        initial_state = self.initial_state(ens)
        e = self.net.ensemble(f"ens{len(self.built)}", ens.n_neurons, ens.dimensions,
                              radius=float(ens.radius),
                              neuron=params.neuron_type(ens.neuron_type, ens),
                              initial_state=initial_state,
                              encoders=encoders, gain=gain, bias=bias,
                              eval_points=nefsim.Samples(eval_points),
                              seed=_seed(self.seeds[ens]))
        self.names[ens] = e
        self.names[ens.neurons] = e.neurons
        if ens.noise is not None:
            self.noise(ens, e, gain)
        self.built[ens] = BuiltEnsemble(
            eval_points=eval_points, encoders=encoders, intercepts=intercepts,
            max_rates=max_rates, scaled_encoders=encoders * (gain / ens.radius)[:, None],
            gain=gain, bias=bias)

    def node(self, node):
        name = f"node{len(self.names)}"
        out = node.output
        if out is None:
            n = self.net.node(name, size_in=node.size_in)
        elif isinstance(out, nengo.Process):
            n = self.process_node(name, node)
        elif callable(out):
            n = self.net.node(name, output=out, size_in=node.size_in, size_out=node.size_out)
        elif is_array_like(out):
            n = self.net.node(name, output=np.asarray(out, dtype=float).ravel())
        else:
            raise BuildError(f"Invalid node output type '{type(out).__name__}'")
        self.names[node] = n

    def make_step(self, process, size_in, size_out, seed):
        """The process's own step function. A process with its own seed draws from it, as in
        nengo.Simulator (the same numbers); an unseeded one from `seed` and the simulator's
        seed (nengo.Simulator draws those in the order of its operators, which this
        translation does not have)."""
        shape_in, shape_out = (size_in,), (size_out,)
        state = process.make_state(shape_in, shape_out, self.dt)
        parent = np.random.RandomState((seed + self.process_seed) % 2**32)
        return process.make_step(shape_in, shape_out, self.dt, rng=process.get_rng(parent),
                                 state=state)

    def stepper(self, process, size_in, size_out, seed):
        """A process stepped in Python by its own make_step, a Python call a step."""
        step = self.make_step(process, size_in, size_out, seed)
        if size_in:
            return lambda t, x: step(t, x)
        return lambda t: step(t)

    def process_node(self, name, node):
        """A process node. One whose output repeats with a period of whole steps (WhiteSignal,
        PresentInput) is stepped through one period here and replayed in C++ (a
        sampled_signal node); any other is stepped in Python each step."""
        process, seed = node.output, self.seeds[node]
        if isinstance(process, NodeModel):
            return self.net.node(name, process.model)
        period = _period_steps(process, self.dt) if node.size_in == 0 else None
        if period is not None:
            step = self.make_step(process, 0, node.size_out, seed)
            values = np.array([step(k * self.dt) for k in range(1, period + 2)], dtype=float)
            values = values.reshape(period + 1, node.size_out)
            if np.array_equal(values[0], values[-1]):  # it repeats as its definition says
                return self.net.node(name, "sampled_signal", values=values[:-1], dt=self.dt)
        step = self.stepper(process, node.size_in, node.size_out, seed)
        if node not in self.read and node.size_in:
            # Nengo stores what a process returns, None as NaN, where nothing reads it.
            return self.net.node(name, output=lambda t, x: step(t, x) and None,
                                 size_in=node.size_in, size_out=0)
        return self.net.node(name, output=step, size_in=node.size_in, size_out=node.size_out)

    def noise(self, ens, e, gain):
        """Nengo adds an ensemble's noise to its neurons' input currents as they are; a
        connection into .neurons is scaled by the gains, so it carries the noise over them."""
        if not np.all(gain != 0):
            raise Unsupported(ens, "noise on neurons with a zero gain")
        n = ens.n_neurons
        source = self.net.node(f"noise{len(self.built)}",
                               output=self.stepper(ens.noise, 0, n, self.seeds[ens] + 2),
                               size_out=n)
        self.net.connect(source, e.neurons, transform=1.0 / gain, synapse=None)

    def input_node(self, ens):
        """Nengo's Ensemble.input (the sum of what its connections give, after their synapses)
        as a passthrough node that those connections feed instead, into the ensemble with no
        synapse: the same sum, the same step."""
        if ens in self.inputs or not self.decoded(ens):
            return
        node = self.net.node(f"{self.names[ens].name}_input", size_in=ens.dimensions)
        self.net.connect(node, self.names[ens], synapse=None)
        self.inputs[ens] = node

    def end(self, obj, sl, conn, size, post=False):
        """obj[sl] as a nefsim endpoint; `size` is what the slice indexes (its output for a
        pre, its input for a post, as Nengo's ObjView)."""
        if obj not in self.names:
            raise Unsupported(conn, f"{obj} as an end")
        e = self.inputs[obj] if post and obj in self.inputs else self.names[obj]
        if isinstance(sl, slice) and sl == slice(None):
            return e
        return e[[int(i) for i in np.atleast_1d(np.arange(size)[sl])]]

    def learning_rule(self, conn, transform):
        """`transform`: the sampled transform, as Nengo checks it."""
        rule = conn.learning_rule_type
        # Nengo's build checks, in its order, before what nefsim runs.
        for r in rule.values() if isinstance(rule, dict) else np.atleast_1d(rule):
            if r.modifies not in ("decoders", "weights", "encoders"):
                raise BuildError(f"Unknown target {r.modifies!r}")
            if r.modifies in ("decoders", "weights") and np.ndim(transform) < 2 \
                    and not self.decoded(conn.pre_obj):
                raise BuildError("'transform' must be a 2-dimensional array for learning")
        if (type(rule) is nengo.PES and isinstance(conn.post_obj, nengo.ensemble.Neurons)
                and not isinstance(conn.post_slice, slice)):
            raise BuildError("PES learning rule does not support advanced indexing on "
                             "non-decoded connections")
        return params.learning_rule(rule, conn)

    def connection(self, conn, name):
        for end in (conn.pre_obj, conn.post_obj):
            known = end.connection if isinstance(end, nengo.connection.LearningRule) else end
            if known not in self.names and known not in self.connections:
                raise BuildError(f"{conn}: {end} is not in the network being built")
        decoded = self.decoded(conn.pre_obj)
        rng = np.random.RandomState(self.seeds[conn])
        kw = dict(name=name, synapse=params.synapse(conn.synapse, conn))
        points = None
        if decoded:
            self.check_activities(conn)
            kw.update(params.connection_solver(conn, conn.pre_obj.n_neurons, conn.size_mid,
                                               conn.learning_rule_type is not None))
            if conn.eval_points is not None:
                # As nengo.builder.connection draws them, first from the connection's seed.
                model = collections.namedtuple("Model", "params")(self.built)
                points = np.asarray(get_eval_points(model, conn, rng), dtype=float)
                kw["eval_points"] = nefsim.Samples(points)
        kw["transform"], sampled = params.transform(conn, rng, decoded)
        if isinstance(conn.post_obj, nengo.connection.LearningRule):
            kw["transform"] = self.local_error(conn, kw["transform"])
        if conn.function is not None:
            kw["function"] = (conn.function if callable(conn.function)
                              else self.targets(conn, points))
        if conn.learning_rule_type is not None:
            kw["learning_rule"] = self.learning_rule(conn, sampled)
        self.connections[conn] = (name, sampled)
        pre = self.end(conn.pre_obj, conn.pre_slice, conn, conn.pre_obj.size_out)
        c = self.net.connect(pre, self.end(conn.post_obj, conn.post_slice, conn,
                                           conn.post_obj.size_in, post=True), **kw)
        self.connection_args[conn] = (pre, kw)
        if conn.learning_rule_type is not None:
            self.names[conn.learning_rule] = c.learning_rule
            self.learned[conn] = c
            if isinstance(conn.learning_rule_type, nengo.Voja):
                self.voja[conn.post_obj] = conn

    def local_error(self, conn, transform):
        """Nengo's PES on a connection into neurons takes its error in the post ensemble's
        space and encodes it per neuron (the post's scaled encoders, sliced as the
        connection is); nefsim takes the error per neuron, so the encoding joins the error
        connection's transform."""
        learning = conn.post_obj.connection
        if not isinstance(learning.post_obj, nengo.ensemble.Neurons):
            return transform
        encoders = self.built[learning.post_obj.ensemble].scaled_encoders[learning.post_slice]
        if not isinstance(transform, (float, np.ndarray)):
            raise Unsupported(conn, f"a {type(transform).__name__} transform into an error")
        return encoders @ params.as_matrix(transform, conn.size_out, conn.size_mid)

    def check_activities(self, conn):
        """Nengo's check that some neuron fires at some eval point, where it is decided
        without the eval points: every gain zero, so each neuron's rate is its bias's."""
        built = self.built[conn.pre_obj]
        if not np.any(built.gain):
            rates = conn.pre_obj.neuron_type.rates(np.zeros(1), built.gain, built.bias)
            if not np.any(rates):
                raise BuildError(
                    f"Building {conn}: 'activities' matrix is all zero for {conn.pre_obj}. This "
                    "is because no evaluation points fall in the firing ranges of any neurons.")

    def targets(self, conn, points):
        """Explicit targets (Nengo's function given as an array, a row per eval point) as the
        function that returns each eval point's row: nefsim evaluates a connection's function
        at exactly the eval points it is given, and sizes it by a call at 0."""
        if points is None or not self.decoded(conn.pre_obj):
            raise Unsupported(conn, "explicit targets without the connection's eval points")
        values = np.asarray(conn.function, dtype=float)
        rows = {}
        for x, y in zip(points[:, conn.pre_slice], values):
            key = np.ascontiguousarray(x).tobytes()
            if key in rows and not np.array_equal(rows[key], y):
                raise Unsupported(conn, "explicit targets differing at one eval point")
            rows[key] = y

        def target(x):
            key = np.ascontiguousarray(x, dtype=float).tobytes()
            if key not in rows and not np.any(x):
                return np.zeros(values.shape[1])  # the sizing call
            return rows[key]

        return target

    def probe(self, probe, name):
        target = probe.target
        obj = target.obj if isinstance(target, nengo.base.ObjView) else target
        attr = probe.attr
        if isinstance(obj, nengo.Connection) and attr in ("output", "weights"):
            return getattr(self, f"probe_connection_{attr}")(probe, obj, name)
        if isinstance(obj, nengo.Ensemble) and attr == "input" and obj in self.inputs:
            kw = self.probe_options(probe)
            end = self.inputs[obj]
            if isinstance(target, nengo.base.ObjView):
                end = self.end(obj, target.slice, probe, obj.size_in, post=True)
            self.net.probe(name, end, attr="output", **kw)
            self.probes[probe] = name
            return
        if attr == "scaled_encoders" and isinstance(obj, (nengo.Ensemble,
                                                          nengo.connection.LearningRule)):
            return self.probe_encoders(probe, obj, name)
        key = (type(obj), attr)
        if key not in _PROBE_ATTRS or obj not in self.names:
            raise Unsupported(probe, f"probing {attr} of {obj}")
        end = self.names[obj]
        if isinstance(target, nengo.base.ObjView):
            end = self.end(obj, target.slice, probe, obj.size_out)
        kw = self.probe_options(probe)
        kw["attr"] = _PROBE_ATTRS[key]
        if self.decoded(obj):
            kw["solver"] = params.solver(probe.solver, probe)
        elif isinstance(obj, nengo.Ensemble):
            kw["attr"] = "output"  # a Direct ensemble's node
        self.net.probe(name, end, **kw)
        self.probes[probe] = name

    def probe_options(self, probe):
        kw = dict(synapse=params.synapse(probe.synapse, probe))
        if probe.sample_every is not None:
            period = probe.sample_every / self.dt
            if period == round(period):
                kw["sample_every"] = float(probe.sample_every)
            else:  # sampled every step here, and by Nengo's rule in sim.data
                self.subsampled[probe] = period
        return kw

    def constant(self, probe, value):
        """A probe of a value that does not change in the run: sim.data repeats it, once a
        sample (a synapse would filter it from 0, which is not translated)."""
        if probe.synapse is not None:
            raise Unsupported(probe, "a synapse on a probe of a constant")
        self.constants[probe] = (value if isinstance(value, nengo.Connection)
                                 else np.asarray(value, dtype=float))
        self.probes[probe] = None

    def probe_encoders(self, probe, obj, name):
        """An ensemble's scaled encoders: fixed at build, unless a Voja rule learns them (then
        recorded, as are the rule's own)."""
        conn = obj.connection if isinstance(obj, nengo.connection.LearningRule) else \
            self.voja.get(obj)
        if conn is None:
            return self.constant(probe, self.built[obj].scaled_encoders)
        self.net.probe(name, self.learned[conn], attr="weights", **self.probe_options(probe))
        self.probes[probe] = name
        ens = conn.post_obj
        self.reshaped[probe] = ((ens.n_neurons, ens.dimensions), None)

    def probe_connection_weights(self, probe, conn, name):
        """Nengo's weights: the transform times the decoders for a decoded connection (which
        PES changes, recorded by nefsim), else the transform."""
        cname, sampled = self.connections[conn]
        if conn.learning_rule_type is None:
            if isinstance(conn.transform, nengo.transforms.NoTransform) and \
                    not self.decoded(conn.pre_obj):
                raise BuildError(f"Attribute 'weights' on {conn} is None, cannot be probed")
            return self.constant(probe, conn if self.decoded(conn.pre_obj) else sampled)
        kw = self.probe_options(probe)
        self.net.probe(name, self.learned[conn], attr="weights", **kw)
        self.probes[probe] = name
        # nefsim learns transform x decoders; a full-weight solver's weights are the post's
        # scaled encoders times those, which PES keeps so (its error is encoded alike).
        encoders = (self.built[conn.post_obj].scaled_encoders[:, conn.post_slice]
                    if conn.solver.weights else None)
        columns = conn.pre_obj.n_neurons if self.decoded(conn.pre_obj) else conn.size_in
        self.reshaped[probe] = ((conn.size_out, columns), encoders)

    def probe_connection_output(self, probe, conn, name):
        """A connection's output (after its synapse and transform, and the gains of a post's
        neurons) as Nengo probes it: a copy of the connection into a node of its size."""
        if conn.learning_rule_type is not None:
            raise Unsupported(probe, "probing the output of a learning connection")
        pre, kw = self.connection_args[conn]
        kw = dict(kw, name=f"{name}_connection")
        if isinstance(conn.post_obj, nengo.ensemble.Neurons):
            t = kw["transform"]
            if not isinstance(t, (float, np.ndarray)):
                raise Unsupported(probe, f"probing the output of a {type(t).__name__} transform")
            matrix = params.as_matrix(t, conn.size_out, conn.size_mid)
            gain = self.built[conn.post_obj.ensemble].gain[conn.post_slice]
            kw["transform"] = gain[:, None] * matrix
        sink = self.net.node(f"{name}_output", size_in=conn.size_out)
        self.net.connect(pre, sink, **kw)
        self.net.probe(name, sink, attr="output", **self.probe_options(probe))
        self.probes[probe] = name
