#!/bin/sh
# The scenario checker's launcher for the game: `droidlet run ...` with --backend minetest.
# DROIDLET_BIN is the droidlet program (set by the test).
exec "${DROIDLET_BIN:?set DROIDLET_BIN to the droidlet program}" "$@" --backend minetest
