// Mitsuba's `envmap`: a latitude-longitude image of the radiance arriving from infinity, y up
// in its own frame (u = atan2(x, -z) / 2 pi, v = acos(y) / pi), bilinear and periodic in u,
// with rows at the poles, importance-sampled by a bilinear density over its texels, of
// luminance times sin(theta).
#pragma once

#include "model/texture.hpp"

#include <glm/mat3x3.hpp>

#include <vector>

namespace gilab {

class EnvMap {
  public:
    EnvMap(Texture image, float scale, const glm::mat3& to_world);
    // Radiance arriving from world direction d (pointing away from the scene, toward the map).
    Color eval(Vec3 d) const;
    // A direction toward the map with its solid-angle density; false when the map is black.
    bool sample(Vec2 u, Vec3& d, float& pdf) const;
    float pdf(Vec3 d) const;
    Color mean() const { return scale_ * image_.value; } // for the power estimate

  private:
    Color lookup(Vec2 uv) const;
    Texture image_;
    float scale_;
    glm::mat3 to_world_, to_local_;
    // The sampling density: bilinear over vertices at the texels (cols_ periodic in u, vrows_
    // from pole to pole), patches picked by a marginal over patch rows and a conditional per row.
    float vertex(int c, int r) const; // c in [-1, cols_], wrapped
    float patch_mean(int c, int r) const;
    float density_uv(int c, int r, float s, float t) const; // at (s, t) in patch (c, r)
    int cols_ = 0, vrows_ = 0;
    std::vector<float> vertex_;              // luminance * sin(theta), floored
    std::vector<float> cdf_rows_, cdf_cols_; // marginal over patch rows; conditional per row
    float inv_integral_ = 0.f;               // 1 / the integral of the bilinear over uv
};

} // namespace gilab
