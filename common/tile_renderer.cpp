#include "common/tile_renderer.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

namespace gibench {

FlushDenormalsGuard::FlushDenormalsGuard() : saved_(_mm_getcsr()) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

FlushDenormalsGuard::~FlushDenormalsGuard() {
  _mm_setcsr(saved_);
}

}  // namespace gibench
