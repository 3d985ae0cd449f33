#pragma once
// Figures: gnuplot's pngcairo terminal draws PNG with no display (Debian gnuplot-nox).
#include <string>

namespace interlock {

// Runs `script` (which must write to the file named by the placeholder @OUT@) and renames the
// result to `png_path` only when gnuplot succeeded. Throws Error naming the figure otherwise.
void render_gnuplot(const std::string& script, const std::string& png_path);

} // namespace interlock
