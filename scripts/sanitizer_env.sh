# Sourced by scripts/sanitize.sh and scripts/fuzz.sh: where the sanitizer build lives and the
# sanitizer options that make every report fatal (tests/sanitizers/ has the suppressions).
CBFNAV_SANITIZE_BUILD=${CBFNAV_SANITIZE_BUILD:-build/sanitize}
supp="$PWD/tests/sanitizers"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:print_stacktrace=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
