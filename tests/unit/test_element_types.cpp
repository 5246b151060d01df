// The element registries (each kind's beside its loaders in load/) against the loader: every
// registered type loads from an example, in a 3.x and (where it exists there) a 0.x file; the
// parameters the loader asks for while loading it are exactly those docs/scene-format.md lists; the
// types registered as not modelled and the names nobody registered are refused, naming what gilab
// has.
#include "load/element_types.hpp"
#include "load/loader_internal.hpp"
#include "load/properties.hpp"
#include "scene_helpers.hpp"
#include "serialized_writer.hpp"

#include <map>
#include <set>

using namespace gilab;
using namespace gilab::test;

namespace {

using Asked = std::map<std::string, std::set<std::string>>; // "tag type" -> parameter names

// Records what the loader asks of each element while it lives.
struct AskedNames {
    static inline Asked* current = nullptr;
    Asked asked;
    AskedNames() {
        current = &asked;
        Properties::observer = [](const Properties& p, const std::string& name) {
            (*current)[p.tag() + " " + p.type()].insert(name);
        };
    }
    ~AskedNames() {
        Properties::observer = nullptr;
        current = nullptr;
    }
};

struct ExampleFiles {
    std::string obj, ply, serialized, curves;
};

const ExampleFiles& files() {
    static const ExampleFiles f = [] {
        ExampleFiles e;
        e.obj =
            write_temp("element_types.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                            "f 1/1 2/2 3/3\n");
        e.ply = write_temp("element_types.ply",
                           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nproperty uchar red\n"
                           "property uchar green\nproperty uchar blue\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n"
                           "0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n");
        e.serialized =
            write_temp("element_types.serialized", serialized_file({strip(0.2f)}, 4, false));
        e.curves = write_temp("element_types.txt", "0 0 0 0.1\n0 0 1 0.1\n0 1 1 0.1\n0 1 2 0.1\n");
        return e;
    }();
    return f;
}

std::string str(const std::string& name, const std::string& value) {
    return "<string name=\"" + name + "\" value=\"" + value + "\"/>";
}
std::string checker(const std::string& name = "") {
    return "<texture type=\"bitmap\"" + (name.empty() ? "" : " name=\"" + name + "\"") + ">" +
           str("filename", data_dir() + "/checker.png") + "</texture>";
}
const std::string kDiffuse = "<bsdf type=\"diffuse\"/>";
const std::string kSensor = "<sensor type=\"perspective\"><film type=\"hdrfilm\">"
                            "<integer name=\"width\" value=\"4\"/><integer name=\"height\" "
                            "value=\"4\"/></film></sensor>";

// What an element of this type needs besides its defaults: files, nested elements.
std::string required_inside(const ElementType& t) {
    std::string kind = t.kind, name = t.name;
    const ExampleFiles& f = files();
    if (kind == "bsdf") {
        if (name == "twosided" || name == "mask") return kDiffuse;
        if (name == "blendbsdf") return kDiffuse + kDiffuse;
        if (name == "normalmap") return checker("normalmap") + kDiffuse;
        if (name == "bumpmap") return checker() + kDiffuse;
    } else if (kind == "shape") {
        if (name == "obj") return str("filename", f.obj);
        if (name == "ply") return str("filename", f.ply);
        if (name == "serialized") return str("filename", f.serialized);
        if (name == "linearcurve" || name == "bsplinecurve") return str("filename", f.curves);
        if (name == "sdfgrid") return str("filename", data_dir() + "/sdf_sphere_9.vol");
        if (name == "shapegroup") return "<shape type=\"sphere\"/>";
        if (name == "instance") return "<ref id=\"group\"/>";
    } else if (kind == "emitter") {
        if (name == "envmap") return str("filename", data_dir() + "/checker.png");
    } else if (kind == "texture") {
        if (name == "bitmap") return str("filename", data_dir() + "/checker.png");
        if (name == "mesh_attribute") return str("name", "vertex_color");
        if (name == "scale") return "<rgb name=\"value\" value=\"0.5\"/>";
    } else if (kind == "sensor") {
        if (name == "thinlens") return "<float name=\"aperture_radius\" value=\"0.1\"/>";
    } else if (kind == "phase") {
        if (name == "blendphase")
            return "<float name=\"weight\" value=\"0.3\"/><phase type=\"isotropic\"/>"
                   "<phase type=\"hg\"/>";
    } else if (kind == "volume") {
        if (name == "gridvolume") return str("filename", data_dir() + "/density_5x4x4.vol");
    }
    return "";
}

// A scene holding one element of type t, in the context its kind needs.
std::string example(const ElementType& t) {
    std::string kind = t.kind, self = "<" + kind + " type=\"" + t.name + "\"";
    std::string element = self + ">" + required_inside(t) + "</" + kind + ">";
    std::string mesh = "<shape type=\"ply\">" + str("filename", files().ply);
    if (kind == "bsdf") return kSensor + "<shape type=\"sphere\">" + element + "</shape>";
    if (kind == "shape") {
        if (t.name == std::string("shapegroup"))
            return kSensor + self + " id=\"group\">" + required_inside(t) + "</shape>" +
                   "<shape type=\"instance\"><ref id=\"group\"/></shape>";
        if (t.name == std::string("instance"))
            return kSensor +
                   "<shape type=\"shapegroup\" id=\"group\"><shape type=\"sphere\"/>"
                   "</shape>" +
                   element;
        return kSensor + element;
    }
    if (kind == "emitter")
        return kSensor + (t.name == std::string("area")
                              ? "<shape type=\"sphere\">" + element + "</shape>"
                              : element);
    if (kind == "texture") // on a mesh with vertex colours, for the mesh attributes
        return kSensor + mesh + "<bsdf type=\"diffuse\">" +
               element.insert(self.size(), " name=\"reflectance\"") + "</bsdf></shape>";
    std::string film = "<film type=\"hdrfilm\"><integer name=\"width\" value=\"4\"/>"
                       "<integer name=\"height\" value=\"4\"/></film>";
    if (kind == "sensor")
        return "<sensor type=\"" + std::string(t.name) + "\">" + required_inside(t) + film +
               "</sensor>";
    if (kind == "film") return "<sensor type=\"perspective\">" + element + "</sensor>";
    if (kind == "rfilter")
        return "<sensor type=\"perspective\"><film type=\"hdrfilm\">" + element +
               "</film></sensor>";
    // media fill a sphere; a phase function or a volume is a heterogeneous medium's
    auto filling = [&](const std::string& medium) {
        return kSensor + "<shape type=\"sphere\"><bsdf type=\"null\"/>" + medium + "</shape>";
    };
    if (kind == "medium") return filling(element.insert(self.size(), " name=\"interior\""));
    if (kind == "phase")
        return filling("<medium type=\"heterogeneous\" name=\"interior\">" + element + "</medium>");
    if (kind == "volume")
        return filling("<medium type=\"heterogeneous\" name=\"interior\">" +
                       element.insert(self.size(), " name=\"sigma_t\"") + "</medium>");
    return "<sensor type=\"perspective\">" + film + element + "</sensor>"; // sampler
}

// A scene whose <shape type="mesh"> is handed a triangle in memory, as load_dict hands it.
void load_with_memory_mesh(const std::string& xml) {
    XmlScene tree = load_xml_scene_string(xml, virtual_path(), {});
    auto tri = std::make_shared<Mesh>();
    tri->p = {Vec3(0.f), Vec3(1.f, 0.f, 0.f), Vec3(0.f, 1.f, 0.f)};
    tri->tris = {glm::uvec3(0, 1, 2)};
    for (XmlNode& n : tree.root.children)
        if (n.tag == "shape") n.mesh = tri;
    load_scene_tree(tree, virtual_path(), {});
}

std::set<std::string> listed(const ElementType& t, bool with_legacy) {
    std::set<std::string> names;
    for (const ElementParam& p : t.params)
        if (with_legacy || !p.legacy_only) names.insert(p.name);
    return names;
}

std::string join(const std::set<std::string>& s) {
    std::string out;
    for (const std::string& n : s)
        out += (out.empty() ? "" : ", ") + n;
    return out.empty() ? "(none)" : out;
}

} // namespace

TEST(ElementTypes, EveryTypeLoadsAndTheLoaderReadsTheParametersListed) {
    int checked = 0;
    for (const ElementType* e : element_types()) {
        const ElementType& t = *e;
        if (!t.modelled) continue;
        std::string key = std::string(t.kind) + " " + t.name;
        SCOPED_TRACE(key);
        std::set<std::string> asked_any;
        for (const char* version : {"3.0.0", "0.6.0"}) {
            bool legacy = version[0] == '0';
            AskedNames asked;
            std::string xml = scene3(example(t), version);
            if (t.legacy_only && !legacy) {
                expect_scene_error(xml, std::string("type \"") + t.name + "\" is not supported");
                continue;
            }
            try {
                if (t.name == std::string("mesh"))
                    load_with_memory_mesh(xml);
                else
                    load_str(xml);
            } catch (const Error& e) {
                ADD_FAILURE() << version << " example fails to load: " << e.what() << "\n" << xml;
                continue;
            }
            const std::set<std::string>& names = asked.asked[key];
            asked_any.insert(names.begin(), names.end());
            if (!legacy) { // what a 3.x file reads is listed, and 0.x-only parameters are not read
                EXPECT_EQ(join(names), join(listed(t, false)))
                    << "the 3.x loader asks for the first list, scene-format lists the second";
            }
        }
        // over both versions: every parameter listed is read somewhere, and nothing else
        EXPECT_EQ(join(asked_any), join(listed(t, true)));
        ++checked;
    }
    EXPECT_GT(checked, 50);
}

TEST(ElementTypes, UnmodelledAndUnknownTypesAreRefusedWithWhatGilabHas) {
    for (const char* kind : element_kinds()) {
        SCOPED_TRACE(kind);
        ElementType unknown{kind, "no_such_type", ""};
        std::string has = "; gilab has " + modelled_types(kind, false);
        expect_scene_error(scene3(example(unknown)),
                           "type \"no_such_type\" is not supported" + has);
        int refused = 0;
        for (const ElementType* e : element_types())
            if (const ElementType& t = *e; t.kind == std::string(kind) && !t.modelled) {
                expect_scene_error(scene3(example(t), t.legacy_only ? "0.6.0" : "3.0.0"),
                                   std::string("type \"") + t.name +
                                       "\" is not modelled by gilab (" + t.doc + ")");
                ++refused;
            }
        if (std::string(kind) != "sampler" && std::string(kind) != "medium") {
            EXPECT_GT(refused, 0); // Mitsuba has more of each
        }
    }
}

TEST(ElementTypes, EachTypeIsRegisteredOnce) {
    std::set<std::string> seen;
    for (const ElementType* e : element_types()) {
        const ElementType& t = *e;
        EXPECT_TRUE(seen.insert(std::string(t.kind) + " " + t.name).second)
            << t.kind << " " << t.name;
        std::set<std::string> params;
        for (const ElementParam& p : t.params)
            EXPECT_TRUE(params.insert(p.name).second) << t.name << " lists " << p.name << " twice";
    }
}

TEST(ElementTypes, ModelledTypesHaveALoaderAndTheOthersNone) {
    auto check = [](const auto& registry, auto has_loader) {
        for (const auto& r : registry)
            EXPECT_EQ(r.type.modelled, has_loader(r.load)) << r.type.kind << " " << r.type.name;
    };
    auto pointer = [](auto load) { return load != nullptr; };
    check(bsdf_types(), pointer);
    check(emitter_types(), pointer);
    check(texture_types(), pointer);
    check(shape_types(), [](const ShapeLoad& l) { return l.geometry || l.place; });
}
