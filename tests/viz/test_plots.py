import numpy as np

from drake_carry.viz import plots
from tests.conftest import assert_drawn_figure


def test_plot_carry_shades_alternate_phases_and_names_them(tmp_path, monkeypatch):
    figures = []
    save = plots.save_figure
    monkeypatch.setattr(plots, "save_figure", lambda fig, path: figures.append(fig) or save(
        fig, path))
    t = np.linspace(0.0, 6.0, 600)
    table = np.column_stack([0.3 * t, np.zeros_like(t), np.zeros_like(t)])
    force = np.column_stack([10 * np.sin(t), np.zeros_like(t), 100 + 0 * t])
    phases = [("lift", 0.0, 1.0), ("walk", 1.0, 5.0), ("put down", 5.0, 6.0)]
    path = plots.plot_carry(tmp_path / "carry.png", "carry", t, table, table, force, phases)
    assert_drawn_figure(path)
    forces = figures[0].axes[1]
    assert [text.get_text() for text in forces.texts] == ["lift", "walk", "put down"]
    shaded = [patch.get_x() for patch in forces.patches]  # axvspan rectangles, x = start
    assert shaded == [0.0, 5.0]
