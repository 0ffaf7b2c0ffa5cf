# mailbot: the two commands are `make demo` and `make test`; the rest are their steps.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
ENV := source ./env.bash
WS := catkin_ws
BUILD_LOG := .ros_home/catkin_make.log

.PHONY: test-fleet all setup build test demo bench report bags trials trials-docs trials-full clean

all: test

setup:
	@./scripts/setup.sh

# catkin_make with the venv's interpreter (P1); the log is shown only on failure.
build: setup
	@mkdir -p .ros_home
	@$(ENV); cd $(WS) && catkin_make -DPYTHON_EXECUTABLE=$$VIRTUAL_ENV/bin/python3 > ../$(BUILD_LOG) 2>&1 \
	  || { cat ../$(BUILD_LOG); echo "build: catkin_make failed (log above, also in $(BUILD_LOG))"; exit 1; }
	@# Bytecode, as pip install writes it: where PYTHONDONTWRITEBYTECODE is set, every node and tool
	@# would otherwise compile all its modules again at each start (40 % of a fresh asl_debug run).
	@$(ENV); python3 -m compileall -q -j 0 $(WS)/src $(WS)/devel/lib test/support >> $(BUILD_LOG) 2>&1 \
	  || { tail -20 $(BUILD_LOG); echo "build: compileall failed (log in $(BUILD_LOG))"; exit 1; }
	@echo "build: ok"

# The fleet's kill test (3 robots on the ROS graph, about 7 min) keeps make test under 25 min by
# running on its own: make test-fleet.
PYTEST_ARGS ?= --ignore=test/test_fleet_faults_sim.py
test: build
	@$(ENV); python3 -m pytest $(PYTEST_ARGS)

test-fleet: build
	@$(ENV); python3 -m pytest test/test_fleet_faults_sim.py

# make demo WEB=1: the simulator, the dispatcher and the web server; prints the URL and a demo login.
# make demo FLEET=3: three robots serving ten random requests (scripts/demo.py --robots 3 --requests 10).
# make demo FLEET=3 REQUESTS=30 CHAOS=1: issue 15's full fault run, the dispatcher and a reasoner killed
# (kill -9) at points drawn from seed 1; exit 0 only if every request was delivered exactly once.
demo: build
	@$(ENV); $(if $(WEB),python3 scripts/demo_web.py,python3 scripts/demo.py $(if $(RVIZ),--rviz,) $(if $(FLEET),--robots $(FLEET),) \
	  $(if $(REQUESTS),--requests $(REQUESTS),) $(if $(CHAOS),--chaos $(CHAOS),))

bench: build
	@$(ENV); python3 bench/run.py $(BENCH)

# The paper's section 6.4 figures and a summary from a bag: make report BAG=run.bag [OUT=dir] [MAP=maps/x.yaml]
report: build
	@test -n "$(BAG)" || { echo "usage: make report BAG=run.bag [OUT=dir] [MAP=maps/analogue.yaml]"; exit 2; }
	@$(ENV); python3 -m mailbot_report.report "$(BAG)" $(if $(OUT),-o "$(OUT)",) $(if $(MAP),--map "$(MAP)",)

# Seeded lockstep trials, the full matrix of issue 13 (both maps, every condition; about an hour on
# two cores): make trials [MISSIONS=200] [JOBS=n] [OUT=dir] [TRIALS_ARGS="--seed 1 ..."]
MISSIONS ?= 200
trials: build
	@$(ENV); python3 scripts/trials.py --check --missions $(MISSIONS) --grid-missions $$(( $(MISSIONS) / 4 )) \
	  --fault-missions $$(( $(MISSIONS) / 4 )) $(if $(JOBS),--jobs $(JOBS),) $(if $(OUT),--out "$(OUT)",) $(TRIALS_ARGS)

# The committed evidence, docs/trials/: a seeded reduced matrix (the full one is `make trials`, about an
# hour on two free cores). Prints each figure beside its target; exits 1 on a miss.
trials-docs: build
	@$(ENV); nice -n 10 python3 scripts/trials.py --check --missions 10 --grid-missions 2 --fault-missions 2 \
	  --seed 0 --jobs $(or $(JOBS),1) --out docs/trials --quiet

# The committed full matrix, docs/trials-full/: 200 clean missions a map, the issue's two noisy target
# cells (flicker 0.03 + 30 % missed QR, flicker 0.05 + 50 %), garbage battery readings and a loaded
# computer's latency, at one job under nice (about 35 min of one core).
trials-full: build
	@$(ENV); nice -n 19 python3 scripts/trials.py --check --missions 200 --target-missions 100 --grid-missions 0 \
	  --flicker 0 0.03 0.05 --missed-qr 0 0.3 0.5 --faults garbage_battery latency --fault-missions 10 \
	  --seed 0 --jobs $(or $(JOBS),1) --out docs/trials-full --quiet

# Regenerate the golden bags of the replay tests (test/bags/*.bag) from simulator missions: make bags [BAGS="name ..."]
bags: build
	@$(ENV); python3 scripts/make_bags.py $(BAGS)

clean:
	rm -rf $(WS)/build $(WS)/devel .ros_home
