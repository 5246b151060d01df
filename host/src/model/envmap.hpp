// Mitsuba's `envmap`: a latitude-longitude image of the radiance arriving from infinity, y up
// in its own frame (u = atan2(x, -z) / 2 pi, v = acos(y) / pi), bilinear and periodic in u,
// with rows at the poles, importance-sampled by luminance times sin(theta).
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
    int cols_ = 0, rows_ = 0;                // the sampling grid over uv
    std::vector<float> cdf_rows_, cdf_cols_; // marginal over rows; conditional per row
    std::vector<float> pdf_cells_;           // density over uv per cell (integrates to 1)
};

} // namespace gilab
