"""``sim.data``: probes' arrays, and ensembles' and connections' built parameters, as Nengo's."""

import collections

import numpy as np

import nengo
from nengo.builder.connection import BuiltConnection

from . import params


class SimulationData(collections.abc.Mapping):
    def __init__(self, sim):
        self._sim = sim

    def __getitem__(self, key):
        t = self._sim._translation
        if key in t.probes:
            return self._probe(key)
        if key in t.built:
            return t.built[key]
        if key in t.connections:
            return self._connection(key)
        raise KeyError(key)

    def _probe(self, probe):
        t = self._sim._translation
        if probe in t.constants:
            value = t.constants[probe]
            if isinstance(value, nengo.Connection):  # its weights, fixed at build
                value = self._connection(value).weights
            return self._repeated(value, probe)
        x = self._sim._sim.data[t.probes[probe]]
        period = t.subsampled.get(probe)
        if period is not None:  # Nengo's sampling rule for a period of no whole step count
            steps = np.arange(1, len(x) + 1)
            x = x[steps % period < 1]
        if probe in t.reshaped:
            shape, left = t.reshaped[probe]
            x = x.reshape((len(x),) + shape)
            if left is not None:
                x = left @ x
        return x

    def _repeated(self, value, probe):
        """The samples of an unchanging value: one per step that Nengo's rule samples."""
        period = 1 if probe.sample_every is None else probe.sample_every / self._sim.dt
        steps = np.arange(1, self._sim.n_steps + 1)
        n = np.count_nonzero(steps % period < 1)
        return np.broadcast_to(value, (n,) + np.shape(value))

    def _connection(self, conn):
        """As Nengo's: a decoded connection's weights are its transform times its decoders,
        or for a full-weight solver the post's scaled encoders times those (neurons to
        neurons); other connections' are the transform."""
        t = self._sim._translation
        name, transform = t.connections[conn]
        built = self._sim._sim.connection(name)
        if "decoders" in built:
            if conn.solver.weights:
                weights = built["weights"]  # n_post x n_pre, as nefsim solved them
                if conn.learning_rule_type is not None:  # learned as decoders
                    encoders = t.built[conn.post_obj].scaled_encoders
                    weights = encoders[:, conn.post_slice] @ weights
            else:  # the transform times the decoders, before a neuron post's gains
                weights = params.as_matrix(transform, conn.size_out, conn.size_mid) @ \
                    built["decoders"]
        else:
            weights = transform
        return BuiltConnection(eval_points=built.get("eval_points"),
                               solver_info={"rmses": built.get("rmses")},
                               weights=weights, transform=conn.transform)

    def __iter__(self):
        t = self._sim._translation
        return iter(list(t.probes) + list(t.built) + list(t.connections))

    def __len__(self):
        t = self._sim._translation
        return len(t.probes) + len(t.built) + len(t.connections)
