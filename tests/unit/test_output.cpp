// Output: OCIO display transforms, EXR channels, atomic writes, and thread-count independence.
#include "io/image_io.hpp"
#include "render_util.hpp"
#include "scene_helpers.hpp"
#include "util/zeroed_array.hpp"

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imageio.h>

#include <fstream>

using namespace gilab;
using namespace gilab::test;

namespace {
Image flat(float v, int w = 4, int h = 2) {
    Image img;
    img.width = w;
    img.height = h;
    img.data.assign(size_t(w) * h * 3, v);
    return img;
}
int first_byte(const std::string& png) {
    auto in = OIIO::ImageInput::open(png);
    std::vector<unsigned char> px(size_t(in->spec().width) * in->spec().height * 3);
    in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data());
    return px[0];
}
} // namespace

// The film's buffers: zero without being written, huge-page aligned from 2 MiB, moved not copied.
TEST(Output, ZeroedArraysStartZeroAndMoveTheirPages) {
    for (size_t n :
         {size_t(0), size_t(3), size_t(3) << 18, (size_t(5) << 20) / sizeof(double) + 1}) {
        ZeroedArray<double> a(n);
        ASSERT_EQ(a.size(), n);
        if (n == 0) {
            EXPECT_EQ(a.data(), nullptr);
            continue;
        }
        if (n * sizeof(double) >= (size_t(2) << 20)) {
            EXPECT_EQ(reinterpret_cast<uintptr_t>(a.data()) % (uintptr_t(2) << 20), 0u);
        }
        size_t nonzero = 0;
        for (size_t i = 0; i < n; ++i)
            nonzero += a[i] != 0.0;
        EXPECT_EQ(nonzero, 0u) << n;
        a[0] = 1.0, a[n - 1] = 2.0; // both ends are the array's own
        const double* pages = a.data();
        ZeroedArray<double> b(std::move(a));
        EXPECT_EQ(a.data(), nullptr);
        EXPECT_EQ(a.size(), 0u);
        EXPECT_EQ(b.data(), pages);
        EXPECT_EQ(b[0] + b[n - 1], 3.0);
        ZeroedArray<double> c(1);
        c = std::move(b);
        EXPECT_EQ(c.data(), pages);
        EXPECT_EQ(c.size(), n);
    }
}

TEST(Output, StandardViewIsTheSrgbCurve) {
    std::string png = ::testing::TempDir() + "/std.png";
    write_display(png, flat(0.18f), {});
    // linear 0.18 -> sRGB 0.4614 -> 118
    EXPECT_EQ(first_byte(png), 118);
    DisplayOptions stops;
    stops.exposure = 1.f; // 0.36 -> 0.6343 -> 162
    write_display(png, flat(0.18f), stops);
    EXPECT_EQ(first_byte(png), 162);
}

TEST(Output, AcesViewAndBadNames) {
    std::string png = ::testing::TempDir() + "/aces.png";
    DisplayOptions aces;
    aces.view = "ACES 1.0 - SDR Video";
    write_display(png, flat(0.18f), aces);
    int v = first_byte(png);
    EXPECT_GT(v, 90); // a filmic tone curve: mid grey lands darker than the plain sRGB curve
    EXPECT_LT(v, 118);
    DisplayOptions bad;
    bad.display = "P3";
    EXPECT_THROW(write_display(png, flat(0.18f), bad), Error);
    bad.display.clear();
    bad.view = "Nope";
    EXPECT_THROW(write_display(png, flat(0.18f), bad), Error);
    bad.view.clear();
    bad.config = ::testing::TempDir() + "/missing.ocio";
    EXPECT_THROW(write_display(png, flat(0.18f), bad), Error);
}

TEST(Output, ExrChannelsPrecisionAndNoNonFinite) {
    Image img = flat(0.5f);
    img.data[0] = std::nanf("");
    img.data[1] = INFINITY;
    std::string p = ::testing::TempDir() + "/lum.exr";
    ExrOptions eo;
    eo.half = false;
    eo.channels = "luminance";
    eo.metadata["integrator"] = "path";
    write_exr(p, img, eo);
    auto in = OIIO::ImageInput::open(p);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().nchannels, 1);
    EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(in->spec().get_string_attribute("gilab:integrator"), "path");
    std::vector<float> px(8);
    in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, px.data());
    for (float v : px)
        EXPECT_TRUE(std::isfinite(v));
}

TEST(Output, WriteFailureLeavesNoFileBehind) {
    std::string dir = ::testing::TempDir() + "/no_such_dir/x.exr";
    EXPECT_THROW(write_exr(dir, flat(1.f), {}), Error);
    EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(Output, SameImageForAnyThreadCount) {
    Scene s = load_scene(
        std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml",
        LoadOptions{
            {{"res", "48"}, {"spp", "8"}}, false, std::nullopt, std::nullopt, std::nullopt});
    s.film.filter.kind = FilterDesc::Kind::Gaussian; // overlapping footprints across tiles
    s.film.filter.radius = 2.f;
    RenderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    RenderResult a = render(s, plugins(), one), b = render(s, plugins(), two);
    ASSERT_EQ(a.image.data.size(), b.image.data.size());
    EXPECT_EQ(0, std::memcmp(a.image.data.data(), b.image.data.data(),
                             a.image.data.size() * sizeof(float)));
}

TEST(Output, ShippedConfigHasTheRequiredSpaces) {
    // scene-linear Rec.709 and ACEScg at least, an sRGB display and a standard view
    OCIO_NAMESPACE::ConstConfigRcPtr cfg =
        OCIO_NAMESPACE::Config::CreateFromFile(default_ocio_config().c_str());
    ASSERT_TRUE(cfg);
    EXPECT_NO_THROW(cfg->validate());
    EXPECT_STREQ(cfg->getColorSpace(OCIO_NAMESPACE::ROLE_SCENE_LINEAR)->getName(),
                 "Linear Rec.709 (sRGB)");
    ASSERT_TRUE(cfg->getColorSpace("ACEScg"));
    EXPECT_STREQ(cfg->getDefaultDisplay(), "sRGB");
    EXPECT_STREQ(cfg->getDefaultView("sRGB"), "Standard");
    // ACEScg -> linear Rec.709: pure AP1 red has a negative Rec.709 green (AP1 is wider)
    auto cpu = cfg->getProcessor("ACEScg", "Linear Rec.709 (sRGB)")->getDefaultCPUProcessor();
    float px[3] = {1.f, 0.f, 0.f};
    cpu->applyRGB(px);
    EXPECT_NEAR(px[0], 1.705f, 0.01f);
    EXPECT_LT(px[1], 0.f);
}

// Without the variance, an integrator that does not splat renders in 16-spp passes instead of
// 1-spp ones (render/renderer.cpp): the same samples, summed in another grouping, so the image
// differs by float rounding alone. A pass that rendered other sample indices (repeated or
// skipped ones) would differ by the noise, about 1e-1 here. ptracer splats and keeps its passes.
TEST(Output, PassLengthChangesOnlyTheRounding) {
    for (const char* integrator : {"path", "ptracer"}) {
        Scene s = load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml",
                             LoadOptions{{{"res", "32"}, {"spp", "40"}},
                                         false,
                                         std::string(integrator),
                                         std::nullopt,
                                         std::nullopt});
        RenderOptions with, without;
        with.variance = true;
        without.variance = false;
        RenderResult a = render(s, plugins(), with), b = render(s, plugins(), without);
        ASSERT_EQ(a.spp_done, 40u);
        ASSERT_EQ(b.spp_done, 40u);
        EXPECT_EQ(a.passes, 40u) << integrator; // 1 spp each: the batch variance needs them
        // path: one pass of 1 spp, then 16 a pass (1 + 16 + 16 + 7); ptracer splats: 40 of 1
        EXPECT_EQ(b.passes, std::string(integrator) == "path" ? 4u : 40u) << integrator;
        double worst = 0;
        for (size_t i = 0; i < a.image.data.size(); ++i)
            worst = std::max(worst, std::abs(double(a.image.data[i]) - b.image.data[i]) /
                                        std::max(1e-3, std::abs(double(a.image.data[i]))));
        EXPECT_LE(worst, 1e-5) << integrator;
    }
}

// path over lanes (interface v10: batches of 256 paths in lockstep, the host's vectorized
// kernels where they apply) renders the per-path image, pixel for pixel, to float rounding:
// the lanes draw the same random numbers in the same order and add to the film in the same
// order. Scenes for both the kernels (constant Lambert, a mesh light) and the per-hit code the
// other lanes take (glass, rough conductor, glossy plastic, a point light, a sphere).
TEST(Output, LanesRenderThePerPathImage) {
    // The bundled scenes, and the box as seen by a thin lens with a stratified sampler, whose
    // camera rays the host makes lane by lane (its kernel covers a pinhole and the independent
    // sampler).
    std::ifstream in(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml");
    std::string box((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto replace = [&](const std::string& a, const std::string& b) {
        size_t at = box.find(a);
        ASSERT_NE(at, std::string::npos) << a;
        box.replace(at, a.size(), b);
    };
    replace("<sensor type=\"perspective\">",
            "<sensor type=\"thinlens\"><float name=\"aperture_radius\" value=\"0.05\"/>"
            "<float name=\"focus_distance\" value=\"3\"/>");
    replace("<sampler type=\"independent\">", "<sampler type=\"stratified\">");
    const char* scenes[] = {"cornell-box.xml",
                            "cornell-box-glass.xml",
                            "cornell-box-glossy.xml",
                            "cornell-box-point.xml",
                            "peer/cbox-glass-sphere.xml",
                            "peer/cbox-rough-conductor.xml",
                            nullptr};
    for (const char* name : scenes) {
        Image img[2];
        for (int lanes = 0; lanes < 2; ++lanes) {
            LoadOptions lo;
            lo.defines = {{"res", "48"}, {"spp", "6"}};
            lo.allow_unused = true;
            lo.integrator =
                std::string("path:max_depth=6,rr_depth=3,lanes=") + (lanes ? "true" : "false");
            Scene s =
                name ? load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/" + name, lo)
                     : load_scene_string(
                           box, std::string(GILAB_SOURCE_DIR) + "/scenes/thinlens-box.xml", lo);
            if (!name) {
                EXPECT_EQ(s.camera.kind, Camera::Kind::ThinLens);
            }
            img[lanes] = render(s, plugins(), RenderOptions{}).image;
        }
        if (!name) name = "the thin-lens, stratified box";
        double worst = 0, sum = 0;
        for (size_t i = 0; i < img[0].data.size(); ++i) {
            worst = std::max(worst, std::abs(double(img[0].data[i]) - img[1].data[i]) /
                                        std::max(1e-3, std::abs(double(img[0].data[i]))));
            sum += img[0].data[i];
        }
        EXPECT_GT(sum, 0.0) << name; // the scene rendered something
        EXPECT_LE(worst, 1e-4) << name;
    }
}
