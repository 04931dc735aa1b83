#pragma once
// zoo train / zoo run --nproc N: N data-parallel ranks of the same command
// on this machine; and, in a process that is one rank of several (the
// launcher's variables: zoo's own, torchrun's or a Slurm script's), its
// process group. README "Scaling" has the cluster recipe.
#include <memory>
#include <string>
#include <vector>

#include <zoo/distributed.h>

#include "cli.h"

namespace zoo::cli {

// The group of this process when WORLD_SIZE > 1 (null otherwise), with
// DistributedEnv's timeout (ZOO_DIST_TIMEOUT).
std::unique_ptr<ProcessGroup> join_ranks_from_environment();

// Whether this process writes outputs: one process, or rank 0.
inline bool leads(const ProcessGroup* group) {
  return !group || group->rank() == 0;
}

// Runs `nproc` ranks of `zoo SUBCOMMAND args` (args without --nproc) on a
// free loopback port, each with --threads T (T = the cores / nproc when
// --threads is 0) and the ranks after 0 --quiet; waits for all of them.
// Throws zoo::Error naming the ranks that failed (exit status or signal);
// the others are stopped. A Ctrl-C reaches every rank (one process group):
// they stop together at the same batch, rank 0 saving its checkpoint.
void launch_ranks(const std::string& subcommand, const std::vector<std::string>& args, int nproc,
                  const CommonOptions& common);

// --nproc's check: 1 or more, and not given to a process that is a rank.
void check_nproc(int nproc);

}  // namespace zoo::cli
