#include "model/medium/medium.hpp"

namespace gilab {

namespace {

float mean(Color c) { return (c.x + c.y + c.z) * (1.f / 3.f); }

// 1 - u for a uniform u in [0, 1), in (0, 1]: exact, as the host's numbers are multiples of
// 2^-24, so that its logf serves for log1pf (which costs twice as much).
float one_minus_uniform(MediumRng& rng) { return 1.f - std::min(rng(), 0x1.fffffep-1f); }
// log(1 - u): minus a unit exponential.
float log_uniform(MediumRng& rng) { return std::log(one_minus_uniform(rng)); }

// Majorants are a hair above the largest value: interpolation rounding never exceeds them.
constexpr float kMajorantMargin = 1.0001f;
// Tentative collisions one tracking call may take: a ray through a cell whose majorant is
// absurd (sigma_t of 1e30 beside thin smoke) is taken as absorbed there rather than hang.
constexpr int kMaxCollisions = 1 << 20;

} // namespace

void Medium::prepare() {
    spectral_ = false;
    if (!sigma_t.grid) {
        Color c = sigma_t.constant;
        spectral_ = c.x != c.y || c.y != c.z;
    } else if (sigma_t.grid->channels == 3) {
        const std::vector<float>& v = sigma_t.grid->values;
        for (size_t i = 0; i + 2 < v.size() && !spectral_; i += 3)
            spectral_ = v[i] != v[i + 1] || v[i + 1] != v[i + 2];
    }
    if (kind == Kind::Homogeneous) return; // sampled in closed form: no majorant
    if (!sigma_t.grid) {
        cells_ = glm::ivec3(1);
        cell_major_.assign(1, scale * max_component(sigma_t.constant) * kMajorantMargin);
        return;
    }
    // about eight voxels a cell, at most 32 cells an axis: in the peer smoke (48^3) the cell
    // walk costs more than the null collisions that finer cells save (4 voxels: 5 % slower)
    const VoxelGrid& g = *sigma_t.grid;
    cells_ = glm::clamp((g.res + 7) / 8, glm::ivec3(1), glm::ivec3(32));
    cell_major_.resize(size_t(cells_.x) * cells_.y * cells_.z);
    Vec3 size = 1.f / Vec3(cells_);
    for (int z = 0; z < cells_.z; ++z)
        for (int y = 0; y < cells_.y; ++y)
            for (int x = 0; x < cells_.x; ++x) {
                Vec3 lo = Vec3(x, y, z) * size;
                cell_major_[(size_t(z) * cells_.y + y) * cells_.x + x] =
                    scale * g.max_over(lo, lo + size) * kMajorantMargin;
            }
}

template <class F> void Medium::march(const LocalRay& r, float tmin, float tmax, F&& visit) const {
    const Vec3 &lo = r.o, &ld = r.d;
    float t0 = tmin, t1 = tmax;
    for (int a = 0; a < 3; ++a) {
        if (ld[a] == 0.f) {
            if (lo[a] < 0.f || lo[a] > 1.f) return;
            continue;
        }
        float ta = (0.f - lo[a]) / ld[a], tb = (1.f - lo[a]) / ld[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    if (!(t1 > t0)) return;
    if (cell_major_.size() == 1) {
        visit(t0, t1, cell_major_[0]);
        return;
    }
    // Amanatides and Woo's traversal of the majorant cells
    Vec3 n(cells_);
    Vec3 start = glm::clamp((lo + t0 * ld) * n, Vec3(0.f), n - 1e-3f);
    glm::ivec3 cell = glm::ivec3(glm::floor(start));
    glm::ivec3 step;
    Vec3 t_next, t_delta;
    for (int a = 0; a < 3; ++a) {
        float da = ld[a] * n[a];
        if (da > 0.f) {
            step[a] = 1;
            t_delta[a] = 1.f / da;
            t_next[a] = t0 + (float(cell[a] + 1) - start[a]) / da;
        } else if (da < 0.f) {
            step[a] = -1;
            t_delta[a] = -1.f / da;
            t_next[a] = t0 + (float(cell[a]) - start[a]) / da;
        } else {
            step[a] = 0;
            t_delta[a] = kInfinity;
            t_next[a] = kInfinity;
        }
    }
    float t = t0;
    while (t < t1) {
        int a = t_next.x < t_next.y ? (t_next.x < t_next.z ? 0 : 2) : (t_next.y < t_next.z ? 1 : 2);
        float end = std::min(t_next[a], t1);
        float m = cell_major_[(size_t(cell.z) * cells_.y + cell.y) * cells_.x + cell.x];
        if (end > t && !visit(t, end, m)) return;
        t = end;
        cell[a] += step[a];
        if (cell[a] < 0 || cell[a] >= cells_[a]) return;
        t_next[a] += t_delta[a];
    }
}

MediumEvent Medium::sample(Vec3 o, Vec3 d, float tmin, float tmax, MediumRng& rng) const {
    MediumEvent ev;
    if (kind == Kind::Homogeneous && !spectral_) { // the exponential, drawn exactly
        float st = scale * sigma_t.constant.x;
        float one_minus_u = one_minus_uniform(rng); // exp(-st (t - tmin))
        float t = tmin - std::log(one_minus_u) / st;
        if (st > 0.f && t < tmax) {
            ev.scattered = true;
            ev.t = t;
            ev.weight = albedo.eval(o + t * d);
            ev.pdf = st * one_minus_u;
        } else {
            ev.t = tmax;
            ev.pdf = std::isfinite(tmax) ? std::exp(-st * (tmax - tmin)) : 0.f;
        }
        return ev;
    }
    if (kind ==
        Kind::Homogeneous) { // chromatic: spectral MIS over the three channels' exponentials
        Color st = scale * sigma_t.constant;
        float sc = st[std::min(int(rng() * 3.f), 2)];
        float t = tmin - log_uniform(rng) / sc;
        if (sc > 0.f && t < tmax) {
            Color tr = glm::exp(-st * (t - tmin));
            ev.scattered = true;
            ev.t = t;
            ev.pdf = mean(st * tr);
            ev.weight = tr * st * albedo.eval(o + t * d) / ev.pdf;
        } else {
            Color tr = transmittance(o, d, tmin, tmax, rng);
            ev.t = tmax;
            ev.pdf = mean(tr);
            ev.weight = ev.pdf > 0.f ? tr / ev.pdf : Color(0.f);
        }
        return ev;
    }
    // delta tracking with null collisions: a tentative collision at the majorant's rate is
    // real with probability mean(sigma_t) / majorant
    float tau = -log_uniform(rng);
    Color w(1.f);
    int collisions = 0;
    LocalRay lr = local(o, d);
    march(lr, tmin, tmax, [&](float t0, float t1, float m) {
        while (m > 0.f) {
            if (++collisions > kMaxCollisions) {
                w = Color(0.f);
                return false;
            }
            float t = t0 + tau / m;
            if (!(t < t1)) {
                tau -= m * (t1 - t0);
                return true;
            }
            Color st = sigma_t_local(lr.o + t * lr.d);
            float p_real = std::clamp(mean(st) / m, 0.f, 1.f);
            if (rng() < p_real) {
                ev.scattered = true;
                ev.t = t;
                ev.weight = w * st * albedo.eval(o + t * d) / mean(st);
                return false;
            }
            w *= glm::max(Color(m) - st, Color(0.f)) / (m * (1.f - p_real));
            t0 = t;
            tau = -log_uniform(rng);
        }
        return true;
    });
    if (!ev.scattered) {
        ev.t = tmax;
        ev.weight = w;
    }
    return ev;
}

Color Medium::transmittance(Vec3 o, Vec3 d, float tmin, float tmax, MediumRng& rng) const {
    if (kind == Kind::Homogeneous) {
        if (!(tmax > tmin)) return Color(1.f);
        Color st = scale * sigma_t.constant;
        if (!std::isfinite(tmax))
            return {st.x > 0.f ? 0.f : 1.f, st.y > 0.f ? 0.f : 1.f, st.z > 0.f ? 0.f : 1.f};
        if (!spectral_) return Color(std::exp(-st.x * (tmax - tmin))); // one exponential
        return glm::exp(-st * (tmax - tmin));
    }
    // ratio tracking: the product of the null fractions at tentative collisions
    Color tr(1.f);
    int collisions = 0;
    LocalRay lr = local(o, d);
    march(lr, tmin, tmax, [&](float t0, float t1, float m) {
        if (!(m > 0.f)) return true;
        for (float t = t0 - log_uniform(rng) / m; t < t1; t -= log_uniform(rng) / m) {
            if (++collisions > kMaxCollisions) {
                tr = Color(0.f);
                return false;
            }
            tr *= glm::max(Color(m) - sigma_t_local(lr.o + t * lr.d), Color(0.f)) / m;
            float big = max_component(tr);
            if (big < 0.1f) { // Russian roulette on what is left
                if (rng() >= big) {
                    tr = Color(0.f);
                    return false;
                }
                tr /= big;
            }
        }
        return true;
    });
    return tr;
}

} // namespace gilab
