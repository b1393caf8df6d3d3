"""Monte Carlo sweeps of a scenario over its envelope, on Ray (docs/reliability.md).

```python
from locoman.sweep.run import Sweep, sweep

summary = sweep(Sweep("ball", runs=8, sim="kinematic", seed=0), out="sweeps/ball")
summary["success_rate"], summary["wilson_95"]
```

`envelope` draws the runs' configurations (reproducible from the sweep's seed and the run's
index), `engine` runs each in a fresh Ray worker process, `store` streams ``runs.jsonl`` and
resumes, `summary` and `plot` write ``summary.json``, ``summary.md`` and ``summary.png``,
``locoman sweep`` is `locoman.cli.sweep`. Nothing is imported here.
"""
