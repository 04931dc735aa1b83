// packed_gemm.h's kernels: AVX-512 intrinsics, each function compiled for
// the instruction set it uses (target attributes) and called only where
// packed_products_supported() says that the CPU has it.
//
// A tile is up to 6 rows x 4 panels (16 columns each) of C in 24 of the 32
// vector registers: per step of k, 4 loads of B, one broadcast of A a row
// and 24 fused multiply-adds (fp32) or bf16 dot products of a k pair
// (AVX512_BF16's vdpbf16ps). Rows are taken 48 at a time (converted to
// bf16 first where the product is bf16); for each run of panels every row
// tile of the 48 passes it, so that the panels and the rows stay in cache.
#include "packed_gemm.h"

#include "zoo/cpu.h"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

// GCC 12 warns of the _mm512_undefined_* operands inside its own intrinsic
// headers wherever they are inlined (GCC bug 105593, fixed in GCC 13): as
// "may be used" or, in _mm512_reduce_add_ps's extracts, as "is used".
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

#define ZOO_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,fma")))
#define ZOO_AVX512_BF16 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,fma,avx512bf16")))

namespace zoo::nn::kernel {
namespace {

constexpr int64_t kLanes = 16;      // columns of a panel
constexpr int64_t kTileRows = 6;    // rows of a tile
constexpr int64_t kTilePanels = 4;  // panels of a tile
constexpr int64_t kChunk = 48;      // rows taken at a time

uint16_t to_bf16(float f) {  // round to nearest even; NaN stays NaN
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  if ((u & 0x7fffffffu) > 0x7f800000u) return static_cast<uint16_t>((u >> 16) | 0x40u);
  u += 0x7fffu + ((u >> 16) & 1u);
  return static_cast<uint16_t>(u >> 16);
}

// One tile: C rows [rows] x panels [panels] over the depth (k for fp32, k
// pairs for bf16). dst is C's first value of the tile (ld apart); the last
// panel writes only the columns of `last_mask`.
struct TileArgs {
  const void* a = nullptr;  // fp32 rows, or bf16 pair rows
  int64_t lda = 0;          // in floats, or in pairs
  const void* b = nullptr;  // the first panel
  int64_t depth = 0;
  float* dst = nullptr;
  int64_t ldd = 0;
  bool accumulate = false;
  __mmask16 last_mask = 0xffff;
};
using TileFn = void (*)(const TileArgs&);

// A tile's accumulators from C (zeros when c is null) and back; the last
// panel's columns `last_mask` only.
template <int MR, int NR>
ZOO_AVX512 __attribute__((always_inline)) inline void load_tile(__m512 (&acc)[MR][NR],
                                                                const float* c, int64_t ldc,
                                                                __mmask16 last_mask) {
  for (int i = 0; i < MR; ++i)
    for (int q = 0; q < NR; ++q)
      acc[i][q] = !c           ? _mm512_setzero_ps()
                  : q + 1 < NR ? _mm512_loadu_ps(c + i * ldc + q * kLanes)
                               : _mm512_maskz_loadu_ps(last_mask, c + i * ldc + q * kLanes);
}
// A tile's accumulators for C = A B: zeros, or C itself (accumulate).
template <int MR, int NR>
ZOO_AVX512 __attribute__((always_inline)) inline void start_tile(__m512 (&acc)[MR][NR],
                                                                 const TileArgs& t) {
  load_tile<MR, NR>(acc, t.accumulate ? t.dst : nullptr, t.ldd, t.last_mask);
}
template <int MR, int NR>
ZOO_AVX512 __attribute__((always_inline)) inline void store_tile(const __m512 (&acc)[MR][NR],
                                                                 float* c, int64_t ldc,
                                                                 __mmask16 last_mask) {
  for (int i = 0; i < MR; ++i) {
    for (int q = 0; q + 1 < NR; ++q)
      _mm512_storeu_ps(c + i * ldc + q * kLanes, acc[i][q]);
    _mm512_mask_storeu_ps(c + i * ldc + (NR - 1) * kLanes, last_mask, acc[i][NR - 1]);
  }
}

template <int MR, int NR>
ZOO_AVX512 void tile_f32(const TileArgs& t) {
  const float* a = static_cast<const float*>(t.a);
  const float* b = static_cast<const float*>(t.b);
  const int64_t panel = t.depth * kLanes;
  __m512 acc[MR][NR];
  start_tile<MR, NR>(acc, t);
  for (int64_t k = 0; k < t.depth; ++k) {
    __m512 bv[NR];
    for (int q = 0; q < NR; ++q)
      bv[q] = _mm512_loadu_ps(b + q * panel + k * kLanes);
    for (int i = 0; i < MR; ++i) {
      const __m512 av = _mm512_set1_ps(a[i * t.lda + k]);
      for (int q = 0; q < NR; ++q)
        acc[i][q] = _mm512_fmadd_ps(av, bv[q], acc[i][q]);
    }
  }
  store_tile<MR, NR>(acc, t.dst, t.ldd, t.last_mask);
}

template <int MR, int NR>
ZOO_AVX512_BF16 void tile_bf16(const TileArgs& t) {
  const auto* a = static_cast<const uint16_t*>(t.a);  // bf16 pairs
  const uint16_t* b = static_cast<const uint16_t*>(t.b);
  const int64_t panel = t.depth * 2 * kLanes;
  __m512 acc[MR][NR];
  start_tile<MR, NR>(acc, t);
  for (int64_t p = 0; p < t.depth; ++p) {
    __m512bh bv[NR];
    for (int q = 0; q < NR; ++q)
      bv[q] = (__m512bh)_mm512_loadu_si512(b + q * panel + p * 2 * kLanes);
    for (int i = 0; i < MR; ++i) {
      int32_t pair;  // the two bf16 of A's row i at k = 2p, 2p + 1
      std::memcpy(&pair, a + 2 * (i * t.lda + p), sizeof pair);
      const __m512bh av = (__m512bh)_mm512_set1_epi32(pair);
      for (int q = 0; q < NR; ++q)
        acc[i][q] = _mm512_dpbf16_ps(acc[i][q], av, bv[q]);
    }
  }
  store_tile<MR, NR>(acc, t.dst, t.ldd, t.last_mask);
}

#define ZOO_TILE_ROW(fn, m) \
  { &fn<m, 1>, &fn<m, 2>, &fn<m, 3>, &fn<m, 4> }
constexpr TileFn kTilesF32[kTileRows][kTilePanels] = {
    ZOO_TILE_ROW(tile_f32, 1), ZOO_TILE_ROW(tile_f32, 2), ZOO_TILE_ROW(tile_f32, 3),
    ZOO_TILE_ROW(tile_f32, 4), ZOO_TILE_ROW(tile_f32, 5), ZOO_TILE_ROW(tile_f32, 6)};
constexpr TileFn kTilesBf16[kTileRows][kTilePanels] = {
    ZOO_TILE_ROW(tile_bf16, 1), ZOO_TILE_ROW(tile_bf16, 2), ZOO_TILE_ROW(tile_bf16, 3),
    ZOO_TILE_ROW(tile_bf16, 4), ZOO_TILE_ROW(tile_bf16, 5), ZOO_TILE_ROW(tile_bf16, 6)};
#undef ZOO_TILE_ROW

// C tile [MR, NR panels] += sum over `rows` rows of a[r, 0..MR)^T b[r, panels]
// (sum_outer_products): A and B read in place; when Masked, the last
// panel's columns `last_mask` only (B's loads masked too, so that no row is
// read past its end). Full panels load B unmasked: with a masked load in
// the loop GCC 12 stores all 24 accumulators to the stack every row (3x
// slower, 60 against 190 GFLOP/s at RHINO's [192, 48] x [48, 64]).
template <int MR, int NR, bool Masked>
ZOO_AVX512 void tile_outer(const float* a, int64_t lda, const float* b, int64_t ldb, int64_t rows,
                           float* c, int64_t ldc, __mmask16 last_mask) {
  __m512 acc[MR][NR];
  load_tile<MR, NR>(acc, c, ldc, last_mask);
  for (int64_t r = 0; r < rows; ++r) {
    __m512 bv[NR];
    for (int q = 0; q < NR; ++q)
      bv[q] = Masked && q + 1 == NR ? _mm512_maskz_loadu_ps(last_mask, b + r * ldb + q * kLanes)
                                    : _mm512_loadu_ps(b + r * ldb + q * kLanes);
    for (int i = 0; i < MR; ++i) {
      const __m512 av = _mm512_set1_ps(a[r * lda + i]);
      for (int q = 0; q < NR; ++q)
        acc[i][q] = _mm512_fmadd_ps(av, bv[q], acc[i][q]);
    }
  }
  store_tile<MR, NR>(acc, c, ldc, last_mask);
}
using OuterFn = void (*)(const float*, int64_t, const float*, int64_t, int64_t, float*, int64_t,
                         __mmask16);
#define ZOO_OUTER_ROW(m, masked)                                                     \
  {                                                                                  \
    &tile_outer<m, 1, masked>, &tile_outer<m, 2, masked>, &tile_outer<m, 3, masked>, \
        &tile_outer<m, 4, masked>                                                    \
  }
#define ZOO_OUTER_TILES(masked)                                                      \
  {                                                                                  \
    ZOO_OUTER_ROW(1, masked), ZOO_OUTER_ROW(2, masked), ZOO_OUTER_ROW(3, masked),    \
        ZOO_OUTER_ROW(4, masked), ZOO_OUTER_ROW(5, masked), ZOO_OUTER_ROW(6, masked) \
  }
// [masked][tile rows - 1][panels - 1]
constexpr OuterFn kOuterTiles[2][kTileRows][kTilePanels] = {ZOO_OUTER_TILES(false),
                                                            ZOO_OUTER_TILES(true)};
#undef ZOO_OUTER_TILES
#undef ZOO_OUTER_ROW

// Rows of A as bf16 pairs, [rows][pairs] (k padded with a zero when odd).
ZOO_AVX512_BF16 void rows_to_bf16(const float* a, int64_t lda, int64_t rows, int64_t k,
                                  int64_t pairs, uint16_t* out) {
  for (int64_t r = 0; r < rows; ++r) {
    const float* src = a + r * lda;
    uint16_t* dst = out + r * 2 * pairs;
    int64_t i = 0;
    for (; i + kLanes <= k; i += kLanes)
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + i),
                          (__m256i)_mm512_cvtneps_pbh(_mm512_loadu_ps(src + i)));
    if (i < k) {
      const auto m = static_cast<__mmask16>((1u << (k - i)) - 1u);
      _mm256_mask_storeu_epi16(dst + i, m,
                               (__m256i)_mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(m, src + i)));
    }
    if (k % 2) dst[k] = 0;
  }
}

// The operand of a chunk of rows: A itself (fp32), or its rows in bf16.
struct ChunkOperand {
  const void* a;
  int64_t lda;
};
ChunkOperand chunk_operand(const float* a, int64_t lda, int64_t rows, const PackedMatrix& b,
                           std::vector<uint16_t>& scratch) {
  if (!b.bf16) return {a, lda};
  const int64_t pairs = (b.k + 1) / 2;
  scratch.resize(static_cast<std::size_t>(rows * 2 * pairs));
  rows_to_bf16(a, lda, rows, b.k, pairs, scratch.data());
  return {scratch.data(), pairs};
}

// A row's offset in the chunk operand, in its own elements.
const void* operand_row(const ChunkOperand& op, bool bf16, int64_t row) {
  if (bf16) return static_cast<const uint16_t*>(op.a) + 2 * row * op.lda;
  return static_cast<const float*>(op.a) + row * op.lda;
}

const void* panel_of(const PackedMatrix& b, int64_t p) {
  if (b.bf16) return b.b16.data() + p * ((b.k + 1) / 2) * 2 * kLanes;
  return b.f32.data() + p * b.k * kLanes;
}

// ---- the GRU's gates on a tile (gru_rows_packed) ----

ZOO_AVX512 inline __m512 load_gate(const void* gi, bool bf16, int64_t i) {
  if (!bf16) return _mm512_loadu_ps(static_cast<const float*>(gi) + i);
  const __m256i h = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(
      static_cast<const uint16_t*>(gi) + i));  // bf16: the high half of a float
  return _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_cvtepu16_epi32(h), 16));
}

// x W_ih^T of `row` at gate `gate`'s units [j, j + 16): read from gi, or
// formed from the row's narrow input (GruRows::x) as packed_gemm's tile
// forms it (zeros, then one FMA an input in order: the same values).
ZOO_AVX512 inline __m512 input_product(const GruRows& g, int64_t row, int64_t gate, int64_t j) {
  const int64_t col = gate * g.hidden + j;
  if (!g.x) {
    const char* gi = static_cast<const char*>(g.gi) + row * g.gi_stride * (g.bf16 ? 2 : 4);
    return load_gate(gi, g.bf16, col);
  }
  const float* x = g.x + row * g.x_stride;
  __m512 acc = _mm512_setzero_ps();
  for (int64_t k = 0; k < g.inputs; ++k)
    acc = _mm512_fmadd_ps(_mm512_set1_ps(x[k]), _mm512_loadu_ps(g.w_ih_t + k * 3 * g.hidden + col),
                          acc);
  return acc;
}

// gi + b_ih + gh + b_hh of gate r (0) or z (1) at units [j, j + 16).
ZOO_AVX512 inline __m512 pre_activation(const GruRows& g, int64_t row, const float* gh,
                                        int64_t gate, int64_t j) {
  const int64_t H = g.hidden;
  const __m512 x =
      _mm512_add_ps(input_product(g, row, gate, j), _mm512_loadu_ps(g.b_ih + gate * H + j));
  const __m512 y =
      _mm512_add_ps(_mm512_loadu_ps(gh + gate * kLanes), _mm512_loadu_ps(g.b_hh + gate * H + j));
  return _mm512_add_ps(x, y);
}

// e^x of N vectors at once (gru_cell_kernel.cpp's exp: a range reduction
// and a degree-6 polynomial), each step over all N before the next: one
// row's gates alone are a chain of dependent steps, about 150 cycles, that
// the CPU cannot overlap (N rows' chains side by side ran the gate pass
// 1.8x faster on the Intel Xeon of docs/results; the same values).
template <int N>
ZOO_AVX512 __attribute__((always_inline)) inline void exp_n(__m512 (&x)[N]) {
  const __m512 shift = _mm512_set1_ps(12582912.0f);
  __m512 n[N], f[N];
  for (int i = 0; i < N; ++i) {
    x[i] = _mm512_min_ps(_mm512_max_ps(x[i], _mm512_set1_ps(-87.0f)), _mm512_set1_ps(88.0f));
    n[i] = _mm512_sub_ps(_mm512_fmadd_ps(x[i], _mm512_set1_ps(1.44269504f), shift), shift);
    f[i] = _mm512_fnmadd_ps(n[i], _mm512_set1_ps(0.693145752f), x[i]);
    f[i] = _mm512_fnmadd_ps(n[i], _mm512_set1_ps(1.42860677e-6f), f[i]);
    x[i] = _mm512_set1_ps(1.0f / 720.0f);
  }
  constexpr float kCoefficients[] = {1.0f / 120.0f, 1.0f / 24.0f, 1.0f / 6.0f, 0.5f, 1.0f, 1.0f};
  for (const float c : kCoefficients)
    for (int i = 0; i < N; ++i)
      x[i] = _mm512_fmadd_ps(x[i], f[i], _mm512_set1_ps(c));
  for (int i = 0; i < N; ++i) {
    const __m512i bits =
        _mm512_slli_epi32(_mm512_add_epi32(_mm512_cvtps_epi32(n[i]), _mm512_set1_epi32(127)), 23);
    x[i] = _mm512_mul_ps(x[i], _mm512_castsi512_ps(bits));
  }
}

// Units [j, j + 16) of MR rows from `row0`, their gh (r, z, n, without
// b_hh) in gh rows of 3 x 16 values; each stage over all MR rows at once.
template <int MR>
ZOO_AVX512 void gates(const GruRows& g, int64_t j, int64_t row0, const float* gh) {
  const int64_t H = g.hidden;
  const __m512 one = _mm512_set1_ps(1.0f);
  __m512 r[MR], z[MR], n[MR], ghn[MR];
  for (int i = 0; i < MR; ++i) {  // sigmoid(x) = 1 / (1 + e^-x)
    r[i] =
        _mm512_sub_ps(_mm512_setzero_ps(), pre_activation(g, row0 + i, gh + i * 3 * kLanes, 0, j));
    z[i] =
        _mm512_sub_ps(_mm512_setzero_ps(), pre_activation(g, row0 + i, gh + i * 3 * kLanes, 1, j));
  }
  exp_n<MR>(r);
  exp_n<MR>(z);
  for (int i = 0; i < MR; ++i) {
    r[i] = _mm512_div_ps(one, _mm512_add_ps(one, r[i]));
    z[i] = _mm512_div_ps(one, _mm512_add_ps(one, z[i]));
    ghn[i] = _mm512_add_ps(_mm512_loadu_ps(gh + i * 3 * kLanes + 2 * kLanes),
                           _mm512_loadu_ps(g.b_hh + 2 * H + j));
    const __m512 gin =
        _mm512_add_ps(input_product(g, row0 + i, 2, j), _mm512_loadu_ps(g.b_ih + 2 * H + j));
    n[i] = _mm512_mul_ps(_mm512_fmadd_ps(r[i], ghn[i], gin), _mm512_set1_ps(-2.0f));
  }
  exp_n<MR>(n);  // tanh(x) = 2 / (1 + e^-2x) - 1
  for (int i = 0; i < MR; ++i) {
    const int64_t row = row0 + i;
    n[i] = _mm512_sub_ps(_mm512_div_ps(_mm512_set1_ps(2.0f), _mm512_add_ps(one, n[i])), one);
    const __m512 h = g.h ? _mm512_loadu_ps(g.h + row * g.h_stride + j) : _mm512_setzero_ps();
    const __m512 out = _mm512_fmadd_ps(z[i], _mm512_sub_ps(h, n[i]), n[i]);
    _mm512_storeu_ps(g.out + row * g.out_stride + j, out);
    if (g.saved) {
      float* s = g.saved + row * g.saved_stride + j;
      // Past the cache where aligned (H is a multiple of 16): read again only
      // by the backward, long after (RHINO's second stage saves 350 MB a
      // batch of 64; its training forward ran 10-25 % faster, docs/results).
      if (reinterpret_cast<uintptr_t>(s) % 64 == 0) {
        _mm512_stream_ps(s, r[i]), _mm512_stream_ps(s + H, z[i]);
        _mm512_stream_ps(s + 2 * H, n[i]), _mm512_stream_ps(s + 3 * H, ghn[i]);
      } else {
        _mm512_storeu_ps(s, r[i]), _mm512_storeu_ps(s + H, z[i]);
        _mm512_storeu_ps(s + 2 * H, n[i]), _mm512_storeu_ps(s + 3 * H, ghn[i]);
      }
    }
  }
}
using GatesFn = void (*)(const GruRows&, int64_t, int64_t, const float*);
constexpr GatesFn kGates[kTileRows] = {&gates<1>, &gates<2>, &gates<3>,
                                       &gates<4>, &gates<5>, &gates<6>};

}  // namespace

bool packed_products_supported(bool bf16) {
  const auto& cpu = zoo::cpu::features();  // the CPU's, capped by ZOO_CPU_FEATURES / ZOO_KERNELS
  return cpu.zoo_kernels && cpu.isa == zoo::cpu::Isa::kAvx512 && (!bf16 || cpu.avx512_bf16);
}

namespace {
PackedMatrix pack_panels(const float* b, int64_t k, int64_t n, int64_t stride_k, int64_t stride_n,
                         bool bf16, const std::vector<int64_t>& panel_starts) {
  PackedMatrix p;
  p.k = k, p.n = n, p.bf16 = bf16, p.panels = static_cast<int64_t>(panel_starts.size());
  const int64_t pairs = (k + 1) / 2;
  if (bf16)
    p.b16.assign(static_cast<std::size_t>(p.panels * pairs * 2 * kLanes), 0);
  else
    p.f32.assign(static_cast<std::size_t>(p.panels * k * kLanes), 0.0f);
  for (int64_t q = 0; q < p.panels; ++q) {
    const int64_t width = std::min(kLanes, n - panel_starts[q]);
    for (int64_t l = 0; l < width; ++l) {
      const float* column = b + (panel_starts[q] + l) * stride_n;
      for (int64_t i = 0; i < k; ++i) {
        const float v = column[i * stride_k];
        if (bf16)  // [panel][pair][column][2]
          p.b16[static_cast<std::size_t>(((q * pairs + i / 2) * kLanes + l) * 2 + i % 2)] =
              to_bf16(v);
        else  // [panel][k][column]
          p.f32[static_cast<std::size_t>((q * k + i) * kLanes + l)] = v;
      }
    }
  }
  return p;
}
}  // namespace

PackedMatrix pack_matrix(const float* b, int64_t k, int64_t n, int64_t stride_k, int64_t stride_n,
                         bool bf16) {
  std::vector<int64_t> starts;
  for (int64_t j = 0; j < n; j += kLanes)
    starts.push_back(j);
  return pack_panels(b, k, n, stride_k, stride_n, bf16, starts);
}

PackedMatrix pack_gru_weight(const float* w_hh, int64_t hidden, bool bf16) {
  std::vector<int64_t> starts;  // r, z, n of units [u, u + 16)
  for (int64_t u = 0; u < hidden; u += kLanes)
    for (int64_t gate = 0; gate < 3; ++gate)
      starts.push_back(gate * hidden + u);
  // B = W_hh^T: B(i, j) = w_hh[j * H + i].
  return pack_panels(w_hh, hidden, 3 * hidden, 1, hidden, bf16, starts);
}

void packed_gemm(const float* a, int64_t lda, const PackedMatrix& b, float* c, int64_t ldc,
                 bool accumulate, int64_t begin, int64_t end) {
  thread_local std::vector<uint16_t> scratch;
  const auto& tiles = b.bf16 ? kTilesBf16 : kTilesF32;
  const int64_t depth = b.bf16 ? (b.k + 1) / 2 : b.k;
  const int64_t last_width = b.n - (b.panels - 1) * kLanes;
  for (int64_t m0 = begin; m0 < end; m0 += kChunk) {
    const int64_t rows = std::min(kChunk, end - m0);
    const ChunkOperand op = chunk_operand(a + m0 * lda, lda, rows, b, scratch);
    for (int64_t p0 = 0; p0 < b.panels; p0 += kTilePanels) {
      const int64_t panels = std::min(kTilePanels, b.panels - p0);
      TileArgs t;
      t.lda = op.lda, t.b = panel_of(b, p0), t.depth = depth, t.ldd = ldc;
      t.accumulate = accumulate;
      if (p0 + panels == b.panels) t.last_mask = static_cast<__mmask16>((1u << last_width) - 1u);
      for (int64_t r0 = 0; r0 < rows; r0 += kTileRows) {
        const int64_t tile_rows = std::min(kTileRows, rows - r0);
        t.a = operand_row(op, b.bf16, r0);
        t.dst = c + (m0 + r0) * ldc + p0 * kLanes;
        tiles[tile_rows - 1][panels - 1](t);
      }
    }
  }
}

void sum_outer_products(const float* a, int64_t lda, const float* b, int64_t ldb, int64_t rows,
                        int64_t m, int64_t n, float* c, int64_t ldc) {
  constexpr int64_t kRowBlock = 256;  // rows of A and B kept in cache while every tile passes
  for (int64_t r0 = 0; r0 < rows; r0 += kRowBlock) {
    const int64_t block = std::min(kRowBlock, rows - r0);
    for (int64_t j0 = 0; j0 < n; j0 += kTilePanels * kLanes) {
      const int64_t width = std::min(kTilePanels * kLanes, n - j0);
      const int64_t panels = (width + kLanes - 1) / kLanes;
      const auto mask = static_cast<__mmask16>((1u << (width - (panels - 1) * kLanes)) - 1u);
      for (int64_t i0 = 0; i0 < m; i0 += kTileRows) {
        const int64_t tile_rows = std::min(kTileRows, m - i0);
        kOuterTiles[mask != 0xffff][tile_rows - 1][panels - 1](
            a + r0 * lda + i0, lda, b + r0 * ldb + j0, ldb, block, c + i0 * ldc + j0, ldc, mask);
      }
    }
  }
}

namespace {
// Rows [r, r + R) x columns [j, j + C) of C = A W^T (+ bias): R x C dot
// products of length k side by side in registers, reduced at the end.
template <int R, int C>
ZOO_AVX512 void dot_tile(const float* a, int64_t lda, const float* w, int64_t ldw,
                         const float* bias, int64_t k, float* c, int64_t ldc) {
  const int64_t full = k / kLanes * kLanes;
  const auto tail = static_cast<__mmask16>((1u << (k - full)) - 1u);
  __m512 acc[R][C];
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j)
      acc[i][j] = _mm512_setzero_ps();
  const int64_t steps_end = tail ? full + kLanes : full;
  for (int64_t at = 0; at < steps_end; at += kLanes) {
    const auto mask = at < full ? static_cast<__mmask16>(0xffff) : tail;
    __m512 wv[C];
    for (int j = 0; j < C; ++j)
      wv[j] = _mm512_maskz_loadu_ps(mask, w + j * ldw + at);
    for (int i = 0; i < R; ++i) {
      const __m512 av = _mm512_maskz_loadu_ps(mask, a + i * lda + at);
      for (int j = 0; j < C; ++j)
        acc[i][j] = _mm512_fmadd_ps(av, wv[j], acc[i][j]);
    }
  }
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j)
      c[i * ldc + j] = _mm512_reduce_add_ps(acc[i][j]) + (bias ? bias[j] : 0.0f);
}

constexpr int kDotRows = 3, kDotColumns = 8;  // 24 accumulators
using DotTile = void (*)(const float*, int64_t, const float*, int64_t, const float*, int64_t,
                         float*, int64_t);
template <int R, std::size_t... C>
constexpr std::array<DotTile, sizeof...(C)> dot_row_of(std::index_sequence<C...>) {
  return {&dot_tile<R, static_cast<int>(C) + 1>...};
}
const std::array<std::array<DotTile, kDotColumns>, kDotRows> kDotTiles = {
    dot_row_of<1>(std::make_index_sequence<kDotColumns>()),
    dot_row_of<2>(std::make_index_sequence<kDotColumns>()),
    dot_row_of<3>(std::make_index_sequence<kDotColumns>())};
}  // namespace

void dot_products(const float* a, int64_t lda, const float* w, int64_t ldw, const float* bias,
                  int64_t k, int64_t n, float* c, int64_t ldc, int64_t begin, int64_t end) {
  for (int64_t r = begin; r < end; r += kDotRows) {
    const int64_t rows = std::min<int64_t>(kDotRows, end - r);
    for (int64_t j = 0; j < n; j += kDotColumns) {
      const int64_t columns = std::min<int64_t>(kDotColumns, n - j);
      kDotTiles[rows - 1][columns - 1](a + r * lda, lda, w + j * ldw, ldw,
                                       bias ? bias + j : nullptr, k, c + r * ldc + j, ldc);
    }
  }
}

void gru_rows_packed(const GruRows& in, const PackedMatrix& w, int64_t begin, int64_t end,
                     int64_t unit_begin, int64_t unit_end) {
  thread_local std::vector<uint16_t> scratch;
  const int64_t H = in.hidden;
  std::vector<float> zeros(in.b_ih && in.b_hh ? 0 : static_cast<std::size_t>(3 * H), 0.0f);
  GruRows g = in;
  if (g.out_stride == 0) g.out_stride = H;
  if (!g.b_ih) g.b_ih = zeros.data();
  if (!g.b_hh) g.b_hh = zeros.data();
  const auto& tiles = w.bf16 ? kTilesBf16 : kTilesF32;
  const int64_t depth = w.bf16 ? (w.k + 1) / 2 : w.k;
  float gh[kTileRows * 3 * kLanes];  // a tile's r, z, n products
  if (!g.h) {  // a zero state: its products are +0 exactly, as the tiles would sum them
    std::fill(std::begin(gh), std::end(gh), 0.0f);
    const int64_t units = unit_end < 0 ? H / kLanes : unit_end;
    for (int64_t u = unit_begin; u < units; ++u)
      for (int64_t r0 = begin; r0 < end; r0 += kTileRows)
        kGates[std::min(kTileRows, end - r0) - 1](g, u * kLanes, r0, gh);
    if (g.saved) _mm_sfence();
    return;
  }
  for (int64_t m0 = begin; m0 < end; m0 += kChunk) {
    const int64_t rows = std::min(kChunk, end - m0);
    const ChunkOperand op = chunk_operand(g.h + m0 * g.h_stride, g.h_stride, rows, w, scratch);
    const int64_t units = unit_end < 0 ? H / kLanes : unit_end;
    for (int64_t u = unit_begin; u < units; ++u) {
      TileArgs t;
      t.lda = op.lda, t.b = panel_of(w, 3 * u), t.depth = depth;
      t.dst = gh, t.ldd = 3 * kLanes;
      for (int64_t r0 = 0; r0 < rows; r0 += kTileRows) {
        const int64_t tile_rows = std::min(kTileRows, rows - r0);
        t.a = operand_row(op, w.bf16, r0);
        tiles[tile_rows - 1][2](t);
        kGates[tile_rows - 1](g, u * kLanes, m0 + r0, gh);
      }
    }
  }
  if (g.saved) _mm_sfence();  // the streamed stores visible before the caller's next step
}

}  // namespace zoo::nn::kernel
