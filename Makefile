# anisoparam -- see README.md.
#   make            release build: build/anisoparam (CLI), build/anisoparamd (daemon)
#   make run        build, then start the daemon on 127.0.0.1:8080
#   make test       every test; ends with an 'N passed, M failed' line
#   make check      warnings as errors, layering and format checks, then the tests
#   make sanitize   -fsanitize=address,undefined build into build/san, then the tests
#   make fuzz       libFuzzer targets (tests/fuzz/, clang) into build/fuzz, each run for
#                   FUZZ_SECONDS (default 60) from seeds made of tests/data
#   make bench      benchmarks (writes nothing into the tree)

BUILD    ?= build
CC       ?= cc
OPT      ?= -O2 -g
WERROR   ?=
SAN      ?=
CFLAGS   ?= $(OPT)
WARN      = -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wformat=2 $(WERROR)
ALLCFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L $(WARN) $(CFLAGS) $(SAN) -MMD -MP
CPPFLAGS += -I. -I/usr/include/suitesparse

CORE_LIBS   = -lcholmod -lumfpack -lklu -lbtf -lamd -lcolamd -lsuitesparseconfig -lm
API_LIBS    = -lcjson -lcairo -lz -lpthread
SERVER_LIBS = -lmicrohttpd -lpthread
TEST_LIBS   = -lcurl -lpthread -lquadmath -lexpat -lfontconfig

CORE_SRC   = $(wildcard core/*.c)
API_SRC    = $(wildcard api/*.c)
PLATFORM_SRC = $(wildcard platform/*.c)
CLI_SRC    = $(wildcard cli/*.c)
SERVER_SRC = $(wildcard server/*.c)
SUPPORT_SRC = $(wildcard tests/support/*.c)
UNIT_SRC   = $(wildcard tests/unit/test_*.c)
HTTP_SRC   = $(wildcard tests/http/test_*.c)
BENCH_SRC  = $(wildcard tests/bench/*.c)

obj = $(patsubst %.c,$(BUILD)/obj/%.o,$(1))

CORE_LIB   = $(BUILD)/libapcore.a
API_LIB    = $(BUILD)/libapapi.a
SERVER_OBJ = $(call obj,$(SERVER_SRC))
# Process tuning (malloc tunables, BLAS threads) is linked into the two
# binaries only, never into the libraries the tests link.
PLATFORM_OBJ = $(call obj,$(PLATFORM_SRC))
SUPPORT_OBJ = $(call obj,$(SUPPORT_SRC))
UNIT_BIN   = $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(UNIT_SRC))
HTTP_BIN   = $(patsubst tests/http/%.c,$(BUILD)/tests/http_%,$(HTTP_SRC))
BENCH_BIN  = $(patsubst tests/bench/%.c,$(BUILD)/bench/%,$(BENCH_SRC))

DAEMON = $(if $(SERVER_SRC),$(BUILD)/anisoparamd)

.PHONY: all run test check sanitize fuzz fuzzers bench clean format layering tests-build
# Keep the test and bench objects (intermediate files of the chained rules).
.SECONDARY:
all: $(BUILD)/anisoparam $(DAEMON)

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -c $< -o $@

$(CORE_LIB): $(call obj,$(CORE_SRC))
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(API_LIB): $(call obj,$(API_SRC))
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/anisoparam: $(call obj,$(CLI_SRC)) $(PLATFORM_OBJ) $(API_LIB) $(CORE_LIB)
	$(CC) $(ALLCFLAGS) -o $@ $^ $(API_LIBS) $(CORE_LIBS) -ldl

$(BUILD)/anisoparamd: $(SERVER_OBJ) $(PLATFORM_OBJ) $(API_LIB) $(CORE_LIB)
	$(CC) $(ALLCFLAGS) -o $@ $^ $(SERVER_LIBS) $(API_LIBS) $(CORE_LIBS) -ldl

$(BUILD)/tests/%: $(BUILD)/obj/tests/unit/%.o $(SUPPORT_OBJ) $(API_LIB) $(CORE_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALLCFLAGS) -o $@ $^ $(API_LIBS) $(CORE_LIBS) $(TEST_LIBS)

$(BUILD)/tests/http_%: $(BUILD)/obj/tests/http/%.o $(SUPPORT_OBJ) $(API_LIB) $(CORE_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALLCFLAGS) -o $@ $^ $(API_LIBS) $(CORE_LIBS) $(TEST_LIBS)

# Benchmarks run with the binaries' process tuning (platform/).
$(BUILD)/bench/%: $(BUILD)/obj/tests/bench/%.o $(SUPPORT_OBJ) $(PLATFORM_OBJ) $(API_LIB) $(CORE_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALLCFLAGS) -o $@ $^ $(API_LIBS) $(CORE_LIBS) $(TEST_LIBS) -ldl

# Builds, then runs the daemon in the foreground (flags via ARGS="--port 9000 ...").
run: all
	$(BUILD)/anisoparamd $(ARGS)

tests-build: all $(UNIT_BIN) $(HTTP_BIN)

test: tests-build
	BUILD=$(BUILD) tests/run.sh

check: layering format
	$(MAKE) WERROR=-Werror BUILD=$(BUILD)/check test

sanitize:
	$(MAKE) BUILD=$(BUILD)/san OPT="-O1 -g -fno-omit-frame-pointer" \
	    SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined" test

# libFuzzer entry points (tests/fuzz/fuzz_*.c), ASan and UBSan, built with
# clang (Debian's clang has libFuzzer) from objects of the same rules as the
# rest; tests/fuzz/run.sh makes the seed corpora and runs each target for
# FUZZ_SECONDS. A crash fails it and keeps the input in build/fuzz/artifacts.
FUZZ_SECONDS ?= 60
FUZZ_CC      ?= clang
FUZZ_SRC      = $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_BIN      = $(patsubst tests/fuzz/%.c,$(BUILD)/fuzzers/%,$(FUZZ_SRC))

fuzz:
	$(MAKE) BUILD=$(BUILD)/fuzz CC=$(FUZZ_CC) OPT="-O1 -g -fno-omit-frame-pointer" \
	    SAN="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" fuzzers
	BUILD=$(BUILD)/fuzz FUZZ_SECONDS=$(FUZZ_SECONDS) tests/fuzz/run.sh

fuzzers: $(FUZZ_BIN)

# fuzz_multipart drives server/multipart.c through libmicrohttpd.
$(BUILD)/fuzzers/%: $(BUILD)/obj/tests/fuzz/%.o $(call obj,server/multipart.c) $(API_LIB) $(CORE_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALLCFLAGS) -fsanitize=fuzzer -o $@ $^ $(SERVER_LIBS) $(API_LIBS) $(CORE_LIBS)

# CGAL 5.5's parameterization, the bench's reference point: only when Debian's
# libcgal-dev and libeigen3-dev are there (scripts/install-deps.sh --bench).
CXX       ?= c++
CGAL_HDR   = /usr/include/CGAL/Surface_mesh_parameterization/parameterize.h
EIGEN_HDR  = /usr/include/eigen3/Eigen/Sparse
CGAL_BENCH = $(if $(and $(wildcard $(CGAL_HDR)),$(wildcard $(EIGEN_HDR))),$(BUILD)/bench/cgal_bench)

$(BUILD)/bench/cgal_bench: tests/bench/cgal_bench.cpp
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 -O2 -DNDEBUG -DCGAL_EIGEN3_ENABLED -I/usr/include/eigen3 -o $@ $< -lgmp -lmpfr

bench: all $(BENCH_BIN) $(CGAL_BENCH)
	@[ -n "$(CGAL_BENCH)" ] || echo "bench: CGAL or Eigen is not installed: no CGAL column (scripts/install-deps.sh --bench)"
	BUILD=$(BUILD) tests/bench/run.sh

# The layers (STYLE.md): core/ <- api/ <- server/, cli/; platform/ is for
# the binaries only. core/ is pure numerics: no HTTP, JSON, threads or I/O.
SRC_DIRS = core api server cli platform
layering:
	@! grep -nE '#include *[<"](microhttpd|cjson/cJSON|pthread)\.h' core/*.c core/*.h \
	    || { echo "layering: core/ includes a forbidden header"; exit 1; }
	@! grep -nE '(^|[^a-z_])(fopen|fprintf|printf|puts|fputs|exit|abort)[[:space:]]*\(' core/*.c \
	    || { echo "layering: core/ does I/O or exits"; exit 1; }
	@! grep -nE '#include *"(api|server|cli|platform)/' core/*.c core/*.h \
	    || { echo "layering: core/ includes a higher layer"; exit 1; }
	@! grep -nE '#include *"(server|cli|platform)/' api/*.c api/*.h \
	    || { echo "layering: api/ includes server/, cli/ or platform/"; exit 1; }
	@! grep -nE '#include *"(server|cli)/' platform/*.c platform/*.h \
	    || { echo "layering: platform/ includes server/ or cli/"; exit 1; }
	@! grep -nE '#include *"server/' cli/*.c cli/*.h \
	    || { echo "layering: cli/ includes server/"; exit 1; }
	@scripts/check-functions.sh 80 $(foreach d,$(SRC_DIRS),$(wildcard $(d)/*.c)) \
	    || { echo "layering: functions longer than 80 lines"; exit 1; }
	@echo "layering ok"

format:
	@if command -v clang-format >/dev/null; then \
	    clang-format --dry-run --Werror $(foreach d,$(SRC_DIRS),$(wildcard $(d)/*.[ch])) \
	    && echo "format ok"; else echo "format: clang-format not installed, skipped"; fi

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)

# testlib.c finds tests/data/meshes from any working directory, as a last
# resort at the path of the sources it was built from.
$(BUILD)/obj/tests/support/testlib.o: CPPFLAGS += -DAP_SOURCE_DIR='"$(CURDIR)"'

# server/openapi.c embeds server/openapi.json with .incbin, which -MMD cannot see.
$(BUILD)/obj/server/openapi.o: server/openapi.json

# server/static_files.c embeds the web viewer (server/viewer/) and three.js
# from Debian's libjs-three (THREE_DIR) the same way.
THREE_DIR ?= /usr/share/javascript/three
THREE_FILES = $(THREE_DIR)/build/three.module.js $(THREE_DIR)/examples/jsm/controls/OrbitControls.js
$(BUILD)/obj/server/static_files.o $(BUILD)/obj/tests/http/test_static.o: \
    CPPFLAGS += -DSRV_THREE_DIR='"$(THREE_DIR)"'
$(BUILD)/obj/server/static_files.o: $(wildcard server/viewer/*) $(THREE_FILES)
$(THREE_FILES):
	@echo "$@ is missing: install libjs-three (scripts/install-deps.sh)" >&2; exit 1
