"""Test-only code shared by the tests, the benchmarks and `make bags`: not part of any product package."""
