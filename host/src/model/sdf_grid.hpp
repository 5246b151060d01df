// Mitsuba 3's sdfgrid: a signed distance function sampled at the corners of a grid of voxels
// that fills [0, 1]^3 of the shape's own space, trilinear in between; the surface is its zero
// set. Rays are intersected voxel by voxel (the cubic along the ray in each voxel that the
// surface crosses, Hansson-Soederlund et al. 2022); normals are the trilinear gradient or,
// by default, Mitsuba's smooth blend of the neighbouring voxels' gradients.
#pragma once

#include <gilab/math.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace gilab {

struct SdfGrid {
    glm::ivec3 res{2};            // grid points per axis (voxels: res - 1)
    std::vector<float> values;    // res.x * res.y * res.z, x fastest
    std::vector<uint32_t> voxels; // the voxels the surface may cross: x + (y + z ny) nx
    glm::mat4 to_world{1.f}, from_world{1.f};
    bool smooth_normals = true; // Mitsuba's default "smooth"; false: "analytic"

    glm::ivec3 voxel_of(uint32_t index) const;
    float at(int x, int y, int z) const { return values[(size_t(z) * res.y + y) * res.x + x]; }
    // The trilinear interpolant at p of the grid's own space, p clamped to [0, 1]^3.
    float eval(Vec3 p) const;
    // Its gradient in voxel `v` at p (Mitsuba's voxel_grad), in the grid's own space.
    Vec3 voxel_gradient(Vec3 p, glm::ivec3 v) const;
    // The shading normal at p of the grid's space, in the world (unit).
    Vec3 normal(Vec3 p) const;
    // The geometric normal: the gradient in the voxel that holds p, in the world (unit).
    Vec3 geometric_normal(Vec3 p) const;
    // The world edge length of a voxel along its longest axis (error bounds).
    float voxel_extent() const;
};

// Fills `voxels` with those whose corners are not all of one strict sign.
void find_surface_voxels(SdfGrid& g);
// The first t in [t0, t1] where ray o + t d (the grid's space) meets the surface in voxel
// `index`, or a negative number.
float sdf_voxel_hit(const SdfGrid& g, uint32_t index, Vec3 o, Vec3 d, float t0, float t1);
// World bounds of a voxel.
void sdf_voxel_bounds(const SdfGrid& g, uint32_t index, Vec3& lo, Vec3& hi);

} // namespace gilab
