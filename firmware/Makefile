# adaptleg firmware: the host build (a shared library the Python tests load, and the C unit
# tests) and, with arm-none-eabi-gcc, the Cortex-M4F objects of the boards.
#   make host      build/host/libadaptleg_fw.so and build/host/test_steps
#   make test      run the C unit tests
#   make clean

CC ?= cc
WARNINGS = -std=c99 -Wall -Wextra -Werror -Wdouble-promotion -Wconversion -Wshadow -pedantic
CFLAGS_HOST = $(WARNINGS) -O2 -fPIC -Iinclude -ffp-contract=off
SOURCES = $(wildcard src/*.c)
HEADERS = $(wildcard include/*.h)
HOST = build/host

.PHONY: host test clean

host: $(HOST)/libadaptleg_fw.so $(HOST)/test_steps

$(HOST)/libadaptleg_fw.so: $(SOURCES) $(HEADERS)
	mkdir -p $(HOST)
	$(CC) $(CFLAGS_HOST) -shared -o $@ $(SOURCES) -lm

$(HOST)/test_steps: tests/test_steps.c $(SOURCES) $(HEADERS)
	mkdir -p $(HOST)
	$(CC) $(CFLAGS_HOST) -o $@ tests/test_steps.c $(SOURCES) -lm

test: host
	./$(HOST)/test_steps

clean:
	rm -rf build
