#include "camera.hpp"

#include "util/error.hpp"

#include <gilab/gilab_api.h>
#include <gilab/sampling.hpp>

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

void Camera::setup_orthographic(const glm::mat4& m, int w, int h) {
    setup(m, 90.f, "x", w, h); // the frame
    kind = Kind::Orthographic;
    half_width = glm::length(Vec3(m[0]));
    half_height = glm::length(Vec3(m[1])) * float(h) / float(w);
    near_offset = near_clip * glm::length(Vec3(m[2]));
}

void Camera::ray(float fx, float fy, Vec2 u, Vec3& org, Vec3& dir, float& t0, float& t1) const {
    float x = 1.f - 2.f * fx / float(width), y = 1.f - 2.f * fy / float(height);
    switch (kind) {
    case Kind::Perspective:
        org = origin;
        dir = direction(fx, fy);
        break;
    case Kind::ThinLens: {
        // through the point of the focus plane that the pinhole would see, from the lens
        Vec3 focus =
            origin + focus_distance * (left * (x * tan_half_x) + up * (y * tan_half_y) + forward);
        Vec2 d = lens_radius * square_to_uniform_disk_concentric(u);
        org = origin + left * d.x + up * d.y;
        dir = glm::normalize(focus - org);
        break;
    }
    case Kind::Orthographic:
        org = origin + left * (x * half_width) + up * (y * half_height) + forward * near_offset;
        dir = forward;
        t0 = 0.f;
        t1 = far_clip - near_clip;
        return;
    }
    t0 = tmin(dir);
    t1 = tmax(dir);
}

bool Camera::sample_toward(Vec3 ref, Vec2 u, SensorSample& out) const {
    if (kind == Kind::Orthographic) return false; // a point sees it along one direction only
    Vec3 at = origin;
    if (kind == Kind::ThinLens) {
        Vec2 d = lens_radius * square_to_uniform_disk_concentric(u);
        at = origin + left * d.x + up * d.y;
    }
    Vec3 d = at - ref;
    float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.f)) return false;
    float dist = std::sqrt(dist2);
    Vec3 wi = d / dist;
    float cos_cam = glm::dot(-wi, forward);
    if (!(cos_cam > 0.f)) return false;
    // where the ray from `at` toward ref crosses the film: through its focus-plane point
    Vec3 seen = kind == Kind::ThinLens ? at - wi * (focus_distance / cos_cam) - origin : -wi;
    if (!project(seen, out.fx, out.fy)) return false;
    float depth = glm::dot(-d, forward);
    if (depth < near_clip || depth > far_clip) return false;
    out.at = at;
    out.wi = wi;
    out.dist = dist;
    // Both lenses: We = 1 / (lens area * A cos^4), pdf = dist^2 / (lens area * cos), so the
    // weight is the pinhole's 1 / (A cos^3 dist^2).
    float lens_area = kind == Kind::ThinLens ? kPi * lens_radius * lens_radius : 1.f;
    out.pdf = dist2 / (lens_area * cos_cam);
    out.weight = 1.f / (image_plane_area() * cos_cam * cos_cam * cos_cam * dist2);
    return true;
}

void Camera::pdf(Vec3 org, Vec3 dir, float& pdf_pos, float& pdf_dir) const {
    pdf_pos = pdf_dir = 0.f;
    float c = glm::dot(dir, forward);
    if (!(c > 0.f)) return;
    float fx, fy;
    switch (kind) {
    case Kind::Perspective:
        pdf_pos = 1.f;
        pdf_dir = pdf_direction(dir);
        return;
    case Kind::ThinLens:
        if (!project(org + dir * (focus_distance / c) - origin, fx, fy)) return;
        pdf_pos = 1.f / (kPi * lens_radius * lens_radius);
        pdf_dir = 1.f / (image_plane_area() * c * c * c);
        return;
    case Kind::Orthographic: {
        Vec3 local = org - origin;
        fx = (1.f - glm::dot(local, left) / half_width) * 0.5f * float(width);
        fy = (1.f - glm::dot(local, up) / half_height) * 0.5f * float(height);
        if (c < 1.f - 1e-5f || fx < 0.f || fx >= float(width) || fy < 0.f || fy >= float(height))
            return;
        pdf_pos = 1.f / (4.f * half_width * half_height);
        pdf_dir = 1.f;
        return;
    }
    }
}

uint32_t Camera::flags() const {
    switch (kind) {
    case Kind::Perspective:
        return GL_SENSOR_DELTA_POSITION;
    case Kind::Orthographic:
        return GL_SENSOR_DELTA_DIRECTION;
    default:
        return 0u;
    }
}

} // namespace gilab
