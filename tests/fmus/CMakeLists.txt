# Test FMUs: see tests/fmus/README in progress
