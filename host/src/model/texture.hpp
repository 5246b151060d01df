// Textures: constants, bitmaps and checkerboards, evaluated in Mitsuba 3's texture coordinates
// ((0, 0) is a bitmap's top-left corner), after the texture's own `to_uv` transform.
#pragma once

#include <gilab/math.hpp>
#include <glm/mat3x3.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gilab {

struct Mesh;

// One of a mesh's attributes: 1 or 3 floats per vertex or per triangle.
struct MeshAttributeArray {
    std::string name; // vertex_NAME or face_NAME
    int dim = 1;
    std::vector<float> values;
    Color at(size_t i) const {
        const float* v = &values[i * size_t(dim)];
        return dim == 1 ? Color(v[0]) : Color(v[0], v[1], v[2]);
    }
};

// What a texture reads at a shading point: Mitsuba's uv and the mesh's colour attributes there
// (interpolated vertex colours, the face's colour; zero where the mesh has none); for other
// attributes, the mesh, the triangle and the barycentrics of vertices 1 and 2.
struct TexturePoint {
    Vec2 uv{0.f};
    Color vertex_color{0.f}, face_color{0.f};
    const Mesh* mesh = nullptr;
    uint32_t prim = 0;
    float b1 = 0.f, b2 = 0.f;
};

struct Texture {
    enum class Kind { Constant, Bitmap, Checkerboard, MeshAttribute };
    // Lookups outside [0, 1]: Mitsuba 3's three modes, and 0.6's zero and one (a texel outside
    // the image reads as 0 or 1).
    enum class Wrap { Repeat, Mirror, Clamp, Zero, One };
    Kind kind = Kind::Constant;
    Color value{0.f};                                  // the constant, or the texture's mean
    int width = 0, height = 0;                         // bitmaps
    std::vector<Color> pixels;                         // row-major, top row first
    bool nearest = false;                              // filter_type="nearest" instead of bilinear
    Wrap wrap_u = Wrap::Repeat, wrap_v = Wrap::Repeat; // 0.6 sets each axis; Mitsuba 3 both
    std::shared_ptr<const Texture> color0, color1;     // checkerboard
    glm::mat3 to_uv{1.f};
    bool transformed = false;
    std::string attribute;       // mesh_attribute: its name
    bool face_attribute = false; // mesh_attribute: per face, else interpolated per vertex
    Color scale{1.f};            // mesh_attribute (0.6's scale texture makes it a colour)

    // At a shading point: every kind. (The uv-only forms below serve emitters, which hold no
    // mesh_attribute: the loader refuses one there.)
    Color eval(const TexturePoint& tp) const;
    float eval_1(const TexturePoint& tp) const;
    Color attribute_at(const TexturePoint& tp) const; // mesh_attribute
    // True when this texture, or one nested in it, reads a mesh attribute.
    bool reads_mesh() const {
        return kind == Kind::MeshAttribute ||
               (kind == Kind::Checkerboard && (color0->reads_mesh() || color1->reads_mesh()));
    }

    // Mitsuba's coordinates: v = 0 is the top row.
    Color eval_uv(Vec2 uv) const;
    // gilab's hit coordinates (bottom-up v, as OBJ and PLY store them).
    // (Constants answer inline: every diffuse bounce asks.)
    Color eval(float u, float v) const {
        return kind == Kind::Constant ? value : eval_uv({u, 1.f - v});
    }
    Color eval_top_down(float u, float v) const { return eval_uv({u, v}); }
    // The texture read as a number (roughness, opacity, weights, heights): the luminance.
    float eval_1(Vec2 uv) const;
    // 0.6 reads roughness, blend weights and Phong exponents as the mean of the channels (its
    // bump maps and masks as the luminance, as Mitsuba 3 reads every number).
    enum class AsNumber { Luminance, ChannelMean };
    float eval_1(const TexturePoint& tp, AsNumber how) const {
        if (how == AsNumber::Luminance) return eval_1(tp);
        Color c = eval(tp);
        return (c.x + c.y + c.z) / 3.f;
    }
    // Gradient of eval_1 with respect to Mitsuba's uv (bump mapping); zero for constants.
    Vec2 grad_1(Vec2 uv) const;
    bool is_constant() const { return kind == Kind::Constant; }
    static std::shared_ptr<const Texture> constant(Color c) {
        auto t = std::make_shared<Texture>();
        t->value = c;
        return t;
    }

  private:
    const Texture& checker_child(Vec2 uv_in, bool as_number) const;
    Vec2 transform(Vec2 uv) const;
    Color texel(int x, int y) const;
};

} // namespace gilab
