// `rsm`: reflective shadow maps (Dachsbacher & Stamminger 2005). Each light's shadow map,
// rendered by casting rays from the light through the six faces of a cube around it, stores
// per texel the first surface point, its normal and the flux it receives: a VPL. Paths have
// two points (light, texel): one indirect bounce. Gathers: every texel (`full`), N texels
// chosen by flux (`subsample`), or texels around x's projection in the light's view
// (`relevant`, the paper's pattern). Indirect visibility is optional (classic RSM: none), by
// shadow rays or by a paraboloid shadow map per gathered texel, as for the other VPL methods.
#include "../vpl/camera_path.hpp"
#include "../vpl/cube_map.hpp"
#include "../vpl/gather.hpp"
#include "../vpl/shadow_map.hpp"

#include <mutex>

namespace gilab::vpl {
namespace {

const gl_param_def kParams[] = {
    {"max_depth", GL_PARAM_INT, "3", 2, 3,
     "2: direct light only; 3: plus the one indirect bounce RSMs model."},
    {"resolution", GL_PARAM_INT, "32", 2, 2048,
     "Texels per side of each cube-map face of a light's RSM."},
    {"gather", GL_PARAM_STRING, "subsample", 0, 0,
     "full (every texel), subsample (vpl_count texels chosen by flux) or relevant (samples around "
     "x's projection)."},
    {"vpl_count", GL_PARAM_INT, "256", 1, 1e8, "Texels kept by the subsample gather."},
    {"samples", GL_PARAM_INT, "64", 1, 1e6,
     "Texels read per shading point by the relevant gather."},
    {"radius", GL_PARAM_FLOAT, "0.1", 1e-4, 1,
     "Relevant gather: radius around x's projection, in face widths."},
    {"indirect_visibility", GL_PARAM_BOOL, "false", 0, 1,
     "Test the visibility of the indirect light (classic RSM: no test)."},
    {"visibility", GL_PARAM_STRING, "ray", 0, 0,
     "With indirect_visibility: ray (exact shadow rays) or shadowmap (a paraboloid depth map per "
     "gathered texel)."},
    GILAB_SHADOW_MAP_PARAMS,
    {"seed", GL_PARAM_INT, "0", 0, 1e9, "Seed of the subsample gather's choice."},
    {"hide_emitters", GL_PARAM_BOOL, "false", 0, 1, "Hide emitters that the camera sees directly."},
};

struct LightMap {
    Vec3 origin{0.f};
    std::vector<int32_t> texel; // VPL index per texel (face-major), -1: nothing there
    int first_vpl = 0;
};

class Rsm final : public Integrator {
  public:
    Rsm(Host host, Params p) : host_(host) {
        refuse_media(host_, "rsm");
        max_depth_ = int(p.get_int("max_depth"));
        res_ = int(p.get_int("resolution"));
        gather_ = p.get_string("gather");
        if (gather_ != "full" && gather_ != "subsample" && gather_ != "relevant")
            throw std::runtime_error("gather must be full, subsample or relevant, got '" + gather_ +
                                     "'");
        subsample_ = uint32_t(p.get_int("vpl_count"));
        samples_ = int(p.get_int("samples"));
        radius_ = float(p.get_float("radius"));
        visibility_ = p.get_bool("indirect_visibility");
        std::string vis = p.get_string("visibility");
        if (vis != "ray" && vis != "shadowmap")
            throw std::runtime_error("visibility must be ray or shadowmap, got '" + vis + "'");
        shadow_maps_ = visibility_ && vis == "shadowmap";
        sm_res_ = int(p.get_int("shadow_map_resolution"));
        sm_bias_ = float(p.get_float("shadow_bias"));
        seed_ = uint32_t(p.get_int("seed"));
        hide_emitters_ = p.get_bool("hide_emitters");
    }

    void preprocess() override {
        if (max_depth_ < 3) return;
        std::vector<float> cdf{0.f};
        for (uint32_t i = 0; i < host_.emitter_count(); ++i)
            cdf.push_back(cdf.back() + host_.emitter_pmf(int32_t(i)));
        for (uint32_t i = 0; i < host_.emitter_count(); ++i) {
            uint32_t flags = host_.emitter_flags(int32_t(i));
            if (flags & GL_EMITTER_INFINITE) {
                host_.log(
                    GL_LOG_WARN,
                    "rsm: infinite emitters have no shadow map; their indirect light is left out");
                continue;
            }
            float u_pick = 0.5f * (cdf[i] + cdf[i + 1]); // selects emitter i in the host's pick
            if (!(cdf[i + 1] > cdf[i])) continue;
            build(int32_t(i), flags, u_pick);
        }
        if (gather_ == "subsample") choose_subsample();
        if (shadow_maps_)
            shadow_maps_of_texels_ =
                std::make_unique<ShadowMaps>(host_, gathered(), sm_res_, sm_bias_);
        host_.report_stat("vpl_count",
                          double(gather_ == "subsample" ? chosen_.size() : vpls_.size()));
    }

    void render_tile(const gl_tile& tile, uint32_t first, uint32_t count) override {
        render_pixels(host_, tile, first, count, [&](const Ray& ray, gl_sampler& smp, Vec2 film) {
            return radiance(ray, smp, film);
        });
    }

  private:
    // The RSM of emitter i: rays from its position (area lights: the centroid, lifted off the
    // surface), one per texel, and the flux I(omega) d_omega each texel's point receives.
    void build(int32_t emitter, uint32_t flags, float u_pick) {
        LightMap m;
        Vec3 n_light(0.f);
        bool area = flags & GL_EMITTER_SURFACE;
        const int probes = area ? 256 : 1;
        for (int k = 0; k < probes; ++k) {
            gl_emitter_ray er;
            Vec2 u((k % 16 + 0.5f) / 16.f, (k / 16 + 0.5f) / 16.f);
            if (!host_.sample_emitter_ray(u_pick, u, Vec2(0.5f), er) || er.emitter != emitter)
                return;
            m.origin += to_vec(er.origin.p) / float(probes);
            n_light += to_vec(er.origin.n);
        }
        gl_vec3 lo, hi;
        host_.api()->scene_bounds(host_.api()->ctx, &lo, &hi);
        float scale = glm::length(to_vec(hi) - to_vec(lo));
        if (area) {
            n_light = glm::normalize(n_light);
            m.origin += n_light * (1e-4f * scale);
        }
        m.first_vpl = int(vpls_.size());
        m.texel.assign(size_t(6) * res_ * res_, -1);
        for (int face = 0; face < 6; ++face)
            for (int j = 0; j < res_; ++j)
                for (int i = 0; i < res_; ++i) {
                    float a = (i + 0.5f) / res_ * 2.f - 1.f, b = (j + 0.5f) / res_ * 2.f - 1.f;
                    Vec3 dir = cube_dir(face, a, b);
                    if (area && glm::dot(dir, n_light) <= 0.f) continue;
                    gl_hit hit;
                    if (!host_.intersect(Ray{m.origin, dir, 0.f, kInfinity}, hit)) continue;
                    gl_point at = point_of(hit);
                    gl_emitter_sample es;
                    if (!host_.sample_emitter(at, u_pick, Vec2(0.5f), es) || es.emitter != emitter)
                        continue;
                    Color intensity;
                    if (area) { // the light as a Lambertian point source of its area
                        float cos_s = -glm::dot(to_vec(es.at.n), to_vec(es.wi));
                        if (!(cos_s > 0.f) || !(es.pdf > 0.f)) continue;
                        float A = host_.emitter_pmf(emitter) * es.dist * es.dist / (es.pdf * cos_s);
                        intensity = to_color(es.radiance) * A * glm::dot(n_light, dir);
                    } else {
                        intensity = to_color(es.radiance) * (es.dist * es.dist);
                    }
                    float d_omega =
                        (4.f / float(res_ * res_)) / std::pow(1.f + a * a + b * b, 1.5f);
                    // the texel's VPLs (none on a delta surface; two on rough glass, lighting
                    // both sides: the second follows the first)
                    size_t before = vpls_.size();
                    add_vpls(host_, hit, -dir, intensity * d_omega, 1, vpls_);
                    if (vpls_.size() == before || !is_finite(vpls_[before].intensity)) {
                        vpls_.resize(before);
                        continue;
                    }
                    m.texel[(size_t(face) * res_ + j) * res_ + i] = int32_t(before);
                    twin_.resize(vpls_.size(), false);
                    if (vpls_.size() == before + 2) twin_[before] = true;
                }
        maps_.push_back(std::move(m));
    }

    // vpl_count texels by flux, stratified, each weighted by 1 / (count * pmf).
    void choose_subsample() {
        std::vector<double> cdf{0.0};
        for (const Vpl& v : vpls_)
            cdf.push_back(cdf.back() + luminance(v.intensity));
        if (vpls_.empty() || !(cdf.back() > 0.0)) return;
        gl_sampler smp;
        host_.sampler_start(smp, 0xfffffffeu, 0xfffffffeu - seed_, 0);
        float jitter = host_.next_1d(smp);
        for (uint32_t k = 0; k < subsample_; ++k) {
            double u = (k + jitter) / subsample_ * cdf.back();
            size_t i = size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()) - 1;
            i = std::min(i, vpls_.size() - 1);
            double pmf = (cdf[i + 1] - cdf[i]) / cdf.back();
            Vpl v = vpls_[i];
            v.intensity /= float(subsample_ * pmf);
            chosen_.push_back(v);
        }
    }

    // The camera path goes on through delta lobes (camera_path.hpp); at a smooth vertex: direct
    // light, and at the first one, where a path has room for it, the one indirect bounce.
    Color radiance(const Ray& ray, gl_sampler& smp, Vec2 film) const {
        auto smooth = [&](const Site& at, Vec3 wo, int segments, Color, gl_sampler& s) {
            const gl_hit& hit = at.hit; // rsm renders no media: always a surface
            if (segments + 1 > max_depth_) return Color(0.f);
            Color L = direct_light(host_, hit, wo, s);
            if (segments > 1 || max_depth_ < 3) return L;
            Receiver r = make_receiver(host_, hit, wo, 1);
            if (!r.reflects) return L;
            Batch batch(host_, point_of(hit));
            if (gather_ == "relevant") {
                for (const LightMap& m : maps_)
                    relevant(m, r, s, batch);
            } else {
                for (size_t k = 0; k < gathered().size(); ++k)
                    add(k, r, 1.f, batch);
            }
            return L + batch.finish();
        };
        CameraPath<decltype(smooth)> path(host_, max_depth_, hide_emitters_, smooth);
        return host_.checked(path.incident(ray, 1, Color(1.f), smp), film, -1, "camera path");
    }

    // Visibility-tested sums: shadow rays in batches, or none for the classic RSM.
    struct Batch {
        static constexpr uint32_t kSize = 128;
        const Host& host;
        gl_point here, to[kSize], from[kSize];
        Color term[kSize];
        int32_t occ[kSize];
        uint32_t n = 0;
        Color sum{0.f};
        Batch(const Host& h, gl_point p) : host(h), here(p) {}
        void flush() {
            if (n == 0) return;
            host.occluded_n(from, to, occ, n);
            for (uint32_t k = 0; k < n; ++k)
                if (!occ[k]) sum += term[k];
            n = 0;
        }
        Color finish() {
            flush();
            return sum;
        }
    };

    // The texels a gather reads: all of them, or the subsample.
    const std::vector<Vpl>& gathered() const { return gather_ == "subsample" ? chosen_ : vpls_; }

    void add(size_t k, const Receiver& r, float weight, Batch& b) const {
        const Vpl& v = gathered()[k];
        VplTerm vt;
        if (!vpl_term(host_, v, r, vt) || !is_finite(vt.t)) return;
        Color t = vt.t * weight;
        if (!visibility_ || (shadow_maps_ && shadow_maps_of_texels_->visible(
                                                 k, -vt.wi, vt.dist, glm::dot(r.ng, vt.wi)))) {
            b.sum += t;
            return;
        }
        if (shadow_maps_) return; // in the map's shadow
        b.from[b.n] = b.here;
        b.to[b.n] = {to_gl(v.p), to_gl(v.n), to_gl(v.p_error)};
        b.term[b.n] = t;
        if (++b.n == Batch::kSize) b.flush();
    }

    // Texels around x's projection, polar offsets r = radius * xi1: each stands for the
    // texels of its ring, weight 2 pi radius^2 xi1 (res/2)^2 / samples in face coordinates.
    void relevant(const LightMap& m, const Receiver& r, gl_sampler& smp, Batch& b) const {
        Vec3 d = r.x - m.origin;
        if (!(glm::dot(d, d) > 0.f)) return;
        int face;
        float a0, b0;
        cube_coords(glm::normalize(d), face, a0, b0);
        float rad = 2.f * radius_; // face coordinates span 2
        for (int k = 0; k < samples_; ++k) {
            Vec2 u = host_.next_2d(smp);
            float rr = rad * u.x, phi = 2.f * kPi * u.y;
            float a = a0 + rr * std::cos(phi), bb = b0 + rr * std::sin(phi);
            if (a <= -1.f || a >= 1.f || bb <= -1.f || bb >= 1.f) continue;
            int i = std::min(int((a + 1.f) * 0.5f * res_), res_ - 1),
                j = std::min(int((bb + 1.f) * 0.5f * res_), res_ - 1);
            int32_t idx = m.texel[(size_t(face) * res_ + j) * res_ + i];
            if (idx < 0) continue;
            float texels_per_area = 0.25f * float(res_) * float(res_);
            float weight = 2.f * kPi * rad * rad * u.x * texels_per_area / float(samples_);
            add(size_t(idx), r, weight, b);
            if (twin_[size_t(idx)]) add(size_t(idx) + 1, r, weight, b);
        }
    }

    Host host_;
    int max_depth_, res_, samples_;
    std::string gather_;
    uint32_t subsample_, seed_;
    float radius_;
    bool visibility_, shadow_maps_, hide_emitters_;
    int sm_res_;
    float sm_bias_;
    std::unique_ptr<ShadowMaps> shadow_maps_of_texels_;
    std::vector<Vpl> vpls_, chosen_;
    std::vector<bool> twin_; // the texel's VPL lights one side, the next one the other
    std::vector<LightMap> maps_;
};

} // namespace
} // namespace gilab::vpl

GILAB_PLUGIN(gilab::describe<gilab::vpl::Rsm>(
    "rsm",
    "Reflective shadow maps: direct light plus one indirect bounce from the lights' RSM texels.",
    gilab::vpl::kParams))
