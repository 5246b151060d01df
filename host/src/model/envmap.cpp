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

EnvMap::EnvMap(Texture image, float scale, const glm::mat3& to_world)
    : image_(std::move(image)), scale_(scale), to_world_(to_world),
      to_local_(glm::inverse(to_world)) {
    cols_ = std::max(1, image_.width);
    rows_ = std::max(1, image_.height);
    pdf_cells_.assign(size_t(cols_) * rows_, 0.f);
    cdf_cols_.assign(size_t(cols_ + 1) * rows_, 0.f);
    cdf_rows_.assign(size_t(rows_) + 1, 0.f);
    std::vector<double> row_sum(rows_, 0.0);
    double total = 0.0;
    std::vector<double> w(size_t(cols_) * rows_);
    for (int r = 0; r < rows_; ++r) {
        float v0 = float(r) / rows_, v1 = float(r + 1) / rows_;
        double sin_t = std::sin(kPi * (r + 0.5) / rows_);
        for (int c = 0; c < cols_; ++c) {
            float u0 = float(c) / cols_, u1 = float(c + 1) / cols_;
            // the bilinear radiance peaks at a corner, an edge's middle or the centre
            float peak = 0.f;
            for (float du : {0.f, 0.5f, 1.f})
                for (float dv : {0.f, 0.5f, 1.f})
                    peak = std::max(peak,
                                    luminance(lookup({u0 + du * (u1 - u0), v0 + dv * (v1 - v0)})));
            w[size_t(r) * cols_ + c] = std::max(0.f, peak) * sin_t;
            total += w[size_t(r) * cols_ + c];
        }
    }
    // a floor keeps every cell samplable: the density is never 0 where the map is not
    double floor = total > 0 ? 1e-3 * total / (double(cols_) * rows_) : 1.0;
    total = 0.0;
    for (double& x : w) {
        x += floor;
        total += x;
    }
    for (int r = 0; r < rows_; ++r) {
        double run = 0.0;
        float* cdf = &cdf_cols_[size_t(r) * (cols_ + 1)];
        for (int c = 0; c < cols_; ++c)
            run += w[size_t(r) * cols_ + c];
        row_sum[r] = run;
        double acc = 0.0;
        for (int c = 0; c < cols_; ++c) {
            acc += w[size_t(r) * cols_ + c];
            cdf[c + 1] = float(acc / run);
            pdf_cells_[size_t(r) * cols_ + c] =
                float(w[size_t(r) * cols_ + c] / total * double(cols_) * rows_);
        }
        cdf[cols_] = 1.f;
    }
    double acc = 0.0;
    for (int r = 0; r < rows_; ++r) {
        acc += row_sum[r];
        cdf_rows_[r + 1] = float(acc / total);
    }
    cdf_rows_[rows_] = 1.f;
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

bool EnvMap::sample(Vec2 u, Vec3& d, float& pdf_out) const {
    size_t r = pick(cdf_rows_.data(), size_t(rows_), u.y);
    float pr = cdf_rows_[r + 1] - cdf_rows_[r];
    float v_in = pr > 0.f ? std::min((u.y - cdf_rows_[r]) / pr, 0x1.fffffep-1f) : 0.5f;
    const float* cdf = &cdf_cols_[r * (cols_ + 1)];
    size_t c = pick(cdf, size_t(cols_), u.x);
    float pc = cdf[c + 1] - cdf[c];
    float u_in = pc > 0.f ? std::min((u.x - cdf[c]) / pc, 0x1.fffffep-1f) : 0.5f;
    Vec2 uv((float(c) + u_in) / cols_, (float(r) + v_in) / rows_);
    float theta = uv.y * kPi, phi = uv.x * 2.f * kPi;
    float sin_t = std::sin(theta);
    if (!(sin_t > 0.f)) return false;
    Vec3 local(std::sin(phi) * sin_t, std::cos(theta), -std::cos(phi) * sin_t);
    d = glm::normalize(to_world_ * local);
    pdf_out = pdf_cells_[r * cols_ + c] / (2.f * kPi * kPi * sin_t);
    return pdf_out > 0.f;
}

float EnvMap::pdf(Vec3 d_world) const {
    Vec3 d = to_local_ * d_world;
    float u = std::atan2(d.x, -d.z) * (0.5f * kInvPi);
    u -= std::floor(u);
    float rxz = std::sqrt(d.x * d.x + d.z * d.z);
    float theta = std::atan2(rxz, d.y), sin_t = rxz / glm::length(d);
    if (!(sin_t > 0.f)) return 0.f;
    int c = std::min(int(u * cols_), cols_ - 1),
        r = std::min(int(theta * kInvPi * rows_), rows_ - 1);
    return pdf_cells_[size_t(r) * cols_ + c] / (2.f * kPi * kPi * sin_t);
}

} // namespace gilab
