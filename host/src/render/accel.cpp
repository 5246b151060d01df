#include "accel.hpp"

#include "util/error.hpp"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace gilab {

namespace {
// pbrt's gamma(n): bound on the relative error of n floating-point operations.
constexpr float gamma_n(int n) {
    constexpr float eps = std::numeric_limits<float>::epsilon() * 0.5f;
    return (n * eps) / (1 - n * eps);
}
} // namespace

struct Accel::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<uint32_t> geom_to_shape;
};

gl_point shape_point(const Shape& s, uint32_t prim, float b1, float b2) {
    const glm::uvec3& t = s.mesh.tris[prim];
    Vec3 p0 = s.mesh.p[t.x], p1 = s.mesh.p[t.y], p2 = s.mesh.p[t.z];
    float b0 = 1.f - b1 - b2;
    Vec3 p = b0 * p0 + b1 * p1 + b2 * p2;
    Vec3 err = gamma_n(7) * (glm::abs(b0 * p0) + glm::abs(b1 * p1) + glm::abs(b2 * p2));
    // Embree's own ray-triangle test rounds relative to the vertices' magnitude on every axis;
    // without this term a point on an axis-aligned plane through 0 would get no offset at all.
    Vec3 m = glm::max(glm::abs(p0), glm::max(glm::abs(p1), glm::abs(p2)));
    err += Vec3(gamma_n(7) * std::max(m.x, std::max(m.y, m.z)));
    Vec3 n = glm::cross(p1 - p0, p2 - p0);
    float len2 = glm::dot(n, n);
    n = len2 > 0.f ? n * (1.f / std::sqrt(len2)) : Vec3(0.f, 0.f, 1.f);
    if (s.flip_normals) n = -n;
    return {to_gl(p), to_gl(n), to_gl(err)};
}

gl_point sphere_point(const Shape& s, Vec3 d) {
    Vec3 n = glm::normalize(d);
    Vec3 p = s.center + s.radius * n;
    Vec3 err = gamma_n(5) * (glm::abs(p) + glm::abs(s.center) + Vec3(s.radius));
    if (s.flip_normals) n = -n;
    return {to_gl(p), to_gl(n), to_gl(err)};
}

Accel::Accel(const Scene& scene) : impl_(std::make_unique<Impl>()), scene_(scene) {
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device) throw Error("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(impl_->device, nullptr, nullptr);
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
    for (uint32_t i = 0; i < scene.shapes.size(); ++i) {
        const Shape& s = scene.shapes[i];
        RTCGeometry g;
        if (s.kind == Shape::Kind::Triangles) {
            if (s.mesh.tris.empty()) continue;
            g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
            // Embree reads our arrays in place: one copy of the mesh, and the vertices it just
            // tested are still in cache when the hit record is built from them.
            if (s.mesh.p.capacity() <= s.mesh.p.size())
                throw Error("internal: mesh '" + s.name +
                            "' lacks the vertex padding Embree reads");
            rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                       s.mesh.p.data(), 0, sizeof(Vec3), s.mesh.p.size());
            rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                       s.mesh.tris.data(), 0, sizeof(glm::uvec3),
                                       s.mesh.tris.size());
        } else {
            g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
                g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
            v[0] = s.center.x;
            v[1] = s.center.y;
            v[2] = s.center.z;
            v[3] = s.radius;
        }
        rtcCommitGeometry(g);
        uint32_t id = rtcAttachGeometry(impl_->scene, g);
        rtcReleaseGeometry(g);
        if (impl_->geom_to_shape.size() <= id) impl_->geom_to_shape.resize(id + 1);
        impl_->geom_to_shape[id] = i;
    }
    rtcCommitScene(impl_->scene);
    RTCError err = rtcGetDeviceError(impl_->device);
    if (err != RTC_ERROR_NONE)
        throw Error("Embree could not build the scene (error " + std::to_string(int(err)) + ")");
}

Accel::~Accel() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

void* Accel::raw_scene() const { return impl_->scene; }

void Accel::fill_hit(uint32_t shape, uint32_t prim, float b1, float b2, const gl_ray& ray, float t,
                     gl_hit& hit) const {
    const Shape& s = scene_.shapes[shape];
    hit.t = t;
    hit.shape = shape;
    hit.prim = prim;
    hit.bsdf = s.bsdf;
    hit.emitter = s.emitter;
    if (s.kind == Shape::Kind::Sphere) {
        Vec3 p = to_vec(ray.org) + t * to_vec(ray.dir);
        gl_point pt = sphere_point(s, p - s.center);
        hit.p = pt.p;
        hit.p_error = pt.p_error;
        hit.ng = hit.ns = pt.n;
        Vec3 d = glm::normalize(p - s.center);
        hit.u = std::atan2(d.y, d.x) * (0.5f * kInvPi) + 0.5f;
        hit.v = std::acos(std::clamp(d.z, -1.f, 1.f)) * kInvPi;
        return;
    }
    gl_point pt = shape_point(s, prim, b1, b2);
    hit.p = pt.p;
    hit.p_error = pt.p_error;
    hit.ng = pt.n;
    const glm::uvec3& tri = s.mesh.tris[prim];
    float b0 = 1.f - b1 - b2;
    Vec3 ns = to_vec(pt.n);
    if (!s.mesh.n.empty()) {
        Vec3 n = b0 * s.mesh.n[tri.x] + b1 * s.mesh.n[tri.y] + b2 * s.mesh.n[tri.z];
        float len = glm::length(n);
        if (len > 0.f) ns = (s.flip_normals ? -n : n) / len;
    }
    hit.ns = to_gl(ns);
    if (!s.mesh.uv.empty()) {
        Vec2 uv = b0 * s.mesh.uv[tri.x] + b1 * s.mesh.uv[tri.y] + b2 * s.mesh.uv[tri.z];
        hit.u = uv.x;
        hit.v = uv.y;
    } else {
        hit.u = b1;
        hit.v = b2;
    }
}

namespace {
void to_rayhit(const gl_ray& r, RTCRayHit& rh) {
    rh.ray.org_x = r.org.x;
    rh.ray.org_y = r.org.y;
    rh.ray.org_z = r.org.z;
    rh.ray.dir_x = r.dir.x;
    rh.ray.dir_y = r.dir.y;
    rh.ray.dir_z = r.dir.z;
    rh.ray.tnear = r.tmin;
    rh.ray.tfar = r.tmax;
    rh.ray.time = 0.f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}
} // namespace

bool Accel::intersect(const gl_ray& ray, gl_hit& hit) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    to_rayhit(ray, rh);
    rtcIntersect1(impl_->scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    fill_hit(impl_->geom_to_shape[rh.hit.geomID], rh.hit.primID, rh.hit.u, rh.hit.v, ray,
             rh.ray.tfar, hit);
    return true;
}

bool Accel::occluded(Vec3 org, Vec3 dir, float tmax) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r;
    r.org_x = org.x;
    r.org_y = org.y;
    r.org_z = org.z;
    r.dir_x = dir.x;
    r.dir_y = dir.y;
    r.dir_z = dir.z;
    r.tnear = 0.f;
    r.tfar = tmax;
    r.time = 0.f;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
    rtcOccluded1(impl_->scene, &ctx, &r);
    return r.tfar < 0.f;
}

void Accel::intersect_n(const gl_ray* rays, gl_hit* hits, int32_t* did_hit, uint32_t n) const {
    constexpr uint32_t kChunk = 64;
    RTCRayHit rh[kChunk];
    for (uint32_t base = 0; base < n; base += kChunk) {
        uint32_t m = std::min(kChunk, n - base);
        for (uint32_t i = 0; i < m; ++i)
            to_rayhit(rays[base + i], rh[i]);
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        rtcIntersect1M(impl_->scene, &ctx, rh, m, sizeof(RTCRayHit));
        for (uint32_t i = 0; i < m; ++i) {
            did_hit[base + i] = rh[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
            if (did_hit[base + i])
                fill_hit(impl_->geom_to_shape[rh[i].hit.geomID], rh[i].hit.primID, rh[i].hit.u,
                         rh[i].hit.v, rays[base + i], rh[i].ray.tfar, hits[base + i]);
        }
    }
}

void Accel::occluded_n(const gl_ray* rays, int32_t* occluded, uint32_t n) const {
    constexpr uint32_t kChunk = 64;
    RTCRay r[kChunk];
    for (uint32_t base = 0; base < n; base += kChunk) {
        uint32_t m = std::min(kChunk, n - base);
        for (uint32_t i = 0; i < m; ++i) {
            RTCRayHit tmp;
            to_rayhit(rays[base + i], tmp);
            r[i] = tmp.ray;
        }
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        rtcOccluded1M(impl_->scene, &ctx, r, m, sizeof(RTCRay));
        for (uint32_t i = 0; i < m; ++i)
            occluded[base + i] = r[i].tfar < 0.f;
    }
}

} // namespace gilab
