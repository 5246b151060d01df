// What the render tests of the bundled boxes share: their renders, and statistics over independent
// renders (a VPL set is the same for every pixel of one render, so only independent renders
// show its noise).
#pragma once

#include "analytic.hpp"
#include "compare/metrics.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace gilab::test {

inline std::string scene_file(const std::string& name) {
    return std::string(GILAB_SOURCE_DIR) + "/scenes/" + name;
}

inline RenderResult box(const std::string& integrator, int res, int spp, uint64_t seed = 0,
                        const std::string& scene = "cornell-box.xml") {
    LoadOptions lo;
    lo.defines = {{"res", std::to_string(res)}, {"spp", std::to_string(spp)}};
    lo.integrator = integrator;
    lo.seed = seed;
    return render_file(scene_file(scene), lo);
}

inline double mean(const Image& img) {
    double s = 0;
    for (float v : img.data)
        s += v;
    return s / double(img.data.size());
}

inline double rel_mse(const Image& a, const Image& ref) { return compare_images(a, ref).rel_mse; }

// Index of the brightest value of an image (an emitter seen directly).
inline size_t brightest(const Image& img) {
    size_t b = 0;
    for (size_t i = 0; i < img.data.size(); ++i)
        if (img.data[i] > img.data[b]) b = i;
    return b;
}

// Variance of the image mean, from the pixels' variances.
inline double mean_variance(const RenderResult& r) {
    double v = 0;
    for (float x : r.variance.data)
        v += x;
    return v / (double(r.variance.data.size()) * r.variance.data.size());
}

// Mean and variance of the mean of the image average over seeds.
struct SeedStats {
    double mean = 0, var_of_mean = 0;
};
inline SeedStats seed_stats(const std::vector<double>& m) {
    SeedStats st;
    double n = double(m.size());
    for (double x : m)
        st.mean += x / n;
    for (double x : m)
        st.var_of_mean += (x - st.mean) * (x - st.mean) / (n - 1) / n;
    return st;
}
inline SeedStats over_seeds(const std::string& integrator, int seeds, int res, int spp,
                            const std::string& scene = "cornell-box.xml") {
    std::vector<double> m;
    for (int s = 0; s < seeds; ++s)
        m.push_back(mean(
            box(integrator + ",seed=" + std::to_string(s), res, spp, uint64_t(s), scene).image));
    return seed_stats(m);
}

// Per block of the image (blocks x blocks of them, each channel apart): an integrator's mean
// over independent renders against a reference render's, as z = difference over the combined
// standard error (seeds' spread for the integrator, pixel variances for the reference). Local
// enough that a missing caustic or a wrong glossy lobe shows; the worst |z| is returned with
// each block's.
struct BlockZ {
    std::vector<double> z;
    double worst = 0;
};
inline BlockZ block_z_test(const std::string& integrator, const std::string& scene, int seeds,
                           int res, int spp, const RenderResult& ref, int blocks) {
    const int per = res / blocks;
    auto block_means = [&](const Image& img, const std::vector<float>* var) {
        std::vector<double> m(size_t(blocks * blocks * 3), 0.0);
        for (int y = 0; y < res; ++y)
            for (int x = 0; x < res; ++x)
                for (int c = 0; c < 3; ++c) {
                    size_t b = (size_t(y / per) * blocks + size_t(x / per)) * 3 + size_t(c);
                    float v = (var ? *var : img.data)[(size_t(y) * res + x) * 3 + c];
                    m[b] += v / double(per * per) / (var ? double(per * per) : 1.0);
                }
        return m;
    };
    std::vector<double> ref_mean = block_means(ref.image, nullptr);
    std::vector<double> ref_var = block_means(ref.image, &ref.variance.data);
    std::vector<std::vector<double>> runs;
    for (int s = 0; s < seeds; ++s)
        runs.push_back(block_means(
            box(integrator + ",seed=" + std::to_string(s), res, spp, uint64_t(s), scene).image,
            nullptr));
    BlockZ out;
    for (size_t b = 0; b < ref_mean.size(); ++b) {
        double m = 0, ss = 0;
        for (const auto& r : runs)
            m += r[b] / seeds;
        for (const auto& r : runs)
            ss += (r[b] - m) * (r[b] - m);
        double var_of_mean = ss / (seeds - 1) / seeds;
        double z = (m - ref_mean[b]) / std::sqrt(var_of_mean + ref_var[b] + 1e-30);
        out.z.push_back(z);
        out.worst = std::max(out.worst, std::abs(z));
    }
    return out;
}

} // namespace gilab::test
