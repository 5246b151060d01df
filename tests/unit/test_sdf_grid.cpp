// Mitsuba 3's sdfgrid: Mitsuba's .vol files and their errors, hits on the trilinear zero set of
// a sphere's distance against the sphere, from outside and inside, occlusion that agrees with
// intersection, and the refusals (emitting grids, imperfect shadow maps, grids the surface
// never crosses).
#include "load/volume_io.hpp"
#include "render/accel.hpp"
#include "scene_helpers.hpp"

#include <cstring>
#include <random>

using namespace gilab;
using namespace gilab::test;

namespace {

// A .vol file (version 3, float32) of `values` over an nx x ny x nz grid, `channels` each.
std::string write_vol(const std::string& name, glm::ivec3 n, int channels,
                      const std::vector<float>& values, int version = 3, int encoding = 1) {
    std::string bytes = "VOL";
    bytes.push_back(char(version));
    auto put = [&](const void* p, size_t k) { bytes.append(static_cast<const char*>(p), k); };
    int32_t head[5] = {encoding, n.x, n.y, n.z, channels};
    put(head, sizeof head);
    float bounds[6] = {0, 0, 0, 1, 1, 1};
    put(bounds, sizeof bounds);
    put(values.data(), values.size() * 4);
    return write_temp(name, bytes);
}

constexpr int kN = 33;                // grid points per axis
const Vec3 kCentre(0.5f, 0.5f, 0.5f); // of the sphere, in the grid's [0, 1]^3
constexpr float kRadius = 0.3f;

std::string sphere_vol() {
    std::vector<float> v;
    for (int z = 0; z < kN; ++z)
        for (int y = 0; y < kN; ++y)
            for (int x = 0; x < kN; ++x)
                v.push_back(glm::length(Vec3(x, y, z) / float(kN - 1) - kCentre) - kRadius);
    return write_vol(test_unique("sdf_sphere.vol"), glm::ivec3(kN), 1, v);
}

std::string sdf_shape(const std::string& file, const std::string& extra = "") {
    return "<shape type=\"sdfgrid\"><string name=\"filename\" value=\"" + file + "\"/>" + extra +
           "</shape>";
}

} // namespace

// A sphere's distance sampled on a grid: its zero set is the sphere to within the trilinear
// interpolation's error (about h^2 / 8 r for spacing h), seen from outside and from inside.
TEST(SdfGrid, SphereDistanceHitsTheSphere) {
    for (const char* normals : {"smooth", "analytic"}) {
        Scene sc = load_str(scene3(sdf_shape(sphere_vol(), "<string name=\"normals\" value=\"" +
                                                               std::string(normals) + "\"/>")));
        Accel a(sc);
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<float> u(-1.f, 1.f);
        int hits = 0;
        for (int i = 0; i < 3000; ++i) {
            Vec3 d = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
            bool inside = i % 3 == 0;
            Vec3 o = inside ? kCentre + 0.1f * Vec3(u(rng), u(rng), u(rng))
                            : kCentre - 2.f * d + 0.2f * Vec3(u(rng), u(rng), u(rng));
            gl_ray r{to_gl(o), to_gl(d), 0.f, kInfinity};
            gl_hit h;
            bool hit = a.intersect(r, h);
            EXPECT_EQ(hit, a.occluded(o, 10.f * d, 1.f)) << i;
            if (!hit) {
                EXPECT_FALSE(inside) << i; // a ray from inside always leaves through the surface
                continue;
            }
            ++hits;
            Vec3 p = to_vec(h.p), radial = glm::normalize(p - kCentre);
            EXPECT_NEAR(glm::length(p - kCentre), kRadius, 2e-3f) << i;
            EXPECT_GT(glm::dot(to_vec(h.ng), radial), 0.995f) << normals << " " << i;
            EXPECT_GT(glm::dot(to_vec(h.ns), radial), 0.995f) << normals << " " << i;
            EXPECT_EQ(glm::dot(to_vec(h.ng), d) > 0.f, inside) << i;
        }
        EXPECT_GT(hits, 1500);
    }
}

// to_world places the grid's [0, 1]^3, and a hit's normal turns with it.
TEST(SdfGrid, ToWorldPlacesTheUnitCube) {
    Scene sc = load_str(scene3(sdf_shape(sphere_vol(), R"(<transform name="to_world">
        <scale x="2" y="4" z="2"/><translate x="10" y="0" z="0"/></transform>)")));
    Accel a(sc);
    gl_hit h;
    // (the scene is far from the origin for its size: finalize moved it by world_origin)
    auto ray = [&](Vec3 o, Vec3 d) {
        return gl_ray{to_gl(o - sc.world_origin), to_gl(d), 0.f, kInfinity};
    };
    // the sphere becomes an ellipsoid about (11, 2, 1) with semi-axes 0.6, 1.2, 0.6
    ASSERT_TRUE(a.intersect(ray({11.f, 10.f, 1.f}, {0.f, -1.f, 0.f}), h));
    EXPECT_NEAR(h.p.y + sc.world_origin.y, 3.2f, 5e-3f);
    // (the trilinear gradient tilts by a few degrees at a voxel's edge; to_world's stretch
    // doubles that)
    EXPECT_GT(h.ng.y, 0.98f);
    ASSERT_TRUE(a.intersect(ray({0.f, 2.f, 1.f}, {1.f, 0.f, 0.f}), h));
    EXPECT_NEAR(h.p.x + sc.world_origin.x, 10.4f, 5e-3f);
    EXPECT_LT(h.ng.x, -0.98f);
}

TEST(SdfGrid, BadGridsAndUsesAreLocatedErrors) {
    std::vector<float> one(8, 1.f), signs = {1, 1, 1, 1, -1, -1, -1, -1};
    auto expect = [](const std::string& file, const std::string& what,
                     const std::string& extra = "", const std::string& integrator = "") {
        expect_scene_error(scene3(integrator + "\n" + sdf_shape(file, extra)), what, 3);
    };
    expect(write_vol("sdf_never_crossed.vol", {2, 2, 2}, 1, one), "never change sign");
    expect(write_vol("sdf_two_channels.vol", {2, 2, 2}, 2, std::vector<float>(16, 0.f)),
           "2 channels");
    expect(write_vol("sdf_version.vol", {2, 2, 2}, 1, signs, 2), "version 2");
    expect(write_vol("sdf_encoding.vol", {2, 2, 2}, 1, signs, 3, 2), "encoding 2");
    expect(write_vol("sdf_truncated.vol", {4, 4, 4}, 1, signs), "truncated");
    expect(write_vol("sdf_flat.vol", {1, 2, 2}, 1, std::vector<float>(4, 0.f)),
           "at least 2 points per axis");
    std::vector<float> nan = signs;
    nan[3] = std::nanf("");
    expect(write_vol("sdf_nan.vol", {2, 2, 2}, 1, nan), "not finite");
    expect(write_temp("sdf_not_vol.vol", "PLY and more bytes than a header needs, surely.."),
           "no 'VOL' magic");
    std::string ok = write_vol("sdf_ok.vol", {2, 2, 2}, 1, signs);
    expect(ok, "not one of smooth, analytic", "<string name=\"normals\" value=\"flat\"/>");
    expect_scene_error(scene3(sdf_shape(ok, "\n<emitter type=\"area\"/>")), "cannot emit", 3);
    expect_scene_error(scene3("<integrator type=\"ir\">\n<string name=\"visibility\" "
                              "value=\"ism\"/></integrator>\n" +
                              sdf_shape(ok)),
                       "visibility=ism", 3);
}

// Rays leaving the surface from a hit, offset by its error bound, never meet it again at once:
// the root is found to double precision and the bound covers the rest.
TEST(SdfGrid, RaysLeavingAHitDoNotMeetItAgain) {
    Scene sc = load_str(scene3(sdf_shape(sphere_vol())));
    Accel a(sc);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    int left = 0, again = 0;
    for (int i = 0; i < 20000; ++i) {
        Vec3 d = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
        gl_hit h;
        if (!a.intersect({to_gl(kCentre - 2.f * d), to_gl(d), 0.f, kInfinity}, h)) continue;
        Vec3 n = to_vec(h.ng), w = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
        if (glm::dot(w, n) < 0.f) w = -w;
        Vec3 o = offset_ray_origin(to_vec(h.p), to_vec(h.p_error), n, w);
        gl_hit h2;
        ++left;
        // a meeting nearer than a tenth of a voxel (1 / 320) is the surface it left
        if (a.intersect({to_gl(o), to_gl(w), 0.f, kInfinity}, h2) && h2.t < 1.f / 320.f) ++again;
    }
    EXPECT_GT(left, 5000);
    EXPECT_EQ(again, 0) << "of " << left;
}
