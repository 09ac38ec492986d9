# Build the examples against an installed dt2 (make install PREFIX=...; then
# PKG_CONFIG_PATH=PREFIX/lib/pkgconfig make -C examples).
CC     ?= cc
CFLAGS ?= -O2 -std=c11 -Wall -Wextra
all: covariant many_forms
covariant: covariant.c
	$(CC) $(CFLAGS) $< -o $@ $$(pkg-config --cflags --libs dt2) -lm
many_forms: many_forms.c
	$(CC) $(CFLAGS) $< -o $@ $$(pkg-config --cflags --libs dt2) -lm
clean:
	rm -f covariant many_forms
.PHONY: all clean
