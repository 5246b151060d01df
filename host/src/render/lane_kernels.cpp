// The lanes queries' common case, vectorized over the lanes: the independent sampler, the
// Lambert BSDF with a constant reflectance (radiance transport) and one area light on a
// triangle mesh. Each kernel computes every lane of a batch in one loop that GCC vectorizes
// (target_clones: the loader picks AVX-512, AVX2 or SSE2 for the CPU), then reports the lanes
// it does not cover, which the caller answers with the per-hit code. The arithmetic is the
// per-hit code's (bsdf.cpp, emitter.cpp, sampler.cpp) in the same order, but for sin and cos
// (polynomials) and the selects that replace its branches: every test is a minimum of floats
// or an integer mask, compared once, because chains of bools keep GCC from vectorizing.
#include "model/camera.hpp"
#include "model/medium/phase.hpp"
#include "render/accel.hpp"
#include "render/lanes_api.hpp"
#include "render/sampler.hpp"

#include <gilab/math.hpp>
#include <gilab/sampling.hpp>

#include <algorithm>
#include <cmath>

namespace gilab {

#define GILAB_LANES_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))

// Sampler::next_1d and next_2d of the independent kind: one mix per draw (two 24-bit fields of
// it for next_2d); the active lanes' samplers advance.
GILAB_LANES_CLONES void independent_next_1d_lanes(gl_sampler* __restrict s,
                                                  const int32_t* __restrict active, uint32_t n,
                                                  float* __restrict u1) {
    for (uint32_t i = 0; i < n; ++i) {
        uint64_t dim = s[i].words[2];
        u1[i] = high_unit(draw_hash(s[i], dim));
        s[i].words[2] = active[i] ? dim + 1 : dim;
    }
}
GILAB_LANES_CLONES void independent_next_2d_lanes(gl_sampler* __restrict s,
                                                  const int32_t* __restrict active, uint32_t n,
                                                  float* __restrict u1, float* __restrict u2) {
    for (uint32_t i = 0; i < n; ++i) {
        uint64_t dim = s[i].words[2];
        uint64_t h = draw_hash(s[i], dim);
        u1[i] = high_unit(h), u2[i] = low_unit(h);
        s[i].words[2] = active[i] ? dim + 2 : dim;
    }
}

// The pinhole's camera rays with the independent sampler: Sampler::start, the film position's
// next_2d, the lens sample's (a pinhole has no use for it, but the sample's dimensions stay
// the per-path ones), Camera::direction and the clip range of Camera::ray.
GILAB_LANES_CLONES void pinhole_camera_lanes(const Camera& c, uint64_t seed,
                                             gl_pixel_lanes& __restrict p, gl_sampler* __restrict s,
                                             gl_lanes& __restrict l) {
    const float w = float(c.width), h = float(c.height), tx = c.tan_half_x, ty = c.tan_half_y;
    const float lx = c.left.x, ly = c.left.y, lz = c.left.z, ux = c.up.x, uy = c.up.y, uz = c.up.z,
                fx = c.forward.x, fy = c.forward.y, fz = c.forward.z;
    const float near = c.near_clip, far = c.far_clip;
    const uint32_t n = l.n;
    for (uint32_t i = 0; i < n; ++i) {
        start_words(seed, s[i], p.x[i], p.y[i], p.index[i]);
        uint64_t film_draw = draw_hash(s[i], 0);
        float u1 = high_unit(film_draw), u2 = low_unit(film_draw);
        s[i].words[2] = 4;
        float film_x = float(int32_t(p.x[i])) + u1, film_y = float(int32_t(p.y[i])) + u2;
        p.film_x[i] = film_x, p.film_y[i] = film_y;
        float x = (1.f - 2.f * film_x / w) * tx, y = (1.f - 2.f * film_y / h) * ty;
        float dx = lx * x + ux * y + fx, dy = ly * x + uy * y + fy, dz = lz * x + uz * y + fz;
        float inv = 1.f / std::sqrt(dx * dx + dy * dy + dz * dz); // glm::normalize
        dx *= inv, dy *= inv, dz *= inv;
        float cos_f = dx * fx + dy * fy + dz * fz;
        l.ox[i] = c.origin.x, l.oy[i] = c.origin.y, l.oz[i] = c.origin.z;
        l.dx[i] = dx, l.dy[i] = dy, l.dz[i] = dz;
        l.tmin[i] = near / cos_f, l.tmax[i] = far / cos_f;
        l.active[i] = 1;
        p.wr[i] = p.wg[i] = p.wb[i] = 1.f;
    }
}

GILAB_LANES_CLONES void lambert_eval_pdf_lanes(const LaneTables& t, const gl_lanes& __restrict l,
                                               const float* __restrict wix,
                                               const float* __restrict wiy,
                                               const float* __restrict wiz, float* __restrict f,
                                               float* __restrict pdf, int32_t* __restrict other) {
    const float *__restrict ar = t.lambert_r.data(), *__restrict ag = t.lambert_g.data(),
                            *__restrict ab = t.lambert_b.data();
    const uint32_t n = l.n;
    for (uint32_t i = 0; i < n; ++i) {
        // row 0: hits without a BSDF (the default diffuse), and lanes without a hit, whose
        // bsdf trace_lanes sets to -1
        int32_t b = l.bsdf[i] + 1;
        float r = ar[b];
        other[i] = r < 0.f ? l.active[i] : 0; // not a constant Lambert: the per-hit code
        float wox = -l.dx[i], woy = -l.dy[i], woz = -l.dz[i];
        float o_ng = wox * l.ngx[i] + woy * l.ngy[i] + woz * l.ngz[i];
        float o_ns = wox * l.nsx[i] + woy * l.nsy[i] + woz * l.nsz[i];
        float i_ng = wix[i] * l.ngx[i] + wiy[i] * l.ngy[i] + wiz[i] * l.ngz[i];
        float cos_i = wix[i] * l.nsx[i] + wiy[i] * l.nsy[i] + wiz[i] * l.nsz[i];
        bool above = std::min(std::min(o_ng, o_ns), std::min(i_ng, cos_i)) > 0.f;
        float c = above ? kInvPi * cos_i : 0.f; // f / reflectance, and the density
        pdf[i] = c;
        f[3 * i] = r * c, f[3 * i + 1] = ag[b] * c, f[3 * i + 2] = ab[b] * c;
    }
}

GILAB_LANES_CLONES void lambert_sample_lanes(const LaneTables& t, const gl_lanes& __restrict l,
                                             const float* __restrict u1, const float* __restrict u2,
                                             gl_bsdf_lanes& __restrict out,
                                             int32_t* __restrict other) {
    const float *__restrict ar = t.lambert_r.data(), *__restrict ag = t.lambert_g.data(),
                            *__restrict ab = t.lambert_b.data();
    const uint32_t n = l.n;
    for (uint32_t i = 0; i < n; ++i) {
        int32_t b = l.bsdf[i] + 1;
        float r = ar[b];
        other[i] = r < 0.f ? l.active[i] : 0;
        float nx = l.nsx[i], ny = l.nsy[i], nz = l.nsz[i];
        float gx = l.ngx[i], gy = l.ngy[i], gz = l.ngz[i];
        float wox = -l.dx[i], woy = -l.dy[i], woz = -l.dz[i];
        float o_ng = wox * gx + woy * gy + woz * gz, o_ns = wox * nx + woy * ny + woz * nz;
        float lx, ly, lz, wx, wy, wz;
        cosine_hemisphere_lanes(u1[i], u2[i], lx, ly, lz);
        frame_to_world_lanes(nx, ny, nz, lx, ly, lz, wx, wy, wz);
        float i_ng = wx * gx + wy * gy + wz * gz, i_ns = wx * nx + wy * ny + wz * nz;
        bool ok = std::min(std::min(o_ng, o_ns), std::min(std::min(i_ng, i_ns), lz)) > 0.f;
        out.ok[i] = ok ? 1 : 0;
        out.wix[i] = wx, out.wiy[i] = wy, out.wiz[i] = wz;
        out.pdf[i] = lz * kInvPi;
        out.wr[i] = r, out.wg[i] = ag[b], out.wb[i] = ab[b];
        out.flags[i] = GL_BSDF_DIFFUSE;
    }
}

GILAB_LANES_CLONES void mesh_light_lanes(const LaneTables& t, const gl_lanes& __restrict l,
                                         const float* __restrict u_pick, const float* __restrict u1,
                                         const float* __restrict u2, gl_light_lanes& __restrict out,
                                         int32_t* __restrict other) {
    const LaneTables::Light& L = t.light;
    const float *__restrict p0x = L.p0x.data(), *__restrict p0y = L.p0y.data(),
                            *__restrict p0z = L.p0z.data(), *__restrict e1x = L.e1x.data(),
                            *__restrict e1y = L.e1y.data(), *__restrict e1z = L.e1z.data(),
                            *__restrict e2x = L.e2x.data(), *__restrict e2y = L.e2y.data(),
                            *__restrict e2z = L.e2z.data(), *__restrict nx = L.nx.data(),
                            *__restrict ny = L.ny.data(), *__restrict nz = L.nz.data(),
                            *__restrict err = L.err.data();
    // the triangles' lower cdf bounds past the first; 2 past the last (never below u)
    const float c1 = L.cdf[1], c2 = L.cdf[2], c3 = L.cdf[3];
    static_assert(LaneTables::kLightTriangles == 4);
    const float area = L.area, ler = L.radiance.x, leg = L.radiance.y, leb = L.radiance.z;
    const uint32_t n = l.n;
    for (uint32_t i = 0; i < n; ++i) {
        // Distribution1D::sample: the first triangle whose upper cdf exceeds u
        float up = u_pick[i];
        int k = (c1 <= up ? 1 : 0) + (c2 <= up ? 1 : 0) + (c3 <= up ? 1 : 0);
        // square_to_uniform_triangle, triangle_point
        float su = std::sqrt(u1[i]), b1 = 1.f - su, b2 = u2[i] * su;
        float px = p0x[k] + b1 * e1x[k] + b2 * e2x[k], py = p0y[k] + b1 * e1y[k] + b2 * e2y[k],
              pz = p0z[k] + b1 * e1z[k] + b2 * e2z[k];
        float dx = px - l.px[i], dy = py - l.py[i], dz = pz - l.pz[i];
        float dist2 = dx * dx + dy * dy + dz * dz;
        float dist = std::sqrt(dist2), inv = 1.f / dist;
        float wx = dx * inv, wy = dy * inv, wz = dz * inv;
        float cos_l = -(nx[k] * wx + ny[k] * wy + nz[k] * wz);
        float den = area * cos_l, num = dist2; // the pick's pmf is 1: one emitter
        float pdf = num / den, inv_pdf = den / num;
        // the per-hit code's range checks; what fails them (or needs its double) goes there
        int seen = std::min(dist2, cos_l) > 0.f ? 1 : 0;
        int in_range =
            (std::min(pdf, inv_pdf) > 0.f ? 1 : 0) & (std::max(pdf, inv_pdf) < kInfinity ? 1 : 0);
        other[i] = seen & (1 - in_range) & (l.active[i] != 0 ? 1 : 0);
        out.ok[i] = seen & in_range;
        out.wix[i] = wx, out.wiy[i] = wy, out.wiz[i] = wz;
        out.dist[i] = dist, out.pdf[i] = pdf;
        out.wr[i] = ler * inv_pdf, out.wg[i] = leg * inv_pdf, out.wb[i] = leb * inv_pdf;
        out.flags[i] = GL_EMITTER_SURFACE;
        out.px[i] = px, out.py[i] = py, out.pz[i] = pz;
        out.nx[i] = nx[k], out.ny[i] = ny[k], out.nz[i] = nz[k];
        out.ex[i] = err[k], out.ey[i] = err[k], out.ez[i] = err[k];
    }
}

// emitter_eval and emitter_pdf_direct of the lanes that hit the mesh light (the scene's only
// emitter: its pick's pmf is 1), from the previous vertex; 0 in the lanes that did not.
GILAB_LANES_CLONES void mesh_light_hit_lanes(const LaneTables& t, const gl_lanes& __restrict l,
                                             const float* __restrict prev_x,
                                             const float* __restrict prev_y,
                                             const float* __restrict prev_z, float* __restrict le,
                                             float* __restrict pdf) {
    const LaneTables::Light& L = t.light;
    const float area = L.area, ler = L.radiance.x, leg = L.radiance.y, leb = L.radiance.z;
    const uint32_t n = l.n;
    for (uint32_t i = 0; i < n; ++i) {
        int on = (l.active[i] != 0 ? 1 : 0) & (l.emitter[i] >= 0 ? 1 : 0);
        float gx = l.ngx[i], gy = l.ngy[i], gz = l.ngz[i];
        // the side the ray arrived from: wo = -dir
        bool front = -(gx * l.dx[i] + gy * l.dy[i] + gz * l.dz[i]) > 0.f;
        float c = on && front ? 1.f : 0.f;
        le[3 * i] = c * ler, le[3 * i + 1] = c * leg, le[3 * i + 2] = c * leb;
        float dx = l.px[i] - prev_x[i], dy = l.py[i] - prev_y[i], dz = l.pz[i] - prev_z[i];
        float dist2 = dx * dx + dy * dy + dz * dz;
        float cos_l = -(gx * dx + gy * dy + gz * dz) / std::sqrt(dist2);
        bool seen = on && std::min(cos_l, dist2) > 0.f;
        pdf[i] = seen ? dist2 / (area * cos_l) : 0.f;
    }
}

namespace {

// One end of a shadow segment: p moved past its error bound toward `to` (offset_ray_origin),
// unchanged for a point without a normal. Plain floats, so that loops over lanes vectorize.
inline void moved_end(float px, float py, float pz, float ex, float ey, float ez, float nx,
                      float ny, float nz, float tx, float ty, float tz, float& ox, float& oy,
                      float& oz) {
    float d = std::abs(nx) * ex + std::abs(ny) * ey + std::abs(nz) * ez;
    float side = (tx - px) * nx + (ty - py) * ny + (tz - pz) * nz;
    d = side < 0.f ? -d : d;
    float dx = d * nx, dy = d * ny, dz = d * nz;
    bool has_normal = nx * nx + ny * ny + nz * nz > 0.f;
    ox = has_normal ? step_past(px + dx, dx) : px;
    oy = has_normal ? step_past(py + dy, dy) : py;
    oz = has_normal ? step_past(pz + dz, dz) : pz;
}

} // namespace

// Both ends moved past their error bounds toward each other; the per-path occluded and
// occluded_n trace it, and occluded_lanes the same segments lane by lane.
gl_ray shadow_segment(const gl_point& a, const gl_point& b) {
    float ax, ay, az, bx, by, bz;
    moved_end(a.p.x, a.p.y, a.p.z, a.p_error.x, a.p_error.y, a.p_error.z, a.n.x, a.n.y, a.n.z,
              b.p.x, b.p.y, b.p.z, ax, ay, az);
    moved_end(b.p.x, b.p.y, b.p.z, b.p_error.x, b.p_error.y, b.p_error.z, b.n.x, b.n.y, b.n.z, ax,
              ay, az, bx, by, bz);
    return {{ax, ay, az}, {bx - ax, by - ay, bz - az}, 0.f, kSegmentEnd};
}

GILAB_LANES_CLONES void shadow_segment_points(const gl_point* __restrict a,
                                              const gl_point* __restrict b, uint32_t n,
                                              SegmentLanes& __restrict s) {
    // The points' fields into lanes first: GCC vectorizes no loop that reads them in place.
    struct Points {
        float px[GL_LANES], py[GL_LANES], pz[GL_LANES], ex[GL_LANES], ey[GL_LANES], ez[GL_LANES],
            nx[GL_LANES], ny[GL_LANES], nz[GL_LANES];
        void put(uint32_t i, const gl_point& q) {
            px[i] = q.p.x, py[i] = q.p.y, pz[i] = q.p.z;
            ex[i] = q.p_error.x, ey[i] = q.p_error.y, ez[i] = q.p_error.z;
            nx[i] = q.n.x, ny[i] = q.n.y, nz[i] = q.n.z;
        }
    };
    alignas(64) Points pa, pb;
    for (uint32_t i = 0; i < n; ++i) {
        pa.put(i, a[i]);
        pb.put(i, b[i]);
    }
    for (uint32_t i = 0; i < n; ++i) {
        float ax, ay, az, bx, by, bz;
        moved_end(pa.px[i], pa.py[i], pa.pz[i], pa.ex[i], pa.ey[i], pa.ez[i], pa.nx[i], pa.ny[i],
                  pa.nz[i], pb.px[i], pb.py[i], pb.pz[i], ax, ay, az);
        moved_end(pb.px[i], pb.py[i], pb.pz[i], pb.ex[i], pb.ey[i], pb.ez[i], pb.nx[i], pb.ny[i],
                  pb.nz[i], ax, ay, az, bx, by, bz);
        s.ox[i] = ax, s.oy[i] = ay, s.oz[i] = az;
        s.dx[i] = bx - ax, s.dy[i] = by - ay, s.dz[i] = bz - az;
    }
}

GILAB_LANES_CLONES void shadow_segment_lanes(const gl_lanes& __restrict a,
                                             const gl_light_lanes& __restrict b,
                                             SegmentLanes& __restrict s) {
    const uint32_t n = a.n;
    for (uint32_t i = 0; i < n; ++i) {
        float ax, ay, az, bx, by, bz;
        moved_end(a.px[i], a.py[i], a.pz[i], a.ex[i], a.ey[i], a.ez[i], a.ngx[i], a.ngy[i],
                  a.ngz[i], b.px[i], b.py[i], b.pz[i], ax, ay, az);
        moved_end(b.px[i], b.py[i], b.pz[i], b.ex[i], b.ey[i], b.ez[i], b.nx[i], b.ny[i], b.nz[i],
                  ax, ay, az, bx, by, bz);
        s.ox[i] = ax, s.oy[i] = ay, s.oz[i] = az;
        s.dx[i] = bx - ax, s.dy[i] = by - ay, s.dz[i] = bz - az;
    }
}

// PhaseFunction::eval of a Henyey-Greenstein phase function (isotropic: g = 0, the same
// value) at every lane's medium point for wo = -dir.
GILAB_LANES_CLONES void hg_phase_eval_lanes(float g, const gl_lanes& __restrict l,
                                            const float* __restrict wix,
                                            const float* __restrict wiy,
                                            const float* __restrict wiz, float* __restrict value) {
    const uint32_t n = l.n;
    for (uint32_t i = 0; i < n; ++i)
        value[i] = henyey_greenstein(g, wix[i] * l.dx[i] + wiy[i] * l.dy[i] + wiz[i] * l.dz[i]);
}

// PhaseFunction::sample of the same: the turn's cosine by inversion, its azimuth 2 pi u2 (by
// the quarter polynomials), about wo = -dir; wi is the reverse of the turned direction.
GILAB_LANES_CLONES void hg_phase_sample_lanes(float g, const gl_lanes& __restrict l,
                                              const float* __restrict u1,
                                              const float* __restrict u2,
                                              gl_bsdf_lanes& __restrict out) {
    const uint32_t n = l.n;
    for (uint32_t i = 0; i < n; ++i) {
        float mu = sample_hg_cosine(g, u1[i]), s = std::sqrt(std::max(0.f, 1.f - mu * mu));
        float c, sn;
        cos_sin_turn(u2[i], c, sn);
        float wx, wy, wz;
        frame_to_world_lanes(-l.dx[i], -l.dy[i], -l.dz[i], s * c, s * sn, mu, wx, wy, wz);
        float inv = -1.f / std::sqrt(wx * wx + wy * wy + wz * wz);
        wx *= inv, wy *= inv, wz *= inv;
        float pdf = henyey_greenstein(g, wx * l.dx[i] + wy * l.dy[i] + wz * l.dz[i]);
        out.ok[i] = pdf > 0.f ? 1 : 0;
        out.wix[i] = wx, out.wiy[i] = wy, out.wiz[i] = wz;
        out.pdf[i] = pdf;
        out.wr[i] = out.wg[i] = out.wb[i] = 1.f;
        out.flags[i] = 0u;
    }
}

} // namespace gilab
