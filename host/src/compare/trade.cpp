#include "trade.hpp"

#include <algorithm>
#include <cmath>

namespace gilab {

std::vector<TradePoint> pareto_front(std::vector<TradePoint> points) {
    points.erase(std::remove_if(points.begin(), points.end(),
                                [](const TradePoint& p) {
                                    return !(std::isfinite(p.seconds) && p.seconds > 0 &&
                                             std::isfinite(p.error) && p.error > 0);
                                }),
                 points.end());
    std::sort(points.begin(), points.end(), [](const TradePoint& a, const TradePoint& b) {
        return a.seconds < b.seconds || (a.seconds == b.seconds && a.error < b.error);
    });
    std::vector<TradePoint> front;
    for (const TradePoint& p : points)
        if (front.empty() || p.error < front.back().error) front.push_back(p);
    return front;
}

std::optional<double> time_to_reach(const std::vector<TradePoint>& front, double error) {
    for (size_t i = 0; i < front.size(); ++i) {
        if (front[i].error > error) continue;
        if (i == 0) return front[0].seconds;
        const TradePoint &a = front[i - 1], &b = front[i];
        double t = (std::log(error) - std::log(a.error)) / (std::log(b.error) - std::log(a.error));
        return std::exp(std::log(a.seconds) + t * (std::log(b.seconds) - std::log(a.seconds)));
    }
    return std::nullopt;
}

std::optional<double> error_within(const std::vector<TradePoint>& front, double seconds) {
    std::optional<double> best;
    for (const TradePoint& p : front)
        if (p.seconds <= seconds) best = p.error; // the front's error falls with time
    return best;
}

double common_error_level(const std::vector<TradeFamily>& families) {
    double level = 0;
    for (const TradeFamily& f : families)
        if (!f.front.empty()) level = std::max(level, f.front.back().error);
    return level;
}

double common_time(const std::vector<TradeFamily>& families) {
    double t = 0;
    for (const TradeFamily& f : families)
        if (!f.front.empty()) t = std::max(t, f.front.front().seconds);
    return t;
}

} // namespace gilab
