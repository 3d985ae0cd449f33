#pragma once
#include "interlock/core/specimen.hpp"

#include <string>

namespace interlock::gridgen {

// PNG of the grid: top view (x-y) and a side view (x-z) of the first two pitches, spheres drawn
// to scale and coloured by rib family (junctions grey, clamp dark). Headless (gnuplot pngcairo).
void render_png(const Specimen& s, const std::string& path);

} // namespace interlock::gridgen
