# shipvib: make run | make test | make build | make bench | make docs | make foxglove-check BAG=<dir>
# Every target creates .venv on first use and installs the pinned requirements.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PKGS   := shipvib_common shipvib_waves shipvib_ship shipvib_platform shipvib_control
STAMP  := $(VENV)/.installed

# The variables `make run` takes (README "Recipes"; each maps to a launcher option, `shipvib-run --help`).
# A variable on the command line that is not listed here is refused, with the closest name.
RUN_VARS := CASE LEVEL VESSEL MODEL HS TP HEADING SPECTRUM SPREADING DURATION SEED MODE CONTROLLER CONDITIONER PAYLOAD PARAMS POINT MOTION CONVENTION ANGLES BAG VIEW
MAKE_VARS := $(RUN_VARS) PYTHON
given := $(foreach v,$(.VARIABLES),$(if $(filter command line,$(origin $(v))),$(v)))
unknown := $(filter-out $(MAKE_VARS),$(given))
ifneq ($(unknown),)
$(error unknown variable $(firstword $(unknown))$(shell $(PYTHON) -c 'import difflib, sys; m = difflib.get_close_matches(sys.argv[1], sys.argv[2:], 1); print(f"; did you mean {m[0]}?" if m else "")' $(firstword $(unknown)) $(MAKE_VARS)))
endif

# VIEW goes to the shell as it is: empty, 0 or 1, one word, or refused (`make run VIEW='1; echo hi'` runs nothing).
ifneq ($(filter-out 0 1,$(VIEW))$(word 2,$(VIEW)),)
$(error VIEW must be empty, 0 or 1, got '$(VIEW)')
endif

CASE     ?= 1
RUN_ARGS  = --case $(CASE) $(if $(LEVEL),--level $(LEVEL)) $(if $(VESSEL),--vessel $(VESSEL)) \
            $(if $(MODEL),--model $(MODEL)) $(if $(HS),--hs $(HS)) $(if $(TP),--tp $(TP)) \
            $(if $(HEADING),--heading $(HEADING)) $(if $(SPECTRUM),--spectrum $(SPECTRUM)) \
            $(if $(SPREADING),--spreading $(SPREADING)) $(if $(DURATION),--duration $(DURATION)) \
            $(if $(SEED),--seed $(SEED)) $(if $(MODE),--mode $(MODE)) $(foreach f,$(PARAMS),--params $(f)) \
            $(if $(CONTROLLER),--controller $(CONTROLLER)) $(if $(PAYLOAD),--payload $(PAYLOAD)) \
            $(if $(CONDITIONER),--conditioner $(CONDITIONER)) \
            $(if $(MOTION),--motion $(MOTION)) $(if $(CONVENTION),--convention $(CONVENTION)) \
            $(if $(ANGLES),--angles $(ANGLES)) $(if $(POINT),--point "$(POINT)") $(VIEW_ARGS)
# `make run VIEW=1` (or a replay): the live view on ws://127.0.0.1:8765 (VIEW=0 or empty: none)
VIEW_ARGS = $(if $(VIEW),--view $(VIEW))
# `make replay BAG=<dir>`: the bag's /ship/pose re-drives the platform (PARAMS, DURATION apply)
REPLAY_ARGS = --replay $(BAG) $(if $(DURATION),--duration $(DURATION)) $(foreach f,$(PARAMS),--params $(f)) \
              $(if $(CONTROLLER),--controller $(CONTROLLER)) $(if $(PAYLOAD),--payload $(PAYLOAD)) \
              $(if $(CONDITIONER),--conditioner $(CONDITIONER)) $(if $(POINT),--point "$(POINT)") $(VIEW_ARGS)

.PHONY: run replay no-bag test build bench docs foxglove-check venv clean

venv: $(STAMP)

$(STAMP): requirements.txt $(foreach p,$(PKGS),src/$(p)/setup.py)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip==26.3
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps --no-build-isolation $(foreach p,$(PKGS),-e src/$(p))
	touch $(STAMP)

# colcon's output goes to a log file, shown only when the build fails.
build: $(STAMP)
	@mkdir -p ros2_ws/log
	@echo "colcon build of ros2_ws ($(words $(PKGS)) packages; log: ros2_ws/log/colcon-build.txt)"
	@cd ros2_ws && ../$(PY) -m colcon build --base-paths ../src > log/colcon-build.txt 2>&1 \
	  || { cat log/colcon-build.txt; echo "colcon build failed"; exit 1; }

run: build
	./ros2_ws/run_graph.sh $(RUN_ARGS) --report

replay: $(if $(BAG),build,no-bag)
	./ros2_ws/run_graph.sh $(REPLAY_ARGS) --report

no-bag:
	@echo "make replay needs BAG=<bag directory>"; exit 2

test: build
	$(PY) -m ruff check .
	$(PY) -m pytest

bench: build
	$(PY) bench/run_all.py

# Regenerate the parameter reference from the schema and the Foxglove layout from the contract (a test fails
# when either is out of date).
docs: $(STAMP)
	$(PY) -m shipvib_control.graph.parameter_docs > docs/parameters.md.new && mv docs/parameters.md.new docs/parameters.md
	$(PY) -m shipvib_control.view.layout > foxglove/shipvib-layout.json.new && mv foxglove/shipvib-layout.json.new foxglove/shipvib-layout.json

# `make foxglove-check BAG=<dir>`: read every message of a bag with Foxglove's own MCAP reader and ROS 2 decoder
# (Node.js and npm; the pinned packages of foxglove/package.json go to a temporary directory).
foxglove-check:
	@test -n "$(BAG)" || { echo "make foxglove-check needs BAG=<bag directory>"; exit 2; }
	@dir=$$(mktemp -d) && cp foxglove/package.json foxglove/package-lock.json foxglove/check_decode.mjs "$$dir" \
	  && (cd "$$dir" && npm ci --silent --no-audit --no-fund) && node "$$dir/check_decode.mjs" $(BAG); \
	  status=$$?; rm -rf "$$dir"; exit $$status

clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log
