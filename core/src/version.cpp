#include "interlock/core/version.hpp"
namespace interlock {
const char* version() { return INTERLOCK_VERSION; }
} // namespace interlock
