"""The mechanism in motion: the Tricept following a trajectory, for both passive-leg models,
with the three leg lengths traced in step — a self-contained HTML animation (matplotlib's
JavaScript player, every frame embedded as PNG), so it plays in the static book offline.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation

from ..pipeline.paths import figures_dir
from ..robot.geometry import PASSIVE_LEG_MODELS, TriceptGeometry, check_geometry
from ..robot.kinematics import check_poses, inverse_kinematics
from ..validation import check_choice, check_count
from .figures import COLUMN_WIDTH, mechanism_points

__all__ = ["mechanism_animation", "animation_html", "motion_html", "save_animation", "save_html", "offline_player",
           "show_player", "MAX_FRAMES", "passive_leg_finding"]

#: Frames at most: each is a PNG inside the page.
MAX_FRAMES = 200


def _frame_lines(points: dict) -> list[np.ndarray]:
    a, b = points["A"], points["B"]
    out = [np.vstack([b, b[:1]]), np.vstack([a, a[:1]])]
    out += [np.vstack([a[i], b[i]]) for i in range(3)]
    out.append(np.vstack([points["O"], points["C"], points["P"]]))
    return out


def mechanism_animation(poses, geometry: TriceptGeometry, *, n_frames: int = 40, interval_ms: int = 150
                        ) -> FuncAnimation:
    """The mechanism at ``n_frames`` poses evenly spaced along ``poses``, one 3D panel per
    passive-leg model, above the leg lengths of both models along the whole trajectory with the
    current sample marked.

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3)
        θ [rad], ψ [rad], c [mm] along the trajectory.
    geometry : TriceptGeometry
    n_frames : int, default 40
        At most :data:`MAX_FRAMES` and at most ``n_samples``.
    interval_ms : int, default 150
        Time between frames when played.
    """
    x = check_poses(poses)
    check_geometry(geometry)
    n_frames = check_count(n_frames, "n_frames", maximum=min(MAX_FRAMES, len(x)))
    interval_ms = check_count(interval_ms, "interval_ms", minimum=10, maximum=10_000)
    samples = np.unique(np.linspace(0, len(x) - 1, n_frames).round().astype(int))
    legs = {m: inverse_kinematics(x, geometry, passive_leg=m) for m in PASSIVE_LEG_MODELS}
    # The column's width at the resolution it is shown at, so that its labels read as the text.
    fig = plt.figure(figsize=(COLUMN_WIDTH, COLUMN_WIDTH * 0.72), dpi=100)
    grid = fig.add_gridspec(2, 2, height_ratios=(1.5, 1))
    axes3d = {m: fig.add_subplot(grid[0, k], projection="3d") for k, m in enumerate(PASSIVE_LEG_MODELS)}
    reach = float(np.max(np.abs(np.concatenate([geometry.base_points().ravel(), x[:, 2]])))) * 1.05
    artists = {}
    for model, ax in axes3d.items():
        ax.set_title(f"passive leg: {model}", fontsize=11)
        ax.set_xlim(-reach / 2, reach / 2)
        ax.set_ylim(-reach / 2, reach / 2)
        ax.set_zlim(0, reach)
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.tick_params(labelsize=9, pad=0)
        ax.set_zlabel("z [mm]", fontsize=9, labelpad=2)
        styles = [("0.5", "-"), ("tab:blue", "-")] + [("tab:orange", "-")] * 3 + [("k", "--")]
        artists[model] = [ax.plot([], [], [], color=c, ls=ls, lw=1.5)[0] for c, ls in styles]
    ax_q = fig.add_subplot(grid[1, :])
    colors = ("tab:red", "tab:green", "tab:purple")
    for model, ls in zip(PASSIVE_LEG_MODELS, ("-", ":"), strict=True):
        for i, color in enumerate(colors):
            ax_q.plot(legs[model][:, i], color=color, ls=ls, lw=1, label=f"q{i + 1}, {model}")
    marker = ax_q.axvline(0, color="k", lw=1)
    ax_q.set_xlabel("sample", fontsize=10)
    ax_q.set_ylabel("leg length [mm]", fontsize=10)
    ax_q.legend(fontsize=9, ncol=3, loc="upper left", bbox_to_anchor=(0.0, -0.25), frameon=False)
    ax_q.tick_params(labelsize=9)
    fig.tight_layout()

    def draw(k):
        s = samples[k]
        for model in PASSIVE_LEG_MODELS:
            for artist, line in zip(artists[model], _frame_lines(mechanism_points(x[s], geometry, passive_leg=model)),
                                    strict=True):
                artist.set_data(line[:, 0], line[:, 1])
                artist.set_3d_properties(line[:, 2])
        marker.set_xdata([s, s])
        return [a for m in PASSIVE_LEG_MODELS for a in artists[m]] + [marker]

    anim = FuncAnimation(fig, draw, frames=len(samples), interval=interval_ms, blit=False)
    anim.samples_ = samples
    plt.close(fig)
    return anim


# matplotlib's player takes its button icons from Font Awesome on a CDN: the stylesheet is
# dropped and each icon replaced by a character, so the page loads nothing from the web.
_CDN_STYLESHEET = re.compile(r'<link rel="stylesheet"\s*href="https://[^"]*font-awesome[^"]*">\s*')
_ICONS = {"fa fa-minus": "−", "fa fa-fast-backward": "«", "fa fa-step-backward": "◀|",
          "fa fa-play fa-flip-horizontal": "◀", "fa fa-pause": "||", "fa fa-play": "▶",
          "fa fa-step-forward": "|▶", "fa fa-fast-forward": "»", "fa fa-plus": "+"}


def offline_player(html: str) -> str:
    """matplotlib's JavaScript player with nothing fetched from the web."""
    if not isinstance(html, str):
        raise TypeError(f"html={html!r:.60} must be the player's HTML (a str)")
    out = _CDN_STYLESHEET.sub("", html)
    for icon, char in _ICONS.items():
        out = out.replace(f'<i class="{icon}"></i>', char)
    if "https://" in out or 'class="fa ' in out:
        raise RuntimeError("the animation player still refers to the web; matplotlib's template changed")
    # The player's element ids are a random uuid: replaced by a digest of the page, the same
    # animation gives the same bytes.
    for uid in set(re.findall(r"(?<=anim)[0-9a-f]{32}", out)):
        out = out.replace(uid, hashlib.sha256(out.replace(uid, "").encode()).hexdigest()[:32])
    return out


def animation_html(anim: FuncAnimation) -> str:
    """``anim`` as a self-contained HTML player: frames embedded as JPEG, no web resources."""
    if not isinstance(anim, FuncAnimation):
        raise TypeError(f"anim={anim!r} must be a matplotlib FuncAnimation")
    with plt.rc_context({"animation.frame_format": "jpeg"}):  # a third of the PNG frames' size
        return offline_player(anim.to_jshtml(default_mode="loop", embed_frames=True))


def motion_html(geometry_preset: str, n_frames: int = 40) -> str:
    """The paper's trajectory (:func:`tricept_nb.paper.trajectory.paper_trajectory`) played on the
    preset's mechanism, as :func:`animation_html` (a pure function of its arguments, so it can
    be cached)."""
    from ..paper.trajectory import paper_trajectory
    from ..robot.geometry import PRESETS

    check_choice(geometry_preset, "geometry_preset", PRESETS)
    return animation_html(mechanism_animation(paper_trajectory().poses, TriceptGeometry.preset(geometry_preset),
                                              n_frames=n_frames))


def save_html(html: str, name: str) -> Path:
    """Write an animation's HTML to ``build/figures/<name>.html`` and record it in the figure
    manifest."""
    if not isinstance(html, str) or "<script" not in html:
        raise TypeError("html must be the HTML of an animation player (animation_html)")
    if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
        raise ValueError(f"name={name!r} must be a plain file stem such as 'mechanism_motion'")
    from ..pipeline.provenance import record, staged_path

    path = figures_dir() / f"{name}.html"
    staged_path(path).write_text(html, encoding="utf-8")
    record(name, path)
    return path


def save_animation(anim: FuncAnimation, name: str) -> tuple[Path, str]:
    """:func:`animation_html` of ``anim`` written by :func:`save_html`; the path and the HTML."""
    html = animation_html(anim)
    if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
        raise ValueError(f"name={name!r} must be a plain file stem such as 'mechanism_motion'")
    return save_html(html, name), html


def show_player(html: str, path, *, alt: str, caption: str) -> None:
    """Display an animation player in the notebook as :func:`~tricept_nb.display.tables.show_figure`
    displays a figure: its frames described by ``alt``, below it ``caption`` and a link to
    download the player's page at ``path`` (:func:`save_html`)."""
    import html as markup

    from IPython.display import Markdown, display

    from .tables import download_links

    if not isinstance(html, str) or '<img id="_anim_img' not in html:
        raise TypeError("html must be the HTML of an animation player (animation_html)")
    if not isinstance(path, (str, Path)):
        raise TypeError(f"path={path!r} must be a str or Path")
    for name, text in (("alt", alt), ("caption", caption)):
        if not isinstance(text, str) or not text.strip():
            raise TypeError(f"{name}={text!r:.60} must be a non-empty str")
    alt = " ".join(alt.split())
    player = html.replace('<img id="_anim_img', f'<img alt="{markup.escape(alt)}" id="_anim_img', 1)
    display({"text/html": player, "text/plain": alt}, raw=True)
    display(Markdown(" ".join(caption.split()) + " " + download_links([path])))


def passive_leg_finding(gap: float, *, negligible: float = 0.01) -> str:
    """Chapter 14's closing sentence: how far apart the two passive-leg models put the legs
    along the trajectory (``gap``, the largest difference [mm]); below ``negligible`` mm the
    choice is said not to matter on this geometry."""
    if gap <= negligible:
        return (f"Along this trajectory the two passive-leg models ask for leg lengths within {gap:.2g} mm of each "
                "other: on this geometry the choice of Eq. (8)'s model hardly shows (chapter 1 says where it does).")
    return (f"Along this trajectory the two passive-leg models ask for leg lengths up to {gap:.1f} mm apart: which "
            "model Eq. (8) describes is not a detail (chapter 1).")
