#!/usr/bin/env bash
# bench/profile.sh - where the time of the default case goes (perf, DWARF call graphs).
#
# Called by bench/bench.sh (env BIN, WORK, BENCH_QUICK); writes bench/profile.csv:
#   profile,category,count,percent,seconds
# (perf rows: count = sample weight in ns of cpu-clock, percent of the process total;
#  strace rows: count = calls, seconds = wall time inside the syscall)
# for two profiles: "fig5_2048" (the default deck, several runs under one perf record)
# and "fig5_16384" (same deck, 16384 cells).  Each sample is put in exactly one category
# by the first rule that matches (see classify below):
#   output writing  - any frame of the call chain in sl_writer_* / sl_output_* (so it
#                     includes number formatting, stdio and the kernel's write path)
#   start-up/exit   - chain in the dynamic loader, deck loading (incl. the udunits
#                     database), or exit handlers
#   otherwise by the leaf: libfftw3 | DCT wrappers in elastic.c | KLU (+AMD/BTF/COLAMD) |
#   SUNDIALS under SPGMR (Gram-Schmidt, N_Vector kernels) | other SUNDIALS (CVODE BDF,
#   Newton, error norms) | softlevel by source file (film.c = RHS stencil, elastic.c,
#   precond.c, other) | libc/libm | kernel | other.
# cpu-clock samples are on-CPU time: an fsync waiting for the disk is not seen, so the
# profile also records the wall time spent in fsync/fdatasync (strace -w) at 16384 cells.
set -euo pipefail
export LC_ALL=C
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${BIN:-$ROOT/bin/softlevel}
WORK=${WORK:-$ROOT/build/bench}
QUICK=${BENCH_QUICK:-0}
[ "$QUICK" = 0 ] && QUICK=""
P=$WORK/profile
rm -rf "$P"
mkdir -p "$P"
OUT=$ROOT/bench/profile.csv
TEMPLATE=$ROOT/inputs/paper_fig5.deck

if ! command -v perf >/dev/null; then
  echo "profile: perf not installed; bench/profile.csv left empty" >&2
  echo "profile,category,count,percent,seconds" >"$OUT"
  exit 0
fi

cp "$TEMPLATE" "$P/fig5_2048.deck"
sed 's/^cells[ =].*/cells = 16384/' "$TEMPLATE" >"$P/fig5_16384.deck"

# symbol -> source file of softlevel's own functions
nm -l --defined-only "$BIN" | awk 'NF >= 4 && ($2 == "t" || $2 == "T") {
  f = $4; sub(/:[0-9]+$/, "", f); sub(/.*\//, "", f); print $3, f }' >"$P/symfile.txt"

if [ -n "$QUICK" ]; then N2048=3 N16384=1 FREQ=2000; else N2048=10 N16384=2 FREQ=2000; fi

prof() { # NAME DECK NRUNS
  local name=$1 deck=$2 n=$3
  perf record -q -o "$P/$name.data" -e cpu-clock -F "$FREQ" --call-graph dwarf,16384 -- \
    bash -c 'for ((i = 0; i < $3; i++)); do "$0" run "$1" -o "$2" --force -q || exit 1; done' \
    "$BIN" "$deck" "$P/out_$name" "$n" >/dev/null 2>"$P/$name.perf.log"
  perf script -i "$P/$name.data" -F comm,period,ip,sym,dso 2>/dev/null |
    awk -v name="$name" -v symfile="$P/symfile.txt" '
    BEGIN { while ((getline l < symfile) > 0) { split(l, a, " "); file[a[1]] = a[2] } }
    function classify(   i, s, d, chain, leafsym, leafdso, src) {
      chain = ""
      for (i = 1; i <= nf; i++) chain = chain " " sym[i] " "
      if (chain ~ / sl_writer_[a-z_]* / || chain ~ / sl_output_[a-z_]* /) return "output writing (writer; formatting; stdio; kernel write)"
      if (chain ~ / (_dl_start|dl_main|_dl_init|_dl_fini|_dl_map_object|sl_deck_load|ut_read_xml|exit|__libc_csu_init) /) return "start-up and exit (loader; deck; udunits database)"
      leafsym = sym[1]; leafdso = ""
      for (i = 1; i <= nf; i++) if (dso[i] != "") { leafdso = dso[i]; break }
      if (leafdso ~ /ld-linux|libudunits|libexpat|libinih/) return "start-up and exit (loader; deck; udunits database)"
      if (leafdso ~ /libfftw3/) return "FFTW transforms (libfftw3)"
      if (leafdso ~ /libklu|libamd|libbtf|libcolamd|libsuitesparseconfig/) return "KLU factorisation and solves"
      if (leafdso ~ /libsundials/) {
        if (chain ~ / SUNLinSolSolve_SPGMR /) return "SUNDIALS SPGMR (Gram-Schmidt; vector kernels)"
        return "SUNDIALS CVODE (BDF; Newton; norms; vector kernels)"
      }
      if (leafdso ~ /softlevel$/) {
        for (i = 1; i <= nf; i++) {
          s = sym[i]
          if (s == "dct2" || s == "dct3" || s == "forward" || s == "backward" || s == "load" || s == "store" || s ~ /^dst/) return "DCT pre/post-processing around FFTW (elastic.c)"
          if (s in file) {
            src = file[s]
            if (src == "film.c") return "RHS: thin-film stencil and J v (film.c)"
            if (src == "elastic.c") return "elastic filter and drag mass solve excl. transforms (elastic.c)"
            if (src == "precond.c") return "preconditioner assembly (precond.c)"
            return "other softlevel code (" src ")"
          }
        }
        return "other softlevel code"
      }
      if (leafdso ~ /libc\.so|libm\.so/) return "libc/libm (memcpy; malloc; math)"
      if (leafdso ~ /kernel/) return "kernel (page faults; syscalls)"
      return "other (" leafdso ")"
    }
    function flush(   c) {
      if (!insample) return
      if (comm == "softlevel") { c = classify(); cnt[c] += w; tot += w }
      insample = 0; nf = 0
    }
    /^[^ \t]/ { flush(); comm = $1; w = ($2 + 0 > 0) ? $2 + 0 : 1; insample = 1; nf = 0; next }
    /^[ \t]*$/ { flush(); next }
    {
      line = $0; sub(/^[ \t]+[0-9a-f]+ /, "", line)
      d = ""
      if (match(line, / \([^()]*\)$/)) { d = substr(line, RSTART + 2, RLENGTH - 3); line = substr(line, 1, RSTART - 1) }
      if (d == "inlined") d = ""
      sub(/\+0x[0-9a-f]+$/, "", line)
      nf++; sym[nf] = line; dso[nf] = d
    }
    END {
      flush()
      for (c in cnt) printf "%s,\"%s\",%.0f,%.2f,\n", name, c, cnt[c], 100 * cnt[c] / tot
      printf "%s,\"%s\",%.0f,%.2f,%.3f\n", name, "TOTAL (softlevel process; on-CPU)", tot, 100, tot * 1e-9
    }' | sort -t, -k4,4gr >>"$P/profile.csv"
  rm -f "$P/$name.data"
}

echo "profile,category,count,percent,seconds" >"$P/profile.csv"
echo "profile: perf record, default deck (2048 cells) x $N2048 runs"
prof fig5_2048 "$P/fig5_2048.deck" "$N2048"
echo "profile: perf record, default deck at 16384 cells x $N16384 runs"
prof fig5_16384 "$P/fig5_16384.deck" "$N16384"

# Off-CPU output cost at 16384 cells: wall time inside fsync/fdatasync (strace -w -c).
if command -v strace >/dev/null; then
  strace -f -w -c -o "$P/strace.txt" -e trace=fsync,fdatasync,write,rename,openat \
    "$BIN" run "$P/fig5_16384.deck" -o "$P/out_strace" --force -q >/dev/null 2>&1 || true
  awk -v name=fig5_16384 '$NF ~ /^(fsync|fdatasync|write)$/ && $2 ~ /^[0-9.]+$/ {
      printf "%s,\"syscall %s (wall; strace -w)\",%d,,%.6f\n", name, $NF, $4, $2 }' "$P/strace.txt" >>"$P/profile.csv"
fi
cp "$P/profile.csv" "$OUT"
grep -v '^profile,' "$OUT" | sed 's/^/  /'
