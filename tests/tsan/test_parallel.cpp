// The parallel parts of a render, for ThreadSanitizer (tools/check-robustness.sh builds this
// with -fsanitize=thread): tile blocks merged into the film, splats from many threads, auxiliary
// images, shadow maps and RSMs built in parallel; splats through per-thread buffers and through
// the shared atomic one. Also run by the ordinary build: the images of
// the tile-only integrators are bit-identical for 1 and 2 threads, the splatting one agrees to
// rounding.
#include "render_util.hpp"

#include <gtest/gtest.h>

#include "render/film.hpp"

#include <cmath>
#include <thread>

using namespace gilab;
using namespace gilab::test;

namespace {

RenderResult render_box(const std::string& integrator, int threads) {
    LoadOptions lo;
    lo.integrator = integrator;
    lo.defines = {{"res", "48"}, {"spp", "8"}};
    Scene s = load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml", lo);
    RenderOptions ro;
    ro.threads = threads;
    return render(s, plugins(), ro);
}

} // namespace

TEST(Parallel, TileIntegratorsAreBitIdenticalForAnyThreadCount) {
    for (const char* integrator :
         {"path", "ir:vpl_count=32,visibility=shadowmap", "clamped_ir:vpl_count=32", "rsm"}) {
        RenderResult one = render_box(integrator, 1), two = render_box(integrator, 2);
        ASSERT_EQ(one.image.data.size(), two.image.data.size());
        size_t differ = 0;
        for (size_t i = 0; i < one.image.data.size(); ++i)
            differ += one.image.data[i] != two.image.data[i];
        EXPECT_EQ(differ, 0u) << integrator;
    }
}

TEST(Parallel, SplatsFromManyThreadsSumToTheSameImage) {
    RenderResult one = render_box("bdpt:max_depth=4,strategy_images=true", 1);
    RenderResult two = render_box("bdpt:max_depth=4,strategy_images=true", 2);
    double s1 = 0, s2 = 0, max_rel = 0;
    for (size_t i = 0; i < one.image.data.size(); ++i) {
        s1 += one.image.data[i];
        s2 += two.image.data[i];
        double a = one.image.data[i], b = two.image.data[i];
        max_rel = std::max(max_rel, std::abs(a - b) / std::max(std::abs(a), 1e-3));
    }
    // only the order of the float additions differs
    EXPECT_LT(max_rel, 1e-3);
    EXPECT_NEAR(s1, s2, 1e-5 * s1);
    EXPECT_EQ(one.aux.size(), two.aux.size());
    EXPECT_FALSE(two.aux.empty());
}

// The same splats from four threads, through per-thread buffers (the default) and through the
// shared atomic buffer (no budget for thread buffers), over two passes: the same image.
TEST(Parallel, ThreadSplatBuffersAndTheSharedOneAgree) {
    FilmDesc d;
    d.width = 37;
    d.height = 23;
    d.filter.kind = FilterDesc::Kind::Box; // one pixel a splat: none falls off the film
    d.filter.radius = 0.5f;
    auto splat_all = [&](Film& film) {
        for (int pass = 0; pass < 2; ++pass) {
            std::vector<std::thread> threads;
            for (int t = 0; t < 4; ++t)
                threads.emplace_back([&film, t, pass] {
                    for (uint32_t i = 0; i < 20000; ++i) {
                        uint32_t h =
                            (i + 7919u * uint32_t(t) + 104729u * uint32_t(pass)) * 2654435761u;
                        float fx = float(h % 3700u) * 0.01f, fy = float((h >> 12) % 2300u) * 0.01f;
                        film.splat(fx, fy, Color(1.f, 0.5f, float(t + 1)));
                    }
                });
            for (std::thread& th : threads)
                th.join();
            film.end_pass(1);
        }
        return film.develop(2.0);
    };
    Film per_thread(d), shared(d, 0);
    Image a = splat_all(per_thread), b = splat_all(shared);
    double sum = 0;
    for (size_t i = 0; i < a.data.size(); ++i) {
        EXPECT_NEAR(a.data[i], b.data[i], 1e-5 * std::max(1.f, std::abs(b.data[i]))) << i;
        sum += a.data[i];
    }
    // every splat landed: 2 passes x 4 threads x 20000 x (1 + 0.5 + mean of 1..4) / 2 spp
    EXPECT_NEAR(sum, 2 * 4 * 20000 * (1.0 + 0.5 + 2.5) / 2.0, 1e-3 * sum);
}

// A splat spreads over the filter's footprint as a camera sample's weights do (Mitsuba's
// normalized splat): its total is its value, and its shape is the camera sample's.
TEST(Parallel, FilteredSplatsSpreadAsCameraSamplesAndKeepTheirEnergy) {
    for (FilterDesc::Kind kind : {FilterDesc::Kind::Gaussian, FilterDesc::Kind::Tent}) {
        FilmDesc d;
        d.width = d.height = 16;
        d.filter.kind = kind;
        d.filter.radius = kind == FilterDesc::Kind::Tent ? 1.5f : 2.f;
        Film splats(d);
        const float fx = 7.3f, fy = 8.6f;
        splats.splat(fx, fy, Color(1.f, 2.f, 3.f));
        splats.end_pass(1);
        Image a = splats.develop(1.0);
        double total = 0;
        for (size_t i = 0; i < a.data.size(); i += 3)
            total += a.data[i];
        EXPECT_NEAR(total, 1.0, 1e-5);
        int lit = 0;
        for (size_t i = 0; i < a.data.size(); i += 3)
            lit += a.data[i] > 0.f;
        EXPECT_GE(lit, kind == FilterDesc::Kind::Tent ? 9 : 16); // not one pixel
        // the camera sample's weights: each pixel's share of the filter at its centre
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x) {
                float w = d.filter.eval(x + 0.5f - fx, y + 0.5f - fy);
                float share = a.data[(size_t(y) * d.width + x) * 3];
                if (w <= 0.f) {
                    EXPECT_EQ(share, 0.f) << x << "," << y;
                    continue;
                }
                float ref =
                    a.data[(size_t(8) * d.width + 7) * 3] * w / d.filter.eval(7.5f - fx, 8.5f - fy);
                EXPECT_NEAR(share, ref, 1e-5f) << x << "," << y;
            }
        EXPECT_NEAR(a.data[(size_t(8) * d.width + 7) * 3 + 2],
                    3.f * a.data[(size_t(8) * d.width + 7) * 3], 1e-6f);
    }
}
