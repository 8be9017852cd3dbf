"""nefsim.nengo.Simulator: used as nengo.Simulator is, its behaviour Nengo's (run-time checks,
warnings, progress bars, closing), the work nefsim's."""

import warnings

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import numpy as np

from nengo.exceptions import ReadonlyError, SimulatorClosed, ValidationError
from nengo.utils.progress import Progress, ProgressTracker

from .data import SimulationData
from .errors import Unsupported, as_nengo_errors
from .translation import Translation

# Steps run between progress-bar updates: a call into the engine each, so that a bar moves
# on a long run while its cost stays far below the steps'.
_PROGRESS_CHUNK = 1000


class Simulator:
    """A ``nengo.Network`` on nefsim's engine, used as ``nengo.Simulator`` is.

    ``backend`` is ``reference``, ``loihi`` or ``loihi_float`` (with ``chip``); ``report()``
    gives nefsim's run report (summary.json's content, with the loihi backend's cores, energy
    and map figures).
    """

    def __init__(self, network, dt=0.001, seed=None, model=None, progress_bar=True,
                 optimize=True, backend="reference", chip=""):
        self.closed = True  # until built, as Nengo's: a failed build leaves nothing open
        if model is not None:
            raise Unsupported("Simulator", "a prebuilt nengo.builder.Model")
        self.network = network
        self.progress_bar = progress_bar
        self.backend, self.chip = backend, chip
        self._dt = float(dt)
        if seed is None:  # as nengo.Simulator chooses its seed
            seed = network.seed + 1 if network.seed is not None else np.random.randint(2**31 - 1)
        self.seed = seed
        self.data = SimulationData(self)
        self._translation = None
        with ProgressTracker(progress_bar, Progress("Building", "Build")):
            self._build()
        self.closed = False

    def _build(self):
        """Translates the network again, with Nengo's build seeds kept (an unseeded network's
        are drawn once), and builds it; processes start afresh from the simulator's seed."""
        kept = self._translation.seeds if self._translation else None
        with as_nengo_errors():
            self._translation = Translation(self.network, self._dt, self.seed, kept,
                                            initial_state=self.backend == "reference")
            self._sim = nefsim.Simulator(self._translation.net, dt=self._dt,
                                         backend=self.backend, chip=self.chip)

    def reset(self, seed=None):
        """Back to time 0, with the same ensembles and decoders; `seed` reseeds the processes."""
        if self.closed:
            raise SimulatorClosed("Cannot reset closed Simulator.")
        if seed is not None:
            self.seed = seed
        self._build()

    @property
    def dt(self):
        return self._dt

    @dt.setter
    def dt(self, _):
        raise ReadonlyError(attr="dt", obj=self)

    @property
    def n_steps(self):
        return self._sim.n_steps

    @property
    def time(self):
        return self.n_steps * self._dt

    def run(self, time_in_seconds, progress_bar=None):
        if time_in_seconds < 0:
            raise ValidationError(f"Must be positive (got {time_in_seconds:g})",
                                  attr="time_in_seconds")
        steps = int(np.round(float(time_in_seconds) / self._dt))
        if steps == 0:
            warnings.warn(f"{time_in_seconds} results in running for 0 timesteps. Simulator "
                          f"still at time {self.time}.")
        else:
            self.run_steps(steps, progress_bar=progress_bar)

    def run_steps(self, steps, progress_bar=None):
        if self.closed:
            raise SimulatorClosed("Simulator cannot run because it is closed.")
        if progress_bar is None:
            progress_bar = self.progress_bar
        steps = int(steps)
        with ProgressTracker(progress_bar, Progress("Simulating", "Simulation", steps)) as pt:
            done = 0
            while done < steps:
                n = min(_PROGRESS_CHUNK, steps - done)
                with as_nengo_errors():
                    self._sim.run_steps(n)
                pt.total_progress.step(n)
                done += n

    def step(self):
        self.run_steps(1, progress_bar=False)

    def trange(self, dt=None, sample_every=None):
        if dt is not None:
            if sample_every is not None:
                raise ValidationError("Cannot specify both `dt` and `sample_every`. "
                                      "Use `sample_every` only.", attr="dt", obj=self)
            warnings.warn("`dt` is deprecated. Use `sample_every` instead.", DeprecationWarning)
            sample_every = dt
        period = 1 if sample_every is None else sample_every / self._dt
        steps = np.arange(1, self.n_steps + 1)
        return self._dt * steps[steps % period < 1]

    def report(self):
        return self._sim.report()

    def close(self):
        """Ends the simulation; as with Nengo, its data and trange stay readable."""
        self.closed = True

    def __enter__(self):
        if self.closed:
            raise SimulatorClosed("Cannot re-open after simulator is closed")
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        if not getattr(self, "closed", True):
            warnings.warn(f"Simulator with network={self.network} was deallocated while open. "
                          "Please close simulators manually to ensure resources are properly "
                          "freed.", ResourceWarning)
