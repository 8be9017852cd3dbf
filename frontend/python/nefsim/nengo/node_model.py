"""nefsim's node models (plants, controllers) inside a nengo.Network."""

import nefsim

import nengo


class NodeModel(nengo.Process):
    """A nefsim node model as a Nengo process, for a node's output::

        cart = nefsim.nengo.NodeModel("cart_pendulum", links=[{"mass": 1, "length": 2}])
        plant = nengo.Node(cart)  # size_in and size_out are the model's

    nefsim.nengo.Simulator runs it natively, in C++, as ``nefsim run`` does; any other
    simulator (nengo.Simulator) steps it through nefsim's binding, a Python call a step, from
    its initial state at each build or reset. A model without direct feedthrough (a plant)
    outputs its state at the step's start and advances with the step's input, as in nefsim;
    a nengo.Simulator probe of it then reads that output, one step behind nefsim's probe
    (which records the state after the advance).
    """

    def __init__(self, type, nodes=None, **params):
        # `nodes`: other NodeModels this one refers to by name (an LQR controller's plant).
        known = {name: n.model for name, n in (nodes or {}).items()}
        self.model = nefsim.NodeModel(type, nodes=known, **params)
        super().__init__(default_size_in=self.model.size_in,
                         default_size_out=self.model.size_out)

    def make_step(self, shape_in, shape_out, dt, rng, state):
        step = self.model.stepper()
        if shape_in[0]:
            return lambda t, x: step(t, x)
        return lambda t: step(t)

    def lqr(self, Q, R, **params):
        """The LQR transform -K (u = -K x) designed on this plant's linearisation, as the
        model file's ``transform: {lqr: {plant, Q, R}}``: a matrix for nengo.Connection."""
        design = nefsim.lqr("plant", Q=Q, R=R, **params)
        return nefsim.design(design, nodes={"plant": self.model})["matrix"]

    # Each model is its own object: Nengo's frozen-object equality compares parameters only,
    # which would make two different plants equal.
    __eq__ = object.__eq__
    __hash__ = object.__hash__

    def __repr__(self):
        return f"NodeModel({self.model!r})"
