#pragma once
#include "cli.h"

namespace zoo::cli {

Command plugins_command();
Command config_check_command();
Command demo_command();

}  // namespace zoo::cli
