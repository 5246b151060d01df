#include "accel.hpp"

#include "model/geometry.hpp"
#include "render/accel_impl.hpp"
#include "render/ray_kernels.hpp"

#include "util/error.hpp"

#include <embree3/rtcore.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace gilab {

namespace {
// Spheres are Embree user geometry with an analytic test in double precision: on a room with
// one large sphere, 1.4x the ray rate of Embree's own RTC_GEOMETRY_TYPE_SPHERE_POINT (whose
// test is built for millions of small points), and the same hit whichever kernel (single
// ray, stream, packet) traces the ray. The hit record is rebuilt from t (fill_local).
// The nearest t of ray o + t d in (tnear, tfar) on the sphere, or a negative number.
double sphere_hit_t(const Shape& s, double ox, double oy, double oz, double dx, double dy,
                    double dz, double tnear, double tfar) {
    ox -= s.center.x, oy -= s.center.y, oz -= s.center.z;
    double dd = dx * dx + dy * dy + dz * dz;
    if (!(dd > 0)) return -1;
    // the discriminant from the ray's closest point to the centre, not b^2 - ac: no
    // cancellation for small spheres seen from far away (Haines et al., Ray Tracing Gems 7)
    double h = (ox * dx + oy * dy + oz * dz) / dd;
    double px = ox - h * dx, py = oy - h * dy, pz = oz - h * dz;
    double r = s.radius, disc = (r * r - (px * px + py * py + pz * pz)) / dd;
    if (disc < 0) return -1;
    double q = std::sqrt(disc);
    double t0 = -h - q, t1 = -h + q;
    if (t0 > tnear && t0 < tfar) return t0;
    if (t1 > tnear && t1 < tfar) return t1;
    return -1;
}

void sphere_bounds(const RTCBoundsFunctionArguments* a) {
    const Shape& s = *static_cast<const Shape*>(a->geometryUserPtr);
    float r = s.radius * (1.f + 1e-5f); // covers the rounding of centre and radius
    a->bounds_o->lower_x = s.center.x - r, a->bounds_o->upper_x = s.center.x + r;
    a->bounds_o->lower_y = s.center.y - r, a->bounds_o->upper_y = s.center.y + r;
    a->bounds_o->lower_z = s.center.z - r, a->bounds_o->upper_z = s.center.z + r;
}

void sphere_intersect(const RTCIntersectFunctionNArguments* a) {
    const Shape& s = *static_cast<const Shape*>(a->geometryUserPtr);
    RTCRayN* ray = RTCRayHitN_RayN(a->rayhit, a->N);
    RTCHitN* hit = RTCRayHitN_HitN(a->rayhit, a->N);
    for (unsigned i = 0; i < a->N; ++i) {
        if (a->valid[i] != -1) continue;
        float& tfar = RTCRayN_tfar(ray, a->N, i);
        double t = sphere_hit_t(s, RTCRayN_org_x(ray, a->N, i), RTCRayN_org_y(ray, a->N, i),
                                RTCRayN_org_z(ray, a->N, i), RTCRayN_dir_x(ray, a->N, i),
                                RTCRayN_dir_y(ray, a->N, i), RTCRayN_dir_z(ray, a->N, i),
                                RTCRayN_tnear(ray, a->N, i), tfar);
        if (t < 0 || !(float(t) < tfar)) continue;
        tfar = float(t);
        report_user_hit(a, hit, i);
    }
}

void sphere_occluded(const RTCOccludedFunctionNArguments* a) {
    const Shape& s = *static_cast<const Shape*>(a->geometryUserPtr);
    for (unsigned i = 0; i < a->N; ++i) {
        if (a->valid[i] != -1) continue;
        float& tfar = RTCRayN_tfar(a->ray, a->N, i);
        if (sphere_hit_t(s, RTCRayN_org_x(a->ray, a->N, i), RTCRayN_org_y(a->ray, a->N, i),
                         RTCRayN_org_z(a->ray, a->N, i), RTCRayN_dir_x(a->ray, a->N, i),
                         RTCRayN_dir_y(a->ray, a->N, i), RTCRayN_dir_z(a->ray, a->N, i),
                         RTCRayN_tnear(a->ray, a->N, i), tfar) >= 0)
            tfar = -std::numeric_limits<float>::infinity();
    }
}

RTCGeometry sphere_geometry(RTCDevice device, const Shape& s) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, 1);
    rtcSetGeometryUserData(g, const_cast<Shape*>(&s));
    rtcSetGeometryBoundsFunction(g, sphere_bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, sphere_intersect);
    rtcSetGeometryOccludedFunction(g, sphere_occluded);
    return g;
}

// Curves are one-sided: a hit whose geometric normal faces along the ray is on a tube's inside
// (through a B-spline's open end, or from a ray that starts inside), and the ray goes on.
// Embree culls most such hits itself, but not those through an open end. (Mitsuba 3 drops
// them after the fact, which ends the ray there as if it had escaped.)
void cull_curve_insides(const RTCFilterFunctionNArguments* a) {
    for (unsigned i = 0; i < a->N; ++i) {
        if (a->valid[i] != -1) continue;
        float d = RTCHitN_Ng_x(a->hit, a->N, i) * RTCRayN_dir_x(a->ray, a->N, i) +
                  RTCHitN_Ng_y(a->hit, a->N, i) * RTCRayN_dir_y(a->ray, a->N, i) +
                  RTCHitN_Ng_z(a->hit, a->N, i) * RTCRayN_dir_z(a->ray, a->N, i);
        if (d > 0.f) a->valid[i] = 0;
    }
}

// A shape's own Embree geometry (triangles, a sphere or curves), its records filled in; null
// for an empty mesh.
RTCGeometry make_geometry(RTCDevice device, const Shape& s, TriangleRecord* recs) {
    RTCGeometry g;
    if (s.kind == Shape::Kind::Triangles) {
        if (s.mesh.tris.empty()) return nullptr;
        for (uint32_t t = 0; t < s.mesh.tris.size(); ++t)
            recs[t] = triangle_record(s, t);
        g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Embree reads our arrays in place (it copies what its leaves need while it builds):
        // no second copy of the mesh's arrays.
        if (s.mesh.p.capacity() <= s.mesh.p.size())
            throw Error("internal: mesh '" + s.name + "' lacks the vertex padding Embree reads");
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, s.mesh.p.data(),
                                   0, sizeof(Vec3), s.mesh.p.size());
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                   s.mesh.tris.data(), 0, sizeof(glm::uvec3), s.mesh.tris.size());
    } else if (s.kind == Shape::Kind::Curve) {
        // Embree's round curves, as Mitsuba 3 builds them (no flags buffer: Embree caps a
        // linear curve's segments with spheres).
        const Curves& cv = *s.curves;
        g = rtcNewGeometry(device, cv.basis == Curves::Basis::Linear
                                       ? RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE
                                       : RTC_GEOMETRY_TYPE_ROUND_BSPLINE_CURVE);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                   cv.control.data(), 0, sizeof(glm::vec4), cv.control.size());
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, cv.segments.data(),
                                   0, sizeof(uint32_t), cv.segments.size());
        rtcSetGeometryIntersectFilterFunction(g, cull_curve_insides);
        rtcSetGeometryOccludedFilterFunction(g, cull_curve_insides);
    } else if (s.kind == Shape::Kind::SdfGrid) {
        g = sdf_geometry(device, s);
    } else {
        g = sphere_geometry(device, s);
    }
    rtcCommitGeometry(g);
    return g;
}

RTCScene new_scene(RTCDevice device, bool robust,
                   RTCBuildQuality quality = RTC_BUILD_QUALITY_HIGH) {
    RTCScene sc = rtcNewScene(device);
    rtcSetSceneBuildQuality(sc, quality);
    rtcSetSceneFlags(sc, robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
    return sc;
}

// Scenes of at most this many top-level primitives are built with both BVH builders.
constexpr size_t kBvhTrialPrimitives = 100000;

size_t triangle_count(const Shape& s) {
    return s.kind == Shape::Kind::Triangles ? s.mesh.tris.size() : 0;
}
} // namespace

namespace {
// One Embree device for the process, made at the first Accel and kept. Embree 3 takes a
// thread-specific key for each device that releasing it does not give back: a process that
// made one per render (the Python module, an embedding host) could make none after about a
// thousand renders, the system's 1024 keys. Its memory monitor counts what the device holds.
struct SharedDevice {
    RTCDevice device = nullptr;
    std::atomic<int64_t> bytes{0};
};
SharedDevice& shared_device() {
    static SharedDevice* shared = [] {
        auto* d = new SharedDevice; // never freed: its scenes may outlive static destructors
        d->device = rtcNewDevice(nullptr);
        if (!d->device) return d;
        rtcSetDeviceErrorFunction(d->device, nullptr, nullptr);
        rtcSetDeviceMemoryMonitorFunction(
            d->device,
            [](void* user, ssize_t bytes, bool) {
                static_cast<std::atomic<int64_t>*>(user)->fetch_add(int64_t(bytes));
                return true;
            },
            &d->bytes);
        return d;
    }();
    return *shared;
}
} // namespace

Accel::Accel(const Scene& scene, BvhChoice choice)
    : impl_(std::make_unique<Impl>()), scene_(scene) {
    SharedDevice& shared = shared_device();
    if (!shared.device) throw Error("Embree: cannot create a device");
    impl_->device = shared.device;
    rtcRetainDevice(impl_->device); // released with the Accel; the shared reference stays
    // what this Accel's scenes hold: what the device gained while it built them (builds in
    // one process at the same time would count each other's)
    int64_t bytes_before = shared.bytes.load();
    impl_->scene = new_scene(impl_->device, scene.robust_intersections);
    size_t total = 0;
    for (const Shape& s : scene.shapes) {
        impl_->first_triangle.push_back(total);
        total += triangle_count(s);
    }
    for (const Shape& s : scene.prototypes) {
        impl_->proto_first_triangle.push_back(total);
        total += triangle_count(s);
    }
    if (total > std::numeric_limits<uint32_t>::max()) // intersect_lanes indexes them in 32 bits
        throw Error("the scene has " + std::to_string(total) + " triangles; at most 2^32 - 1 fit");
    impl_->triangles.allocate(total);
    // Each group's geometry is built once, in its own space.
    for (const std::vector<int>& members : scene.groups) {
        RTCScene gs = new_scene(impl_->device, scene.robust_intersections);
        std::vector<uint32_t> to_member;
        for (size_t k = 0; k < members.size(); ++k) {
            size_t proto = size_t(members[k]);
            RTCGeometry g =
                make_geometry(impl_->device, scene.prototypes[proto],
                              impl_->triangles.data() + impl_->proto_first_triangle[proto]);
            if (!g) continue;
            uint32_t id = rtcAttachGeometry(gs, g);
            rtcReleaseGeometry(g);
            if (to_member.size() <= id) to_member.resize(id + 1);
            to_member[id] = uint32_t(k);
        }
        rtcCommitScene(gs);
        impl_->group_scenes.push_back(gs);
        impl_->group_geom_to_member.push_back(std::move(to_member));
    }
    // The scene's own geometry under one BVH of the given build quality.
    auto build = [&](RTCBuildQuality quality) {
        RTCScene top = new_scene(impl_->device, scene.robust_intersections, quality);
        impl_->geom_to_shape.clear();
        for (uint32_t i = 0; i < scene.shapes.size(); ++i) {
            const Shape& s = scene.shapes[i];
            RTCGeometry g;
            if (s.kind == Shape::Kind::Instance) {
                if (s.member != 0) continue; // one Embree instance places the whole group
                g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
                rtcSetGeometryInstancedScene(g, impl_->group_scenes[size_t(s.group)]);
                rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &s.to_world[0][0]);
                rtcCommitGeometry(g);
            } else {
                g = make_geometry(impl_->device, s,
                                  impl_->triangles.data() + impl_->first_triangle[i]);
                if (!g) continue;
            }
            uint32_t id = rtcAttachGeometry(top, g);
            rtcReleaseGeometry(g);
            if (impl_->geom_to_shape.size() <= id) impl_->geom_to_shape.resize(id + 1);
            impl_->geom_to_shape[id] = i;
        }
        rtcCommitScene(top);
        RTCError err = rtcGetDeviceError(impl_->device);
        if (err != RTC_ERROR_NONE) {
            rtcReleaseScene(top);
            throw Error("Embree could not build the scene (error " + std::to_string(int(err)) +
                        ")");
        }
        return top;
    };
    impl_->scene = build(RTC_BUILD_QUALITY_HIGH);
    // Which BVH traces this scene faster is measured, not assumed: on peer-cbox Embree's
    // Morton builder (low quality) traced rays with 23-37 % fewer instructions than its SAH
    // builder, on the 1M-triangle height field its shadow rays at 0.6x. Small scenes are
    // built both ways (milliseconds) and keep the faster, which must win by 5 %.
    size_t top_primitives = scene.shapes.size();
    for (const Shape& s : scene.shapes)
        top_primitives += triangle_count(s);
    BvhGain bvh;
    if (choice == BvhChoice::Morton ||
        (choice == BvhChoice::Measure && top_primitives <= kBvhTrialPrimitives)) {
        RTCScene morton = build(RTC_BUILD_QUALITY_LOW);
        bvh.measured = choice == BvhChoice::Measure;
        bvh.gain = bvh.measured ? morton_gain(morton, impl_->scene, scene) : 1.f;
        bvh.morton = choice == BvhChoice::Morton || bvh.gain > 1.05f;
        if (bvh.morton) std::swap(impl_->scene, morton);
        rtcReleaseScene(morton); // the slower of the two
    }
    impl_->embree_bytes = shared.bytes.load() - bytes_before;
    impl_->kernels = measure_ray_kernels(impl_->scene, scene);
    impl_->kernels.bvh = bvh;
    for (uint32_t shape : impl_->geom_to_shape) {
        const Shape& s = scene.shapes[shape];
        impl_->geom_lanes.push_back({shape, uint32_t(impl_->first_triangle[shape]), s.bsdf,
                                     s.emitter, uint8_t(s.kind == Shape::Kind::Triangles),
                                     uint8_t(!s.mesh.n.empty() || !s.mesh.uv.empty())});
    }
}

const RayKernels& Accel::kernels() const { return impl_->kernels; }
void Accel::set_kernels(const RayKernels& k) { impl_->kernels = k; }

Accel::~Accel() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    for (RTCScene gs : impl_->group_scenes)
        rtcReleaseScene(gs);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

void* Accel::raw_scene() const { return impl_->scene; }

size_t Accel::memory_bytes() const {
    size_t records = 0;
    for (const Shape& s : scene_.shapes)
        records += triangle_count(s);
    for (const Shape& s : scene_.prototypes)
        records += triangle_count(s);
    return size_t(std::max<int64_t>(impl_->embree_bytes, 0)) + records * sizeof(TriangleRecord);
}

namespace {
// The hit on shape `s` (never an instance) whose triangle records start at `recs`, in s's space.
// The hit on a shape that is not a triangle mesh: out of line, so that the triangles' path,
// which nearly every hit takes, stays small enough to inline (inlined, these branches made
// bdpt's hits 2.5 % slower on peer-cbox).
[[gnu::noinline]] void fill_analytic(const Shape& s, uint32_t prim, float b1, const gl_ray& ray,
                                     float t, Vec3 ng, gl_hit& hit) {
    Vec3 p = to_vec(ray.org) + t * to_vec(ray.dir);
    hit.p = to_gl(p);
    if (s.kind == Shape::Kind::Curve) {
        // The geometric normal is Embree's, of the surface it intersected; the shading normal
        // Mitsuba's (the two differ by a few degrees on thick, strongly bent B-splines).
        CurveSurface cs = curve_surface(*s.curves, prim, b1, p);
        float len = glm::length(ng);
        Vec3 n = len > 0.f ? ng / len : cs.n;
        hit.p_error = to_gl(cs.err);
        hit.ng = to_gl(n);
        hit.ns = to_gl(glm::dot(cs.n, n) > 0.f ? cs.n : n);
        hit.u = cs.uv.x;
        hit.v = 1.f - cs.uv.y; // gilab's hit v runs bottom-up, as for the other shapes
    } else if (s.kind == Shape::Kind::SdfGrid) { // no texture coordinates, as in Mitsuba
        const SdfGrid& g = *s.sdf;
        Vec3 local = Vec3(g.from_world * glm::vec4(p, 1.f));
        // the root is found to double precision in the voxel; the rest is float rounding
        hit.p_error = to_gl(Vec3(2e-4f * g.voxel_extent()) + 1e-6f * glm::abs(p));
        hit.ng = to_gl(g.geometric_normal(local));
        hit.ns = to_gl(g.normal(local));
        hit.u = hit.v = 0.f;
    } else { // a sphere
        gl_point pt = sphere_point(s, p - s.center);
        hit.p = pt.p;
        hit.p_error = pt.p_error;
        hit.ng = hit.ns = pt.n;
        Vec2 uv = sphere_uv(s, p - s.center);
        hit.u = uv.x;
        hit.v = uv.y;
    }
}

void fill_local(const Shape& s, const TriangleRecord* recs, uint32_t prim, float b1, float b2,
                const gl_ray& ray, float t, Vec3 ng, gl_hit& hit) {
    if (s.kind != Shape::Kind::Triangles) {
        fill_analytic(s, prim, b1, ray, t, ng, hit);
        return;
    }
    const TriangleRecord& r = recs[prim];
    gl_point pt = triangle_point(r, b1, b2);
    hit.p = pt.p;
    hit.p_error = pt.p_error;
    hit.ng = pt.n;
    hit.ns = pt.n;
    hit.u = b1;
    hit.v = b2;
    triangle_shading(s, r, b1, b2, hit.ns, hit.u, hit.v);
}
} // namespace

void Accel::fill_hit(uint32_t shape, uint32_t prim, float b1, float b2, const gl_ray& ray, float t,
                     Vec3 ng, gl_hit& hit) const {
    const Shape& s = scene_.shapes[shape];
    hit.t = t;
    hit.shape = shape;
    hit.prim = prim;
    hit.bsdf = s.bsdf;
    hit.emitter = s.emitter;
    const TriangleRecord* recs = impl_->records(scene_, shape);
    if (s.kind != Shape::Kind::Instance) {
        fill_local(s, recs, prim, b1, b2, ray, t, ng, hit);
        return;
    }
    // Embree intersected the ray mapped into the group's space, where t is the same.
    gl_ray local = ray;
    local.org = to_gl(Vec3(s.from_world * glm::vec4(to_vec(ray.org), 1.f)));
    local.dir = to_gl(glm::mat3(s.from_world) * to_vec(ray.dir));
    (void)ng; // no curve is in a group (the loader refuses them)
    fill_local(scene_.prototypes[size_t(s.prototype)], recs, prim, b1, b2, local, t, Vec3(0.f),
               hit);
    gl_point pt = instance_point(s, {hit.p, hit.ng, hit.p_error});
    hit.p = pt.p;
    hit.p_error = pt.p_error;
    hit.ng = pt.n;
    hit.ns = to_gl(instance_normal(s, to_vec(hit.ns)));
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
    fill_hit(impl_->shape_of(scene_, rh.hit), rh.hit.primID, rh.hit.u, rh.hit.v, ray, rh.ray.tfar,
             embree_ng(rh.hit), hit);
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

void Accel::Impl::trace(RTCRayHit* rh, uint32_t m, bool coherent) const {
    constexpr uint32_t kChunk = RayKernels::kChunk;
    const bool stream = coherent ? kernels.stream_coherent : kernels.stream_incoherent;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags =
        coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    for (uint32_t base = 0; base < m; base += kChunk) {
        uint32_t c = std::min(kChunk, m - base);
        if (!stream || c < RayKernels::kMinStream) {
            for (uint32_t i = 0; i < c; ++i)
                rtcIntersect1(scene, &ctx, &rh[base + i]);
        } else {
            rtcIntersect1M(scene, &ctx, rh + base, c, sizeof(RTCRayHit));
        }
    }
}

void Accel::Impl::occlude(RTCRay* r, uint32_t m) const {
    constexpr uint32_t kChunk = RayKernels::kChunk;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    for (uint32_t base = 0; base < m; base += kChunk) {
        uint32_t c = std::min(kChunk, m - base);
        if (!kernels.stream_occlusion || c < RayKernels::kMinStream) {
            for (uint32_t i = 0; i < c; ++i)
                rtcOccluded1(scene, &ctx, &r[base + i]);
        } else {
            rtcOccluded1M(scene, &ctx, r + base, c, sizeof(RTCRay));
        }
    }
}

void Accel::intersect_n(const gl_ray* rays, gl_hit* hits, int32_t* did_hit, uint32_t n,
                        bool coherent) const {
    constexpr uint32_t kChunk = RayKernels::kChunk;
    RTCRayHit rh[kChunk];
    for (uint32_t base = 0; base < n; base += kChunk) {
        uint32_t m = std::min(kChunk, n - base);
        for (uint32_t i = 0; i < m; ++i)
            to_rayhit(rays[base + i], rh[i]);
        impl_->trace(rh, m, coherent);
        // Ask for every hit's record before building any: the misses overlap. (Spheres have
        // no record, and a scene of spheres alone no table.)
        for (uint32_t i = 0; i < m; ++i)
            if (rh[i].hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                uint32_t shape = impl_->shape_of(scene_, rh[i].hit);
                const Shape& hs = scene_.shapes[shape];
                const Shape& g =
                    hs.kind == Shape::Kind::Instance ? scene_.prototypes[size_t(hs.prototype)] : hs;
                if (g.kind == Shape::Kind::Triangles)
                    __builtin_prefetch(impl_->records(scene_, shape) + rh[i].hit.primID);
            }
        for (uint32_t i = 0; i < m; ++i) {
            did_hit[base + i] = rh[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
            if (did_hit[base + i])
                fill_hit(impl_->shape_of(scene_, rh[i].hit), rh[i].hit.primID, rh[i].hit.u,
                         rh[i].hit.v, rays[base + i], rh[i].ray.tfar, embree_ng(rh[i].hit),
                         hits[base + i]);
        }
    }
}

} // namespace gilab
