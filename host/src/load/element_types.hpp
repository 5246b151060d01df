// The scene elements gilab knows, one registry per kind (<bsdf>, <shape>, <emitter>, ...): each
// type named once, with what it is and the parameters the loader reads for it. The loader
// refuses unknown and unmodelled types from here, its messages list what gilab has from here,
// and `gilab elements --markdown` prints docs/scene-format.md from here. A test loads an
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

// Every registered type of every kind, kinds in the order of docs/scene-format.md.
const std::vector<ElementType>& element_types();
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
