"""Interactive views for a live Jupyter session (not used in the rendered book)."""

from __future__ import annotations

from ..paper.printed import C_RANGE, PSI_RANGE, THETA_RANGE
from ..robot.geometry import TriceptGeometry, check_geometry, check_passive_leg
from ..robot.kinematics import inverse_kinematics

__all__ = ["mechanism_explorer"]


def mechanism_explorer(geometry: TriceptGeometry, *, passive_leg: str = "fixed"):
    """Sliders for θ, ψ and c that redraw :func:`tricept_nb.display.figures.fig1_mechanism` and print
    the leg lengths :func:`tricept_nb.inverse_kinematics` gives for the pose.

    The sliders span the paper's workspace (Table 1). Returns the ipywidgets ``interactive``
    object; display it in a notebook.
    """
    geometry = check_geometry(geometry)
    check_passive_leg(passive_leg)
    import ipywidgets as w
    import matplotlib.pyplot as plt
    from IPython.display import display

    from .figures import fig1_mechanism

    def draw(theta: float, psi: float, c: float) -> None:
        q = inverse_kinematics([(theta, psi, c)], geometry, passive_leg=passive_leg)[0]
        print(f"q1 = {q[0]:.3f} mm, q2 = {q[1]:.3f} mm, q3 = {q[2]:.3f} mm")
        fig = fig1_mechanism((theta, psi, c), geometry, passive_leg=passive_leg)
        display(fig)
        plt.close(fig)

    # The slider's grid starts at its minimum, -0.5027 rad: with steps of 0.01 it would miss 0 and
    # the readout would round the value the kernel receives. Steps of 1e-4 hold both, shown exactly.
    step = 1e-4
    return w.interactive(
        draw,
        theta=w.FloatSlider(value=0.0, min=THETA_RANGE[0], max=THETA_RANGE[1], step=step,
                            readout_format=".4f", description="θ [rad]"),
        psi=w.FloatSlider(value=0.0, min=PSI_RANGE[0], max=PSI_RANGE[1], step=step,
                          readout_format=".4f", description="ψ [rad]"),
        c=w.FloatSlider(value=sum(C_RANGE) / 2, min=C_RANGE[0], max=C_RANGE[1], step=1.0,
                        description="c [mm]"),
    )
