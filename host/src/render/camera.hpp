// Pinhole perspective camera (Mitsuba's `perspective`): looks along +z of to_world; raster x
// grows toward local -x (Mitsuba's convention, so lookat's "left" is the image's left).
#pragma once

#include <gilab/math.hpp>
#include <glm/mat4x4.hpp>

#include <string>

namespace gilab {

struct Camera {
    Vec3 origin{0.f};
    Vec3 left{1, 0, 0}, up{0, 1, 0}, forward{0, 0, 1}; // orthonormal world frame
    float tan_half_x = 1.f, tan_half_y = 1.f;          // half-extent of the image plane at z = 1
    float near_clip = 1e-2f, far_clip = 1e4f;
    int width = 1, height = 1;

    // fov in degrees along fov_axis: x, y, diagonal, smaller, larger.
    void setup(const glm::mat4& to_world, float fov_deg, const std::string& fov_axis, int w, int h);

    // Unit direction through raster position (fx, fy), with clip distances along it.
    Vec3 direction(float fx, float fy) const;
    float tmin(Vec3 dir) const { return near_clip / glm::dot(dir, forward); }
    float tmax(Vec3 dir) const { return far_clip / glm::dot(dir, forward); }

    // Raster position of a world direction leaving the camera; false outside the image.
    bool project(Vec3 dir, float& fx, float& fy) const;
    // Importance, normalized over the image plane: We = 1 / (A cos^4), A = 4 tan_x tan_y.
    float importance(Vec3 dir) const;
    float pdf_direction(Vec3 dir) const; // solid-angle pdf of camera rays: 1 / (A cos^3)
    float image_plane_area() const { return 4.f * tan_half_x * tan_half_y; }
};

} // namespace gilab
