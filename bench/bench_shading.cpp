// gilab_bench_shading: what shading vectorized over lanes would save a path tracer, measured
// before an interface is built for it (issue 16's wavefront design). On real hits of the
// bundled Cornell box (diffuse surfaces, one area light), one path vertex's shading:
// next-event estimation's light sample, the Lambert BSDF's value and density toward it and the
// MIS weight, then the BSDF sample for the next direction. Two ways, on the same hits and
// random numbers, one thread:
//   scalar: the host's functions hit by hit, as `path` calls them through the interface;
//   lanes:  the same arithmetic over structure-of-arrays blocks of 256 hits, vectorized by
//           GCC (AVX-512, AVX2 or SSE2, picked when the program loads), the gather from the
//           hit records into the blocks included.
// No ray is traced in either: the figures are the shading's alone, to be set against the
// share of a render it takes (docs/benchmarks-history.md). The two must agree hit by hit.
// Usage: gilab_bench_shading [--hits N] [--repeats N]
#include "bench_common.hpp"
#include "model/shading.hpp"
#include "render/accel.hpp"

#include <gilab/mis.hpp>
#include <gilab/sampling.hpp>

#include <cstdio>
#include <cstring>

using namespace gilab;
using namespace gilab::bench;

namespace {

constexpr size_t kBlock = 256; // lanes per block: the block's arrays stay in L1
constexpr int kMaxTris = 4;    // the light's triangles: a fixed count, compared lane by lane

struct Inputs { // one path vertex per entry
    std::vector<gl_hit> hits;
    std::vector<Vec3> wo;
    std::vector<float> u_pick, u1, u2, u3, u4;
};

struct Outputs { // per entry: the light's contribution (before visibility) and the next ray
    std::vector<Color> nee;
    std::vector<Vec3> wi;
    std::vector<float> pdf;
    std::vector<uint8_t> nee_ok, next_ok;
    void resize(size_t n) {
        nee.assign(n, Color(0.f));
        wi.assign(n, Vec3(0.f));
        pdf.assign(n, 0.f);
        nee_ok.assign(n, 0);
        next_ok.assign(n, 0);
    }
};

// Hits on diffuse surfaces from random rays inside the room.
Inputs make_inputs(const Scene& sc, const Accel& accel, size_t n) {
    Inputs in;
    RaySet rs = make_rays(sc, 4 * n);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.f, 0x1.fffffep-1f);
    for (size_t i = 0; i < rs.rays.size() && in.hits.size() < n; ++i) {
        gl_hit h;
        if (!accel.intersect(rs.rays[i], h) || !bsdf_is_diffuse(sc, h.bsdf) || h.bsdf < 0) continue;
        in.hits.push_back(h);
        in.wo.push_back(-to_vec(rs.rays[i].dir));
        for (auto* v : {&in.u_pick, &in.u1, &in.u2, &in.u3, &in.u4})
            v->push_back(u(rng));
    }
    return in;
}

void shade_scalar(const Scene& sc, const Inputs& in, Outputs& out) {
    for (size_t i = 0; i < in.hits.size(); ++i) {
        const gl_hit& h = in.hits[i];
        gl_point here{h.p, h.ng, h.p_error};
        gl_emitter_sample ls;
        out.nee_ok[i] = 0;
        if (emitter_sample_direct(sc, here, in.u_pick[i], {in.u1[i], in.u2[i]}, ls) &&
            ls.pdf > 0.f) {
            float bsdf_pdf;
            Color f =
                bsdf_eval_pdf(sc, h, in.wo[i], to_vec(ls.wi), GL_MODE_RADIANCE, bsdf_pdf, nullptr);
            out.nee[i] = f * to_color(ls.weight) * power_heuristic(ls.pdf, bsdf_pdf);
            out.nee_ok[i] = !is_black(f);
        }
        gl_bsdf_sample bs;
        out.next_ok[i] =
            bsdf_sample(sc, h, in.wo[i], 0.5f, {in.u3[i], in.u4[i]}, GL_MODE_RADIANCE, bs);
        out.wi[i] = to_vec(bs.wi);
        out.pdf[i] = bs.pdf;
    }
}

// The scene's one area light on a triangle mesh, and the diffuse reflectances, as arrays.
struct Tables {
    std::vector<float> cdf, p0x, p0y, p0z, e1x, e1y, e1z, e2x, e2y, e2z, nx, ny, nz;
    std::vector<float> albedo_r, albedo_g, albedo_b; // by BSDF index
    float area = 0.f, pmf = 1.f;
    Color le{0.f};
};

Tables make_tables(const Scene& sc) {
    Tables t;
    if (sc.emitters.size() != 1 || sc.emitters[0].kind != Emitter::Kind::Area ||
        sc.emitters[0].radiance_texture)
        throw Error("gilab_bench_shading: the scene must have one untextured area light");
    const Shape& s = sc.shapes[sc.emitters[0].shape];
    if (s.emitter_triangles.empty()) throw Error("gilab_bench_shading: the light is not a mesh");
    if (s.emitter_triangles.size() > size_t(kMaxTris))
        throw Error("gilab_bench_shading: the light has more than 4 triangles");
    t.cdf = s.triangle_area.cdf;
    t.cdf.resize(kMaxTris + 1, 2.f); // never below u
    for (const TriangleRecord& r : s.emitter_triangles) {
        t.p0x.push_back(r.p0.x), t.p0y.push_back(r.p0.y), t.p0z.push_back(r.p0.z);
        t.e1x.push_back(r.e1.x), t.e1y.push_back(r.e1.y), t.e1z.push_back(r.e1.z);
        t.e2x.push_back(r.e2.x), t.e2y.push_back(r.e2.y), t.e2z.push_back(r.e2.z);
        t.nx.push_back(r.ng.x), t.ny.push_back(r.ng.y), t.nz.push_back(r.ng.z);
    }
    t.area = s.area_f;
    t.le = sc.emitters[0].radiance;
    for (size_t b = 0; b < sc.bsdfs.size(); ++b) {
        Color a = bsdf_is_diffuse(sc, int32_t(b)) && sc.bsdfs[b]->lambert
                      ? sc.bsdfs[b]->lambert->eval(0.f, 0.f)
                      : Color(0.f);
        t.albedo_r.push_back(a.x), t.albedo_g.push_back(a.y), t.albedo_b.push_back(a.z);
    }
    return t;
}

struct Block { // structure of arrays: one vertex per lane
    alignas(64) float px[kBlock], py[kBlock], pz[kBlock], nsx[kBlock], nsy[kBlock], nsz[kBlock],
        ngx[kBlock], ngy[kBlock], ngz[kBlock], wox[kBlock], woy[kBlock], woz[kBlock];
    alignas(64) int32_t bsdf[kBlock];
    alignas(64) float nee_r[kBlock], nee_g[kBlock], nee_b[kBlock], wix[kBlock], wiy[kBlock],
        wiz[kBlock], pdf[kBlock]; // nee 0 where the light is not seen, pdf 0 where no next ray
};

// The arithmetic of shade_scalar for the Lambert BSDF and a mesh light, lane by lane, every
// branch a select. The function is compiled for three instruction sets; the loader picks.
__attribute__((target_clones("avx512f", "avx2", "default"))) void
shade_block(const Tables& t, Block& __restrict b, const float* __restrict u_pick,
            const float* __restrict u1, const float* __restrict u2, const float* __restrict u3,
            const float* __restrict u4, size_t n) {
    // upper bounds of the bins but the last (2 where there is no bin: never below u)
    const float c1 = t.cdf[1], c2 = t.cdf[2], c3 = t.cdf[3];
    const float *__restrict p0x = t.p0x.data(), *__restrict p0y = t.p0y.data(),
                            *__restrict p0z = t.p0z.data(), *__restrict e1x = t.e1x.data(),
                            *__restrict e1y = t.e1y.data(), *__restrict e1z = t.e1z.data(),
                            *__restrict e2x = t.e2x.data(), *__restrict e2y = t.e2y.data(),
                            *__restrict e2z = t.e2z.data(), *__restrict lnx = t.nx.data(),
                            *__restrict lny = t.ny.data(), *__restrict lnz = t.nz.data(),
                            *__restrict ar = t.albedo_r.data(), *__restrict ag = t.albedo_g.data(),
                            *__restrict ab = t.albedo_b.data();
    const float pmf = t.pmf, area = t.area;
    const Color le = t.le;
    for (size_t i = 0; i < n; ++i) {
        // the light's triangle (the first whose upper cdf exceeds u) and a point on it
        float up = u_pick[i];
        int k = (c1 <= up ? 1 : 0) + (c2 <= up ? 1 : 0) + (c3 <= up ? 1 : 0);
        float su = std::sqrt(u1[i]);
        float b1 = 1.f - su, b2 = u2[i] * su;
        float lx = p0x[k] + b1 * e1x[k] + b2 * e2x[k];
        float ly = p0y[k] + b1 * e1y[k] + b2 * e2y[k];
        float lz = p0z[k] + b1 * e1z[k] + b2 * e2z[k];
        float dx = lx - b.px[i], dy = ly - b.py[i], dz = lz - b.pz[i];
        float dist2 = dx * dx + dy * dy + dz * dz;
        float inv_dist = 1.f / std::sqrt(dist2);
        dx *= inv_dist, dy *= inv_dist, dz *= inv_dist;
        float cos_l = -(lnx[k] * dx + lny[k] * dy + lnz[k] * dz);
        float light_pdf = pmf * dist2 / (area * cos_l);
        // Lambert toward the light: both directions above both normals
        float o_ng = b.wox[i] * b.ngx[i] + b.woy[i] * b.ngy[i] + b.woz[i] * b.ngz[i];
        float o_ns = b.wox[i] * b.nsx[i] + b.woy[i] * b.nsy[i] + b.woz[i] * b.nsz[i];
        float i_ng = dx * b.ngx[i] + dy * b.ngy[i] + dz * b.ngz[i];
        float i_ns = dx * b.nsx[i] + dy * b.nsy[i] + dz * b.nsz[i];
        // every test a minimum of floats and one comparison: chains of bools do not vectorize
        float above_o = std::min(o_ng, o_ns);
        bool lit = std::min(std::min(dist2, cos_l), std::min(above_o, std::min(i_ng, i_ns))) > 0.f;
        float bsdf_pdf = i_ns * kInvPi;
        // the power heuristic's weight times f's cosine over the light's pdf, as one ratio:
        // with r = bsdf_pdf / light_pdf, w = r / (1 + r^2), in float's range for any r
        float r_pdf = bsdf_pdf / light_pdf;
        float w = lit ? r_pdf / (1.f + r_pdf * r_pdf) : 0.f;
        int32_t m = b.bsdf[i];
        b.nee_r[i] = ar[m] * le.x * w;
        b.nee_g[i] = ag[m] * le.y * w;
        b.nee_b[i] = ab[m] * le.z * w;
        // the next direction: cosine-weighted about the shading normal (concentric disk)
        float nx = b.nsx[i], ny = b.nsy[i], nz = b.nsz[i];
        float lx2, ly2, lz2, wx, wy, wz;
        cosine_hemisphere_lanes(u3[i], u4[i], lx2, ly2, lz2);
        frame_to_world_lanes(nx, ny, nz, lx2, ly2, lz2, wx, wy, wz);
        float g_side = wx * b.ngx[i] + wy * b.ngy[i] + wz * b.ngz[i];
        float s_side = wx * nx + wy * ny + wz * nz;
        bool next = std::min(std::min(above_o, lz2), std::min(g_side, s_side)) > 0.f;
        b.wix[i] = wx, b.wiy[i] = wy, b.wiz[i] = wz;
        b.pdf[i] = next ? lz2 * kInvPi : 0.f; // 0: no next direction
    }
}

// With shade = false, only the moves into and out of the blocks (what they cost alone).
void shade_lanes(const Tables& t, const Inputs& in, Outputs& out, Block& b, bool shade = true) {
    for (size_t base = 0; base < in.hits.size(); base += kBlock) {
        size_t n = std::min(kBlock, in.hits.size() - base);
        for (size_t i = 0; i < n; ++i) { // the gather: records (as a ray query returns them)
            const gl_hit& h = in.hits[base + i];
            b.px[i] = h.p.x, b.py[i] = h.p.y, b.pz[i] = h.p.z;
            b.nsx[i] = h.ns.x, b.nsy[i] = h.ns.y, b.nsz[i] = h.ns.z;
            b.ngx[i] = h.ng.x, b.ngy[i] = h.ng.y, b.ngz[i] = h.ng.z;
            Vec3 wo = in.wo[base + i];
            b.wox[i] = wo.x, b.woy[i] = wo.y, b.woz[i] = wo.z;
            b.bsdf[i] = h.bsdf;
        }
        if (shade)
            shade_block(t, b, &in.u_pick[base], &in.u1[base], &in.u2[base], &in.u3[base],
                        &in.u4[base], n);
        for (size_t i = 0; i < n; ++i) { // and back, as a wavefront's path state
            out.nee[base + i] = Color(b.nee_r[i], b.nee_g[i], b.nee_b[i]);
            out.nee_ok[base + i] = !is_black(out.nee[base + i]);
            out.wi[base + i] = Vec3(b.wix[i], b.wiy[i], b.wiz[i]);
            out.pdf[base + i] = b.pdf[i];
            out.next_ok[base + i] = b.pdf[i] > 0.f;
        }
    }
}

template <class F> double best_seconds(int repeats, F&& f) {
    double best = 1e30;
    for (int k = 0; k < repeats; ++k) {
        auto t0 = Clock::now();
        f();
        best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    }
    return best;
}

} // namespace

int main(int argc, char** argv) {
    size_t n = 1 << 18;
    int repeats = 7;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--hits")) n = size_t(std::atoll(argv[i + 1]));
        if (!std::strcmp(argv[i], "--repeats")) repeats = std::max(1, std::atoi(argv[i + 1]));
    }
    Scene sc = box(64, "path");
    Accel accel(sc);
    Tables tables = make_tables(sc);
    Inputs in = make_inputs(sc, accel, n);
    n = in.hits.size();
    Outputs scalar, lanes;
    scalar.resize(n);
    lanes.resize(n);
    auto block = std::make_unique<Block>();

    // The two agree: the same lit vertices and next directions, values to float rounding
    // (the lanes' sin and cos are polynomials).
    shade_scalar(sc, in, scalar);
    shade_lanes(tables, in, lanes, *block);
    size_t differ = 0;
    float worst = 0.f;
    double mean = 0;
    for (size_t i = 0; i < n; ++i) {
        bool same = scalar.nee_ok[i] == lanes.nee_ok[i] && scalar.next_ok[i] == lanes.next_ok[i];
        if (same && scalar.nee_ok[i]) {
            float rel = max_component(glm::abs(scalar.nee[i] - lanes.nee[i])) /
                        std::max(max_component(scalar.nee[i]), 1e-30f);
            worst = std::max(worst, rel);
            mean += rel / double(n);
        }
        if (same && scalar.next_ok[i])
            worst = std::max(worst, max_component(glm::abs(scalar.wi[i] - lanes.wi[i])));
        differ += !same;
    }
    std::printf("gilab_bench_shading: %zu diffuse hits on the box, one thread; lanes: %s\n", n,
                lanes_isa());
    std::printf("  the two agree: %zu of %zu vertices differ in what they keep; largest relative "
                "difference %.2g, mean %.2g\n",
                differ, n, double(worst), mean);
    if (differ > n / 10000 || !(worst < 1e-4f)) {
        std::fprintf(stderr, "gilab_bench_shading: the lanes compute something else\n");
        return 1;
    }
    double t_scalar = best_seconds(repeats, [&] { shade_scalar(sc, in, scalar); });
    double t_lanes = best_seconds(repeats, [&] { shade_lanes(tables, in, lanes, *block); });
    std::printf("  scalar (the host's functions, hit by hit)  %6.1f ns per vertex\n",
                t_scalar / double(n) * 1e9);
    double t_moves = best_seconds(repeats, [&] { shade_lanes(tables, in, lanes, *block, false); });
    std::printf("  lanes  (blocks of %zu, gather included)   %6.1f ns per vertex   %.2fx\n", kBlock,
                t_lanes / double(n) * 1e9, t_scalar / t_lanes);
    std::printf("    of which the moves into and out of the blocks  %4.1f ns\n",
                t_moves / double(n) * 1e9);
    return 0;
}
