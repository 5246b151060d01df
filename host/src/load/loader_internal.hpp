// Shared between the loader's translation units; not part of the loader's interface.
#pragma once

#include "load/loader.hpp"
#include "load/properties.hpp"
#include "model/bsdf/bsdfs.hpp"

#include <set>

namespace gilab {

struct TextureDecode;

// A copy of t with every value times s, baked into its texels (0.6's scale texture).
std::shared_ptr<const Texture> scaled(const Texture& t, Color s);
// The largest channel value the texture takes.
float texture_max(const Texture& t);
// A scene's integrator parameter in the plugin registry's form.
ParamValue param_value(const Property& p);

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
    void refuse_ism_without_points() const;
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
    Shape make_shape(const XmlNode& node, const Properties& p);
    int build_group(const XmlNode& node); // index into the scene's groups
    void build_instance(const XmlNode& node, const Properties& p);
    void mesh_attributes_read(const XmlNode& n, std::set<std::string>& out) const;
    int build_emitter(const XmlNode& node, int shape);
    void build_sensor(const XmlNode& node);
    void field_of_view(const Properties& p, float& fov, std::string& axis) const;
    void build_integrator(const XmlNode& node);

    std::string resolve_file(const std::string& name, const SourceLoc& loc) const;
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
    std::set<std::string> fallback_warned_;
    bool have_sensor_ = false, have_integrator_ = false;
    const XmlNode* environment_ = nullptr; // the constant or envmap emitter, if any
};

} // namespace gilab
