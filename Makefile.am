# biodyn - one non-recursive Makefile for src, tests, bench, man and share.
ACLOCAL_AMFLAGS = -I m4

AM_CPPFLAGS = -I$(top_srcdir)/src -DBIODYN_DATADIR='"$(pkgdatadir)"'
AM_CFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE \
	-Wall -Wextra -Wno-unused-parameter $(OPENMP_CFLAGS)
AM_CXXFLAGS = -std=c++17 -Wall $(EIGEN_CFLAGS) $(OPENMP_CFLAGS)

# ---------------------------------------------------------------- core
# Two libraries, as Lua keeps liblua apart from lua.c.  The numerical
# core (model, response, fit, diagnose, plot, io) never prints, exits or
# reads the terminal, and links without readline and ncurses; the unit
# tests of the core link it alone.  The front end (session, commands,
# REPL, screens) sits on top.  tests/layers.test holds the line: no
# cycle between the files of src/, and no front-end symbol in the core.
noinst_LIBRARIES = libbiodyn_core.a libbiodyn_cli.a
libbiodyn_core_a_SOURCES = \
	src/status.c src/status.h \
	src/util.c src/util_atomic.c src/util.h \
	src/model.c src/model.h \
	src/rotation.c src/rotation.h \
	src/modelfile.c src/modelfile.h \
	src/response.c src/response.h src/response_int.h \
	src/response_batch.c \
	src/response_topo.c src/response_full.c src/response_tree.c \
	src/response_dense.c src/response_axes.c src/response_rot.c \
	src/poles.c src/poles_sens.c src/poles_int.h src/poles.h \
	src/poles_hqr.c src/poles_hqr.h \
	src/response_check.c src/response_check.h \
	src/table.c src/table.h \
	src/dataset.c src/dataset.h \
	src/params.c src/params.h \
	src/selector.c src/selector.h \
	src/rules.c src/rules.h \
	src/ties.c src/ties.h \
	src/objective.c src/objective.h \
	src/noise.c src/noise.h \
	src/fitprob.c src/fitprob.h src/fitmap.h \
	src/fitmap_free.c src/fitmap_sym.c src/fitmap_psd.c src/fitmap_stable.c \
	src/fit.c src/fit.h src/fit_run.c src/joint.c src/joint.h \
	src/joint_starts.c src/joint_cv.c \
	src/search.c src/search.h \
	src/ga.c src/ga.h \
	src/refine_ceres.cc src/refine.h \
	src/residual.c src/residual.h \
	src/extend.c src/extend.h \
	src/diagnose.c src/diagnose.h src/diag_int.h \
	src/diag_score.c src/diag_cand.c src/diag_decide.c src/diag_conf.c \
	src/diag_flex.c \
	src/diag_analyse.c \
	src/resample.c src/resample.h \
	src/poles_ci.c src/poles_ci.h \
	src/band.c src/band.h \
	src/export.c src/export.h \
	src/fitlog.c src/fitlog.h \
	src/curves.c src/curves.h \
	src/plot.h \
	src/plot_gnuplot.c src/plot_int.h \
	src/plot_check.c src/plot_run.c \
	src/plot_layout.c src/plot_layout.h src/plot_layout_int.h \
	src/plot_axis.c src/plot_clip.c
libbiodyn_cli_a_SOURCES = \
	src/interrupt.c src/interrupt.h \
	src/session.c src/session.h \
	src/cmd.h src/cmd_table.c src/cmd_report.c \
	src/cli_report.c src/cli_report.h \
	src/options.c src/options.h \
	src/sessionfile.c src/sessionfile.h \
	src/commands.c src/cmd_undo.c src/cmd_undo.h \
	src/cmd_core.c src/cmd_io.c src/cmd_data.c src/cmd_data.h \
	src/cmd_params.c src/cmd_eval.c \
	src/cmd_settings.c src/cmd_fit.c src/cmd_fits.c src/cmd_diag.c \
	src/cmd_joint.c src/cmd_joint.h src/cmd_joint_int.h \
	src/cmd_differ.c \
	src/cmd_diag_report.c src/cmd_diag_report.h \
	src/cmd_plot.c src/cmd_tui.c \
	src/plot_build.c src/plot_build.h \
	src/undo.c src/undo.h \
	src/results.c src/results.h \
	src/frontend.c src/frontend.h src/repl.c \
	src/tui_fmt.c src/tui_fmt.h \
	src/tui_edit.c src/tui_edit.h \
	src/tui_screen.c src/tui_screen.h \
	src/tui_edit_screen.c \
	src/tui_view.c src/tui_view.h \
	src/tui_monitor.c src/tui_monitor.h

CORE_LIBS = libbiodyn_core.a $(CERES_LIBS) $(LAPACK_LIBS) $(LIBS)
CLI_LIBS = libbiodyn_cli.a libbiodyn_core.a $(CERES_LIBS) $(LAPACK_LIBS) \
	$(READLINE_LIBS) $(NCURSES_LIBS) $(LIBS)

bin_PROGRAMS = biodyn
biodyn_SOURCES = src/main.c
biodyn_LDADD = $(CLI_LIBS)
# Link with the C++ compiler: the Ceres wrapper is C++.
nodist_EXTRA_biodyn_SOURCES = dummy.cxx
biodyn_LDFLAGS = $(OPENMP_CFLAGS)

# ---------------------------------------------------------------- data
# Installed under $(pkgdatadir) with the same folders as in share/.
biodyn_datadir = $(pkgdatadir)/data
dist_biodyn_data_DATA = share/data/mandapuram2012_table1.txt \
	share/data/iso5982_2001_stht_z.txt
biodyn_paramsdir = $(pkgdatadir)/params
dist_biodyn_params_DATA = share/params/table2.txt
biodyn_modelsdir = $(pkgdatadir)/models
dist_biodyn_models_DATA = share/models/paper15.model \
	share/models/giacomin2007_75kg.model \
	share/models/dri_stech_payne1969.model \
	share/models/README
biodyn_examplesdir = $(pkgdatadir)/examples
dist_biodyn_examples_DATA = \
	share/examples/quickstart.bd \
	share/examples/paper-figures.bd \
	share/examples/fit-subject.bd \
	share/examples/population.sh \
	share/examples/slurm-array.sh \
	share/examples/find-biodyn.sh
EXTRA_DIST = README.md .ci/run setup.sh
EXTRA_DIST += \
	bench/diagnose.sh \
	bench/diagnose-cases.sh \
	bench/fit-starts.sh \
	bench/physical.sh \
	docs/diagnose-table1.bd \
	docs/joint-subjects.sh \
	docs/diagnose-segment.bd \
	docs/diagnose-segment.txt \
	docs/diagnose-segment-residuals.png \
	docs/diagnose-segment-compare.png \
	docs/diagnose-table1.png \
	docs/diagnose-table1-residuals.png \
	docs/phase-fit.bd \
	docs/phase-case.txt \
	docs/phase-case-moduli.txt \
	docs/phase-fit.png \
	docs/table1-stable.bd \
	docs/table1-stable.png \
	docs/table1-rotation.bd \
	docs/table1-rotation.png \
	docs/joint-subjects.png

man_MANS = man/biodyn.1
EXTRA_DIST += $(man_MANS)
EXTRA_DIST += docs/paper-panel.png

# ---------------------------------------------------------------- tests
TEST_EXTENSIONS = .test
LOG_DRIVER = env AM_TAP_AWK='$(AWK)' $(SHELL) $(top_srcdir)/build-aux/tap-driver.sh
TEST_LOG_DRIVER = $(LOG_DRIVER)
AM_TESTS_ENVIRONMENT = \
	top_srcdir='$(top_srcdir)'; top_builddir='$(top_builddir)'; \
	BIODYN='$(abs_top_builddir)/biodyn'; \
	BIODYN_SHARE='$(abs_top_srcdir)/share'; \
	export top_srcdir top_builddir BIODYN BIODYN_SHARE;

UNIT_TESTS = \
	tests/unit_util \
	tests/unit_model \
	tests/unit_plot \
	tests/unit_curves \
	tests/unit_ga \
	tests/unit_refine \
	tests/unit_response \
	tests/unit_jacmask \
	tests/unit_poles \
	tests/unit_response_check \
	tests/unit_table \
	tests/unit_dataset \
	tests/unit_params \
	tests/unit_modelfile \
	tests/unit_selector \
	tests/unit_objective \
	tests/unit_noise \
	tests/unit_residual \
	tests/unit_diagnose \
	tests/unit_extend \
	tests/ref_table2 \
	tests/unit_fit \
	tests/unit_ties \
	tests/unit_psd \
	tests/unit_joint \
	tests/unit_tui_edit \
	tests/unit_tui_view \
	tests/unit_tui_monitor \
	tests/unit_faults \
	tests/unit_options
check_PROGRAMS = $(UNIT_TESTS)
# Writes data with a hidden effect for tests/diagnose.test.
check_PROGRAMS += \
	tests/gen_diag
tests_gen_diag_SOURCES = tests/gen_diag.c
tests_gen_diag_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_gen_diag_SOURCES = dummy.cxx
# Tables with hidden effects drawn from random truths, for
# tests/diagnose_cases.test and make bench-diagnose.
check_PROGRAMS += tests/gen_cases
tests_gen_cases_SOURCES = tests/gen_cases.c
tests_gen_cases_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_gen_cases_SOURCES = dummy.cxx
UNIT_LDADD = $(CORE_LIBS)
tests_unit_util_SOURCES = tests/unit_util.c tests/tap.h
tests_unit_util_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_util_SOURCES = dummy.cxx
tests_unit_model_SOURCES = tests/unit_model.c tests/tap.h
tests_unit_model_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_model_SOURCES = dummy.cxx
tests_unit_plot_SOURCES = tests/unit_plot.c tests/tap.h
tests_unit_plot_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_plot_SOURCES = dummy.cxx
tests_unit_curves_SOURCES = tests/unit_curves.c tests/tap.h
tests_unit_curves_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_curves_SOURCES = dummy.cxx
tests_unit_ga_SOURCES = tests/unit_ga.c tests/tap.h
tests_unit_ga_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_ga_SOURCES = dummy.cxx
tests_unit_refine_SOURCES = tests/unit_refine.c tests/tap.h
tests_unit_refine_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_refine_SOURCES = dummy.cxx
tests_unit_response_SOURCES = tests/unit_response.c tests/tap.h
tests_unit_response_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_response_SOURCES = dummy.cxx
tests_unit_response_check_SOURCES = tests/unit_response_check.c tests/tap.h
tests_unit_response_check_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_response_check_SOURCES = dummy.cxx
tests_unit_jacmask_SOURCES = tests/unit_jacmask.c tests/tap.h
tests_unit_jacmask_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_jacmask_SOURCES = dummy.cxx
tests_unit_poles_SOURCES = tests/unit_poles.c tests/tap.h
tests_unit_poles_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_poles_SOURCES = dummy.cxx
tests_unit_table_SOURCES = tests/unit_table.c tests/tap.h tests/testdir.h
tests_unit_table_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_table_SOURCES = dummy.cxx
tests_unit_dataset_SOURCES = tests/unit_dataset.c tests/tap.h
tests_unit_dataset_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_dataset_SOURCES = dummy.cxx
tests_unit_params_SOURCES = tests/unit_params.c tests/tap.h tests/testdir.h
tests_unit_params_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_params_SOURCES = dummy.cxx
tests_unit_modelfile_SOURCES = tests/unit_modelfile.c tests/tap.h \
	tests/testdir.h
tests_unit_modelfile_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_modelfile_SOURCES = dummy.cxx
tests_unit_selector_SOURCES = tests/unit_selector.c tests/tap.h
tests_unit_selector_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_selector_SOURCES = dummy.cxx
tests_unit_noise_SOURCES = tests/unit_noise.c tests/tap.h
tests_unit_noise_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_noise_SOURCES = dummy.cxx
tests_unit_objective_SOURCES = tests/unit_objective.c tests/tap.h
tests_unit_objective_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_objective_SOURCES = dummy.cxx
tests_unit_residual_SOURCES = tests/unit_residual.c tests/tap.h
tests_unit_residual_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_residual_SOURCES = dummy.cxx
tests_unit_diagnose_SOURCES = tests/unit_diagnose.c tests/tap.h
tests_unit_diagnose_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_diagnose_SOURCES = dummy.cxx
tests_unit_joint_SOURCES = tests/unit_joint.c tests/tap.h
tests_unit_joint_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_joint_SOURCES = dummy.cxx
tests_unit_psd_SOURCES = tests/unit_psd.c tests/tap.h tests/testdir.h
tests_unit_psd_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_psd_SOURCES = dummy.cxx
tests_unit_extend_SOURCES = tests/unit_extend.c tests/tap.h
tests_unit_extend_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_extend_SOURCES = dummy.cxx
tests_unit_fit_SOURCES = tests/unit_fit.c tests/tap.h
tests_unit_fit_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_fit_SOURCES = dummy.cxx
tests_unit_ties_SOURCES = tests/unit_ties.c tests/tap.h
tests_unit_ties_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_ties_SOURCES = dummy.cxx
tests_ref_table2_SOURCES = tests/ref_table2.c tests/tap.h
tests_ref_table2_LDADD = $(LAPACK_LIBS) -lm

tests_unit_tui_edit_SOURCES = tests/unit_tui_edit.c tests/tap.h
tests_unit_tui_edit_LDADD = $(CLI_LIBS)
nodist_EXTRA_tests_unit_tui_edit_SOURCES = dummy.cxx
tests_unit_tui_view_SOURCES = tests/unit_tui_view.c tests/tap.h
tests_unit_tui_view_LDADD = $(CLI_LIBS)
nodist_EXTRA_tests_unit_tui_view_SOURCES = dummy.cxx
# Defines write, fsync, rename, link and malloc itself (fault injection).
tests_unit_faults_SOURCES = tests/unit_faults.c tests/tap.h tests/testdir.h
tests_unit_faults_LDADD = $(CLI_LIBS)
nodist_EXTRA_tests_unit_faults_SOURCES = dummy.cxx
tests_unit_options_SOURCES = tests/unit_options.c tests/tap.h
tests_unit_options_LDADD = $(CLI_LIBS)
nodist_EXTRA_tests_unit_options_SOURCES = dummy.cxx
tests_unit_tui_monitor_SOURCES = tests/unit_tui_monitor.c tests/tap.h
tests_unit_tui_monitor_LDADD = $(CLI_LIBS)
nodist_EXTRA_tests_unit_tui_monitor_SOURCES = dummy.cxx

SHELL_TESTS = \
	tests/batch.test \
	tests/docs.test \
	tests/commands.test \
	tests/fit.test \
	tests/repl.test \
	tests/tui_batch.test \
	tests/edit_pty.test \
	tests/edit_small_pty.test \
	tests/interrupt_pty.test \
	tests/repl_bad.test \
	tests/plot.test \
	tests/figclip.test \
	tests/figures.test \
	tests/exports.test \
	tests/undo.test \
	tests/sensor.test \
	tests/session.test tests/datasets.test tests/joint.test \
	tests/session_paths.test \
	tests/options_own.test \
	tests/view_range.test \
	tests/rules.test \
	tests/ties.test \
	tests/monitor_pty.test \
	tests/messages.test \
	tests/complete_pty.test \
	tests/complete_joint_pty.test \
	tests/population.test \
	tests/safety_pty.test \
	tests/history_pty.test \
	tests/plot_pty.test \
	tests/diagnose.test \
	tests/diagnose_cases.test \
	tests/diagnose_hold.test \
	tests/diagnose_share.test \
	tests/gen_conditions.test \
	tests/diagnose_interrupt.test \
	tests/diagnose_conf.test \
	tests/diagnose_flex.test \
	tests/psd.test \
	tests/criteria.test \
	tests/peaks.test \
	tests/resolved.test tests/physical.test \
	tests/fits.test tests/mainjob.test
TESTS = $(UNIT_TESTS) $(SHELL_TESTS)
EXTRA_DIST += tests/setup $(SHELL_TESTS) tests/svgtext.py tests/rng.h
EXTRA_DIST += tests/pty

# ---------------------------------------------------------------- bench
EXTRA_PROGRAMS = \
	bench/bench_model \
	bench/bench_rot \
	bench/bench_fit
bench_bench_model_SOURCES = bench/bench_model.c
bench_bench_model_LDADD = $(CORE_LIBS)
nodist_EXTRA_bench_bench_model_SOURCES = dummy.cxx
bench_bench_rot_SOURCES = bench/bench_rot.c
bench_bench_rot_LDADD = $(CORE_LIBS)
nodist_EXTRA_bench_bench_rot_SOURCES = dummy.cxx
bench_bench_fit_SOURCES = bench/bench_fit.c
bench_bench_fit_LDADD = $(CORE_LIBS)
nodist_EXTRA_bench_bench_fit_SOURCES = dummy.cxx
EXTRA_DIST += \
	bench/README \
	bench/timing.h \
	bench/constrained.sh \
	bench/joint.sh \
	bench/phase-seeds.sh \
	bench/peer_scipy.py \
	bench/peer_psd_scipy.py
CLEANFILES = $(EXTRA_PROGRAMS) bench/fit_trace.txt

.PHONY: bench
bench: bench/bench_model$(EXEEXT) bench/bench_rot$(EXEEXT) bench/bench_fit$(EXEEXT) biodyn$(EXEEXT) tests/gen_diag$(EXEEXT) tests/gen_cases$(EXEEXT)
	./bench/bench_model$(EXEEXT) $(top_srcdir)/share
	./bench/bench_rot$(EXEEXT)
	./bench/bench_fit$(EXEEXT) $(top_srcdir)/share bench/fit_trace.txt
	$(SHELL) $(top_srcdir)/bench/diagnose.sh ./biodyn$(EXEEXT) \
		./tests/gen_diag$(EXEEXT)
	$(SHELL) $(top_srcdir)/bench/fit-starts.sh ./biodyn$(EXEEXT) \
		$(top_srcdir)/share/data/mandapuram2012_table1.txt
	$(SHELL) $(top_srcdir)/bench/constrained.sh ./biodyn$(EXEEXT) \
		$(top_srcdir)/share
	$(SHELL) $(top_srcdir)/bench/joint.sh ./biodyn$(EXEEXT) \
		./tests/gen_cases$(EXEEXT)
	@py=; for c in '$(PYTHON3)' /usr/bin/python3; do \
	  if test -n "$$c" && "$$c" -c 'import numpy, scipy' 2>/dev/null; \
	  then py=$$c; break; fi; \
	done; \
	if test -z "$$py"; then \
	  echo 'peer_scipy: skipped (no python3 with numpy and scipy; Debian: python3-scipy)'; \
	else \
	  "$$py" $(top_srcdir)/bench/peer_scipy.py \
	    $(top_srcdir)/share/data/mandapuram2012_table1.txt \
	    bench/fit_trace.txt $(PEER_BUDGET_S); \
	fi
# The user's diagnosis on 92 generated tables (43 of them under other
# grids, noise, correlated noise or channel sets): the confusion matrix
# overall and per condition, the rate of right verdicts and the time per
# case (about two hours).
bench-diagnose: biodyn$(EXEEXT) tests/gen_cases$(EXEEXT)
	$(SHELL) $(top_srcdir)/bench/diagnose-cases.sh ./biodyn$(EXEEXT) \
		./tests/gen_cases$(EXEEXT)
.PHONY: bench-diagnose
# diagnose confidence= on a null, a segment, a heavier body and two sensor
# resonances with every kind of cause and 20 resamples, and the
# flexible base at the default budget (about 10 minutes).
check-diagnose-conf: biodyn$(EXEEXT) tests/gen_cases$(EXEEXT)
	DIAGNOSE_CONF_CASES='none:1 segment:1 mass:1 sensor:1 sensor:2' \
	DIAGNOSE_CONF_B=20 DIAGNOSE_CONF_KINDS= FLEX_BUDGET=90 \
	    $(MAKE) $(AM_MAKEFLAGS) check \
	    TESTS='tests/diagnose_conf.test tests/diagnose_flex.test'
.PHONY: check-diagnose-conf
# fit seed=1..7 on Table 1 under the default (stable and resolved)
# against constrain none, each pair in one run: J, stability, peaks,
# wall and CPU time and their ratios (some minutes).
BENCH_PHYSICAL_SEEDS = 1 2 3 4 5 6 7
bench-physical: biodyn$(EXEEXT)
	$(SHELL) $(top_srcdir)/bench/physical.sh ./biodyn$(EXEEXT) \
		$(top_srcdir)/share "$(BENCH_PHYSICAL_SEEDS)"
.PHONY: bench-physical
# CPU seconds the peer may spend; keeps make bench to a few minutes.
PEER_BUDGET_S = 90

# ---------------------------------------------------------------- fuzz
# Replay drivers: each fuzz harness built with the normal compiler and a
# main() that feeds it the saved inputs of tests/fuzz/NAME/ (and
# regressions/).  `make fuzz` builds the harnesses with clang and
# libFuzzer and runs each for FUZZ_TIME seconds (tests/fuzz/README).
FUZZ_REPLAYS = \
	tests/fuzz/replay_table \
	tests/fuzz/replay_params \
	tests/fuzz/replay_modelfile \
	tests/fuzz/replay_selector \
	tests/fuzz/replay_cmdline
check_PROGRAMS += $(FUZZ_REPLAYS)
TESTS += $(FUZZ_REPLAYS)
FUZZ_REPLAY_SOURCES = tests/fuzz/replay.c tests/fuzz/fuzz_util.c \
	tests/fuzz/fuzz.h
FUZZ_CPPFLAGS = $(AM_CPPFLAGS) -DFUZZ_SRCDIR='"$(abs_top_srcdir)"'
tests_fuzz_replay_table_SOURCES = $(FUZZ_REPLAY_SOURCES) \
	tests/fuzz/fuzz_table.c
tests_fuzz_replay_table_CPPFLAGS = $(FUZZ_CPPFLAGS) -DFUZZ_NAME='"table"'
tests_fuzz_replay_table_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_fuzz_replay_table_SOURCES = dummy.cxx
tests_fuzz_replay_params_SOURCES = $(FUZZ_REPLAY_SOURCES) \
	tests/fuzz/fuzz_params.c
tests_fuzz_replay_params_CPPFLAGS = $(FUZZ_CPPFLAGS) -DFUZZ_NAME='"params"'
tests_fuzz_replay_params_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_fuzz_replay_params_SOURCES = dummy.cxx
tests_fuzz_replay_modelfile_SOURCES = $(FUZZ_REPLAY_SOURCES) \
	tests/fuzz/fuzz_modelfile.c
tests_fuzz_replay_modelfile_CPPFLAGS = $(FUZZ_CPPFLAGS) \
	-DFUZZ_NAME='"modelfile"'
tests_fuzz_replay_modelfile_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_fuzz_replay_modelfile_SOURCES = dummy.cxx
tests_fuzz_replay_selector_SOURCES = $(FUZZ_REPLAY_SOURCES) \
	tests/fuzz/fuzz_selector.c
tests_fuzz_replay_selector_CPPFLAGS = $(FUZZ_CPPFLAGS) \
	-DFUZZ_NAME='"selector"'
tests_fuzz_replay_selector_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_fuzz_replay_selector_SOURCES = dummy.cxx
tests_fuzz_replay_cmdline_SOURCES = $(FUZZ_REPLAY_SOURCES) \
	tests/fuzz/fuzz_cmdline.c
tests_fuzz_replay_cmdline_CPPFLAGS = $(FUZZ_CPPFLAGS) -DFUZZ_NAME='"cmdline"'
tests_fuzz_replay_cmdline_LDADD = $(CLI_LIBS)
nodist_EXTRA_tests_fuzz_replay_cmdline_SOURCES = dummy.cxx
EXTRA_DIST += \
	tests/fuzz/README \
	tests/fuzz/run.sh \
	tests/fuzz/table \
	tests/fuzz/params \
	tests/fuzz/modelfile \
	tests/fuzz/selector \
	tests/fuzz/cmdline

FUZZ_TIME = 60
FUZZ_JOBS = 1
FUZZ_HARNESSES = table params modelfile selector cmdline
.PHONY: fuzz
fuzz:
	FUZZ_TIME='$(FUZZ_TIME)' FUZZ_JOBS='$(FUZZ_JOBS)' \
	$(SHELL) $(top_srcdir)/tests/fuzz/run.sh '$(abs_top_srcdir)' \
	    '$(abs_top_builddir)' '$(libbiodyn_core_a_SOURCES) $(libbiodyn_cli_a_SOURCES)' \
	    '$(CERES_LIBS) $(LAPACK_LIBS) $(READLINE_LIBS) $(NCURSES_LIBS) $(LIBS)' \
	    $(FUZZ_HARNESSES)

# ---------------------------------------------------------------- robustness
SHELL_TESTS += \
	tests/bad.test
EXTRA_DIST += \
	tests/bad
SHELL_TESTS += \
	tests/signals.test \
	tests/writes.test \
	tests/hostile.test \
	tests/hostile2.test \
	tests/numeric.test \
	tests/limits.test
# The layers: no cycle between the files of src/, a core without the
# front end (README, "Source map").
SHELL_TESTS += tests/layers.test
# Lists the dependency cycles between the files of src/ (none: prints
# nothing), then the files over 800 lines and functions over 150.
.PHONY: cycles
cycles: $(noinst_LIBRARIES)
	@rm -rf cycles.tmp && mkdir cycles.tmp && \
	for l in $(noinst_LIBRARIES); do \
	  (cd cycles.tmp && ar x ../$$l) || exit 1; done; \
	$(SHELL) $(top_srcdir)/tests/cycles.sh cycles.tmp/*.o; st=$$?; \
	rm -rf cycles.tmp; \
	$(SHELL) $(top_srcdir)/tests/longfuncs.sh $(top_srcdir)/src/*.c \
	  $(top_srcdir)/src/*.cc; exit $$st
EXTRA_DIST += tests/cycles.sh tests/longfuncs.sh

# ---------------------------------------------------------------- sanitizers
# The whole suite again in an ASan + UBSan build.  The source tree is
# configured in place, so the build gets its own copy of the distribution
# (make distdir), configured with --enable-sanitizers in build-san/.
SAN_DIR = build-san
.PHONY: check-sanitizers
check-sanitizers:
	rm -rf $(SAN_DIR)
	$(MAKE) $(AM_MAKEFLAGS) distdir distdir=$(SAN_DIR)
	cd $(SAN_DIR) && ./configure -q --enable-sanitizers && \
	    $(MAKE) $(AM_MAKEFLAGS) && \
	    ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
	    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	    DIAGNOSE_CASES='segment:1' BIODYN_SANITIZERS=1 \
	    $(MAKE) $(AM_MAKEFLAGS) check

# ---------------------------------------------------------------- valgrind
# The batch-mode (shell) tests with biodyn under valgrind: no errors, no
# leaks.  Slow runs get longer time limits.
VALGRIND_ENV = BIODYN_REAL='$(abs_top_builddir)/biodyn'; \
	BIODYN='$(abs_top_srcdir)/tests/valgrind-biodyn'; \
	BAD_TIMEOUT=900; SIGNAL_TIMEOUT=600; \
	export BIODYN_REAL BIODYN BAD_TIMEOUT SIGNAL_TIMEOUT;
.PHONY: check-valgrind
check-valgrind: biodyn$(EXEEXT)
	$(MAKE) $(AM_MAKEFLAGS) check TESTS='$(SHELL_TESTS)' \
	    TESTS_ENVIRONMENT="$(VALGRIND_ENV)"
EXTRA_DIST += \
	tests/valgrind-biodyn \
	tests/valgrind.supp

# ---------------------------------------------------------------- models
# Honest poles, the seat-fixed mass and the library of published models.
SHELL_TESTS += \
	tests/poles.test \
	tests/poles_ci.test \
	tests/seatmass.test \
	tests/rotation.test \
	tests/library.test
# Phase columns: the fit that moduli alone cannot tell from its mirror.
SHELL_TESTS += tests/phase.test
UNIT_TESTS += tests/unit_seatmass
tests_unit_seatmass_SOURCES = tests/unit_seatmass.c tests/tap.h
tests_unit_seatmass_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_seatmass_SOURCES = dummy.cxx
UNIT_TESTS += tests/unit_poles_ci
tests_unit_poles_ci_SOURCES = tests/unit_poles_ci.c tests/tap.h
tests_unit_poles_ci_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_poles_ci_SOURCES = dummy.cxx
UNIT_TESTS += tests/unit_rotation
tests_unit_rotation_SOURCES = tests/unit_rotation.c tests/tap.h
tests_unit_rotation_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_rotation_SOURCES = dummy.cxx

# ---------------------------------------------------------------- bands
# Confidence bands on the plotted model curves (plot ... band).
SHELL_TESTS += tests/band.test tests/joint_example.test
UNIT_TESTS += tests/unit_band
tests_unit_band_SOURCES = tests/unit_band.c tests/tap.h
tests_unit_band_LDADD = $(UNIT_LDADD)
nodist_EXTRA_tests_unit_band_SOURCES = dummy.cxx
