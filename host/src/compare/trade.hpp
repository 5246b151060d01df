// The speed/accuracy trade of a family of configurations: its Pareto front in (time, error),
// and the equal-error and equal-time summaries the compare report states in words.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gilab {

struct TradePoint {
    double seconds = 0;
    double error = 0; // relative MSE
    int row = -1;     // the result it came from
};

// Points no other point beats in both time and error, by increasing time (and so decreasing
// error). Non-finite or non-positive points are left out.
std::vector<TradePoint> pareto_front(std::vector<TradePoint> points);

// The time at which a front first reaches `error`, interpolated linearly in log-log between
// the two front points around it; nullopt when the front never gets that low.
std::optional<double> time_to_reach(const std::vector<TradePoint>& front, double error);

// The lowest error a front has within `seconds`; nullopt when it has no point that fast.
std::optional<double> error_within(const std::vector<TradePoint>& front, double seconds);

struct TradeFamily {
    std::string name;
    std::vector<TradePoint> front;
};

// Defaults for the summaries when the user names none: the error every family reaches (the
// largest of the families' best errors) and the time by which every family has a result (the
// largest of the families' fastest times).
double common_error_level(const std::vector<TradeFamily>& families);
double common_time(const std::vector<TradeFamily>& families);

} // namespace gilab
