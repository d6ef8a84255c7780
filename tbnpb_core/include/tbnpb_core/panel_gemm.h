// A small matrix product for the online update's batches: y = A x + b with A a fixed weight
// matrix (m x k) packed once into row panels, x a batch of a few columns (n <= ~24). Built for
// AVX-512 in its own translation unit and chosen at run time; panelGemmAvailable() says
// whether this CPU (and this build) can run it. Callers keep a plain Eigen path for the rest.
#pragma once

#include <cstddef>

namespace tbnpb {
namespace panel_gemm {

// Rows are padded to a multiple of kRowAlign; a packed matrix and an output hold paddedRows(m)
// rows (the padding rows are zero in A and b, so they come out zero).
constexpr int kRowAlign = 16;
inline int paddedRows(int m) { return (m + kRowAlign - 1) / kRowAlign * kRowAlign; }
// Floats of a packed m x k matrix.
inline size_t packedSize(int m, int k) { return static_cast<size_t>(paddedRows(m)) * static_cast<size_t>(k); }

// True when the kernel is compiled in and this CPU has AVX-512F.
bool available();

// Packs a (m x k, column-major, leading dimension lda) into `out` (packedSize(m, k) floats):
// panels of 32 rows (the last one 16 when paddedRows(m) is not a multiple of 32), each stored
// column after column, zero in the padding rows.
void pack(const float* a, int m, int k, std::ptrdiff_t lda, float* out);

// y = A x + bias for the first n columns: `packed` from pack(a, m, k), x (k x n, leading
// dimension ldx), bias paddedRows(m) floats or null for zero, y (paddedRows(m) x n, leading
// dimension ldy; all padded rows are written). Only call when available().
void multiply(const float* packed, int m, int k, const float* x, std::ptrdiff_t ldx, int n, const float* bias, float* y,
              std::ptrdiff_t ldy);

}  // namespace panel_gemm
}  // namespace tbnpb
