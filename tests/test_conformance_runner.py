"""`keepaway_mj.experiments.conformance` without the server: its server game replaced by a
.kwy of fixed episodes, so the table, the sides' sizes and the errors are checked anywhere."""

import json

import pytest

from keepaway_mj.experiments import conformance


def fake_server(durations_cycles):
  """A `server_game` that writes the server's .kwy (durations in cycles, reasons t/o)."""
  def game(policy, config, folder):
    folder.mkdir(parents=True, exist_ok=True)
    lines, start = [], 0
    for n, d in enumerate(durations_cycles, 1):
      lines.append(f"{n}\t{start}\t{start + d}\t{d}\t{'t' if n % 2 else 'o'}\n")
      start += d + 1
    (folder / "keepaway.kwy").write_text("".join(lines))
    return {"kwy": str(folder / "keepaway.kwy"), "bin": str(folder / "bin"),
            "server_command": ["rcssserver"], "wall_seconds": 1.0, "rejected_commands": 0}
  return game


def test_more_of_ours_than_of_the_servers(tmp_path, monkeypatch):
  # 40 of ours, 12 of the server's (whose mean is 3.0 s): each side keeps its own size, and
  # the table says so.
  monkeypatch.setattr(conformance, "server_game", fake_server([20, 40] * 6))
  config = conformance.ConformanceConfig(policy=("hold",), episodes=12, ours_episodes=40,
                                         out=str(tmp_path / "c"))
  result = conformance.run(config)
  row = result["rows"]["hold"]
  assert row["ours"]["episodes"] == 40 and row["server"]["episodes"] == 12
  assert row["server"]["mean_s"] == pytest.approx(3.0)
  assert row["ours_over_server"] == pytest.approx(row["ours"]["mean_s"] / 3.0)
  saved = json.loads((tmp_path / "c" / "conformance.json").read_text())
  assert len(saved["durations_s"]["hold"]["ours"]) == 40
  assert "40 episodes of ours, 12 of the server's" in (tmp_path / "c" / "conformance.md").read_text()


def test_the_same_size_by_default(tmp_path, monkeypatch):
  monkeypatch.setattr(conformance, "server_game", fake_server([25] * 5))
  config = conformance.ConformanceConfig(policy=("hold",), episodes=5, out=str(tmp_path / "c"))
  result = conformance.run(config)
  assert result["rows"]["hold"]["ours"]["episodes"] == 5
  assert "5 episodes a side" in (tmp_path / "c" / "conformance.md").read_text()


def test_a_bad_size_is_a_clear_error(tmp_path):
  with pytest.raises(ValueError, match="ours_episodes"):
    conformance.ConformanceConfig(policy=("hold",), ours_episodes=0,
                                  out=str(tmp_path / "c")).check()
  assert not (tmp_path / "c").exists()
