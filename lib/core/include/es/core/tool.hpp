#pragma once
// The common frame of every es executable: errors in input become exit code 2 with the message on
// stderr; any other failure exit code 1. Tools stay thin: parse flags, call the library, print.
#include <functional>

namespace es {

constexpr int kExitFailure = 1;

/// Runs `body` and maps exceptions to exit codes: InputError -> 2, anything else -> 1.
int run_tool(const char* tool_name, const std::function<int()>& body);

}  // namespace es
