#pragma once
// The one error type of the project. It names the input, the key and the value; it is caught
// only in the tools' main(), which prints its one line and exits non-zero.
#include <stdexcept>
#include <string>

namespace interlock {

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "input: key = 'value': reason" — the shape of every message.
[[noreturn]] void fail(const std::string& input, const std::string& key, const std::string& value,
                       const std::string& reason);
[[noreturn]] void fail(const std::string& input, const std::string& reason);

} // namespace interlock
