#include "cbfnav/sim/plant/denormals.h"

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define CBFNAV_HAS_MXCSR 1
#endif

namespace cbfnav::sim {
namespace {

#ifdef CBFNAV_HAS_MXCSR
constexpr unsigned int kFlushToZero = 0x8000;      // MXCSR bit 15
constexpr unsigned int kDenormalsAreZero = 0x0040;  // MXCSR bit 6
#endif

}  // namespace

ScopedFlushDenormals::ScopedFlushDenormals() {
#ifdef CBFNAV_HAS_MXCSR
  saved_mxcsr_ = _mm_getcsr();
  _mm_setcsr(saved_mxcsr_ | kFlushToZero | kDenormalsAreZero);
#endif
}

ScopedFlushDenormals::~ScopedFlushDenormals() {
#ifdef CBFNAV_HAS_MXCSR
  _mm_setcsr(saved_mxcsr_);
#endif
}

bool ScopedFlushDenormals::Supported() {
#ifdef CBFNAV_HAS_MXCSR
  return true;
#else
  return false;
#endif
}

}  // namespace cbfnav::sim
