// The compare report folder: results.csv, results.json, plot.svg, contact.png and report.html
// (self-contained but for the images beside it), plus the error images of each result.
#pragma once

#include "compare/compare.hpp"

#include <string>

namespace gilab {

std::string format_seconds(double s); // "0.80 s", "45 s"

// Families, their fronts and the equal-error / equal-time sentences. `target` and `at` of 0
// pick the levels every family reaches (trade.hpp).
void summarize(CompareReport& report, double target, double at);

void write_report(const std::string& dir, const CompareReport& report);

// False-colour image of the per-pixel relative squared error, log10 from 1e-4 to 1 (inferno).
void write_error_image(const std::string& path, const Image& img, const Image& ref);

// contact.png from reference.png, images/ and errors/ (the rows that succeeded).
void write_contact_sheet(const std::string& dir, const CompareReport& report);

// The error-versus-time plot, log-log, one front per family (exposed for tests).
std::string trade_plot_svg(const CompareReport& report);

} // namespace gilab
