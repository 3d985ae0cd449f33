#include "interlock/core/error.hpp"

namespace interlock {

void fail(const std::string& input, const std::string& key, const std::string& value,
          const std::string& reason) {
  throw Error(input + ": " + key + " = '" + value + "': " + reason);
}

void fail(const std::string& input, const std::string& reason) {
  throw Error(input + ": " + reason);
}

} // namespace interlock
