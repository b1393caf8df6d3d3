"""locoman.viz."""

from locoman.viz.plan_plot import plot_plan as plot_plan
