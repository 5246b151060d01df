#include "scene.hpp"

#include "model/geometry.hpp"
#include "model/shading.hpp"

#include <cmath>

namespace gilab {

// Floats are coarse far from the origin (2^-7 apart at 1e5), and ray offsets, which follow
// the error bounds, grow with them. A scene far away relative to its size is moved so that its
// bounds are centred on the origin: every later computation has the precision of a scene
// built there. Images do not depend on the world frame; other scenes are left as they are.
void Scene::recenter() {
    Vec3 c = bounds_center();
    if (glm::length(c) <= 4.f * std::max(bounds_radius(), 1e-30f)) return;
    for (Shape& s : shapes) {
        s.center -= c;
        s.bounds_lo -= c;
        s.bounds_hi -= c;
        for (Vec3& p : s.mesh.p)
            p -= c;
        if (s.curves)
            for (glm::vec4& q : s.curves->control)
                q -= glm::vec4(c, 0.f);
        if (s.sdf) {
            s.sdf->to_world[3] -= glm::vec4(c, 0.f);
            s.sdf->from_world = glm::inverse(s.sdf->to_world);
        }
        if (s.kind == Shape::Kind::Instance) {
            s.to_world[3] -= glm::vec4(c, 0.f);
            s.from_world = glm::inverse(s.to_world);
        }
    }
    for (Emitter& e : emitters)
        e.position -= c;
    camera.origin -= c;
    bounds_lo -= c;
    bounds_hi -= c;
    world_origin += c;
}

namespace {
void own_bounds(Shape& s) {
    if (s.kind == Shape::Kind::Curve) {
        curve_bounds(*s.curves, s.bounds_lo, s.bounds_hi);
        return;
    }
    if (s.kind == Shape::Kind::SdfGrid) {
        s.bounds_lo = Vec3(kInfinity);
        s.bounds_hi = Vec3(-kInfinity);
        for (uint32_t i = 0; i < s.sdf->voxels.size(); ++i) {
            Vec3 lo, hi;
            sdf_voxel_bounds(*s.sdf, s.sdf->voxels[i], lo, hi);
            s.bounds_lo = glm::min(s.bounds_lo, lo);
            s.bounds_hi = glm::max(s.bounds_hi, hi);
        }
        return;
    }
    if (s.kind == Shape::Kind::Sphere) {
        s.bounds_lo = s.center - Vec3(s.radius);
        s.bounds_hi = s.center + Vec3(s.radius);
        return;
    }
    s.bounds_lo = Vec3(kInfinity);
    s.bounds_hi = Vec3(-kInfinity);
    for (const Vec3& p : s.mesh.p) {
        s.bounds_lo = glm::min(s.bounds_lo, p);
        s.bounds_hi = glm::max(s.bounds_hi, p);
    }
}
} // namespace

bool Mesh::has_attribute(const std::string& name) const {
    if (name == "vertex_color") return !vertex_color.empty();
    if (name == "face_color") return !face_color.empty();
    for (const auto* list : {&vertex_attributes, &face_attributes})
        for (const MeshAttributeArray& a : *list)
            if (a.name == name) return true;
    return false;
}

void Scene::finalize() {
    has_mesh_attributes = false;
    for (const std::vector<Shape>* list : {&shapes, &prototypes})
        for (const Shape& s : *list)
            if (!s.mesh.vertex_color.empty() || !s.mesh.face_color.empty() ||
                !s.mesh.vertex_attributes.empty() || !s.mesh.face_attributes.empty())
                has_mesh_attributes = true;
    for (Shape& proto : prototypes) {
        own_bounds(proto);
        proto.area_f = float(proto.area);
    }
    bool any = false;
    Vec3 lo(kInfinity), hi(-kInfinity);
    for (Shape& s : shapes) {
        if (s.kind == Shape::Kind::Instance) {
            const Shape& proto = prototypes[size_t(s.prototype)];
            instance_bounds(s, proto, s.bounds_lo, s.bounds_hi);
            s.area = instance_area(s, proto);
            if (!instance_is_similarity(s, &s.area_scale)) s.area_scale = 0.f;
        } else {
            own_bounds(s);
        }
        if (s.bounds_lo.x <= s.bounds_hi.x) {
            lo = glm::min(lo, s.bounds_lo);
            hi = glm::max(hi, s.bounds_hi);
            any = true;
        }
    }
    for (const Emitter& e : emitters)
        if (e.kind == Emitter::Kind::Point || e.kind == Emitter::Kind::Spot ||
            e.kind == Emitter::Kind::Projector) {
            lo = glm::min(lo, e.position);
            hi = glm::max(hi, e.position);
            any = true;
        }
    if (!any) lo = hi = Vec3(0.f);
    bounds_lo = lo;
    bounds_hi = hi;
    recenter();
    for (Shape& s : shapes) { // after recentring: records hold positions
        s.area_f = float(s.area);
        s.emitter_triangles.clear();
        if (s.emitter >= 0 && s.kind == Shape::Kind::Triangles)
            for (uint32_t t = 0; t < s.mesh.tris.size(); ++t)
                s.emitter_triangles.push_back(triangle_record(s, t));
    }

    std::vector<double> areas;
    for (const Shape& s : shapes)
        areas.push_back(s.area);
    shape_area = {};
    if (!shapes.empty()) shape_area.build(areas);

    // Emitters are picked by their sampling_weight alone, as Mitsuba 0.6 and 3 pick them. An
    // estimate of power misleads beside an environment, whose power grows with the scene's
    // bounds: a spot next to a dim constant got 7 % of the picks, and its noise failed Mitsuba
    // 3's reference test (94 % of pixels; 100 % with this rule).
    std::vector<double> weights;
    infinite_emitters.clear();
    for (size_t i = 0; i < emitters.size(); ++i) {
        if (emitter_flags(emitters[i]) & GL_EMITTER_INFINITE) infinite_emitters.push_back(int(i));
        weights.push_back(emitters[i].sampling_weight);
    }
    emitter_pick.build(weights);
}

} // namespace gilab
