"""The figures of a case (plotting.cases)."""

import numpy as np
import pytest

from piperobot.casedata import case_figure_data
from piperobot.config import PipelineConfig
from piperobot.metrics import force_law_residual, off_law
from piperobot.numerics.methods import simulate
from piperobot.plotting.cases import case_figures, force_figure
from piperobot.plotting.style import save_figure


def test_case_figures_have_the_papers_panels_and_stable_bytes(tmp_path):
    case = PipelineConfig().case_list()["n40-improved"]
    figures = case_figures(case_figure_data(simulate(case), case), case)
    dynamics, phase, force = figures["dynamics"], figures["phase"], figures["force"]
    captions = [t.get_text() for ax in dynamics.axes for t in ax.texts]
    assert captions == [
        "a) displacement",
        "b) velocity",
        "c) acceleration",
        "d) velocity times acceleration",
    ]
    assert [t.get_text().split("\n")[0] for ax in phase.axes for t in ax.texts] == [
        "a) velocity against displacement",
        "b) acceleration against velocity",
        "c) velocity times acceleration",
    ]
    # each panel draws the exact curve under the computed one
    assert all(len(ax.lines) == 2 for ax in dynamics.axes)
    main_axes = force.axes[0]
    assert main_axes.get_xlabel() == r"$\dot{x}$" and main_axes.get_ylabel() == "$P$"
    assert len(main_axes.child_axes) == 1  # zoom on the origin
    for name, fig in figures.items():
        save_figure(fig, tmp_path / f"{name}.pdf", tmp_path / f"{name}.png")
        save_figure(fig, tmp_path / f"{name}2.pdf", tmp_path / f"{name}2.png")
        for ext in ("pdf", "png"):
            first = (tmp_path / f"{name}.{ext}").read_bytes()
            assert first == (tmp_path / f"{name}2.{ext}").read_bytes()
    assert b"CreationDate" not in (tmp_path / "dynamics.pdf").read_bytes()


@pytest.mark.parametrize("case_id", ["n40-conventional", "n40-improved", "n80-conventional"])
def test_force_inset_holds_every_off_law_sample(case_id):
    case = PipelineConfig().case_list()[case_id]
    samples = simulate(case)
    residual = force_law_residual(case.model, samples)
    off = off_law(residual, samples["P"].to_numpy())
    assert off.sum() >= 2  # the start-up sample and at least one switch
    inset = force_figure(samples, case.model, off).axes[0].child_axes[0]
    (v_lo, v_hi), (p_lo, p_hi) = inset.get_xlim(), inset.get_ylim()
    v, force = samples["v"].to_numpy()[off], samples["P"].to_numpy()[off]
    assert np.all((v_lo < v) & (v < v_hi)) and np.all((p_lo < force) & (force < p_hi))
    # the largest defect of Fig 3 (conventional, T = 2 pi/40) sits at v = -0.129
    if case_id == "n40-conventional":
        assert v_lo < -0.129


def test_law_is_drawn_under_the_samples_lighter_and_wider():
    case = PipelineConfig().case_list()["n40-conventional"]
    samples = simulate(case)
    off = off_law(force_law_residual(case.model, samples), samples["P"].to_numpy())
    ax = force_figure(samples, case.model, off).axes[0]
    law = next(line for line in ax.lines if line.get_label() == "law (2)")
    computed = next(line for line in ax.lines if line.get_label() == "computed")
    assert law.get_zorder() < computed.get_zorder()
    assert law.get_linewidth() > 2 * computed.get_linewidth()
