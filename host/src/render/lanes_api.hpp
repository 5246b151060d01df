// The lanes queries of gl_host_api (interfaces v10, v11), and what they share with the per-path
// ones.
#pragma once

#include "model/scene.hpp"

#include <gilab/gilab_api.h>

#include <vector>

namespace gilab {

struct Camera;
struct SegmentLanes;

// What the vectorized kernels read, built once per render from the scene.
struct LaneTables {
    static constexpr int kLightTriangles = 4; // the mesh light the kernel covers
    // Per BSDF, row b + 1 (row 0: hits without a BSDF, the default diffuse): the reflectance
    // of a Lambert BSDF with a constant texture, or -1 where the lanes take the per-hit code.
    std::vector<float> lambert_r, lambert_g, lambert_b;
    struct Light { // the scene's one emitter, when it is an untextured area light on a mesh
        bool usable = false;
        std::vector<float> p0x, p0y, p0z, e1x, e1y, e1z, e2x, e2y, e2z, nx, ny, nz, err;
        float cdf[kLightTriangles] = {0.f, 2.f, 2.f, 2.f}; // lower bounds; 2: no triangle
        float area = 0.f;
        Color radiance{0.f};
    } light;
    bool independent_sampler = false;
};
LaneTables make_lane_tables(const Scene& scene, bool independent_sampler);

void install_lanes_queries(gl_host_api& h);

// The shadow ray between two points, both ends moved past their error bounds toward each
// other (lane_kernels.cpp: the per-path occluded and occluded_lanes trace the same one).
gl_ray shadow_segment(const gl_point& a, const gl_point& b);

// The kernels (lane_kernels.cpp). Each writes every lane below n (only the active lanes'
// values mean anything) and sets other[i] where lane i needs the per-hit code instead.
void independent_next_1d_lanes(gl_sampler* s, const int32_t* active, uint32_t n, float* u1);
void independent_next_2d_lanes(gl_sampler* s, const int32_t* active, uint32_t n, float* u1,
                               float* u2);
void pinhole_camera_lanes(const Camera& c, uint64_t seed, gl_pixel_lanes& p, gl_sampler* s,
                          gl_lanes& l);
void lambert_eval_pdf_lanes(const LaneTables& t, const gl_lanes& l, const float* wix,
                            const float* wiy, const float* wiz, float* f, float* pdf,
                            int32_t* other);
void lambert_sample_lanes(const LaneTables& t, const gl_lanes& l, const float* u1, const float* u2,
                          gl_bsdf_lanes& out, int32_t* other);
// shadow_segment from every lane's hit point to its emitter point.
void shadow_segment_lanes(const gl_lanes& from, const gl_light_lanes& to, SegmentLanes& s);
// shadow_segment from a[i] to b[i], i < n <= GL_LANES (the per-path occluded_n's batches).
void shadow_segment_points(const gl_point* a, const gl_point* b, uint32_t n, SegmentLanes& s);
void mesh_light_hit_lanes(const LaneTables& t, const gl_lanes& l, const float* prev_x,
                          const float* prev_y, const float* prev_z, float* le, float* pdf);
// Henyey-Greenstein (isotropic: g = 0) phase functions at the lanes' medium points.
void hg_phase_eval_lanes(float g, const gl_lanes& l, const float* wix, const float* wiy,
                         const float* wiz, float* value);
void hg_phase_sample_lanes(float g, const gl_lanes& l, const float* u1, const float* u2,
                           gl_bsdf_lanes& out);
void mesh_light_lanes(const LaneTables& t, const gl_lanes& l, const float* u_pick, const float* u1,
                      const float* u2, gl_light_lanes& out, int32_t* other);

} // namespace gilab
