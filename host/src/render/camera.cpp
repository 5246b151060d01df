#include "camera.hpp"

#include "util/error.hpp"

#include <cmath>

namespace gilab {

void Camera::setup(const glm::mat4& m, float fov_deg, const std::string& axis, int w, int h) {
    width = w;
    height = h;
    origin = Vec3(m[3]);
    left = glm::normalize(Vec3(m[0]));
    up = glm::normalize(Vec3(m[1]));
    forward = glm::normalize(Vec3(m[2]));
    // Re-orthogonalize: scene matrices carry rounding noise (e.g. 4.37e-8 terms).
    up = glm::normalize(up - glm::dot(up, forward) * forward);
    Vec3 l = glm::cross(up, forward);
    left = glm::dot(l, left) < 0.f ? -l : l; // keep a mirrored frame mirrored
    float aspect = float(w) / float(h);
    float t = std::tan(glm::radians(fov_deg) * 0.5f);
    std::string a = axis;
    if (a == "smaller") a = w < h ? "x" : "y";
    if (a == "larger") a = w > h ? "x" : "y";
    if (a == "x") {
        tan_half_x = t;
        tan_half_y = t / aspect;
    } else if (a == "y") {
        tan_half_y = t;
        tan_half_x = t * aspect;
    } else if (a == "diagonal") {
        float diag = std::sqrt(float(w) * w + float(h) * h);
        tan_half_x = t * float(w) / diag;
        tan_half_y = t * float(h) / diag;
    } else {
        throw Error("fov_axis must be x, y, diagonal, smaller or larger, got '" + axis + "'");
    }
}

Vec3 Camera::direction(float fx, float fy) const {
    float x = (1.f - 2.f * fx / float(width)) * tan_half_x;
    float y = (1.f - 2.f * fy / float(height)) * tan_half_y;
    return glm::normalize(left * x + up * y + forward);
}

bool Camera::project(Vec3 dir, float& fx, float& fy) const {
    float z = glm::dot(dir, forward);
    if (z <= 0.f) return false;
    float x = glm::dot(dir, left) / z, y = glm::dot(dir, up) / z;
    fx = (1.f - x / tan_half_x) * 0.5f * float(width);
    fy = (1.f - y / tan_half_y) * 0.5f * float(height);
    return fx >= 0.f && fx < float(width) && fy >= 0.f && fy < float(height);
}

float Camera::importance(Vec3 dir) const {
    float fx, fy;
    if (!project(dir, fx, fy)) return 0.f;
    float c = glm::dot(dir, forward);
    return 1.f / (image_plane_area() * c * c * c * c);
}

float Camera::pdf_direction(Vec3 dir) const {
    float fx, fy;
    if (!project(dir, fx, fy)) return 0.f;
    float c = glm::dot(dir, forward);
    return 1.f / (image_plane_area() * c * c * c);
}

} // namespace gilab
