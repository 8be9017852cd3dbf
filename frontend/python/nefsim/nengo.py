"""nefsim.nengo: an unchanged ``nengo.Network`` on nefsim's C++ engine.

``nefsim.nengo.Simulator(network, dt=0.001, seed=None, backend="reference")`` is used as
``nengo.Simulator`` is (``run``, ``run_steps``, ``step``, ``trange``, ``data``, ``reset``,
``close``, a context manager). The design, as nengo-loihi's: the Nengo objects are translated
into a nefsim Network, object for object, and nefsim builds and runs that. What Nengo samples
(seeds, eval points, encoders, gains and biases) is sampled by Nengo's own functions from
Nengo's own seeds, so an ensemble is the ensemble ``nengo.Simulator`` builds; the decoders
(activities, Gram matrix, solve) and every step run in C++. A Nengo feature the engine lacks is
refused with ``nefsim.nengo.Unsupported``, a ``nengo.exceptions.BuildError`` naming the object
and what it uses.

Processes as node outputs (WhiteSignal, WhiteNoise, Piecewise, PresentInput, ...) and as an
ensemble's noise are stepped by their own make_step, a Python call a step. Not yet translated
(refused): neuron types other than LIF, LIFRate, RectifiedLinear, SpikingRectifiedLinear, AdaptiveLIF and
AdaptiveLIFRate; synapses other than Lowpass and Alpha; solvers other than LstsqL2 and Lstsq on
decoders; Sparse and Convolution transforms; learning rules other than PES; explicit targets as
a connection's function; probes of connections and of neuron input; Nengo's initial neuron
state (nefsim draws its own initial voltages).
"""

import collections

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np

import nengo
from nengo.builder.connection import BuiltConnection, get_eval_points
from nengo.builder.ensemble import BuiltEnsemble, gen_eval_points, get_gain_bias
from nengo.builder.network import seed_network
from nengo.dists import Distribution, get_samples
from nengo.exceptions import BuildError, SimulatorClosed


class Unsupported(BuildError):
    """A Nengo object, or a setting of one, that nefsim does not run."""

    def __init__(self, obj, what):
        super().__init__(f"{obj}: {what} is not supported by nefsim")


_NEURONS = {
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
}

_PROBE_ATTRS = {
    (nengo.Ensemble, "decoded_output"): "decoded",
    (nengo.ensemble.Neurons, "output"): "spikes",  # spikes (amplitude / dt), or rates
    (nengo.ensemble.Neurons, "voltage"): "voltage",
    (nengo.Node, "output"): "output",
}


def _seed(seed):
    return int(seed) % (2**63)


class _Translation:
    """A nengo.Network as a nefsim Network, with the names each Nengo object got. `seeds` are
    Nengo's build seeds of an earlier translation (a reset keeps them: an unseeded network's
    are drawn at random); `process_seed` seeds the processes, as nengo.Simulator's seed does."""

    def __init__(self, network, dt, process_seed, seeds=None):
        self.dt = dt
        self.process_seed = process_seed
        if seeds is None:
            seeds, seeded = {}, {}
            seed_network(network, seeds=seeds, seeded=seeded)
        self.seeds = seeds
        self.net = nefsim.Network(seed=_seed(self.seeds[network]))
        self.built = {}  # ensemble -> BuiltEnsemble
        self.names = {}  # Nengo object -> nefsim object
        self.probes = {}  # nengo.Probe -> nefsim probe name
        self.connections = {}  # nengo.Connection -> (nefsim name, Nengo's transform)
        for ens in network.all_ensembles:
            self.ensemble(ens)
        for node in network.all_nodes:
            self.node(node)
        for k, conn in enumerate(network.all_connections):
            self.connection(conn, f"conn{k}")
        for k, probe in enumerate(network.all_probes):
            self.probe(probe, f"probe{k}")

    def neuron_type(self, ens):
        t = type(ens.neuron_type)
        if t not in _NEURONS:
            raise Unsupported(ens, f"the neuron type {ens.neuron_type}")
        if ens.neuron_type.initial_state:
            # nefsim draws its own initial state; running another would be a silent difference.
            raise Unsupported(ens, "an initial_state for its neurons")
        name, params = _NEURONS[t]
        return nefsim.NeuronType(name, **{p: float(getattr(ens.neuron_type, p)) for p in params})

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
            encoders = encoders / np.linalg.norm(encoders, axis=1, keepdims=True)
        elif not np.allclose(np.linalg.norm(encoders, axis=1), 1):
            raise Unsupported(ens, "normalize_encoders=False with encoders not of unit length")
        gain, bias, max_rates, intercepts = get_gain_bias(ens, rng)
        e = self.net.ensemble(f"ens{len(self.built)}", ens.n_neurons, ens.dimensions,
                              radius=float(ens.radius), neuron=self.neuron_type(ens),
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
            n = self.net.node(name, output=self.process_step(node), size_in=node.size_in,
                              size_out=node.size_out)
        elif callable(out):
            n = self.net.node(name, output=out, size_in=node.size_in, size_out=node.size_out)
        else:
            n = self.net.node(name, output=np.asarray(out, dtype=float).ravel())
        self.names[node] = n

    def stepper(self, process, size_in, size_out, seed):
        """A process stepped in Python by its own make_step once a step (a Python call a step;
        its random numbers are drawn from `seed` and the simulator's seed, not in the order
        nengo.Simulator draws them)."""
        shape_in, shape_out = (size_in,), (size_out,)
        state = process.make_state(shape_in, shape_out, self.dt)
        step = process.make_step(shape_in, shape_out, self.dt,
                                 rng=np.random.RandomState((seed + self.process_seed) % 2**32),
                                 state=state)
        if size_in:
            return lambda t, x: step(t, x)
        return lambda t: step(t)

    def process_step(self, node):
        return self.stepper(node.output, node.size_in, node.size_out, self.seeds[node])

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

    def end(self, obj, sl, conn, size):
        """obj[sl] as a nefsim endpoint; `size` is what the slice indexes (its output for a
        pre, its input for a post, as Nengo's ObjView)."""
        if obj not in self.names:
            raise Unsupported(conn, f"{obj} as an end")
        e = self.names[obj]
        if isinstance(sl, slice) and sl == slice(None):
            return e
        return e[[int(i) for i in np.atleast_1d(np.arange(size)[sl])]]

    def synapse(self, synapse, obj):
        if synapse is None:
            return None
        if type(synapse) is nengo.Lowpass:
            return None if synapse.tau == 0 else nefsim.Lowpass(float(synapse.tau))
        if type(synapse) is nengo.Alpha:
            return None if synapse.tau == 0 else nefsim.Alpha(float(synapse.tau))
        raise Unsupported(obj, f"the synapse {synapse}")

    def solver(self, solver, obj):
        # A compositional solver's full weights are its decoders times the post's scaled
        # encoders (Nengo solves Y E for them, equal but for rounding), which is what a
        # decoded connection into an ensemble applies.
        if solver.weights and not (solver.compositional and isinstance(
                getattr(obj, "post_obj", None), nengo.Ensemble)):
            raise Unsupported(obj, f"the full-weight solver {solver}")
        if type(solver) is nengo.solvers.LstsqL2:
            return nefsim.LstsqL2(reg=float(solver.reg))
        if type(solver) is nengo.solvers.Lstsq:
            return nefsim.Lstsq(rcond=float(solver.rcond))
        raise Unsupported(obj, f"the solver {solver}")

    def transform(self, conn):
        t = conn.transform
        if isinstance(t, nengo.transforms.NoTransform):
            return 1.0
        if type(t) is not nengo.transforms.Dense:
            raise Unsupported(conn, f"the transform {t}")
        w = np.asarray(t.sample(rng=np.random.RandomState(self.seeds[conn])), dtype=float)
        return float(w) if w.ndim == 0 else w

    def learning_rule(self, conn):
        rule = conn.learning_rule_type
        if type(rule) is not nengo.PES or not self.decoded(conn.pre_obj):
            raise Unsupported(conn, f"the learning rule {rule}")
        return nefsim.PES(learning_rate=float(rule.learning_rate),
                          pre_synapse=self.synapse(rule.pre_synapse, conn))

    def connection(self, conn, name):
        kw = dict(name=name, transform=self.transform(conn),
                  synapse=self.synapse(conn.synapse, conn))
        decoded = self.decoded(conn.pre_obj)
        if conn.function is not None:
            if not callable(conn.function):
                raise Unsupported(conn, "explicit targets as the function")
            kw["function"] = conn.function
        if decoded:
            kw["solver"] = self.solver(conn.solver, conn)
            if conn.eval_points is not None:
                # As nengo.builder.connection draws them, first from the connection's seed.
                model = collections.namedtuple("Model", "params")(self.built)
                points = get_eval_points(model, conn, np.random.RandomState(self.seeds[conn]))
                kw["eval_points"] = nefsim.Samples(np.asarray(points, dtype=float))
        if conn.learning_rule_type is not None:
            kw["learning_rule"] = self.learning_rule(conn)
        self.connections[conn] = (name, kw["transform"])
        c = self.net.connect(self.end(conn.pre_obj, conn.pre_slice, conn, conn.pre_obj.size_out),
                         self.end(conn.post_obj, conn.post_slice, conn, conn.post_obj.size_in),
                         **kw)
        if conn.learning_rule_type is not None:
            self.names[conn.learning_rule] = c.learning_rule

    def probe(self, probe, name):
        target = probe.target
        obj = target.obj if isinstance(target, nengo.base.ObjView) else target
        key = (type(obj), probe.attr)
        if key not in _PROBE_ATTRS or obj not in self.names:
            raise Unsupported(probe, f"probing {probe.attr} of {obj}")
        end = self.names[obj]
        if isinstance(target, nengo.base.ObjView):
            end = self.end(obj, target.slice, probe, obj.size_out)
        kw = dict(attr=_PROBE_ATTRS[key], synapse=self.synapse(probe.synapse, probe))
        if probe.sample_every is not None:
            kw["sample_every"] = float(probe.sample_every)
        if self.decoded(obj):
            kw["solver"] = self.solver(probe.solver, probe)
        elif isinstance(obj, nengo.Ensemble):
            kw["attr"] = "output"  # a Direct ensemble's node
        self.net.probe(name, end, **kw)
        self.probes[probe] = name


class _Data(collections.abc.Mapping):
    """``sim.data``: probes' arrays, and ensembles' built parameters, as Nengo's."""

    def __init__(self, sim):
        self._sim = sim

    def __getitem__(self, key):
        t = self._sim._translation
        if isinstance(key, nengo.Probe):
            return self._sim._sim.data[t.probes[key]]
        if key in t.built:
            return t.built[key]
        if key in t.connections:
            return self._connection(key)
        raise KeyError(key)

    def _connection(self, conn):
        """As Nengo's: a decoded connection's weights are its decoders (before the transform),
        or its full weights for a full-weight solver; other connections' are the transform."""
        name, transform = self._sim._translation.connections[conn]
        built = self._sim._sim.connection(name)
        if "decoders" in built:
            weights = built["weights"] if conn.solver.weights else built["decoders"]
        else:
            weights = np.asarray(transform)
        return BuiltConnection(eval_points=built.get("eval_points"),
                               solver_info={"rmses": built.get("rmses")},
                               weights=weights, transform=conn.transform)

    def __iter__(self):
        t = self._sim._translation
        return iter(list(t.probes) + list(t.built) + list(t.connections))

    def __len__(self):
        t = self._sim._translation
        return len(t.probes) + len(t.built) + len(t.connections)


class Simulator:
    """A ``nengo.Network`` on nefsim's engine, used as ``nengo.Simulator`` is.

    ``backend`` is ``reference``, ``loihi`` or ``loihi_float`` (with ``chip``); ``report()``
    gives nefsim's run report (summary.json's content, with the loihi backend's cores, energy
    and map figures).
    """

    def __init__(self, network, dt=0.001, seed=None, model=None, progress_bar=None,
                 optimize=True, backend="reference", chip=""):
        if model is not None:
            raise Unsupported("Simulator", "a prebuilt nengo.builder.Model")
        self.network = network
        self.backend, self.chip = backend, chip
        self._dt = float(dt)
        if seed is None:  # as nengo.Simulator chooses its seed
            seed = network.seed + 1 if network.seed is not None else np.random.randint(2**31 - 1)
        self.seed = seed
        self.closed = False
        self.data = _Data(self)
        self._translation = None
        self.reset()

    def reset(self, seed=None):
        """Back to time 0, with the same ensembles and decoders. The translation is made
        again, with Nengo's build seeds kept, so that processes start afresh (their steps hold
        state) from the simulator's seed, or `seed`."""
        if self.closed:
            raise SimulatorClosed("Simulator closed.")
        if seed is not None:
            self.seed = seed
        kept = self._translation.seeds if self._translation else None
        self._translation = _Translation(self.network, self._dt, self.seed, kept)
        self._sim = nefsim.Simulator(self._translation.net, dt=self._dt, backend=self.backend,
                                     chip=self.chip)

    def _check_open(self):
        if self.closed:
            raise SimulatorClosed("Simulator closed.")

    @property
    def dt(self):
        return self._dt

    @property
    def n_steps(self):
        return self._sim.n_steps

    @property
    def time(self):
        return self.n_steps * self._dt

    def run(self, time_in_seconds, progress_bar=None):
        self._check_open()
        steps = int(np.round(float(time_in_seconds) / self._dt))
        if steps < 0:
            raise nengo.exceptions.ValidationError(
                f"Must be positive (got {time_in_seconds})", attr="time_in_seconds")
        self.run_steps(steps)

    def run_steps(self, steps, progress_bar=None):
        self._check_open()
        if steps > 0:
            self._sim.run_steps(int(steps))

    def step(self):
        self.run_steps(1)

    def trange(self, sample_every=None, dt=None):
        period = 1 if sample_every is None else sample_every / self._dt
        steps = np.arange(1, self.n_steps + 1)
        return self._dt * steps[steps % period < 1]

    def report(self):
        return self._sim.report()

    def close(self):
        """Ends the simulation; as with Nengo, its data and trange stay readable."""
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
