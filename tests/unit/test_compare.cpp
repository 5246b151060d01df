// The compare tool's pure parts: sweep expansion, Pareto fronts, the trade summaries, the
// reference cache key.
#include "compare/compare.hpp"
#include "compare/report.hpp"
#include "compare/sweep.hpp"
#include "compare/trade.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace gilab;

TEST(CompareSweep, CartesianProductLastAxisFastest) {
    std::vector<SweepConfig> c = expand_sweep("clamped_ir:vpl_count=64,256,clamping=0.1,0.2");
    ASSERT_EQ(c.size(), 4u);
    EXPECT_EQ(c[0].spec, "clamped_ir:vpl_count=64,clamping=0.1");
    EXPECT_EQ(c[1].spec, "clamped_ir:vpl_count=64,clamping=0.2");
    EXPECT_EQ(c[2].spec, "clamped_ir:vpl_count=256,clamping=0.1");
    EXPECT_EQ(c[3].spec, "clamped_ir:vpl_count=256,clamping=0.2");
    EXPECT_EQ(c[3].label, "clamped_ir vpl_count=256 clamping=0.2");
    for (const SweepConfig& x : c)
        EXPECT_EQ(x.family, "clamped_ir");
}

TEST(CompareSweep, PlainTypeAndSingleValues) {
    std::vector<SweepConfig> c = expand_sweep("bdpt");
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].spec, "bdpt");
    c = expand_sweep("ir:vpl_count=64,visibility=shadowmap");
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].spec, "ir:vpl_count=64,visibility=shadowmap");
}

TEST(CompareSweep, MalformedSpecsAreRefused) {
    for (const char* bad :
         {"", ":a=1", "ir:", "ir:64", "ir:a=", "ir:=3", "ir:a=1,,2", "ir:a=1,a=2"})
        EXPECT_THROW(expand_sweep(bad), Error) << bad;
}

TEST(CompareSweep, PositiveLists) {
    EXPECT_EQ(parse_positive_list("1,2.5,4", "x"), (std::vector<double>{1, 2.5, 4}));
    for (const char* bad : {"", "1,", "0", "-1", "1,x", "nan", "inf", "2s"})
        EXPECT_THROW(parse_positive_list(bad, "x"), Error) << bad;
}

TEST(CompareTrade, ParetoFrontDropsDominatedAndInvalidPoints) {
    std::vector<TradePoint> front = pareto_front({{4, 0.01, 0},
                                                  {1, 0.1, 1},
                                                  {2, 0.2, 2}, // slower and worse than row 1
                                                  {3, 0.05, 3},
                                                  {5, NAN, 4},
                                                  {0, 0.001, 5}}); // no time: not a point
    ASSERT_EQ(front.size(), 3u);
    EXPECT_EQ(front[0].row, 1);
    EXPECT_EQ(front[1].row, 3);
    EXPECT_EQ(front[2].row, 0);
}

TEST(CompareTrade, TimeToReachInterpolatesInLogLog) {
    std::vector<TradePoint> front = {{1, 0.1, 0}, {100, 0.001, 1}};
    // the line through (1, 0.1) and (100, 0.001) in log-log has slope -1: 0.01 at 10 s
    EXPECT_NEAR(*time_to_reach(front, 0.01), 10.0, 1e-9);
    EXPECT_DOUBLE_EQ(*time_to_reach(front, 0.5), 1.0); // the first point already does
    EXPECT_FALSE(time_to_reach(front, 1e-4).has_value());
    EXPECT_DOUBLE_EQ(*error_within(front, 50), 0.1);
    EXPECT_DOUBLE_EQ(*error_within(front, 100), 0.001);
    EXPECT_FALSE(error_within(front, 0.5).has_value());
}

TEST(CompareTrade, CommonLevelsAreReachedByEveryFamily) {
    std::vector<TradeFamily> f = {{"ir", {{0.1, 0.05, 0}, {0.5, 0.01, 1}}},
                                  {"bdpt", {{2, 0.02, 2}, {8, 0.004, 3}}}};
    EXPECT_DOUBLE_EQ(common_error_level(f), 0.01); // ir's best; bdpt gets there too
    EXPECT_DOUBLE_EQ(common_time(f), 2.0);         // bdpt's first result
    for (const TradeFamily& x : f) {
        EXPECT_TRUE(time_to_reach(x.front, common_error_level(f)).has_value());
        EXPECT_TRUE(error_within(x.front, common_time(f)).has_value());
    }
}

TEST(CompareTrade, SummariesNameEachFamily) {
    CompareReport r;
    auto row = [](const std::string& fam, double t, double e) {
        CompareRow x;
        x.family = fam;
        x.ok = true;
        x.render_seconds.median = t;
        x.error.rel_mse = e;
        return x;
    };
    r.rows = {row("ir", 0.1, 0.05), row("ir", 0.8, 0.01), row("bdpt", 4, 0.04),
              row("bdpt", 16, 0.01), row("bdpt", 45, 0.0036)};
    CompareRow failed;
    failed.family = "rsm";
    r.rows.push_back(failed);
    summarize(r, 0.01, 1.0);
    ASSERT_EQ(r.families.size(), 2u); // the failed family has no curve
    ASSERT_EQ(r.equal_error_summary.size(), 2u);
    EXPECT_EQ(r.equal_error_summary[0], "ir reaches relMSE 0.01 in 0.80 s");
    EXPECT_EQ(r.equal_error_summary[1], "bdpt reaches relMSE 0.01 in 16.0 s");
    EXPECT_EQ(r.equal_time_summary[0], "within 1.00 s ir reaches relMSE 0.01");
    EXPECT_EQ(r.equal_time_summary[1], "bdpt has no result within 1.00 s");
    summarize(r, 0.001, 1.0);
    EXPECT_EQ(r.equal_error_summary[1], "bdpt does not reach relMSE 0.001 (best 0.0036 in 45.0 s)");
    summarize(r, 0.06, 1.0);
    EXPECT_EQ(r.equal_error_summary[0],
              "ir is below relMSE 0.06 from its fastest result on (0.05 in 0.10 s)");
    std::string svg = trade_plot_svg(r);
    EXPECT_NE(svg.find("<polyline"), std::string::npos);
    EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 10, true);
    size_t circles = 0;
    for (size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1))
        ++circles;
    EXPECT_EQ(circles, 5u); // one per successful result
}

TEST(CompareCache, KeyFollowsContentNotPath) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / "gilab_cache_key_test";
    fs::create_directories(dir);
    auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    };
    std::string a = write("a.xml", "<scene version=\"3.0.0\"/>");
    std::string k = reference_cache_key({a}, {}, "bdpt", 60);
    EXPECT_EQ(k.size(), 16u);
    EXPECT_EQ(k, reference_cache_key({a}, {}, "bdpt", 60));
    EXPECT_NE(k, reference_cache_key({a}, {{"res", "64"}}, "bdpt", 60));
    EXPECT_NE(k, reference_cache_key({a}, {}, "bdpt:max_depth=5", 60));
    EXPECT_NE(k, reference_cache_key({a}, {}, "bdpt", 30));
    write("a.xml", "<scene version=\"3.0.0\"> </scene>");
    EXPECT_NE(k, reference_cache_key({a}, {}, "bdpt", 60));
    fs::remove_all(dir);
}
