// Incremental instant radiosity (Laine et al. 2007; seed section 3.2) for a moving area light:
// one-bounce VPLs placed evenly in the light's projection, kept across the frames of an
// animation. Each frame: (1) a VPL stays valid while the light still sees it, inside its
// hemisphere; (2) invalid VPLs go, and, while coverage is uneven, valid ones where it is
// densest; (3) new ones go where it is thinnest, a bounded number per frame; (4) every VPL
// gets an equal share of the light's power; (5) all are reprojected for the new light
// position. The VPLs that survive keep their shadow maps: that is the saving.
//
// The projection: a direction with local coordinates (x, y, z) about the light's normal maps
// to (x, y) in the unit disk, so that evenly spread points are cosine-distributed directions,
// the emission of a Lambertian light: equal shares are then the right weights.
#include "coverage.hpp"

#include "../vpl/camera_path.hpp"
#include "../vpl/gather.hpp"
#include "../vpl/shadow_gather.hpp"
#include "../vpl/shadow_map.hpp"

#include <gilab/plugin.hpp>
#include <gilab/sampling.hpp>

#include <memory>
#include <stdexcept>

namespace gilab {
namespace {

using vpl::Receiver;
using vpl::ShadowMaps;
using vpl::Vpl;

const gl_param_def kParams[] = {
    {"vpl_count", GL_PARAM_INT, "256", 1, 1e6, "VPL budget: the count kept in every frame."},
    {"max_removals", GL_PARAM_INT, "32", 0, 1e6,
     "Valid VPLs removed per frame where coverage is densest (invalid ones always go)."},
    {"max_additions", GL_PARAM_INT, "64", 0, 1e6,
     "VPLs added per frame where coverage is thinnest (new shadow maps: the frame's cost)."},
    {"shadow_map_resolution", GL_PARAM_INT, "64", 4, 4096, "Texels per side of a VPL's map."},
    {"shadow_bias", GL_PARAM_FLOAT, "0.01", 0, 1, "Shadow-map depth bias, relative."},
    {"clamping", GL_PARAM_FLOAT, "0.1", 0, 1,
     "As clamped_ir: distances below clamping x the scene's bounding radius count as that "
     "distance (0: none)."},
    {"hide_emitters", GL_PARAM_BOOL, "false", 0, 1, "Hide emitters the camera sees directly."},
    {"seed", GL_PARAM_INT, "0", 0, 1e9, "Seed of the first frame's VPL placement."},
};

// The light as a point with a normal: its centroid and mean normal, and its power.
struct LightView {
    Vec3 c{0.f}, n{0.f, 0.f, 1.f};
    Vec3 c_error{0.f};
    Color power{0.f};
};

class IncrementalIr final : public Integrator {
  public:
    IncrementalIr(Host host, Params p)
        : host_(host), budget_(int(p.get_int("vpl_count"))),
          max_removals_(int(p.get_int("max_removals"))),
          max_additions_(int(p.get_int("max_additions"))),
          sm_res_(int(p.get_int("shadow_map_resolution"))),
          sm_bias_(float(p.get_float("shadow_bias"))), clamping_(float(p.get_float("clamping"))),
          hide_emitters_(p.get_bool("hide_emitters")), seed_(uint32_t(p.get_int("seed"))) {
        refuse_media(host_, "iir");
    }

    void preprocess() override {
        gl_vec3 lo, hi;
        host_.api()->scene_bounds(host_.api()->ctx, &lo, &hi);
        float radius = 0.5f * glm::length(to_vec(hi) - to_vec(lo));
        dmin2_ = clamping_ * radius * clamping_ * radius;
        light_ = view_light();
        maps_ = std::make_unique<ShadowMaps>(host_, std::vector<Vpl>{}, sm_res_, sm_bias_);
        std::vector<size_t> added;
        rebuild_coverage();
        fill(budget_, added, true);
        finish_frame(added, 0, 0);
    }

    void scene_changed(const gl_scene_change&) {
        light_ = view_light();
        // (1) validity and (5) reprojection in one pass
        int invalid = 0;
        for (size_t i = 0; i < slots_.size(); ++i) {
            if (!slots_[i].used) continue;
            if (!project(slots_[i])) {
                slots_[i].used = false;
                ++invalid;
            }
        }
        rebuild_coverage();
        // (2) density removals while a hole is much larger than the densest spacing
        int removed = 0;
        while (removed < max_removals_ && coverage_.size() > 2) {
            std::optional<int> dense = coverage_.densest();
            std::optional<iir::Coverage::Hole> hole = coverage_.thinnest();
            if (!dense || !hole || hole->radius < 2.0 * nearest(*dense)) break;
            coverage_.remove(*dense);
            slots_[size_t(*dense)].used = false;
            ++removed;
        }
        // (3) additions where coverage is thinnest
        std::vector<size_t> added;
        fill(std::min(budget_ - count(), max_additions_), added);
        finish_frame(added, invalid, removed);
    }

    // VPL-major over each sample of the tile: the first hits and their direct light as a
    // path-at-a-time loop would draw them, then every live VPL against all the receivers at
    // once, so that a VPL's map stays in cache and the vectorized kernel does the pairs.
    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        struct Px {
            Vec2 film;
            Color w, L;
        };
        std::vector<Px> px;
        std::vector<Receiver> receivers, fast;
        std::vector<Color> throughput;
        std::vector<size_t> owner, fast_index, general;
        vpl::Receivers soa;
        for (uint32_t s = first; s < first + count; ++s) {
            px.clear();
            receivers.clear();
            throughput.clear();
            owner.clear();
            for (uint32_t y = tile.y0; y < tile.y1; ++y)
                for (uint32_t x = tile.x0; x < tile.x1; ++x) {
                    gl_sampler smp;
                    host_.sampler_start(smp, x, y, s);
                    Px p{Vec2(float(x), float(y)) + host_.next_2d(smp), Color(0.f), Color(0.f)};
                    Vec2 lens = host_.next_2d(smp);
                    Ray ray;
                    // direct light at every smooth vertex of the camera path; the VPLs (one
                    // bounce: paths of 3 segments) at its first, deferred to the loop below
                    auto smooth = [&](const vpl::Site& at, Vec3 wo, int segments, Color w,
                                      gl_sampler& sm) {
                        const gl_hit& hit = at.hit; // iir renders no media: always a surface
                        if (segments + 1 > kMaxDepth) return Color(0.f);
                        if (segments == 1) {
                            Receiver r = vpl::make_receiver(host_, hit, wo, 1);
                            if (r.reflects) {
                                receivers.push_back(r);
                                throughput.push_back(w);
                                owner.push_back(px.size());
                            }
                        }
                        return vpl::direct_light(host_, hit, wo, sm);
                    };
                    vpl::CameraPath<decltype(smooth)> path(host_, kMaxDepth, hide_emitters_,
                                                           smooth);
                    if (host_.camera_ray(p.film, lens, ray, p.w))
                        p.L = host_.checked(path.incident(ray, 1, Color(1.f), smp), p.film, -1,
                                            "camera path");
                    px.push_back(p);
                }
            // Lambertian pairs by the vectorized kernel, any other by the general term
            fast.clear();
            fast_index.clear();
            general.clear();
            for (size_t k = 0; k < receivers.size(); ++k) {
                if (receivers[k].lambert) {
                    fast.push_back(receivers[k]);
                    fast_index.push_back(k);
                } else {
                    general.push_back(k);
                }
            }
            soa.assign(fast);
            std::vector<Color> sums(receivers.size(), Color(0.f));
            for (size_t i = 0; i < slots_.size(); ++i) {
                if (!slots_[i].used || !slots_[i].hit) continue;
                const Vpl& v = vpls_[i];
                if (v.lambert()) vpl::gather_vpl(v, maps_->view(i), dmin2_, soa);
                for (size_t k = 0; k < receivers.size(); ++k)
                    if (!v.lambert() || !receivers[k].lambert)
                        sums[k] += general_term(i, receivers[k]);
            }
            for (size_t j = 0; j < fast.size(); ++j)
                sums[fast_index[j]] += soa.sum(j);
            for (size_t k = 0; k < receivers.size(); ++k)
                px[owner[k]].L +=
                    host_.checked(throughput[k] * sums[k], px[owner[k]].film, 3, "vpl gather");
            for (const Px& p : px)
                host_.film_add(tile, p.film, p.w * p.L);
        }
    }

  private:
    static constexpr int kMaxDepth = 3; // direct light and one bounce

    // VPL i's light at r through its shadow map, distance-clamped as the kernel does.
    Color general_term(size_t i, const Receiver& r) const {
        vpl::VplTerm vt;
        if (!vpl::vpl_term(host_, vpls_[i], r, vt)) return Color(0.f);
        Color t = vt.t * (vt.d2 / std::max(vt.d2, dmin2_));
        if (!is_finite(t) || !maps_->visible(i, -vt.wi, vt.dist, std::abs(glm::dot(r.ng, vt.wi))))
            return Color(0.f);
        return t;
    }

    struct Slot {
        bool used = false;
        bool hit = false;    // false: the direction leaves the scene or meets a delta surface; kept
                             // for coverage
        Vec3 local_dir{0.f}; // for a VPL that hit nothing: its direction about the light
        iir::Coverage::Point q; // its place in the light's projection
    };

    LightView view_light() const {
        if (host_.emitter_count() != 1 || !(host_.emitter_flags(0) & GL_EMITTER_SURFACE))
            throw std::runtime_error("iir needs a scene with exactly one area light");
        LightView v;
        const int n = 64;
        Vec3 nsum(0.f);
        for (int k = 0; k < n; ++k) {
            gl_emitter_ray er;
            float u = (k + 0.5f) / n, w = float((k * 37) % n + 0.5f) / n;
            if (!host_.sample_emitter_ray(0.5f, Vec2(u, w), Vec2(0.5f, 0.5f), er))
                throw std::runtime_error("iir: the light cannot be sampled");
            v.c += to_vec(er.origin.p) / float(n);
            v.c_error = glm::max(v.c_error, to_vec(er.origin.p_error));
            nsum += to_vec(er.origin.n);
            v.power += to_color(er.weight) / float(n);
        }
        v.n = glm::normalize(nsum);
        return v;
    }

    Vec3 to_world(Vec3 local) const { return Frame(light_.n).to_world(local); }

    // Re-validates and reprojects slot s for the current light; false: no longer valid.
    bool project(Slot& s) {
        if (!s.hit) {
            s.q = {s.local_dir.x, s.local_dir.y}; // moves with the light
            return true;
        }
        size_t i = size_t(&s - slots_.data());
        Vec3 d = vpls_[i].p - light_.c;
        float len = glm::length(d);
        Vec3 local = Frame(light_.n).to_local(d / len);
        if (local.z <= 0.f || glm::dot(vpls_[i].n, d) >= 0.f) return false; // behind
        gl_point from{to_gl(light_.c), to_gl(light_.n), to_gl(light_.c_error)};
        gl_point to{to_gl(vpls_[i].p), to_gl(vpls_[i].n), to_gl(vpls_[i].p_error)};
        if (host_.occluded(from, to)) return false;
        s.q = {local.x, local.y};
        return true;
    }

    void rebuild_coverage() {
        coverage_ = iir::Coverage();
        for (size_t i = 0; i < slots_.size(); ++i)
            if (slots_[i].used && !coverage_.insert(int(i), slots_[i].q)) slots_[i].used = false;
    }

    double nearest(int id) const {
        double best = 1e30;
        const iir::Coverage::Point& a = slots_[size_t(id)].q;
        for (const Slot& s : slots_)
            if (s.used && &s != &slots_[size_t(id)])
                best = std::min(best, std::hypot(s.q.x - a.x, s.q.y - a.y));
        return best;
    }

    int count() const {
        int n = 0;
        for (const Slot& s : slots_)
            n += s.used;
        return n;
    }

    // Adds up to `n` VPLs, each at the current thinnest place. The first frame starts from
    // nothing: there each VPL is the best of 8 random candidates (Mitchell's blue noise), as
    // even as the greedy choice but without its regular rings, which line up with the scene.
    void fill(int n, std::vector<size_t>& added, bool from_scratch = false) {
        gl_sampler smp;
        for (int k = 0; k < n; ++k) {
            std::optional<iir::Coverage::Hole> hole;
            if (from_scratch) {
                host_.sampler_start(smp, uint32_t(k), 0xffffff00u - seed_, 0);
                for (int c = 0; c < 8; ++c) {
                    Vec2 d = square_to_uniform_disk_concentric(host_.next_2d(smp));
                    iir::Coverage::Point p{d.x, d.y};
                    double r = coverage_.nearest_distance(p);
                    if (!hole || r > hole->radius) hole = iir::Coverage::Hole{p, r};
                }
            } else {
                hole = coverage_.thinnest();
            }
            if (!hole) break;
            size_t i = free_slot();
            Slot& s = slots_[i];
            double x = hole->centre.x, y = hole->centre.y;
            Vec3 local(float(x), float(y), float(std::sqrt(std::max(0.0, 1.0 - x * x - y * y))));
            Vec3 dir = to_world(local);
            Ray ray{offset_ray_origin(light_.c, light_.c_error, light_.n, dir), dir, 0.f,
                    kInfinity};
            gl_hit hit;
            s = Slot{};
            s.used = true;
            s.q = hole->centre;
            s.local_dir = local;
            if (host_.intersect(ray, hit) && glm::dot(to_vec(hit.ng), dir) != 0.f) {
                uint32_t flags = host_.bsdf_flags(hit);
                Vpl v = vpl::vpl_at(host_, hit, -dir, 1);
                if (!v.lambert() && (flags & GL_BSDF_TRANSMISSION))
                    throw std::runtime_error(
                        "iir: a VPL would land on a BSDF that transmits (rough glass); iir keeps "
                        "one VPL per slot, lighting the side the light is on: use ir");
                // a delta surface holds no VPL; the slot keeps its place in the coverage
                s.hit = (flags & GL_BSDF_SMOOTH) != 0;
                if (s.hit) {
                    vpls_[i] = v;
                    added.push_back(i);
                }
            }
            if (!coverage_.insert(int(i), s.q)) s.used = false;
        }
    }

    size_t free_slot() {
        for (size_t i = 0; i < slots_.size(); ++i)
            if (!slots_[i].used) return i;
        slots_.emplace_back();
        vpls_.emplace_back();
        return slots_.size() - 1;
    }

    // (4) each VPL's share of the light's power: its cell of the projection (even coverage:
    // 1/N each); new shadow maps; the frame's statistics.
    void finish_frame(const std::vector<size_t>& added, int invalid, int removed) {
        int n = count();
        std::map<int, double> share = coverage_.shares();
        for (size_t i = 0; i < slots_.size(); ++i)
            if (slots_[i].used && slots_[i].hit) {
                Vpl& v = vpls_[i];
                if (v.bsdf) v.bsdf->wl = glm::normalize(light_.c - v.p); // the light has moved
                vpl::set_flux(v, light_.power * float(share[int(i)]));
            }
        maps_->update(host_, vpls_, added);
        host_.report_stat("vpl_count", double(n));
        host_.report_stat("vpls_invalid", double(invalid));
        host_.report_stat("vpls_removed_for_density", double(removed));
        host_.report_stat("vpls_added", double(added.size()));
        host_.report_stat("coverage_nn_spread", coverage_.nearest_neighbour_spread());
    }

    Host host_;
    int budget_, max_removals_, max_additions_, sm_res_;
    float sm_bias_, clamping_, dmin2_ = 0.f;
    bool hide_emitters_;
    uint32_t seed_;
    LightView light_;
    std::vector<Slot> slots_;
    std::vector<Vpl> vpls_; // by slot
    iir::Coverage coverage_;
    std::unique_ptr<ShadowMaps> maps_;
};

} // namespace
} // namespace gilab

GILAB_PLUGIN(gilab::describe<gilab::IncrementalIr>(
    "iir",
    "Incremental instant radiosity (Laine et al. 2007): one-bounce VPLs of a moving area light, "
    "kept evenly spread in its projection across the frames of gilab animate.",
    gilab::kParams))
