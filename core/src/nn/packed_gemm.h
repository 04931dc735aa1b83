#pragma once
// Matrix products against a weight packed once for many calls (internal to
// libzoo_core: the GRUs' recurrence and training node; zoo::nn::linear's
// layers run on oneDNN, onednn_matmul.h, docs/kernels.md).
// Torch-free: rows of floats. Outputs must not overlap inputs (A and h are
// read again after parts of C / out are written).
//
// Why: a recurrent step multiplies a few rows by the same weight at every
// step ([9..180, H] x [H, 3H] at batch 1). Debian's OpenBLAS picks its AVX2
// ("Haswell") kernels on AMD's AVX-512 CPUs and LibTorch's bf16 products
// re-plan and re-pack the weight at each call: at those shapes they reach
// 35-60 (fp32) and 15-110 (bf16) GFLOP/s on one core here, against 150-190
// and 200-270 for these kernels (the weight packed in column panels of 16
// once, the rows streamed past it; docs/results/README.md "Packed recurrent
// products"). AVX-512 only (F, BW, DQ, VL; AVX512_BF16 for bf16): callers
// ask packed_products_supported() and otherwise multiply with LibTorch.
#include <cstdint>
#include <vector>

#include "gru_cell_kernel.h"

namespace zoo::nn::kernel {

// Whether this CPU runs the kernels below (bf16: also AVX512_BF16).
bool packed_products_supported(bool bf16);

// Rows a thread takes at a time (at::parallel_for's grain) for rows that
// cost `work_per_row` flops: at least 48 (the kernels' own block of rows)
// and about a MFLOP, so that waking another thread pays for itself.
inline int64_t rows_per_task(int64_t work_per_row) {
  const int64_t per_task = (int64_t{1} << 20) / (work_per_row > 0 ? work_per_row : 1);
  return per_task > 48 ? per_task : 48;
}

// B [k, n] packed for C = A B: column panels of 16 (the last one padded
// with zeros), in fp32 [panel][k][16] or, for bf16, the pairs of
// consecutive k of each column side by side, [panel][ceil(k / 2)][16][2]
// (the operand layout of AVX512_BF16's dot product). bf16 values are
// rounded to nearest even, as LibTorch's casts round.
struct PackedMatrix {
  int64_t k = 0, n = 0, panels = 0;
  bool bf16 = false;
  std::vector<float> f32;
  std::vector<uint16_t> b16;
};

// B(i, j) = b[i * stride_k + j * stride_n].
PackedMatrix pack_matrix(const float* b, int64_t k, int64_t n, int64_t stride_k, int64_t stride_n,
                         bool bf16);

// W_hh^T of a GRU (w_hh [3H, H] row-major, torch's gate order r, z, n) with
// its panels ordered r, z, n for each 16 hidden units, so that one tile of
// the product holds all three gates of its units (gru_rows_packed only:
// packed_gemm would give its columns in that order). Requires H % 16 == 0.
PackedMatrix pack_gru_weight(const float* w_hh, int64_t hidden, bool bf16);

// Rows [begin, end) of C = A B, or C += A B when accumulate: A [rows, k]
// and C [rows, n] float rows lda / ldc apart. For bf16, A's values are
// rounded to bf16 as B's; products are summed in fp32 (so the result is
// not rounded to bf16 as LibTorch's bf16 product is).
void packed_gemm(const float* a, int64_t lda, const PackedMatrix& b, float* c, int64_t ldc,
                 bool accumulate, int64_t begin, int64_t end);
// C [m, n] (ldc) += A^T B = sum over rows r of A[r]^T B[r], for A [rows, m]
// and B [rows, n] float rows lda / ldb apart (a weight gradient summed over
// a batch's rows; neither is packed: both are read row by row). fp32.
void sum_outer_products(const float* a, int64_t lda, const float* b, int64_t ldb, int64_t rows,
                        int64_t m, int64_t n, float* c, int64_t ldc);

// Rows [begin, end) of C = A W^T (+ bias [n] when not null) by dot
// products of A's and W's rows, a block of 3 rows x 8 columns at a time:
// no packing, for a narrow C (n <= 16 columns, where a tile of 16 lanes
// would be mostly idle) or for a few rows (where packing the weight costs
// more than the product). A [rows, k] (lda), W [n, k] row-major (ldw), C
// (ldc). fp32.
void dot_products(const float* a, int64_t lda, const float* w, int64_t ldw, const float* bias,
                  int64_t k, int64_t n, float* c, int64_t ldc, int64_t begin, int64_t end);

// Rows [begin, end) of the GRU step of `g` (gru_cell_kernel.h) with
// gh = h W_hh^T computed here from the packed weight and used while it is
// in registers (g.gh is not read; g.b_hh is added): the product and the
// gate pass in one sweep over the rows. Only the hidden units of groups
// [unit_begin, unit_end) of 16 when given (-1: to H / 16): each group's
// outputs need only its own panels, so that threads can share few rows.
void gru_rows_packed(const GruRows& g, const PackedMatrix& w_hh, int64_t begin, int64_t end,
                     int64_t unit_begin = 0, int64_t unit_end = -1);

}  // namespace zoo::nn::kernel
