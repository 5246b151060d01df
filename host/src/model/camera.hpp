// Mitsuba's sensors: `perspective` (a pinhole), `thinlens` (a disk aperture focused on a plane)
// and `orthographic` (parallel rays from the film plane). Each looks along +z of to_world;
// raster x grows toward local -x (Mitsuba's convention, so lookat's "left" is the image's left).
#pragma once

#include <gilab/math.hpp>
#include <glm/mat4x4.hpp>

#include <string>

namespace gilab {

// A sensor point seen from a scene point (light tracing): gl_sensor_sample's fields.
struct SensorSample {
    Vec3 at{0.f}, wi{0.f}; // the point on the lens, the unit direction toward it
    float dist = 0.f, fx = 0.f, fy = 0.f;
    float weight = 0.f; // importance over the solid-angle pdf
    float pdf = 0.f;
};

struct Camera {
    enum class Kind { Perspective, ThinLens, Orthographic };
    Kind kind = Kind::Perspective;
    float lens_radius = 0.f, focus_distance = 1e4f; // thin lens
    float half_width = 1.f, half_height = 1.f;      // orthographic film plane, world units
    float near_offset = 0.f;                        // orthographic: world depth of the near plane
    Vec3 origin{0.f};
    Vec3 left{1, 0, 0}, up{0, 1, 0}, forward{0, 0, 1}; // orthonormal world frame
    float tan_half_x = 1.f, tan_half_y = 1.f;          // half-extent of the image plane at z = 1
    float near_clip = 1e-2f, far_clip = 1e4f;
    int width = 1, height = 1;

    // fov in degrees along fov_axis: x, y, diagonal, smaller, larger.
    void setup(const glm::mat4& to_world, float fov_deg, const std::string& fov_axis, int w, int h);
    // Mitsuba's orthographic view: local x in [-1, 1], y in [-1, 1] / aspect, scaled by to_world.
    void setup_orthographic(const glm::mat4& to_world, int w, int h);

    // The ray through raster (fx, fy), lens sample u (thin lens): origin, unit direction, range.
    void ray(float fx, float fy, Vec2 u, Vec3& org, Vec3& dir, float& t0, float& t1) const;
    // A sensor point that sees `ref`; false when none does (outside the view, orthographic).
    bool sample_toward(Vec3 ref, Vec2 u, SensorSample& out) const;
    // Densities of the ray leaving `org` in `dir`: area (1 for a pinhole), solid angle (1 for
    // the orthographic direction); 0 when it misses the film.
    void pdf(Vec3 org, Vec3 dir, float& pdf_pos, float& pdf_dir) const;
    uint32_t flags() const; // gl_sensor_flags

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
