"""Properties of random torsional networks (hypothesis).

Random networks: one or more sub-systems (then ``allow_disconnected=True``), each a
random tree of couplings and gear meshes with extra (branch/loop) couplings and some
couplings to ground. For every such network:

* J, K, C are symmetric, K and C positive semi-definite, J positive definite;
* the rigid-body modes found by ``modal_analysis`` are the free sub-systems;
* grounding a DOF interlaces the undamped frequencies (Cauchy / Courant-Fischer);
* batched assembly and modal analysis equal the per-variant results.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dctvib.linear import modal_analysis, undamped_modes
from dctvib.linear.modal import RIGID
from dctvib.model import TorsionalNetwork, assemble

SETTINGS = settings(max_examples=40, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


@dataclass(frozen=True)
class Spec:
    """A random network, described so that it can be rebuilt with other values."""

    inertias: tuple[tuple[str, float], ...]
    gears: tuple[tuple[str, str, str, float], ...]          # name, node, reference, ratio
    couplings: tuple[tuple[str, str, str | None, float, float], ...]  # name, a, b, k, c
    n_free: int                                              # free sub-systems
    disconnected: bool

    def network(self, inertia=None, stiffness=None, ratio=None) -> TorsionalNetwork:
        """Build it; the optional dicts replace values by name (e.g. with arrays)."""
        inertia, stiffness, ratio = inertia or {}, stiffness or {}, ratio or {}
        net = TorsionalNetwork(name="random", allow_disconnected=self.disconnected)
        for name, j in self.inertias:
            net = net.add_inertia(name, inertia.get(name, j))
        for name, node, ref, r in self.gears:
            net = net.gear(name, node, ref, ratio.get(name, r))
        for name, a, b, k, c in self.couplings:
            net = net.couple(name, a, b, stiffness.get(name, k), c)
        return net

    @property
    def geared_nodes(self) -> set[str]:
        return {g[1] for g in self.gears} | {g[2] for g in self.gears}


log_uniform = st.floats(-1.0, 1.0).map(lambda x: float(10.0**x))
# light to heavy damping: some modes come out overdamped
damping = st.one_of(st.just(0.0), st.floats(0.0, 5.0), st.floats(5.0, 60.0))


@st.composite
def specs(draw, max_components: int = 3, max_nodes: int = 5) -> Spec:
    n_comp = draw(st.sampled_from([1, 1, *range(2, max_components + 1)]))
    inertias, gears, couplings = [], [], []
    n_free = 0
    counter = [0]

    def new_name(prefix):
        counter[0] += 1
        return f"{prefix}{counter[0]}"

    for comp in range(n_comp):
        size = draw(st.integers(1 if n_comp > 1 else 2, max_nodes))
        nodes: list[str] = []
        gain: dict[str, float] = {}  # angle of each node in the rigid-body motion
        for _ in range(size):
            name = f"c{comp}n{len(nodes)}"
            inertias.append((name, draw(log_uniform)))
            if nodes:
                parent = draw(st.sampled_from(nodes))
                if draw(st.booleans()):  # a gear mesh: the new node follows the parent
                    r = draw(st.floats(0.4, 2.5)) * draw(st.sampled_from([1.0, -1.0]))
                    gears.append((new_name("g"), name, parent, r))
                    gain[name] = gain[parent] * r
                else:
                    couplings.append((new_name("k"), parent, name,
                                      draw(st.floats(100.0, 1e4)), draw(damping)))
                    gain[name] = gain[parent]
            else:
                gain[name] = 1.0
            nodes.append(name)
        grounded = draw(st.booleans()) or size == 1
        if grounded:
            for node in draw(st.lists(st.sampled_from(nodes), min_size=1, max_size=2,
                                      unique=True)):
                couplings.append((new_name("kg"), node, None, draw(st.floats(100.0, 1e4)),
                                  draw(damping)))
        else:
            n_free += 1
        # extra couplings make branches and loops; in a free sub-system only between
        # nodes that turn together in its rigid-body motion (else the loop locks it):
        # exactly together, since a coupling across gains 1 and 0.99999 does lock it
        for _ in range(draw(st.integers(0, 2))):
            a, b = draw(st.lists(st.sampled_from(nodes), min_size=2, max_size=2, unique=True)
                        ) if size > 1 else (None, None)
            if a is None or (not grounded and gain[a] != gain[b]):
                continue
            couplings.append((new_name("kx"), a, b, draw(st.floats(100.0, 1e4)),
                              draw(damping)))
    return Spec(tuple(inertias), tuple(gears), tuple(couplings), n_free, n_comp > 1)


def is_psd(M, rtol=1e-10):
    w = np.linalg.eigvalsh(M)
    return bool(np.all(w >= -rtol * max(1.0, np.max(np.abs(w)))))


@SETTINGS
@given(specs())
def test_matrices_symmetric_and_definite(spec):
    s = assemble(spec.network())
    for M in (s.J, s.K, s.C):
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12 * np.max(np.abs(M)) + 1e-300)
    assert is_psd(s.K) and is_psd(s.C)
    np.linalg.cholesky(s.J)  # J positive definite, else LinAlgError
    assert np.all(np.linalg.eigvalsh(s.J) > 0)
    # J = T^T diag(j) T: the kinetic energy of any motion is the sum over the nodes
    q = np.linspace(-1.0, 2.0, s.n)
    j = np.array([v for _, v in spec.inertias])
    np.testing.assert_allclose(q @ s.J @ q, np.sum(j * (s.T @ q) ** 2), rtol=1e-12)
    # K annihilates the rigid-body motions exactly as often as there are free sub-systems
    assert s.n_rigid == spec.n_free
    w = np.linalg.eigvalsh(np.linalg.solve(np.linalg.cholesky(s.J), s.K) @
                           np.linalg.inv(np.linalg.cholesky(s.J)).T)
    assert int(np.sum(np.abs(w) <= 1e-9 * np.max(np.abs(w)))) == spec.n_free


@SETTINGS
@given(specs())
def test_rigid_body_modes_are_the_free_subsystems(spec):
    s = assemble(spec.network())
    res = modal_analysis(s)
    assert int(np.sum(res.kind == RIGID)) == spec.n_free
    rigid = res.kind == RIGID
    assert np.all(res.frequency_hz[rigid] == 0.0)
    assert np.all(res.undamped_frequency_hz[~rigid] > 0.0)
    # passive system: no negative damping, no NaN; modes sorted by undamped frequency
    assert np.all(np.isfinite(res.damping_ratio)) and np.all(res.damping_ratio >= -1e-9)
    assert np.all(np.diff(res.undamped_frequency_hz) >= -1e-9 * res.undamped_frequency_hz[-1])
    np.testing.assert_allclose(np.max(np.abs(res.shape), axis=0), 1.0, rtol=1e-12)
    und = undamped_modes(s)
    assert int(np.sum(und.frequency_hz == 0.0)) == spec.n_free


@SETTINGS
@given(specs(), st.data())
def test_grounding_interlaces_undamped_frequencies(spec, data):
    candidates = [n for n, _ in spec.inertias if n not in spec.geared_nodes]
    if len(spec.inertias) < 2 or not candidates:
        return
    node = data.draw(st.sampled_from(candidates))
    net = spec.network()
    free = undamped_modes(assemble(net)).frequency_hz
    grd_sys = assemble(net.grounded(node))
    grd = undamped_modes(grd_sys).frequency_hz
    assert len(grd) == len(free) - 1
    assert node not in grd_sys.dofs
    tol = 1e-7 * free[-1]
    assert np.all(free[:-1] <= grd * (1 + 1e-9) + tol), (free, grd)
    assert np.all(grd <= free[1:] * (1 + 1e-9) + tol), (free, grd)


@SETTINGS
@given(specs(max_components=2, max_nodes=4), st.integers(2, 4), st.data())
def test_batched_equals_per_variant(spec, m, data):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    # axis 0: the first inertia (and the first gear ratio); axis 1: the last inertia
    # (and the first coupling's stiffness); together a (m, 3) batch
    (j0, v0), (j1, v1) = spec.inertias[0], spec.inertias[-1]
    j_map = {j0: v0 * 10 ** rng.uniform(-0.5, 0.5, size=(m, 1)),
             j1: v1 * 10 ** rng.uniform(-0.5, 0.5, size=(1, 3))}
    k_map = {c[0]: c[3] * 10 ** rng.uniform(-0.5, 0.5, size=(1, 3)) for c in spec.couplings[:1]}
    r_map = {g[0]: g[3] * rng.uniform(0.5, 1.5, size=(m, 1)) for g in spec.gears[:1]}
    batch = assemble(spec.network(j_map, k_map, r_map))
    assert batch.batch_shape == (m, 3)
    res = modal_analysis(batch)
    und = undamped_modes(batch)
    assert res.frequency_hz.shape == (m, 3, batch.n)
    for a in range(m):
        for b in range(3):
            def pick(mapping, a=a, b=b):
                return {key: float(np.broadcast_to(v, (m, 3))[a, b])
                        for key, v in mapping.items()}

            one = assemble(spec.network(pick(j_map), pick(k_map), pick(r_map)))
            for attr in ("J", "K", "C", "B", "T", "D"):
                np.testing.assert_allclose(getattr(batch, attr)[a, b], getattr(one, attr),
                                           rtol=1e-13, atol=1e-13)
                np.testing.assert_allclose(getattr(batch.variant((a, b)), attr),
                                           getattr(one, attr), rtol=1e-13, atol=1e-13)
            r1 = modal_analysis(one)
            scale = r1.undamped_frequency_hz[-1]
            np.testing.assert_array_equal(res.kind[a, b], r1.kind)
            np.testing.assert_allclose(res.frequency_hz[a, b], r1.frequency_hz,
                                       rtol=1e-9, atol=1e-9 * scale)
            np.testing.assert_allclose(res.undamped_frequency_hz[a, b],
                                       r1.undamped_frequency_hz, rtol=1e-9, atol=1e-9 * scale)
            np.testing.assert_allclose(res.damping_ratio[a, b], r1.damping_ratio,
                                       rtol=1e-7, atol=1e-9)
            np.testing.assert_allclose(und.frequency_hz[a, b],
                                       undamped_modes(one).frequency_hz,
                                       rtol=1e-9, atol=1e-9 * scale)
            # shapes are unique only for well separated, non-rigid modes
            f = r1.undamped_frequency_hz
            for mode in range(batch.n):
                gap = np.min(np.abs(np.delete(f, mode) - f[mode])) if batch.n > 1 else scale
                if r1.kind[mode] == RIGID or gap < 1e-3 * scale:
                    continue
                np.testing.assert_allclose(np.abs(res.shape[a, b][:, mode]),
                                           np.abs(r1.shape[:, mode]), rtol=1e-6, atol=1e-8)
            v = res.variant((a, b))
            np.testing.assert_array_equal(v.frequency_hz, res.frequency_hz[a, b])
