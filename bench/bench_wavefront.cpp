// gilab_bench_wavefront: a prototype of the whole-vertex wavefront (docs/benchmarks-history.md,
// "Vectorized shading, measured before it is built"), timed against gilab's `path` on the same
// scene at equal spp and measured against the scene's reference at equal error. The prototype
// models only diffuse triangle meshes with constant reflectance and one area light on a few
// triangles (peer-cbox's scene), and refuses anything else. Each tile renders as 256 paths in
// lockstep:
// Embree's 16-wide packets (rtcIntersect16, rtcOccluded16) trace them, and every step of the
// vertex runs over the packets' lanes in loops that GCC vectorizes: the random numbers (a
// 32-bit hash), the hit record, the emitter hit with its MIS weight, the light sample, the
// Lambert BSDF, the BSDF sample and the shadow rays' segments. Not a renderer: an experiment
// on whether the design is worth building behind the plugin interface.
// Usage: gilab_bench_wavefront SCENE.xml REFERENCE.exr [--spp N] [--rounds N] [--max-depth N]
#include "bench_common.hpp"
#include "compare/metrics.hpp"
#include "io/image_io.hpp"
#include "load/loader.hpp"
#include "model/geometry.hpp"
#include "model/shading.hpp"
#include "plugin_registry/registry.hpp"
#include "render/renderer.hpp"

#include <gilab/hash.hpp>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <cstring>

#include <xmmintrin.h>

using namespace gilab;
using namespace gilab::bench;

namespace {

constexpr int kPackets = 16, kLanes = 16 * kPackets; // 256 paths per tile (16 x 16 pixels)
constexpr int kMaxLightTris = 4;

// The scene as arrays: every triangle's record, reflectance and whether it is the light.
struct Arrays {
    std::vector<float> p0x, p0y, p0z, e1x, e1y, e1z, e2x, e2y, e2z, nx, ny, nz, ar, ag, ab, emits;
    std::vector<int> light; // the light's triangles, as indices into the arrays
    int light_padded[kMaxLightTris] = {};
    float light_cdf[kMaxLightTris + 1] = {0, 2, 2, 2, 2}, light_area = 0;
    Color le{0.f};
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    ~Arrays() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

void build(const Scene& sc, Arrays& a) {
    std::vector<float> verts;
    std::vector<double> light_areas;
    for (const Shape& s : sc.shapes) {
        if (s.kind != Shape::Kind::Triangles)
            throw Error("gilab_bench_wavefront: models triangle meshes only");
        if (!bsdf_is_diffuse(sc, s.bsdf) || s.bsdf < 0 || !sc.bsdfs[s.bsdf]->lambert ||
            sc.bsdfs[s.bsdf]->lambert->reads_mesh() || !s.mesh.n.empty())
            throw Error("gilab_bench_wavefront: models constant diffuse BSDFs, flat shading only");
        Color r = sc.bsdfs[s.bsdf]->lambert->eval(0.f, 0.f);
        bool light = s.emitter >= 0;
        if (light) {
            const Emitter& e = sc.emitters[s.emitter];
            if (e.kind != Emitter::Kind::Area || e.radiance_texture || sc.emitters.size() != 1)
                throw Error("gilab_bench_wavefront: models one untextured area light only");
            a.le = e.radiance;
        }
        for (uint32_t t = 0; t < s.mesh.tris.size(); ++t) {
            TriangleRecord rec = triangle_record(s, t);
            if (light) {
                a.light.push_back(int(a.p0x.size()));
                light_areas.push_back(0.5 * glm::length(glm::cross(rec.e1, rec.e2)));
            }
            a.p0x.push_back(rec.p0.x), a.p0y.push_back(rec.p0.y), a.p0z.push_back(rec.p0.z);
            a.e1x.push_back(rec.e1.x), a.e1y.push_back(rec.e1.y), a.e1z.push_back(rec.e1.z);
            a.e2x.push_back(rec.e2.x), a.e2y.push_back(rec.e2.y), a.e2z.push_back(rec.e2.z);
            a.nx.push_back(rec.ng.x), a.ny.push_back(rec.ng.y), a.nz.push_back(rec.ng.z);
            a.ar.push_back(r.x), a.ag.push_back(r.y), a.ab.push_back(r.z);
            a.emits.push_back(light ? 1.f : 0.f);
            for (Vec3 v : {rec.p0, rec.p0 + rec.e1, rec.p0 + rec.e2})
                verts.insert(verts.end(), {v.x, v.y, v.z});
        }
    }
    if (a.light.empty() || a.light.size() > size_t(kMaxLightTris))
        throw Error("gilab_bench_wavefront: the light must have 1 to 4 triangles");
    double total = 0;
    for (double x : light_areas)
        total += x;
    double c = 0;
    for (size_t i = 0; i + 1 < light_areas.size(); ++i)
        a.light_cdf[i + 1] = float((c += light_areas[i]) / total);
    a.light_area = float(total);
    for (int i = 0; i < kMaxLightTris; ++i)
        a.light_padded[i] = a.light[std::min(size_t(i), a.light.size() - 1)];

    a.device = rtcNewDevice(nullptr);
    a.scene = rtcNewScene(a.device);
    RTCGeometry g = rtcNewGeometry(a.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    size_t n = a.p0x.size();
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, 3 * n));
    std::memcpy(vb, verts.data(), verts.size() * sizeof(float));
    auto* ib = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, n));
    for (uint32_t i = 0; i < 3 * n; ++i)
        ib[i] = i;
    rtcCommitGeometry(g);
    rtcAttachGeometry(a.scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(a.scene);
}

inline float rnd(uint32_t key, uint32_t dim) {
    return float(mix32(key ^ (dim * 0x9e3779b9u)) >> 8) * 0x1p-24f;
}
struct Paths { // structure of arrays, one path per lane
    alignas(64) float tr[kLanes], tg[kLanes], tb[kLanes], lr[kLanes], lg[kLanes], lb[kLanes];
    alignas(64) float prev_pdf[kLanes], px[kLanes], py[kLanes], pz[kLanes];
    alignas(64) float cr[kLanes], cg[kLanes], cb[kLanes]; // pending light, if unoccluded
    alignas(64) uint32_t key[kLanes];
    alignas(64) int alive[kLanes], shadow[kLanes]; // Embree's valid masks: -1 or 0
    RTCRayHit16 hit[kPackets];
    RTCRay16 occ[kPackets];
};

// One bounce's shading for packet q of the paths, lanes j. `depth` counts segments as `path`
// does (1: the camera ray's hit).
__attribute__((target_clones("avx512f", "avx2", "default"))) void
shade(const Arrays& a, Paths& __restrict s, int q, int depth, int max_depth) {
    const float *__restrict p0x = a.p0x.data(), *__restrict p0y = a.p0y.data(),
                            *__restrict p0z = a.p0z.data(), *__restrict e1x = a.e1x.data(),
                            *__restrict e1y = a.e1y.data(), *__restrict e1z = a.e1z.data(),
                            *__restrict e2x = a.e2x.data(), *__restrict e2y = a.e2y.data(),
                            *__restrict e2z = a.e2z.data(), *__restrict nx = a.nx.data(),
                            *__restrict ny = a.ny.data(), *__restrict nz = a.nz.data(),
                            *__restrict ar = a.ar.data(), *__restrict ag = a.ag.data(),
                            *__restrict ab = a.ab.data(), *__restrict emits = a.emits.data();
    const int* __restrict lights = a.light_padded;
    const float c1 = a.light_cdf[1], c2 = a.light_cdf[2], c3 = a.light_cdf[3];
    const float area = a.light_area, ler = a.le.x, leg = a.le.y, leb = a.le.z;
    const float more = depth < max_depth ? 1.f : 0.f; // 0 at the last segment
    // Every test below is a minimum of floats or a mask of ints, compared once: chains of
    // bools kept GCC from vectorizing the loop.
    RTCRayHit16& h = s.hit[q];
    RTCRay16& o = s.occ[q];
#pragma GCC ivdep // lanes are independent: no run-time alias checks (their failure ran scalar)
    for (int j = 0; j < 16; ++j) {
        int i = q * 16 + j;
        int miss = int(h.hit.geomID[j]) >> 31; // -1 for RTC_INVALID_GEOMETRY_ID (one geometry)
        int found = s.alive[i] & ~miss;        // -1 or 0
        int k = int(h.hit.primID[j]) & found;
        float u = h.hit.u[j], v = h.hit.v[j];
        float x = p0x[k] + u * e1x[k] + v * e2x[k], y = p0y[k] + u * e1y[k] + v * e2y[k],
              z = p0z[k] + u * e1z[k] + v * e2z[k];
        float gx = nx[k], gy = ny[k], gz = nz[k];
        float wox = -h.ray.dir_x[j], woy = -h.ray.dir_y[j], woz = -h.ray.dir_z[j];
        float cos_o = wox * gx + woy * gy + woz * gz;
        float front = found ? cos_o : 0.f; // > 0: the side that reflects and emits
        // the emitter seen: MIS against the light sample that could have found it
        float dx = x - s.px[i], dy = y - s.py[i], dz = z - s.pz[i];
        float d2 = dx * dx + dy * dy + dz * dz;
        float light_pdf = d2 / (area * std::max(cos_o, 1e-20f));
        float pp = s.prev_pdf[i], rr = light_pdf / std::max(pp, 1e-30f);
        float w_hit = depth == 1 ? 1.f : 1.f / (1.f + rr * rr);
        float e = std::min(emits[k], front) > 0.f ? w_hit : 0.f;
        s.lr[i] += s.tr[i] * ler * e, s.lg[i] += s.tg[i] * leg * e, s.lb[i] += s.tb[i] * leb * e;
        float arr = ar[k], agg = ag[k], abb = ab[k];
        // the light sample
        uint32_t key = s.key[i];
        uint32_t dim = uint32_t(depth) * 8u;
        float up = rnd(key, dim), u1 = rnd(key, dim + 1), u2 = rnd(key, dim + 2);
        int t = (c1 <= up ? 1 : 0) + (c2 <= up ? 1 : 0) + (c3 <= up ? 1 : 0);
        int lt = lights[t]; // a load, not a chain of selects (which if-conversion refuses)
        float su = std::sqrt(u1), b1 = 1.f - su, b2 = u2 * su;
        float lx = p0x[lt] + b1 * e1x[lt] + b2 * e2x[lt],
              ly = p0y[lt] + b1 * e1y[lt] + b2 * e2y[lt],
              lz = p0z[lt] + b1 * e1z[lt] + b2 * e2z[lt];
        float sx = lx - x, sy = ly - y, sz = lz - z;
        float s2 = sx * sx + sy * sy + sz * sz, inv = 1.f / std::sqrt(s2);
        float wx = sx * inv, wy = sy * inv, wz = sz * inv;
        float cos_l = -(nx[lt] * wx + ny[lt] * wy + nz[lt] * wz);
        float cos_i = wx * gx + wy * gy + wz * gz;
        float lpdf = s2 / (area * cos_l), bpdf = cos_i * kInvPi, r_pdf = bpdf / lpdf;
        bool lit = std::min(std::min(std::min(front, more), cos_i), std::min(cos_l, s2)) > 0.f;
        float w = lit ? r_pdf / (1.f + r_pdf * r_pdf) : 0.f;
        s.cr[i] = s.tr[i] * arr * ler * w, s.cg[i] = s.tg[i] * agg * leg * w,
        s.cb[i] = s.tb[i] * abb * leb * w;
        s.shadow[i] = lit ? -1 : 0;
        const float eps = 1e-4f; // the prototype's offset (gilab's follows the error bounds)
        o.org_x[j] = x + gx * eps, o.org_y[j] = y + gy * eps, o.org_z[j] = z + gz * eps;
        o.dir_x[j] = lx - o.org_x[j], o.dir_y[j] = ly - o.org_y[j], o.dir_z[j] = lz - o.org_z[j];
        o.tnear[j] = 0.f, o.tfar[j] = 1.f - 1e-3f, o.mask[j] = ~0u, o.flags[j] = 0, o.time[j] = 0;
        // the BSDF sample: cosine-weighted about the normal (concentric disk)
        float ax, ay, az, nxw, nyw, nzw;
        cosine_hemisphere_lanes(rnd(key, dim + 3), rnd(key, dim + 4), ax, ay, az);
        frame_to_world_lanes(gx, gy, gz, ax, ay, az, nxw, nyw, nzw);
        bool next = std::min(std::min(front, more), az) > 0.f;
        s.tr[i] *= arr, s.tg[i] *= agg, s.tb[i] *= abb;
        s.prev_pdf[i] = az * kInvPi;
        s.px[i] = x, s.py[i] = y, s.pz[i] = z;
        s.alive[i] = next ? -1 : 0;
        h.ray.org_x[j] = x + gx * eps, h.ray.org_y[j] = y + gy * eps, h.ray.org_z[j] = z + gz * eps;
        h.ray.dir_x[j] = nxw, h.ray.dir_y[j] = nyw, h.ray.dir_z[j] = nzw;
        h.ray.tnear[j] = 0.f, h.ray.tfar[j] = kInfinity;
        h.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
    }
}

void render_tile(const Scene& sc, const Arrays& a, Paths& s, int x0, int y0, int spp, int max_depth,
                 Image& img) {
    const int w = sc.film.width, hgt = sc.film.height;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (int smp = 0; smp < spp; ++smp) {
        for (int i = 0; i < kLanes; ++i) { // camera rays (once per path: left scalar)
            int x = x0 + i % 16, y = y0 + i / 16;
            RTCRayHit16& h = s.hit[i / 16];
            int j = i % 16;
            s.alive[i] = x < w && y < hgt ? -1 : 0;
            s.key[i] = mix32(uint32_t(y * w + x) * 0x9e3779b1u + uint32_t(smp) * 0x85ebca6bu +
                             uint32_t(sc.sampler.seed));
            Vec3 org, dir;
            float t0, t1;
            sc.camera.ray(float(x) + rnd(s.key[i], 0), float(y) + rnd(s.key[i], 1), Vec2(0.5f), org,
                          dir, t0, t1);
            h.ray.org_x[j] = org.x, h.ray.org_y[j] = org.y, h.ray.org_z[j] = org.z;
            h.ray.dir_x[j] = dir.x, h.ray.dir_y[j] = dir.y, h.ray.dir_z[j] = dir.z;
            h.ray.tnear[j] = t0, h.ray.tfar[j] = t1, h.ray.mask[j] = ~0u, h.ray.flags[j] = 0;
            h.ray.time[j] = 0.f;
            h.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
            s.tr[i] = s.tg[i] = s.tb[i] = 1.f;
            s.lr[i] = s.lg[i] = s.lb[i] = 0.f;
            s.prev_pdf[i] = 0.f;
            s.px[i] = s.py[i] = s.pz[i] = 0.f;
        }
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (int depth = 1; depth <= max_depth; ++depth) {
            for (int q = 0; q < kPackets; ++q)
                rtcIntersect16(&s.alive[q * 16], a.scene, &ctx, &s.hit[q]);
            ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
            for (int q = 0; q < kPackets; ++q)
                shade(a, s, q, depth, max_depth);
            for (int q = 0; q < kPackets; ++q) {
                rtcOccluded16(&s.shadow[q * 16], a.scene, &ctx, &s.occ[q]);
                for (int j = 0; j < 16; ++j) {
                    int i = q * 16 + j;
                    float vis = s.shadow[i] && s.occ[q].tfar[j] >= 0.f ? 1.f : 0.f;
                    s.lr[i] += s.cr[i] * vis, s.lg[i] += s.cg[i] * vis, s.lb[i] += s.cb[i] * vis;
                }
            }
        }
        for (int i = 0; i < kLanes; ++i) { // the box filter: each sample to its pixel
            int x = x0 + i % 16, y = y0 + i / 16;
            if (x >= w || y >= hgt) continue;
            float* p = img.at(x, y);
            p[0] += s.lr[i] / float(spp), p[1] += s.lg[i] / float(spp),
                p[2] += s.lb[i] / float(spp);
        }
    }
}

Image render_wavefront(const Scene& sc, const Arrays& a, int spp, int max_depth) {
    Image img;
    img.width = sc.film.width, img.height = sc.film.height;
    img.data.assign(size_t(img.width) * img.height * 3, 0.f);
    int tx = (img.width + 15) / 16, ty = (img.height + 15) / 16;
    tbb::parallel_for(0, tx * ty, [&](int t) {
        thread_local std::unique_ptr<Paths> s = std::make_unique<Paths>();
        _mm_setcsr(_mm_getcsr() | 0x8040);
        render_tile(sc, a, *s, (t % tx) * 16, (t / tx) * 16, spp, max_depth, img);
    });
    return img;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: gilab_bench_wavefront SCENE.xml REFERENCE.exr [--spp N] "
                             "[--rounds N]\n");
        return 2;
    }
    int spp = 64, rounds = 3, max_depth = 5; // peer-cbox's maxDepth
    for (int i = 3; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--spp")) spp = std::max(1, std::atoi(argv[i + 1]));
        if (!std::strcmp(argv[i], "--rounds")) rounds = std::max(1, std::atoi(argv[i + 1]));
        if (!std::strcmp(argv[i], "--max-depth")) max_depth = std::max(1, std::atoi(argv[i + 1]));
    }
    try {
        LoadOptions lo;
        lo.allow_unused = true;
        lo.spp = spp;
        Scene sc = load_scene(argv[1], lo);
        if (sc.integrator.type != "path")
            throw Error("the scene's integrator must be path (-D integrator=path)");
        Image ref = read_image(argv[2]);
        PluginRegistry plugins;
        plugins.load_all({GILAB_PLUGIN_DIR});
        Arrays arrays;
        auto t_build = std::chrono::steady_clock::now();
        build(sc, arrays);
        double build_s = seconds_since(t_build);
        std::printf("gilab_bench_wavefront: %s, %dx%d, %d spp, max depth %d, lanes %s\n", argv[1],
                    sc.film.width, sc.film.height, spp, max_depth, lanes_isa());
        std::printf("  %-5s %10s %10s %12s %12s\n", "round", "path s", "wave s", "speed-up",
                    "relMSE p / w");
        for (int r = 0; r < rounds; ++r) {
            RenderOptions ro;
            ro.allow_unused = true;
            RenderResult pr = render(sc, plugins, ro);
            auto t0 = std::chrono::steady_clock::now();
            Image wi = render_wavefront(sc, arrays, spp, max_depth);
            double wave_s = seconds_since(t0) + build_s;
            std::printf("  %-5d %10.3f %10.3f %11.2fx %7.5f / %7.5f\n", r + 1, pr.seconds, wave_s,
                        pr.seconds / wave_s, compare_images(pr.image, ref).rel_mse,
                        compare_images(wi, ref).rel_mse);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gilab_bench_wavefront: %s\n", e.what());
        return 1;
    }
    return 0;
}
