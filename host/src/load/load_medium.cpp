// Participating media: the registries of <medium>, <phase> and <volume> types and their
// loaders. Mitsuba 3's parameters, with 0.6's read in 0.x files (sigmaA and sigmaS, density,
// gridvolume's own bounds and corner-aligned voxels).
#include "load/loader_internal.hpp"
#include "load/volume_io.hpp"

namespace gilab {

namespace {

using P = ElementParam;

// A colour coefficient that must be finite and non-negative.
Color coefficient(const Properties& p, const std::string& name, Color def) {
    Color c = p.get_color(name, def);
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(c[i]) || c[i] < 0.f)
            throw SceneError(p.loc_of(name), name + " must be finite and non-negative");
    return c;
}

Volume constant_volume(Color c) {
    Volume v;
    v.constant = c;
    return v;
}

// A region's world box: the unit cube under the inverse of to_local.
void place_region(Volume& v, const glm::mat4& to_world) {
    v.to_local = glm::inverse(to_world);
    v.lo = Vec3(kInfinity);
    v.hi = Vec3(-kInfinity);
    for (int k = 0; k < 8; ++k) {
        Vec3 c = Vec3(to_world * glm::vec4(float(k & 1), float((k >> 1) & 1), float(k >> 2), 1.f));
        v.lo = glm::min(v.lo, c);
        v.hi = glm::max(v.hi, c);
    }
}

const P kScale{"scale", "float", "1", "multiplies sigma_t"};
const P kSpectralExtinction{"has_spectral_extinction", "boolean", "true",
                            "accepted; gilab finds out from sigma_t"};
const P kSampleEmitters{"sample_emitters", "boolean", "true",
                        "next-event estimation at the medium's vertices"};
using MediumR = Registered<MediumLoad>;
const std::vector<MediumR> kMediumTypes = {
    {{"medium",
      "homogeneous",
      "the same sigma_t and albedo everywhere; a nested <phase> (default isotropic)",
      true,
      false,
      {{"sigma_t", "rgb, float or constvolume", "1", "extinction per unit length, before scale"},
       {"albedo", "rgb, float or constvolume", "0.75", "scattering over extinction"},
       {"sigma_a", "rgb or float", "(none)",
        "absorption, with sigma_s instead of sigma_t and albedo", true},
       {"sigma_s", "rgb or float", "(none)", "scattering, with sigma_a", true},
       kScale,
       kSampleEmitters,
       kSpectralExtinction}},
     [](MediumBuild& b) {
         b.m.kind = Medium::Kind::Homogeneous;
         if (b.p.legacy() && (b.p.has("sigma_a") || b.p.has("sigma_s"))) {
             if (b.p.has("sigma_t") || b.p.has("albedo"))
                 throw SceneError(b.p.loc_of("sigma_t"),
                                  "give sigma_a and sigma_s, or sigma_t and albedo, not both");
             Color sa = coefficient(b.p, "sigma_a", Color(0.f));
             Color ss = coefficient(b.p, "sigma_s", Color(0.f));
             Color st = sa + ss;
             b.m.sigma_t = constant_volume(st);
             b.m.albedo =
                 constant_volume({st.x > 0.f ? ss.x / st.x : 0.f, st.y > 0.f ? ss.y / st.y : 0.f,
                                  st.z > 0.f ? ss.z / st.z : 0.f});
         } else {
             b.m.sigma_t = b.loader.medium_volume(b.p, "sigma_t", Color(1.f), true);
             b.m.albedo = b.loader.medium_volume(b.p, "albedo", Color(0.75f), true);
         }
         if (b.p.legacy() && b.p.mentions("material"))
             throw SceneError(b.p.loc_of("material"),
                              "0.6's measured media (material) are not modelled; give sigma_a "
                              "and sigma_s, or sigma_t and albedo");
         b.m.phase = b.loader.build_phase(b.p);
     }},
    {{"medium",
      "heterogeneous",
      "sigma_t and albedo from volumes (grids or constants), inside sigma_t's region; a nested "
      "<phase> (default isotropic)",
      true,
      false,
      {{"sigma_t", "volume, rgb or float", "1", "extinction per unit length, before scale"},
       {"albedo", "volume, rgb or float", "0.75", "scattering over extinction"},
       {"density", "volume", "(sigma_t)", "0.6's name of sigma_t", true},
       {"method", "string", "woodcock",
        "0.6's tracking method: read; gilab always tracks by delta tracking", true},
       kScale,
       kSampleEmitters,
       kSpectralExtinction,
       {"majorant_resolution_factor", "integer", "0",
        "accepted; gilab always keeps a grid of majorants of about four voxels a cell"},
       {"majorant_factor", "float", "1.01", "accepted; gilab's majorants are the exact bounds"}}},
     [](MediumBuild& b) {
         b.m.kind = Medium::Kind::Heterogeneous;
         // 0.6 names sigma_t `density`
         bool density = b.p.legacy() && (b.p.has("density") || b.p.child_named("density"));
         const char* st = density ? "density" : "sigma_t";
         if (b.p.legacy()) {
             std::string method = b.p.get_string("method", "woodcock");
             if (method != "woodcock" && method != "simpson")
                 throw SceneError(b.p.loc_of("method"), "method must be woodcock or simpson");
         }
         b.m.sigma_t = b.loader.medium_volume(b.p, st, Color(1.f), false);
         b.m.albedo = b.loader.medium_volume(b.p, "albedo", Color(0.75f), false);
         if (!b.p.legacy()) {
             if (b.p.get_int("majorant_resolution_factor", 0) < 0)
                 throw SceneError(b.p.loc_of("majorant_resolution_factor"), "must be >= 0");
             b.p.get_float("majorant_factor", 1.01f);
         }
         b.m.phase = b.loader.build_phase(b.p);
     }},
};

using PhaseR = Registered<PhaseLoad>;
const std::vector<PhaseR> kPhaseTypes = {
    {{"phase", "isotropic", "the same in every direction"}, [](PhaseBuild&) {}},
    {{"phase",
      "hg",
      "Henyey and Greenstein's, forward for g > 0",
      true,
      false,
      {{"g", "float", "0.8", "the mean cosine of the turn, in (-1, 1)"}}},
     [](PhaseBuild& b) {
         b.f.kind = PhaseFunction::Kind::HenyeyGreenstein;
         b.f.g = b.p.get_float("g", 0.8f);
         if (!(b.f.g > -1.f && b.f.g < 1.f))
             throw SceneError(b.p.loc_of("g"), "g must be in (-1, 1)");
     }},
    {{"phase", "rayleigh", "scattering by particles much smaller than the wavelength"},
     [](PhaseBuild& b) { b.f.kind = PhaseFunction::Kind::Rayleigh; }},
    {{"phase",
      "blendphase",
      "a mix of two nested phase functions",
      true,
      false,
      {{"weight", "float", "(required)", "the probability of the second, in [0, 1]"}}},
     [](PhaseBuild& b) {
         b.f.kind = PhaseFunction::Kind::Blend;
         if (b.p.child_named("weight"))
             throw SceneError(b.p.loc_of("weight"),
                              "a blendphase weight that varies in space is not modelled: give "
                              "a number");
         if (!b.p.has("weight")) // Mitsuba 3 has no default either
             throw SceneError(b.p.loc(), "blendphase needs a weight");
         b.f.weight = b.p.get_float("weight", 0.5f);
         if (!(b.f.weight >= 0.f && b.f.weight <= 1.f))
             throw SceneError(b.p.loc_of("weight"), "weight must be in [0, 1]");
         std::vector<ChildObject> kids = b.p.children("phase");
         if (kids.size() != 2) throw SceneError(b.p.loc(), "blendphase needs 2 nested <phase>");
         b.f.first = b.loader.phase_of(kids[0]);
         b.f.second = b.loader.phase_of(kids[1]);
     }},
    {{"phase", "tabphase", "a tabulated phase function: not modelled", false}},
    {{"phase", "sggx", "microflake phase functions (SGGX): not modelled", false}},
    {{"phase", "kkay", "0.6's Kajiya-Kay fibre phase function: not modelled", false, true}},
    {{"phase", "microflake", "0.6's microflake phase function: not modelled", false, true}},
    {{"phase", "mixturephase", "0.6's mixture of phase functions: not modelled (blendphase is)",
      false, true}},
};

using VolumeR = Registered<VolumeLoad>;
const std::vector<VolumeR> kVolumeTypes = {
    {{"volume",
      "constvolume",
      "one value everywhere in its region",
      true,
      false,
      {{"value", "rgb or float", "1", "the value"}, kToWorldParam}},
     [](VolumeBuild& b) {
         b.v.constant = coefficient(b.p, "value", Color(1.f));
         place_region(b.v, b.p.get_transform("to_world", glm::mat4(1.f)));
     }},
    {{"volume",
      "gridvolume",
      "Mitsuba's binary .vol grid (1 or 3 channels), trilinear",
      true,
      false,
      {kFilenameParam,
       kToWorldParam,
       {"use_grid_bbox", "boolean", "false",
        "place the grid by the bounds in its file instead of the unit cube (0.x files: always)"},
       {"filter_type", "string", "trilinear", "trilinear or nearest"},
       {"wrap_mode", "string", "clamp", "outside the grid: clamp (the only one modelled)"},
       {"raw", "boolean", "false", "accepted; RGB rendering converts no colours"},
       {"accel", "boolean", "true", "accepted; GPU texture hardware only"},
       {"send_data", "boolean", "true", "0.6's network switch; accepted", true},
       {"min", "point", "(the file's)", "0.6: the grid's lower corner", true},
       {"max", "point", "(the file's)", "0.6: the grid's upper corner", true}}},
     [](VolumeBuild& b) { b.loader.grid_volume(b); }},
    {{"volume", "hgridvolume", "0.6's hierarchical grid of grid files: not modelled", false, true}},
    {{"volume", "volcache", "0.6's caching volume proxy: not modelled", false, true}},
};

} // namespace

const std::vector<Registered<MediumLoad>>& medium_types() { return kMediumTypes; }
const std::vector<Registered<PhaseLoad>>& phase_types() { return kPhaseTypes; }
const std::vector<Registered<VolumeLoad>>& volume_types() { return kVolumeTypes; }

void Loader::grid_volume(VolumeBuild& b) {
    const Properties& p = b.p;
    if (!p.has("filename"))
        throw SceneError(p.loc(), "a gridvolume needs a filename (a .vol grid)");
    std::string file = resolve_file(p.get_string("filename", ""), p.loc_of("filename"));
    VolumeFile f = load_volume(file, p.loc_of("filename"));
    if (f.channels != 1 && f.channels != 3)
        throw SceneError(p.loc_of("filename"), "grid file '" + file + "' has " +
                                                   std::to_string(f.channels) +
                                                   " channels; a medium reads 1 or 3");
    for (float v : f.values)
        if (v < 0.f)
            throw SceneError(p.loc_of("filename"), "grid file '" + file +
                                                       "' has negative values; a medium's "
                                                       "coefficients are non-negative");
    auto g = std::make_shared<VoxelGrid>();
    g->res = f.res;
    g->channels = f.channels;
    g->values = std::move(f.values);
    glm::mat4 to_world = p.get_transform("to_world", glm::mat4(1.f));
    bool own_bounds = p.legacy() ? true : p.get_bool("use_grid_bbox", false);
    Vec3 lo = f.bounds_lo, hi = f.bounds_hi;
    if (p.legacy()) {
        g->corner_aligned = true; // 0.6 puts voxel values on the grid's corners
        p.get_bool("send_data", true);
        lo = p.get_point("min", lo);
        hi = p.get_point("max", hi);
    } else {
        std::string filter = p.get_string("filter_type", "trilinear");
        if (filter != "trilinear" && filter != "nearest")
            throw SceneError(p.loc_of("filter_type"), "filter_type must be trilinear or nearest");
        g->nearest = filter == "nearest";
        std::string wrap = p.get_string("wrap_mode", "clamp");
        if (wrap != "clamp")
            throw SceneError(p.loc_of("wrap_mode"),
                             "wrap_mode \"" + wrap + "\" is not modelled; gilab clamps");
        p.get_bool("raw", false);
        p.get_bool("accel", true);
    }
    if (own_bounds) {
        if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z))
            throw SceneError(p.loc_of("filename"), "grid file '" + file + "' has an empty box");
        glm::mat4 box(1.f); // the unit cube onto the grid's box
        for (int a = 0; a < 3; ++a) {
            box[a][a] = hi[a] - lo[a];
            box[3][a] = lo[a];
        }
        to_world = to_world * box;
    }
    b.v.grid = std::move(g);
    place_region(b.v, to_world);
}

Volume Loader::medium_volume(const Properties& p, const std::string& name, Color def,
                             bool constant_only) {
    auto child = p.child_named(name);
    if (!child) return constant_volume(coefficient(p, name, def));
    if (child->node->tag != "volume")
        throw SceneError(child->loc,
                         name + " must be a value or a <volume>, not a <" + child->node->tag + ">");
    Properties vp = props(*child->node);
    const VolumeLoad load =
        registered_type(volume_types(), vp.type(), vp.legacy(), child->loc).load;
    Volume v;
    VolumeBuild build{*this, vp, v};
    load(build);
    finish(vp);
    if (constant_only && v.grid)
        throw SceneError(child->loc, "a homogeneous medium's " + name +
                                         " is one value: use a heterogeneous medium for a grid");
    return v;
}

std::shared_ptr<const PhaseFunction> Loader::phase_of(const ChildObject& obj) {
    if (obj.node->tag != "phase")
        throw SceneError(obj.loc, "expected a <phase>, but this names a <" + obj.node->tag + ">");
    Properties pp = props(*obj.node);
    const PhaseLoad load = registered_type(phase_types(), pp.type(), pp.legacy(), obj.loc).load;
    auto f = std::make_shared<PhaseFunction>();
    PhaseBuild build{*this, pp, *f};
    load(build);
    finish(pp);
    return f;
}

std::shared_ptr<const PhaseFunction> Loader::build_phase(const Properties& p) {
    std::vector<ChildObject> kids = p.children("phase");
    if (kids.size() > 1) throw SceneError(kids[1].loc, "a medium takes at most one <phase>");
    if (kids.empty()) return std::make_shared<PhaseFunction>(); // Mitsuba's default: isotropic
    return phase_of(kids[0]);
}

int Loader::build_medium(const ChildObject& obj) {
    auto it = medium_memo_.find(obj.node);
    if (it != medium_memo_.end()) return it->second;
    if (obj.node->tag != "medium")
        throw SceneError(obj.loc, "expected a <medium>, but this names a <" + obj.node->tag + ">");
    Properties p = props(*obj.node);
    const MediumLoad load =
        registered_type(medium_types(), p.type(), p.legacy(), obj.node->loc).load;
    auto m = std::make_unique<Medium>();
    m->name = p.id().empty() ? p.type() : p.id();
    m->scale = p.get_float("scale", 1.f);
    if (!(m->scale >= 0.f)) throw SceneError(p.loc_of("scale"), "scale must be >= 0");
    m->sample_emitters = p.get_bool("sample_emitters", true);
    if (!p.legacy()) p.get_bool("has_spectral_extinction", true); // a hint gilab does not need
    MediumBuild build{*this, p, *m};
    load(build);
    finish(p);
    m->prepare();
    scene_.media.push_back(std::move(m));
    int index = int(scene_.media.size()) - 1;
    medium_memo_[obj.node] = index;
    return index;
}

int Loader::nested_medium(const Properties& p, const char* what) {
    std::vector<ChildObject> kids = p.children("medium");
    if (kids.size() > 1)
        throw SceneError(kids[1].loc, std::string(what) + " takes at most one <medium>");
    return kids.empty() ? -1 : build_medium(kids[0]);
}

} // namespace gilab
