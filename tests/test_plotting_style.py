"""The look every figure shares (plotting.style): what the files hold."""

import re

import matplotlib as mpl

from piperobot.plotting.style import STYLE, panels, save_figure


def test_a_face_is_embedded_once_with_minus_signs_and_greek_letters(tmp_path):
    # characters past the first 256 (the minus sign, omega) once went into a
    # second subset of the same face, embedded beside the first
    with mpl.rc_context(STYLE):
        fig, (ax,) = panels(3.0, 1.5, 1, 1, left=0.5, right=0.1, bottom=0.4, top=0.1)
        ax.plot([-2.0, 1.0], [-1.0, 3.0])
        ax.set_xlabel("\u03c9 \u00d7 \u03c0 \u2212 1")
    save_figure(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    faces = re.findall(rb"/FontName /[A-Z]{6}\+(\S+)", (tmp_path / "f.pdf").read_bytes())
    assert faces == [b"STIXGeneral-Regular"]
