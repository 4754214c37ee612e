#pragma once

namespace cbfnav::sim {

/// Sets flush-to-zero and denormals-are-zero on this thread's SSE unit (MXCSR) for its lifetime
/// and restores the previous mode after. Put one around a simulation run: a state that decays
/// toward rest (rotors spun down, a drone settled on a platform, a converged controller) reaches
/// denormal floats after a few seconds to minutes, and every operation on them costs ~30x.
/// The plant also flushes its own state (QuadrotorParams::flush_denormals); this guard covers
/// the controllers and everything else in the loop. A no-op on targets without SSE.
class ScopedFlushDenormals {
 public:
  ScopedFlushDenormals();
  ~ScopedFlushDenormals();
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

  /// Whether this target can flush denormals (x86 with SSE).
  static bool Supported();

 private:
  unsigned int saved_mxcsr_ = 0;
};

}  // namespace cbfnav::sim
