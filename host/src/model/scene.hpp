// Phase 3 output: the validated, render-ready scene. Plain data plus the methods that sample
// it; the Embree acceleration structure lives in Accel, the C interface in host_api.cpp.
#pragma once

#include "model/bsdf/bsdf_node.hpp"
#include "model/camera.hpp"
#include "model/curves.hpp"
#include "model/distribution.hpp"
#include "model/envmap.hpp"
#include "model/medium/medium.hpp"
#include "model/sdf_grid.hpp"
#include "model/texture.hpp"
#include "plugin_registry/integrator_desc.hpp"

#include <gilab/math.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gilab {

struct Mesh {
    std::vector<Vec3> p;  // capacity > size: Embree reads the last vertex as 16 bytes
    std::vector<Vec3> n;  // per-vertex shading normals, may be empty
    std::vector<Vec2> uv; // may be empty
    std::vector<glm::uvec3> tris;
    // PLY colour attributes (Mitsuba's vertex_color and face_color), linear RGB; may be empty.
    std::vector<Color> vertex_color;
    std::vector<Color> face_color; // per triangle: a polygon's colour on each of its triangles
    // Other PLY attributes, named as Mitsuba 3 names them (vertex_NAME, face_NAME): per vertex,
    // or per triangle as face_color is.
    std::vector<MeshAttributeArray> vertex_attributes, face_attributes;
    bool has_attribute(const std::string& name) const;
};

// What a hit record needs of one triangle, precomputed into one cache line: a hit then costs
// one memory access instead of an index fetch followed by three vertex fetches, and no
// cross product or square root.
struct alignas(64) TriangleRecord {
    Vec3 p0, e1, e2; // vertex 0 and the edges to vertices 1 and 2
    Vec3 ng;         // unit geometric normal, flip_normals applied
    float err;       // conservative absolute error bound of an interpolated position, any axis
    glm::uvec3 v;    // vertex indices, for interpolated shading normals and uv
};
static_assert(sizeof(TriangleRecord) == 64, "one cache line per triangle");

struct Shape {
    // Instance: one member of a <shapegroup> placed by an <instance>. Its geometry, records and
    // BSDF are the prototype's (Scene::prototypes, in the group's space), shared by every
    // instance: what it owns is its transform.
    enum class Kind { Triangles, Sphere, Curve, SdfGrid, Instance };
    Kind kind = Kind::Triangles;
    int prototype = -1;                       // instance: index into Scene::prototypes
    int group = -1, member = -1;              // instance: Scene::groups[group][member]
    glm::mat4 to_world{1.f}, from_world{1.f}; // instance: group space <-> world
    float area_scale = 1.f; // instance: world area / group area; 0 when it varies over the shape
    Vec3 bounds_lo{0.f}, bounds_hi{0.f}; // own space (prototypes: the group's)
    Mesh mesh;
    Vec3 center{0.f};
    float radius = 1.f;
    glm::mat3 rotation{1.f}; // sphere: its own frame, to_world's rotation (uv and tangents)
    bool flip_normals = false;
    int bsdf = -1;
    int emitter = -1;
    // Media on either side (indices into Scene::media, -1 vacuum): interior against the
    // normal, exterior along it. A shape with neither is no medium boundary.
    int interior = -1, exterior = -1;
    bool medium_boundary() const { return interior >= 0 || exterior >= 0; }
    double area = 0;
    float area_f = 0.f;                            // the same in float, for the hot sampling path
    Distribution1D triangle_area;                  // for sampling points on an emitting mesh
    std::vector<TriangleRecord> emitter_triangles; // an emitting mesh's records, for sampling
    std::string name;                              // for messages
    // Last, after what every hit reads: the rare kinds' data.
    std::shared_ptr<Curves> curves; // curve: its control points in world space
    std::shared_ptr<SdfGrid> sdf;   // sdfgrid: its values and to_world
};

struct Emitter {
    enum class Kind { Area, Point, Spot, Projector, Constant, Directional, Envmap };
    Kind kind = Kind::Area;
    Color radiance{0.f};                             // area, constant
    std::shared_ptr<const Texture> radiance_texture; // area (optional)
    Color intensity{0.f};                            // point, spot
    Color irradiance{0.f};                           // directional
    int shape = -1;                                  // area
    Vec3 position{0.f};                              // point, spot, projector
    Vec3 direction{0.f, 0.f, 1.f}; // spot and projector axis, directional travel direction
    Vec3 axis_x{1.f, 0.f, 0.f}, axis_y{0.f, 1.f, 0.f}; // spot and projector frame (to_world)
    float cos_cutoff = 0.f, cos_falloff_start = 1.f, cutoff = 0.f, beam_width = 0.f; // spot
    std::shared_ptr<const Texture> texture; // spot: modulates intensity; projector: irradiance
    float scale = 1.f;                      // projector
    float tan_x = 1.f, tan_y = 1.f;         // projector image plane half-extent at z = 1
    std::shared_ptr<const EnvMap> envmap;   // envmap
    float sampling_weight = 1.f;            // the pick probability is in proportion to it
    int medium = -1; // where its light starts: a nested <medium>, an area emitter's exterior
    std::string name;
};

// A film without <rfilter> filters as Mitsuba 0.6 and 3 do: gaussian, stddev 0.5, radius 4
// stddev.
struct FilterDesc {
    enum class Kind { Box, Tent, Gaussian };
    Kind kind = Kind::Gaussian;
    float radius = 2.f;
    float stddev = 0.5f;
    float eval(float dx, float dy) const;
};

struct FilmDesc {
    int width = 768, height = 576;
    std::string pixel_format = "rgb"; // rgb, rgba, luminance
    std::string component_format = "float16";
    FilterDesc filter;
};

struct SamplerDesc {
    // How pixels draw their samples; StratifiedStandIn stands stratified samples in for a
    // low-discrepancy sampler gilab does not have (with a warning).
    enum class Pattern { Independent, Stratified, StratifiedStandIn };
    std::string type = "independent";
    Pattern pattern = Pattern::Independent;
    int sample_count = 4;
    uint64_t seed = 0;
};

struct Scene {
    std::string path;                      // scene file
    std::vector<std::string> source_files; // every file read: XML, includes, meshes, textures
    std::vector<Shape> shapes;
    std::vector<Shape> prototypes;        // every <shapegroup>'s members, in the group's space
    std::vector<std::vector<int>> groups; // each <shapegroup>: its members' prototype indices
    std::vector<std::unique_ptr<BsdfNode>> bsdfs;
    std::vector<Emitter> emitters;
    std::vector<std::unique_ptr<Medium>> media;
    int sensor_medium = -1;
    Camera camera;
    FilmDesc film;
    SamplerDesc sampler;
    IntegratorDesc integrator;
    Vec3 bounds_lo{0.f}, bounds_hi{0.f};
    Vec3 world_origin{0.f}; // where the scene file's origin is: finalize() may recenter
    Distribution1D emitter_pick;
    Distribution1D shape_area; // for area-uniform points on all surfaces
    std::vector<int> infinite_emitters;
    bool has_mesh_attributes = false; // some mesh has PLY colours (finalize)
    // Embree's robust traversal (Mitsuba 3's embree_use_robust_intersections, default off):
    // no ray passes between two triangles that share an edge, at about 15 % of a render's time
    bool robust_intersections = false;

    Vec3 bounds_center() const { return 0.5f * (bounds_lo + bounds_hi); }
    float bounds_radius() const { return 0.5f * glm::length(bounds_hi - bounds_lo); }
    // After loading: bounds (recentred when far from the origin) and the emitters' pick
    // distribution.
    void finalize();
    void recenter();
};

} // namespace gilab
