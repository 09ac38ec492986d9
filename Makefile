# dt2: discrete 2-tensor fields on triangulations.  `make test` installs deps, builds, tests.
# ccache is used automatically when installed (scripts/deps.sh installs it); CCACHE= disables it.
CCACHE   ?= $(shell command -v ccache 2>/dev/null)
# One cache for every clone: paths relative to the clone, and the -g builds (sanitizers, fuzzers)
# not keyed on the directory (their debug info then names the first clone's paths; harmless).
# ccache expands $NAME in its settings, with no escape: a clone whose path has a $ in it gets no
# base_dir (every compile command here names sources by relative path, so it still shares hits).
ifeq ($(findstring $$,$(CURDIR)),)
export CCACHE_BASEDIR := $(CURDIR)
endif
export CCACHE_NOHASHDIR := 1
# ccache's depend mode: on a miss it takes the headers from the compiler's -MD output instead of
# running the preprocessor a second time, which a fresh clone's build (empty cache) paid for
# every unit: the four CGAL units 87.8 CPU-s with the default mode, 80.5 in depend mode, 79.9
# without ccache (same objects).  A hit is a direct-mode hit, as before.  DEP: the -MD that
# depend mode needs (the .d files beside the objects are otherwise unused).
export CCACHE_DEPEND ?= 1
DEP       = -MD
ifeq ($(origin CC),default)
CC        = $(CCACHE) gcc
endif
ifeq ($(origin CXX),default)
CXX       = $(CCACHE) g++
endif
BUILD    ?= build
# -Wno-psabi: fit.c's 4-lane helpers pass GCC vectors between static functions; GCC's note on the
# 2011 ABI change for such arguments (not silenced by its pragma) concerns no exported interface
# -Werror only when asked for (`make WERROR=1`: .ci/run and developers), so that a newer compiler's
# new warning does not stop a user's build.
WARN      = -Wall -Wextra -Wshadow -Wstrict-prototypes $(if $(filter 1,$(WERROR)),-Werror) -Wno-psabi
# The user's CFLAGS/CXXFLAGS/LDFLAGS (default -O2) come first and the required flags are appended
# with `override`, so `make CFLAGS=-O0` still builds with OpenMP, C11 and the include paths.
CFLAGS   ?= -O2
# OpenMP parallelizes the per-patch passes of the covariant operator (2 threads:
# 0.51 s vs 0.93 s at 600k edges); results do not depend on the thread count.
override CFLAGS += -fopenmp -std=c11 $(WARN) -Icore/include -I/usr/include/suitesparse -D_POSIX_C_SOURCE=200809L
LDLIBS    = -larpack -lcholmod -lsuitesparseconfig -llapacke -llapack -lopenblas -lm
HLIBS     = -linih -lmatheval
TLIBS     = -lcmocka
CXXFLAGS ?= -O2
override CXXFLAGS += -std=c++17 -Wall -Wextra -DCGAL_NDEBUG
# The compile flags as files in $(BUILD): every C object depends on SIG_C, every C++ object on
# SIG_CXX, so a make with other flags (CFLAGS, FIT_OPT, PASS_OPT, CXXFLAGS, REFINE_OPT, the compiler)
# rebuilds the objects instead of linking objects of two flag sets (objects an experiment left in
# build/ once measured the fit kernel 1.65x slower: docs/performance.md, ninth pass).  A file is
# rewritten (by rename) only when its flags change, so an unchanged make rebuilds nothing; -Werror
# changes no object and is left out.  Their text (SIG_C_TXT, SIG_CXX_TXT) is fixed at the end of this
# file, once every flag is set: the objects' own target-specific flags (fit.o's FIT_OPT) must not
# leak into it through the prerequisite.
SIG_C    := $(BUILD)/cflags.txt
SIG_CXX  := $(BUILD)/cxxflags.txt
MGLIBS    = -lgmp -lmpfr

LIB_SRC  := $(wildcard core/src/*.c)
LIB_OBJ  := $(LIB_SRC:core/src/%.c=$(BUILD)/obj/core/%.o)
LIB      := $(BUILD)/libdt2.a
# Library version (shared library file name and dt2.pc); the soname carries the major.
# Its one source is dt2.h's DT2_VERSION_MAJOR/MINOR/PATCH (the installed header must carry them
# as literals; dt2_version() returns them), read here.
VERSION  := $(shell sed -n 's/^\#define DT2_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\)$$/\2/p' core/include/dt2.h | paste -sd.)
SOMAJOR   = $(firstword $(subst ., ,$(VERSION)))
PIC_OBJ  := $(LIB_SRC:core/src/%.c=$(BUILD)/obj/pic/core/%.o)
SHLIB    := $(BUILD)/libdt2.so.$(VERSION)
PREFIX   ?= /usr/local
LIBDIR   ?= $(PREFIX)/lib
INCDIR   ?= $(PREFIX)/include
TOOL_SRC := $(wildcard tools/*.c)
TOOLS    := $(TOOL_SRC:tools/%.c=$(BUILD)/bin/%)
H_SRC    := $(filter-out harness/main.c,$(wildcard harness/*.c))
H_OBJ    := $(H_SRC:harness/%.c=$(BUILD)/obj/harness/%.o)
HLIB     := $(BUILD)/libdt2harness.a
HARNESS  := $(if $(wildcard harness/main.c),$(BUILD)/bin/harness)
TU_SRC   := $(wildcard core/tests/util_*.c)
TU_OBJ   := $(TU_SRC:core/tests/%.c=$(BUILD)/obj/tests/%.o)
CT_SRC   := $(wildcard core/tests/test_*.c)
HT_SRC   := $(wildcard harness/tests/test_*.c)
TESTS    := $(CT_SRC:core/tests/%.c=$(BUILD)/tests/%) $(HT_SRC:harness/tests/%.c=$(BUILD)/tests/%)
APPS_SRC := $(wildcard apps/*.c)
APPS     := $(if $(APPS_SRC),$(BUILD)/bin/dt2-apps)
MG_SRC   := $(wildcard meshgen/*.cpp)
MESHGEN  := $(if $(MG_SRC),$(BUILD)/bin/meshgen)
RF_SRC   := $(wildcard refine/*.cpp)
REFINE   := $(if $(RF_SRC),$(BUILD)/bin/dt2-refine)
ASAN     := $(BUILD)/asan
ASAN_FL   = -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined

.PHONY: all deps lib shared tools test test-slurm check sanitize bench gate clean peer install uninstall version python
all: $(LIB) $(TOOLS) $(HARNESS) $(APPS) $(MESHGEN) $(REFINE)

# the flags files (SIG_C, SIG_CXX above): rewritten only when their text changes
SIG_WRITE   = { cmp -s $@.tmp.$$$$ $@ && rm -f $@.tmp.$$$$ || mv -f $@.tmp.$$$$ $@; }
$(SIG_C): FORCE
	@mkdir -p $(@D); printf '%s\n' '$(subst ',,$(SIG_C_TXT))' > $@.tmp.$$$$ && $(SIG_WRITE)
$(SIG_CXX): FORCE
	@mkdir -p $(@D); printf '%s\n' '$(subst ',,$(SIG_CXX_TXT))' > $@.tmp.$$$$ && $(SIG_WRITE)
.PHONY: FORCE
FORCE:

deps:
	@./scripts/deps.sh base test python
lib: $(LIB)
shared: $(SHLIB)
tools: $(TOOLS)
# keep the test-utility objects (make would delete them as intermediates)
.SECONDARY: $(TU_OBJ)

$(BUILD)/obj/core/%.o: core/src/%.c core/include/dt2.h $(wildcard core/src/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DEP) -c $< -o $@
$(LIB): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
# The first 1-form's files (dt2_tensor_new + dt2_cov_operator) after CFLAGS' -O2: FIT_OPT for the
# lane kernels of fit.c (fit_lanes.h): -O3, which peels their row loops completely in the 13-, 12-
# and 9-edge copies (-fpeel-loops does most of it), with the pressure-aware scheduler before register
# allocation: the AVX-512 kernel in cache 0.77x its time at -O2.  PASS_OPT for the unfolding, the
# profiles and the second pass: the first 1-form 0.974x (8 pairs).  Same bits (no reassociation and
# no contraction under -std=c11): 27 meshes x 5 option sets cmp-identical, and test_fit_lanes pins
# every instruction set to the scalar fit (docs/performance.md, eighth pass).  fit.c takes 3.6 s of
# CPU to compile (3.0 without the 12-edge copy; eleventh pass).
FIT_OPT  ?= -O3 -fschedule-insns -fsched-pressure
PASS_OPT ?= -O3
PASS_SRC := patch butterfly tensor covariant pairing dirac
$(BUILD)/obj/core/fit.o $(BUILD)/obj/pic/core/fit.o: override CFLAGS += $(FIT_OPT)
$(foreach f,$(PASS_SRC),$(BUILD)/obj/core/$(f).o $(BUILD)/obj/pic/core/$(f).o): override CFLAGS += $(PASS_OPT)

# The shared library: the same sources compiled -fPIC into their own objects (the static
# library and every binary of the project keep the non-PIC objects, so no number changes).
# soname libdt2.so.$(SOMAJOR); libdt2.so.$(SOMAJOR) -> libdt2.so.$(VERSION) when installed.
$(BUILD)/obj/pic/core/%.o: core/src/%.c core/include/dt2.h $(wildcard core/src/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -fPIC $(DEP) -c $< -o $@
$(SHLIB): $(PIC_OBJ)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -shared -Wl,-soname,libdt2.so.$(SOMAJOR) $^ $(LDFLAGS) -o $@ $(LDLIBS)

# make install [PREFIX=/usr/local] [DESTDIR=]: libdt2.so (versioned), libdt2.a, dt2.h, the
# pkg-config file dt2.pc (`pkg-config --cflags --libs dt2`; examples/README.md), the programs
# (harness, meshgen, dt2-eigen, dt2-apps) in BINDIR and the cases in DATADIR/dt2/cases.
# make uninstall [PREFIX=] [DESTDIR=] removes exactly these files (and share/dt2 if left empty).
BINDIR   ?= $(PREFIX)/bin
DATADIR  ?= $(PREFIX)/share
PROGS    := $(HARNESS) $(MESHGEN) $(BUILD)/bin/dt2-eigen $(APPS)
CASES    := $(wildcard cases/*.ini cases/*.tsv cases/README.md)
PLACEMENT := $(wildcard cases/placement/*.ini)
# The Python package (python/dt2, ctypes over libdt2.so; python/README.md) for PYTHON (Debian's
# /usr/bin/python3: its numpy/scipy/matplotlib/meshio are the Debian packages of deps.sh python),
# installed into PYDIR (default: that interpreter's dist-packages under PREFIX, on its sys.path
# for PREFIX=/usr/local) with dt2/_libpath.py naming the installed library.
PYTHON   ?= /usr/bin/python3
PY_SRC   := $(wildcard python/dt2/*.py)
PYSTAGE  := $(BUILD)/python/dt2
PYDIR    ?= $(shell $(PYTHON) -c 'import sys; d = "dist-packages" if any(p.endswith("dist-packages") for p in sys.path) else "site-packages"; print("$(PREFIX)/lib/python%d.%d/%s" % (sys.version_info[:2] + (d,)))' 2>/dev/null)
# Static links (`cc -static`; docs/install.md): Debian has no libmetis.a, so where the static
# group of scripts/deps.sh is installed (libscotch-dev) METIS comes from Scotch: its METIS v5 API
# (libscotchmetisv5.a: METIS_NodeND) and libdt2metis.a (core/static/metis_separator.c:
# METIS_ComputeVertexSeparator over Scotch), both real; without it dt2.pc names the shared
# -lmetis (every link but `cc -static` works).  Built by install only; written to a temp file and
# renamed, as two tests may install at once.
STATIC_METIS := $(if $(wildcard /usr/include/scotch/scotch.h),$(BUILD)/libdt2metis.a)
PC_METIS  = $(if $(STATIC_METIS),-ldt2metis -lscotchmetisv5 -lscotch -lscotcherr,-lmetis)
$(BUILD)/obj/static/%.o: core/static/%.c $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -I/usr/include/scotch -c $< -o $@.$$$$.tmp && mv -f $@.$$$$.tmp $@
$(BUILD)/libdt2metis.a: $(BUILD)/obj/static/metis_separator.o
	ar rcs $@.$$$$.tmp $^ && mv -f $@.$$$$.tmp $@
install: $(LIB) $(SHLIB) $(PROGS) $(STATIC_METIS) core/dt2.pc.in
	install -d $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(INCDIR) $(DESTDIR)$(BINDIR) $(DESTDIR)$(DATADIR)/dt2/cases/placement
	install -m 644 $(LIB) $(DESTDIR)$(LIBDIR)/libdt2.a
	$(if $(STATIC_METIS),install -m 644 $(STATIC_METIS) $(DESTDIR)$(LIBDIR)/libdt2metis.a)
	install -m 755 $(SHLIB) $(DESTDIR)$(LIBDIR)/libdt2.so.$(VERSION)
	ln -sf libdt2.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libdt2.so.$(SOMAJOR)
	ln -sf libdt2.so.$(SOMAJOR) $(DESTDIR)$(LIBDIR)/libdt2.so
	install -m 644 core/include/dt2.h $(DESTDIR)$(INCDIR)/dt2.h
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$(LIBDIR)|g' -e 's|@INCDIR@|$(INCDIR)|g' \
	    -e 's|@VERSION@|$(VERSION)|g' -e 's|@METIS@|$(PC_METIS)|' core/dt2.pc.in > $(DESTDIR)$(LIBDIR)/pkgconfig/dt2.pc.tmp
	mv $(DESTDIR)$(LIBDIR)/pkgconfig/dt2.pc.tmp $(DESTDIR)$(LIBDIR)/pkgconfig/dt2.pc
	install -m 755 $(PROGS) $(DESTDIR)$(BINDIR)/
	install -m 644 $(CASES) $(DESTDIR)$(DATADIR)/dt2/cases/
	install -m 644 $(PLACEMENT) $(DESTDIR)$(DATADIR)/dt2/cases/placement/
	$(if $(PYDIR),install -d $(DESTDIR)$(PYDIR)/dt2 && install -m 644 $(PY_SRC) $(DESTDIR)$(PYDIR)/dt2/ && \
	    echo 'LIBRARY = "$(LIBDIR)/libdt2.so.$(SOMAJOR)"' > $(DESTDIR)$(PYDIR)/dt2/_libpath.py,@echo "install: no $(PYTHON): the Python package is not installed")
uninstall:
	rm -f $(DESTDIR)$(LIBDIR)/libdt2.a $(DESTDIR)$(LIBDIR)/libdt2metis.a $(DESTDIR)$(LIBDIR)/libdt2.so.$(VERSION) \
	    $(DESTDIR)$(LIBDIR)/libdt2.so.$(SOMAJOR) $(DESTDIR)$(LIBDIR)/libdt2.so \
	    $(DESTDIR)$(INCDIR)/dt2.h $(DESTDIR)$(LIBDIR)/pkgconfig/dt2.pc \
	    $(addprefix $(DESTDIR)$(BINDIR)/,$(notdir $(PROGS))) \
	    $(addprefix $(DESTDIR)$(DATADIR)/dt2/cases/,$(notdir $(CASES))) \
	    $(addprefix $(DESTDIR)$(DATADIR)/dt2/cases/placement/,$(notdir $(PLACEMENT)))
	-rmdir $(DESTDIR)$(DATADIR)/dt2/cases/placement $(DESTDIR)$(DATADIR)/dt2/cases $(DESTDIR)$(DATADIR)/dt2 2>/dev/null
	$(if $(PYDIR),rm -rf $(DESTDIR)$(PYDIR)/dt2)

# make python: the package staged in $(BUILD)/python/dt2 with its own copy of the library, for
# `PYTHONPATH=$(BUILD)/python /usr/bin/python3 -c 'import dt2'` without installing anything
python:
	@./scripts/deps.sh base python
	@$(MAKE) --no-print-directory $(PYSTAGE)/_libpath.py
	@$(PYTHON) -c 'import sys; sys.path.insert(0, "$(BUILD)/python"); import dt2; print("dt2", dt2.version(), "for", sys.executable, "in $(BUILD)/python/dt2")'
$(PYSTAGE)/_libpath.py: $(SHLIB) $(PY_SRC)
	rm -rf $(PYSTAGE).tmp && mkdir -p $(PYSTAGE).tmp
	cp $(PY_SRC) $(PYSTAGE).tmp/ && cp $(SHLIB) $(PYSTAGE).tmp/libdt2.so.$(SOMAJOR)
	echo 'import os; LIBRARY = os.path.join(os.path.dirname(__file__), "libdt2.so.$(SOMAJOR)")' > $(PYSTAGE).tmp/_libpath.py
	rm -rf $(PYSTAGE) && mv $(PYSTAGE).tmp $(PYSTAGE)
# the version (from dt2.h), for scripts and tests
version:
	@echo $(VERSION)

# compiled and linked in two steps (ccache caches compilations, not a compile+link command:
# a fresh clone's build would otherwise recompile every tool, test and sanitizer binary)
$(BUILD)/obj/tools/%.o: tools/%.c core/include/dt2.h $(wildcard core/src/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DEP) -c $< -o $@
.SECONDARY: $(TOOL_SRC:tools/%.c=$(BUILD)/obj/tools/%.o)
$(BUILD)/bin/%: $(BUILD)/obj/tools/%.o $(LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $< $(LDFLAGS) -o $@ $(LIB) $(LDLIBS)

# The library objects the mesh tools link (meshgen: the output files; mesh-info, mesh-quality:
# the mesh readers and the DEC of the quality statistics), archived apart in the library's order,
# so that a cold `make mesh-tools` (run_all.sh's build stage) compiles these 10 of the library's
# 30 objects (~2.3 of its ~10 s of CPU; fit.c alone is ~3.5 s) and the rest beside the meshing.
# The linker takes the same members in the same order from either archive: meshgen, mesh-info
# and mesh-quality are byte-identical to their links with $(LIB).  A member missing here is an
# undefined reference when they link (make all builds them too).
MESH_LIB_SRC := $(filter $(addprefix core/src/,dec.c error.c file.c mesh.c mesh_io.c mesh_io_msh.c \
                  mesh_io_ply.c mesh_soup.c sparse.c util.c),$(LIB_SRC))
MESH_LIB := $(BUILD)/obj/libdt2-mesh.a
$(MESH_LIB): $(MESH_LIB_SRC:core/src/%.c=$(BUILD)/obj/core/%.o)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/bin/mesh-info $(BUILD)/bin/mesh-quality: $(BUILD)/bin/%: $(BUILD)/obj/tools/%.o $(MESH_LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $< $(LDFLAGS) -o $@ $(MESH_LIB) $(LDLIBS)

$(BUILD)/obj/harness/%.o: harness/%.c core/include/dt2.h $(wildcard harness/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Iharness $(DEP) -c $< -o $@
$(HLIB): $(H_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/obj/harness/main.o: harness/main.c core/include/dt2.h $(wildcard harness/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Iharness $(DEP) -c $< -o $@
$(BUILD)/bin/harness: $(BUILD)/obj/harness/main.o $(HLIB) $(LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $< $(LDFLAGS) -o $@ $(HLIB) $(LIB) $(HLIBS) $(LDLIBS)

# The application driver: one file per command (apps/).
# Compiled per file and linked apart, so ccache serves every compilation (it caches no link).
$(BUILD)/obj/apps/%.o: apps/%.c apps/dt2apps.h core/include/dt2.h $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Iapps $(DEP) -c $< -o $@
$(BUILD)/bin/dt2-apps: $(APPS_SRC:apps/%.c=$(BUILD)/obj/apps/%.o) $(LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(APPS_SRC:apps/%.c=$(BUILD)/obj/apps/%.o) $(LDFLAGS) -o $@ $(LIB) $(LDLIBS)

# CGAL is compiled once per translation unit; keep them few.
# CGAL_FL, for the C++ units: -pipe (the assembly to the assembler through a pipe, not a temp
# file; same objects).  Its gain is small (surface_cgal 19.7 -> 18.5 CPU-s in one pair at load
# 3); GCC's garbage collector held off below 1 GB (--param ggc-min-heapsize) was measured too:
# same objects, 0-6 % less CPU (within the noise of 2 pairs), 1.2-1.3x the memory, not adopted.
CGAL_FL  := -pipe
# meshgen takes its output files from the library (core/src/file.c: dt2_output_*)
$(BUILD)/obj/meshgen/%.o: meshgen/%.cpp $(wildcard meshgen/*.hpp) core/include/dt2.h $(SIG_CXX)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(CGAL_FL) -Icore/include $(DEP) -c $< -o $@
$(BUILD)/bin/meshgen: $(MG_SRC:meshgen/%.cpp=$(BUILD)/obj/meshgen/%.o) $(MESH_LIB)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(MG_SRC:meshgen/%.cpp=$(BUILD)/obj/meshgen/%.o) $(LDFLAGS) -o $@ $(MESH_LIB) $(MGLIBS)

# Loop subdivision and edge-collapse simplification (CGAL): one translation unit, compiled and
# linked in two steps (ccache caches the compilation; a fresh clone's build then takes seconds).
# REFINE_OPT (default -O1, after CXXFLAGS' -O2): the longest unit of a cold build, whose run time
# no stage waits for (the figures' bunny remesh and Loop levels, ~0.5 s at -O2): -O1 compiles in
# 0.79x the CPU (30.7 -> 24.3 s) and writes byte-identical meshes (every dt2-refine command of
# scripts/figures.sh, default and --full, and simplify), 0.47 -> 0.56 s for the 3000-face bunny.
# (-O0: 22.8 s to compile, but the bunny takes 5.4 s.)
REFINE_OPT ?= -O1
$(BUILD)/obj/refine/%.o: refine/%.cpp core/include/dt2.h $(SIG_CXX)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(REFINE_OPT) $(CGAL_FL) -Icore/include $(DEP) -c $< -o $@
$(BUILD)/bin/dt2-refine: $(RF_SRC:refine/%.cpp=$(BUILD)/obj/refine/%.o) $(MESH_LIB)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(RF_SRC:refine/%.cpp=$(BUILD)/obj/refine/%.o) $(LDFLAGS) -o $@ $(MESH_LIB) $(MGLIBS)

# The CGAL Heat_method_3 peer of the applications (scripts/apps.sh; CGAL's heat method
# needs Eigen, the library does not): `make peer`, built by run_all.sh, not by `all`.
# Compiled and linked in two steps: ccache caches compilations only, not a compile+link
# command, and this is the heaviest translation unit of the build.
peer: $(BUILD)/bin/cgal-heat
# `make all peer` with the longest compilations first, as run_all.sh builds: make -j starts the
# prerequisites left to right, so a cold parallel build starts the four CGAL units first, in
# an order that packs them on 2 jobs (measured without ccache: dt2-refine 29-31 s of CPU, then
# surface_cgal 21-23 + planar_cgal 15 beside it, cgal-heat 15 after dt2-refine) instead of ending
# on one of them alone: cold `make -j2` (no ccache) 51.5 -> 49-50 s, which is the CPU floor (84 s
# user + 13 s system on 2 cores); with ccache warm the whole build is ~2 s.
HEAVY_OBJ := $(if $(RF_SRC),$(BUILD)/obj/refine/dt2-refine.o) \
             $(if $(MG_SRC),$(BUILD)/obj/meshgen/surface_cgal.o $(BUILD)/obj/meshgen/planar_cgal.o) \
             $(BUILD)/obj/peer/cgal-heat.o
.PHONY: all-peer mesh-tools sweep-tools apps-tools refine-tools
all-peer: $(HEAVY_OBJ) all peer
# run_all.sh builds in steps (docs/performance.md, "Cold build"): mesh-tools in the foreground
# (what the meshing stage runs: meshgen's two CGAL units first, the C library beside them), then
# in the background, while it meshes, sweep-tools (the harness), then refine-tools (dt2-refine,
# for the figures) beside apps-tools (what scripts/apps.sh and figures.sh run besides the
# harness, meshgen and dt2-refine: cgal-heat first), then all-peer (the rest: the benchmarks,
# dump-ops).  The two middle ones share no target, so they can run as two makes at once.  Same
# rules and flags as `all`.
mesh-tools: $(if $(MG_SRC),$(BUILD)/obj/meshgen/surface_cgal.o $(BUILD)/obj/meshgen/planar_cgal.o) \
            $(MESHGEN) $(BUILD)/bin/mesh-info $(BUILD)/bin/mesh-quality
sweep-tools: $(HARNESS)
apps-tools: $(BUILD)/obj/peer/cgal-heat.o $(BUILD)/bin/cgal-heat $(APPS) $(BUILD)/bin/param-mesh $(BUILD)/bin/dt2-eigen
refine-tools: $(REFINE)
$(BUILD)/obj/peer/cgal-heat.o: peer/cgal-heat.cpp $(SIG_CXX)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(CGAL_FL) -DCGAL_EIGEN3_ENABLED -I/usr/include/eigen3 $(DEP) -c $< -o $@
$(BUILD)/bin/cgal-heat: $(BUILD)/obj/peer/cgal-heat.o
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $^ $(LDFLAGS) -o $@ $(MGLIBS)

$(BUILD)/obj/tests/%.o: core/tests/%.c $(wildcard core/tests/*.h) core/include/dt2.h $(wildcard core/src/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Icore/tests $(DEP) -c $< -o $@
$(BUILD)/obj/htests/%.o: harness/tests/%.c $(wildcard harness/tests/*.h) $(wildcard core/tests/*.h) core/include/dt2.h $(wildcard harness/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Icore/tests -Iharness $(DEP) -c $< -o $@
.SECONDARY: $(CT_SRC:core/tests/%.c=$(BUILD)/obj/tests/%.o) $(HT_SRC:harness/tests/%.c=$(BUILD)/obj/htests/%.o)
$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(TU_OBJ) $(LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $< $(LDFLAGS) -o $@ $(TU_OBJ) $(LIB) $(TLIBS) $(LDLIBS)
$(BUILD)/tests/%: $(BUILD)/obj/htests/%.o $(TU_OBJ) $(HLIB) $(LIB)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $< $(LDFLAGS) -o $@ $(TU_OBJ) $(HLIB) $(LIB) $(HLIBS) $(TLIBS) $(LDLIBS)

# A separate build of the library and the mesh tools under ASan + UBSan: one object per source
# (ccache caches each; the harness, mesh-info and alloc_fail link the same library objects).
sanitize: $(ASAN)/bin/mesh-info $(ASAN)/bin/harness
ASAN_CFL  = $(filter-out -O2,$(CFLAGS)) $(ASAN_FL)
AS_LIB   := $(LIB_SRC:core/src/%.c=$(ASAN)/obj/core/%.o)
AS_H     := $(H_SRC:harness/%.c=$(ASAN)/obj/harness/%.o) $(ASAN)/obj/harness/main.o
.SECONDARY: $(AS_LIB) $(AS_H) $(ASAN)/obj/tools/mesh-info.o $(ASAN)/obj/alloc/alloc_fail.o
$(ASAN)/obj/core/%.o: core/src/%.c core/include/dt2.h $(wildcard core/src/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) $(DEP) -c $< -o $@
$(ASAN)/obj/harness/%.o: harness/%.c core/include/dt2.h $(wildcard harness/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) -Iharness $(DEP) -c $< -o $@
$(ASAN)/obj/tools/%.o: tools/%.c core/include/dt2.h $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) $(DEP) -c $< -o $@
# The whole pipeline (patches, fits, pairings, solve, metrics) under ASan + UBSan too,
# exercised by tests/sanitize_run.test.sh.
$(ASAN)/bin/harness: $(AS_H) $(AS_LIB)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) $^ $(LDFLAGS) -o $@ $(HLIBS) $(LDLIBS)
$(ASAN)/bin/mesh-info: $(ASAN)/obj/tools/mesh-info.o $(AS_LIB)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) $^ $(LDFLAGS) -o $@ $(LDLIBS)

# libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined) for the OFF, OBJ, case INI
# and polygon readers; seeds in fuzz/corpus/<target>/ (plus the test data), crashes kept in
# fuzz/regress/<target>/ and replayed by make test.  `make fuzz [FUZZ_RUNS=N]` runs each
# target N times (default 200000; the nightly: 1000000); make test replays the seeds and runs 5000 with seed 1.
FUZZ      := $(BUILD)/fuzz
FUZZ_CC  ?= $(CCACHE) clang
FUZZ_CXX ?= $(CCACHE) clang++
FUZZ_FL   = -g -O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_CFL  = $(FUZZ_FL) -fsanitize=fuzzer-no-link -std=c11 -Wall -Wno-unknown-pragmas -Icore/include \
            -I/usr/include/suitesparse -D_POSIX_C_SOURCE=200809L
FUZZ_RUNS ?= 200000
FUZZ_BINS := $(FUZZ)/fuzz_off $(FUZZ)/fuzz_obj $(FUZZ)/fuzz_msh $(FUZZ)/fuzz_ply $(FUZZ)/fuzz_case $(FUZZ)/fuzz_poly
FZ_LIB    := $(LIB_SRC:core/src/%.c=$(FUZZ)/obj/core/%.o)
FZ_H      := $(H_SRC:harness/%.c=$(FUZZ)/obj/harness/%.o)
.PHONY: fuzz fuzz-build fuzz-nightly
fuzz-build: $(FUZZ_BINS)
fuzz: fuzz-build
	@BUILD=$(BUILD) ./fuzz/run.sh --runs $(FUZZ_RUNS)
# the nightly's long pass (run_all.sh --nightly): 10^6 runs per target, crashing inputs kept
# in fuzz/regress/<target>/ so that make test replays them; the corpus it grows is kept between
# nights in FUZZ_CORPUS (outside the tree; docs/nightly.md)
FUZZ_CORPUS ?= $(or $(XDG_CACHE_HOME),$(HOME)/.cache)/dt2/fuzz-corpus
fuzz-nightly: fuzz-build
	@BUILD=$(BUILD) ./fuzz/run.sh --runs 1000000 --keep --corpus "$(FUZZ_CORPUS)"
$(FUZZ)/obj/core/%.o: core/src/%.c core/include/dt2.h $(wildcard core/src/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFL) -c $< -o $@
$(FUZZ)/obj/harness/%.o: harness/%.c core/include/dt2.h $(wildcard harness/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFL) -Iharness -c $< -o $@
# the targets compiled and linked in two steps too (ccache); the mesh readers' harness once per
# file extension
$(FUZZ)/obj/fuzz_%.o: fuzz/fuzz_mesh.c fuzz/fuzz_util.h core/include/dt2.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFL) '-DFUZZ_EXT=".$*"' -c $< -o $@
$(FUZZ)/obj/fuzz_case.o: fuzz/fuzz_case.c fuzz/fuzz_util.h core/include/dt2.h $(wildcard harness/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFL) -Iharness -c $< -o $@
.SECONDARY: $(FUZZ_BINS:$(FUZZ)/%=$(FUZZ)/obj/%.o)
$(FUZZ)/fuzz_off $(FUZZ)/fuzz_obj $(FUZZ)/fuzz_msh $(FUZZ)/fuzz_ply: $(FUZZ)/fuzz_%: $(FUZZ)/obj/fuzz_%.o $(FZ_LIB)
	$(FUZZ_CC) $(FUZZ_CFL) -fsanitize=fuzzer $^ $(LDFLAGS) -o $@ $(LDLIBS)
$(FUZZ)/fuzz_case: $(FUZZ)/obj/fuzz_case.o $(FZ_H) $(FZ_LIB)
	$(FUZZ_CC) $(FUZZ_CFL) -fsanitize=fuzzer $^ $(LDFLAGS) -o $@ $(HLIBS) $(LDLIBS)
$(FUZZ)/obj/meshgen/%.o: meshgen/%.cpp $(wildcard meshgen/*.hpp)
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(FUZZ_FL) -fsanitize=fuzzer-no-link -std=c++17 -DCGAL_NDEBUG -c $< -o $@
$(FUZZ)/obj/fuzz_poly.o: fuzz/fuzz_poly.cpp $(wildcard meshgen/*.hpp)
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(FUZZ_FL) -fsanitize=fuzzer-no-link -std=c++17 -c $< -o $@
$(FUZZ)/fuzz_poly: $(FUZZ)/obj/fuzz_poly.o $(FUZZ)/obj/meshgen/mesh_util.o $(FUZZ)/obj/meshgen/planar_cgal.o
	$(FUZZ_CXX) $(FUZZ_FL) -fsanitize=fuzzer -std=c++17 $^ $(LDFLAGS) -o $@ $(MGLIBS)

# Allocation-failure test (tests/alloc/alloc_fail.c, CSparse Tcov style): the library under
# ASan + UBSan with malloc/calloc/realloc wrapped (-Wl,--wrap), CHOLMOD's through
# SuiteSparse_config; run by tests/alloc_fail.test.sh.
ALLOC_WRAP = -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc
# (the wrap is a link option: the library's ASan objects of `make sanitize` serve as they are)
$(ASAN)/obj/alloc/%.o: tests/alloc/%.c core/include/dt2.h $(wildcard core/src/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) $(DEP) -c $< -o $@
$(ASAN)/bin/alloc_fail: $(ASAN)/obj/alloc/alloc_fail.o $(AS_LIB)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) $(ALLOC_WRAP) $^ $(LDFLAGS) -o $@ $(LDLIBS)

# The unit tests (cmocka) under ASan + UBSan too, linked to the library's ASan objects above: run
# by tests/unit_sanitize.test.sh with leak detection (every test's own frees checked, not only the
# library's).
AS_TESTS := $(CT_SRC:core/tests/%.c=$(ASAN)/tests/%) $(HT_SRC:harness/tests/%.c=$(ASAN)/tests/%)
AS_TU    := $(TU_SRC:core/tests/%.c=$(ASAN)/obj/tests/%.o)
.SECONDARY: $(AS_TU) $(CT_SRC:core/tests/%.c=$(ASAN)/obj/tests/%.o) $(HT_SRC:harness/tests/%.c=$(ASAN)/obj/htests/%.o)
$(ASAN)/obj/tests/%.o: core/tests/%.c $(wildcard core/tests/*.h) core/include/dt2.h $(wildcard core/src/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) -Icore/tests $(DEP) -c $< -o $@
$(ASAN)/obj/htests/%.o: harness/tests/%.c $(wildcard harness/tests/*.h) $(wildcard core/tests/*.h) core/include/dt2.h $(wildcard harness/*.h) $(SIG_C)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) -Icore/tests -Iharness $(DEP) -c $< -o $@
$(ASAN)/tests/%: $(ASAN)/obj/tests/%.o $(AS_TU) $(AS_LIB)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) $^ $(LDFLAGS) -o $@ $(TLIBS) $(LDLIBS)
$(ASAN)/tests/%: $(ASAN)/obj/htests/%.o $(AS_TU) $(filter-out %/main.o,$(AS_H)) $(AS_LIB)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFL) $^ $(LDFLAGS) -o $@ $(HLIBS) $(TLIBS) $(LDLIBS)

# the build step on every core (ccache serves the compilations of a fresh clone; links remain)
TEST_MAKE_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
test:
	@./scripts/deps.sh base test python
	@$(MAKE) --no-print-directory -j$(TEST_MAKE_JOBS) all $(TESTS) sanitize $(AS_TESTS) fuzz-build $(ASAN)/bin/alloc_fail $(PYSTAGE)/_libpath.py
	@BUILD=$(BUILD) ./tests/run_tests.sh

# The sweep through a real (private, local) Slurm and GNU parallel, compared with the local
# engine (tests/slurm/slurm.test.sh; ~90 s, needs root): not in `make test`, run by .ci/run.
test-slurm: all
	@./scripts/deps.sh base test
	@BUILD=$(BUILD) sh tests/slurm/slurm.test.sh

# Each stage next to the bare-library floor of the same run (scripts/bench.sh; BENCH_ARGS=--quick,
# --all-variants, --runs N): results/timings/bench_floor.{tsv,md}, printed.
bench: all
	@BUILD=$(BUILD) ./scripts/bench.sh $(BENCH_ARGS)

gate: all
	@./run_all.sh --gate

clean:
	rm -rf $(BUILD)

# The flags' text for SIG_C / SIG_CXX (top of the file): expanded here, once, with every flag set.
SIG_C_TXT   := $(CC) $(filter-out -Werror,$(CFLAGS)) | FIT_OPT $(FIT_OPT) | PASS_OPT $(PASS_OPT) | ASAN $(ASAN_FL)
SIG_CXX_TXT := $(CXX) $(CXXFLAGS) | REFINE_OPT $(REFINE_OPT) | CGAL $(CGAL_FL)
