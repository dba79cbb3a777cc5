"""bench/rss_parts.py BIN CELLS < OUT: the blocks of bench/rss_parts.c grouped by call chain, in B per cell."""
import sys, re, subprocess, collections
binp, n = sys.argv[1], int(sys.argv[2])
lines = sys.stdin.read().splitlines()
addrs = set()
for l in lines:
    for m in re.finditer(r'0x([0-9a-f]+)@softlevel', l): addrs.add(m.group(1))
addrs = sorted(addrs)
res = {}
if addrs:
    o = subprocess.run(['addr2line', '-f', '-s', '-e', binp] + ['0x'+a for a in addrs], capture_output=True, text=True).stdout.split('\n')
    for i, a in enumerate(addrs): res[a] = o[2*i] + ':' + o[2*i+1].split(' ')[0]
tot = collections.OrderedDict()
for l in lines:
    m = re.match(r'(\w+) size (\d+) resident (\d+) :(.*)', l)
    why, sz, rs, bt = m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)
    bt = re.sub(r'0x([0-9a-f]+)@softlevel', lambda mm: res[mm.group(1)], bt)
    fr = [f for f in bt.split() if not f.startswith(('malloc+','realloc+','calloc+','posix_memalign+','N_VClone','N_VNew','klu_malloc','SuiteSparse','fftw_malloc','klu_realloc','0x'))]
    key = ' < '.join(fr[:3])
    t = tot.setdefault(key, [0, 0, 0]); t[0] += 1; t[1] += sz; t[2] += rs
s = 0
for k, (c, sz, rs) in sorted(tot.items(), key=lambda kv: -kv[1][2]):
    s += rs
    print(f"{rs/n:8.1f} B/cell resident  {sz/n:8.1f} alloc  x{c:3d}  {k}")
print(f"{s/n:8.1f} B/cell resident total (blocks >= 256 KiB)")
