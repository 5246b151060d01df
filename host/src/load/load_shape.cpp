// Shapes: meshes from files, Mitsuba's built-in rectangle, cube, disk, cylinder and sphere,
// and instances of shape groups.
#include "load/loader_internal.hpp"
#include "load/mesh_io.hpp"
#include "load/volume_io.hpp"
#include "model/geometry.hpp"

#include "util/log.hpp"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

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

// Mitsuba 3's cube: six faces of four vertices on the corners (+-1, +-1, +-1), corner c with
// bit k of c the sign of axis k; each face repeats one uv pattern (Mitsuba's (0, 1), (1, 1),
// (1, 0), (0, 0), v flipped for gilab) and is split as Mitsuba splits it.
Mesh make_cube() {
    static const uint32_t corner[24] = {1, 5, 4, 0, 3, 2, 6, 7, 1, 3, 7, 5,
                                        5, 7, 6, 4, 4, 6, 2, 0, 3, 1, 0, 2};
    static const Vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    Mesh m;
    for (uint32_t v = 0; v < 24; ++v) {
        uint32_t c = corner[v];
        m.p.push_back({c & 1 ? 1.f : -1.f, c & 2 ? 1.f : -1.f, c & 4 ? 1.f : -1.f});
        m.uv.push_back(uv[v % 4]);
    }
    for (uint32_t v = 0; v < 24; v += 4) {
        m.tris.push_back({v, v + 1, v + 2});
        m.tris.push_back({v + 3, v, v + 2});
    }
    return m;
}

// Mitsuba's disk: polar texture coordinates, u = r and v = phi / 2 pi (v flipped for gilab).
// Each fan triangle has its own centre vertex at its middle angle, and the rim's first vertex
// is repeated at v = 1, so that v runs 0 to 1 around without a seam; interpolated v is then
// within 1 / 512 of phi / 2 pi, and u within 1e-4 of r.
Mesh make_disk() {
    constexpr int kSegments = 256; // area error below 1e-4 relative to pi r^2
    Mesh m;
    for (int i = 0; i <= kSegments; ++i) {
        float phi = 2.f * kPi * float(i % kSegments) / kSegments;
        m.p.push_back({std::cos(phi), std::sin(phi), 0});
        m.uv.push_back({1.f, 1.f - float(i) / kSegments});
    }
    for (int i = 0; i < kSegments; ++i) {
        uint32_t centre = uint32_t(m.p.size());
        m.p.push_back({0, 0, 0});
        m.uv.push_back({0.f, 1.f - (float(i) + 0.5f) / kSegments});
        m.tris.push_back({centre, uint32_t(i), uint32_t(i + 1)});
    }
    return m;
}

// Mitsuba's cylinder: the unit tube x^2 + y^2 = 1, 0 <= z <= 1, open at both ends, placed by
// translate(p0) * frame(axis) * scale(radius, radius, |p1 - p0|). Tessellated with its exact
// normals at the vertices: 512 segments put the facets within 2e-5 radii of the tube and its
// area within 3e-5 of 2 pi r h. u = phi / 2 pi, v = z, as Mitsuba's (v flipped for gilab).
Mesh make_cylinder(Vec3 p0, Vec3 p1, float radius, glm::mat4& to_local_world) {
    constexpr int kSegments = 512;
    Vec3 d = p1 - p0;
    float length = glm::length(d);
    Vec3 n = d / length;
    // the orthonormal basis of Duff et al. 2017, as Mitsuba's Frame builds it
    float sign = std::copysign(1.f, n.z), a = -1.f / (sign + n.z), b = n.x * n.y * a;
    Vec3 s(1.f + sign * n.x * n.x * a, sign * b, -sign * n.x), t(b, sign + n.y * n.y * a, -n.y);
    glm::mat4 frame(glm::vec4(s, 0.f), glm::vec4(t, 0.f), glm::vec4(n, 0.f),
                    glm::vec4(0.f, 0.f, 0.f, 1.f));
    to_local_world = glm::translate(glm::mat4(1.f), p0) * frame *
                     glm::scale(glm::mat4(1.f), Vec3(radius, radius, length));
    Mesh m;
    for (int i = 0; i <= kSegments; ++i) {
        float phi = 2.f * kPi * float(i) / kSegments;
        Vec3 r(std::cos(phi), std::sin(phi), 0.f);
        for (float z : {0.f, 1.f}) {
            m.p.push_back(r + Vec3(0.f, 0.f, z));
            m.n.push_back(r);
            m.uv.push_back({float(i) / kSegments, 1.f - z});
        }
    }
    for (uint32_t i = 0; i < uint32_t(kSegments); ++i) {
        uint32_t v = 2 * i; // (v, v + 1) at phi_i, (v + 2, v + 3) at phi_i+1
        m.tris.push_back({v, v + 2, v + 3});
        m.tris.push_back({v, v + 3, v + 1});
    }
    return m;
}

// A mirroring map turns the triangles' winding over, as Mitsuba 3 does, so that geometric
// normals stay on the side the vertex normals (mapped by the inverse transpose) point to.
void transform_mesh(Mesh& m, const glm::mat4& to_world) {
    glm::mat3 normal_m = glm::inverseTranspose(glm::mat3(to_world));
    if (glm::determinant(glm::mat3(to_world)) < 0.f)
        for (glm::uvec3& t : m.tris)
            std::swap(t.y, t.z);
    for (Vec3& p : m.p)
        p = Vec3(to_world * glm::vec4(p, 1.f));
    for (Vec3& n : m.n) {
        Vec3 t = normal_m * n;
        float len = glm::length(t);
        n = len > 0.f ? t / len : t;
    }
}

enum class MeshFile { Obj, Ply, Serialized };

// A mesh read from a file, with its normals and texture coordinates as Mitsuba has them.
void mesh_from_file(ShapeBuild& b, MeshFile format) {
    const Properties& p = b.p;
    Shape& s = b.s;
    if (!p.has("filename"))
        throw SceneError(b.node.loc, "<shape type=\"" + p.type() + "\"> needs a filename");
    std::string file = b.loader.resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
    bool flat = false;
    s.name = file;
    using Kind = FilePrefetch::Kind;
    if (format == MeshFile::Obj) {
        auto read = b.loader.prefetch().mesh(Kind::Obj, file, 0, nullptr);
        s.mesh = read ? std::move(*read) : load_obj(file, p.loc_of("filename"));
    } else if (format == MeshFile::Ply) {
        auto read = b.loader.prefetch().mesh(Kind::Ply, file, 0, nullptr);
        s.mesh = read ? std::move(*read) : load_ply(file, p.loc_of("filename"));
    } else {
        int index = p.get_int("shape_index", 0);
        auto read = b.loader.prefetch().mesh(Kind::Serialized, file, index, &flat);
        s.mesh =
            read ? std::move(*read) : load_serialized(file, index, p.loc_of("filename"), &flat);
        s.name = file + "@" + std::to_string(index);
    }
    bool face_normals = p.get_bool("face_normals", flat);
    if (p.legacy() && p.has("max_smooth_angle")) {
        if (face_normals)
            throw SceneError(p.loc_of("max_smooth_angle"),
                             "max_smooth_angle and face_normals cannot both be given (as in "
                             "Mitsuba 0.6)");
        b.smooth_angle = p.get_float("max_smooth_angle", 0.f);
        if (!(b.smooth_angle >= 0.f && b.smooth_angle <= 180.f))
            throw SceneError(p.loc_of("max_smooth_angle"),
                             "max_smooth_angle must be in [0, 180] degrees");
    }
    if (face_normals)
        s.mesh.n.clear();
    else if (s.mesh.n.empty() && b.smooth_angle < 0.f)
        b.smooth_angle = 180.f; // the file has none: Mitsuba's smooth normals
    // gilab's hit v runs bottom-up (shading reads Mitsuba's v as 1 - v). Mitsuba flips an
    // OBJ's v unless flip_tex_coords is false, keeps a PLY's unless it is true, and keeps a
    // serialized mesh's: so an OBJ's file v is gilab's as it stands, the others' turned over.
    bool flip = format == MeshFile::Obj   ? p.get_bool("flip_tex_coords", true)
                : format == MeshFile::Ply ? p.get_bool("flip_tex_coords", false)
                                          : false;
    if (!flip)
        for (Vec2& uv : s.mesh.uv)
            uv.y = 1.f - uv.y;
}

// A mesh handed over in memory (gilab.load_dict): positions, triangles, and optional normals
// and uv in Mitsuba's convention (v runs down the image, as a PLY file's). Checked as a file's
// mesh is checked, since it comes from a program rather than a reader.
void mesh_from_memory(ShapeBuild& b) {
    const Properties& p = b.p;
    if (!b.node.mesh)
        throw SceneError(b.node.loc, "<shape type=\"mesh\"> holds geometry handed over in memory "
                                     "(gilab.load_dict); a scene file names a ply, obj or "
                                     "serialized file instead");
    Mesh m = *b.node.mesh;
    const size_t n = m.p.size();
    if (n == 0 || m.tris.empty())
        throw SceneError(b.node.loc, "the mesh has no vertices or no triangles");
    if (!m.n.empty() && m.n.size() != n)
        throw SceneError(b.node.loc, "the mesh has " + std::to_string(m.n.size()) +
                                         " vertex normals for " + std::to_string(n) + " vertices");
    if (!m.uv.empty() && m.uv.size() != n)
        throw SceneError(b.node.loc, "the mesh has " + std::to_string(m.uv.size()) +
                                         " texture coordinates for " + std::to_string(n) +
                                         " vertices");
    for (size_t t = 0; t < m.tris.size(); ++t)
        for (int c = 0; c < 3; ++c)
            if (m.tris[t][c] >= n)
                throw SceneError(b.node.loc, "triangle " + std::to_string(t) + " names vertex " +
                                                 std::to_string(m.tris[t][c]) + " of " +
                                                 std::to_string(n));
    auto finite = [](const auto& v) {
        for (int i = 0; i < v.length(); ++i)
            if (!std::isfinite(v[i])) return false;
        return true;
    };
    for (size_t i = 0; i < n; ++i)
        if (!finite(m.p[i]) || (!m.n.empty() && !finite(m.n[i])) ||
            (!m.uv.empty() && !finite(m.uv[i])))
            throw SceneError(b.node.loc, "vertex " + std::to_string(i) + " is not finite");
    b.s.name = p.id().empty() ? "mesh" : p.id();
    if (p.get_bool("face_normals", false))
        m.n.clear();
    else if (m.n.empty())
        b.smooth_angle = 180.f; // none given: Mitsuba's smooth normals
    for (Vec2& uv : m.uv)
        uv.y = 1.f - uv.y; // gilab's v runs up
    b.s.mesh = std::move(m);
}

void curves(ShapeBuild& b, Curves::Basis basis) {
    const Properties& p = b.p;
    if (!p.has("filename"))
        throw SceneError(b.node.loc, "<shape type=\"" + p.type() + "\"> needs a filename");
    std::string file = b.loader.resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
    b.s.kind = Shape::Kind::Curve;
    b.s.name = file;
    b.s.curves =
        std::make_shared<Curves>(load_curves(file, basis, b.to_world, p.loc_of("filename")));
}

using P = ElementParam;
const P kSilhouette{"silhouette_sampling_weight", "float", "1",
                    "accepted (only differentiable rendering samples silhouettes)"};
// the media on either side, which make the shape a medium boundary
const P kInterior{"interior", "medium", "(none)", "the medium inside, against the normal"};
const P kExterior{"exterior", "medium", "(none)", "the medium outside, along the normal"};
const std::vector<P> kMesh = {
    kFilenameParam,
    kToWorldParam,
    {"face_normals", "boolean", "false (true for a serialized mesh stored flat)",
     "flat shading: drop the file's vertex normals"},
    {"max_smooth_angle", "float", "(the file's normals)",
     "0.6: smooth vertex normals, split at edges sharper than this many degrees", true},
    kFlipNormalsParam,
    kSilhouette,
    kInterior,
    kExterior};
const std::vector<P> kBuiltin = {kToWorldParam, kFlipNormalsParam, kSilhouette, kInterior,
                                 kExterior};
const std::vector<P> kCurve = {kFilenameParam, kToWorldParam, kSilhouette, kInterior, kExterior};

using R = Registered<ShapeLoad>;
const std::vector<R> kShapes = {
    {{"shape", "obj", "Wavefront OBJ mesh", true, false,
      joined(kMesh,
             {{"flip_tex_coords", "boolean", "true", "v becomes 1 - v, as Mitsuba reads OBJ"}})},
     {[](ShapeBuild& b) { mesh_from_file(b, MeshFile::Obj); }}},
    {{"shape", "ply", "PLY mesh (ASCII or binary), with its colour and other attributes", true,
      false, joined(kMesh, {{"flip_tex_coords", "boolean", "false", "v becomes 1 - v"}})},
     {[](ShapeBuild& b) { mesh_from_file(b, MeshFile::Ply); }}},
    {{"shape", "serialized", "Mitsuba's serialized mesh", true, false,
      joined(kMesh, {{"shape_index", "integer", "0", "which mesh of the file"}})},
     {[](ShapeBuild& b) { mesh_from_file(b, MeshFile::Serialized); }}},
    {{"shape",
      "mesh",
      "a mesh handed over in memory (gilab.load_dict); exported as ply",
      true,
      false,
      {kToWorldParam,
       {"face_normals", "boolean", "false", "flat shading: drop the given vertex normals"},
       kFlipNormalsParam,
       kSilhouette,
       kInterior,
       kExterior}},
     {mesh_from_memory}},
    {{"shape", "rectangle", "the square [-1, 1]^2 at z = 0, facing +z", true, false, kBuiltin},
     {[](ShapeBuild& b) { b.s.mesh = make_rectangle(); }}},
    {{"shape", "cube", "the cube [-1, 1]^3", true, false, kBuiltin},
     {[](ShapeBuild& b) { b.s.mesh = make_cube(); }}},
    {{"shape", "disk", "the unit disk at z = 0, facing +z", true, false, kBuiltin},
     {[](ShapeBuild& b) { b.s.mesh = make_disk(); }}},
    {{"shape", "cylinder", "an open cylinder", true, false,
      joined(kBuiltin, {{"p0", "point", "0, 0, 0", "centre of one end"},
                        {"p1", "point", "0, 0, 1", "centre of the other"},
                        {"radius", "float", "1", "radius"}})},
     {[](ShapeBuild& b) {
         const Properties& p = b.p;
         float radius = p.get_float("radius", 1.f);
         if (!(radius > 0.f))
             throw SceneError(p.loc_of("radius"), "cylinder radius must be positive");
         Vec3 p0 = p.get_point("p0", Vec3(0.f)), p1 = p.get_point("p1", Vec3(0.f, 0.f, 1.f));
         if (!(glm::length(p1 - p0) > 0.f))
             throw SceneError(p.loc_of("p1"), "a cylinder's p0 and p1 must differ");
         glm::mat4 local;
         b.s.mesh = make_cylinder(p0, p1, radius, local);
         b.to_world = b.to_world * local;
     }}},
    {{"shape", "sphere", "an exact sphere", true, false,
      joined(kBuiltin,
             {{"center", "point", "0, 0, 0", "centre"}, {"radius", "float", "1", "radius"}})},
     {[](ShapeBuild& b) {
         const Properties& p = b.p;
         Shape& s = b.s;
         s.kind = Shape::Kind::Sphere;
         Vec3 center = p.get_point("center", Vec3(0.f));
         float radius = p.get_float("radius", 1.f);
         if (!(radius > 0.f))
             throw SceneError(p.loc_of("radius"), "sphere radius must be positive");
         s.center = Vec3(b.to_world * glm::vec4(center, 1.f));
         s.radius = radius * glm::length(Vec3(b.to_world[0]));
         // As Mitsuba: the radius is the image of the x axis, with a warning when the map is
         // not a similarity, and a mirroring map turns the sphere inside out.
         float area_scale;
         if (!is_similarity(glm::mat3(b.to_world), &area_scale))
             warn(p.loc_of("to_world").str() +
                  ": a sphere's to_world scales unevenly or shears; its radius is taken along x, "
                  "as Mitsuba takes it");
         b.mirrored = glm::determinant(glm::mat3(b.to_world)) < 0.f;
         s.rotation = rotation_of(glm::mat3(b.to_world));
     }}},
    {{"shape", "linearcurve", "round linear curves from a text file of x y z radius lines", true,
      false, kCurve},
     {[](ShapeBuild& b) { curves(b, Curves::Basis::Linear); }}},
    {{"shape", "bsplinecurve", "round cubic B-spline curves from the same format", true, false,
      kCurve},
     {[](ShapeBuild& b) { curves(b, Curves::Basis::BSpline); }}},
    {{"shape",
      "sdfgrid",
      "the zero level of a signed distance grid (.vol) over [0, 1]^3",
      true,
      false,
      {kFilenameParam,
       kToWorldParam,
       kSilhouette,
       kInterior,
       kExterior,
       {"normals", "string", "smooth", "smooth (interpolated gradient) or analytic (per voxel)"}}},
     {[](ShapeBuild& b) {
         b.s.kind = Shape::Kind::SdfGrid;
         b.s.sdf = b.loader.sdf_grid(b.node, b.p, b.to_world);
         b.s.name = b.p.get_string("filename", "sdfgrid");
     }}},
    {{"shape", "shapegroup", "shapes to be instanced (not rendered where defined)"},
     {nullptr,
      [](Loader& l, const XmlNode& node, const Properties&) {
          l.build_group(node); // its instances place it
      }}},
    {{"shape", "instance", "a shapegroup, placed by to_world", true, false, {kToWorldParam}},
     {nullptr,
      [](Loader& l, const XmlNode& node, const Properties& p) {
          l.build_instance(node, p);
          l.finish(p);
      }}},
    {{"shape", "ellipsoids", "Mitsuba 3's volumetric primitives", false}},
    {{"shape", "ellipsoidsmesh", "Mitsuba 3's volumetric primitives", false}},
    {{"shape", "heightfield", "0.6's height field", false}},
    {{"shape", "hair", "0.6's hair shape (Mitsuba 3's curves are modelled)", false}},
};

} // namespace

const std::vector<Registered<ShapeLoad>>& shape_types() { return kShapes; }

// A shape's geometry and BSDF, in the space its to_world maps to (the world, or its group's),
// built by its type's geometry loader.
Shape Loader::make_shape(const XmlNode& node, const Properties& p, const ShapeLoad& load) {
    Shape s;
    s.name = p.id().empty() ? p.type() : p.id();
    glm::mat4 to_world = p.get_transform("to_world", glm::mat4(1.f));
    bool mirrored = false; // a sphere under a mirroring to_world
    // Vertex normals computed in world space, as Mitsuba computes them: 180 smooths every
    // vertex, a smaller angle splits the sharper edges (0.6's maxSmoothAngle); -1 keeps the file's.
    float smooth_angle = -1.f;
    ShapeBuild build{*this, node, p, s, to_world, mirrored, smooth_angle};
    load.geometry(build);
    // Every Mitsuba 3 shape takes it; only differentiable rendering samples silhouettes.
    p.get_float("silhouette_sampling_weight", 1.f);
    if (s.kind == Shape::Kind::Triangles) {
        transform_mesh(s.mesh, to_world);
        for (const Vec3& v : s.mesh.p)
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                throw SceneError(node.loc,
                                 "shape '" + s.name + "' has non-finite vertices after to_world");
        if (smooth_angle >= 180.f)
            compute_vertex_normals(s.mesh);
        else if (smooth_angle >= 0.f)
            split_sharp_edges(s.mesh, smooth_angle); // a new vertex array
        s.mesh.p.reserve(s.mesh.p.size() + 1);       // Embree reads the last vertex as 16 bytes
        std::vector<double> areas;
        areas.reserve(s.mesh.tris.size());
        for (const glm::uvec3& t : s.mesh.tris) {
            Vec3 e1 = s.mesh.p[t.y] - s.mesh.p[t.x], e2 = s.mesh.p[t.z] - s.mesh.p[t.x];
            areas.push_back(0.5 * glm::length(glm::cross(e1, e2)));
        }
        s.triangle_area.build(areas);
        s.area = s.triangle_area.total;
    } else if (s.kind == Shape::Kind::Curve) {
        s.area = build_curve_area(*s.curves);
    } else if (s.kind == Shape::Kind::SdfGrid) {
        s.area = 0.0; // as Mitsuba 3's: no points are drawn on it, and it cannot emit
    } else {
        s.area = 4.0 * kPi * double(s.radius) * s.radius;
    }
    // a curve's normal points out of its tube, an SDF's up its gradient, always
    if (s.kind != Shape::Kind::Curve && s.kind != Shape::Kind::SdfGrid)
        s.flip_normals = p.get_bool("flip_normals", false) != mirrored;
    // the media on either side: interior against the normal, exterior along it
    for (const ChildObject& m : p.children("medium"))
        if (m.name != "interior" && m.name != "exterior")
            throw SceneError(m.loc, "a shape's <medium> must be named \"interior\" or "
                                    "\"exterior\" (the side of the surface it fills)");
    if (auto m = p.child_named("interior")) s.interior = build_medium(*m);
    if (auto m = p.child_named("exterior")) s.exterior = build_medium(*m);
    std::vector<ChildObject> bsdfs = p.children("bsdf");
    if (bsdfs.size() > 1) throw SceneError(bsdfs[1].loc, "a shape takes at most one <bsdf>");
    if (!bsdfs.empty()) {
        s.bsdf = build_bsdf(bsdfs[0]);
        std::set<std::string> names;
        mesh_attributes_read(*bsdfs[0].node, names);
        for (const std::string& name : names)
            if (!s.mesh.has_attribute(name))
                throw SceneError(bsdfs[0].loc,
                                 "this BSDF reads the mesh attribute \"" + name +
                                     "\", which shape '" + s.name +
                                     "' does not have (PLY files give r, g, b properties of "
                                     "vertices or faces, or groups NAME_0, NAME_1, NAME_2)");
    }
    return s;
}

// Mitsuba 3's sdfgrid: a one-channel .vol file of distances at the grid's points, the grid
// filling [0, 1]^3 of the shape's space (the file's own bounds are not used, as in Mitsuba).
std::shared_ptr<SdfGrid> Loader::sdf_grid(const XmlNode& node, const Properties& p,
                                          const glm::mat4& to_world) {
    if (!p.has("filename"))
        throw SceneError(node.loc, "<shape type=\"sdfgrid\"> needs a filename (a .vol grid)");
    std::string file = resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
    VolumeFile v = load_volume(file, p.loc_of("filename"));
    if (v.channels != 1)
        throw SceneError(p.loc_of("filename"), "grid file '" + file + "' has " +
                                                   std::to_string(v.channels) +
                                                   " channels; an sdfgrid reads one");
    if (v.res.x < 2 || v.res.y < 2 || v.res.z < 2)
        throw SceneError(p.loc_of("filename"),
                         "grid file '" + file + "' needs at least 2 points per axis (one voxel)");
    auto g = std::make_shared<SdfGrid>();
    g->res = v.res;
    g->values = std::move(v.values);
    g->to_world = to_world;
    g->from_world = glm::inverse(to_world);
    std::string normals = p.get_string("normals", "smooth");
    if (normals != "smooth" && normals != "analytic")
        throw SceneError(p.loc_of("normals"),
                         "normals \"" + normals + "\" is not one of smooth, analytic");
    g->smooth_normals = normals == "smooth";
    find_surface_voxels(*g);
    if (g->voxels.empty())
        throw SceneError(p.loc_of("filename"), "grid file '" + file +
                                                   "' has no voxel the surface crosses (its "
                                                   "values never change sign)");
    return g;
}

// The mesh_attribute names a BSDF's textures read, through <ref>s too.
void Loader::mesh_attributes_read(const XmlNode& n, std::set<std::string>& out) const {
    if (n.tag == "ref") {
        auto it = ids_.find(n.attr_or("id", ""));
        if (it != ids_.end()) mesh_attributes_read(*it->second, out);
        return;
    }
    if (n.tag == "texture" && n.attr_or("type", "") == "mesh_attribute")
        for (const XmlNode& c : n.children)
            if (c.tag == "string" && c.attr_or("name", "") == "name")
                out.insert(c.attr_or("value", ""));
    for (const XmlNode& c : n.children)
        mesh_attributes_read(c, out);
}

// A <shapegroup>'s members go to the scene's prototypes once, however many instances it has.
int Loader::build_group(const XmlNode& node) {
    auto memo = group_memo_.find(&node);
    if (memo != group_memo_.end()) return memo->second;
    Properties p = props(node);
    std::vector<int> members;
    for (const ChildObject& c : p.children("shape")) {
        Properties cp = props(*c.node);
        const ShapeLoad& load = registered_type(shape_types(), cp.type(), cp.legacy(), c.loc).load;
        if (load.place) // a shapegroup or an instance
            throw SceneError(c.loc, "a <shapegroup> cannot contain a shape of type \"" + cp.type() +
                                        "\" (Mitsuba does not nest instancing either)");
        if (!cp.children("emitter").empty())
            throw SceneError(cp.children("emitter")[0].loc,
                             "a shape in a <shapegroup> cannot emit: instances of emitters are "
                             "not supported (nor are they in Mitsuba)");
        members.push_back(int(scene_.prototypes.size()));
        scene_.prototypes.push_back(make_shape(*c.node, cp, load));
        if (scene_.prototypes.back().medium_boundary())
            throw SceneError(c.loc, "a shape in a <shapegroup> cannot bound a medium: instanced "
                                    "media are not modelled");
        finish(cp);
    }
    if (members.empty()) throw SceneError(node.loc, "a <shapegroup> needs at least one <shape>");
    finish(p);
    scene_.groups.push_back(std::move(members));
    return group_memo_[&node] = int(scene_.groups.size()) - 1;
}

void Loader::build_instance(const XmlNode& node, const Properties& p) {
    std::vector<ChildObject> groups = p.children("shape");
    if (groups.size() != 1 || groups[0].node->attr_or("type", "") != "shapegroup")
        throw SceneError(
            groups.empty() ? node.loc : groups.back().loc,
            "an <instance> takes exactly one <shapegroup> (usually <ref id=\"...\"/>)");
    for (const char* child : {"bsdf", "emitter"})
        if (!p.children(child).empty())
            throw SceneError(p.children(child)[0].loc, std::string("an <instance> takes no <") +
                                                           child +
                                                           ">: its group's shapes carry theirs");
    glm::mat4 to_world = p.get_transform("to_world", glm::mat4(1.f));
    int group = build_group(*groups[0].node);
    for (size_t k = 0; k < scene_.groups[size_t(group)].size(); ++k) {
        int proto = scene_.groups[size_t(group)][k];
        Shape s;
        s.kind = Shape::Kind::Instance;
        s.prototype = proto;
        s.group = group;
        s.member = int(k);
        s.to_world = to_world;
        s.from_world = glm::inverse(to_world);
        const Shape& g = scene_.prototypes[size_t(proto)];
        s.bsdf = g.bsdf;
        s.flip_normals = g.flip_normals;
        s.name = (p.id().empty() ? "instance" : p.id()) + " of " + g.name;
        scene_.shapes.push_back(std::move(s));
    }
}

void Loader::build_shape(const XmlNode& node) {
    Properties p = props(node);
    const ShapeLoad& load = registered_type(shape_types(), p.type(), p.legacy(), node.loc).load;
    if (load.place) { // a shapegroup or an instance
        load.place(*this, node, p);
        return;
    }
    int shape_index = int(scene_.shapes.size());
    scene_.shapes.push_back(make_shape(node, p, load));
    std::vector<ChildObject> emitters = p.children("emitter");
    if (emitters.size() > 1)
        throw SceneError(emitters[1].loc, "a shape takes at most one <emitter>");
    if (!emitters.empty()) {
        if (emitters[0].node->attr_or("type", "") != "area")
            throw SceneError(emitters[0].loc, "an emitter inside a <shape> must be type=\"area\"");
        if (scene_.shapes[shape_index].kind == Shape::Kind::Curve ||
            scene_.shapes[shape_index].kind == Shape::Kind::SdfGrid)
            throw SceneError(emitters[0].loc, "a " + p.type() +
                                                  " cannot emit (nor can it in Mitsuba 3, which "
                                                  "samples no points on it)");
        if (scene_.shapes[shape_index].area <= 0.0)
            throw SceneError(emitters[0].loc, "an area emitter needs a shape with nonzero area");
        int e = build_emitter(*emitters[0].node, shape_index);
        scene_.shapes[shape_index].emitter = e;
    }
    // Without a <bsdf>, Mitsuba's defaults: an emitter reflects nothing (0.6 and 3); in a 0.x
    // file a medium boundary is index-matched (0.6's null); anything else is diffuse 0.5.
    Shape& s = scene_.shapes[shape_index];
    if (s.bsdf < 0) {
        std::unique_ptr<BsdfNode> b;
        if (s.emitter >= 0)
            b = make_diffuse(Texture::constant(Color(0.f)));
        else if (p.legacy() && s.medium_boundary())
            b = make_null();
        if (b) {
            s.bsdf = int(scene_.bsdfs.size());
            scene_.bsdfs.push_back(std::move(b));
        }
    }
    finish(p);
}

} // namespace gilab
