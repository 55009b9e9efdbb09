// The one exception type the renderer throws: a message that names the input and the problem.
#pragma once

#include <stdexcept>
#include <string>

namespace stone {

class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace stone
