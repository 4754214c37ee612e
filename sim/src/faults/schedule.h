#pragma once

#include <cstddef>
#include <vector>

namespace cbfnav::sim {

/// A scheduled fault fires on the first sample taken at or after its time: true when
/// times[*next] (sorted) is due at stamp_s, which then moves *next on by one.
inline bool TakeScheduled(const std::vector<double>& times, std::size_t* next, double stamp_s) {
  if (*next >= times.size() || stamp_s < times[*next]) return false;
  ++*next;
  return true;
}

/// True when t_s lies in any of the windows.
template <typename Windows>
bool InAnyWindow(const Windows& windows, double t_s) {
  for (const auto& w : windows) {
    if (w.Contains(t_s)) return true;
  }
  return false;
}

}  // namespace cbfnav::sim
