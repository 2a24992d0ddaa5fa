"""Tests of gustenv.gusts (a package so that test module names cannot clash with other folders)."""
