// Emitters: area (on meshes and spheres), point, spot, constant environment, directional.
// Direct sampling returns solid-angle densities seen from the reference point; emitter rays
// return area and direction densities separately, as bidirectional methods need them.
#include "model/geometry.hpp"
#include "model/shading.hpp"

#include <gilab/hash.hpp>
#include <gilab/sampling.hpp>

#include <cstring>

namespace gilab {

namespace {

constexpr uint32_t kDelta = GL_EMITTER_DELTA_POSITION | GL_EMITTER_DELTA_DIRECTION;

// Seen from outside, a sphere light is sampled uniformly in the cone it subtends (far lower
// variance than area sampling, whose density diverges at the silhouette). Returns false when
// the reference point is inside or on the sphere: area sampling then.
bool sphere_cone(const Shape& s, Vec3 ref, float& cos_max, float& one_minus_cos, Vec3& axis,
                 float& dist_c) {
    if (s.kind != Shape::Kind::Sphere) return false;
    Vec3 d = s.center - ref;
    float dc2 = glm::dot(d, d), r2 = s.radius * s.radius;
    if (!(dc2 > r2 * 1.0001f)) return false;
    dist_c = std::sqrt(dc2);
    axis = d / dist_c;
    float sin2 = r2 / dc2;
    cos_max = std::sqrt(std::max(0.f, 1.f - sin2));
    one_minus_cos = sin2 / (1.f + cos_max); // no cancellation for distant, small spheres
    return true;
}

Color area_radiance(const Emitter& e, float u, float v) {
    return e.radiance_texture ? e.radiance_texture->eval(u, v) : e.radiance;
}

// Distance at which infinite emitters are placed: outside the scene's bounding sphere.
float far_distance(const Scene& sc) { return 2.f * std::max(sc.bounds_radius(), 1e-3f) + 1.f; }

} // namespace

uint32_t emitter_flags(const Emitter& e) {
    switch (e.kind) {
    case Emitter::Kind::Area:
        return GL_EMITTER_SURFACE;
    case Emitter::Kind::Point:
    case Emitter::Kind::Spot:
    case Emitter::Kind::Projector:
        return GL_EMITTER_DELTA_POSITION;
    case Emitter::Kind::Constant:
    case Emitter::Kind::Envmap:
        return GL_EMITTER_INFINITE;
    case Emitter::Kind::Directional:
        return GL_EMITTER_INFINITE | GL_EMITTER_DELTA_DIRECTION;
    }
    return 0;
}

// Mitsuba 3's spot profile: full intensity inside beam_width, linear in angle to the cutoff.
float spot_falloff(const Emitter& e, float cos_theta) {
    if (cos_theta <= e.cos_cutoff) return 0.f;
    if (cos_theta >= e.cos_falloff_start) return 1.f;
    float theta = std::acos(std::clamp(cos_theta, -1.f, 1.f));
    return (e.cutoff - theta) / (e.cutoff - e.beam_width);
}

Color delta_intensity(const Emitter& e, Vec3 d) {
    switch (e.kind) {
    case Emitter::Kind::Point:
        return e.intensity;
    case Emitter::Kind::Spot: {
        Vec3 l(glm::dot(d, e.axis_x), glm::dot(d, e.axis_y), glm::dot(d, e.direction));
        Color c = e.intensity * spot_falloff(e, l.z);
        if (e.texture && l.z > 0.f) { // Mitsuba maps the cone's tangent square onto the texture
            float t = std::tan(e.cutoff);
            c *= e.texture->eval_top_down(0.5f + 0.5f * l.x / (l.z * t),
                                          0.5f + 0.5f * l.y / (l.z * t));
        }
        return c;
    }
    case Emitter::Kind::Projector: {
        // The reciprocal of the perspective camera: irradiance E(uv) on the plane z = 1, so the
        // intensity is pi * scale * E / cos^3 (Mitsuba's normalization, pi included).
        Vec3 l(glm::dot(d, e.axis_x), glm::dot(d, e.axis_y), glm::dot(d, e.direction));
        if (l.z <= 0.f) return Color(0.f);
        float x = l.x / l.z, y = l.y / l.z;
        if (std::abs(x) > e.tan_x || std::abs(y) > e.tan_y) return Color(0.f);
        Color irr = e.texture->eval_top_down(0.5f - 0.5f * x / e.tan_x, 0.5f - 0.5f * y / e.tan_y);
        return irr * (kPi * e.scale / (l.z * l.z * l.z));
    }
    default:
        return Color(0.f);
    }
}

gl_point sample_shape_point(const Shape& s, Vec2 u, float u_tri, Vec2* uv_out) {
    // (an SDF grid has no area: surface_sample never picks one, and it cannot emit)
    if (s.kind == Shape::Kind::Curve) { // never an emitter: only surface_sample's points
        if (uv_out) *uv_out = Vec2(0.f);
        return sample_curve_point(*s.curves, u, u_tri);
    }
    if (s.kind == Shape::Kind::Sphere) {
        Vec3 d = square_to_uniform_sphere(u);
        if (uv_out) *uv_out = sphere_uv(s, d);
        return sphere_point(s, d);
    }
    float pmf;
    size_t tri = s.triangle_area.sample(u_tri, &pmf);
    Vec2 b = square_to_uniform_triangle(u);
    if (uv_out) {
        const glm::uvec3& t = s.mesh.tris[tri];
        if (s.mesh.uv.empty())
            *uv_out = b;
        else
            *uv_out =
                (1.f - b.x - b.y) * s.mesh.uv[t.x] + b.x * s.mesh.uv[t.y] + b.y * s.mesh.uv[t.z];
    }
    return s.emitter_triangles.empty() ? shape_point(s, uint32_t(tri), b.x, b.y)
                                       : triangle_point(s.emitter_triangles[tri], b.x, b.y);
}

gl_point sample_instance_point(const Scene& sc, const Shape& inst, Vec2 u, float u_tri) {
    const Shape& proto = sc.prototypes[size_t(inst.prototype)];
    if (inst.area_scale > 0.f)
        return instance_point(inst, sample_shape_point(proto, u, u_tri, nullptr));
    // A map that scales areas unevenly: points uniform in the group's area, kept in proportion
    // to how much the map stretches their surface element (rejection; further tries draw from
    // a hash of the sample). The bound is cof(M)'s Frobenius norm, at least its largest stretch.
    glm::mat3 cof =
        glm::determinant(glm::mat3(inst.to_world)) * glm::transpose(glm::mat3(inst.from_world));
    float bound =
        std::sqrt(glm::dot(cof[0], cof[0]) + glm::dot(cof[1], cof[1]) + glm::dot(cof[2], cof[2]));
    auto bits = [](float f) {
        uint32_t b;
        std::memcpy(&b, &f, sizeof b);
        return uint64_t(b);
    };
    uint64_t h = (bits(u.x) << 32) ^ bits(u.y) ^ (bits(u_tri) << 16);
    gl_point local{};
    for (int attempt = 0; attempt < 256; ++attempt) {
        local = sample_shape_point(proto, u, u_tri, nullptr);
        h = mix64(h + 0x9e3779b97f4a7c15ull);
        float accept = glm::length(cof * to_vec(local.n)) / bound;
        if (float(h >> 40) * 0x1p-24f < accept) break;
        h = mix64(h);
        u = {float(h >> 40) * 0x1p-24f, float(h & 0xffffffu) * 0x1p-24f};
        u_tri = float(mix64(h) >> 40) * 0x1p-24f;
    }
    return instance_point(inst, local);
}

bool emitter_sample_direct(const Scene& sc, const gl_point& ref, float u_pick, Vec2 u,
                           gl_emitter_sample& out) {
    if (sc.emitters.empty()) return false;
    float pmf, u_rest;
    int idx = int(sc.emitter_pick.sample(u_pick, &pmf, &u_rest));
    const Emitter& e = sc.emitters[idx];
    Vec3 p_ref = to_vec(ref.p);
    out.emitter = idx;
    out.flags = emitter_flags(e);
    switch (e.kind) {
    case Emitter::Kind::Area: {
        const Shape& s = sc.shapes[e.shape];
        Vec2 uv;
        float cos_max, omc, dc;
        Vec3 axis;
        if (sphere_cone(s, p_ref, cos_max, omc, axis, dc)) {
            float cos_t = 1.f - u.x * omc;
            float sin2_t = std::max(0.f, 1.f - cos_t * cos_t);
            float phi = 2.f * kPi * u.y;
            Vec3 wi = Frame(axis).to_world(
                {std::sqrt(sin2_t) * std::cos(phi), std::sqrt(sin2_t) * std::sin(phi), cos_t});
            // nearest intersection of the ray ref + t wi with the sphere
            float t = dc * cos_t - std::sqrt(std::max(0.f, s.radius * s.radius - dc * dc * sin2_t));
            gl_point at = sphere_point(s, p_ref + wi * t - s.center);
            if (glm::dot(to_vec(at.n), wi) >= 0.f) return false; // flipped: the inside emits
            out.at = at;
            out.wi = to_gl(wi);
            out.dist = glm::length(to_vec(at.p) - p_ref);
            out.pdf = pmf / (2.f * kPi * omc);
            uv = sphere_uv(s, to_vec(at.p) - s.center);
            Color le = area_radiance(e, uv.x, uv.y);
            out.radiance = to_gl_color(le);
            out.weight = to_gl_color(le / out.pdf);
            return true;
        }
        // The point's texture coordinates only for a textured emitter.
        uv = {0.f, 0.f};
        gl_point at = sample_shape_point(s, u, u_rest, e.radiance_texture ? &uv : nullptr);
        Vec3 d = to_vec(at.p) - p_ref;
        float dist2 = glm::dot(d, d);
        if (!(dist2 > 0.f)) return false;
        float dist = std::sqrt(dist2);
        Vec3 wi = d * (1.f / dist);
        float cos_l = -glm::dot(to_vec(at.n), wi);
        if (cos_l <= 0.f) return false; // one-sided emitter seen from behind
        out.at = at;
        out.wi = to_gl(wi);
        out.dist = dist;
        // pdf = pmf dist^2 / (area cos), the weight Le / pdf. In float, unless a tiny
        // emitter's area times a grazing cosine leaves float's range: then in double.
        float den = s.area_f * cos_l, num = pmf * dist2;
        float pdf = num / den, inv_pdf = den / num;
        if (!(std::isfinite(pdf) && std::isfinite(inv_pdf) && pdf > 0.f && inv_pdf > 0.f)) {
            double pd = double(pmf) * (double(dist2) / (s.area * double(cos_l)));
            pdf = float(pd);
            inv_pdf = float(1.0 / pd);
        }
        out.pdf = pdf;
        Color le = area_radiance(e, uv.x, uv.y);
        out.radiance = to_gl_color(le);
        out.weight = to_gl_color(le * inv_pdf);
        return std::isfinite(out.pdf) && out.pdf > 0.f;
    }
    case Emitter::Kind::Point:
    case Emitter::Kind::Spot:
    case Emitter::Kind::Projector: {
        Vec3 d = e.position - p_ref;
        float dist2 = glm::dot(d, d);
        if (!(dist2 > 0.f)) return false;
        float dist = std::sqrt(dist2);
        Vec3 wi = d / dist;
        Color le = delta_intensity(e, -wi) / dist2;
        out.at = {to_gl(e.position), {0, 0, 0}, {0, 0, 0}};
        out.wi = to_gl(wi);
        out.dist = dist;
        out.pdf = pmf;
        out.radiance = to_gl_color(le);
        out.weight = to_gl_color(le / pmf);
        return true;
    }
    case Emitter::Kind::Constant: {
        Vec3 wi = square_to_uniform_sphere(u);
        float far = far_distance(sc);
        out.at = {to_gl(p_ref + wi * far), {0, 0, 0}, {0, 0, 0}};
        out.wi = to_gl(wi);
        out.dist = far;
        out.pdf = pmf * uniform_sphere_pdf();
        out.radiance = to_gl_color(e.radiance);
        out.weight = to_gl_color(e.radiance / out.pdf);
        return true;
    }
    case Emitter::Kind::Envmap: {
        Vec3 wi;
        float pdf;
        if (!e.envmap->sample(u, wi, pdf)) return false;
        float far = far_distance(sc);
        Color le = e.envmap->eval(wi);
        out.at = {to_gl(p_ref + wi * far), {0, 0, 0}, {0, 0, 0}};
        out.wi = to_gl(wi);
        out.dist = far;
        out.pdf = pmf * pdf;
        out.radiance = to_gl_color(le);
        out.weight = to_gl_color(le / out.pdf);
        return true;
    }
    case Emitter::Kind::Directional: {
        Vec3 wi = -e.direction;
        float far = far_distance(sc);
        out.at = {to_gl(p_ref + wi * far), {0, 0, 0}, {0, 0, 0}};
        out.wi = to_gl(wi);
        out.dist = far;
        out.pdf = pmf;
        out.radiance = to_gl_color(e.irradiance);
        out.weight = to_gl_color(e.irradiance / pmf);
        return true;
    }
    }
    return false;
}

float emitter_pdf_direct(const Scene& sc, int32_t idx, const gl_point& ref, const gl_point& at) {
    if (idx < 0 || size_t(idx) >= sc.emitters.size()) return 0.f;
    const Emitter& e = sc.emitters[idx];
    float pmf = sc.emitter_pick.pmf(size_t(idx));
    if (e.kind == Emitter::Kind::Constant) return pmf * uniform_sphere_pdf();
    if (e.kind == Emitter::Kind::Envmap)
        return pmf * e.envmap->pdf(glm::normalize(to_vec(at.p) - to_vec(ref.p)));
    if (e.kind != Emitter::Kind::Area) return 0.f; // deltas cannot be hit
    float cos_max, omc, dc;
    Vec3 axis;
    if (sphere_cone(sc.shapes[e.shape], to_vec(ref.p), cos_max, omc, axis, dc)) {
        Vec3 w = glm::normalize(to_vec(at.p) - to_vec(ref.p));
        return glm::dot(to_vec(at.n), w) < 0.f ? pmf / (2.f * kPi * omc) : 0.f;
    }
    Vec3 d = to_vec(at.p) - to_vec(ref.p);
    float dist2 = glm::dot(d, d);
    float cos_l = -glm::dot(to_vec(at.n), d) / std::sqrt(dist2);
    if (!(cos_l > 0.f) || !(dist2 > 0.f)) return 0.f;
    return pmf * float(dist2 / (sc.shapes[e.shape].area * cos_l));
}

Color emitter_eval(const Scene& sc, int32_t idx, const gl_hit& at, Vec3 w) {
    if (idx < 0 || size_t(idx) >= sc.emitters.size()) return Color(0.f);
    const Emitter& e = sc.emitters[idx];
    if (e.kind != Emitter::Kind::Area || glm::dot(to_vec(at.ng), w) <= 0.f) return Color(0.f);
    return area_radiance(e, at.u, at.v);
}

Color environment_eval(const Scene& sc, Vec3 dir, int32_t* emitter) {
    Color sum(0.f);
    if (emitter) *emitter = -1;
    for (int i : sc.infinite_emitters) {
        const Emitter& e = sc.emitters[i];
        if (e.kind == Emitter::Kind::Constant)
            sum += e.radiance;
        else if (e.kind == Emitter::Kind::Envmap)
            sum += e.envmap->eval(dir);
        else
            continue;
        if (emitter) *emitter = i;
    }
    return sum;
}

bool emitter_sample_ray(const Scene& sc, float u_pick, Vec2 u_pos, Vec2 u_dir,
                        gl_emitter_ray& out) {
    if (sc.emitters.empty()) return false;
    float pmf, u_rest;
    int idx = int(sc.emitter_pick.sample(u_pick, &pmf, &u_rest));
    const Emitter& e = sc.emitters[idx];
    out.emitter = idx;
    out.flags = emitter_flags(e);
    out.pmf = pmf;
    switch (e.kind) {
    case Emitter::Kind::Area: {
        const Shape& s = sc.shapes[e.shape];
        Vec2 uv;
        out.origin = sample_shape_point(s, u_pos, u_rest, &uv);
        Vec3 local = square_to_cosine_hemisphere(u_dir);
        if (local.z <= 0.f) return false;
        out.dir = to_gl(Frame(to_vec(out.origin.n)).to_world(local));
        out.pdf_pos = float(1.0 / s.area);
        out.pdf_dir = local.z * kInvPi;
        Color le = area_radiance(e, uv.x, uv.y);
        out.le = to_gl_color(le);
        out.weight = to_gl_color(le * float(kPi * s.area / pmf));
        return true;
    }
    case Emitter::Kind::Point:
    case Emitter::Kind::Spot:
    case Emitter::Kind::Projector: {
        out.origin = {to_gl(e.position), {0, 0, 0}, {0, 0, 0}};
        Vec3 dir;
        if (e.kind == Emitter::Kind::Point) {
            dir = square_to_uniform_sphere(u_dir);
            out.pdf_dir = uniform_sphere_pdf();
        } else if (e.kind == Emitter::Kind::Spot) {
            dir = Frame(e.direction).to_world(square_to_uniform_cone(u_dir, e.cos_cutoff));
            out.pdf_dir = uniform_cone_pdf(e.cos_cutoff);
        } else { // uniform over the projector's image plane: pdf 1 / (A cos^3)
            Vec3 l((2.f * u_dir.x - 1.f) * e.tan_x, (2.f * u_dir.y - 1.f) * e.tan_y, 1.f);
            l = glm::normalize(l);
            dir = e.axis_x * l.x + e.axis_y * l.y + e.direction * l.z;
            out.pdf_dir = 1.f / (4.f * e.tan_x * e.tan_y * l.z * l.z * l.z);
        }
        out.dir = to_gl(dir);
        out.pdf_pos = 1.f;
        Color le = delta_intensity(e, dir);
        out.le = to_gl_color(le);
        out.weight = to_gl_color(le / (pmf * out.pdf_dir));
        return true;
    }
    case Emitter::Kind::Constant:
    case Emitter::Kind::Envmap:
    case Emitter::Kind::Directional: {
        // Rays enter through a disk of the bounding sphere's radius, facing the scene.
        Vec3 dir = e.direction;
        Color le = e.irradiance;
        out.pdf_dir = 1.f;
        if (e.kind == Emitter::Kind::Constant) {
            dir = -square_to_uniform_sphere(u_dir);
            out.pdf_dir = uniform_sphere_pdf();
            le = e.radiance;
        } else if (e.kind == Emitter::Kind::Envmap) {
            Vec3 toward;
            if (!e.envmap->sample(u_dir, toward, out.pdf_dir)) return false;
            dir = -toward;
            le = e.envmap->eval(toward);
        }
        float r = std::max(sc.bounds_radius(), 1e-3f);
        Vec2 d = square_to_uniform_disk_concentric(u_pos) * r;
        Frame f(dir);
        Vec3 o = sc.bounds_center() + f.s * d.x + f.t * d.y - dir * r * 1.01f;
        out.origin = {to_gl(o), to_gl(dir), {0, 0, 0}};
        out.dir = to_gl(dir);
        out.pdf_pos = 1.f / (kPi * r * r);
        out.le = to_gl_color(le);
        out.weight = to_gl_color(le / (pmf * out.pdf_pos * out.pdf_dir));
        return true;
    }
    }
    return false;
}

void emitter_pdf_ray(const Scene& sc, int32_t idx, const gl_point& at, Vec3 dir, float& pdf_pos,
                     float& pdf_dir) {
    pdf_pos = pdf_dir = 0.f;
    if (idx < 0 || size_t(idx) >= sc.emitters.size()) return;
    const Emitter& e = sc.emitters[idx];
    float r = std::max(sc.bounds_radius(), 1e-3f);
    switch (e.kind) {
    case Emitter::Kind::Area: {
        float c = glm::dot(to_vec(at.n), dir);
        pdf_pos = float(1.0 / sc.shapes[e.shape].area);
        pdf_dir = c > 0.f ? c * kInvPi : 0.f;
        return;
    }
    case Emitter::Kind::Point:
        pdf_pos = 1.f;
        pdf_dir = uniform_sphere_pdf();
        return;
    case Emitter::Kind::Spot:
        pdf_pos = 1.f;
        pdf_dir = glm::dot(dir, e.direction) > e.cos_cutoff ? uniform_cone_pdf(e.cos_cutoff) : 0.f;
        return;
    case Emitter::Kind::Projector: {
        pdf_pos = 1.f;
        float z = glm::dot(dir, e.direction);
        float x = glm::dot(dir, e.axis_x) / z, y = glm::dot(dir, e.axis_y) / z;
        bool inside = z > 0.f && std::abs(x) <= e.tan_x && std::abs(y) <= e.tan_y;
        pdf_dir = inside ? 1.f / (4.f * e.tan_x * e.tan_y * z * z * z) : 0.f;
        return;
    }
    case Emitter::Kind::Constant:
        pdf_pos = 1.f / (kPi * r * r);
        pdf_dir = uniform_sphere_pdf();
        return;
    case Emitter::Kind::Envmap: // dir travels into the scene, away from the map
        pdf_pos = 1.f / (kPi * r * r);
        pdf_dir = e.envmap->pdf(-dir);
        return;
    case Emitter::Kind::Directional:
        pdf_pos = 1.f / (kPi * r * r);
        pdf_dir = 1.f;
        return;
    }
}

} // namespace gilab
