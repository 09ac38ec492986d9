# Build the examples against an installed dt2 (make install PREFIX=...; then
# PKG_CONFIG_PATH=PREFIX/lib/pkgconfig make -C examples).
CC     ?= cc
CFLAGS ?= -O2 -std=c11 -Wall -Wextra
covariant: covariant.c
	$(CC) $(CFLAGS) $< -o $@ $$(pkg-config --cflags --libs dt2) -lm
clean:
	rm -f covariant
.PHONY: clean
