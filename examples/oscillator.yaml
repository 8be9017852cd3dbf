# A limit-cycle oscillator: a 2-D ensemble whose recurrent connection computes a nonlinear
# function written as an expression (docs/model-files.md, Functions). The dynamics are the Hopf
# normal form
#   dx/dt = f(x) = w J x + lam (1 - |x|^2) x,   J = [[0, -1], [1, 0]],
# which circles the unit circle at angular frequency w from any start but the origin. By the
# NEF's principle 3, a recurrent connection through a lowpass synapse tau computes dx/dt = f(x)
# when it decodes g(x) = x + tau f(x), and an input u enters as dx/dt += u through a transform of
# tau. Here w = 2 pi rad/s (1 Hz), lam = 5 /s and tau = 0.1 s; a 0.1 s kick starts it. The test
# checks the frequency (1 Hz) and the amplitude (1) against that theory.
seed: 1
dt: 0.001
duration: 5.0
nodes:
  - {name: kick, output: {step: {time: 0.1, before: 5, after: 0}}}
ensembles:
  - {name: osc, n_neurons: 400, dimensions: 2, radius: 1.3}
connections:
  - {pre: kick, post: "osc[0]", transform: 0.1, synapse: 0.1}
  - pre: osc
    post: osc
    synapse: 0.1
    function:
      expr: "x[0] + 0.1 * (-2 * pi * x[1] + 5 * (1 - x[0]^2 - x[1]^2) * x[0]),
             x[1] + 0.1 * (2 * pi * x[0] + 5 * (1 - x[0]^2 - x[1]^2) * x[1])"
probes:
  - {name: osc, target: osc, synapse: 0.01}
