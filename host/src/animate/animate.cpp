#include "animate.hpp"

#include "load/loader.hpp"
#include "load/properties.hpp"
#include "util/error.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace gilab {

namespace {

// The scene format's own number lists (commas or spaces); nullopt for anything else.
std::optional<std::vector<double>> numbers(const std::string& s) {
    try {
        std::vector<double> out = parse_float_list(s, {});
        if (!out.empty()) return out;
    } catch (const SceneError&) {
    }
    return std::nullopt;
}

std::string format(const std::vector<double>& v) {
    std::string s;
    char buf[32];
    for (double x : v) {
        std::snprintf(buf, sizeof buf, "%.9g", x);
        s += (s.empty() ? "" : ", ") + std::string(buf);
    }
    return s;
}

bool same_emitter(const Emitter& a, const Emitter& b) {
    return a.kind == b.kind && a.radiance == b.radiance && a.intensity == b.intensity &&
           a.irradiance == b.irradiance && a.shape == b.shape && a.position == b.position &&
           a.direction == b.direction && a.axis_x == b.axis_x && a.axis_y == b.axis_y &&
           a.cos_cutoff == b.cos_cutoff && a.cos_falloff_start == b.cos_falloff_start &&
           a.scale == b.scale && a.radiance_texture == b.radiance_texture &&
           a.texture == b.texture && a.sampling_weight == b.sampling_weight;
}

bool same_shape(const Shape& a, const Shape& b) {
    return a.kind == b.kind && a.mesh.p == b.mesh.p && a.mesh.n == b.mesh.n &&
           a.mesh.uv == b.mesh.uv && a.mesh.tris == b.mesh.tris && a.center == b.center &&
           a.radius == b.radius && a.flip_normals == b.flip_normals && a.bsdf == b.bsdf &&
           a.emitter == b.emitter && a.prototype == b.prototype && a.to_world == b.to_world;
}

bool same_camera(const Camera& a, const Camera& b) {
    return a.origin == b.origin && a.left == b.left && a.up == b.up && a.forward == b.forward &&
           a.tan_half_x == b.tan_half_x && a.tan_half_y == b.tan_half_y &&
           a.near_clip == b.near_clip && a.far_clip == b.far_clip && a.width == b.width &&
           a.height == b.height && a.kind == b.kind && a.lens_radius == b.lens_radius &&
           a.focus_distance == b.focus_distance && a.half_width == b.half_width &&
           a.half_height == b.half_height && a.near_offset == b.near_offset;
}

} // namespace

FrameDefines::FrameDefines(const std::vector<std::string>& defines) {
    for (const auto& [name, value] : parse_defines(defines)) {
        size_t colon = value.find(':');
        if (colon != std::string::npos) {
            auto a = numbers(value.substr(0, colon)), b = numbers(value.substr(colon + 1));
            if (a && b) {
                if (a->size() != b->size())
                    throw Error("-D " + name + "=" + value +
                                ": both ends of a range need as many numbers");
                ranges_[name] = {*a, *b};
                continue;
            }
        }
        fixed_[name] = value; // also values with a ':' that are not two numbers
    }
}

std::map<std::string, std::string> FrameDefines::at(int frame, int frames) const {
    std::map<std::string, std::string> out = fixed_;
    double t = frames > 1 ? double(frame) / double(frames - 1) : 0.0;
    for (const auto& [name, r] : ranges_) {
        std::vector<double> v(r.from.size());
        for (size_t i = 0; i < v.size(); ++i)
            v[i] = r.from[i] + t * (r.to[i] - r.from[i]);
        out[name] = format(v);
    }
    return out;
}

std::optional<SceneChange> emitters_only_change(const Scene& a, const Scene& b) {
    if (a.shapes.size() != b.shapes.size() || a.emitters.size() != b.emitters.size() ||
        a.bsdfs.size() != b.bsdfs.size() || !same_camera(a.camera, b.camera) ||
        a.film.width != b.film.width || a.film.height != b.film.height ||
        a.film.filter.kind != b.film.filter.kind || a.film.filter.radius != b.film.filter.radius ||
        a.sampler.sample_count != b.sampler.sample_count || a.sampler.seed != b.sampler.seed ||
        a.integrator.type != b.integrator.type || a.world_origin != b.world_origin)
        return std::nullopt;
    if (a.integrator.params.size() != b.integrator.params.size()) return std::nullopt;
    for (size_t i = 0; i < a.integrator.params.size(); ++i) {
        const ParamValue &p = a.integrator.params[i].second, &q = b.integrator.params[i].second;
        if (a.integrator.params[i].first != b.integrator.params[i].first || p.kind != q.kind ||
            p.written_as != q.written_as || p.b != q.b || p.i != q.i || p.f != q.f || p.s != q.s)
            return std::nullopt;
    }
    for (size_t i = 0; i < a.bsdfs.size(); ++i)
        if (a.bsdfs[i]->signature != b.bsdfs[i]->signature) return std::nullopt;
    SceneChange change;
    std::vector<bool> moved(a.emitters.size(), false);
    for (size_t i = 0; i < a.emitters.size(); ++i)
        moved[i] = !same_emitter(a.emitters[i], b.emitters[i]);
    if (a.prototypes.size() != b.prototypes.size()) return std::nullopt;
    for (size_t i = 0; i < a.prototypes.size(); ++i)
        if (!same_shape(a.prototypes[i], b.prototypes[i])) return std::nullopt;
    for (size_t i = 0; i < a.shapes.size(); ++i) {
        if (same_shape(a.shapes[i], b.shapes[i])) continue;
        int e = a.shapes[i].emitter;
        if (e < 0 || e != b.shapes[i].emitter) return std::nullopt; // geometry moved
        moved[size_t(e)] = true; // an area light's shape moved with it
    }
    for (size_t i = 0; i < moved.size(); ++i)
        if (moved[i]) change.moved_emitters.push_back(int32_t(i));
    return change;
}

std::string frame_path(const std::string& pattern, int frame) {
    size_t first = pattern.find('#');
    char num[32];
    if (first == std::string::npos) {
        std::filesystem::path p(pattern);
        std::snprintf(num, sizeof num, "_%04d", frame);
        return (p.parent_path() / (p.stem().string() + num + p.extension().string())).string();
    }
    size_t last = pattern.find_first_not_of('#', first);
    int width = int((last == std::string::npos ? pattern.size() : last) - first);
    std::snprintf(num, sizeof num, "%0*d", width, frame);
    return pattern.substr(0, first) + num +
           (last == std::string::npos ? std::string() : pattern.substr(last));
}

} // namespace gilab
