// The scene elements gilab knows, one registry per kind (<bsdf>, <shape>, <emitter>, ...): each
// type named once, with what it is, the parameters the loader reads for it and its loader. The
// loader refuses unknown and unmodelled types from here, its messages list what gilab has from
// here, and `gilab elements --markdown` prints docs/scene-format.md from here. A test loads an
// example of every type and checks that the parameters the loader asks for are the ones listed.
#pragma once

#include "util/error.hpp"

#include <string>
#include <vector>

namespace gilab {

struct ElementParam {
    const char* name;
    const char* type; // as a scene writes it: float, integer, boolean, string, rgb, texture...
    const char* default_value;
    const char* doc;
    bool legacy_only = false; // read in 0.x files only (0.6's meaning)
};

struct ElementType {
    const char* kind; // the XML tag: bsdf, shape, emitter, texture, sensor, film, rfilter...
    const char* name; // the type attribute
    // Modelled: what gilab renders. Not modelled: why it is refused (a Mitsuba type gilab
    // knows of but does not render).
    const char* doc;
    bool modelled = true;
    bool legacy_only = false; // a 0.x type (0.6's scale texture); Mitsuba 3 files lack it
    std::vector<ElementParam> params = {};
};

// A registered type and its loader: each kind's registry (bsdf_types.cpp, ...) holds these,
// so that a type is named once, beside the code that builds it and the parameters it reads.
template <class Load> struct Registered {
    ElementType type;
    Load load{}; // empty for a type gilab does not model
};

// The entry of a kind's registry called `name`; what element_type() refuses, refused as it does.
template <class Load>
const Registered<Load>& registered_type(const std::vector<Registered<Load>>& types,
                                        const std::string& name, bool legacy, const SourceLoc& loc,
                                        bool allow_unmodelled = false, const char* hint = nullptr) {
    for (const Registered<Load>& r : types)
        if (name == r.type.name && (legacy || !r.type.legacy_only) &&
            (r.type.modelled || allow_unmodelled))
            return r;
    element_type(types.front().type.kind, name, legacy, loc, allow_unmodelled, hint); // throws
    throw SceneError(loc, std::string(types.front().type.kind) + " type \"" + name +
                              "\" is in no registry (a bug)");
}

// a's parameters followed by b's (a type's own after those of its family).
inline std::vector<ElementParam> joined(std::vector<ElementParam> a,
                                        const std::vector<ElementParam>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// Parameters several kinds share.
inline constexpr ElementParam kToWorldParam{"to_world", "transform", "identity", "object to world"};
inline constexpr ElementParam kFilenameParam{
    "filename", "string", "(required)",
    "the file, found beside the scene, in its <path>s and -a folders"};
inline constexpr ElementParam kFlipNormalsParam{"flip_normals", "boolean", "false",
                                                "turn the normals (and the side that emits) over"};

// Every registered type of every kind, kinds in the order of docs/scene-format.md.
const std::vector<const ElementType*>& element_types();
// The kinds, in that order.
const std::vector<const char*>& element_kinds();

// The registered type `name` of `kind`, or an error at `loc` naming what gilab has: for an
// unknown type, and for a known one it does not model, unless `allow_unmodelled` (the caller
// then stands something in). The refusal of an unmodelled type ends with `hint`, if given.
// `legacy` is whether the element comes from a 0.x file.
const ElementType& element_type(const std::string& kind, const std::string& name, bool legacy,
                                const SourceLoc& loc, bool allow_unmodelled = false,
                                const char* hint = nullptr);
// "diffuse, twosided, ..." : the modelled types of a kind (0.x types included when `legacy`).
std::string modelled_types(const std::string& kind, bool legacy);

std::string format_elements_markdown(); // docs/scene-format.md
std::string format_elements_text();     // `gilab elements`

} // namespace gilab
