// Comparison metrics against values computed by hand on tiny images.
#include "compare/metrics.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gilab;

namespace {
Image make(int w, int h, std::initializer_list<float> v) {
    Image img;
    img.width = w;
    img.height = h;
    img.data.assign(v.begin(), v.end());
    return img;
}
} // namespace

TEST(Metrics, HandComputedValuesWithAZeroPixel) {
    // Two grey pixels: reference (0, 0, 0) and (2, 2, 2); image (1, 1, 1) and (2, 2, 4).
    Image ref = make(2, 1, {0, 0, 0, 2, 2, 2});
    Image img = make(2, 1, {1, 1, 1, 2, 2, 4});
    ImageError e = compare_images(img, ref);
    // squared errors 1, 1, 1, 0, 0, 4 over 6 values
    EXPECT_NEAR(e.rmse, std::sqrt(7.0 / 6.0), 1e-12);
    // relMSE: 1/0.01 three times (the zero pixel), 0, 0, 4/(4 + 0.01)
    EXPECT_NEAR(e.rel_mse, (3 * 100.0 + 4.0 / 4.01) / 6.0, 1e-9);
    // bias: sums 11 vs 6
    EXPECT_NEAR(e.bias, (11.0 - 6.0) / 6.0, 1e-12);
    EXPECT_EQ(e.nonfinite, 0u);
    EXPECT_EQ(e.z_fail, -1.0);
}

TEST(Metrics, IdenticalImagesAndSsim) {
    Image a = make(8, 8, {});
    a.data.resize(8 * 8 * 3);
    for (size_t i = 0; i < a.data.size(); ++i)
        a.data[i] = float(i % 7) * 0.3f;
    ImageError e = compare_images(a, a);
    EXPECT_EQ(e.rmse, 0.0);
    EXPECT_EQ(e.rel_mse, 0.0);
    EXPECT_EQ(e.bias, 0.0);
    EXPECT_NEAR(e.ssim, 1.0, 1e-12);
    Image flat = a;
    for (float& v : flat.data)
        v = 0.5f;
    EXPECT_LT(compare_images(flat, a).ssim, 0.5); // structure lost
}

TEST(Metrics, NonFiniteInputsAreLeftOutAndCounted) {
    Image ref = make(2, 1, {1, 1, 1, 1, 1, 1});
    Image img = make(2, 1, {NAN, INFINITY, 1, 1, 1, 3});
    ImageError e = compare_images(img, ref);
    EXPECT_EQ(e.nonfinite, 2u);
    EXPECT_NEAR(e.rmse, std::sqrt(4.0 / 4.0), 1e-12); // errors 0, 0, 0, 2 over the 4 finite values
    EXPECT_TRUE(std::isfinite(e.rel_mse));
    Image all_nan = make(1, 1, {NAN, NAN, NAN});
    EXPECT_THROW(compare_images(all_nan, make(1, 1, {1, 1, 1})), Error);
    EXPECT_THROW(compare_images(make(1, 1, {1, 1, 1}), ref), Error); // size mismatch
}

TEST(Metrics, ZTestFractionUsesTheVariance) {
    Image ref = make(2, 1, {1, 1, 1, 1, 1, 1});
    Image var = make(2, 1, {0.01f, 0.01f, 0.01f, 0.01f, 0.01f, 0.01f}); // sigma 0.1
    Image img = make(2, 1, {1.05f, 1, 1, 1, 1, 3});                     // z = 0.5 and z = 20
    ImageError e = compare_images(img, ref, &var);
    EXPECT_NEAR(e.z_fail, 1.0 / 6.0, 1e-12);
}
