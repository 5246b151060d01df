// Cube maps around a point: the six faces' parametrization, and depth cube maps of point-like
// lights for shadow-map visibility of their direct light.
#pragma once

#include "vpl.hpp"

#include <vector>

namespace gilab::vpl {

// Cube-map faces: +x, -x, +y, -y, +z, -z; face coordinates (a, b) in [-1, 1].
inline Vec3 cube_dir(int face, float a, float b) {
    switch (face) {
    case 0:
        return glm::normalize(Vec3(1, b, -a));
    case 1:
        return glm::normalize(Vec3(-1, b, a));
    case 2:
        return glm::normalize(Vec3(a, 1, -b));
    case 3:
        return glm::normalize(Vec3(a, -1, b));
    case 4:
        return glm::normalize(Vec3(a, b, 1));
    default:
        return glm::normalize(Vec3(-a, b, -1));
    }
}
inline void cube_coords(Vec3 d, int& face, float& a, float& b) {
    Vec3 m = glm::abs(d);
    if (m.x >= m.y && m.x >= m.z) {
        face = d.x > 0 ? 0 : 1;
        a = (d.x > 0 ? -d.z : d.z) / m.x;
        b = d.y / m.x;
    } else if (m.y >= m.z) {
        face = d.y > 0 ? 2 : 3;
        a = d.x / m.y;
        b = (d.y > 0 ? -d.z : d.z) / m.y;
    } else {
        face = d.z > 0 ? 4 : 5;
        a = (d.z > 0 ? d.x : -d.x) / m.z;
        b = d.y / m.z;
    }
}

// Depth cube map of a point-like light at `origin`, made by casting rays through the host.
class DepthCube {
  public:
    DepthCube(const Host& host, Vec3 origin, int res, float bias)
        : origin_(origin), res_(res), bias_(bias), depth_(size_t(6) * res * res, kInfinity) {
        for (int face = 0; face < 6; ++face)
            for (int j = 0; j < res; ++j)
                for (int i = 0; i < res; ++i) {
                    float a = (i + 0.5f) / res * 2.f - 1.f, b = (j + 0.5f) / res * 2.f - 1.f;
                    gl_hit hit;
                    if (host.intersect(Ray{origin, cube_dir(face, a, b), 0.f, kInfinity}, hit))
                        depth_[(size_t(face) * res + j) * res + i] = hit.t;
                }
    }
    // Whether x is lit by the light (not farther than the stored depth, plus the bias).
    bool visible(Vec3 x) const {
        Vec3 d = x - origin_;
        float dist = glm::length(d);
        if (!(dist > 0.f)) return true;
        int face;
        float a, b;
        cube_coords(d / dist, face, a, b);
        int i = std::clamp(int((a + 1.f) * 0.5f * res_), 0, res_ - 1);
        int j = std::clamp(int((b + 1.f) * 0.5f * res_), 0, res_ - 1);
        return dist <= depth_[(size_t(face) * res_ + j) * res_ + i] * (1.f + bias_) + 1e-6f * dist;
    }

  private:
    Vec3 origin_;
    int res_;
    float bias_;
    std::vector<float> depth_;
};

} // namespace gilab::vpl
