// The registries of the sensor and what nests in it: sensors, films, reconstruction filters and
// samplers. Their loaders are data: the kind of camera, film, filter or sample pattern that the
// one sensor loader (loader.cpp) builds from the type.
#include "load/loader_internal.hpp"

namespace gilab {

namespace {

using P = ElementParam;

const P kNearClip{"near_clip", "float", "0.01", "nearest distance seen"};
const P kFarClip{"far_clip", "float", "10000", "farthest distance seen"};
const P kShutterOpen{"shutter_open", "float", "0",
                     "accepted, with a warning: nothing moves during an exposure"};
const P kShutterClose{"shutter_close", "float", "0", "as shutter_open"};

const std::vector<P> kCamera = {
    kToWorldParam,
    {"fov", "float", "(from focal_length)", "field of view in degrees, along fov_axis"},
    {"fov_axis", "string", "x", "x, y, diagonal, smaller or larger"},
    {"focal_length", "string", "50mm", "on 35 mm film (instead of fov)"},
    kNearClip,
    kFarClip,
    {"focus_distance", "float", "far_clip", "thinlens: distance in focus (perspective: accepted)"},
    kShutterOpen,
    kShutterClose};

const std::vector<Registered<SensorLoad>> kSensors = {
    {{"sensor", "perspective", "a pinhole camera", true, false, kCamera},
     Camera::Kind::Perspective},
    {{"sensor", "thinlens", "a thin-lens camera (depth of field)", true, false,
      joined(kCamera, {{"aperture_radius", "float", "(required)", "radius of the lens"}})},
     Camera::Kind::ThinLens},
    {{"sensor",
      "orthographic",
      "a parallel projection of [-1, 1]^2 of its to_world",
      true,
      false,
      {kToWorldParam, kNearClip, kFarClip, kShutterOpen, kShutterClose}},
     Camera::Kind::Orthographic},
    {{"sensor", "radiancemeter", "Mitsuba's radiance meter", false}},
    {{"sensor", "irradiancemeter", "Mitsuba's irradiance meter", false}},
    {{"sensor", "fisheye", "a fisheye lens (0.6)", false}},
    {{"sensor", "spherical", "a spherical camera (0.6)", false}},
};

const std::vector<P> kFilm = {
    {"width", "integer", "768", "pixels"},
    {"height", "integer", "576", "pixels"},
    {"pixel_format", "string", "rgb", "rgb, rgba or luminance"},
    {"component_format", "string", "float16", "float16 or float32 (EXR channels)"},
    {"file_format", "string", "openexr", "accepted; the output name's extension decides"},
    {"banner", "boolean", "false", "accepted (0.x)"}};

const std::vector<Registered<FilmLoad>> kFilms = {
    {{"film", "hdrfilm", "a linear image", true, false, kFilm}, FilmLoad::Linear},
    {{"film", "ldrfilm", "0.x: a display image; gilab writes both, its tone mapping the OCIO view",
      true, false,
      joined(kFilm, {{"gamma", "float", "-1", "accepted (the OCIO view decides)"},
                     {"exposure", "float", "0", "accepted (gilab render --exposure)"},
                     {"tonemap_method", "string", "gamma", "accepted"}})},
     FilmLoad::Display},
    {{"film", "specfilm", "Mitsuba 3's spectral film", false}},
};

const std::vector<Registered<FilterDesc::Kind>> kFilters = {
    {{"rfilter", "box", "box of radius 0.5"}, FilterDesc::Kind::Box},
    {{"rfilter", "tent", "tent", true, false, {{"radius", "float", "1", "in pixels, at most 16"}}},
     FilterDesc::Kind::Tent},
    {{"rfilter",
      "gaussian",
      "Gaussian, cut off at 4 standard deviations (the default filter)",
      true,
      false,
      {{"stddev", "float", "0.5", "in pixels"}}},
     FilterDesc::Kind::Gaussian},
    {{"rfilter", "mitchell", "the Mitchell-Netravali filter", false}},
    {{"rfilter", "catmullrom", "the Catmull-Rom filter", false}},
    {{"rfilter", "lanczos", "the Lanczos filter", false}},
};

const std::vector<P> kSampler = {{"sample_count", "integer", "4", "samples per pixel"},
                                 {"seed", "integer", "0", "seed of every pixel's samples"},
                                 {"jitter", "boolean", "true", "accepted"},
                                 {"dimension", "integer", "0", "accepted (0.x)"},
                                 {"scramble", "integer", "0", "accepted (0.x)"}};
const char* kStandIn = "rendered with the stratified pattern, with a warning: gilab has no "
                       "low-discrepancy sequence for pixels";

using Pattern = SamplerDesc::Pattern;
const std::vector<Registered<Pattern>> kSamplers = {
    {{"sampler", "independent", "independent uniform samples", true, false, kSampler},
     Pattern::Independent},
    {{"sampler", "stratified", "jittered strata, in Kensler's permutation", true, false, kSampler},
     Pattern::Stratified},
    {{"sampler", "multijitter", "jittered strata, in Kensler's permutation", true, false, kSampler},
     Pattern::Stratified},
    {{"sampler", "ldsampler", kStandIn, true, false, kSampler}, Pattern::StratifiedStandIn},
    {{"sampler", "halton", kStandIn, true, false, kSampler}, Pattern::StratifiedStandIn},
    {{"sampler", "sobol", kStandIn, true, false, kSampler}, Pattern::StratifiedStandIn},
    {{"sampler", "orthogonal", kStandIn, true, false, kSampler}, Pattern::StratifiedStandIn},
};

} // namespace

const std::vector<Registered<SensorLoad>>& sensor_types() { return kSensors; }
const std::vector<Registered<FilmLoad>>& film_types() { return kFilms; }
const std::vector<Registered<FilterDesc::Kind>>& rfilter_types() { return kFilters; }
const std::vector<Registered<SamplerDesc::Pattern>>& sampler_types() { return kSamplers; }

} // namespace gilab
