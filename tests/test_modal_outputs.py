"""Output forms of the modal results: xarray, DataFrame, variants of a batch."""

from __future__ import annotations

import numpy as np

from dctvib import modal_analysis, powertrain, undamped_modes


def test_undamped_to_xarray_is_mass_normalised():
    system = powertrain("dual").system
    ds = undamped_modes(system).to_xarray()
    assert list(ds.element.values) == ["1", "2", "3B", "4", "5B", "6"]
    phi = ds.shape.values
    np.testing.assert_allclose(phi.T @ system.J @ phi, np.eye(6), atol=1e-10)
    assert ds.frequency_hz.values[0] == 0.0  # the rigid-body mode, exactly


def test_damped_xarray_and_dataframe_carry_batch_coordinates():
    ratios = np.array([3.9, 1.0, 0.69])
    res = modal_analysis(powertrain("single", vehicle="grounded",
                                    overrides={"i1": ratios}).system)
    df = res.to_dataframe()
    assert list(df.columns[:3]) == ["variant", "i1", "mode"]
    assert len(df) == 3 * 5
    np.testing.assert_array_equal(df.i1.to_numpy().reshape(3, 5)[:, 0], ratios)
    ds = res.to_xarray()
    np.testing.assert_array_equal(ds.i1.values, ratios)
    one = res.variant(1)
    single = modal_analysis(powertrain("single", vehicle="grounded").system)
    # one variant of a batch against the system alone: a last-bit difference of an
    # assembled entry moves the 2 Hz mode by up to 2.5e-12 relative (eigenvalue round-off
    # scales with the 557 Hz one)
    np.testing.assert_allclose(one.frequency_hz, single.frequency_hz, rtol=1e-10)


def test_two_rigid_modes_have_two_independent_shapes():
    """Two separate pairs (a-b, c-d) float freely: two rigid modes whose shapes must span
    the null space of K, the pair-wise rigid motions (1, 1, 0, 0) and (0, 0, 1, 1) (a bug
    gave both rigid modes the same shape)."""
    import numpy as np

    from dctvib.linear.modal import RIGID, modal_analysis
    from dctvib.model import TorsionalNetwork, assemble

    net = TorsionalNetwork(name="two pairs", allow_disconnected=True)
    for name, j in (("a", 1.0), ("b", 2.0), ("c", 3.0), ("d", 0.5)):
        net = net.add_inertia(name, j)
    net = net.couple("ab", "a", "b", 1000.0, 1.0).couple("cd", "c", "d", 600.0, 2.0)
    s = assemble(net)
    m = modal_analysis(s)
    shapes = m.shape[:, m.kind == RIGID]
    assert shapes.shape == (4, 2)
    assert np.linalg.matrix_rank(shapes, tol=1e-9) == 2
    assert np.allclose(np.asarray(s.K) @ shapes, 0.0, atol=1e-9)
    null = np.array([[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0]]).T
    proj = null @ np.linalg.lstsq(null, shapes, rcond=None)[0]  # in span(null)
    assert np.allclose(proj, shapes, atol=1e-12)
