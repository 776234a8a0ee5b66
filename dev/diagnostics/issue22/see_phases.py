"""Each player's see clock in a server run, from its message log: the share of its sees stamped
in each cycle mod 3, and of those that reached it after its think (late).  The harness's runs
show the three keepers on one clock and the two takers on another (session 17).
python see_phases.py MSGDIR [MSGDIR ...]   (server/run.py --player-log MSGDIR/msg)"""
import collections, glob, os, re, sys
SEE = re.compile(r"\(see (\d+) ")
THINK = re.compile(r"^ (\d+): \(think\)")

for d in sys.argv[1:]:
  print(d)
  for f in sorted(glob.glob(os.path.join(d, '*.msg'))):
    sees, late, thought, seen = collections.Counter(), collections.Counter(), set(), set()
    with open(f, errors='replace') as lines:
      for line in lines:
        t = THINK.match(line)
        if t:
          thought.add(int(t.group(1)) + 1)   # logged the cycle before the one it decides
          continue
        m = SEE.search(line)
        if m and int(m.group(1)) not in seen and int(m.group(1)) >= 50:   # past the kick-off
          c = int(m.group(1))
          seen.add(c)
          sees[c % 3] += 1
          late[c % 3] += c in thought
    n = sum(sees.values()) or 1
    print('   %-8s sees %s   late %s' % (os.path.basename(f)[:-4],
          ' '.join('%d:%.2f' % (k, sees[k] / n) for k in range(3)),
          ' '.join('%d:%.2f' % (k, late[k] / n) for k in range(3))))
