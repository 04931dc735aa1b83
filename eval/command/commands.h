#pragma once
#include "cli.h"

namespace zoo::cli {

Command plugins_command();
Command config_check_command();
Command config_schema_command();
Command demo_command();
Command train_command();
Command eval_command();
Command run_command();
Command report_command();
Command bench_command();
Command check_command();
Command data_simulate_command();
Command data_stats_command();

}  // namespace zoo::cli
