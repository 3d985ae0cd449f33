#pragma once
namespace interlock {
const char* version(); // project version, from CMake
} // namespace interlock
