# softlevel - elastocapillary levelling of thin viscous films on soft substrates.
#
#   make run      build and run the default deck (inputs/paper_fig5.deck)
#   make test     build and run the Criterion test suite
#   make deps     install the Debian packages the build needs (apt-get, as root)
#   make install  bin/softlevel, the example decks and the man page under
#                 $(DESTDIR)$(PREFIX) (PREFIX=/usr/local; see "install" below)
#
# Every build target depends on `deps`, so a fresh Debian 12 machine needs
# nothing but `make`.  Where the libraries are installed already and there is
# no dpkg or no root (a cluster), `make NO_DEPS=1 ...` skips that step.
# Builds run in parallel on every core (JOBS=N to change it).

CC      ?= cc
BUILD   ?= build
BIN     ?= bin
OPT     ?= -O3
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
MAKEFLAGS += -j$(JOBS)

# Flags from pkg-config for the packages that ship a .pc file, with the Debian
# paths as the fallback; SUNDIALS and SuiteSparse ship none on Debian 12.
pc_cflags = $(shell pkg-config --cflags $(1) 2>/dev/null || echo '$(2)')
pc_libs   = $(shell pkg-config --libs $(1) 2>/dev/null || echo '$(2)')
PC_CFLAGS := $(call pc_cflags,libcjson,-I/usr/include/cjson) $(call pc_cflags,fftw3 inih,)
PC_LIBS   := $(call pc_libs,fftw3,-lfftw3) $(call pc_libs,inih,-linih) \
             $(call pc_libs,libcjson,-lcjson)
KLU_CFLAGS ?= -I/usr/include/suitesparse

# src/LAYER/*.c and include/LAYER/*.h: the layers and what each may include
# are in src/README.md, checked by `make layers` (part of `make test`).
LAYERS  := base model linear input io solve analysis commands
INCLUDES := $(addprefix -Iinclude/,$(LAYERS)) -Iinclude

CFLAGS  += -std=c11 $(OPT) -g -Wall -Wextra -Wpedantic -D_XOPEN_SOURCE=700 -MMD -MP \
           $(INCLUDES) $(KLU_CFLAGS) $(PC_CFLAGS) $(EXTRA_CFLAGS)
LDLIBS  += -lsundials_cvode -lsundials_nvecserial -lsundials_sunlinsolspgmr \
           -lsundials_sunlinsolspfgmr -lsundials_generic -lklu $(PC_LIBS) -ludunits2 \
           -lgsl -lgslcblas -lm -lpthread
TESTLIBS = $(call pc_libs,criterion,-lcriterion) -lsundials_sunlinsolband -lsundials_sunmatrixband

# What each package is for: the solver's libraries, the test framework,
# gnuplot for `plot` and `field`, GNU parallel for `sweep`, procps (pgrep) for
# the sweep test, GSL for `fit` (gsl_multifit_nlinear), man-db for the
# install test's `man -l` of the man page.  Debian's
# libsundials-dev depends on MPI and PETSc, so a
# fresh machine pulls about 250 packages (0.8 GB) for it.
DEBS = libsundials-dev libsuitesparse-dev libfftw3-dev libinih-dev libudunits2-dev \
       libcjson-dev libcriterion-dev libgsl-dev pkg-config gnuplot-nox parallel procps \
       man-db

SRC      := $(wildcard src/*.c src/*/*.c)
CLISRC   := $(filter src/commands/main.c src/commands/cmd_%.c,$(SRC))
LIBSRC   := $(filter-out $(CLISRC),$(SRC))
LIBOBJ   := $(LIBSRC:src/%.c=$(BUILD)/%.o)
TESTSRC  := $(wildcard tests/test_*.c)
TESTOBJ  := $(TESTSRC:tests/%.c=$(BUILD)/tests/%.o) $(BUILD)/tests/support.o
HEADERS  := $(wildcard include/*.h include/*/*.h src/*.h src/*/*.h)

.PHONY: all deps run test clean
.DEFAULT_GOAL := all

all: $(BIN)/softlevel

# Installs only what is missing; silent when everything is there.  The stamp
# depends on the Makefile, so a package added to DEBS is installed on the next
# build.  apt's own output goes to $(BUILD)/deps.log (shown if it fails).
NO_DEPS ?=
deps: $(BUILD)/.deps
$(BUILD)/.deps: Makefile
ifeq ($(NO_DEPS),)
	@mkdir -p $(BUILD); missing=""; for p in $(DEBS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "deps: installing$$missing with apt-get (libsundials-dev brings MPI and PETSc: ~250 packages, 0.8 GB; a few minutes)"; \
	  if [ "$$(id -u)" != 0 ]; then echo "deps: run as root (apt-get), or install them yourself and use make NO_DEPS=1" >&2; exit 1; fi; \
	  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; } \
	    >$(BUILD)/deps.log 2>&1 || { tail -20 $(BUILD)/deps.log >&2; echo "deps: apt-get failed (full log: $(BUILD)/deps.log)" >&2; exit 1; }; \
	  echo "deps: done"; \
	fi
endif
	@mkdir -p $(BUILD) && touch $@

$(BUILD)/%.o: src/%.c | $(BUILD)/.deps
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/tests/%.o: tests/%.c | $(BUILD)/.deps
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(BIN)/softlevel: $(LIBOBJ) $(CLISRC:src/%.c=$(BUILD)/%.o)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) $(LDFLAGS) $^ -o $@ $(LDLIBS)

$(BUILD)/test_all: $(LIBOBJ) $(TESTOBJ)
	$(CC) $(CFLAGS) $(LDFLAGS) $^ -o $@ $(TESTLIBS) $(LDLIBS)

run: $(BIN)/softlevel
	./$(BIN)/softlevel run inputs/paper_fig5.deck --force

# The tests run decks through bin/softlevel too, so both are built.  Before
# them: no file of the deck module calls back into deck.c (on the objects).
test: layers $(BUILD)/test_all $(BIN)/softlevel
	@sh tests/layers/deck_calls.sh $(BUILD)
	./$(BUILD)/test_all --jobs=2

# The include rule between the layers of src/README.md (tests/layers/check.sh),
# and sl_params used as the small struct it is (tests/layers/params.sh).
.PHONY: layers
layers:
	@sh tests/layers/check.sh $(LAYERS)
	@sh tests/layers/params.sh

clean:
	rm -rf $(BUILD) $(BIN)

# The header dependencies the compiler wrote (-MMD -MP).
-include $(LIBOBJ:.o=.d) $(CLISRC:src/%.c=$(BUILD)/%.d) $(TESTOBJ:.o=.d)

# Verification against the paper's linear Fourier solutions (not part of
# `make test`; about half a minute here): grid convergence of the linearised
# elastic and rigid runs, the nonlinear model as h2/h0 -> 0, and the
# Stokes-elastic solution as h0 -> 0.  Writes output/verify/verify.md and
# PNG plots; fails when an observed order or the h2/h0 slope is off.
.PHONY: verify
verify: $(BIN)/softlevel
	bash tests/verify/verify.sh

# The error estimate of [solver] accuracy against the true error (not part of
# `make test`, which has a small version; about 8 minutes here): runs of
# inputs/paper_fig5.deck and two hard decks with accuracy, each against a run
# on 8x its cells at rtol 1e-10; fails unless every estimate is within a factor
# of 3 of the true error and the true error meets the accuracy.  Writes
# output/verify/accuracy.md.  ACC_CASES="deck:X ..." chooses the cases,
# ACC_ORDER the orders (default "2 4": every case with each).
.PHONY: verify-accuracy
verify-accuracy: $(BIN)/softlevel
	ACC_CASES='$(ACC_CASES)' ACC_ORDER='$(ACC_ORDER)' bash tests/verify/accuracy.sh

# The paper regenerated (not part of `make test`; a few minutes on 2 cores): every deck and
# sweep of inputs/paper/ through `softlevel sweep --jobs 2`, the figures docs/paper/*.png and
# docs/paper.md, written from the runs (docs/paper/gen.sh; runs in build/paper/).
# PAPER_REUSE=1 redraws and rewrites from the runs already there.
.PHONY: paper
paper: $(BIN)/softlevel
	PAPER_REUSE='$(PAPER_REUSE)' bash docs/paper/gen.sh $(BIN)/softlevel

# Benchmark (not a test; nothing fails on a slow machine): bench/bench.sh regenerates
# bench/results.csv, bench/*.png, bench/profile.csv and docs/performance.md: work-precision
# of order 2, order 4 and softlevel 0.1.0 (built from this repository's history into
# build/v0.1.0-src; skipped in a shallow clone), cost, memory and Krylov/Newton up to
# 262144 cells, the targets of issue 13.  About 25 min on 2 cores.
#   make bench                  BENCH_REPS timed runs per point (default 5, 3, 2: see bench.sh)
#   make bench BENCH_QUICK=1    smoke version (fewer points, 2 runs, coarse references)
#   make bench BENCH_ONLY=physics   only the set-aside physics (bench/physics.sh), all in build/bench
BENCH_REPS  ?=
BENCH_ONLY  ?=
BENCH_QUICK ?= 0
.PHONY: bench
# sl_err links the library: its error is compare's (sl_compare_finer)
$(BUILD)/sl_err: bench/sl_err.c $(LIBOBJ) | $(BUILD)/.deps
	$(CC) $(CFLAGS) $(LDFLAGS) $^ -o $@ $(LDLIBS)

# the pseudo-spectral peer (bench/spectral.c): the library reads its deck and
# gives the Green's functions; SUNDIALS' band and dense solvers do its Newton
$(BUILD)/spectral: bench/spectral.c $(LIBOBJ) | $(BUILD)/.deps
	$(CC) $(CFLAGS) $(LDFLAGS) $^ -o $@ -lsundials_sunlinsolband -lsundials_sunmatrixband \
	  -lsundials_sunlinsoldense -lsundials_sunmatrixdense $(LDLIBS)

bench: $(BIN)/softlevel $(BUILD)/sl_err $(BUILD)/spectral $(BUILD)/test_all
	BIN='$(CURDIR)/$(BIN)/softlevel' ERR='$(CURDIR)/$(BUILD)/sl_err' \
	  SPECTRAL='$(CURDIR)/$(BUILD)/spectral' TESTS='$(CURDIR)/$(BUILD)/test_all' BENCH_REPS='$(BENCH_REPS)' \
	  BENCH_QUICK='$(BENCH_QUICK)' BENCH_ONLY='$(BENCH_ONLY)' BENCH_WORK='$(CURDIR)/$(BUILD)/bench' bash bench/bench.sh

# ---------------------------------------------------------------- hard cases, fuzzing, tools
#
#   make stress     the numerical hard cases (inputs/hard/*.deck) at N, 2N, 4N
#                   cells with their checks and a table (tests/stress/stress.sh);
#                   a few minutes, sequential; WALL_SHEAR=off|linear|nonlinear
#                   runs them all with that [model] wall_shear; then the output
#                   directory contract under real kills, pipes and (as root) a
#                   full tmpfs (tests/stress/output.sh, `make stress-output`);
#                   then sweeps killed and stopped at random moments of real
#                   runs (tests/stress/sweep_kill.sh)
#   make fuzz       libFuzzer on sl_deck_load for FUZZ_SECONDS (default 600),
#                   seeded with inputs/*.deck and tests/decks/bad/*; crashers
#                   go to build-fuzz/artifacts/ (make them tests/decks/fuzz/ files)
#   make sanitize   the test suite and bin/softlevel built with ASan + UBSan into
#                   build-san/ and run there
#   make valgrind   a short run (256 cells, 3 outputs) of bin/softlevel under
#                   valgrind --leak-check=full, which must be clean
.PHONY: stress stress-output fuzz sanitize valgrind

WALL_SHEAR ?=
CURVATURE ?=
stress: $(BIN)/softlevel
	BIN=$(BIN) WALL_SHEAR=$(WALL_SHEAR) CURVATURE=$(CURVATURE) sh tests/stress/stress.sh
	BIN=$(BIN) sh tests/stress/output.sh
	BIN=$(BIN) bash tests/stress/sweep_kill.sh

stress-output: $(BIN)/softlevel
	BIN=$(BIN) sh tests/stress/output.sh

FUZZ_SECONDS ?= 600
FUZZ_CC      ?= clang
FUZZ_DIR     := build-fuzz
# The deck module's sources (src/input/deck.c says which file does what) and what
# they call: the fuzzer links exactly these, so a new deck file goes here.
DECK_SRC := $(wildcard src/input/deck*.c) src/model/grid_error.c src/base/text.c src/base/error.c \
            src/base/format.c
$(FUZZ_DIR)/fuzz_deck: tests/fuzz/fuzz_deck.c $(DECK_SRC) $(HEADERS) | $(BUILD)/.deps
	@mkdir -p $(FUZZ_DIR)
	$(FUZZ_CC) -std=c11 -g -O1 -D_XOPEN_SOURCE=700 $(INCLUDES) \
	  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
	  tests/fuzz/fuzz_deck.c $(DECK_SRC) -o $@ -linih -ludunits2 -lm

# The working corpus (build-fuzz/corpus) grows between runs; the seeds are
# read only.  -max_len: decks are small; -timeout: a deck taking 5 s is a bug.
fuzz: $(FUZZ_DIR)/fuzz_deck
	@mkdir -p $(FUZZ_DIR)/corpus $(FUZZ_DIR)/artifacts
	LSAN_OPTIONS=suppressions=tests/fuzz/lsan.supp ./$(FUZZ_DIR)/fuzz_deck -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=2048 -timeout=5 \
	  -max_len=4096 -dict=tests/fuzz/deck.dict -print_final_stats=1 \
	  -artifact_prefix=$(FUZZ_DIR)/artifacts/ $(FUZZ_DIR)/corpus tests/decks/bad inputs

# A separate build directory, so the sanitized objects never mix with build/.
# detect_leaks: LeakSanitizer runs at exit of every test process.
SAN_FLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
sanitize:
	$(MAKE) BUILD=build-san BIN=build-san/bin OPT=-O1 EXTRA_CFLAGS="$(SAN_FLAGS)" \
	  LDFLAGS="$(SAN_FLAGS)" build-san/test_all build-san/bin/softlevel
	rm -rf build-san/test-bin && mkdir -p build-san/test-bin
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	SOFTLEVEL_BIN=build-san/bin/softlevel ./build-san/test_all --jobs=2

# UDUNITS-2 keeps ~2 KB of its unit tables reachable through static pointers
# after ut_free_system ("possibly lost"): tests/valgrind.supp suppresses only
# those, by their allocation stack in libudunits2.
VALGRIND_DIR := build/valgrind
valgrind: $(BIN)/softlevel
	@command -v valgrind >/dev/null || { echo "valgrind: not installed" >&2; exit 1; }
	@mkdir -p $(VALGRIND_DIR)
	sed 's/^cells *=.*/cells = 256/; s/^outputs *=.*/outputs = 1 s, 100 s, 1e4 s/' \
	  inputs/paper_fig5.deck > $(VALGRIND_DIR)/short.deck
	valgrind --error-exitcode=1 --leak-check=full --show-leak-kinds=definite,indirect,possible \
	  --errors-for-leak-kinds=definite,indirect,possible --suppressions=tests/valgrind.supp \
	  ./$(BIN)/softlevel run $(VALGRIND_DIR)/short.deck -o $(VALGRIND_DIR)/out --force -q

# ---------------------------------------------------------------- install
#
#   make install [PREFIX=/usr/local] [DESTDIR=]
#       bin/softlevel            -> $(DESTDIR)$(PREFIX)/bin/softlevel
#       inputs/ (the example decks and the data they name, same layout, so
#       their relative paths still resolve)
#                                -> $(DESTDIR)$(PREFIX)/share/softlevel/inputs/
#       the man page softlevel(1) from the help (docs/reference/man.sh)
#                                -> $(DESTDIR)$(PREFIX)/share/man/man1/softlevel.1
#   make uninstall               removes them
#   make man                     only the man page, build/softlevel.1
# `softlevel run NAME` finds NAME.deck among the installed examples (the
# executable's ../share/softlevel/inputs/) when it is not a file here.
# A sweep's jobs call the absolute path of the softlevel that made the sweep,
# so install first and sweep with the installed one.
PREFIX  ?= /usr/local
DESTDIR ?=
SHAREDIR = $(PREFIX)/share/softlevel
MANDIR   = $(PREFIX)/share/man/man1
.PHONY: install uninstall man
man: $(BUILD)/softlevel.1
$(BUILD)/softlevel.1: $(BIN)/softlevel docs/reference/man.sh
	sh docs/reference/man.sh $(BIN)/softlevel > $@.tmp && mv $@.tmp $@

install: $(BIN)/softlevel $(BUILD)/softlevel.1
	install -d '$(DESTDIR)$(PREFIX)/bin' '$(DESTDIR)$(MANDIR)' '$(DESTDIR)$(SHAREDIR)/inputs'
	install -m 0755 $(BIN)/softlevel '$(DESTDIR)$(PREFIX)/bin/softlevel'
	install -m 0644 $(BUILD)/softlevel.1 '$(DESTDIR)$(MANDIR)/softlevel.1'
	cd inputs && find . -type d -exec install -d '$(DESTDIR)$(SHAREDIR)/inputs/{}' ';' && \
	  find . -type f -exec install -m 0644 '{}' '$(DESTDIR)$(SHAREDIR)/inputs/{}' ';'

uninstall:
	rm -f '$(DESTDIR)$(PREFIX)/bin/softlevel' '$(DESTDIR)$(MANDIR)/softlevel.1'
	rm -rf '$(DESTDIR)$(SHAREDIR)'

# A real one-node Slurm (Debian's slurm-wlm and munge, installed if missing;
# root) on this host with a generated slurm.conf, every file in a temporary
# directory: a sweep's job array is submitted, waited for, collected and
# compared with the same sweep run locally, then resumed (tests/slurm/slurm.sh;
# about 20 s; not part of `make test`).
.PHONY: test-slurm
test-slurm: $(BIN)/softlevel
	bash tests/slurm/slurm.sh '$(CURDIR)/$(BIN)/softlevel'

# The fit's seeds study of issue 19 (not part of `make test`, which runs 3 seeds on 256 cells;
# about a minute here): 20 noise seeds of synthetic scans, linear (the cosine-series solution of
# the linearised deck) and nonlinear (a run on 4x the cells), fitted on 512 cells; fails unless
# eta and mu are within 3 standard errors in 19 of 20 seeds and the reported standard error is
# within a factor 1.5 of the spread over the seeds.  Writes output/verify/fit.md.
.PHONY: verify-fit
verify-fit: $(BUILD)/test_all $(BIN)/softlevel
	@mkdir -p output/verify && rm -f output/verify/fit.md
	SL_FIT_SEEDS=20 SL_FIT_CELLS=512 SL_FIT_REPORT=output/verify/fit.md \
	  ./$(BUILD)/test_all --filter 'fit/*synthetic*' --jobs=2
	@cat output/verify/fit.md

# The committed pictures of the manual, from runs in $(BUILD)/figures/ (not part of
# `make test` or `make docs`; a few seconds): docs/plot_fig5.png, `softlevel plot` of the
# default deck, shown in docs/reference/cli.md.  Recipes in the pages write into output/.
.PHONY: figures
figures: $(BIN)/softlevel
	./$(BIN)/softlevel run inputs/paper_fig5.deck -o $(BUILD)/figures/paper_fig5 --force -q
	./$(BIN)/softlevel plot $(BUILD)/figures/paper_fig5 -o docs/plot_fig5.png

# docs/reference/deck.md from the key table of `softlevel --help` (docs/reference/gen.sh);
# tests/test_docs.c fails when the committed page differs from what the script writes.
.PHONY: docs
docs: $(BIN)/softlevel
	sh docs/reference/gen.sh $(BIN)/softlevel > docs/reference/deck.md.tmp
	mv docs/reference/deck.md.tmp docs/reference/deck.md
