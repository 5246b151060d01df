#include "model/sdf_grid.hpp"

#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace gilab {

glm::ivec3 SdfGrid::voxel_of(uint32_t index) const {
    int nx = res.x - 1, ny = res.y - 1;
    int x = int(index % uint32_t(nx)), rest = int(index / uint32_t(nx));
    return {x, rest % ny, rest / ny};
}

float SdfGrid::eval(Vec3 p) const {
    Vec3 q = glm::clamp(p, Vec3(0.f), Vec3(1.f)) * Vec3(res - 1);
    glm::ivec3 i = glm::min(glm::ivec3(q), res - 2);
    Vec3 f = q - Vec3(i);
    auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
    float c00 = lerp(at(i.x, i.y, i.z), at(i.x + 1, i.y, i.z), f.x);
    float c10 = lerp(at(i.x, i.y + 1, i.z), at(i.x + 1, i.y + 1, i.z), f.x);
    float c01 = lerp(at(i.x, i.y, i.z + 1), at(i.x + 1, i.y, i.z + 1), f.x);
    float c11 = lerp(at(i.x, i.y + 1, i.z + 1), at(i.x + 1, i.y + 1, i.z + 1), f.x);
    return lerp(lerp(c00, c10, f.y), lerp(c01, c11, f.y), f.z);
}

// The interpolant is linear along each axis within a voxel: its partial derivative there is
// the difference across the voxel's two faces through p, over the voxel's size.
Vec3 SdfGrid::voxel_gradient(Vec3 p, glm::ivec3 v) const {
    Vec3 size = 1.f / Vec3(res - 1), lo = Vec3(v) * size, g;
    for (int a = 0; a < 3; ++a) {
        Vec3 p0 = p, p1 = p;
        p0[a] = lo[a];
        p1[a] = lo[a] + size[a];
        g[a] = (eval(p1) - eval(p0)) / size[a];
    }
    return g;
}

namespace {
Vec3 world_normal(const SdfGrid& g, Vec3 n) {
    Vec3 w = glm::transpose(glm::mat3(g.from_world)) * n;
    float len = glm::length(w);
    return len > 0.f ? w / len : Vec3(0.f, 0.f, 1.f);
}
Vec3 unit_or_zero(Vec3 v) {
    float len = glm::length(v);
    return len > 0.f ? v / len : Vec3(0.f);
}
} // namespace

Vec3 SdfGrid::geometric_normal(Vec3 p) const {
    Vec3 q = glm::clamp(p, Vec3(0.f), Vec3(1.f)) * Vec3(res - 1);
    return world_normal(*this, voxel_gradient(p, glm::min(glm::ivec3(q), res - 2)));
}

// Mitsuba's smooth normals (after Hansson-Soederlund et al. 2022): the unit gradients of the
// eight voxels around the grid point nearest p, blended trilinearly by p's offset from it;
// voxels below the grid are left out, and an axis whose voxels on one side are all out is
// weighted wholly to the other side.
Vec3 SdfGrid::normal(Vec3 p) const {
    if (!smooth_normals) return geometric_normal(p);
    Vec3 scaled = p * Vec3(res - 1);
    glm::ivec3 nearest(glm::round(scaled));
    glm::ivec3 base = nearest - 1;
    Vec3 n[8];
    bool in[8];
    for (int c = 0; c < 8; ++c) {
        glm::ivec3 v = base + glm::ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
        in[c] = v.x >= 0 && v.y >= 0 && v.z >= 0;
        n[c] = in[c] ? unit_or_zero(voxel_gradient(p, v)) : Vec3(0.f);
    }
    Vec3 w = scaled - Vec3(nearest) + 0.5f;
    for (int a = 0; a < 3; ++a) {
        bool low_in = false, high_in = false;
        for (int c = 0; c < 8; ++c)
            ((c >> a) & 1 ? high_in : low_in) |= in[c];
        if (!low_in) w[a] = 1.f;
        if (!high_in) w[a] = 0.f;
    }
    Vec3 sum(0.f);
    for (int c = 0; c < 8; ++c)
        sum += n[c] * ((c & 1 ? w.x : 1.f - w.x) * ((c >> 1) & 1 ? w.y : 1.f - w.y) *
                       ((c >> 2) & 1 ? w.z : 1.f - w.z));
    return glm::length(sum) > 0.f ? world_normal(*this, sum) : geometric_normal(p);
}

float SdfGrid::voxel_extent() const {
    glm::mat3 m(to_world);
    return std::max({glm::length(m[0]) / float(res.x - 1), glm::length(m[1]) / float(res.y - 1),
                     glm::length(m[2]) / float(res.z - 1)});
}

void find_surface_voxels(SdfGrid& g) {
    g.voxels.clear();
    for (int z = 0; z + 1 < g.res.z; ++z)
        for (int y = 0; y + 1 < g.res.y; ++y)
            for (int x = 0; x + 1 < g.res.x; ++x) {
                bool pos = true, neg = true;
                for (int c = 0; c < 8; ++c) {
                    float s = g.at(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
                    pos = pos && s > 0.f;
                    neg = neg && s < 0.f;
                }
                if (!pos && !neg)
                    g.voxels.push_back(
                        uint32_t(x + (y + size_t(z) * (g.res.y - 1)) * (g.res.x - 1)));
            }
}

float sdf_voxel_hit(const SdfGrid& g, uint32_t index, Vec3 o, Vec3 d, float t0, float t1) {
    glm::ivec3 v = g.voxel_of(index);
    // the ray in the voxel's own coordinates, [0, 1]^3
    glm::dvec3 scale(g.res - 1), od = glm::dvec3(o) * scale - glm::dvec3(v),
                                 dd = glm::dvec3(d) * scale;
    double lo = t0, hi = t1;
    for (int a = 0; a < 3; ++a) {
        if (dd[a] == 0.0) {
            if (od[a] < 0.0 || od[a] > 1.0) return -1.f;
            continue;
        }
        double ta = -od[a] / dd[a], tb = (1.0 - od[a]) / dd[a];
        if (ta > tb) std::swap(ta, tb);
        lo = std::max(lo, ta);
        hi = std::min(hi, tb);
    }
    if (!(lo <= hi)) return -1.f;
    double s[8];
    for (int c = 0; c < 8; ++c)
        s[c] = g.at(v.x + (c & 1), v.y + ((c >> 1) & 1), v.z + ((c >> 2) & 1));
    // F(x, y, z) = a + b x + c y + d z + e xy + f xz + h yz + k xyz, then along the ray: a cubic
    double a = s[0], b = s[1] - s[0], c = s[2] - s[0], dz = s[4] - s[0];
    double e = s[3] - s[2] - s[1] + s[0], f = s[5] - s[4] - s[1] + s[0];
    double h = s[6] - s[4] - s[2] + s[0];
    double k = s[7] - s[6] - s[5] - s[3] + s[1] + s[2] + s[4] - s[0];
    double ox = od.x, oy = od.y, oz = od.z, dx = dd.x, dy = dd.y, dzz = dd.z;
    double c0 =
        a + b * ox + c * oy + dz * oz + e * ox * oy + f * ox * oz + h * oy * oz + k * ox * oy * oz;
    double c1 = b * dx + c * dy + dz * dzz + e * (ox * dy + oy * dx) + f * (ox * dzz + oz * dx) +
                h * (oy * dzz + oz * dy) + k * (ox * oy * dzz + ox * dy * oz + oy * dx * oz);
    double c2 = e * dx * dy + f * dx * dzz + h * dy * dzz +
                k * (ox * dy * dzz + oy * dx * dzz + oz * dx * dy);
    double c3 = k * dx * dy * dzz;
    auto F = [&](double t) { return ((c3 * t + c2) * t + c1) * t + c0; };
    // split [lo, hi] where the cubic turns, and take the first piece whose ends differ in sign
    double cuts[4] = {lo, hi, hi, hi};
    int n = 1;
    double qa = 3 * c3, qb = 2 * c2, qc = c1;
    if (qa != 0.0) {
        double disc = qb * qb - 4 * qa * qc;
        if (disc > 0) {
            double r = std::sqrt(disc), q = -0.5 * (qb + std::copysign(r, qb));
            double r0 = q / qa, r1 = q != 0.0 ? qc / q : r0;
            if (r0 > r1) std::swap(r0, r1);
            for (double root : {r0, r1})
                if (root > lo && root < hi) cuts[n++] = root;
        }
    } else if (qb != 0.0) {
        double root = -qc / qb;
        if (root > lo && root < hi) cuts[n++] = root;
    }
    cuts[n++] = hi;
    for (int i = 0; i + 1 < n; ++i) {
        double ta = cuts[i], tb = cuts[i + 1], fa = F(ta), fb = F(tb);
        if (fa == 0.0) return float(ta);
        if (fa * fb > 0.0) continue;
        // bisection to double precision: about 60 halvings at most
        for (int it = 0; it < 80 && tb - ta > 1e-12 * std::max(1.0, std::abs(tb)); ++it) {
            double tm = 0.5 * (ta + tb), fm = F(tm);
            if ((fm < 0.0) == (fa < 0.0)) {
                ta = tm;
                fa = fm;
            } else {
                tb = tm;
            }
        }
        return float(0.5 * (ta + tb));
    }
    return -1.f;
}

void sdf_voxel_bounds(const SdfGrid& g, uint32_t index, Vec3& lo, Vec3& hi) {
    glm::ivec3 v = g.voxel_of(index);
    Vec3 size = 1.f / Vec3(g.res - 1);
    lo = Vec3(kInfinity);
    hi = Vec3(-kInfinity);
    for (int c = 0; c < 8; ++c) {
        Vec3 p = (Vec3(v) + Vec3(float(c & 1), float((c >> 1) & 1), float((c >> 2) & 1))) * size;
        Vec3 w = Vec3(g.to_world * glm::vec4(p, 1.f));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
    Vec3 pad = 1e-5f * (glm::abs(lo) + glm::abs(hi) + (hi - lo)); // the corners' rounding
    lo -= pad;
    hi += pad;
}

} // namespace gilab
