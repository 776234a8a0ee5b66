import numpy as np, sys
from keepaway_mj.skills import SKILL_NAMES
for p in sys.argv[1:]:
  r = np.load(p)['rows']
  out = []
  for k in range(5):
    for mode in np.unique(r[:, 6, k]):
      m = r[:, 6, k] == mode
      same = r[m, 0, k] == r[m, 3, k]
      dp = np.abs(r[m, 1, k] - r[m, 4, k]) * 100; dd = np.abs(((r[m, 2, k] - r[m, 5, k]) * 180 + 180) % 360 - 180)
      ok = same & np.where(r[m, 0, k] == 1, dp <= 1, np.where(r[m, 0, k] == 2, dd <= 1, (dp <= 1) & (dd <= 1)))
      out.append(f"{'K' if k < 3 else 'T'}{k} {SKILL_NAMES[int(mode)]} {m.sum()} {ok.mean():.3f}")
  print(p, "; ".join(out))
