#include "onednn_matmul.h"

#include <omp.h>
#include <dnnl.hpp>

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "zoo/error.h"

namespace zoo::nn::onednn {
namespace {

using dt = dnnl::memory::data_type;
using tag = dnnl::memory::format_tag;

tag tag_of(Layout l) {
  return l == Layout::kRows ? tag::ab : tag::ba;
}

// What makes one primitive: the shapes, the layouts, the epilogue, and the
// OpenMP threads it was made for (oneDNN fixes them at creation; LibTorch's
// thread count and SerialWhenSmall change them).
using Key = std::tuple<int64_t, int64_t, int64_t, int, int, bool, bool, bool, int>;
Key key_of(const Product& p) {
  return {p.m,
          p.k,
          p.n,
          static_cast<int>(p.a_layout),
          static_cast<int>(p.b_layout),
          p.bias != nullptr,
          p.relu,
          p.accumulate,
          omp_get_max_threads()};
}

// One product's primitive and the memory objects it reads and writes
// (their data handles set at each call), per thread: no lock, and no
// objects made at a call.
struct Cached {
  dnnl::matmul primitive;
  dnnl::memory a, b, bias, c, scratch;
  // From kPackFromRows rows: B reordered into the primitive's own layout
  // at each call (from b_user into b), which pays for itself over the rows.
  std::optional<dnnl::reorder> pack;
  dnnl::memory b_user;
  std::vector<char> scratch_bytes;
  std::unordered_map<int, dnnl::memory> args;
};

// Models run a few dozen shapes; a thread that meets more (a sweep over
// many batch sizes) starts its cache again rather than growing it. An entry
// holds at most a packed B and its scratch memory (a few hundred KB at
// zoo's shapes).
constexpr std::size_t kMaxCached = 64;

// zoo_dnnl_bench: with B read in place oneDNN trails zoo's kernels (which
// pack at every call) by 9-20 % at 1728 rows and more, and leads below.
constexpr int64_t kPackFromRows = 256;

// Never destroyed: threads' caches may outlive static destruction.
dnnl::engine& engine() {
  static auto* e = new dnnl::engine(dnnl::engine::kind::cpu, 0);
  return *e;
}

Cached make(const Product& p) {
  auto& eng = engine();
  const dnnl::memory::desc a({p.m, p.k}, dt::f32, tag_of(p.a_layout)),
      b({p.k, p.n}, dt::f32, tag_of(p.b_layout)), c({p.m, p.n}, dt::f32, tag::ab),
      bias({1, p.n}, dt::f32, tag::ab);
  dnnl::post_ops ops;
  if (p.relu) ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu, 0.0f, 0.0f);
  if (p.accumulate) ops.append_sum(1.0f);
  dnnl::primitive_attr attr;
  attr.set_post_ops(ops);
  // Scratch memory of the thread's own (below): a primitive never runs
  // on two threads' calls at once.
  attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
  const bool pack = p.m >= kPackFromRows;
  const dnnl::memory::desc b_any({p.k, p.n}, dt::f32, tag::any);
  const auto& b_want = pack ? b_any : b;
  const auto d = p.bias ? dnnl::matmul::desc(a, b_want, bias, c) : dnnl::matmul::desc(a, b_want, c);
  const dnnl::matmul::primitive_desc pd(d, attr, eng);
  Cached k;
  k.primitive = dnnl::matmul(pd);
  k.a = dnnl::memory(a, eng, DNNL_MEMORY_NONE);
  if (pack) {
    k.b_user = dnnl::memory(b, eng, DNNL_MEMORY_NONE);
    k.b = dnnl::memory(pd.weights_desc(), eng);  // owned by oneDNN, reused at every call
    k.pack = dnnl::reorder(k.b_user, k.b);
  } else {
    k.b = dnnl::memory(b, eng, DNNL_MEMORY_NONE);
  }
  k.c = dnnl::memory(c, eng, DNNL_MEMORY_NONE);
  k.args = {{DNNL_ARG_SRC, k.a}, {DNNL_ARG_WEIGHTS, k.b}, {DNNL_ARG_DST, k.c}};
  if (p.bias) {
    k.bias = dnnl::memory(bias, eng, DNNL_MEMORY_NONE);
    k.args.emplace(DNNL_ARG_BIAS, k.bias);
  }
  k.scratch_bytes.resize(pd.scratchpad_desc().get_size());
  if (!k.scratch_bytes.empty()) {
    k.scratch = dnnl::memory(pd.scratchpad_desc(), eng, k.scratch_bytes.data());
    k.args.emplace(DNNL_ARG_SCRATCHPAD, k.scratch);
  }
  return k;
}

Cached& cached(const Product& p) {
  thread_local std::map<Key, Cached> all;
  const Key key = key_of(p);
  if (auto it = all.find(key); it != all.end()) return it->second;
  if (all.size() >= kMaxCached) all.clear();
  return all.emplace(key, make(p)).first->second;
}

}  // namespace

void matmul(const Product& p) {
  if (p.m == 0 || p.n == 0) return;
  if (p.k == 0) {  // an empty sum: C = bias (or 0), kept when accumulating
    if (p.accumulate) return;
    for (int64_t i = 0; i < p.m; ++i)
      for (int64_t j = 0; j < p.n; ++j) {
        const float v = p.bias ? p.bias[j] : 0.0f;
        p.c[i * p.n + j] = p.relu ? std::max(v, 0.0f) : v;
      }
    return;
  }
  try {
    Cached& c = cached(p);
    thread_local dnnl::stream stream(engine());
    // oneDNN reads the inputs only: const_cast for its handles.
    c.a.set_data_handle(const_cast<float*>(p.a));
    if (c.pack) {
      c.b_user.set_data_handle(const_cast<float*>(p.b));
      c.pack->execute(stream, c.b_user, c.b);
    } else {
      c.b.set_data_handle(const_cast<float*>(p.b));
    }
    c.c.set_data_handle(p.c);
    if (p.bias) c.bias.set_data_handle(const_cast<float*>(p.bias));
    c.primitive.execute(stream, c.args);
    stream.wait();
  } catch (const dnnl::error& e) {
    throw Error(std::string("oneDNN matmul [") + std::to_string(p.m) + ", " + std::to_string(p.k) +
                "] x [" + std::to_string(p.k) + ", " + std::to_string(p.n) + "]: " + e.what());
  }
}

}  // namespace zoo::nn::onednn
