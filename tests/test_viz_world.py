"""The cost-map drawing tells obstacles from the other lethal cells (viz.world)."""

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from boss_tutorial.viz.world import costmap_legend_handles, draw_costmap  # noqa: E402
from boss_tutorial.world import CostMap  # noqa: E402


def _map():
    cost = np.ones((4, 5))
    cost[1, 1] = math.inf          # an obstacle
    cost[1, 2] = math.inf          # inscribed: lethal, not an obstacle
    cost[2, 3] = 50.0              # dangerous
    obstacle = np.zeros_like(cost, dtype=bool)
    obstacle[1, 1] = True
    return CostMap(cost, resolution=0.5), obstacle


def test_obstacles_and_inscribed_cells_get_different_classes():
    m, obstacle = _map()
    fig, ax = plt.subplots()
    draw_costmap(m, ax, obstacle_cells=obstacle, legend=True)
    base = np.asarray(ax.images[0].get_array())
    assert base[1, 1] == 2 and base[1, 2] == 1 and base[0, 0] == 0 and base[2, 3] == 0
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [h.get_label() for h in costmap_legend_handles(True)]
    assert len(fig.axes) == 2                      # the colour bar of the multipliers
    plt.close(fig)


def test_without_obstacle_cells_every_lethal_cell_is_one_class():
    m, _ = _map()
    fig, ax = plt.subplots()
    draw_costmap(m, ax, colorbar=False)
    base = np.asarray(ax.images[0].get_array())
    assert base[1, 1] == base[1, 2] == 1
    assert [t.get_text() for t in ax.get_legend().get_texts()][-1] == "lethal (inf)"
    plt.close(fig)


def test_obstacle_cells_of_the_wrong_shape_are_refused():
    m, obstacle = _map()
    with pytest.raises(ValueError, match="obstacle_cells has shape"):
        draw_costmap(m, obstacle_cells=obstacle[:, :-1])
