// The subcommands of `xfeat`; each takes the arguments after its name and returns the exit code.
#pragma once

#include "xfeat/status.h"

namespace xfeat::cli {

int extract_command(int argc, char** argv);
int bench_command(int argc, char** argv);
int match_command(int argc, char** argv);
int track_command(int argc, char** argv);
int devices_command(int argc, char** argv);

// Prints "xfeat COMMAND: error: MESSAGE" to stderr and returns the failure exit code.
int fail(const char* command, const Status& status);

}  // namespace xfeat::cli
