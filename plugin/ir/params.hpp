// The parameter schemas of ir, clamped_ir and vpl (one estimator, three schemas: ir.cpp).
#pragma once

#include "../vpl/shadow_map.hpp"

#include <gilab/plugin.hpp>

namespace gilab::vpl {
namespace {

// visibility=ism: the point set and each VPL's map (Ritschel et al. 2008).
#define GILAB_ISM_PARAMS                                                                           \
    {"ism_points", GL_PARAM_INT, "100000",                                                         \
     16,           1e8,          "visibility=ism: area-uniform points on the scene's surfaces."},  \
        {"ism_points_per_vpl",                                                                     \
         GL_PARAM_INT,                                                                             \
         "4096",                                                                                   \
         1,                                                                                        \
         1e8,                                                                                      \
         "visibility=ism: points splatted into each VPL's map (a random subset)."},                \
        {"ism_resolution",                                                                         \
         GL_PARAM_INT,                                                                             \
         "32",                                                                                     \
         2,                                                                                        \
         1024,                                                                                     \
         "visibility=ism: texels per side of each VPL's map; a power of two (pull-push)."},        \
    {                                                                                              \
        "ism_bias", GL_PARAM_FLOAT, "0.02", 0, 10,                                                 \
            "visibility=ism: depth bias relative to the distance (a slope-scaled term is added)."  \
    }

#define GILAB_VPL_COMMON_PARAMS                                                                    \
    {"vpl_count",                                                                                  \
     GL_PARAM_INT,                                                                                 \
     "1024",                                                                                       \
     0,                                                                                            \
     1e8,                                                                                          \
     "Light paths traced from the emitters; each leaves a VPL at every hit with a smooth lobe."},  \
        {"seed", GL_PARAM_INT, "0",                                                                \
         0,      1e9,          "Seed of the light paths (with the scene's sampler seed)."},        \
        {"quasi_random",                                                                           \
         GL_PARAM_BOOL,                                                                            \
         "false",                                                                                  \
         0,                                                                                        \
         1,                                                                                        \
         "Scrambled Halton light paths (Keller used Halton points) instead of independent ones."}, \
        {"visibility",                                                                             \
         GL_PARAM_STRING,                                                                          \
         "ray",                                                                                    \
         0,                                                                                        \
         0,                                                                                        \
         "VPL visibility: ray (exact shadow rays), shadowmap (per-VPL paraboloid depth maps) "     \
         "or ism (imperfect shadow maps: splatted surface points, holes filled by pull-push)."},   \
        {"gather",                                                                                 \
         GL_PARAM_STRING,                                                                          \
         "all",                                                                                    \
         0,                                                                                        \
         0,                                                                                        \
         "How a point sums the VPLs: all (every VPL) or lightcuts (a cut through a light tree, "   \
         "Walter et al. 2005; visibility=ray)."},                                                  \
        {"error",                                                                                  \
         GL_PARAM_FLOAT,                                                                           \
         "0.02",                                                                                   \
         0,                                                                                        \
         10,                                                                                       \
         "gather=lightcuts: the error a point's cut keeps to, relative to the point's light "      \
         "(each "                                                                                  \
         "node's bound at most a third of it); above 1, a cruder cut for speed."},                 \
        {"max_cut", GL_PARAM_INT, "4000", 1, 1e8, "gather=lightcuts: most nodes in one cut."},     \
        GILAB_ISM_PARAMS, GILAB_SHADOW_MAP_PARAMS, {                                               \
        "hide_emitters", GL_PARAM_BOOL, "false", 0, 1,                                             \
            "Hide emitters that the camera sees directly."                                         \
    }

#define GILAB_DIRECT_PARAM(default_value)                                                          \
    {                                                                                              \
        "direct", GL_PARAM_STRING, default_value, 0, 0,                                            \
            "Direct light: sample (one emitter sample per point) or vpl (the area emitters' "      \
            "light from a VPL where each light path leaves them, as Keller and Mitsuba 0.6 do: "   \
            "no grain; point-like emitters exactly, infinite ones sampled)."                       \
    }

const gl_param_def kIrParams[] = {
    {"max_depth", GL_PARAM_INT, "5", -1, 1e9,
     "Longest path, in segments (2: direct light only); -1 = unbounded."},
    GILAB_VPL_COMMON_PARAMS,
    GILAB_DIRECT_PARAM("sample"),
};

const gl_param_def kClampedParams[] = {
    {"max_depth", GL_PARAM_INT, "5", -1, 1e9,
     "Longest path, in segments (2: direct light only); -1 = unbounded."},
    GILAB_VPL_COMMON_PARAMS,
    {"clamp", GL_PARAM_FLOAT, "0", 0, 1e30,
     "Absolute bound c on G(y,x) fr(x) per VPL (eq. 12); 0: use clamping."},
    {"clamping", GL_PARAM_FLOAT, "0.1", 0, 1,
     "Relative clamping: distances below clamping x the scene's bounding radius count as that "
     "distance (vpl clamps each VPL at its own distance, as Mitsuba 0.6)."},
    {"bias_compensation", GL_PARAM_BOOL, "false", 0, 1,
     "Recover the clamped tally by BSDF sampling (Kollig & Keller 2004): unbiased again."},
    {"compensation_depth", GL_PARAM_INT, "8", 1, 64, "Recursion limit of the bias compensation."},
    GILAB_DIRECT_PARAM("sample"),
};

// Mitsuba 0.6's `vpl`: its sample count is the number of VPLs (emitter VPLs included), each
// VPL is clamped at its own distance, each pixel is gathered once.
const gl_param_def kMitsubaParams[] = {
    {"max_depth", GL_PARAM_INT, "5", -1, 1e9,
     "Longest path, in segments, as Mitsuba 0.6's maxDepth."},
    {"shadow_map_resolution", GL_PARAM_INT, "512", 4, 4096,
     "Mitsuba 0.6's shadowMapResolution (with visibility=shadowmap)."},
    {"clamping", GL_PARAM_FLOAT, "0.1", 0, 1,
     "Mitsuba 0.6's relative clamping: each VPL's 1/d^2 is clamped at near + (far - near) x "
     "clamping of the depth range its rays find."},
    {"vpl_count", GL_PARAM_INT, "0", 0, 1e8,
     "VPLs: light paths are traced until they leave this many; 0: the scene's sample count, as "
     "Mitsuba 0.6 does."},
    GILAB_DIRECT_PARAM("vpl"),
    {"prune", GL_PARAM_BOOL, "false", 0, 1,
     "Mitsuba 0.6's pruning (which it always does): keep a VPL with probability (k + 1) / 51, k "
     "of 50 random camera points seeing it, its intensity divided by that. Off by default: its "
     "heavy VPLs cost more error than its budget saves where the camera sees most of the scene."},
    {"quasi_random", GL_PARAM_BOOL, "true", 0, 1,
     "Light paths from a scrambled Halton sequence (Mitsuba 0.6 takes them from an unscrambled "
     "one); false: independent paths."},
    {"pixel_samples", GL_PARAM_INT, "16", 1, 4096,
     "Camera samples per pixel, stratified, which divide the VPLs between them (each VPL is "
     "gathered once per pixel, by one of them): antialiasing, as Mitsuba 0.6 jitters the camera "
     "per VPL."},
    {"visibility", GL_PARAM_STRING, "ray", 0, 0, "ray, shadowmap or ism."},
    GILAB_ISM_PARAMS,
    {"shadow_bias", GL_PARAM_FLOAT, "0.01", 0, 1,
     "Shadow-map depth bias, relative to the distance."},
};

} // namespace
} // namespace gilab::vpl
