#include "model/envmap.hpp"

#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace gilab {

namespace {
size_t pick(const float* cdf, size_t n, float u) { // first bin whose upper cdf exceeds u
    size_t i = size_t(std::upper_bound(cdf + 1, cdf + n + 1, u) - (cdf + 1));
    return std::min(i, n - 1);
}
} // namespace

// The density the map is sampled with is bilinear over the same grid as its radiance: its
// vertices are the texels (columns at texel centres, periodic in u; rows from pole to pole),
// each worth its luminance times sin(theta) there, so that the density follows the bilinear
// radiance within every patch rather than a texel's constant (Mitsuba 3 samples its envmap
// this way too). Patches are picked by their integral, a row's first, and a point inside one
// by the linear marginal in v and the linear conditional in u.
EnvMap::EnvMap(Texture image, float scale, const glm::mat3& to_world)
    : image_(std::move(image)), scale_(scale), to_world_(to_world),
      to_local_(glm::inverse(to_world)) {
    cols_ = std::max(1, image_.width);
    // At least 16 patch rows, the texel rows among their vertices (the radiance is linear in v
    // between those, so the finer rows hold the same bilinear radiance): sin(theta) then
    // shapes a small map's density too, instead of a density uniform in v, infinite per solid
    // angle at the poles. A one-row map is constant in v.
    int h = image_.height;
    int patch_rows = h >= 2 ? (h - 1) * std::max(1, (16 + h - 2) / (h - 1)) : 16;
    vrows_ = patch_rows + 1;
    vertex_.assign(size_t(cols_) * vrows_, 0.f);
    double total = 0.0;
    for (int r = 0; r < vrows_; ++r) {
        float v = float(r) / float(patch_rows);
        // sin(theta) a quarter of a row in from the poles, where it is 0: a small map's
        // density still follows its radiance there
        float edge = 0.25f / float(patch_rows);
        float sin_t = std::sin(kPi * std::clamp(v, edge, 1.f - edge));
        for (int c = 0; c < cols_; ++c) {
            float l = std::max(0.f, luminance(lookup({(float(c) + 0.5f) / float(cols_), v})));
            vertex_[size_t(r) * cols_ + c] = l * sin_t;
            total += vertex_[size_t(r) * cols_ + c];
        }
    }
    // a floor keeps every patch samplable: the density is never 0 where the map is not
    float floor = total > 0 ? float(1e-3 * total / (double(cols_) * vrows_)) : 1.f;
    for (float& x : vertex_)
        x += floor;
    cdf_cols_.assign(size_t(cols_ + 1) * patch_rows, 0.f);
    cdf_rows_.assign(size_t(patch_rows) + 1, 0.f);
    std::vector<double> row_sum(size_t(patch_rows), 0.0);
    double sum = 0.0;
    for (int r = 0; r < patch_rows; ++r) {
        float* cdf = &cdf_cols_[size_t(r) * (cols_ + 1)];
        double acc = 0.0;
        for (int c = 0; c < cols_; ++c) {
            acc += patch_mean(c, r);
            cdf[c + 1] = float(acc);
        }
        for (int c = 1; c <= cols_; ++c)
            cdf[c] = float(cdf[c] / acc);
        cdf[cols_] = 1.f;
        row_sum[size_t(r)] = acc;
        sum += acc;
    }
    double acc = 0.0;
    for (int r = 0; r < patch_rows; ++r) {
        acc += row_sum[size_t(r)];
        cdf_rows_[size_t(r) + 1] = float(acc / sum);
    }
    cdf_rows_[size_t(patch_rows)] = 1.f;
    // the density over uv at a point is its bilinear vertex value over the whole integral,
    // which is sum * (patch area = 1 / (cols * patch_rows))
    inv_integral_ = float(double(cols_) * patch_rows / sum);
}

float EnvMap::vertex(int c, int r) const {
    int col = c < 0 ? c + cols_ : (c >= cols_ ? c - cols_ : c); // c is in [-1, cols_]
    return vertex_[size_t(r) * cols_ + size_t(col)];
}

float EnvMap::patch_mean(int c, int r) const {
    return 0.25f * (vertex(c, r) + vertex(c + 1, r) + vertex(c, r + 1) + vertex(c + 1, r + 1));
}

Color EnvMap::lookup(Vec2 uv) const {
    if (image_.is_constant()) return image_.value;
    float W = float(image_.width), H = float(image_.height);
    float x = (uv.x - std::floor(uv.x)) * W - 0.5f;                // texel centres, periodic
    float y = std::clamp(uv.y, 0.f, 1.f) * std::max(H - 1.f, 0.f); // rows at the poles
    int x0 = int(std::floor(x)), y0 = std::min(int(std::floor(y)), image_.height - 1);
    float fx = x - x0, fy = y - y0;
    auto px = [&](int xi, int yi) {
        xi = ((xi % image_.width) + image_.width) % image_.width;
        yi = std::clamp(yi, 0, image_.height - 1);
        return image_.pixels[size_t(yi) * image_.width + xi];
    };
    return (1 - fy) * ((1 - fx) * px(x0, y0) + fx * px(x0 + 1, y0)) +
           fy * ((1 - fx) * px(x0, y0 + 1) + fx * px(x0 + 1, y0 + 1));
}

Color EnvMap::eval(Vec3 d_world) const {
    Vec3 d = to_local_ * d_world;
    // atan2 rather than acos: accurate near the poles, where acos loses the angle
    float theta = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y);
    Vec2 uv(std::atan2(d.x, -d.z) * (0.5f * kInvPi), theta * kInvPi);
    return scale_ * lookup(uv);
}

namespace {
// x in [0, 1) with density proportional to (1 - x) a + x b (a + b > 0), by inversion in the
// form that stays exact as a approaches b.
float sample_linear(float a, float b, float u) {
    float x = u * (a + b) / (a + std::sqrt(std::max(0.f, a * a + u * (b * b - a * a))));
    return std::min(x, 0x1.fffffep-1f);
}
} // namespace

float EnvMap::density_uv(int c, int r, float s, float t) const {
    float bottom = (1.f - s) * vertex(c, r) + s * vertex(c + 1, r);
    float top = (1.f - s) * vertex(c, r + 1) + s * vertex(c + 1, r + 1);
    return ((1.f - t) * bottom + t * top) * inv_integral_;
}

bool EnvMap::sample(Vec2 u, Vec3& d, float& pdf_out) const {
    int patch_rows = vrows_ - 1;
    size_t r = pick(cdf_rows_.data(), size_t(patch_rows), u.y);
    const float* cdf = &cdf_cols_[r * (cols_ + 1)];
    size_t c = pick(cdf, size_t(cols_), u.x);
    // what is left of u.y after the row draws v inside the patch, what is left of u.x u
    float pc = cdf[c + 1] - cdf[c];
    float u_in = pc > 0.f ? std::min((u.x - cdf[c]) / pc, 0x1.fffffep-1f) : 0.5f;
    float pr = cdf_rows_[r + 1] - cdf_rows_[r];
    float v_in = pr > 0.f ? std::min((u.y - cdf_rows_[r]) / pr, 0x1.fffffep-1f) : 0.5f;
    int ci = int(c), ri = int(r);
    float t = sample_linear(vertex(ci, ri) + vertex(ci + 1, ri),
                            vertex(ci, ri + 1) + vertex(ci + 1, ri + 1), v_in);
    float s = sample_linear((1.f - t) * vertex(ci, ri) + t * vertex(ci, ri + 1),
                            (1.f - t) * vertex(ci + 1, ri) + t * vertex(ci + 1, ri + 1), u_in);
    float uu = (float(ci) + 0.5f + s) / float(cols_);
    uu -= std::floor(uu);
    float vv = (float(ri) + t) / float(patch_rows);
    float theta = vv * kPi, phi = uu * 2.f * kPi;
    float sin_t = std::sin(theta);
    if (!(sin_t > 0.f)) return false;
    Vec3 local(std::sin(phi) * sin_t, std::cos(theta), -std::cos(phi) * sin_t);
    d = glm::normalize(to_world_ * local);
    pdf_out = density_uv(ci, ri, s, t) / (2.f * kPi * kPi * sin_t);
    return pdf_out > 0.f;
}

float EnvMap::pdf(Vec3 d_world) const {
    Vec3 d = to_local_ * d_world;
    float u = std::atan2(d.x, -d.z) * (0.5f * kInvPi);
    u -= std::floor(u);
    float rxz = std::sqrt(d.x * d.x + d.z * d.z);
    float theta = std::atan2(rxz, d.y), sin_t = rxz / glm::length(d);
    if (!(sin_t > 0.f)) return 0.f;
    int patch_rows = vrows_ - 1;
    float x = u * float(cols_) - 0.5f, y = theta * kInvPi * float(patch_rows);
    float xf = std::floor(x);
    int c = int(xf), r = std::clamp(int(y), 0, patch_rows - 1);
    float s = std::clamp(x - xf, 0.f, 1.f), t = std::clamp(y - float(r), 0.f, 1.f);
    return density_uv(c, r, s, t) / (2.f * kPi * kPi * sin_t);
}

} // namespace gilab
