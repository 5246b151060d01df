// Shapes: meshes from files and Mitsuba's built-in rectangle, cube, disk and sphere.
#include "scene/loader_internal.hpp"
#include "scene/mesh_io.hpp"

#include "util/log.hpp"

#include <glm/gtc/matrix_inverse.hpp>

namespace gilab {

namespace {

// Flat built-in shapes carry no vertex normals: the shading normal is the geometric one.
// Texture coordinates follow Mitsuba 3, whose v = 0 is an image's top row: in gilab's
// bottom-up convention the rectangle's local +y edge is v = 0 (checked against Mitsuba's
// reference render of a textured rectangle light).
Mesh make_rectangle() {
    Mesh m;
    m.p = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.uv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    m.tris = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

Mesh make_cube() {
    Mesh m;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = -1; side <= 1; side += 2) {
            Vec3 n(0.f);
            n[axis] = float(side);
            Vec3 a(0.f), b(0.f);
            a[(axis + 1) % 3] = 1.f;
            b[(axis + 2) % 3] = 1.f;
            if (side < 0) std::swap(a, b); // keep counter-clockwise seen from outside
            uint32_t base = uint32_t(m.p.size());
            Vec3 c = n;
            m.p.insert(m.p.end(), {c - a - b, c + a - b, c + a + b, c - a + b});
            m.uv.insert(m.uv.end(), {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
            m.tris.push_back({base, base + 1, base + 2});
            m.tris.push_back({base, base + 2, base + 3});
        }
    return m;
}

Mesh make_disk() {
    constexpr int kSegments = 256; // area error below 1e-4 relative to pi r^2
    Mesh m;
    m.p.push_back({0, 0, 0});
    m.uv.push_back({0.5f, 0.5f});
    for (int i = 0; i < kSegments; ++i) {
        float phi = 2.f * kPi * float(i) / kSegments;
        m.p.push_back({std::cos(phi), std::sin(phi), 0});
        m.uv.push_back({0.5f + 0.5f * std::cos(phi), 0.5f + 0.5f * std::sin(phi)});
    }
    for (int i = 0; i < kSegments; ++i)
        m.tris.push_back({0u, uint32_t(1 + i), uint32_t(1 + (i + 1) % kSegments)});
    return m;
}

void transform_mesh(Mesh& m, const glm::mat4& to_world) {
    glm::mat3 normal_m = glm::inverseTranspose(glm::mat3(to_world));
    for (Vec3& p : m.p)
        p = Vec3(to_world * glm::vec4(p, 1.f));
    for (Vec3& n : m.n) {
        Vec3 t = normal_m * n;
        float len = glm::length(t);
        n = len > 0.f ? t / len : t;
    }
}

} // namespace

void Loader::build_shape(const XmlNode& node) {
    Properties p = props(node);
    Shape s;
    s.name = p.id().empty() ? p.type() : p.id();
    glm::mat4 to_world = p.get_transform("to_world", glm::mat4(1.f));
    const std::string& type = p.type();
    if (type == "obj" || type == "ply") {
        if (!p.has("filename"))
            throw SceneError(node.loc, "<shape type=\"" + type + "\"> needs a filename");
        std::string file = resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
        s.mesh = type == "obj" ? load_obj(file, p.loc_of("filename"))
                               : load_ply(file, p.loc_of("filename"));
        s.name = file;
        if (p.get_bool("face_normals", false)) s.mesh.n.clear();
        if (!p.get_bool("flip_tex_coords", true))
            for (Vec2& uv : s.mesh.uv)
                uv.y = 1.f - uv.y;
    } else if (type == "rectangle") {
        s.mesh = make_rectangle();
    } else if (type == "cube") {
        s.mesh = make_cube();
    } else if (type == "disk") {
        s.mesh = make_disk();
    } else if (type == "sphere") {
        s.kind = Shape::Kind::Sphere;
        Vec3 center = p.get_point("center", Vec3(0.f));
        float radius = p.get_float("radius", 1.f);
        if (!(radius > 0.f)) throw SceneError(p.loc_of("radius"), "sphere radius must be positive");
        s.center = Vec3(to_world * glm::vec4(center, 1.f));
        s.radius = radius * glm::length(Vec3(to_world[0]));
    } else {
        throw SceneError(node.loc, "shape type \"" + type +
                                       "\" is not supported; expected obj, ply, "
                                       "rectangle, cube, disk or sphere");
    }
    if (s.kind == Shape::Kind::Triangles) {
        transform_mesh(s.mesh, to_world);
        s.mesh.p.reserve(s.mesh.p.size() + 1); // Embree reads the last vertex as 16 bytes
        for (const Vec3& v : s.mesh.p)
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                throw SceneError(node.loc,
                                 "shape '" + s.name + "' has non-finite vertices after to_world");
        std::vector<double> areas;
        areas.reserve(s.mesh.tris.size());
        for (const glm::uvec3& t : s.mesh.tris) {
            Vec3 e1 = s.mesh.p[t.y] - s.mesh.p[t.x], e2 = s.mesh.p[t.z] - s.mesh.p[t.x];
            areas.push_back(0.5 * glm::length(glm::cross(e1, e2)));
        }
        s.triangle_area.build(areas);
        s.area = s.triangle_area.total;
    } else {
        s.area = 4.0 * kPi * double(s.radius) * s.radius;
    }
    s.flip_normals = p.get_bool("flip_normals", false);

    int shape_index = int(scene_.shapes.size());
    std::vector<ChildObject> bsdfs = p.children("bsdf");
    if (bsdfs.size() > 1) throw SceneError(bsdfs[1].loc, "a shape takes at most one <bsdf>");
    if (!bsdfs.empty()) s.bsdf = build_bsdf(bsdfs[0]);
    std::vector<ChildObject> emitters = p.children("emitter");
    if (emitters.size() > 1)
        throw SceneError(emitters[1].loc, "a shape takes at most one <emitter>");
    scene_.shapes.push_back(std::move(s));
    if (!emitters.empty()) {
        if (emitters[0].node->attr_or("type", "") != "area")
            throw SceneError(emitters[0].loc, "an emitter inside a <shape> must be type=\"area\"");
        if (scene_.shapes[shape_index].area <= 0.0)
            throw SceneError(emitters[0].loc, "an area emitter needs a shape with nonzero area");
        int e = build_emitter(*emitters[0].node, shape_index);
        scene_.shapes[shape_index].emitter = e;
    }
    finish(p);
}

} // namespace gilab
