"""The perception benchmark on MuJoCo renders: the accuracy it measures and its table."""

from __future__ import annotations

import json

from locoman.bench.perception import format_table, run_benchmark
from locoman.perception import NoiseParams, StereoNoiseModel


def test_error_meets_its_bounds_and_grows_with_distance(stage):
    """Acceptance of issue 7: mean 3D error <= 3 cm at 1 m and <= 15 cm at 3 m, larger at 3 m;
    the noise model fitted on the errors predicts their depth spread (square law)."""
    data = run_benchmark(distances=(1.0, 3.0), trials=8, seed=1, tracker_frames=4, stage=stage)
    rows = {row["distance"]: row for row in json.loads(json.dumps(data))["rows"]}
    assert rows[1.0]["found"] == rows[3.0]["found"] == 8
    assert rows[1.0]["mean_error"] <= 0.03 and rows[3.0]["mean_error"] <= 0.15
    assert rows[3.0]["mean_error"] > 2 * rows[1.0]["mean_error"]
    model = StereoNoiseModel(
        NoiseParams(**data["fitted_noise"]), focal=stage.camera.fx, baseline=data["baseline"]
    )
    for distance, row in rows.items():
        assert 0.5 < model.depth_sigma(distance) / row["depth_std"] < 2.0
    assert data["tracked_fraction"] == 1.0
    assert len(format_table(data).splitlines()) == 2 + len(rows) + 2
