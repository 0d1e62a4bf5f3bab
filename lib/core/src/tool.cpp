#include "es/core/tool.hpp"

#include <exception>
#include <iostream>

#include "es/core/error.hpp"

namespace es {

int run_tool(const char* tool_name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << tool_name << ": error: " << e.what() << "\n";
    return kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << tool_name << ": failed: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace es
