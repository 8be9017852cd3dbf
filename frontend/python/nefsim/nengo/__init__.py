"""nefsim.nengo: an unchanged ``nengo.Network`` on nefsim's C++ engine.

``nefsim.nengo.Simulator(network, dt=0.001, seed=None, backend="reference")`` is used as
``nengo.Simulator`` is (``run``, ``run_steps``, ``step``, ``trange``, ``data``, ``reset``,
``close``, a context manager). The design, as nengo-loihi's: the Nengo objects are translated
into a nefsim Network, object for object (translation.py), and nefsim builds and runs that.
What Nengo samples (seeds, eval points, encoders, gains and biases) is sampled by Nengo's own
functions from Nengo's own seeds, so an ensemble is the ensemble ``nengo.Simulator`` builds; the
decoders (activities, Gram matrix, solve) and every step run in C++. A Nengo feature the engine
lacks is refused with ``nefsim.nengo.Unsupported``, a ``nengo.exceptions.BuildError`` naming the
object and what it uses; params.py lists what is translated. The neurons start from the state
Nengo's builder draws (make_state, from the ensemble's seed + 1), so the spikes are
``nengo.Simulator``'s.

nefsim's own node models (plants and controllers) go into a nengo.Network as
``nengo.Node(nefsim.nengo.NodeModel("cart_pendulum", ...))`` and run natively. Processes whose
output repeats (WhiteSignal, PresentInput) are stepped through one period when the network is
built and replayed in C++; other processes as node outputs (WhiteNoise, Piecewise, ...) and as
an ensemble's noise are stepped by their own make_step, a Python call a step.
"""

from .errors import Unsupported  # noqa: F401  (the package's API)
from .node_model import NodeModel  # noqa: F401
from .simulator import Simulator  # noqa: F401
