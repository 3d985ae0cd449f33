#pragma once
// Tables (CSV, units in every header) and line figures (PNG, gnuplot) for the analyses.
#include <string>
#include <vector>

namespace interlock::postproc {

struct Table {
  std::vector<std::string> header; // "name [unit]"
  std::vector<std::vector<double>> rows;
  std::vector<std::string> comments;
};

void write_csv(const std::string& path, const Table& t); // atomic; throws on a header without unit

struct Curve {
  std::string title;
  int x = 0, y = 1;       // columns of the table
  std::string filter;     // optional: column index = value selection "c=v"
  bool second_x = false;  // on the top axis (its own scale)
};
// Line plot of columns of `t` (one curve each), axes labelled with the headers.
// (`ylabel`: the y axis's label when the curves are of several columns; default the first's header)
void write_lines(const std::string& png, const Table& t, const std::vector<Curve>& curves,
                 const std::string& title, const std::string& style = "linespoints", const std::string& ylabel = "");

// Renders a gnuplot script that reads the data file `data`, which is removed afterwards either way.
void render_with_data(const std::string& script, const std::string& png, const std::string& data);

} // namespace interlock::postproc
