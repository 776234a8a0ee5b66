"""The rerun replay, read back headless."""

import pytest
import rerun.chunk as chunk

from keepaway_mj.experiments import benchmarks, replay
from keepaway_mj.play.game import Game


def rows_by_entity(path):
  rows = {}
  for c in chunk.RrdReader(str(path)).stream():
    rows[c.entity_path] = rows.get(c.entity_path, 0) + c.num_rows
  return rows


def test_recording_has_the_field_players_ball_and_decisions(tmp_path):
  path = replay.record(replay.ReplayConfig(policy="hand", episodes=2, seed=4, rerun=str(tmp_path / "r.rrd"),
                                            vision="limited"))
  cycles = sum(e.cycles for e in benchmarks.evaluate("hand", 2, seed=4, game=Game(vision="limited")))
  rows = rows_by_entity(path)
  for entity in ("/field/ball", "/field/keepers", "/field/takers", "/field/headings",
                 "/field/gaze", "/field/view_cones"):
    assert rows[entity] == cycles, entity
  assert rows["/field/boundary"] == 1
  assert rows["/decisions"] > 0
  assert rows["/episodes"] == 2
  assert not list(tmp_path.glob(".*partial"))


@pytest.mark.parametrize("vision", ["full", "quantised"])
def test_360_degree_vision_has_no_view_cones_but_shows_where_players_look(tmp_path, vision):
  path = replay.record(replay.ReplayConfig(policy="hold", episodes=1, seed=4, vision=vision,
                                            rerun=str(tmp_path / "r.rrd")))
  rows = rows_by_entity(path)
  assert "/field/view_cones" not in rows
  assert rows["/field/gaze"] == rows["/field/headings"] > 0


def test_replay_needs_an_rrd_path(tmp_path):
  with pytest.raises(ValueError, match=".rrd"):
    replay.record(replay.ReplayConfig(episodes=1, rerun=str(tmp_path / "r.txt")))


def test_a_learning_recording_has_action_values_decisions_and_the_curve(tmp_path):
  from keepaway_mj.experiments import learning
  from keepaway_mj.views.rerun_view import recording
  config = learning.LearnConfig(hours=0.1, seed=2)
  with recording(tmp_path / "learn.rrd", "test") as rec:
    result = learning.run(config, tmp_path / "run", recorders=learning.rerun_views(rec, config, 10))
  rows = rows_by_entity(tmp_path / "learn.rrd")
  q = [e for e in rows if e.startswith("/q_values/")]
  assert {e.rsplit("/", 1)[1] for e in q} == {"hold", "pass_1", "pass_2"}
  decisions = rows["/decisions"]
  assert decisions > 0 and all(rows[e] <= decisions for e in q)
  assert rows["/learning_curve/duration_s"] == result["episodes"]
  recorded = len(range(0, result["episodes"], 10))
  assert rows["/episodes"] == recorded
  assert list(chunk.RrdReader(str(tmp_path / "learn.rrd")).blueprints())   # a default layout


def test_a_failed_recording_leaves_no_file(tmp_path):
  from keepaway_mj.views.rerun_view import recording
  with pytest.raises(RuntimeError):
    with recording(tmp_path / "x.rrd", "fail"):
      raise RuntimeError("boom")
  assert list(tmp_path.iterdir()) == []
