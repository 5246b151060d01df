// The VPL-major shadow-map gather of ir and iir: a tile's receivers
// in structure-of-arrays form, and the vectorized kernel that adds one VPL's light to all of
// them. (Included by one source file per plugin: the kernel is a static function with
// per-CPU clones.)
#pragma once

#include "gather.hpp"
#include "shadow_map.hpp"

#include <algorithm>
#include <vector>

namespace gilab::vpl {

// A tile's receivers as structure of arrays, with their sums: the layout the vectorized
// shadow-map gather reads.
struct Receivers {
    std::vector<float> x, y, z, nsx, nsy, nsz, ngx, ngy, ngz, fr, fg, fb, sr, sg, sb;
    size_t size() const { return x.size(); }
    void assign(const std::vector<Receiver>& rs) {
        for (std::vector<float>* a :
             {&x, &y, &z, &nsx, &nsy, &nsz, &ngx, &ngy, &ngz, &fr, &fg, &fb, &sr, &sg, &sb})
            a->assign(rs.size(), 0.f);
        for (size_t i = 0; i < rs.size(); ++i) {
            const Receiver& r = rs[i];
            x[i] = r.x.x, y[i] = r.x.y, z[i] = r.x.z;
            nsx[i] = r.ns.x, nsy[i] = r.ns.y, nsz[i] = r.ns.z;
            ngx[i] = r.ng.x, ngy[i] = r.ng.y, ngz[i] = r.ng.z;
            fr[i] = r.fr.x, fg[i] = r.fr.y, fb[i] = r.fr.z;
        }
    }
    Color sum(size_t i) const { return {sr[i], sg[i], sb[i]}; }
};

// One Lambertian VPL's light at every (Lambertian) receiver, one square root per pair; with dmin2 >
// 0 the geometry term is clamped as for a distance of sqrt(dmin2) below it. The geometry of a block
// of receivers is computed without branches (what a receiver does not get is masked), so the
// compiler vectorizes it; the depth-map loads and sums follow in a scalar loop. Compiled for AVX2
// as well as for the baseline, picked when the plugin loads; lanes are receivers, so each sum gets
// the same additions either way.
__attribute__((target_clones("avx2", "default"))) static void
gather_vpl(const Vpl& vpl, const MapView& map, float dmin2, Receivers& r) {
    // locals and restrict pointers: the compiler must see that no store changes the VPL,
    // the map or another array
    const Vec3 p = vpl.p, n = vpl.n;
    const Color intensity = vpl.intensity;
    const MapView m = map;
    const float* __restrict x = r.x.data(), * __restrict y = r.y.data(), * __restrict z = r.z.data();
    const float *__restrict nsx = r.nsx.data(), *__restrict nsy = r.nsy.data(),
                            *__restrict nsz = r.nsz.data();
    const float *__restrict ngx = r.ngx.data(), *__restrict ngy = r.ngy.data(),
                            *__restrict ngz = r.ngz.data();
    const float* __restrict fr = r.fr.data(), * __restrict fg = r.fg.data(), * __restrict fb = r.fb.data();
    float* __restrict sr = r.sr.data(), * __restrict sg = r.sg.data(), * __restrict sb = r.sb.data();
    constexpr size_t kBlock = 256;
    int texel[kBlock];
    float slack[kBlock], dist[kBlock], tr[kBlock], tg[kBlock], tb[kBlock];
    for (size_t base = 0; base < r.size(); base += kBlock) {
        const size_t count = std::min(kBlock, r.size() - base);
        for (size_t j = 0; j < count; ++j) {
            size_t i = base + j;
            Vec3 d(p.x - x[i], p.y - y[i], p.z - z[i]);
            float ny = -glm::dot(n, d);
            float nx = nsx[i] * d.x + nsy[i] * d.y + nsz[i] * d.z;
            float ng = ngx[i] * d.x + ngy[i] * d.y + ngz[i] * d.z;
            float d2 = glm::dot(d, d);
            dist[j] = std::sqrt(d2);
            MapProbe q = map_probe(m, -d, dist[j], ng / dist[j]);
            bool faces = (ny > 0.f) & (nx > 0.f) & (ng > 0.f);
            float g = nx * ny / (d2 * std::max(d2, dmin2));
            Color t = intensity * Color(fr[i], fg[i], fb[i]) * g;
            bool finite = (t.x - t.x == 0.f) & (t.y - t.y == 0.f) & (t.z - t.z == 0.f);
            texel[j] = (faces & finite) ? q.texel : -1; // a VPL on top of x: no NaN in the image
            slack[j] = q.slack;
            tr[j] = t.x, tg[j] = t.y, tb[j] = t.z;
        }
        for (size_t j = 0; j < count; ++j)
            if (map_test(m, {texel[j], slack[j]}, dist[j])) {
                sr[base + j] += tr[j];
                sg[base + j] += tg[j];
                sb[base + j] += tb[j];
            }
    }
}

} // namespace gilab::vpl
