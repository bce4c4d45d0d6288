# tricept-nb: every target works on a fresh clone with Python 3.11, 3.12 or 3.13, make and git.
SHELL := /bin/bash
# The newest supported Python on PATH, unless PYTHON= names one. Each is run, not just looked up:
# pyenv puts a shim on PATH for every version it holds, even those it will not start.
PYTHON ?= $(shell for p in python3.13 python3.12 python3.11; do $$p -c '' 2>/dev/null && { echo $$p; break; }; done)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
BUILD := build
NOTEBOOKS := $(sort $(wildcard notebooks/*.ipynb))
# The chapters in book order; the reproduction report (15) reads the other chapters' results from
# the cache, so it runs after them (it would otherwise compute them a second time beside them).
REPORT := $(BUILD)/notebooks/15_report.ipynb
# The chapter that takes longest (chapter 4: newrb's neuron-by-neuron fits, about 6 min) starts
# first, so that it does not run alone at the end; make test's phase table shows each chapter's time.
LONGEST := $(BUILD)/notebooks/04_rbf.ipynb
# The other chapters then longest first (by their times in make test's phase table), so that the
# short ones fill the two job slots at the end and both end together; a chapter not listed here
# runs after these, the report last.
BY_LENGTH := 09_forward_kinematics 08_baselines 03_mlp 07_geometry 02_data 13_compiled_speed 11_conditioning \
  14_motion 12_learning_curves 06_speed 10_what_the_paper_ran 01_kinematics 05_errors
ALL_EXECUTED := $(patsubst notebooks/%,$(BUILD)/notebooks/%,$(NOTEBOOKS))
BY_LENGTH_EXECUTED := $(filter $(ALL_EXECUTED),$(patsubst %,$(BUILD)/notebooks/%.ipynb,$(BY_LENGTH)))
EXECUTED := $(filter $(LONGEST),$(ALL_EXECUTED)) $(BY_LENGTH_EXECUTED) \
  $(filter-out $(LONGEST) $(BY_LENGTH_EXECUTED),$(ALL_EXECUTED))
# Tiny matrices: a multithreaded BLAS is slower than one thread on two cores.
export OMP_NUM_THREADS := 1
export OPENBLAS_NUM_THREADS := 1
export MKL_NUM_THREADS := 1
export PYDEVD_DISABLE_FILE_VALIDATION := 1
# Bytecode is kept, in the venv and beside the package's own modules (both ignored by git), even
# where the environment asks Python not to write it (as many container images do): every process
# would otherwise compile again each module it imports (a chapter's imports take 9.3 s instead of
# 2.5 s).
unexport PYTHONDONTWRITEBYTECODE
# RERUN=1: execute every notebook, build the book and run every check, whatever ran before.
export RERUN
# $(call begin,NAME) and $(call end,NAME): recipe lines that record when a phase of make test
# started and ended (build/phases/NAME.start, .end), for the table it prints at its end
# (tests/phases.py). A phase that fails keeps no end.
PHASES := $(BUILD)/phases
begin = @mkdir -p $(PHASES) && date +%s.%N > $(PHASES)/$(1).start
end = @date +%s.%N > $(PHASES)/$(1).end
# $(call cpu,start) and $(call cpu,end): the CPU counters of the whole machine (/proc/stat's first
# line, where there is one) when make test starts and ends; the table reports the core-seconds
# busy, idle and stolen by a virtual machine's host between them.
cpu_line = head -1 /proc/stat > $(PHASES)/test.cpu.$(1) 2>/dev/null || true
cpu = @$(call cpu_line,$(1))

.PHONY: install test test-steps test-unit test-wheel test-outputs test-readme test-book-render test-lab test-book-checks test-browser-check unit notebooks nbval book book-render book-checks browser-check figures bench variants readme lint lab clean FORCE

install: $(STAMP)

# uv (pinned, from the same registry as the rest) installs environment.txt: it resolves, fetches
# and unpacks the 1.2 GB in parallel, in about 4 s on two cores where pip 26 takes 25 s (the
# venv's pip 23.2, twice that). It also brings the venv a current pip, for the wheel test and for
# anyone who uses pip there. It reads no pip.conf: where only pip's configuration reaches the
# packages (a private mirror), make install INSTALLER=pip installs with pip as before. Neither
# byte-compiles at install (pip would compile all 12 400 files, 77 s on one core): a module is
# compiled when it is first imported and its bytecode kept (PYTHONDONTWRITEBYTECODE is unset for
# every command of this Makefile, above), so that only the modules that run, about 3 500, are
# compiled, once.
UV_VERSION := 0.13.15
PIP_VERSION := 26.3.1
INSTALLER ?= uv
PIP_INSTALL = $(BIN)/python -m pip install --quiet --disable-pip-version-check --no-compile
ifeq ($(INSTALLER),pip)
INSTALL = $(PIP_INSTALL)
else
INSTALL = $(BIN)/uv pip install --quiet --python $(BIN)/python
endif
# The venv is made without pip (ensurepip's pip and setuptools take 4 s, compiled); uv comes from
# the pip of the Python that made the venv where it has one, else from a pip put into the venv.
# pip's editable install gets a second --quiet: pip 26 passes on setuptools' warning that it is
# editable.
VENV_PIP = { $(BIN)/python -m pip --version >/dev/null 2>&1 || $(BIN)/python -m ensurepip --default-pip >/dev/null; }
# The uv binary is kept in the user's cache (beside the wheel test's environments), one per
# version and machine type, and a fresh clone's venv takes a copy of it once it has run and
# named this version: fetching it with pip takes about 3 s, most of it the download, which pip
# repeats for each venv where it keeps no cache; the copy takes milliseconds (tests/test_install.py).
UV_KEPT = "$${XDG_CACHE_HOME:-$$HOME/.cache}/tricept-nb/uv-$(UV_VERSION)-$$(uname -m)"
FETCH_UV = $(PYTHON) -m pip --python $(BIN)/python install --quiet --disable-pip-version-check --no-compile uv==$(UV_VERSION) \
  || { $(VENV_PIP) && $(PIP_INSTALL) uv==$(UV_VERSION); }
KEEP_UV = { { mkdir -p $(UV_KEPT) && cp $(BIN)/uv $(UV_KEPT)/uv.$$$$ && mv $(UV_KEPT)/uv.$$$$ $(UV_KEPT)/uv; } 2>/dev/null || true; }
GET_UV = { $(UV_KEPT)/uv --version 2>/dev/null | grep -q "^uv $(UV_VERSION) " && cp $(UV_KEPT)/uv $(BIN)/uv; } \
  || { $(FETCH_UV) && $(KEEP_UV); }
$(STAMP): environment.txt constraints.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -c '' 2>/dev/null || { echo "need python3.13, 3.12 or 3.11 on PATH (or make PYTHON=...)"; exit 1; }
	@case "$(INSTALLER)" in uv|pip) ;; *) echo "INSTALLER=$(INSTALLER): must be uv or pip"; exit 1;; esac
	$(call begin,install)
	test -x $(BIN)/python || $(PYTHON) -m venv --without-pip $(VENV)
	$(if $(filter pip,$(INSTALLER)),$(VENV_PIP) && $(PIP_INSTALL) pip==$(PIP_VERSION),$(GET_UV))
	$(INSTALL) pip==$(PIP_VERSION) -r environment.txt -c constraints.txt
	$(INSTALL) $(if $(filter pip,$(INSTALLER)),--quiet) --no-deps --no-build-isolation -e .
	$(BIN)/python -m tricept_nb.pipeline.kernel --install >/dev/null
	touch $(STAMP)
	$(call end,install)

unit: install
	$(BIN)/python -m pytest tests

# The chapters' kernels (and those of the tests and the JupyterLab check) are forked by a server
# that has imported numpy, pandas, scipy, scikit-learn, IPython and the package once
# (tricept_nb.pipeline.kernel --serve): about 2 s of a core saved per kernel. It serves only
# requests from the same interpreter, environment and package sources; others start as usual.
KERNEL_SERVER = $(BIN)/python -Xfrozen_modules=off -m tricept_nb.pipeline.kernel --serve --

# Re-execute every notebook with papermill into build/notebooks, regenerating build/figures.
# Each chapter's runner is forked by the kernel server too (it is started with the server's
# interpreter flags): its papermill, nbclient and jupyter_client are imported once, not fifteen times.
# Two at a time. A notebook whose inputs (itself, the package, the pinned environment, the
# figures its last run wrote) are those of its last successful run is not executed again
# (tricept_nb.pipeline.run --skip-unchanged); RERUN=1 executes every one.
notebooks: install
	@mkdir -p $(BUILD)/notebooks
	@$(KERNEL_SERVER) $(MAKE) --no-print-directory -j2 $(EXECUTED)

$(BUILD)/notebooks/%.ipynb: notebooks/%.ipynb FORCE
	$(call begin,notebook-$*)
	@echo "run $< -> $@"
	@mkdir -p $(@D) && $(BIN)/python -Xfrozen_modules=off -m tricept_nb.pipeline.run $< $@ -k python3 --timeout 900 $(if $(RERUN),,--skip-unchanged) \
	  2>&1 | grep -v -E "Kernel is running over TCP|^$$"; test $${PIPESTATUS[0]} -eq 0
	$(call end,notebook-$*)

# The report after every other chapter (it reads their results).
$(REPORT): $(filter-out $(REPORT),$(EXECUTED))

FORCE:

figures: notebooks
	@ls $(BUILD)/figures

# nbval re-executes each notebook and compares its outputs with the committed ones, one notebook
# per job, as many at once as there are cores (each job mostly waits on its kernel).
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
NBVAL := $(patsubst notebooks/%.ipynb,nbval-%,$(NOTEBOOKS))
nbval: install
	@$(MAKE) --no-print-directory -j$(JOBS) $(NBVAL)

nbval-%: FORCE
	@$(BIN)/python -m pytest -p no:cacheprovider -p nbval --nbval notebooks/$*.ipynb --nbval-sanitize-with notebooks/sanitize.cfg \
	  -q --no-header 2>&1 | sed "s|^|$*: |"; test $${PIPESTATUS[0]} -eq 0

# Render the executed notebooks from build/notebooks (run `make notebooks` first). The book is
# built from scratch, unless its last build succeeded from the same sources: every file under
# book/ (the executed chapters copied in), the package (autodoc), the environment and the flags.
# Under make test it is forked by the kernel server (FORK), with the package and its libraries
# imported, as autodoc imports them: 18.5 s instead of 23-26, the same HTML; alone, as usual.
BOOK_STAMP := book/_build/.sources.sha256
book-render: install
	@test -n "$$(ls $(BUILD)/notebooks/*.ipynb 2>/dev/null)" || { echo "no executed notebooks: run make notebooks"; exit 1; }
	@rm -rf book/chapters && mkdir -p book/chapters
	cp $(EXECUTED) book/chapters/
	@key=$$({ echo "$(JB_FLAGS)"; find book tricept_nb -path book/_build -prune -o -name __pycache__ -prune \
	    -o -type f -print | LC_ALL=C sort | xargs sha256sum; sha256sum environment.txt constraints.txt pyproject.toml; } | sha256sum); \
	if [ -z "$(RERUN)" ] && [ "$$(cat $(BOOK_STAMP) 2>/dev/null)" = "$$key" ]; then \
	  echo "book: built from the same sources before, not built again (RERUN=1 rebuilds)"; \
	else rm -rf book/_build && $(FORK) book -- build book $(JB_FLAGS) && echo "$$key" > $(BOOK_STAMP); fi

book: notebooks
	@$(MAKE) --no-print-directory book-render JB_FLAGS=--quiet
	@echo "The book is at $(CURDIR)/book/_build/html/index.html"

# make test: the notebooks -> their outputs -> README -> book -> its checks, and beside them
# the JupyterLab check and the unit tests (they share nothing); at its end, also when a step
# failed, a table of its phases with their wall seconds (tests/phases.py). Each check runs once
# per set of inputs, as a build system caches test results (tests/once.py: the working tree,
# the build outputs it reads, the environment): a check whose inputs have not changed since it
# passed says so and is not run again, nor is an unchanged notebook executed or an unchanged
# book built. RERUN=1 runs all. The notebooks run once; their outputs are compared with the
# committed ones as nbval compares them (tests/outputs_check.py), without executing them a
# second time.
ONCE = $(BIN)/python tests/once.py
test:
	@rm -rf $(PHASES)
	$(call begin,test)
	$(call cpu,start)
	@$(MAKE) --no-print-directory install
	@$(KERNEL_SERVER) $(MAKE) --no-print-directory -j2 test-steps || { $(call cpu_line,end); $(BIN)/python -S tests/phases.py; exit 1; }
	$(call end,test)
	$(call cpu,end)
	@$(BIN)/python -S tests/phases.py
	@echo "make test: all checks passed"
	@test -n "$(CHROMIUM)" || echo "make test: but the browser checks of the book were SKIPPED (no Chromium)"

# make test's steps, on two job slots: the longest chapter and the unit tests first, then the
# other chapters as slots free; the report (it reads the other chapters' results) -> book ->
# browser check, the longest chain, with the JupyterLab check (it runs chapter 1 live from its
# source) beside the report, the outputs comparison and the README check after it, beside the
# book, and the book's HTML checks beside the browser check. These orderings hold only within make test:
# each step also runs alone (make test-lab, ...).
ifneq ($(filter test-steps,$(MAKECMDGOALS)),)
test-lab: $(filter-out $(REPORT),$(EXECUTED))
test-book-render test-outputs test-readme: $(EXECUTED)
test-browser-check test-book-checks: test-book-render
# After the JupyterLab check, on its slot: when the book is built, the browser check takes the
# free slot at once, not after them.
test-outputs test-readme: test-lab
# After the unit tests: where they outlast the chapters (RERUN=1, the chapters' results cached),
# the book takes the slot the chapters free, and the JupyterLab check the unit tests' slot.
test-lab: test-unit
# The wheel's test (it builds and installs the wheel: about 9 s of a core) on the slot that the
# checks after the JupyterLab check leave free while the book builds, not before the chapters.
test-wheel: test-readme
endif
test-steps: $(LONGEST) test-unit test-browser-check test-book-checks test-outputs test-readme test-lab test-wheel

# make test's unit tests: all of tests/, the wheel's test as a step of its own (test-wheel).
# They start in a process of their own, beside chapter 4 from the first second: forked by the
# kernel server, they would wait, as chapter 4 does, for its imports (one core, about 10 s on a
# fresh clone, where the bytecode is compiled), with the other core idle.
UNIT_LATE := tests/test_wheel.py
test-unit: install
	$(call begin,unit)
	@$(ONCE) unit -- $(BIN)/python -m pytest tests $(addprefix --deselect ,$(UNIT_LATE))
	$(call end,unit)

test-wheel: install
	$(call begin,wheel)
	@$(ONCE) wheel -- $(BIN)/python -m pytest -q -p no:cacheprovider $(UNIT_LATE)
	$(call end,wheel)

test-outputs: install
	$(call begin,outputs)
	@$(ONCE) outputs --input $(BUILD)/notebooks -- $(BIN)/python -m pytest -q -p no:cacheprovider tests/outputs_check.py
	$(call end,outputs)

# The README check is forked by the kernel server (FORK), with numpy, pandas, scipy and the
# package imported: 1.9 s of a core instead of 4.5; without a server it runs as usual.
FORK = $(BIN)/python -Xfrozen_modules=off -m tricept_nb.pipeline.kernel --fork
test-readme: install
	$(call begin,readme)
	@$(ONCE) readme --input $(BUILD)/notebooks -- $(FORK) readme -- --check
	$(call end,readme)

test-book-render: install
	$(call begin,book)
	@$(MAKE) --no-print-directory book-render JB_FLAGS="-W -n --keep-going --quiet"
	$(call end,book)

test-lab: install
	$(call begin,lab)
	@$(if $(LAB_CHROMIUM),CHROMIUM="$(LAB_CHROMIUM)" $(ONCE) lab --stat $(LAB_CHROMIUM) --,) $(BIN)/python -m pytest -q -p no:cacheprovider tests/lab_check.py
	$(call end,lab)

test-book-checks: install
	$(call begin,book-checks)
	@$(ONCE) book-checks --input book/_build/html -- $(BOOK_CHECKS)
	$(call end,book-checks)

# Without a Chromium, browser-check's message. Named through a variable: a recipe line that names
# $(MAKE) itself runs even under make -n, and would run the check.
BROWSER_CHECK_ALONE = $(MAKE) --no-print-directory browser-check
test-browser-check: install
	$(call begin,browser)
	@$(if $(CHROMIUM),CHROMIUM="$(CHROMIUM)" $(ONCE) browser --input book/_build/html --stat $(CHROMIUM) -- $(BROWSER_CHECK),\
	  $(BROWSER_CHECK_ALONE))
	$(call end,browser)

# The built book's HTML (tests/book_checks.py), beside the browser check below.
BOOK_CHECKS = $(BIN)/python -m pytest -q -p no:cacheprovider tests/book_checks.py
BROWSER_CHECK = $(BIN)/python -m pytest -q -p no:cacheprovider tests/browser_check.py
book-checks: install
	$(BOOK_CHECKS)

# Every page of the built book in headless Chromium, offline, at 1280 px (tests/browser_check.py):
# MathJax and JavaScript errors, requests off the machine, broken images, cut-off equations and
# tables, the report's verdicts on screen. Screenshots of every page go to build/screenshots/.
# Chromium's headless shell first where installed (tests/browser_check.py: BROWSERS), a quarter
# less CPU for the same pages; the JupyterLab check prefers the browser itself.
first_on_path = $(shell for c in $(1); do command -v $$c && break; done)
CHROMIUM ?= $(call first_on_path,chromium-headless-shell chromium chromium-browser google-chrome)
LAB_BROWSERS = chromium chromium-browser google-chrome chromium-headless-shell
LAB_CHROMIUM ?= $(if $(filter command line environment,$(origin CHROMIUM)),$(CHROMIUM),$(call first_on_path,$(LAB_BROWSERS)))
browser-check: install
	@if [ -z "$(CHROMIUM)" ]; then \
	  echo "make test: browser checks SKIPPED: no Chromium on PATH. Get them with 'apt-get install chromium chromium-headless-shell'" \
	    "(Debian/Ubuntu) or 'make test CHROMIUM=/path/to/chromium'."; \
	else CHROMIUM="$(CHROMIUM)" $(BROWSER_CHECK); fi

bench: install
	$(BIN)/python benchmarks/run_all.py

# Every chapter again under other CPUs' numerics (OpenBLAS kernels, numpy without AVX-512 or
# AVX2, libm without FMA), each in build/variants/NAME, compared with the committed outputs as
# make test compares them; prints what each cell needed (tests/variants.py). About 6 min a
# variant on two cores. VARIANT_ARGS="--variants openblas-prescott --notebooks 03,04" narrows it.
variants: install
	$(BIN)/python tests/variants.py --check $(VARIANT_ARGS)

# Rewrite the README's headline results from the report (the chapters' cached results).
readme: install
	$(BIN)/python -m tricept_nb.report.readme

# JupyterLab on notebooks/ with the project's kernel, offline: lab/ holds its configuration (no
# update check, no news, read-only extension manager). LAB_DIR and LAB_ARGS serve tests/lab_check.py.
LAB_DIR ?= notebooks
lab: install
	JUPYTER_CONFIG_PATH=$(CURDIR)/lab$${JUPYTER_CONFIG_PATH:+:$$JUPYTER_CONFIG_PATH} $(BIN)/jupyter lab \
	  --ServerApp.root_dir=$(LAB_DIR) --LabApp.app_settings_dir=$(CURDIR)/lab/settings \
	  $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

lint: install
	$(BIN)/ruff check tricept_nb tests benchmarks

clean:
	rm -rf $(BUILD) book/_build book/chapters
