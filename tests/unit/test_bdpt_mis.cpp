// bdpt's MIS weights on synthetic paths: the ratio sums of mis_weight.hpp must reproduce the
// power heuristic computed from full path densities, and the weights of all strategies that
// can make a path must sum to 1 (also with a delta light, and for paths of 100 vertices).
#include "bdpt/mis_weight.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace gilab;
using namespace gilab::bdpt;

namespace {

// Densities are arbitrary positive functions of the vertices involved (their ids in hit.prim).
double h(uint64_t a, uint64_t b = 0, uint64_t c = 0) {
    uint64_t x = a * 0x9e3779b97f4a7c15ull ^ (b + 0x632be59bd9b4e019ull) * 0xbf58476d1ce4e5b9ull ^
                 (c + 0x1d8e4e27c47d124full) * 0x94d049bb133111ebull;
    x ^= x >> 31;
    x *= 0xd6e8feb86659fd93ull;
    x ^= x >> 32;
    return 0.05 + 4.0 * double(x >> 11) * 0x1p-53; // in [0.05, 4.05)
}
uint32_t id(const Vertex& v) { return v.hit.prim; }

struct SyntheticModel {
    static double g(const Vertex& x0) { return h(id(x0), 1); } // light origin
    static double e(const Vertex& x0, const Vertex& x1) { return h(id(x0), id(x1), 2); } // emission
    static double c(const Vertex& x) { return h(id(x), 3); }                             // camera
    static double F(const Vertex& p, const Vertex& c, const Vertex& n) { // scattering
        return h(id(p) * 1000003ull + id(c), id(n), 4);
    }
    float pdf(const Vertex& cur, const Vertex* prev, const Vertex& next) const {
        if (cur.type == VertexType::Light) return pdf_light(cur, next);
        if (cur.type == VertexType::Camera) return float(c(next));
        return float(F(*prev, cur, next));
    }
    float pdf_light(const Vertex& cur, const Vertex& next) const { return float(e(cur, next)); }
    float pdf_light_origin(const Vertex& cur, const Vertex&) const { return float(g(cur)); }
};

// Path x[0] (on the light) ... x[k] (the camera); strategy s takes s light vertices.
struct Path {
    std::vector<Vertex> x;
    bool delta_light = false;
    int k() const { return int(x.size()) - 1; }
};

Path make_path(int k, std::mt19937& rng, bool delta_light) {
    Path p;
    p.delta_light = delta_light;
    std::uniform_int_distribution<uint32_t> ids(1, 1u << 30);
    for (int i = 0; i <= k; ++i) {
        Vertex v;
        v.type = VertexType::Surface;
        v.hit.prim = ids(rng);
        p.x.push_back(v);
    }
    p.x[0].emitter = 0;
    return p;
}

// The light vertex x0 as a light subpath starts it.
Vertex light_vertex(const Path& p) {
    Vertex v = p.x[0];
    v.type = VertexType::Light;
    v.light_flags = p.delta_light ? GL_EMITTER_DELTA_POSITION : GL_EMITTER_SURFACE;
    return v;
}

// Subpaths with the densities the random walks would have stored, then mis_weight(s, t).
double pbrt_style_weight(const Path& p, int s, bool lens_to_light = false) {
    const SyntheticModel m;
    int k = p.k(), t = k + 1 - s;
    std::vector<Vertex> light(std::max(s, 1)), cam(std::max(t, 1));
    for (int i = 0; i < s; ++i)
        light[i] = i == 0 ? light_vertex(p) : p.x[i];
    if (s >= 1) light[0].pdf_fwd = float(m.g(p.x[0]));
    if (s >= 2) light[1].pdf_fwd = float(m.e(p.x[0], p.x[1]));
    for (int i = 2; i < s; ++i)
        light[i].pdf_fwd = float(m.F(p.x[i - 2], p.x[i - 1], p.x[i]));
    for (int i = 0; i + 2 < s; ++i)
        light[i].pdf_rev = float(m.F(p.x[i + 2], p.x[i + 1], p.x[i]));
    for (int j = 0; j < t; ++j)
        cam[j] = p.x[k - j];
    cam[0].type = VertexType::Camera;
    cam[0].emitter = -1;
    if (t >= 2) cam[1].pdf_fwd = float(m.c(p.x[k - 1]));
    for (int j = 2; j < t; ++j)
        cam[j].pdf_fwd = float(m.F(p.x[k - j + 2], p.x[k - j + 1], p.x[k - j]));
    for (int j = 1; j + 2 < t; ++j)
        cam[j].pdf_rev = float(m.F(p.x[k - j - 2], p.x[k - j - 1], p.x[k - j]));
    accumulate_mis_sums(light.data(), s, true);
    accumulate_mis_sums(cam.data(), t, false);
    Vertex sampled;
    if (s == 1 && t > 1) {
        sampled = light_vertex(p);
        sampled.pdf_fwd = m.pdf_light_origin(sampled, cam[t - 1]);
    } else if (t == 1) {
        sampled = p.x[k];
        sampled.type = VertexType::Camera;
        sampled.emitter = -1;
    }
    return mis_weight(m, light.data(), cam.data(), sampled, s, t, lens_to_light);
}

// The same weight from full path densities: p_s^2 / sum over possible strategies of p_s'^2.
double explicit_weight(const Path& p, int s) {
    const SyntheticModel m;
    int k = p.k();
    auto density = [&](int sp) {
        int t = k + 1 - sp;
        double d = 1;
        if (sp >= 1) d *= m.g(p.x[0]);
        if (sp >= 2) d *= m.e(p.x[0], p.x[1]);
        for (int i = 2; i < sp; ++i)
            d *= m.F(p.x[i - 2], p.x[i - 1], p.x[i]);
        if (t >= 2) d *= m.c(p.x[k - 1]);
        for (int j = 2; j < t; ++j)
            d *= m.F(p.x[k - j + 2], p.x[k - j + 1], p.x[k - j]);
        return d;
    };
    auto possible = [&](int sp) {
        int t = k + 1 - sp;
        if (t < 1) return false;
        if (sp == 0 && p.delta_light) return false; // a point light cannot be hit
        return true;
    };
    double num = mis_power(density(s)), den = 0;
    for (int sp = 0; sp <= k; ++sp)
        if (possible(sp)) den += mis_power(density(sp));
    return num / den;
}

} // namespace

TEST(BdptMis, WeightsMatchFullPathDensitiesAndSumToOne) {
    std::mt19937 rng(2024);
    for (bool delta : {false, true})
        for (int k = 2; k <= 7; ++k)
            for (int trial = 0; trial < 50; ++trial) {
                Path p = make_path(k, rng, delta);
                double sum = 0;
                for (int s = delta ? 1 : 0; s <= k; ++s) {
                    double w = pbrt_style_weight(p, s);
                    EXPECT_NEAR(w, explicit_weight(p, s), 1e-5 * std::max(1.0, w))
                        << "k=" << k << " s=" << s << " delta=" << delta;
                    sum += w;
                }
                EXPECT_NEAR(sum, 1.0, 1e-5) << "k=" << k << " delta=" << delta;
            }
}

// An emitter the camera sees, where (1, 1) competes with the camera's hit (bdpt in media): the
// two weights are the full densities' and sum to 1; without it the hit alone has weight 1.
TEST(BdptMis, SeenEmitterWeighsTheHitAgainstTheLensConnection) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 50; ++trial) {
        Path p = make_path(1, rng, false);
        double hit = pbrt_style_weight(p, 0, true), lens = pbrt_style_weight(p, 1, true);
        EXPECT_NEAR(hit, explicit_weight(p, 0), 1e-5);
        EXPECT_NEAR(lens, explicit_weight(p, 1), 1e-5);
        EXPECT_GT(lens, 0.0);
        EXPECT_NEAR(hit + lens, 1.0, 1e-5);
        EXPECT_EQ(pbrt_style_weight(p, 0, false), 1.0);
    }
}

TEST(BdptMis, LongPathsStayFinite) {
    std::mt19937 rng(7);
    Path p = make_path(100, rng, false);
    double sum = 0;
    for (int s = 0; s <= 100; ++s) {
        double w = pbrt_style_weight(p, s);
        ASSERT_TRUE(std::isfinite(w)) << s;
        sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-4);
}
