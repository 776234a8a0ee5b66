#!/usr/bin/env python3
"""Plays 3 vs 2 keepaway in the real soccer server with the keepaway framework's players.

  python3 server/run.py --policy hand --vision quantised --episodes 200 --out results/server/hand_q

Starts one rcssserver (built by server/build.sh) with the project's reference settings on
free UDP ports of 127.0.0.1 only, then three keepers (`-q POLICY`) and two takers (`-q hand`)
of the framework, watches the server's episode log (OUT/NAME.kwy) and stops everything it
started (its own process group) once the log holds N episodes.  The .kwy is left in OUT, cut
to exactly the first N episodes if the server finished more before it was stopped (the
count cut is in run.json).  OUT also gets server.log, one log per player (their stdout and
stderr: the server's "(error ...)" answers to a rejected command show there) and run.json
(the command lines, the build used, the rejected commands, the summary).  Python's
standard library only; it imports nothing from keepaway_mj.
"""

import argparse
import json
import math
import os
import re
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# The reference settings (README, "Beside the real soccer server, measured").
REFERENCE = {
    "keepaway": 1, "keepaway_length": 20, "keepaway_width": 20, "keepaway_start": 3,
    "keepaway_logging": 1, "synch_mode": 1, "visible_angle": 360, "half_time": -1,
    "forbid_kick_off_offside": 0, "use_offside": 0, "stamina_inc_max": 3500,
    "stamina_capacity": -1, "kick_rand": 0, "ball_speed_max": 2.7, "player_speed_max": 1.0,
    "back_dash_rate": 1.0, "min_dash_power": -100, "game_logging": 0, "text_logging": 0,
}
FULLSTATE = {"fullstate_l": 1, "fullstate_r": 1}
CONE = {"visible_angle": 90}      # our vision "limited": the server's own 90-degree cone
KEEPERS, TAKERS = 3, 2
POLICIES = ("hold", "rand", "hand")


def free_udp_ports(n):
  """n distinct UDP ports of 127.0.0.1 that were free a moment ago."""
  socks = []
  try:
    for _ in range(n):
      s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
      s.bind(("127.0.0.1", 0))
      socks.append(s)
    return [s.getsockname()[1] for s in socks]
  finally:
    for s in socks:
      s.close()


def udp_bound(port):
  """Whether a UDP socket is bound to 127.0.0.1:port (Linux /proc/net/udp); None if unknown."""
  try:
    with open("/proc/net/udp") as f:
      return any(line.split()[1] == f"0100007F:{port:04X}" for line in list(f)[1:])
  except OSError:
    return None


def find_bin(explicit):
  """The folder holding rcssserver and keepaway_player."""
  d = explicit or os.environ.get("KEEPAWAY_MJ_RCSS_BIN")
  if not d:
    r = subprocess.run(["bash", os.path.join(HERE, "build.sh"), "--where"],
                       capture_output=True, text=True)
    if r.returncode != 0:
      raise SystemExit(f"error: {r.stderr.strip() or 'no build found'} "
                       f"(build with: bash server/build.sh)")
    d = r.stdout.strip().splitlines()[-1]
  for exe in ("rcssserver", "keepaway_player"):
    if not os.access(os.path.join(d, exe), os.X_OK):
      raise SystemExit(f"error: {d}/{exe} is missing; build with: bash server/build.sh")
  return d


def message_log_name(k):
  """The file player k (keepers first, then takers) logs its server messages to."""
  return f"keeper{k + 1}.msg" if k < KEEPERS else f"taker{k - KEEPERS + 1}.msg"


def with_message_log(cmd, folder, k, levels="1,458"):
  """`cmd` logging every server message (level 1: SenseHandler.cc analyzeMessage logs each as
  it arrives) and its ball velocity after each see (level 458, WorldModelUpdate.cc
  calculateStateBall's "final ball vel"), with main.cc's `-l 1,458 -o FILE`; `levels` may add
  others (101: BasicPlayer.cc kickBallCloseToBody's believed ball at each hold kick)."""
  return cmd if folder is None else cmd + ["-l", levels, "-o", os.path.join(
      folder, message_log_name(k))]


def episode_lines(path):
  """The complete episode lines of a server .kwy (comments skipped), as raw strings."""
  try:
    with open(path) as f:
      text = f.read()
  except FileNotFoundError:
    return [], ""
  lines = text.split("\n")[:-1]            # only lines the server has finished
  return [l for l in lines if l.strip() and not l.startswith("#")], text


def cut_kwy(path, n):
  """Cuts the .kwy at `path` to its first n episodes (the header and their order unchanged;
  an unfinished last line goes too); returns how many episode lines it removed."""
  lines, text = episode_lines(path)
  if len(lines) <= n and text.endswith("\n") or not text:
    return 0
  keep, seen = [], 0
  for line in text.split("\n")[:-1]:
    if line.strip() and not line.startswith("#"):
      seen += 1
      if seen > n:
        break
    keep.append(line)
  with open(path, "w") as f:
    f.write("\n".join(keep) + "\n")
  return max(0, len(lines) - n)


def kwy_header_counts(text):
  k = re.search(r"^# Keepers:\s*(\d+)", text, re.M)
  t = re.search(r"^# Takers:\s*(\d+)", text, re.M)
  return (int(k.group(1)) if k else None, int(t.group(1)) if t else None)


def summarise(lines):
  """Mean duration (s) with its 95% interval, median and the share taken."""
  rows = [l.split() for l in lines]
  bad = [l for l, r in zip(lines, rows) if len(r) != 5 or r[4] not in ("t", "o")]
  if bad:
    raise ValueError(f"not a .kwy episode line: {bad[0]!r}")
  d = [int(r[3]) / 10.0 for r in rows]
  n = len(d)
  sd = statistics.stdev(d) if n > 1 else float("nan")
  return {"episodes": n, "mean_s": statistics.fmean(d), "ci95_s": 1.96 * sd / math.sqrt(n),
          "sd_s": sd, "median_s": statistics.median(d),
          "taken_fraction": sum(r[4] == "t" for r in rows) / n}


def loopback_check(pids):
  """Every UDP/TCP socket the given processes hold, with its local and remote address
  (Linux /proc); ok is False if any is bound or connected to an address other than
  127.0.0.1."""
  try:
    table = {}
    for proto in ("udp", "tcp", "udp6", "tcp6"):
      with open(f"/proc/net/{proto}") as f:
        next(f)
        for line in f:
          p = line.split()
          table[p[9]] = (proto, p[1], p[2])
  except OSError:
    return {"ok": None, "sockets": [], "note": "no /proc/net"}

  def addr(hexaddr):
    h, port = hexaddr.split(":")
    if len(h) != 8:
      return f"[{h}]:{int(port, 16)}"
    ip = ".".join(str(int(h[i:i + 2], 16)) for i in (6, 4, 2, 0))
    return f"{ip}:{int(port, 16)}"

  sockets, ok = [], True
  for pid in pids:
    try:
      fds = os.listdir(f"/proc/{pid}/fd")
    except OSError:
      continue
    for fd in fds:
      try:
        link = os.readlink(f"/proc/{pid}/fd/{fd}")
      except OSError:
        continue
      m = re.match(r"socket:\[(\d+)\]", link)
      if m and m.group(1) in table:
        proto, local, remote = table[m.group(1)]
        local, remote = addr(local), addr(remote)
        good = local.startswith("127.0.0.1:") and remote.split(":")[0] in ("127.0.0.1", "0.0.0.0")
        ok &= good
        sockets.append({"pid": pid, "proto": proto, "local": local, "remote": remote})
  return {"ok": ok, "sockets": sockets}


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--policy", choices=POLICIES, default="hand",
                 help="the keepers' policy (-q); the takers always play -q hand (default hand)")
  p.add_argument("--vision", choices=("quantised", "full", "limited"), default="quantised",
                 help="quantised: the server's 360-degree quantised sees (the framework's "
                      "keepaway.sh); full: fullstate_l=1 fullstate_r=1; limited: "
                      "visible_angle=90, quantised sees in a 90-degree cone (default quantised)")
  p.add_argument("--episodes", type=int, default=200, help="stop after this many (default 200)")
  p.add_argument("--out", required=True, help="folder for the .kwy and the logs")
  p.add_argument("--name", default="keepaway", help="log file name stem (default keepaway)")
  p.add_argument("--game-log", action="store_true",
                 help="also keep the game log (NAME.rcg: version 5, uncompressed)")
  p.add_argument("--text-log", action="store_true", help="also keep the message log (NAME.rcl)")
  p.add_argument("--player-log", metavar="DIR",
                 help="each player logs every message the server sends it and its ball "
                      "velocity after each see (`-l 1,458 -o`) to DIR/keeper1..3.msg, "
                      "taker1..2.msg")
  p.add_argument("--player-log-levels", default="1,458", metavar="LEVELS",
                 help="the players' log levels with --player-log (default 1,458; must "
                      "include 1 and 458, which the see replay reads)")
  p.add_argument("--timeout", type=float, default=3600,
                 help="give up after this many wall-clock seconds (default 3600)")
  p.add_argument("--bin", help="folder with rcssserver and keepaway_player (default: "
                               "$KEEPAWAY_MJ_RCSS_BIN, else server/build.sh --where)")
  p.add_argument("--server-option", action="append", default=[], metavar="NAME=VALUE",
                 help="an extra server::NAME=VALUE (repeatable; overrides the reference)")
  args = p.parse_args()
  levels = args.player_log_levels.split(",")
  if not all(x.isdigit() for x in levels) or not {"1", "458"} <= set(levels):
    p.error(f"--player-log-levels must be numbers joined by commas, 1 and 458 among them; got "
            f"{args.player_log_levels!r}")
  if args.episodes < 1:
    p.error("--episodes must be at least 1")

  bindir = find_bin(args.bin)
  out = os.path.abspath(args.out)
  os.makedirs(out, exist_ok=True)
  kwy = os.path.join(out, args.name + ".kwy")
  for stale in (kwy, os.path.join(out, args.name + ".rcg"), os.path.join(out, args.name + ".rcl")):
    if os.path.exists(stale):
      raise SystemExit(f"error: {stale} exists; choose another --out or --name")

  build = {}
  try:
    with open(os.path.join(os.path.dirname(bindir), "build.json")) as f:
      build = json.load(f)
  except (OSError, ValueError):
    pass

  port, coach_port, olcoach_port = free_udp_ports(3)
  options = dict(REFERENCE)
  options.update({"full": FULLSTATE, "limited": CONE}.get(args.vision, {}))
  options.update(port=port, coach_port=coach_port, olcoach_port=olcoach_port,
                 keepaway_log_dir=out, keepaway_log_fixed=1, keepaway_log_fixed_name=args.name)
  if args.game_log:
    options.update(game_logging=1, game_log_dir=out, game_log_fixed=1,
                   game_log_fixed_name=args.name, game_log_compression=0, game_log_version=5)
  if args.text_log:
    options.update(text_logging=1, text_log_dir=out, text_log_fixed=1,
                   text_log_fixed_name=args.name, text_log_compression=0)
  for extra in args.server_option:
    name, eq, value = extra.partition("=")
    if not eq:
      p.error(f"--server-option {extra!r} is not NAME=VALUE")
    options[name.removeprefix("server::")] = value
  server_cmd = [os.path.join(bindir, "rcssserver")] + [f"server::{k}={v}" for k, v in options.items()]
  player = os.path.join(bindir, "keepaway_player")
  # The players print the server's (error ...) answers with printf: unbuffered, so that none
  # is lost in a stdio buffer when they are killed at the end.
  unbuffered = ["stdbuf", "-o0", "-e0"] if shutil.which("stdbuf") else []
  common = ["-h", "127.0.0.1", "-p", str(port), "-k", str(KEEPERS), "-j", str(TAKERS), "-e", "0"]
  keeper_cmd = unbuffered + [player] + common + ["-t", "keepers", "-q", args.policy]
  taker_cmd = unbuffered + [player] + common + ["-t", "takers", "-q", "hand"]
  player_log = args.player_log and os.path.abspath(args.player_log)
  if player_log:
    os.makedirs(player_log, exist_ok=True)
    if any(os.path.exists(os.path.join(player_log, message_log_name(k))) for k in range(5)):
      raise SystemExit(f"error: {player_log} holds message logs; choose another --player-log")

  # The server reads (and creates) its configuration files in ~/.rcssserver or
  # $RCSS_CONF_DIR: give it a fresh, empty one, so nothing outside these settings counts.
  home = tempfile.mkdtemp(prefix="keepaway-mj-rcss-home-")
  env = dict(os.environ, HOME=home, RCSS_CONF_DIR=os.path.join(home, ".rcssserver"))

  procs, logs = [], []
  pgid = None
  started = time.time()
  result = {"status": "error"}

  def spawn(cmd, logname):
    nonlocal pgid
    log = open(os.path.join(out, logname), "w")
    logs.append(log)
    # One new process group (in this session) for the server and its players: the server
    # leads it, stop() signals it.
    group = 0 if pgid is None else pgid
    if sys.version_info >= (3, 11):
      kw = {"process_group": group}
    else:
      kw = {"preexec_fn": lambda: os.setpgid(0, group)}
    proc = subprocess.Popen(cmd, cwd=home, env=env, stdin=subprocess.DEVNULL, stdout=log,
                            stderr=subprocess.STDOUT, **kw)
    if pgid is None:
      pgid = proc.pid
    procs.append((logname, proc))
    return proc

  def server_log():
    with open(os.path.join(out, "server.log"), errors="replace") as f:
      return f.read()

  def wait_for(pred, seconds, what):
    end = time.time() + seconds
    while time.time() < end:
      if pred():
        return
      for name, proc in procs:
        if proc.poll() is not None:
          raise RuntimeError(f"{name.removesuffix('.log')} exited ({proc.returncode}) while "
                             f"waiting for {what}; see {out}/{name}")
      time.sleep(0.02)
    raise RuntimeError(f"timed out waiting for {what}; see {out}/server.log")

  def stop():
    if pgid is not None:
      for sig, grace in ((signal.SIGSTOP, 0), (signal.SIGKILL, 5)):
        try:
          os.killpg(pgid, sig)
        except ProcessLookupError:
          pass
        if grace:
          end = time.time() + grace
          while time.time() < end and any(pr.poll() is None for _, pr in procs):
            time.sleep(0.05)
    for _, proc in procs:
      if proc.poll() is None:
        proc.kill()
      proc.wait()
    for log in logs:
      log.close()

  def on_signal(signum, frame):
    raise KeyboardInterrupt

  signal.signal(signal.SIGTERM, on_signal)
  sockets = None
  try:
    spawn(server_cmd, "server.log")
    if udp_bound(port) is None:
      time.sleep(2)
    else:
      wait_for(lambda: udp_bound(port), 20, "the server to bind its port")
    # Each team is started at once, the takers as soon as the server has the keepers: the
    # server starts a player's see clock as it connects, so this is what puts each team's
    # players on one clock (docs/results/server.md, 0.8.0).  The wall times are recorded.
    connected = result["connected_s"] = {}
    for i in range(KEEPERS):     # the first team to connect plays on the left: keepers first
      spawn(with_message_log(keeper_cmd, player_log, i, args.player_log_levels), f"keeper{i + 1}.log")
    connected["keepers_started"] = round(time.time() - started, 3)
    wait_for(lambda: server_log().count("player (keepers ") >= KEEPERS, 20, "the keepers")
    connected["keepers"] = round(time.time() - started, 3)
    for i in range(TAKERS):
      spawn(with_message_log(taker_cmd, player_log, KEEPERS + i, args.player_log_levels), f"taker{i + 1}.log")
    connected["takers_started"] = round(time.time() - started, 3)
    wait_for(lambda: server_log().count("player (takers ") >= TAKERS, 20, "the takers")
    connected["takers"] = round(time.time() - started, 3)

    last = time.time()
    while True:
      lines, text = episode_lines(kwy)
      if sockets is None and lines:
        sockets = loopback_check([pr.pid for _, pr in procs])
      if len(lines) >= args.episodes:
        os.killpg(pgid, signal.SIGSTOP)      # freeze the game at once; stop() ends it
        result["status"] = "ok"
        break
      dead = [(n, pr.returncode) for n, pr in procs if pr.poll() is not None]
      if dead:
        raise RuntimeError(f"{dead[0][0].removesuffix('.log')} exited ({dead[0][1]}) after "
                           f"{len(lines)} episodes; see {out}")
      if time.time() - started > args.timeout:
        result["status"] = "timeout"
        break
      if time.time() - last > 10:
        last = time.time()
        print(f"  {len(lines)}/{args.episodes} episodes, {time.time() - started:.0f} s",
              file=sys.stderr, flush=True)
      time.sleep(0.02)
  except KeyboardInterrupt:
    result["status"] = "interrupted"
  except RuntimeError as e:
    result["status"] = "error"
    result["error"] = str(e)
  finally:
    stop()
    wall = time.time() - started
    subprocess.run(["rm", "-rf", home])

  cut = cut_kwy(kwy, args.episodes)
  lines, text = episode_lines(kwy)
  keepers, takers = kwy_header_counts(text)

  rejected = {}
  for name, _ in procs[1:]:
    with open(os.path.join(out, name), errors="replace") as f:
      errors = [l.strip() for l in f if "(error" in l]
    rejected[name.removesuffix(".log")] = {"count": len(errors), "first": errors[:3]}
  illegal = sum(r["count"] for r in rejected.values())
  # In synch_mode the server waits up to 1.25 s for every player's (done); a player that
  # misses it (the framework's main thread can miss its wake-up) acts not at all that cycle.
  try:
    missed = server_log().count("Someone missed a cycle")
  except OSError:
    missed = None

  result.update({
      "policy": args.policy, "vision": args.vision, "episodes_wanted": args.episodes,
      "episodes": len(lines), "episodes_cut": cut, "kwy": kwy,
      "kwy_header": {"keepers": keepers, "takers": takers},
      "wall_seconds": round(wall, 1), "bin": bindir, "build_key": build.get("key"),
      "server_command": server_cmd, "keeper_command": keeper_cmd, "taker_command": taker_cmd,
      "ports": {"port": port, "coach_port": coach_port, "olcoach_port": olcoach_port},
      "loopback": sockets, "rejected_commands": illegal, "rejected_by_player": rejected,
      "missed_cycles": missed,
      "player_log": player_log,
  })
  if lines:
    result["summary"] = summarise(lines)
  if (keepers, takers) != (KEEPERS, TAKERS) and lines:
    result["status"] = "error"
    result["error"] = f"the .kwy header says {keepers} keepers and {takers} takers"
  with open(os.path.join(out, "run.json"), "w") as f:
    json.dump(result, f, indent=2)
    f.write("\n")

  s = result.get("summary")
  if s:
    print(f"{args.policy}, {args.vision} vision: {s['episodes']} episodes, mean "
          f"{s['mean_s']:.2f} ± {s['ci95_s']:.2f} s, median {s['median_s']:.2f} s, "
          f"taken {100 * s['taken_fraction']:.0f}%, rejected commands {illegal}, "
          f"missed cycles {missed}, "
          f"{wall:.0f} s wall; log {kwy}")
  if illegal:
    print(f"warning: the server rejected {illegal} commands: "
          + ", ".join(f"{k} {v['count']}" for k, v in rejected.items()), file=sys.stderr)
  if sockets and sockets.get("ok") is False:
    print("warning: a socket outside 127.0.0.1: " + json.dumps(sockets["sockets"]), file=sys.stderr)
  if result["status"] != "ok":
    raise SystemExit(f"error ({result['status']}): {result.get('error', '')} (see {out}/run.json)")


if __name__ == "__main__":
  main()
