// libFuzzer target: Mitsuba's .vol grid reader, and an SDF grid built from what it accepts
// (its surface voxels, and rays through a few of them).
#include "fuzz_target.hpp"
#include "load/volume_io.hpp"
#include "model/sdf_grid.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    gilab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string path = gilab::fuzz::write_input(data, size, ".vol");
    gilab::fuzz::expect_clean([&] {
        gilab::VolumeFile v = gilab::load_volume(path, {"fuzz.xml", 1, 1});
        if (v.channels != 1 || v.res.x < 2 || v.res.y < 2 || v.res.z < 2) return;
        gilab::SdfGrid g;
        g.res = v.res;
        g.values = std::move(v.values);
        gilab::find_surface_voxels(g);
        for (size_t i = 0; i < g.voxels.size() && i < 64; ++i) {
            gilab::Vec3 lo, hi;
            gilab::sdf_voxel_bounds(g, g.voxels[i], lo, hi);
            gilab::Vec3 c = 0.5f * (lo + hi);
            float t = gilab::sdf_voxel_hit(g, g.voxels[i], c - gilab::Vec3(2.f, 1.f, 0.5f),
                                           gilab::Vec3(2.f, 1.f, 0.5f), 0.f, 10.f);
            if (t >= 0.f) (void)g.normal(c - gilab::Vec3(2.f, 1.f, 0.5f) * (1.f - t));
        }
    });
    return 0;
}
