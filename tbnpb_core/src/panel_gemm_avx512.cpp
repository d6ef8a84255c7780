// The AVX-512 kernel of panel_gemm.h. This file alone is compiled with -mavx512f; it includes
// nothing but the intrinsics header, and everything in it but the entry point has internal
// linkage, so no AVX-512 code can stand in for an inline function of another translation unit.
#include <immintrin.h>

#include <cstddef>

namespace tbnpb {
namespace panel_gemm {
namespace {

// One panel of 16 * V rows times NS columns: V * NS accumulators stay in registers (at most 24
// of the 32 zmm), each step loads V vectors of the panel and broadcasts one x per column.
template <int V, int NS>
void panelBlock(const float* a, int k, const float* x, std::ptrdiff_t ldx, const float* bias, float* y,
                std::ptrdiff_t ldy) {
  __m512 acc[V][NS];
#pragma GCC unroll 2
  for (int v = 0; v < V; ++v) {
    const __m512 b = bias ? _mm512_loadu_ps(bias + 16 * v) : _mm512_setzero_ps();
#pragma GCC unroll 12
    for (int s = 0; s < NS; ++s) acc[v][s] = b;
  }
  for (int c = 0; c < k; ++c) {
    __m512 av[V];
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) av[v] = _mm512_loadu_ps(a + static_cast<std::ptrdiff_t>(c) * 16 * V + 16 * v);
#pragma GCC unroll 12
    for (int s = 0; s < NS; ++s) {
      const __m512 xv = _mm512_set1_ps(x[s * ldx + c]);
#pragma GCC unroll 2
      for (int v = 0; v < V; ++v) acc[v][s] = _mm512_fmadd_ps(av[v], xv, acc[v][s]);
    }
  }
#pragma GCC unroll 12
  for (int s = 0; s < NS; ++s) {
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) _mm512_storeu_ps(y + s * ldy + 16 * v, acc[v][s]);
  }
}

constexpr int kMaxColumns = 12;  // 2 * 12 accumulators + 2 panel vectors + 1 broadcast <= 32 zmm

template <int V>
void panelColumns(const float* a, int k, const float* x, std::ptrdiff_t ldx, int ns, const float* bias, float* y,
                  std::ptrdiff_t ldy) {
  switch (ns) {
#define TBNPB_PANEL_CASE(N)                       \
  case N:                                         \
    panelBlock<V, N>(a, k, x, ldx, bias, y, ldy); \
    break;
    TBNPB_PANEL_CASE(1)
    TBNPB_PANEL_CASE(2)
    TBNPB_PANEL_CASE(3)
    TBNPB_PANEL_CASE(4)
    TBNPB_PANEL_CASE(5)
    TBNPB_PANEL_CASE(6)
    TBNPB_PANEL_CASE(7)
    TBNPB_PANEL_CASE(8)
    TBNPB_PANEL_CASE(9)
    TBNPB_PANEL_CASE(10)
    TBNPB_PANEL_CASE(11)
    TBNPB_PANEL_CASE(12)
#undef TBNPB_PANEL_CASE
    default:
      break;
  }
}

}  // namespace

void multiplyAvx512(const float* packed, int m, int k, const float* x, std::ptrdiff_t ldx, int n, const float* bias,
                    float* y, std::ptrdiff_t ldy) {
  const int m_pad = (m + 15) / 16 * 16;
  // Columns in near-equal chunks of at most kMaxColumns (20 -> 10 + 10 rather than 12 + 8).
  const int chunks = (n + kMaxColumns - 1) / kMaxColumns;
  for (int ch = 0; ch < chunks; ++ch) {
    const int c0 = n * ch / chunks, ns = n * (ch + 1) / chunks - c0;
    const float* xc = x + c0 * ldx;
    float* yc = y + c0 * ldy;
    for (int p0 = 0; p0 < m_pad; p0 += 32) {
      const float* panel = packed + static_cast<std::ptrdiff_t>(p0) * k;
      const float* b = bias ? bias + p0 : nullptr;
      if (m_pad - p0 >= 32) {
        panelColumns<2>(panel, k, xc, ldx, ns, b, yc + p0, ldy);
      } else {
        panelColumns<1>(panel, k, xc, ldx, ns, b, yc + p0, ldy);
      }
    }
  }
}

}  // namespace panel_gemm
}  // namespace tbnpb
