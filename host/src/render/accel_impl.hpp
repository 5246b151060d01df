// Accel's state, shared by its per-ray queries (accel.cpp) and its lanes forms
// (accel_lanes.cpp).
#pragma once

#include "model/geometry.hpp"
#include "render/accel.hpp"
#include "render/ray_kernels.hpp"

#include "util/error.hpp"

#include <embree3/rtcore.h>
#include <sys/mman.h>

#include <atomic>
#include <string>
#include <vector>

namespace gilab {

// The triangle records of all shapes in one allocation. Large tables are mapped on 2 MiB
// pages where the kernel allows it: a hit on a large mesh touches a random record, and with
// 4 KiB pages most of those accesses would also miss the TLB.
class TriangleTable {
  public:
    TriangleTable() = default;
    TriangleTable(const TriangleTable&) = delete;
    TriangleTable& operator=(const TriangleTable&) = delete;
    ~TriangleTable() {
        if (data_) munmap(data_, bytes_);
    }
    void allocate(size_t n) {
        constexpr size_t kHuge = size_t(2) << 20;
        if (n == 0) return;
        bytes_ = (n * sizeof(TriangleRecord) + kHuge - 1) / kHuge * kHuge;
        void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw Error("out of memory for " + std::to_string(n) + " triangles");
        madvise(p, bytes_, MADV_HUGEPAGE); // advice only: without it the table still works
        data_ = static_cast<TriangleRecord*>(p);
    }
    TriangleRecord* data() const { return data_; }

  private:
    TriangleRecord* data_ = nullptr;
    size_t bytes_ = 0;
};

// A triangle hit's shading normal and texture coordinates, where the mesh has them at its
// vertices (ns, u and v are left as they are where it has not).
inline void triangle_shading(const Shape& s, const TriangleRecord& r, float b1, float b2,
                             gl_vec3& ns, float& u, float& v) {
    float b0 = 1.f - b1 - b2;
    if (!s.mesh.n.empty()) {
        Vec3 n = b0 * s.mesh.n[r.v.x] + b1 * s.mesh.n[r.v.y] + b2 * s.mesh.n[r.v.z];
        float len = glm::length(n);
        if (len > 0.f) ns = to_gl((s.flip_normals ? -n : n) / len);
    }
    if (!s.mesh.uv.empty()) {
        Vec2 uv = b0 * s.mesh.uv[r.v.x] + b1 * s.mesh.uv[r.v.y] + b2 * s.mesh.uv[r.v.z];
        u = uv.x;
        v = uv.y;
    }
}

// A user geometry's hit for ray i of a packet, once its tfar holds the hit's t: the hit record
// is rebuilt from t (fill_local), so Embree keeps only which primitive it was.
inline void report_user_hit(const RTCIntersectFunctionNArguments* a, RTCHitN* hit, unsigned i) {
    RTCHitN_u(hit, a->N, i) = 0.f;
    RTCHitN_v(hit, a->N, i) = 0.f;
    RTCHitN_Ng_x(hit, a->N, i) = 0.f;
    RTCHitN_Ng_y(hit, a->N, i) = 0.f;
    RTCHitN_Ng_z(hit, a->N, i) = 1.f;
    RTCHitN_primID(hit, a->N, i) = a->primID;
    RTCHitN_geomID(hit, a->N, i) = a->geomID;
    RTCHitN_instID(hit, a->N, i, 0) = a->context->instID[0];
}

// An SDF grid's Embree user geometry (accel_sdf.cpp).
RTCGeometry sdf_geometry(RTCDevice device, const Shape& s);

// Embree's unnormalized geometric normal of a hit (what curves shade with as their geometric
// normal).
inline Vec3 embree_ng(const RTCHit& h) { return {h.Ng_x, h.Ng_y, h.Ng_z}; }

struct Accel::Impl {
    int64_t embree_bytes = 0; // what Embree holds for this scene, from its memory monitor
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<uint32_t> geom_to_shape; // an instance's geometry: its first member's shape
    std::vector<RTCScene> group_scenes;  // one per <shapegroup>, shared by its instances
    std::vector<std::vector<uint32_t>> group_geom_to_member;
    TriangleTable triangles;
    std::vector<size_t> first_triangle;       // per shape: its records' offset in `triangles`
    std::vector<size_t> proto_first_triangle; // per prototype: the same
    RayKernels kernels;                       // measured on this scene once it is built
    // Per top-level geometry, what intersect_lanes reads of a hit on it, in one small table
    // rather than from the shapes (a chain of dependent loads per hit).
    struct GeomLanes {
        uint32_t shape;
        uint32_t first_triangle; // its records' offset in `triangles`
        int32_t bsdf, emitter;
        uint8_t own_mesh; // a triangle mesh of the scene's own, not a sphere or an instance
        uint8_t shaded;   // with vertex normals or uv, which triangle_shading interpolates
    };
    std::vector<GeomLanes> geom_lanes;

    // The records of the triangles a hit on `s` refers to: its own, or its prototype's.
    const TriangleRecord* records(const Scene& sc, uint32_t shape) const {
        const Shape& s = sc.shapes[shape];
        if (s.kind == Shape::Kind::Instance)
            return triangles.data() + proto_first_triangle[size_t(s.prototype)];
        return triangles.data() + first_triangle[shape];
    }
    // Closest hits or occlusion of m rays, with the kernel measured for their kind (streams
    // in chunks of RayKernels::kChunk, or one by one).
    void trace(RTCRayHit* rh, uint32_t m, bool coherent) const;
    void occlude(RTCRay* r, uint32_t m) const;
    uint32_t shape_of(const Scene& sc, const RTCHit& h) const {
        if (h.instID[0] == RTC_INVALID_GEOMETRY_ID) return geom_to_shape[h.geomID];
        uint32_t first = geom_to_shape[h.instID[0]];
        return first + group_geom_to_member[size_t(sc.shapes[first].group)][h.geomID];
    }
};

} // namespace gilab
