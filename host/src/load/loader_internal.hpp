// Shared between the loader's translation units; not part of the loader's interface.
#pragma once

#include "io/image_io.hpp"
#include "load/element_types.hpp"
#include "load/loader.hpp"
#include "load/prefetch.hpp"
#include "load/properties.hpp"
#include "model/bsdf/bsdfs.hpp"

#include <functional>
#include <set>

namespace gilab {

// A copy of t with every value times s, baked into its texels (0.6's scale texture).
std::shared_ptr<const Texture> scaled(const Texture& t, Color s);
// The largest channel value the texture takes.
float texture_max(const Texture& t);
// A scene's integrator parameter in the plugin registry's form.
ParamValue param_value(const Property& p);

class Loader;

// What a BSDF's loader (bsdf_types.cpp) is given: its element, and the helpers the parameters
// of every BSDF share.
struct BsdfBuild {
    Loader& loader;
    const Properties& p;
    const SourceLoc& loc; // the element's
    // The texture (or colour, or number) called name; `def` where absent.
    std::function<std::shared_ptr<const Texture>(const std::string& name, float def)> texture;
    // The same, null where absent.
    std::function<std::shared_ptr<const Texture>(const std::string& name)> optional_texture;
    // t scaled as 0.6's ensureEnergyConservation scales it, in 0.x files.
    std::function<std::shared_ptr<const Texture>(const std::string& name,
                                                 std::shared_ptr<const Texture> t)>
        conserving;
    // The nested BSDFs, between min and max of them.
    std::function<std::vector<const BsdfNode*>(size_t min, size_t max)> nested;
};
using BsdfLoad = std::unique_ptr<BsdfNode> (*)(BsdfBuild& b);
const std::vector<Registered<BsdfLoad>>& bsdf_types();

// What a shape's loader is given: its element, the shape to fill, and what the geometry may
// change of the shape's set-up.
struct ShapeBuild {
    Loader& loader;
    const XmlNode& node;
    const Properties& p;
    Shape& s;
    glm::mat4& to_world;
    bool& mirrored;      // a sphere under a mirroring to_world
    float& smooth_angle; // vertex normals to compute: 180 smooth, less split, -1 the file's
};
// A shape type's loader: geometry fills `s`; place handles an element that is no geometry
// (a shapegroup, an instance) whole, and is refused inside a shapegroup.
struct ShapeLoad {
    void (*geometry)(ShapeBuild& b) = nullptr;
    void (*place)(Loader& loader, const XmlNode& node, const Properties& p) = nullptr;
};
const std::vector<Registered<ShapeLoad>>& shape_types();

// What a texture's loader is given: its element and the texture to fill. It returns a texture
// of its own making instead (0.6's scale), or null.
struct TextureBuild {
    Loader& loader;
    const Properties& p;
    const SourceLoc& loc;
    Texture& tex;
};
using TextureLoad = std::shared_ptr<const Texture> (*)(TextureBuild& b);
const std::vector<Registered<TextureLoad>>& texture_types();

// What an emitter's loader is given: its element, the emitter to fill, the shape it is
// nested in (-1: none) and the claim of the scene's one environment.
struct EmitterBuild {
    Loader& loader;
    const XmlNode& node;
    const Properties& p;
    Emitter& e;
    const glm::mat4& to_world;
    int shape;
    std::function<void()> environment;
};
using EmitterLoad = void (*)(EmitterBuild& b);
const std::vector<Registered<EmitterLoad>>& emitter_types();

// The sensor's registries (sensor_types.cpp): what each type makes of the one sensor loader.
using SensorLoad = Camera::Kind;
enum class FilmLoad { Linear, Display }; // Display: 0.x's ldrfilm, tone mapped by the OCIO view
const std::vector<Registered<SensorLoad>>& sensor_types();
const std::vector<Registered<FilmLoad>>& film_types();
const std::vector<Registered<FilterDesc::Kind>>& rfilter_types();
const std::vector<Registered<SamplerDesc::Pattern>>& sampler_types();

// What a medium's, a phase function's and a volume's loaders are given (load_medium.cpp).
struct MediumBuild {
    Loader& loader;
    const Properties& p;
    Medium& m;
};
struct PhaseBuild {
    Loader& loader;
    const Properties& p;
    PhaseFunction& f;
};
struct VolumeBuild {
    Loader& loader;
    const Properties& p;
    Volume& v;
};
using MediumLoad = void (*)(MediumBuild& b);
using PhaseLoad = void (*)(PhaseBuild& b);
using VolumeLoad = void (*)(VolumeBuild& b);
const std::vector<Registered<MediumLoad>>& medium_types();
const std::vector<Registered<PhaseLoad>>& phase_types();
const std::vector<Registered<VolumeLoad>>& volume_types();

class Loader {
  public:
    Loader(const XmlScene& xml, const LoadOptions& opts, Scene& scene);
    void run();

    // object builders; each returns an index into the scene's tables
    int build_bsdf(const ChildObject& obj);
    // BSDF parameters: a number that must not be a texture, an IOR (number or name), roughness.
    float number(const Properties& p, const std::string& name, float def);
    float ior(const Properties& p, const std::string& name, const std::string& def);
    Roughness roughness(const Properties& p, bool allow_anisotropic, bool allow_texture);
    // How the element's textures are read as numbers: 0.6's channel mean in 0.x files.
    static Texture::AsNumber as_number(const Properties& p) {
        return p.legacy() ? Texture::AsNumber::ChannelMean : Texture::AsNumber::Luminance;
    }
    std::unique_ptr<BsdfNode> build_principled(const Properties& p, bool thin);
    std::shared_ptr<SdfGrid> sdf_grid(const XmlNode& node, const Properties& p,
                                      const glm::mat4& to_world);
    HairParams hair_params(const Properties& p);
    std::shared_ptr<const Texture> build_texture(const ChildObject& obj);
    // A 0.6 bitmap's filterType, maxAnisotropy, cache, gamma and channel.
    void legacy_bitmap(const Properties& p, std::string& filter, TextureDecode& decode);
    // A texture read by uv alone (emitters, bump heights): a mesh_attribute is refused.
    std::shared_ptr<const Texture> uv_texture(const ChildObject& obj, const char* what);
    std::shared_ptr<const Texture> color_or_texture(const Properties& p, const std::string& name,
                                                    Color def);
    void build_shape(const XmlNode& node);
    Shape make_shape(const XmlNode& node, const Properties& p, const ShapeLoad& load);
    int build_group(const XmlNode& node); // index into the scene's groups
    void build_instance(const XmlNode& node, const Properties& p);
    void mesh_attributes_read(const XmlNode& n, std::set<std::string>& out) const;
    int build_emitter(const XmlNode& node, int shape);
    void build_sensor(const XmlNode& node);
    // Media (load_medium.cpp): a <medium> by reference or inline, memoized; the one nested in
    // a sensor or emitter (-1: none); a medium's phase function and volumes.
    int build_medium(const ChildObject& obj);
    int nested_medium(const Properties& p, const char* what);
    std::shared_ptr<const PhaseFunction> build_phase(const Properties& medium);
    std::shared_ptr<const PhaseFunction> phase_of(const ChildObject& obj);
    Volume medium_volume(const Properties& p, const std::string& name, Color def,
                         bool constant_only);
    void grid_volume(VolumeBuild& b);
    void field_of_view(const Properties& p, float& fov, std::string& axis) const;
    void build_integrator(const XmlNode& node);

    std::string resolve_file(const std::string& name, const SourceLoc& loc) const;
    // The scene's mesh and image files, read ahead on the other cores (prefetch.hpp).
    FilePrefetch& prefetch() { return prefetch_; }
    // A texture file's linear texels, read ahead where it could be.
    DecodedTexture texture_image(const std::string& file, const TextureDecode& decode,
                                 const SourceLoc& loc);
    Properties props(const XmlNode& node) const { return Properties(node, ids_); }
    void finish(const Properties& p) const { p.check_unused(opts_.allow_unused); }

  private:
    void collect_ids(const XmlNode& n);
    void refuse_reference_cycles(const XmlNode& root) const;

    const XmlScene& xml_;
    const LoadOptions& opts_;
    Scene& scene_;
    IdTable ids_;
    std::map<const XmlNode*, int> bsdf_memo_;
    std::map<const XmlNode*, std::shared_ptr<const Texture>> texture_memo_;
    std::map<const XmlNode*, int> group_memo_;
    std::map<const XmlNode*, int> medium_memo_;
    std::set<std::string> fallback_warned_;
    bool have_sensor_ = false, have_integrator_ = false;
    const XmlNode* environment_ = nullptr; // the constant or envmap emitter, if any
    FilePrefetch prefetch_;                // last: stopped first, while the rest is alive
};

} // namespace gilab
