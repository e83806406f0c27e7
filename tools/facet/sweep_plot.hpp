// `facet sweep`'s plot: a gnuplot script generated from the points, run by gnuplot (Debian
// package gnuplot-nox) to a PNG. One panel per size; x = median ms per frame, y = interior
// RMSE against the ray tracer, both log; one series per renderer and mode, each point
// labelled with its divs; each renderer's Pareto front drawn.
#pragma once

#include <string>
#include <vector>

#include "sweep_point.hpp"

namespace facet::cli {

// Indices of the Pareto front of `candidates` (points with a headline error): every point
// no other point beats on both time and error, by increasing time. A point is on it when
// its error is strictly below that of every faster point.
std::vector<std::size_t> pareto_front(const std::vector<SweepPoint>& points,
                                      const std::vector<std::size_t>& candidates);

// The whole script: data inline, output to `png`.
std::string gnuplot_script(const std::vector<SweepPoint>& points, const std::string& png, const std::string& title);

// Runs `plotter` (a program name looked up on PATH, or a path) on `script`. Returns false
// and sets `why` when the plotter is missing or fails (the sweep still writes its CSV and JSON).
bool run_plotter(const std::string& plotter, const std::string& script, std::string& why);

}  // namespace facet::cli
