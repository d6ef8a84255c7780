#include "tbnpb_core/panel_gemm.h"

#include <algorithm>

namespace tbnpb {
namespace panel_gemm {

#ifdef TBNPB_PANEL_GEMM_AVX512
// Defined in panel_gemm_avx512.cpp, which alone is compiled for AVX-512.
void multiplyAvx512(const float* packed, int m, int k, const float* x, std::ptrdiff_t ldx, int n, const float* bias,
                    float* y, std::ptrdiff_t ldy);
#endif

bool available() {
#ifdef TBNPB_PANEL_GEMM_AVX512
  // libgcc's check includes the OS's support of the AVX-512 register state (XCR0).
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  return has;
#else
  return false;
#endif
}

void pack(const float* a, int m, int k, std::ptrdiff_t lda, float* out) {
  const int m_pad = paddedRows(m);
  for (int p0 = 0; p0 < m_pad; p0 += 32) {
    const int width = std::min(32, m_pad - p0);
    float* panel = out + static_cast<std::ptrdiff_t>(p0) * k;
    for (int c = 0; c < k; ++c) {
      for (int r = 0; r < width; ++r) {
        const int row = p0 + r;
        panel[static_cast<std::ptrdiff_t>(c) * width + r] =
            row < m ? a[static_cast<std::ptrdiff_t>(c) * lda + row] : 0.f;
      }
    }
  }
}

void multiply(const float* packed, int m, int k, const float* x, std::ptrdiff_t ldx, int n, const float* bias, float* y,
              std::ptrdiff_t ldy) {
#ifdef TBNPB_PANEL_GEMM_AVX512
  multiplyAvx512(packed, m, k, x, ldx, n, bias, y, ldy);
#else
  (void)packed, (void)m, (void)k, (void)x, (void)ldx, (void)n, (void)bias, (void)y, (void)ldy;
#endif
}

}  // namespace panel_gemm
}  // namespace tbnpb
