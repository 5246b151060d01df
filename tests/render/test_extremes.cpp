// Numerical stability at the extremes, for every integrator: scaled and far-translated scenes,
// extreme light powers, grazing angles, closed rooms, enclosed lights, thin walls, degenerate
// meshes, albedo 0 and 0.999 at depth 1000, a light 1e-7 from a wall, a 1x1 film, one sample.
// Expected everywhere: no NaN or Inf, and agreement with the unscaled scene within statistics.
// A new integrator joins every case with one line in kIntegrators.
#include "render_util.hpp"
#include "stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace gilab;
using namespace gilab::test;

namespace {

// How light is occluded between VPLs (or path vertices) and shading points: exact rays leak
// nothing beyond rounding; depth maps leak through their bias; none leaks by design.
enum class Visibility { Exact, DepthMap, None };

struct IntegratorUnderTest {
    const char* name;  // test name suffix
    const char* spec;  // --integrator value
    int max_depth_cap; // the plugin's largest max_depth (-1: unbounded allowed)
    Visibility visibility = Visibility::Exact;
};

// Test names and messages show the spec, not the struct's bytes.
void PrintTo(const IntegratorUnderTest& it, std::ostream* os) { *os << it.spec; }

// The largest leak, relative to the open room's mean, each kind of visibility may show.
double leak_bound(Visibility v) { return v == Visibility::Exact ? 1e-6 : 1e-3; }

// One line per integrator. VPL counts are small: the cases test numerics, not convergence.
const IntegratorUnderTest kIntegrators[] = {
    {"path", "path", -1},
    {"bdpt", "bdpt", -1},
    {"ir", "ir:vpl_count=64", -1},
    {"ir_shadowmap", "ir:vpl_count=64,visibility=shadowmap", -1, Visibility::DepthMap},
    {"clamped_ir", "clamped_ir:vpl_count=64", -1},
    {"clamped_ir_compensated", "clamped_ir:vpl_count=64,bias_compensation=true", -1},
    {"clamped_ir_lightcuts", "clamped_ir:vpl_count=64,bias_compensation=true,gather=lightcuts", -1},
    {"vpl", "vpl:vpl_count=64", -1},
    {"rsm", "rsm", 3, Visibility::None},
    // its VPLs are texels of a rasterized map: depth-map precision
    {"rsm_full_visible", "rsm:gather=full,indirect_visibility=true,resolution=8", 3,
     Visibility::DepthMap},
    {"rsm_shadowmap",
     "rsm:gather=full,indirect_visibility=true,visibility=shadowmap,resolution=8,"
     "shadow_map_resolution=64",
     3, Visibility::DepthMap},
};

std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

// A room x in [-1, 1], y in [0, 2], z in [-1, 1] (walls slightly oversized so that their edges
// overlap: no cracks), a light under the ceiling, a box; every coordinate then scaled by
// `scale` and moved by (offset, offset, offset). All coordinates are multiples of 2^-7, so that
// the room moved 1e5 away (where floats are 2^-7 apart) is still exactly the same room.
struct Room {
    double scale = 1, offset = 0;
    double radiance = 10;
    double albedo = 0.6;
    bool closed = true;               // a wall behind the camera too
    bool enclose_light = false;       // the light inside a closed two-sided cube
    double thin_wall = 0;             // > 0: a two-sided slab this thick at y = 1, light above it
    bool grazing = false;             // camera 1e-3 above the floor looking along it; light tilted
    std::string floor_mesh;           // OBJ file for the floor instead of a rectangle
    bool point_light_at_wall = false; // a point light 1e-7 from the back wall instead
    int res = 32, spp = 16;
    uint64_t seed = 0; // one seed for all: VPL sets derive from it, and the pixel variance
                       // knows nothing of the VPL set's own variance
};

// The room's centre, (0, 1, 0), goes to (offset, offset, offset): the far room is the unit
// room moved by an exactly representable amount.
std::string place(const Room& r) {
    return "<translate y=\"-1\"/><scale value=\"" + num(r.scale) + "\"/><translate value=\"" +
           num(r.offset) + ", " + num(r.offset) + ", " + num(r.offset) + "\"/>";
}

std::string point(const Room& r, double x, double y, double z) {
    return num(x * r.scale + r.offset) + ", " + num((y - 1) * r.scale + r.offset) + ", " +
           num(z * r.scale + r.offset);
}

std::string shape(const Room& r, const std::string& type, const std::string& local,
                  const std::string& bsdf, const std::string& extra = "") {
    return "<shape type=\"" + type + "\"><transform name=\"to_world\">" + local + place(r) +
           "</transform>" + bsdf + extra + "</shape>\n";
}

std::string room_xml(const Room& r) {
    std::string white = "<ref id=\"white\"/>", two = "<ref id=\"two\"/>";
    const std::string big = "<scale value=\"1.0078125\"/>";
    std::string cam_from = r.grazing ? point(r, 0, 1e-3, 0.875) : point(r, 0, 0.625, 0.875);
    std::string cam_to = r.grazing ? point(r, 0, 1e-3, -1) : point(r, 0, 0.5, 0);
    if (r.thin_wall > 0) { // below the slab, looking at the floor
        cam_from = point(r, 0, 0.8, 0.8);
        cam_to = point(r, 0, 0, -0.2);
    }
    std::ostringstream x;
    x << "<scene version=\"3.0.0\">\n"
      << "<sensor type=\"perspective\"><float name=\"fov\" value=\"70\"/>"
      // Mitsuba's clip planes are absolute (1e-2, 1e4): they scale with the room
      << "<float name=\"near_clip\" value=\"" << num(1e-3 * r.scale) << "\"/>"
      << "<float name=\"far_clip\" value=\"" << num(1e3 * r.scale) << "\"/>"
      << "<transform name=\"to_world\"><lookat origin=\"" << cam_from << "\" target=\"" << cam_to
      << "\" up=\"0, 1, 0\"/></transform>"
      << "<sampler type=\"independent\"><integer name=\"sample_count\" value=\"" << r.spp
      << "\"/><integer name=\"seed\" value=\"" << r.seed << "\"/></sampler>"
      << "<film type=\"hdrfilm\"><integer name=\"width\" value=\"" << r.res
      << "\"/><integer name=\"height\" value=\"" << r.res
      << "\"/><rfilter type=\"box\"/></film></sensor>\n"
      << "<bsdf type=\"diffuse\" id=\"white\"><rgb name=\"reflectance\" value=\"" << r.albedo
      << "\"/></bsdf>\n"
      << "<bsdf type=\"twosided\" id=\"two\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" "
         "value=\""
      << r.albedo << "\"/></bsdf></bsdf>\n";
    if (r.floor_mesh.empty())
        x << shape(r, "rectangle", big + "<rotate x=\"1\" angle=\"-90\"/>", white);
    else
        x << "<shape type=\"obj\"><string name=\"filename\" value=\"" << r.floor_mesh
          << "\"/><transform name=\"to_world\">" << place(r) << "</transform>" << white
          << "</shape>\n";
    x << shape(r, "rectangle", big + "<rotate x=\"1\" angle=\"90\"/><translate y=\"2\"/>", white)
      << shape(r, "rectangle", big + "<translate y=\"1\" z=\"-1\"/>", white)
      << shape(r, "rectangle", big + "<rotate y=\"1\" angle=\"90\"/><translate x=\"-1\" y=\"1\"/>",
               white)
      << shape(r, "rectangle", big + "<rotate y=\"1\" angle=\"-90\"/><translate x=\"1\" y=\"1\"/>",
               white);
    if (r.closed)
        x << shape(r, "rectangle",
                   big + "<rotate y=\"1\" angle=\"180\"/><translate y=\"1\" z=\"1\"/>", white);
    if (r.thin_wall > 0)
        x << shape(r, "cube",
                   "<scale x=\"1.2\" y=\"" + num(r.thin_wall / 2) +
                       "\" z=\"1.2\"/><translate y=\"1\"/>",
                   two);
    else
        x << shape(r, "cube",
                   "<scale value=\"0.296875\"/><translate x=\"0.34375\" y=\"0.296875\" "
                   "z=\"-0.296875\"/>",
                   white);
    if (r.point_light_at_wall) {
        x << "<emitter type=\"point\"><point name=\"position\" value=\""
          << point(r, 0, 0.5, -1 + 1e-7) << "\"/><rgb name=\"intensity\" value=\""
          << r.radiance * r.scale * r.scale << "\"/></emitter>\n";
    } else {
        std::string tilt = r.grazing ? "<rotate z=\"1\" angle=\"89.9\"/>" : "";
        std::string light_at = r.thin_wall > 0 ? "1.703125" : r.enclose_light ? "1.5" : "1.984375";
        x << shape(r, "rectangle",
                   "<scale value=\"0.25\"/><rotate x=\"1\" angle=\"90\"/>" + tilt +
                       "<translate y=\"" + light_at + "\"/>",
                   "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0\"/></bsdf>",
                   "<emitter type=\"area\"><rgb name=\"radiance\" value=\"" + num(r.radiance) +
                       "\"/></emitter>");
        if (r.enclose_light)
            x << shape(r, "cube", "<scale value=\"0.4\"/><translate y=\"1.5\"/>", two);
    }
    x << "</scene>\n";
    return x.str();
}

std::string with_params(const std::string& spec, const std::string& params) {
    return spec + (spec.find(':') == std::string::npos ? ":" : ",") + params;
}

class Extremes : public ::testing::TestWithParam<IntegratorUnderTest> {
  protected:
    RenderResult render_room(const Room& r, int max_depth = 5) {
        const IntegratorUnderTest& it = GetParam();
        int depth = it.max_depth_cap > 0 ? std::min(max_depth, it.max_depth_cap) : max_depth;
        LoadOptions lo;
        lo.integrator = with_params(it.spec, "max_depth=" + std::to_string(depth));
        Scene s = load_scene_string(room_xml(r),
                                    std::string(GILAB_SOURCE_DIR) + "/tests/data/inline.xml", lo);
        RenderResult res = render(s, plugins(), {});
        expect_finite(res);
        return res;
    }

    void expect_finite(const RenderResult& res) {
        for (float v : res.image.data)
            ASSERT_TRUE(std::isfinite(v)) << GetParam().spec;
        for (float v : res.variance.data)
            ASSERT_TRUE(std::isfinite(v)) << GetParam().spec;
        EXPECT_EQ(res.nonfinite, 0u) << GetParam().spec << ": " << res.nonfinite_report;
    }

    // Per-pixel z-test of a against b / b_scale, and of their means: the same scene rendered
    // twice (different seeds), once transformed.
    void expect_agree(const RenderResult& a, const RenderResult& b, const std::string& what,
                      double a_scale = 1) {
        std::vector<float> ma(a.image.data), va(a.variance.data), mb(b.image.data),
            vb(b.variance.data);
        for (size_t i = 0; i < ma.size(); ++i) {
            ma[i] = float(ma[i] / a_scale);
            va[i] = float(va[i] / (a_scale * a_scale));
        }
        ZTestResult z = z_test(ma, va, mb, vb, 0.001, 1e-4);
        EXPECT_GE(z.pass_fraction(), 0.995)
            << GetParam().spec << " " << what << ": " << z.summary();
        EXPECT_LT(std::abs(z.aggregate_z), 4.5)
            << GetParam().spec << " " << what << ": " << z.summary();
        EXPECT_GT(z.mean_b, 0.0) << what;
    }
};

double image_mean(const Image& img) {
    double s = 0;
    for (float v : img.data)
        s += v;
    return s / double(img.data.size());
}

} // namespace

TEST_P(Extremes, ScaledAndTranslatedRoomsAgreeWithTheUnitRoom) {
    Room unit;
    RenderResult ref = render_room(unit);
    for (double scale : {1e-4, 1e6}) {
        Room r = unit;
        r.scale = scale;
        expect_agree(render_room(r), ref, "scale " + num(scale));
    }
    Room far = unit;
    far.offset = 1e5;
    expect_agree(render_room(far), ref, "translated 1e5");
}

TEST_P(Extremes, ImageScalesLinearlyWithLightPower) {
    Room unit;
    RenderResult ref = render_room(unit);
    for (double k : {1e-8, 1e12}) {
        Room r = unit;
        r.radiance *= k;
        expect_agree(render_room(r), ref, "radiance x " + num(k), k);
    }
}

// The camera 1e-3 above the floor looking along it, the light tilted 89.9 degrees.
TEST_P(Extremes, GrazingCameraAndLightStayFinite) {
    Room r;
    r.grazing = true;
    RenderResult res = render_room(r);
    EXPECT_GT(image_mean(res.image), 0.0) << GetParam().spec;
}

double image_max(const Image& img) {
    double m = 0;
    for (float v : img.data)
        m = std::max(m, double(v));
    return m;
}

// A light inside a closed two-sided cube: not a photon gets out (beyond rounding, or a depth
// map's bias).
TEST_P(Extremes, EnclosedLightLeavesTheRoomBlack) {
    if (GetParam().visibility == Visibility::None)
        GTEST_SKIP() << "no visibility for the indirect light: leaks by design (Rsm.* tests it)";
    Room open_light, enclosed;
    enclosed.enclose_light = true;
    double bound = leak_bound(GetParam().visibility) * image_mean(render_room(open_light).image);
    EXPECT_LE(image_max(render_room(enclosed).image), bound) << GetParam().spec;
}

// A two-sided slab 1e-5 of the room's size thick between the light and the camera: no light
// leaks through, at every scale (ray offsets follow error bounds, not a fixed epsilon).
TEST_P(Extremes, ThinWallDoesNotLeakAtAnyScale) {
    if (GetParam().visibility == Visibility::None)
        GTEST_SKIP() << "no visibility for the indirect light: leaks by design (Rsm.* tests it)";
    double bound = leak_bound(GetParam().visibility) * image_mean(render_room(Room()).image);
    for (double scale : {1e-4, 1.0, 1e6}) {
        Room r;
        r.thin_wall = 1e-5;
        r.scale = scale;
        EXPECT_LE(image_max(render_room(r).image), bound)
            << GetParam().spec << " at scale " << scale;
    }
}

// A floor mesh with zero-area triangles, duplicate vertices and a coincident copy of each
// face renders as the clean two-triangle floor.
TEST_P(Extremes, DegenerateMeshRendersLikeTheCleanOne) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / ("gilab_extremes_" + std::string(GetParam().name));
    fs::create_directories(dir);
    const char* quad = "v -1.01 0 -1.01\nv 1.01 0 -1.01\nv 1.01 0 1.01\nv -1.01 0 1.01\n";
    std::ofstream(dir / "clean.obj") << quad << "f 1 3 2\nf 1 4 3\n";
    std::ofstream(dir / "degenerate.obj")
        << quad << "v -1.01 0 -1.01\nv 0 0 0\nv 0 0 0\n" // a duplicate corner, a repeated point
        << "f 1 3 2\nf 5 4 3\n"                          // the second face through the duplicate
        << "f 1 3 2\nf 1 4 3\n"                          // coincident copies
        << "f 6 7 6\nf 1 2 2\nf 6 6 6\n"                 // zero-area triangles
        << "f 1 3 6\n";                                  // collinear: zero area
    Room clean, degenerate;
    clean.floor_mesh = (dir / "clean.obj").string();
    degenerate.floor_mesh = (dir / "degenerate.obj").string();
    expect_agree(render_room(degenerate), render_room(clean), "degenerate floor mesh");
    fs::remove_all(dir);
}

// Albedo 0: only the light itself is seen. Albedo 0.999 with max_depth 1000 (an open room, so
// that paths end): finite, and brighter than albedo 0.5.
TEST_P(Extremes, AlbedoZeroAndNearOneAtDepth1000) {
    Room black;
    black.albedo = 0;
    black.closed = false;
    RenderResult b = render_room(black, 1000);
    size_t lit = 0;
    for (float v : b.image.data) {
        EXPECT_LE(v, black.radiance * (1 + 1e-5)) << GetParam().spec;
        lit += v > 0;
    }
    EXPECT_LT(double(lit) / double(b.image.data.size()), 0.1) << GetParam().spec;

    Room half = black, bright = black;
    half.albedo = 0.5;
    bright.albedo = 0.999;
    double m_half = image_mean(render_room(half, 1000).image);
    double m_bright = image_mean(render_room(bright, 1000).image);
    EXPECT_GT(m_half, image_mean(b.image)) << GetParam().spec;
    EXPECT_GT(m_bright, 1.5 * m_half) << GetParam().spec;
}

// A point light 1e-7 from the back wall: the VPLs its paths leave there sit in the corner
// singularity (G -> infinity); the output stays finite.
TEST_P(Extremes, LightWithin1e7OfAWallStaysFinite) {
    for (double scale : {1.0, 1e6}) {
        Room r;
        r.point_light_at_wall = true;
        r.scale = scale;
        RenderResult res = render_room(r);
        EXPECT_GT(image_mean(res.image), 0.0) << GetParam().spec;
    }
}

// A 1x1 film, and one sample per pixel.
TEST_P(Extremes, OnePixelFilmAndOneSample) {
    Room pixel;
    pixel.res = 1;
    RenderResult p = render_room(pixel);
    ASSERT_EQ(p.image.data.size(), 3u);
    EXPECT_GT(p.image.data[1], 0.f) << GetParam().spec;
    Room one;
    one.spp = 1;
    RenderResult o = render_room(one);
    EXPECT_EQ(o.spp_done, 1u);
    EXPECT_GT(image_mean(o.image), 0.0) << GetParam().spec;
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, Extremes, ::testing::ValuesIn(kIntegrators),
                         [](const ::testing::TestParamInfo<IntegratorUnderTest>& info) {
                             return std::string(info.param.name);
                         });
