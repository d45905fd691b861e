# Builds against an installed mvfit found by pkg-config only, e.g.
#   PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig make
# Running needs the library on the loader path (LD_LIBRARY_PATH=$PREFIX/lib)
# unless it is installed in a system directory.
CC ?= cc
CFLAGS ?= -O2 -Wall -Wextra
MVFIT_CFLAGS := $(shell pkg-config --cflags mvfit)
MVFIT_LIBS := $(shell pkg-config --libs mvfit)
OUT ?= .

$(OUT)/mvfit-counts: main.c
	@test -n "$(MVFIT_LIBS)" || { echo "pkg-config cannot find mvfit (set PKG_CONFIG_PATH)"; exit 1; }
	$(CC) -std=c11 $(CFLAGS) $(MVFIT_CFLAGS) -o $@ main.c $(MVFIT_LIBS)

clean:
	rm -f $(OUT)/mvfit-counts

.PHONY: clean
