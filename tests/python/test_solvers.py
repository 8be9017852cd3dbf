"""The decoder solvers beyond LstsqL2 (LstsqL2nz, LstsqDrop, Nnls, NnlsL2, NnlsL2nz), explicit
decoders (Nengo's NoSolver) and full-weight connections. LstsqL2nz and LstsqDrop are checked
against Nengo's own solvers on the same activities (they need only NumPy); the NNLS solvers,
whose Nengo versions need SciPy, against the KKT conditions and a brute force over active sets."""

import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import itertools

import numpy as np
import pytest


def lif_rates(x, gain, bias, tau_rc=0.02, tau_ref=0.002):
    """Nengo's LIF rates of currents gain * x + bias (x: eval points projected on encoders)."""
    j = gain * x + bias - 1
    out = np.zeros_like(j)
    on = j > 0
    out[on] = 1 / (tau_ref + tau_rc * np.log1p(1 / j[on]))
    return out


def activities(n=60, d=1, m=500, seed=0):
    """A as nefsim builds it for an ensemble: the ensemble's own gains, biases, encoders and
    eval points, from the simulator's report."""
    net = nefsim.Network(seed=seed)
    net.ensemble("a", n, d)
    with nefsim.Simulator(net) as sim:
        e = sim.ensemble("a")
    x = e["eval_points"][:m] @ e["encoders"].T
    return lif_rates(x, e["gain"], e["bias"]), e["eval_points"][:m]


def kkt_violation(A, y, x):
    g = A.T @ (A @ x - y)
    scale = max(np.abs(A.T @ y).max(), 1e-300)
    worst = max(0.0, -x.min())
    worst = max(worst, np.maximum(-g, 0).max() / scale)
    if (x > 0).any():
        worst = max(worst, np.abs(g[x > 0]).max() / scale)
    return worst


def brute_force_nnls(M, b):
    """argmin |M x - b| over x >= 0, trying every active set (M of full column rank)."""
    n = M.shape[1]
    best, best_f = np.zeros(n), 0.5 * b @ b
    for k in range(1, n + 1):
        for s in itertools.combinations(range(n), k):
            z = np.linalg.lstsq(M[:, s], b, rcond=None)[0]
            if (z <= 0).any():
                continue
            x = np.zeros(n)
            x[list(s)] = z
            f = 0.5 * np.sum((M @ x - b) ** 2)
            if f < best_f:
                best, best_f = x, f
    return best


def test_solver_objects():
    assert nefsim.solvers() == ["lstsq_l2", "lstsq", "lstsq_l2nz", "lstsq_drop", "nnls",
                                "nnls_l2", "nnls_l2nz"]
    assert repr(nefsim.LstsqL2nz(reg=0.05)) == "lstsq_l2nz(reg=0.05)"
    assert repr(nefsim.Nnls()) == "nnls()"
    assert repr(nefsim.NnlsL2()) == "nnls_l2(reg=0.1)"
    assert repr(nefsim.NnlsL2nz(reg=0.2)) == "nnls_l2nz(reg=0.2)"
    assert repr(nefsim.LstsqDrop()) == "lstsq_drop(drop=0.25, reg1=0.001, reg2=0.1)"
    assert repr(nefsim.LstsqDrop(0.5, solver2=nefsim.Nnls())) == \
        "lstsq_drop(drop=0.5, solver1=lstsq_l2(reg=0.001), solver2=nnls())"
    assert nefsim.LstsqDrop(drop=0.3).params == {"drop": 0.3, "reg1": 0.001, "reg2": 0.1}
    assert nefsim.LstsqL2().compositional and nefsim.LstsqL2nz().compositional
    assert not nefsim.Nnls().compositional and not nefsim.LstsqDrop().compositional
    with pytest.raises(nefsim.ValidationError, match="drop"):
        nefsim.LstsqDrop(drop=2)
    with pytest.raises(nefsim.ValidationError, match="reg"):
        nefsim.NnlsL2(reg=-1)


def test_solve_takes_vectors_and_matrices():
    A, x = activities()
    X, info = nefsim.LstsqL2().solve(A, x[:, 0])
    assert X.shape == (60,)
    assert info["rmses"].shape == (1,) and info["rmses"][0] < 0.02
    X2, _ = nefsim.LstsqL2().solve(A, x)
    assert X2.shape == (60, 1)
    np.testing.assert_array_equal(X2[:, 0], X)


def test_nnls_kkt_and_brute_force():
    A, x = activities(n=40)
    Y = np.column_stack([x[:, 0] + 1, x[:, 0] ** 2])
    X, info = nefsim.Nnls().solve(A, Y)
    assert info["method"] == "lawson-hanson"
    assert (X >= 0).all()
    for c in range(2):
        assert kkt_violation(A, Y[:, c], X[:, c]) < 1e-8
    rng = np.random.RandomState(1)
    for n in range(1, 7):
        M, b = rng.uniform(-1, 1, (n + 4, n)), rng.uniform(-1, 1, n + 4)
        got, _ = nefsim.Nnls().solve(M, b)
        np.testing.assert_allclose(got, brute_force_nnls(M, b), atol=1e-10)


@pytest.mark.parametrize("nz", [False, True])
def test_nnls_l2_is_nengos_formulation(nz):
    A, x = activities(n=30)
    Y = np.column_stack([x[:, 0], 0.5 - x[:, 0]])
    m, reg = A.shape[0], 0.1
    # Nengo's NnlsL2._solve and NnlsL2nz.__call__, written out (scipy.optimize.nnls aside).
    sigma = reg * A.max() * np.ones(A.shape[1])
    if nz:
        sigma = reg * A.max() * np.sqrt((A > 0).mean(axis=0))
        sigma[sigma == 0] = 1
    GA = A.T @ A
    np.fill_diagonal(GA, GA.diagonal() + m * sigma ** 2)
    GY = A.T @ np.maximum(Y, 0)
    solver = nefsim.NnlsL2nz(reg) if nz else nefsim.NnlsL2(reg)
    X, info = solver.solve(A, Y)
    assert (X >= 0).all()
    for c in range(2):
        assert kkt_violation(GA, GY[:, c], X[:, c]) < 1e-9
    np.testing.assert_allclose(info["rmses"], np.sqrt(np.mean((A @ X - Y) ** 2, axis=0)),
                               rtol=1e-9)


@pytest.fixture
def nengo():
    return pytest.importorskip("nengo")


@pytest.mark.parametrize("reg", [0.1, 0.01])
def test_lstsq_l2nz_is_nengos(nengo, reg):
    A, x = activities(n=80, m=600)
    A[:, 5] = 0  # a neuron never active
    Y = np.column_stack([x[:, 0], x[:, 0] ** 3])
    theirs, their_info = nengo.solvers.LstsqL2nz(reg=reg)(A, Y)
    ours, our_info = nefsim.LstsqL2nz(reg=reg).solve(A, Y)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * np.abs(theirs).max())
    np.testing.assert_allclose(our_info["rmses"], their_info["rmses"], rtol=1e-7)


@pytest.mark.parametrize("drop", [0.25, 0.5, 0.1])
def test_lstsq_drop_is_nengos(nengo, drop):
    A, x = activities(n=70, m=600)
    Y = np.column_stack([x[:, 0], x[:, 0] ** 2])
    theirs, their_info = nengo.solvers.LstsqDrop(drop=drop)(A, Y)
    ours, our_info = nefsim.LstsqDrop(drop=drop).solve(A, Y)
    np.testing.assert_array_equal(ours == 0, theirs == 0)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * np.abs(theirs).max())
    np.testing.assert_allclose(our_info["rmses"], their_info["rmses"], rtol=1e-7)
    # Other solvers inside, as Nengo allows.
    s1, s2 = nengo.solvers.LstsqL2nz(reg=0.01), nengo.solvers.Lstsq()
    theirs, _ = nengo.solvers.LstsqDrop(drop=drop, solver1=s1, solver2=s2)(A, Y)
    ours, _ = nefsim.LstsqDrop(drop, nefsim.LstsqL2nz(reg=0.01), nefsim.Lstsq()).solve(A, Y)
    np.testing.assert_array_equal(ours == 0, theirs == 0)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-8 * np.abs(theirs).max())


@pytest.mark.parametrize("rcond", [0.01, 1e-4])
def test_lstsq_is_nengos(nengo, rcond):
    """numpy.linalg.lstsq's cut-off on singular values, which matters on LIF activities."""
    A, x = activities(n=70, m=600)
    Y = np.column_stack([x[:, 0], x[:, 0] ** 2])
    theirs, their_info = nengo.solvers.Lstsq(rcond=rcond)(A, Y)
    ours, our_info = nefsim.Lstsq(rcond=rcond).solve(A, Y)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-8 * np.abs(theirs).max())
    np.testing.assert_allclose(our_info["rmses"], their_info["rmses"], rtol=1e-7)


def test_connection_decoders_are_nengos_solvers_on_the_built_activities(nengo):
    """End to end: a connection's decoders with the new solvers are what Nengo's solvers give
    on the activities of the ensemble nefsim built."""
    net = nefsim.Network(seed=4)
    a = net.ensemble("a", 50, 1)
    b = net.ensemble("b", 40, 1)
    net.connect(a, b, name="nz", solver=nefsim.LstsqL2nz())
    net.connect(a, b, name="drop", solver=nefsim.LstsqDrop(), function="square")
    with nefsim.Simulator(net) as sim:
        e = sim.ensemble("a")
        A = lif_rates(e["eval_points"] @ e["encoders"].T, e["gain"], e["bias"])
        x = e["eval_points"]
        for name, solver, y in [("nz", nengo.solvers.LstsqL2nz(), x),
                                ("drop", nengo.solvers.LstsqDrop(), x ** 2)]:
            theirs, _ = solver(A, y)
            ours = sim.connection(name)["decoders"]
            assert ours.shape == (1, 50)
            np.testing.assert_allclose(ours.T, theirs, rtol=0, atol=1e-8 * np.abs(theirs).max())


def channel(**kw):
    net = nefsim.Network(seed=5)
    stim = net.node("stim", output=lambda t: [np.sin(2 * np.pi * t)])
    a = net.ensemble("a", 60, 1)
    b = net.ensemble("b", 50, 1)
    net.connect(stim, a)
    net.connect(a, b, name="ab", **kw)
    net.probe("b", b, synapse=0.02)
    return net


def test_explicit_decoders_replace_the_solve():
    with nefsim.Simulator(channel()) as sim:
        solved = sim.connection("ab")["decoders"]
        sim.run(0.3)
        reference = sim.data["b"]
    with nefsim.Simulator(channel(decoders=solved.T)) as sim:
        built = sim.connection("ab")
        np.testing.assert_array_equal(built["decoders"], solved)
        assert "eval_points" not in built and built["rmses"].size == 0
        sim.run(0.3)
        np.testing.assert_array_equal(sim.data["b"], reference)


def test_explicit_decoders_are_checked():
    net = channel(decoders=np.zeros((60, 2)))
    with pytest.raises(nefsim.ValidationError,
                       match=r"connection 'ab'\.decoders: expected 60x1 .* got 60x2"):
        nefsim.Simulator(net)
    with pytest.raises(nefsim.ValidationError, match=r"'ab'\.decoders: must be finite"):
        channel(decoders=np.full((60, 1), np.nan))
    with pytest.raises(nefsim.ValidationError, match=r"decoders: expected a 2-D array"):
        channel(decoders=np.zeros(60))
    with pytest.raises(nefsim.ValidationError, match=r"give solver or decoders"):
        channel(decoders=np.zeros((60, 1)), solver=nefsim.LstsqL2())
    net = nefsim.Network()
    s = net.node("s", output=[0.0])
    b = net.ensemble("b", 5, 1)
    net.connect(s, b, name="sb", decoders=np.zeros((1, 1)))
    with pytest.raises(nefsim.ValidationError, match=r"'sb'\.decoders: only a decoded"):
        nefsim.Simulator(net)


def test_full_weights_of_a_compositional_solver():
    with nefsim.Simulator(channel()) as sim:
        decoded = sim.connection("ab")
        sim.run(0.3)
        reference = sim.data["b"]
    with nefsim.Simulator(channel(weights=True)) as sim:
        built = sim.connection("ab")
        enc = sim.ensemble("b")["scaled_encoders"]
        np.testing.assert_array_equal(built["decoders"], decoded["decoders"])
        assert built["weights"].shape == (50, 60)
        np.testing.assert_allclose(built["weights"], enc @ decoded["decoders"], rtol=1e-12,
                                   atol=1e-12 * np.abs(built["weights"]).max())
        sim.run(0.3)
        # The same currents but for rounding: the same spikes almost everywhere.
        assert np.sqrt(np.mean((sim.data["b"] - reference) ** 2)) < 0.02
    # Explicit decoders with full weights: encoders x transform x decoders.
    D = decoded["decoders"].T
    with nefsim.Simulator(channel(decoders=D, weights=True, transform=-0.5)) as sim:
        enc = sim.ensemble("b")["scaled_encoders"]
        np.testing.assert_allclose(sim.connection("ab")["weights"], enc @ (-0.5 * D.T),
                                   rtol=1e-12, atol=1e-15)


def test_full_weights_of_nnls_are_solved_per_post_neuron():
    """Nengo's non-compositional weights: targets are the post neurons' input currents,
    Y transform^T E_post^T, one NNLS per post neuron."""
    net = channel(solver=nefsim.Nnls(), weights=True, transform=0.8)
    with nefsim.Simulator(net) as sim:
        a, b = sim.ensemble("a"), sim.ensemble("b")
        built = sim.connection("ab")
        W = built["weights"]
        assert W.shape == (50, 60) and (W >= 0).all()
        np.testing.assert_array_equal(built["decoders"], W)
        A = lif_rates(a["eval_points"] @ a["encoders"].T, a["gain"], a["bias"])
        targets = (a["eval_points"] * 0.8) @ b["scaled_encoders"].T  # m x 50
        for j in range(50):
            assert kkt_violation(A, targets[:, j], W[j]) < 1e-7, j
        sim.run(0.1)


def test_full_weights_are_checked():
    net = nefsim.Network()
    a = net.ensemble("a", 5, 1)
    net.connect(a, a.neurons, name="an", weights=True, transform=np.ones((5, 1)))
    with pytest.raises(nefsim.ValidationError, match=r"'an'\.weights: full weights need"):
        nefsim.Simulator(net)
    with pytest.raises(nefsim.ValidationError, match=r"weights: expected True or False"):
        net.connect(a, a, weights=1)
