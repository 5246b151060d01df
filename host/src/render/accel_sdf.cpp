// SDF grids as Embree user geometry: one primitive per voxel the surface crosses, so that
// Embree's BVH culls the empty space and a ray tests the few voxels along it (as Mitsuba 3
// builds them).
#include "render/accel_impl.hpp"

#include <limits>

namespace gilab {

namespace {

const SdfGrid& grid_of(void* user) { return *static_cast<const Shape*>(user)->sdf; }

void sdf_bounds(const RTCBoundsFunctionArguments* a) {
    const SdfGrid& g = grid_of(a->geometryUserPtr);
    Vec3 lo, hi;
    sdf_voxel_bounds(g, g.voxels[a->primID], lo, hi);
    a->bounds_o->lower_x = lo.x, a->bounds_o->upper_x = hi.x;
    a->bounds_o->lower_y = lo.y, a->bounds_o->upper_y = hi.y;
    a->bounds_o->lower_z = lo.z, a->bounds_o->upper_z = hi.z;
}

// The ray's t in [tnear, tfar] where it meets the surface in the primitive's voxel, or -1.
float voxel_t(const SdfGrid& g, unsigned prim, Vec3 o, Vec3 d, float tnear, float tfar) {
    Vec3 og = Vec3(g.from_world * glm::vec4(o, 1.f)), dg = glm::mat3(g.from_world) * d;
    return sdf_voxel_hit(g, g.voxels[prim], og, dg, tnear, tfar);
}

void sdf_intersect(const RTCIntersectFunctionNArguments* a) {
    const SdfGrid& g = grid_of(a->geometryUserPtr);
    RTCRayN* ray = RTCRayHitN_RayN(a->rayhit, a->N);
    RTCHitN* hit = RTCRayHitN_HitN(a->rayhit, a->N);
    for (unsigned i = 0; i < a->N; ++i) {
        if (a->valid[i] != -1) continue;
        float& tfar = RTCRayN_tfar(ray, a->N, i);
        Vec3 o(RTCRayN_org_x(ray, a->N, i), RTCRayN_org_y(ray, a->N, i),
               RTCRayN_org_z(ray, a->N, i));
        Vec3 d(RTCRayN_dir_x(ray, a->N, i), RTCRayN_dir_y(ray, a->N, i),
               RTCRayN_dir_z(ray, a->N, i));
        float t = voxel_t(g, a->primID, o, d, RTCRayN_tnear(ray, a->N, i), tfar);
        if (!(t >= 0.f) || !(t < tfar)) continue;
        tfar = t;
        report_user_hit(a, hit, i);
    }
}

void sdf_occluded(const RTCOccludedFunctionNArguments* a) {
    const SdfGrid& g = grid_of(a->geometryUserPtr);
    for (unsigned i = 0; i < a->N; ++i) {
        if (a->valid[i] != -1) continue;
        float& tfar = RTCRayN_tfar(a->ray, a->N, i);
        Vec3 o(RTCRayN_org_x(a->ray, a->N, i), RTCRayN_org_y(a->ray, a->N, i),
               RTCRayN_org_z(a->ray, a->N, i));
        Vec3 d(RTCRayN_dir_x(a->ray, a->N, i), RTCRayN_dir_y(a->ray, a->N, i),
               RTCRayN_dir_z(a->ray, a->N, i));
        if (voxel_t(g, a->primID, o, d, RTCRayN_tnear(a->ray, a->N, i), tfar) >= 0.f)
            tfar = -std::numeric_limits<float>::infinity();
    }
}

} // namespace

RTCGeometry sdf_geometry(RTCDevice device, const Shape& s) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, unsigned(s.sdf->voxels.size()));
    rtcSetGeometryUserData(g, const_cast<Shape*>(&s));
    rtcSetGeometryBoundsFunction(g, sdf_bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, sdf_intersect);
    rtcSetGeometryOccludedFunction(g, sdf_occluded);
    return g;
}

} // namespace gilab
