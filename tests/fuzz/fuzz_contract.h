#pragma once

// The contract every fuzz target checks: a loader either returns or throws std::invalid_argument
// or std::runtime_error with a message. Anything else is a bug, and it aborts, so that libFuzzer
// and the corpus runner (corpus_runner.cc) both report it as a crash with the input that did it.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <typeinfo>

namespace cbfnav::fuzz {

[[noreturn]] inline void Violation(const char* what, const char* detail) {
  std::fprintf(stderr, "fuzz contract violated: %s: %s\n", what, detail);
  std::abort();
}

/// Runs load(); returns whether it accepted the input.
template <class Load>
bool AcceptsOrRejectsCleanly(Load&& load) {
  try {
    load();
    return true;
  } catch (const std::invalid_argument& e) {
    if (*e.what() == '\0') Violation("std::invalid_argument without a message", "");
  } catch (const std::runtime_error& e) {
    if (*e.what() == '\0') Violation("std::runtime_error without a message", "");
  } catch (const std::exception& e) {
    Violation(typeid(e).name(), e.what());
  } catch (...) {
    Violation("a non-std exception", "");
  }
  return false;
}

}  // namespace cbfnav::fuzz
