// The host's BSDF queries (gl_host_api's bsdf_*): the shading point of a hit, and the rules
// every BSDF shares. A direction counts as being on a side of the surface only when the
// geometric and the shading normal agree on it: no light leaks through surfaces whose shading
// normals bend across the geometric one. Importance transport includes the adjoint
// shading-normal correction (Veach 1997, eq. 5.19).
#include "model/geometry.hpp"
#include "model/shading.hpp"

#include "model/bsdf/bsdfs.hpp"

#include <gilab/sampling.hpp>

namespace gilab {

namespace {

const BsdfNode& default_bsdf() {
    static const std::unique_ptr<BsdfNode> d = make_diffuse(Texture::constant(Color(0.5f)));
    return *d;
}

const BsdfNode& node_of(const Scene& sc, const gl_hit& h) {
    return h.bsdf >= 0 ? *sc.bsdfs[h.bsdf] : default_bsdf();
}

// dp/du and dp/dv of the hit's triangle against Mitsuba's uv (v pointing down the image).
bool triangle_tangents(const Shape& s, uint32_t prim, Vec3& dpdu, Vec3& dpdv) {
    if (s.mesh.uv.empty() || prim >= s.mesh.tris.size()) return false;
    glm::uvec3 t = s.mesh.tris[prim];
    Vec3 e1 = s.mesh.p[t.y] - s.mesh.p[t.x], e2 = s.mesh.p[t.z] - s.mesh.p[t.x];
    Vec2 d1 = s.mesh.uv[t.y] - s.mesh.uv[t.x], d2 = s.mesh.uv[t.z] - s.mesh.uv[t.x];
    d1.y = -d1.y;
    d2.y = -d2.y;
    float det = d1.x * d2.y - d1.y * d2.x;
    if (!(std::abs(det) > 1e-20f)) return false;
    float inv = 1.f / det;
    dpdu = (d2.y * e1 - d1.y * e2) * inv;
    dpdv = (d1.x * e2 - d2.x * e1) * inv;
    return true;
}

// The mesh's colour attributes at the hit: the face's colour, and the vertex colours at the
// hit's barycentrics, recovered from its position (in the group's space for an instance).
void mesh_attributes(const Shape& s, const Shape& hit_shape, const gl_hit& h, TexturePoint& tp) {
    if (s.kind != Shape::Kind::Triangles || h.prim >= s.mesh.tris.size()) return;
    if (!s.mesh.face_color.empty()) tp.face_color = s.mesh.face_color[h.prim];
    tp.mesh = &s.mesh;
    tp.prim = h.prim;
    if (s.mesh.vertex_color.empty() && s.mesh.vertex_attributes.empty()) return;
    const glm::uvec3& t = s.mesh.tris[h.prim];
    Vec3 p = to_vec(h.p);
    if (&s != &hit_shape) p = Vec3(hit_shape.from_world * glm::vec4(p, 1.f));
    Vec3 e1 = s.mesh.p[t.y] - s.mesh.p[t.x], e2 = s.mesh.p[t.z] - s.mesh.p[t.x];
    Vec3 d = p - s.mesh.p[t.x];
    float d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
    float den = d11 * d22 - d12 * d12;
    if (!(den > 0.f)) return;
    float b1 = std::clamp((d22 * glm::dot(d, e1) - d12 * glm::dot(d, e2)) / den, 0.f, 1.f);
    float b2 = std::clamp((d11 * glm::dot(d, e2) - d12 * glm::dot(d, e1)) / den, 0.f, 1.f - b1);
    tp.b1 = b1;
    tp.b2 = b2;
    if (s.mesh.vertex_color.empty()) return;
    tp.vertex_color = (1.f - b1 - b2) * s.mesh.vertex_color[t.x] + b1 * s.mesh.vertex_color[t.y] +
                      b2 * s.mesh.vertex_color[t.z];
}

ShadingPoint shading_point(const Scene& sc, const gl_hit& h, const BsdfNode& b, int mode) {
    ShadingPoint sp;
    sp.uv = Vec2(h.u, 1.f - h.v);
    sp.mode = mode;
    Vec3 n = to_vec(h.ns);
    sp.frame = Frame(n);
    if (!b.needs_tangents() && !sc.has_mesh_attributes) return sp;
    const Shape& hit_shape = sc.shapes[h.shape];
    const bool instance = hit_shape.kind == Shape::Kind::Instance;
    const Shape& s = instance ? sc.prototypes[size_t(hit_shape.prototype)] : hit_shape;
    if (sc.has_mesh_attributes) mesh_attributes(s, hit_shape, h, sp);
    if (!b.needs_tangents()) return sp;
    Vec3 dpdu, dpdv;
    if (s.kind == Shape::Kind::SdfGrid) {
        return sp; // no parameterization, as in Mitsuba: any frame around the normal
    } else if (s.kind == Shape::Kind::Curve) {
        // The segment's own parameter back from Mitsuba's v, which runs along all segments
        // (to within the segment count times float precision: a small turn of the tangent).
        float v =
            std::clamp((1.f - h.v) * float(s.curves->segment_count()) - float(h.prim), 0.f, 1.f);
        CurveSurface cs = curve_surface(*s.curves, h.prim, v, to_vec(h.p));
        dpdu = cs.dpdu;
        dpdv = cs.dpdv;
    } else if (s.kind == Shape::Kind::Sphere) {
        Vec3 p = to_vec(h.p);
        if (instance) p = Vec3(hit_shape.from_world * glm::vec4(p, 1.f));
        sphere_tangents(s, p - s.center, dpdu, dpdv);
    } else if (!triangle_tangents(s, h.prim, dpdu, dpdv)) {
        return sp; // no texture coordinates: any frame around the normal
    }
    if (instance) {
        dpdu = instance_vector(hit_shape, dpdu);
        dpdv = instance_vector(hit_shape, dpdv);
    }
    sp.dpdu = dpdu;
    sp.dpdv = dpdv;
    Vec3 tangent = dpdu - n * glm::dot(n, dpdu);
    float len = glm::length(tangent);
    if (len > 0.f) {
        tangent /= len;
        sp.frame = Frame(tangent, glm::cross(n, tangent), n);
    }
    return sp;
}

// w's side of the surface by its shading-frame z, when the geometric normal agrees.
bool consistent(Vec3 w, float local_z, Vec3 ng) {
    float g = glm::dot(w, ng);
    return (g > 0.f && local_z > 0.f) || (g < 0.f && local_z < 0.f);
}

[[gnu::always_inline]] inline float adjoint_factor(Vec3 wo, Vec3 wi, Vec3 ns, Vec3 ng) {
    float num = std::abs(glm::dot(wo, ns)) * std::abs(glm::dot(wi, ng));
    float den = std::abs(glm::dot(wo, ng)) * std::abs(glm::dot(wi, ns));
    return den > 0.f ? num / den : 0.f;
}

// The plain diffuse BSDF in world space (BsdfNode::lambert): both directions above both normals;
// twosided (BsdfNode::lambert_two_sided), the normals turned to wo's side of the surface first.
struct Lambert {
    const Texture* r;
    Vec3 ng, ns;
    // r is null for every other BSDF, which the general path answers: nothing read for those
    Lambert(const BsdfNode& b, const gl_hit& h, Vec3 wo)
        : r(b.lambert ? b.lambert : b.lambert_two_sided) {
        if (!r) return;
        ng = to_vec(h.ng), ns = to_vec(h.ns);
        if (!b.lambert && glm::dot(wo, ng) < 0.f) ng = -ng, ns = -ns;
    }
    bool above(Vec3 w) const { return glm::dot(w, ng) > 0.f && glm::dot(w, ns) > 0.f; }
};

// Everything a query needs: the BSDF, its shading point, and wo in its frame.
struct Query {
    const BsdfNode& b;
    ShadingPoint sp;
    Vec3 ng, wo_local;
    bool valid;
    Query(const Scene& sc, const gl_hit& h, Vec3 wo, int mode)
        : b(node_of(sc, h)), sp(shading_point(sc, h, b, mode)), ng(to_vec(h.ng)),
          wo_local(sp.frame.to_local(wo)), valid(consistent(wo, wo_local.z, ng)) {}
};

// BSDFs other than the plain diffuse one: the shading frame and the node's virtual calls.
[[gnu::noinline]] Color eval_general(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi, int mode) {
    Query q(sc, h, wo, mode);
    Vec3 li = q.sp.frame.to_local(wi);
    if (!q.valid || !consistent(wi, li.z, q.ng)) return Color(0.f);
    Color f = q.b.eval(q.sp, q.wo_local, li);
    if (mode == GL_MODE_IMPORTANCE) f *= adjoint_factor(wo, wi, q.sp.frame.n, q.ng);
    return f;
}

[[gnu::noinline]] bool sample_general(const Scene& sc, const gl_hit& h, Vec3 wo, float u_lobe,
                                      Vec2 u, int mode, gl_bsdf_sample& out) {
    Query q(sc, h, wo, mode);
    if (!q.valid) return false;
    BsdfSample s;
    if (!q.b.sample(q.sp, q.wo_local, u_lobe, u, s)) return false;
    Vec3 wi = glm::normalize(q.sp.frame.to_world(s.wi));
    if (!consistent(wi, s.wi.z, q.ng) || !(s.pdf > 0.f)) return false;
    if (mode == GL_MODE_IMPORTANCE) s.weight *= adjoint_factor(wo, wi, q.sp.frame.n, q.ng);
    out.wi = to_gl(wi);
    out.pdf = s.pdf;
    out.weight = to_gl_color(s.weight);
    out.flags = s.flags;
    return true;
}

[[gnu::noinline]] float pdf_general(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi) {
    Query q(sc, h, wo, GL_MODE_RADIANCE);
    Vec3 li = q.sp.frame.to_local(wi);
    if (!q.valid || !consistent(wi, li.z, q.ng)) return 0.f;
    return q.b.pdf(q.sp, q.wo_local, li);
}

[[gnu::noinline]] Color eval_pdf_general(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi,
                                         int mode, float& pdf, float* pdf_rev) {
    Query q(sc, h, wo, mode);
    Vec3 li = q.sp.frame.to_local(wi);
    if (!q.valid || !consistent(wi, li.z, q.ng)) return Color(0.f);
    pdf = q.b.pdf(q.sp, q.wo_local, li);
    if (pdf_rev) *pdf_rev = q.b.pdf(q.sp, li, q.wo_local); // wrappers re-derive wi's frame
    Color f = q.b.eval(q.sp, q.wo_local, li);
    if (mode == GL_MODE_IMPORTANCE) f *= adjoint_factor(wo, wi, q.sp.frame.n, q.ng);
    return f;
}

} // namespace

Color bsdf_eval(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi, int mode) {
    if (Lambert l(node_of(sc, h), h, wo); l.r) {
        if (!l.above(wo) || !l.above(wi)) return Color(0.f);
        Color f = l.r->eval(h.u, h.v) * (kInvPi * glm::dot(wi, l.ns));
        if (mode == GL_MODE_IMPORTANCE) f *= adjoint_factor(wo, wi, l.ns, l.ng);
        return f;
    }
    return eval_general(sc, h, wo, wi, mode);
}

bool bsdf_sample(const Scene& sc, const gl_hit& h, Vec3 wo, float u_lobe, Vec2 u, int mode,
                 gl_bsdf_sample& out) {
    if (Lambert l(node_of(sc, h), h, wo); l.r) {
        if (!l.above(wo)) return false;
        Vec3 local = square_to_cosine_hemisphere(u);
        Vec3 wi = Frame(l.ns).to_world(local);
        if (!l.above(wi) || local.z <= 0.f) return false;
        Color w = l.r->eval(h.u, h.v);
        if (mode == GL_MODE_IMPORTANCE) w *= adjoint_factor(wo, wi, l.ns, l.ng);
        out.wi = to_gl(wi);
        out.pdf = local.z * kInvPi;
        out.weight = to_gl_color(w);
        out.flags = GL_BSDF_DIFFUSE;
        return true;
    }
    return sample_general(sc, h, wo, u_lobe, u, mode, out);
}

float bsdf_pdf(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi) {
    if (Lambert l(node_of(sc, h), h, wo); l.r)
        return l.above(wo) && l.above(wi) ? glm::dot(wi, l.ns) * kInvPi : 0.f;
    return pdf_general(sc, h, wo, wi);
}

Color bsdf_eval_pdf(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi, int mode, float& pdf,
                    float* pdf_rev) {
    pdf = 0.f;
    if (pdf_rev) *pdf_rev = 0.f;
    if (Lambert l(node_of(sc, h), h, wo); l.r) {
        if (!l.above(wo) || !l.above(wi)) return Color(0.f);
        float cos_i = glm::dot(wi, l.ns);
        pdf = cos_i * kInvPi;
        if (pdf_rev) *pdf_rev = glm::dot(wo, l.ns) * kInvPi;
        Color f = l.r->eval(h.u, h.v) * (kInvPi * cos_i);
        if (mode == GL_MODE_IMPORTANCE) f *= adjoint_factor(wo, wi, l.ns, l.ng);
        return f;
    }
    return eval_pdf_general(sc, h, wo, wi, mode, pdf, pdf_rev);
}

Color bsdf_albedo(const Scene& sc, const gl_hit& h) {
    Query q(sc, h, to_vec(h.ng), GL_MODE_RADIANCE);
    return q.b.albedo(q.sp);
}

uint32_t bsdf_flags(const Scene& sc, const gl_hit& h) { return node_of(sc, h).flags(); }

Color bsdf_null_transmission(const Scene& sc, const gl_hit& h, Vec3 wo) {
    const BsdfNode& b = node_of(sc, h);
    if (!(b.flags() & GL_BSDF_NULL)) return Color(0.f);
    ShadingPoint sp = shading_point(sc, h, b, GL_MODE_RADIANCE);
    return b.null_transmission(sp, sp.frame.to_local(wo));
}

// Mitsuba's BSDFSample::eta for the pair, as the BSDF sees it in its frame (a twosided
// dielectric is entered from either side, a bump map's from its perturbed normal's).
float bsdf_eta(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 wi) {
    Query q(sc, h, wo, GL_MODE_RADIANCE);
    return q.b.eta(q.sp, q.wo_local, q.sp.frame.to_local(wi));
}

float bsdf_bound(const Scene& sc, const gl_hit& h, Vec3 wo, Vec3 axis, float cos_beta) {
    cos_beta = std::clamp(cos_beta, -1.f, 1.f);
    float sin_beta = sin_of(cos_beta);
    if (Lambert l(node_of(sc, h), h, wo); l.r) {
        if (!l.above(wo)) return 0.f;
        return max_component(l.r->eval(h.u, h.v)) * kInvPi *
               cone_cos_max(l.ns, axis, cos_beta, sin_beta);
    }
    Query q(sc, h, wo, GL_MODE_RADIANCE);
    if (!q.valid) return 0.f;
    return q.b.bound(q.sp, q.wo_local, q.sp.frame.to_local(axis), cos_beta, sin_beta);
}

bool bsdf_is_diffuse(const Scene& sc, int32_t bsdf) {
    // a normal or bump map moves the shading normal away from the hit's: not Lambertian about it
    return bsdf < 0 ||
           (sc.bsdfs[bsdf]->flags() == GL_BSDF_DIFFUSE && !sc.bsdfs[bsdf]->needs_tangents());
}

} // namespace gilab
