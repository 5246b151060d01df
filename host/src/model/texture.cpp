#include "model/texture.hpp"

#include "model/scene.hpp"

#include <cmath>

namespace gilab {

namespace {
// The texel index that a lookup at i reads, or -1 for a constant outside (zero and one).
int wrap_index(int i, int n, Texture::Wrap w) {
    if ((w == Texture::Wrap::Zero || w == Texture::Wrap::One) && (i < 0 || i >= n)) return -1;
    switch (w) {
    case Texture::Wrap::Clamp:
        return std::clamp(i, 0, n - 1);
    case Texture::Wrap::Mirror: {
        int m = ((i % (2 * n)) + 2 * n) % (2 * n);
        return m < n ? m : 2 * n - 1 - m;
    }
    default:
        return ((i % n) + n) % n;
    }
}
} // namespace

Vec2 Texture::transform(Vec2 uv) const {
    if (!transformed) return uv;
    glm::vec3 t = to_uv * glm::vec3(uv, 1.f);
    return {t.x, t.y};
}

Color Texture::texel(int x, int y) const {
    int i = wrap_index(x, width, wrap_u), j = wrap_index(y, height, wrap_v);
    if (i < 0) return Color(wrap_u == Wrap::One ? 1.f : 0.f);
    if (j < 0) return Color(wrap_v == Wrap::One ? 1.f : 0.f);
    return pixels[size_t(j) * width + i];
}

// The checkerboard's square at uv: color0 where both halves agree. Mitsuba 3 reads a
// checkerboard as a number with the opposite phase to the one it has as a colour (its eval_1
// picks color0 where eval picks color1); scenes, and Mitsuba's references, are written against
// that, so gilab does the same.
const Texture& Texture::checker_child(Vec2 uv_in, bool as_number) const {
    Vec2 uv = transform(uv_in);
    bool mx = uv.x - std::floor(uv.x) > .5f, my = uv.y - std::floor(uv.y) > .5f;
    return (mx == my) != as_number ? *color0 : *color1; // children: their own to_uv
}

// The mesh attribute at a shading point: the colours come ready in the point, others are
// looked up by name (only scenes that name them pay for it).
Color Texture::attribute_at(const TexturePoint& tp) const {
    if (attribute == "vertex_color") return tp.vertex_color;
    if (attribute == "face_color") return tp.face_color;
    if (!tp.mesh) return Color(0.f);
    for (const MeshAttributeArray& a :
         face_attribute ? tp.mesh->face_attributes : tp.mesh->vertex_attributes) {
        if (a.name != attribute) continue;
        if (face_attribute) return a.at(tp.prim);
        const glm::uvec3& t = tp.mesh->tris[tp.prim];
        return (1.f - tp.b1 - tp.b2) * a.at(t.x) + tp.b1 * a.at(t.y) + tp.b2 * a.at(t.z);
    }
    return Color(0.f);
}

Color Texture::eval(const TexturePoint& tp) const {
    switch (kind) {
    case Kind::MeshAttribute:
        return scale * attribute_at(tp);
    case Kind::Checkerboard:
        return checker_child(tp.uv, false).eval(tp);
    default:
        return eval_uv(tp.uv);
    }
}

float Texture::eval_1(const TexturePoint& tp) const {
    switch (kind) {
    case Kind::MeshAttribute:
        return luminance(eval(tp));
    case Kind::Checkerboard:
        return checker_child(tp.uv, true).eval_1(tp);
    default:
        return eval_1(tp.uv);
    }
}

Color Texture::eval_uv(Vec2 uv_in) const {
    if (kind == Kind::Constant) return value;
    Vec2 uv = transform(uv_in);
    if (kind == Kind::Checkerboard) return checker_child(uv_in, false).eval_uv(uv_in);
    float x = uv.x * width, y = uv.y * height;
    if (nearest) return texel(int(std::floor(x)), int(std::floor(y)));
    x -= 0.5f;
    y -= 0.5f;
    int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    float fx = x - x0, fy = y - y0;
    return (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x0 + 1, y0)) +
           fy * ((1 - fx) * texel(x0, y0 + 1) + fx * texel(x0 + 1, y0 + 1));
}

float Texture::eval_1(Vec2 uv_in) const {
    if (kind != Kind::Checkerboard) return luminance(eval_uv(uv_in));
    return checker_child(uv_in, true).eval_1(uv_in);
}

Vec2 Texture::grad_1(Vec2 uv_in) const {
    if (kind != Kind::Bitmap) return Vec2(0.f); // constant, or piecewise constant
    Vec2 uv = transform(uv_in);
    if (nearest) return Vec2(0.f);
    float x = uv.x * width - 0.5f, y = uv.y * height - 0.5f;
    int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    float fx = x - x0, fy = y - y0;
    float v00 = luminance(texel(x0, y0)), v10 = luminance(texel(x0 + 1, y0)),
          v01 = luminance(texel(x0, y0 + 1)), v11 = luminance(texel(x0 + 1, y0 + 1));
    // derivatives of the bilinear interpolant in texel units, then by the chain rule through
    // the scale to texels and the to_uv transform
    Vec2 d_xy((v10 - v00) * (1 - fy) + (v11 - v01) * fy, (v01 - v00) * (1 - fx) + (v11 - v10) * fx);
    d_xy *= Vec2(float(width), float(height));
    if (!transformed) return d_xy;
    return {to_uv[0][0] * d_xy.x + to_uv[0][1] * d_xy.y,
            to_uv[1][0] * d_xy.x + to_uv[1][1] * d_xy.y};
}

} // namespace gilab
