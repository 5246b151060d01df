// The host's ray queries: single, batched and coherent-batched closest hits agree record for
// record, batched occlusion agrees with single (in batches large and small), and a hit's error
// bound covers the exact point at its barycentrics.
#include "model/geometry.hpp"
#include "model/shading.hpp"
#include "render/accel.hpp"
#include "render/context.hpp"
#include "render/film.hpp"
#include "render/ray_kernels.hpp"
#include "render/sampler.hpp"
#include "scene_helpers.hpp"

#include <gilab/lanes.hpp>
#include <gilab/sampling.hpp>

#include <cstring>
#include <memory>
#include <random>

using namespace gilab;
using namespace gilab::test;

namespace {

Scene box() { return load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml", {}); }

// The same hit, field for field; where two coincident surfaces tie (the boxes stand on the
// floor: their bottom faces lie in its plane), which one a traversal order reports is not
// specified, so a tie only has to agree in distance and count as one. Returns true for a tie.
bool expect_same(const gl_hit& a, const gl_hit& b) {
    if (a.shape != b.shape || a.prim != b.prim) {
        EXPECT_NEAR(a.t, b.t, 1e-5f * a.t) << "shapes " << a.shape << " and " << b.shape;
        return true;
    }
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.p.x, b.p.x);
    EXPECT_EQ(a.p.y, b.p.y);
    EXPECT_EQ(a.p.z, b.p.z);
    EXPECT_EQ(a.ns.x, b.ns.x);
    EXPECT_EQ(a.u, b.u);
    return false;
}

} // namespace

TEST(Queries, SingleBatchedAndCoherentHitsAgree) {
    Scene s = box();
    Accel accel(s);
    accel.set_kernels(RayKernels{}); // streams, whichever kernel this CPU was measured to prefer
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    // a fan of rays from one point (coherent) followed by rays from anywhere (incoherent)
    std::vector<gl_ray> rays;
    for (int i = 0; i < 300; ++i) {
        Vec3 d = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
        Vec3 o = i < 150 ? Vec3(0.1f, 1.2f, 0.4f)
                         : Vec3(0.9f * u(rng), 1 + 0.9f * u(rng), 0.9f * u(rng));
        rays.push_back({to_gl(o), to_gl(d), 0.f, kInfinity});
    }
    // In one batch (Embree's stream kernels) and in batches of 7 (traced one by one).
    for (uint32_t batch : {uint32_t(rays.size()), 7u}) {
        std::vector<gl_hit> batched(rays.size()), coherent(rays.size());
        std::vector<int32_t> hit_b(rays.size()), hit_c(rays.size());
        for (uint32_t b = 0; b < rays.size(); b += batch) {
            uint32_t n = std::min(batch, uint32_t(rays.size()) - b);
            accel.intersect_n(&rays[b], &batched[b], &hit_b[b], n);
            accel.intersect_n(&rays[b], &coherent[b], &hit_c[b], n, true);
        }
        int hits = 0, ties = 0;
        for (size_t i = 0; i < rays.size(); ++i) {
            gl_hit single;
            bool h = accel.intersect(rays[i], single);
            ASSERT_EQ(h, bool(hit_b[i])) << i;
            ASSERT_EQ(h, bool(hit_c[i])) << i;
            if (!h) continue;
            ++hits;
            ties += expect_same(single, batched[i]);
            ties += expect_same(single, coherent[i]);
        }
        EXPECT_GT(hits, 150) << batch; // the room is closed but for its front
        EXPECT_LE(ties, 6) << batch;   // rays that start inside a box and hit its floor
    }
}

TEST(Queries, BatchedOcclusionAgreesWithSingle) {
    Scene s = box();
    Accel accel(s);
    accel.set_kernels(RayKernels{}); // streams, whichever kernel this CPU was measured to prefer
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.95f, 0.95f);
    std::vector<gl_ray> segments; // between points anywhere in the room
    for (int i = 0; i < 300; ++i) {
        Vec3 a(u(rng), 1 + u(rng), u(rng)), b(u(rng), 1 + u(rng), u(rng));
        segments.push_back({to_gl(a), to_gl(b - a), 0.f, kSegmentEnd});
    }
    // A full batch of lanes (Embree's stream kernels) and batches of 5 (traced one by one).
    std::vector<int32_t> active(GL_LANES, 1);
    for (uint32_t batch : {uint32_t(GL_LANES), 5u}) {
        std::vector<int32_t> occ(segments.size());
        for (uint32_t b = 0; b < segments.size(); b += batch) {
            uint32_t n = std::min(batch, uint32_t(segments.size()) - b);
            auto lanes = std::make_unique<SegmentLanes>();
            for (uint32_t i = 0; i < n; ++i) {
                const gl_ray& r = segments[b + i];
                lanes->ox[i] = r.org.x, lanes->oy[i] = r.org.y, lanes->oz[i] = r.org.z;
                lanes->dx[i] = r.dir.x, lanes->dy[i] = r.dir.y, lanes->dz[i] = r.dir.z;
            }
            EXPECT_EQ(accel.occluded_lanes(*lanes, active.data(), n, &occ[b]), n);
        }
        int blocked = 0;
        for (size_t i = 0; i < segments.size(); ++i) {
            const gl_ray& r = segments[i];
            bool single = accel.occluded(to_vec(r.org), to_vec(r.dir), r.tmax);
            ASSERT_EQ(single, bool(occ[i])) << i << " in batches of " << batch;
            blocked += single;
        }
        EXPECT_GT(blocked, 30);  // the two boxes stand between many pairs of points
        EXPECT_LT(blocked, 270); // and not between all
    }
}

// The host's occluded_n (the shadow rays of bdpt's connections, between points with their
// normals and error bounds) answers every pair as occluded does: points on the room's surfaces
// and in its air (no normal), in one call of more pairs than a batch of lanes and in calls of 5.
TEST(Queries, SegmentsBetweenPointsAgreeWithSingle) {
    Scene s = box();
    Accel accel(s);
    Film film(s.film);
    Sampler sampler(s.sampler);
    RenderContext ctx(s, accel, film, sampler, 1, nullptr);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-0.95f, 0.95f);
    auto point = [&](bool on_surface) {
        Vec3 o(u(rng), 1 + u(rng), u(rng));
        if (!on_surface) return gl_point{to_gl(o), {0, 0, 0}, {0, 0, 0}};
        gl_hit h;
        while (!accel.intersect(
            {to_gl(o), to_gl(glm::normalize(Vec3(u(rng), u(rng), u(rng)))), 0.f, kInfinity}, h)) {
        }
        return gl_point{h.p, h.ng, h.p_error};
    };
    std::vector<gl_point> a, b;
    for (int i = 0; i < 300; ++i) {
        a.push_back(point(i % 3 != 0));
        b.push_back(point(i % 5 != 0));
    }
    for (uint32_t batch : {uint32_t(a.size()), 5u}) {
        std::vector<int32_t> occ(a.size(), -1);
        for (uint32_t k = 0; k < a.size(); k += batch)
            ctx.api.occluded_n(&ctx, &a[k], &b[k], &occ[k],
                               std::min(batch, uint32_t(a.size()) - k));
        int blocked = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            int single = ctx.api.occluded(&ctx, &a[i], &b[i]);
            ASSERT_EQ(single, occ[i]) << i << " in batches of " << batch;
            blocked += single;
        }
        EXPECT_GT(blocked, 30);  // the boxes stand between many pairs, and surfaces face away
        EXPECT_LT(blocked, 270); // but not between all
    }
}

// Accel's lanes forms (trace_lanes, occluded_lanes) answer every lane as the per-ray queries
// do, bit for bit: meshes with and without vertex normals and uv, flipped normals, spheres,
// and instances of a group (turned and scaled) of a cube, a sphere and a smooth mesh; and a
// scene of spheres alone, which has no triangle records. Inactive lanes are not traced.
TEST(Queries, LanesAnswerAsSingleRays) {
    const std::string mesh = std::string(GILAB_SOURCE_DIR) + "/scenes/meshes/icosphere.ply";
    const std::string mixed = R"(
      <shape type="rectangle"><transform name="to_world"><scale value="3"/>
        <translate z="-2"/></transform></shape>
      <shape type="ply"><string name="filename" value=")" +
                              mesh + R"("/>
        <transform name="to_world"><translate x="-1"/></transform></shape>
      <shape type="cube"><boolean name="flip_normals" value="true"/>
        <transform name="to_world"><scale value="4"/></transform></shape>
      <shape type="sphere"><point name="center" x="1" y="1" z="0"/>
        <float name="radius" value="0.5"/></shape>
      <shape type="shapegroup" id="g">
        <shape type="cube"><transform name="to_world"><scale value="0.3"/></transform></shape>
        <shape type="sphere"><point name="center" x="0" y="0.6" z="0"/>
          <float name="radius" value="0.2"/></shape>
        <shape type="ply"><string name="filename" value=")" +
                              mesh + R"("/>
          <transform name="to_world"><translate x="0.7"/><scale value="0.4"/></transform></shape>
      </shape>
      <shape type="instance"><ref id="g"/><transform name="to_world">
        <translate x="1" y="-1.5"/></transform></shape>
      <shape type="instance"><ref id="g"/><transform name="to_world"><scale x="1" y="2" z="1"/>
        <rotate y="1" angle="40"/><translate x="-1.5" y="1.5" z="1"/></transform></shape>)";
    const std::string spheres = R"(<shape type="sphere"><float name="radius" value="2"/></shape>)";
    for (const std::string& body : {mixed, spheres}) {
        Scene s = load_str(scene3(body));
        Accel accel(s);
        std::mt19937 rng(8);
        std::uniform_real_distribution<float> u(-1.f, 1.f);
        auto lanes = std::make_unique<gl_lanes>();
        gl_lanes& l = *lanes;
        l.n = GL_LANES;
        for (uint32_t i = 0; i < l.n; ++i) {
            Vec3 o = 1.9f * Vec3(u(rng), u(rng), u(rng)),
                 d = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
            l.active[i] = i % 5 != 3;
            l.ox[i] = o.x, l.oy[i] = o.y, l.oz[i] = o.z, l.dx[i] = d.x, l.dy[i] = d.y,
            l.dz[i] = d.z;
            l.tmin[i] = 0.f, l.tmax[i] = kInfinity;
        }
        uint32_t active = 0;
        for (uint32_t i = 0; i < l.n; ++i)
            active += l.active[i] != 0;
        int kinds[3] = {0, 0, 0}; // hits on own meshes, spheres, instances
        for (bool coherent : {false, true}) {
            EXPECT_EQ(accel.intersect_lanes(l, coherent), active); // the rays it traced
            for (uint32_t i = 0; i < l.n; ++i) {
                if (!l.active[i]) {
                    EXPECT_FALSE(l.found[i]) << i;
                    continue;
                }
                gl_hit single;
                gl_ray r{{l.ox[i], l.oy[i], l.oz[i]}, {l.dx[i], l.dy[i], l.dz[i]}, 0.f, kInfinity};
                ASSERT_EQ(accel.intersect(r, single), bool(l.found[i])) << i;
                if (!l.found[i]) {
                    EXPECT_EQ(l.bsdf[i], -1);
                    continue;
                }
                gl_hit h = lane_hit(l, i);
                EXPECT_EQ(std::memcmp(&h, &single, sizeof(gl_hit)), 0) << "lane " << i;
                const Shape& sh = s.shapes[h.shape];
                kinds[sh.kind == Shape::Kind::Instance ? 2
                      : sh.kind == Shape::Kind::Sphere ? 1
                                                       : 0]++;
            }
        }
        if (body == mixed) {
            EXPECT_TRUE(kinds[0] > 50 && kinds[1] > 5 && kinds[2] > 5)
                << kinds[0] << " " << kinds[1] << " " << kinds[2];
        } else {
            EXPECT_GT(kinds[1], 200);
        }

        // Shadow segments between the hit points and random points.
        auto seg = std::make_unique<SegmentLanes>();
        int32_t occ[GL_LANES];
        for (uint32_t i = 0; i < l.n; ++i) {
            seg->ox[i] = l.ox[i], seg->oy[i] = l.oy[i], seg->oz[i] = l.oz[i];
            seg->dx[i] = 2 * u(rng), seg->dy[i] = 2 * u(rng), seg->dz[i] = 2 * u(rng);
        }
        EXPECT_EQ(accel.occluded_lanes(*seg, l.active, l.n, occ), active);
        int blocked = 0;
        for (uint32_t i = 0; i < l.n; ++i) {
            bool single = l.active[i] &&
                          accel.occluded(Vec3(seg->ox[i], seg->oy[i], seg->oz[i]),
                                         Vec3(seg->dx[i], seg->dy[i], seg->dz[i]), kSegmentEnd);
            EXPECT_EQ(single, bool(occ[i])) << i;
            blocked += single;
        }
        if (body == mixed) {
            EXPECT_TRUE(blocked > 10 && blocked < 190) << blocked;
        }
    }
}

// A scene of spheres alone has no triangle records: batched queries must not look for any
// (under UBSan, binding a record reference into the empty table fails this test). Spheres are
// gilab's own user geometry, one test for every kernel: the hits agree bit for bit, as on
// triangles (Embree's built-in spheres rounded differently in packets).
TEST(Queries, BatchedHitsOnSpheresAlone) {
    Scene s = load_str(scene3(R"(<shape type="sphere"><float name="radius" value="2"/></shape>
        <shape type="sphere"><point name="center" x="0.5" y="0" z="0"/>
            <float name="radius" value="0.25"/></shape>)"));
    Accel accel(s);
    accel.set_kernels(RayKernels{}); // streams, whichever kernel this CPU was measured to prefer
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    std::vector<gl_ray> rays;
    for (int i = 0; i < 100; ++i)
        rays.push_back(
            {{0.f, 0.f, 0.f}, to_gl(glm::normalize(Vec3(u(rng), u(rng), u(rng)))), 0.f, kInfinity});
    for (bool coherent : {false, true}) {
        std::vector<gl_hit> hits(rays.size());
        std::vector<int32_t> found(rays.size());
        accel.intersect_n(rays.data(), hits.data(), found.data(), uint32_t(rays.size()), coherent);
        for (size_t i = 0; i < rays.size(); ++i) {
            gl_hit single;
            ASSERT_TRUE(found[i]) << i; // every ray from the centre leaves through a sphere
            ASSERT_TRUE(accel.intersect(rays[i], single));
            EXPECT_EQ(single.shape, hits[i].shape) << i;
            EXPECT_EQ(single.t, hits[i].t) << i;
            EXPECT_EQ(to_vec(single.p), to_vec(hits[i].p)) << i;
            EXPECT_EQ(to_vec(single.ng), to_vec(hits[i].ng)) << i;
        }
    }
}

TEST(Queries, ErrorBoundCoversTheExactPoint) {
    // a triangle far from the origin and one straddling it, at random barycentrics
    Scene s;
    for (Vec3 offset : {Vec3(0.f), Vec3(1234.5f, -800.25f, 77.f)}) {
        Shape sh;
        sh.mesh.p = {offset + Vec3(-0.3f, 0.1f, 0.7f), offset + Vec3(0.9f, -0.2f, 0.35f),
                     offset + Vec3(0.1f, 0.8f, -0.6f)};
        sh.mesh.tris = {{0, 1, 2}};
        s.shapes.push_back(sh);
    }
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (const Shape& sh : s.shapes) {
        TriangleRecord r = triangle_record(sh, 0);
        for (int i = 0; i < 10000; ++i) {
            float b1 = u(rng), b2 = u(rng);
            if (b1 + b2 > 1.f) b1 = 1.f - b1, b2 = 1.f - b2;
            gl_point p = triangle_point(r, b1, b2);
            for (int k = 0; k < 3; ++k) {
                double b0 = 1.0 - double(b1) - double(b2);
                double exact = b0 * sh.mesh.p[0][k] + double(b1) * sh.mesh.p[1][k] +
                               double(b2) * sh.mesh.p[2][k];
                double got = k == 0 ? p.p.x : k == 1 ? p.p.y : p.p.z;
                double err = k == 0 ? p.p_error.x : k == 1 ? p.p_error.y : p.p_error.z;
                ASSERT_LE(std::abs(got - exact), err) << "axis " << k << " at " << b1 << ", " << b2;
            }
        }
    }
}

// Rays from inside a closed, rotated cube aimed exactly at its triangles' edges (diagonals

// The spawned origin is the offset point moved one float step (std::nextafter) in the
// offset's direction on each axis, bit for bit: zeros of either sign, infinities, values near
// zero and large ones, offsets of both signs and none.
TEST(Queries, OffsetOriginStepsOneFloatAway) {
    auto reference = [](Vec3 p, Vec3 err, Vec3 n, Vec3 w) {
        float d = glm::dot(glm::abs(n), err);
        Vec3 offset = glm::dot(w, n) < 0.f ? -(d * n) : d * n, po = p + offset;
        for (int i = 0; i < 3; ++i)
            if (offset[i] != 0.f)
                po[i] = std::nextafter(po[i], offset[i] > 0.f ? kInfinity : -kInfinity);
        return po;
    };
    const float specials[] = {0.f,     -0.f,  1e-45f, -1e-45f,   1e-30f,    -3.5f,
                              7.25e4f, 1e30f, -1e30f, kInfinity, -kInfinity};
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> pick(0, 10);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    for (int i = 0; i < 200000; ++i) {
        auto coordinate = [&] {
            return i % 2 ? specials[pick(rng)] : u(rng) * std::exp2(float(pick(rng) * 6 - 30));
        };
        Vec3 p(coordinate(), coordinate(), coordinate());
        Vec3 n = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
        if (i % 3 == 0) n[pick(rng) % 3] = 0.f; // an axis with no offset
        Vec3 err = glm::abs(Vec3(u(rng), u(rng), u(rng))) * (i % 5 ? 1e-6f : 0.f);
        Vec3 w(u(rng), u(rng), u(rng));
        Vec3 got = offset_ray_origin(p, err, n, w), want = reference(p, err, n, w);
        for (int k = 0; k < 3; ++k) {
            uint32_t a, b;
            std::memcpy(&a, &got[k], 4);
            std::memcpy(&b, &want[k], 4);
            if (std::isnan(want[k])) continue; // inf - inf: nothing to step
            ASSERT_EQ(a, b) << "axis " << k << " of p " << p[k] << ", offset along n " << n[k];
        }
    }
}
// included): Embree's default traversal lets some pass between the two triangles of an edge,
// its robust mode (Mitsuba 3's embree_use_robust_intersections) none. Random directions do not
// find the gap (none in 2e7 when this was written), which is why robust mode is not gilab's
// default; the scene switch must reach Embree, which the first count proves.
TEST(Queries, RobustModeIsWatertightAtSharedEdges) {
    auto escaped = [](bool robust) {
        Scene s = load_str(scene3(std::string(robust ? "<boolean name=\"embree_use_robust_"
                                                       "intersections\" value=\"true\"/>"
                                                     : "") +
                                  R"(<shape type="cube"><transform name="to_world">
                                       <scale x="0.7" y="0.9" z="0.8"/><rotate y="1" angle="17"/>
                                       <rotate x="1" angle="31"/><translate x="0.1" y="0.2"/>
                                     </transform></shape>)"));
        EXPECT_EQ(s.robust_intersections, robust);
        Accel accel(s);
        const Mesh& m = s.shapes.at(0).mesh;
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> u(0.f, 1.f);
        int count = 0;
        for (int i = 0; i < 200000; ++i) {
            const glm::uvec3& t = m.tris[rng() % m.tris.size()];
            int e = int(rng() % 3);
            Vec3 a = m.p[t[e]], b = m.p[t[(e + 1) % 3]];
            Vec3 target = glm::mix(a, b, u(rng));
            Vec3 o =
                Vec3(0.1f, 0.2f, 0.f) + 0.3f * Vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f);
            gl_hit h;
            if (!accel.intersect({to_gl(o), to_gl(target - o), 0.f, kInfinity}, h)) ++count;
        }
        return count;
    };
    int fast = escaped(false), robust = escaped(true);
    std::printf("edge-aimed rays escaping a closed cube: %d of 200000 by default, %d robust\n",
                fast, robust);
    EXPECT_GT(fast, 0);
    EXPECT_EQ(robust, 0);
}

// The two BVH builders the host chooses between (Accel measures which is faster on the scene)
// answer every query the same: closest hits record for record, occlusion ray for ray, on the
// box and on a room with a glass sphere (user geometry).
TEST(Queries, MortonAndSahBvhsAnswerAlike) {
    for (const char* file : {"/scenes/cornell-box.xml", "/scenes/peer/cbox-glass-sphere.xml"}) {
        Scene s = load_scene(std::string(GILAB_SOURCE_DIR) + file, {});
        Accel sah(s, BvhChoice::Sah), morton(s, BvhChoice::Morton);
        EXPECT_FALSE(sah.kernels().bvh.morton);
        EXPECT_TRUE(morton.kernels().bvh.morton);
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> u(-0.95f, 0.95f);
        int hits = 0, ties = 0, blocked = 0;
        for (int i = 0; i < 2000; ++i) {
            Vec3 o(u(rng), 1 + u(rng), u(rng)), b(u(rng), 1 + u(rng), u(rng));
            gl_ray ray{to_gl(o), to_gl(glm::normalize(b - o)), 0.f, kInfinity};
            gl_hit hs, hm;
            bool a = sah.intersect(ray, hs), c = morton.intersect(ray, hm);
            ASSERT_EQ(a, c) << file << " ray " << i;
            if (a) {
                ++hits;
                ties += expect_same(hs, hm);
            }
            bool os = sah.occluded(o, b - o, 1.f), om = morton.occluded(o, b - o, 1.f);
            ASSERT_EQ(os, om) << file << " segment " << i;
            blocked += os;
        }
        EXPECT_GT(hits, 1500) << file;
        EXPECT_LE(ties, 20) << file; // rays from inside a box onto the floor it stands on
        EXPECT_GT(blocked, 100) << file;
    }
}

// A process renders many scenes one after another (the Python module, a host embedding
// gilab): more accelerators than the system has thread-specific keys (1024), each built and
// queried. Embree 3 keeps a key per device it makes; one device per accelerator failed here
// after about a thousand.
TEST(Queries, ManyAcceleratorsInOneProcess) {
    Scene s = load_scene(std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml", {});
    Scene empty;
    empty.finalize();
    Accel first(s, BvhChoice::Sah);
    gl_ray ray{to_gl(Vec3(0.f, 1.f, 3.f)), to_gl(Vec3(0.f, 0.f, -1.f)), 0.f, kInfinity};
    gl_hit want;
    ASSERT_TRUE(first.intersect(ray, want));
    for (int i = 0; i < 1100; ++i) {
        Accel a(empty, BvhChoice::Sah);
        gl_hit h;
        ASSERT_FALSE(a.intersect(ray, h)) << "accelerator " << i;
    }
    Accel last(s, BvhChoice::Sah); // and scenes built after them still answer
    gl_hit h;
    ASSERT_TRUE(last.intersect(ray, h));
    EXPECT_EQ(h.t, want.t);
    EXPECT_EQ(h.shape, want.shape);
}

// bsdf_eta (interface 14), which Russian roulette multiplies out of the throughput as Mitsuba
// does: the IOR on wi's side over wo's where the pair refracts, 1 where it reflects, and 1 for
// surfaces that do not refract (thin sheets, masks' transparency, opaque BSDFs); wrappers give
// their refracting member's.
TEST(Queries, BsdfEtaIsTheRelativeIorThePairCrosses) {
    Scene s = load_str(scene3(R"(
      <bsdf type="dielectric" id="glass"><float name="int_ior" value="1.5"/></bsdf>
      <bsdf type="roughdielectric" id="rough"><float name="alpha" value="0.2"/>
        <float name="int_ior" value="1.33"/></bsdf>
      <bsdf type="thindielectric" id="thin"><float name="int_ior" value="1.5"/></bsdf>
      <bsdf type="principled" id="principled"><float name="spec_trans" value="0.8"/>
        <float name="eta" value="1.4"/></bsdf>
      <bsdf type="mask" id="mask"><float name="opacity" value="0.5"/><ref id="glass"/></bsdf>
      <bsdf type="bumpmap" id="bumped"><texture type="checkerboard" name="arg"/><ref id="rough"/></bsdf>
      <bsdf type="diffuse" id="diffuse"/>
      <bsdf type="twosided" id="twosided"><ref id="glass"/></bsdf>
      <shape type="sphere"><ref id="glass"/></shape> <shape type="sphere"><ref id="rough"/></shape>
      <shape type="sphere"><ref id="thin"/></shape> <shape type="sphere"><ref id="principled"/></shape>
      <shape type="sphere"><ref id="mask"/></shape> <shape type="sphere"><ref id="bumped"/></shape>
      <shape type="sphere"><ref id="diffuse"/></shape>
      <shape type="sphere"><ref id="twosided"/></shape>)"));
    const std::pair<const char*, float> want[] = {
        {"glass", 1.5f}, {"rough", 1.33f},  {"thin", 1.f},   {"principled", 1.4f},
        {"mask", 1.5f},  {"bumped", 1.33f}, {"diffuse", 1.f}};
    for (const auto& [name, ior] : want) {
        gl_hit h{};
        h.ng = h.ns = {0.f, 0.f, 1.f};
        h.bsdf = -1;
        for (size_t i = 0; i < s.bsdfs.size(); ++i)
            if (s.bsdfs[i]->name == name) h.bsdf = int32_t(i);
        ASSERT_GE(h.bsdf, 0) << name;
        Vec3 up = glm::normalize(Vec3(0.3f, 0.f, 1.f)),
             down = glm::normalize(Vec3(-0.2f, 0.f, -1.f));
        // (exterior: air's 1.000277, Mitsuba's default)
        EXPECT_NEAR(bsdf_eta(s, h, up, down), ior, 1e-3f * ior) << name << ": entering";
        EXPECT_NEAR(bsdf_eta(s, h, down, up), 1.f / ior, 1e-3f / ior) << name << ": leaving";
        EXPECT_EQ(bsdf_eta(s, h, up, Vec3(-up.x, 0.f, up.z)), 1.f) << name << ": reflected";
    }
    // a twosided dielectric is glass seen from either side: entered from the back too
    gl_hit h{};
    h.ng = h.ns = {0.f, 0.f, 1.f};
    for (size_t i = 0; i < s.bsdfs.size(); ++i)
        if (s.bsdfs[i]->name == "twosided") h.bsdf = int32_t(i);
    Vec3 up = glm::normalize(Vec3(0.3f, 0.f, 1.f)), down = glm::normalize(Vec3(-0.2f, 0.f, -1.f));
    EXPECT_NEAR(bsdf_eta(s, h, up, down), 1.5f, 1.5e-3f);
    EXPECT_NEAR(bsdf_eta(s, h, down, up), 1.5f, 1.5e-3f);
}

// A twosided wrapper of one diffuse BSDF takes the world-space Lambert path on either side
// (BsdfNode::lambert_two_sided); it answers as the general path through TwoSided and the
// shading frame does, here for the same BSDF given as two equal members (which the fast path
// does not take): front and back, shading normals bent off the geometric one, wi on either
// side, radiance and importance.
TEST(Queries, TwoSidedDiffuseFastPathAnswersAsTheGeneralOne) {
    Scene s = load_str(scene3(R"(
      <bsdf type="diffuse" id="d"><rgb name="reflectance" value="0.7, 0.4, 0.2"/></bsdf>
      <bsdf type="diffuse" id="d2"><rgb name="reflectance" value="0.7, 0.4, 0.2"/></bsdf>
      <bsdf type="twosided" id="fast"><ref id="d"/></bsdf>
      <bsdf type="twosided" id="general"><ref id="d"/><ref id="d2"/></bsdf>
      <shape type="sphere"><ref id="fast"/></shape> <shape type="sphere"><ref id="general"/></shape>)"));
    auto index = [&](const char* name) {
        for (size_t i = 0; i < s.bsdfs.size(); ++i)
            if (s.bsdfs[i]->name == name) return int32_t(i);
        return int32_t(-1);
    };
    ASSERT_GE(index("fast"), 0);
    ASSERT_GE(index("general"), 0);
    ASSERT_TRUE(s.bsdfs[index("fast")]->lambert_two_sided);
    ASSERT_FALSE(s.bsdfs[index("general")]->lambert_two_sided);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> U(0.f, 1.f);
    auto dir = [&] { return square_to_uniform_sphere({U(rng), U(rng)}); };
    int answered = 0, sampled = 0;
    for (int k = 0; k < 4000; ++k) {
        gl_hit fast{}, general{};
        Vec3 ng = dir(), ns = glm::normalize(ng + 0.3f * dir());
        fast.ng = general.ng = {ng.x, ng.y, ng.z};
        fast.ns = general.ns = {ns.x, ns.y, ns.z};
        fast.bsdf = index("fast"), general.bsdf = index("general");
        Vec3 wo = dir(), wi = dir();
        for (int mode : {GL_MODE_RADIANCE, GL_MODE_IMPORTANCE}) {
            Color a = bsdf_eval(s, fast, wo, wi, mode), b = bsdf_eval(s, general, wo, wi, mode);
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(a[c], b[c], 2e-5f * (1.f + b[c])) << k;
            float pa = 0.f, pb = 0.f, ra = 0.f, rb = 0.f;
            a = bsdf_eval_pdf(s, fast, wo, wi, mode, pa, &ra);
            b = bsdf_eval_pdf(s, general, wo, wi, mode, pb, &rb);
            ASSERT_NEAR(a.x, b.x, 2e-5f * (1.f + b.x)) << k;
            ASSERT_NEAR(pa, pb, 2e-5f * (1.f + pb)) << k;
            ASSERT_NEAR(ra, rb, 2e-5f * (1.f + rb)) << k;
            answered += b.x > 0.f;
            // the two build different frames, so the same numbers give other directions: each
            // sample is judged by the general path's density and value at its direction
            gl_bsdf_sample out{};
            if (bsdf_sample(s, fast, wo, U(rng), {U(rng), U(rng)}, mode, out)) {
                Vec3 w = to_vec(out.wi);
                float p = bsdf_pdf(s, general, wo, w);
                Color f = bsdf_eval(s, general, wo, w, mode);
                ASSERT_NEAR(out.pdf, p, 2e-5f * (1.f + p)) << k;
                ASSERT_NEAR(out.weight.r, f.x / p, 2e-4f * (1.f + f.x / p)) << k;
                ++sampled;
            }
        }
        ASSERT_NEAR(bsdf_bound(s, fast, wo, wi, 0.9f), bsdf_bound(s, general, wo, wi, 0.9f), 1e-5f)
            << k;
    }
    // both sides answered: about a quarter of random pairs lie on one side of both normals
    EXPECT_GT(answered, 1200);
    EXPECT_GT(sampled, 3000);
}
