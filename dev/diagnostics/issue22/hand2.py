"""hand-2005 only: python hand.py EPISODES [SEED] -> mean +- ci (s), taken share."""
import sys, time
from keepaway_mj.experiments.benchmarks import evaluate, summarize
from keepaway_mj.play.game import Game
V = sys.argv[3] if len(sys.argv) > 3 else 'full'
n = int(sys.argv[1]); seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
t0 = time.time(); c0 = time.process_time()
r = summarize(evaluate("hand-2005", n, seed, Game(vision=V)))
print(f"hand-2005 {V} {n} eps seed {seed}: {r['mean_s']:.2f} +- {r['ci95_s']:.2f} s, median {r['median_s']:.2f}, taken {r['taken_fraction']:.2f}; wall {time.time()-t0:.0f}s cpu {time.process_time()-c0:.0f}s")
