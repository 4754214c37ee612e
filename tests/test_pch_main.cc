// The owner of the tests' precompiled header (tests/test_pch.h); it has no tests of its own and is
// not registered with CTest.
