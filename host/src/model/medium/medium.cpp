#include "model/medium/medium.hpp"

namespace gilab {

namespace {

// The channel arithmetic of the tracking loops, for a colour or one grey value.
float mean(Color c) { return (c.x + c.y + c.z) * (1.f / 3.f); }
float mean(float v) { return v; }
float max_of(Color c) { return max_component(c); }
float max_of(float v) { return v; }
Color not_negative(Color c) { return glm::max(c, Color(0.f)); }
float not_negative(float v) { return std::max(v, 0.f); }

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
    grey_ = false;
    if (!sigma_t.grid) {
        Color c = sigma_t.constant;
        spectral_ = c.x != c.y || c.y != c.z;
    } else if (sigma_t.grid->channels == 3) {
        const std::vector<float>& v = sigma_t.grid->values;
        for (size_t i = 0; i + 2 < v.size() && !spectral_; i += 3)
            spectral_ = v[i] != v[i + 1] || v[i + 1] != v[i + 2];
    }
    if (kind == Kind::Homogeneous) return; // sampled in closed form: no majorant
    grey_ = !spectral_ && (!sigma_t.grid || sigma_t.grid->channels == 1);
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
    // 1 / d once: the clip and the traversal multiply by it (six divisions were a tenth of
    // the tracking's time)
    Vec3 inv;
    float t0 = tmin, t1 = tmax;
    for (int a = 0; a < 3; ++a) {
        if (ld[a] == 0.f) {
            if (lo[a] < 0.f || lo[a] > 1.f) return;
            inv[a] = 0.f;
            continue;
        }
        inv[a] = 1.f / ld[a];
        float ta = -lo[a] * inv[a], tb = (1.f - lo[a]) * inv[a];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
    }
    if (!(t1 > t0)) return;
    if (cell_major_.size() == 1) {
        visit(t0, t1, cell_major_[0]);
        return;
    }
    // Amanatides and Woo's traversal of the majorant cells, its state in registers: the next
    // face's t on each axis, the index step across it, and the cells left before the grid ends
    Vec3 n(cells_);
    Vec3 start = glm::clamp((lo + t0 * ld) * n, Vec3(0.f), n - 1e-3f);
    glm::ivec3 cell = glm::ivec3(glm::floor(start));
    const glm::ivec3 stride(1, cells_.x, cells_.x * cells_.y);
    float t_next[3], t_delta[3];
    int jump[3], left[3];
    for (int a = 0; a < 3; ++a) {
        float per_cell = inv[a] / n[a]; // t per cell along the axis, signed
        int step = ld[a] > 0.f ? 1 : (ld[a] < 0.f ? -1 : 0);
        float face = float(cell[a] + (step > 0 ? 1 : 0));
        t_delta[a] = step != 0 ? std::abs(per_cell) : kInfinity;
        t_next[a] = step != 0 ? t0 + (face - start[a]) * per_cell : kInfinity;
        jump[a] = step * stride[a];
        left[a] = step > 0 ? cells_[a] - 1 - cell[a] : (step < 0 ? cell[a] : 1 << 30);
    }
    float tx = t_next[0], ty = t_next[1], tz = t_next[2];
    int lx = left[0], ly = left[1], lz = left[2];
    int index = cell.x + cell.y * stride.y + cell.z * stride.z;
    float t = t0;
    while (t < t1) {
        float face = std::min(tx, std::min(ty, tz));
        float end = std::min(face, t1);
        if (end > t && !visit(t, end, cell_major_[size_t(index)])) return;
        t = end;
        // across the first face, without branches (which axis it is is a coin toss)
        int ax = tx == face ? 1 : 0, ay = (1 - ax) & (ty == face ? 1 : 0), az = 1 - ax - ay;
        index += ax * jump[0] + ay * jump[1] + az * jump[2];
        lx -= ax, ly -= ay, lz -= az;
        if ((lx | ly | lz) < 0) return;
        tx += ax ? t_delta[0] : 0.f;
        ty += ay ? t_delta[1] : 0.f;
        tz += az ? t_delta[2] : 0.f;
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
    if (grey_)
        return delta_track<float>(o, d, tmin, tmax, rng, [this](Vec3 u) { return sigma_grey(u); });
    return delta_track<Color>(o, d, tmin, tmax, rng, [this](Vec3 u) { return sigma_t_local(u); });
}

// Delta tracking with null collisions: a tentative collision at the majorant's rate is real
// with probability mean(sigma_t) / majorant. S: float where sigma_t is grey (one lookup, no
// colour arithmetic), else Color.
template <class S, class Sigma>
MediumEvent Medium::delta_track(Vec3 o, Vec3 d, float tmin, float tmax, MediumRng& rng,
                                Sigma&& sigma) const {
    MediumEvent ev;
    // the optical depth to the next tentative collision, drawn at the first cell (most rays
    // miss the region); a flag, not a sign: rounding may leave a carried depth a hair below 0
    float tau = 0.f;
    bool drawn = false;
    S w(1.f);
    int collisions = 0;
    LocalRay lr = local(o, d);
    march(lr, tmin, tmax, [&](float t0, float t1, float m) {
        if (!drawn) tau = -log_uniform(rng), drawn = true;
        while (m > 0.f) {
            if (++collisions > kMaxCollisions) {
                w = S(0.f);
                return false;
            }
            float t = t0 + tau / m;
            if (!(t < t1)) {
                tau -= m * (t1 - t0);
                return true;
            }
            S st = sigma(lr.o + t * lr.d);
            float p_real = std::clamp(mean(st) / m, 0.f, 1.f);
            if (rng() < p_real) {
                ev.scattered = true;
                ev.t = t;
                ev.weight = Color(w * st / mean(st)) * albedo.eval(o + t * d);
                return false;
            }
            w *= not_negative(S(m) - st) / (m * (1.f - p_real));
            t0 = t;
            tau = -log_uniform(rng);
        }
        return true;
    });
    if (!ev.scattered) {
        ev.t = tmax;
        ev.weight = Color(w);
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
    if (grey_)
        return Color(
            ratio_track<float>(o, d, tmin, tmax, rng, [this](Vec3 u) { return sigma_grey(u); }));
    return ratio_track<Color>(o, d, tmin, tmax, rng, [this](Vec3 u) { return sigma_t_local(u); });
}

// Ratio tracking: the product of the null fractions at tentative collisions. The optical depth
// to the next one carries over from cell to cell (the exponential is memoryless): one
// logarithm a collision, not one a cell (most cells of a shadow ray see none).
template <class S, class Sigma>
S Medium::ratio_track(Vec3 o, Vec3 d, float tmin, float tmax, MediumRng& rng, Sigma&& sigma) const {
    S tr(1.f);
    int collisions = 0;
    float tau = 0.f; // drawn at the first cell, as in delta_track
    bool drawn = false;
    LocalRay lr = local(o, d);
    march(lr, tmin, tmax, [&](float t0, float t1, float m) {
        if (!drawn) tau = -log_uniform(rng), drawn = true;
        while (m > 0.f) {
            float t = t0 + tau / m;
            if (!(t < t1)) {
                tau -= m * (t1 - t0);
                return true;
            }
            if (++collisions > kMaxCollisions) {
                tr = S(0.f);
                return false;
            }
            tr *= not_negative(S(m) - sigma(lr.o + t * lr.d)) / m;
            float big = max_of(tr);
            if (big < 0.1f) { // Russian roulette on what is left
                if (rng() >= big) {
                    tr = S(0.f);
                    return false;
                }
                tr /= big;
            }
            t0 = t;
            tau = -log_uniform(rng);
        }
        return true;
    });
    return tr;
}

} // namespace gilab
