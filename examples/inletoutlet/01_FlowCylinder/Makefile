# pysphys example 01_FlowCylinder: flow past a cylinder (2-D), uniform inlet, extrapolated outlet.
#
#   make run                 gencase -> solver -> computeforces -> partvtk   (Re 20, DP=0.02 = D/10)
#   make validate            Cd, Cl, St against the literature (validate.py), figures in $(OUT)
#   make demo                Re 20 end to end in a few minutes (DP=0.02, 3 s of flow) + validate
#   make run RE=100 DP=0.01  another Reynolds number (nu = U D / RE passed to the solver) or resolution
#   make convergence         Re 20 at DP = 0.04, 0.02, 0.01 and the convergence table
#   make run XML=Case_Def_2018.xml   the same case written in the 2018 format
#   make post CFOPTS=--mdbc-refresh  forces of an mDBC cylinder with its densities extrapolated again per Part
#   make lbm RE=100 N=40     the confined reference: lattice Boltzmann of this channel (lbm_reference.py), stored
#                            in lbm_confined.json, which validate.py reads (informative rows); make lbm-all: all
#   make lbm-check N=40      the same LBM on the Schafer & Turek benchmark (its own validation)
# Published resolution: DP=0.01 (D/20), TimeMax 10 s (the Case_Def.xml values).

PY      ?= python3
PYSPHYS ?= $(PY) -m pysphys.cli.main
XML     ?= Case_Def.xml
DP      ?= 0.02
RE      ?= 20
TMAX    ?=
TOUT    ?=
THREADS ?= 2
OUT     ?= out_Re$(RE)_dp$(DP)
DPS     ?= 0.04 0.02 0.01
CFOPTS  ?=
N       ?= 40

# U = 1 m/s, D = 0.2 m: nu = U D / Re (the XML holds Re = 20)
VISCO   := $(shell $(PY) -c "print(1.0*0.2/$(RE))")
SOLVER_OPTS = --visco $(VISCO) --threads $(THREADS) $(if $(TMAX),--tmax $(TMAX)) $(if $(TOUT),--tout $(TOUT))

.PHONY: run gencase solver post validate demo convergence clean lbm lbm-all lbm-check

run: gencase solver post

gencase:
	$(PYSPHYS) gencase $(XML) $(OUT)/Case --dp $(DP)

solver:
	$(PYSPHYS) solver $(OUT)/Case $(OUT) $(SOLVER_OPTS)

post:
	$(PYSPHYS) computeforces $(OUT) --onlymkbound 0 --uref 1 --lref 0.2 --channel 2 \
	    --savecsv forces.csv --savesummary forces_summary.json --plot forces.png $(CFOPTS)
	$(PYSPHYS) partvtk $(OUT) --savevtk vtk/PartFluid --onlytype fluid --vars idp,vel,rhop,press
	$(PYSPHYS) partvtk $(OUT) --savevtk vtk/PartMoving --onlytype moving --vars idp,vel

validate:
	$(PY) validate.py $(OUT) --re $(RE)

# the confined reference (lattice Boltzmann of this channel, not SPH): lbm_reference.py, N nodes per diameter
lbm:
	$(PY) lbm_reference.py --case flowcyl --re $(RE) --n $(N) --append lbm_confined.json

lbm-all:
	for re in 20 100 200; do for n in 30 40 60; do \
	    $(PY) lbm_reference.py --case flowcyl --re $$re --n $$n --append lbm_confined.json || exit 1; done; done

# the LBM on the confined benchmark of Schafer & Turek (2D-1 steady Re 20, 2D-2 periodic Re 100)
lbm-check:
	$(PY) lbm_reference.py --case st1 --n $(N)
	$(PY) lbm_reference.py --case st2 --n $(N)

demo:
	$(MAKE) run validate DP=0.02 RE=20 TMAX=3 TOUT=0.03 OUT=out_demo

convergence:
	for dp in $(DPS); do $(MAKE) run DP=$$dp RE=$(RE) || exit 1; done
	$(PY) validate.py $(foreach dp,$(DPS),out_Re$(RE)_dp$(dp)) --re $(RE)

clean:
	rm -rf out_* 
