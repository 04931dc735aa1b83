#pragma once
// Data-parallel training across processes (DESIGN §8; README "Scaling"):
// the launcher conventions that torchrun and Slurm scripts set, and a
// process group over LibTorch's c10d Gloo backend (TCP; rank 0 hosts the
// rendezvous store). The trainer all-reduces gradients through it; the
// loaders give each rank its slice of every global batch.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ATen/core/Tensor.h>

namespace zoo {

struct DistributedEnv {
  int rank = 0;                           // RANK
  int world_size = 1;                     // WORLD_SIZE
  int local_rank = 0;                     // LOCAL_RANK (this machine's rank; defaults to RANK)
  std::string master_addr = "127.0.0.1";  // MASTER_ADDR
  int master_port = 29500;                // MASTER_PORT
  // ZOO_DIST_TIMEOUT: joining and every collective (rank 0 may evaluate
  // while the others wait for it).
  int timeout_seconds = 1800;
  bool distributed() const { return world_size > 1; }

  // From the environment; WORLD_SIZE unset or 1 is one process. A bad value
  // is one zoo::Error line naming the variable and what was expected.
  static DistributedEnv from_environment();
};

class ProcessGroup {
 public:
  // Joins the group: rank 0 listens on MASTER_PORT, the others connect;
  // every collective then fails within `timeout` when a rank is gone (one
  // zoo::Error line: "rank R of W: ...").
  ProcessGroup(const DistributedEnv& env, std::chrono::milliseconds timeout);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const { return env_.rank; }
  int size() const { return env_.world_size; }

  // Sums a contiguous CPU float or double tensor over the ranks, in place.
  void all_reduce_sum(at::Tensor& tensor);
  void barrier();
  // Every rank's `mine`, on rank 0 (in rank order; empty strings allowed);
  // the other ranks get an empty vector. What sharded evaluation sends.
  std::vector<std::string> gather_bytes(const std::string& mine);

 private:
  struct Impl;
  DistributedEnv env_;
  std::unique_ptr<Impl> impl_;
};

// The slice of a global batch of `windows` windows that `rank` of `world`
// takes: [begin, end), consecutive, sizes differing by at most one.
struct Shard {
  int64_t begin = 0, end = 0;
};
Shard shard_of(int64_t windows, int rank, int world);

}  // namespace zoo
