import numpy as np

import tricept_nb as tn
from tricept_nb.display.widgets import mechanism_explorer


def test_explorer_prints_the_leg_lengths_of_the_pose(capsys):
    geometry = tn.TriceptGeometry.preset("machine_size")
    ui = mechanism_explorer(geometry, passive_leg="rotating")
    ui.f(0.1234, -0.05, 500.0)
    q = tn.inverse_kinematics([(0.1234, -0.05, 500.0)], geometry, passive_leg="rotating")[0]
    assert "q1 = {:.3f} mm, q2 = {:.3f} mm, q3 = {:.3f} mm\n".format(*q) in capsys.readouterr().out


def test_explorer_readouts_show_the_value_the_kernel_gets():
    # The slider's grid starts at its minimum; it must hold 0 and the readout must not round.
    ui = mechanism_explorer(tn.TriceptGeometry.preset("paper_fit"))
    for slider in ui.children[:2]:
        k = (0.0 - slider.min) / slider.step
        np.testing.assert_allclose(k, round(k), atol=1e-9)
        assert float(format(slider.min + 1234 * slider.step, slider.readout_format)) == round(slider.min + 1234 * slider.step, 10)
